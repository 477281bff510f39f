"""The robot and its scene as a MuJoCo model, and the map between MuJoCo's state and Pinocchio's.

MuJoCo reads the robot's own URDF (`Robot.urdf`): the same links, inertias and joints as the
Pinocchio model the controller uses, with a free joint added at the root and one motor per
actuated joint. What is MuJoCo's own is contact: the scene's blocks are box geoms, and the robot
touches them through

- each **rectangular surface** (soles, hands): a box whose outer face is exactly the surface's
  rectangle (its corners), `SURFACE_BOX_DEPTH` deep into the link. Box-box contact in MuJoCo
  gives a contact at each corner of the touching face, the same points the controller's friction
  pyramids sit at. The collision meshes of these links are kept out of contact: MuJoCo collides a
  mesh through its convex hull with one contact point per pair, so a mesh sole would rest on one
  point and tip. So are those of the links they carry: a gripper's finger link has its side in
  the palm face's plane (0.0 mm from the wall top at the wall top's stances), so its hull would
  share the hand's load through a point the contact model does not have (seen: up to 480 N
  through a finger, and the wall top's run stopped).
- each **edge surface** (a sole's front edge, 2 corners): a capsule of radius `EDGE_RADIUS`
  whose outermost line is exactly the edge.
- every **other link**: its collision mesh (convex hull), for one purpose only: a touch by
  anything but a surface is a fall (`mujoco_sim`).

The robot's geoms collide with the scene and never with each other (contype 1, conaffinity 0;
the scene the other way round). Friction: each block takes its surfaces' μ (the smallest, if they
differ); MuJoCo combines two geoms' friction by their maximum, so the robot's geoms carry none.
The friction cone is MuJoCo's elliptic one by default, the exact Coulomb cone, which holds every
pyramid the controller uses (they are inscribed in it). MuJoCo's pyramidal cone (condim 3) is the
second setting. It has 4 sides, as the scenarios' default pyramids do, but its edges lie on the
contact's tangent axes, which MuJoCo picks from the normal. It is the controller's pyramid turned
by an angle we cannot choose (45° on a level floor), and a force on our pyramid's edge lies
outside it. On the wall top's first phase the feet slid 4.4 mm in 0.3 s with it, and 0.24 mm
with the elliptic cone. Joint damping and armature are zero, as in Pinocchio's dynamics, and the
joints do not clamp their actuator force (MuJoCo's URDF reader makes each effort limit such a
clamp; the motors carry the limits when asked): the only difference between the two models is
contact.

Conventions: MuJoCo's free joint is (position, quaternion w x y z) with linear velocity in the
world frame and angular velocity in the body frame; Pinocchio's is (position, quaternion x y z
w) with both velocities in the body frame. Joints are matched by name (`StateMap`).
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from enum import Enum
from pathlib import Path

import numpy as np

from mcwcm.exceptions import InvalidArgument, MissingDependency
from mcwcm.robots.configuration import (
    BASE_NQ,
    BASE_NV,
    joint_effort_limits,
    joint_names,
    joint_positions,
    joint_rows,
    set_joint_positions,
)
from mcwcm.robots.stance_problem import carried_joints

#: Integration step, seconds: the control period, so that each step is one controller tick.
TIMESTEP = 1e-3
#: MuJoCo's soft-contact reference (time constant s, damping ratio). 5 ms is stiff (a foot under
#: the whole weight sinks about 1 mm) and still 5 steps long, above MuJoCo's 2-step minimum for a
#: stable constraint; critical damping keeps an arriving contact from bouncing.
SOLREF = (0.005, 1.0)
#: MuJoCo's impedance (d0, d_width, width m, midpoint, power): 0.95-0.99 over the first mm of
#: penetration, MuJoCo's default shape made harder, so a contact holds its load within a millimetre.
SOLIMP = (0.95, 0.99, 0.001, 0.5, 2.0)
#: How deep a surface's box reaches into its link, metres (only its outer face ever touches).
SURFACE_BOX_DEPTH = 0.02
#: The radius of an edge surface's capsule, metres: small against the foot, large against the
#: penetration depth.
EDGE_RADIUS = 0.004
class FrictionCone(Enum):
    """The friction cones MuJoCo offers: the exact Coulomb cone, or MuJoCo's pyramid (condim 3)."""

    ELLIPTIC = "elliptic"
    PYRAMIDAL = "pyramidal"
#: MuJoCo's soft friction lets a contact under a tangential load creep (about 15 mm/s here for a
#: foot on the wall top's incline, measured with no noslip pass) where Coulomb friction holds it
#: still. The noslip pass re-solves the friction forces without softness: inside the cone
#: nothing slides, outside it the contact slides as Coulomb says. This many sweeps of it.
NOSLIP_ITERATIONS = 10
#: MuJoCo's ratio of frictional to normal constraint impedance (elliptic cones). At 1 (MuJoCo's
#: default) a hand holding the chimney's walls crept 17 mm in 3 s with its forces inside the cone;
#: at 10 it crept 0.3 mm, as MuJoCo's documentation advises for elliptic cones that must not slip.
IMPRATIO = 10.0
#: The integrators: "implicitfast" treats the velocity-dependent forces implicitly, which keeps
#: the light wrist links stable at 1 ms with no joint damping.
INTEGRATOR = "implicitfast"


def _mujoco():
    try:
        import mujoco
    except ImportError:
        raise MissingDependency("the MuJoCo simulator needs mujoco: pip install mujoco") from None
    return mujoco


@dataclass(frozen=True, eq=False)
class StateMap:
    """Pinocchio's (q, v) to MuJoCo's (qpos, qvel) and back, joints matched by name.

    Attributes:
        qpos_index: Shape (nq - 7,): the qpos index of each of Pinocchio's joint coordinates.
        qvel_index: Shape (nv - 6,): the qvel index of each of Pinocchio's joint velocities.
        actuator_index: Shape (nv - 6,): the actuator driving each of Pinocchio's joints.
    """

    qpos_index: np.ndarray
    qvel_index: np.ndarray
    actuator_index: np.ndarray

    def to_mujoco(self, q: np.ndarray, v: np.ndarray, qpos: np.ndarray, qvel: np.ndarray) -> None:
        """Write Pinocchio's q Shape (nq,) and v Shape (nv,) into MuJoCo's qpos and qvel."""
        qpos[:3] = q[:3]
        qpos[3], qpos[4:7] = q[6], q[3:6]
        qpos[self.qpos_index] = joint_positions(q)
        R = _rotation(q[3:7])
        qvel[:3] = R @ v[:3]
        qvel[3:6] = v[3:6]
        qvel[self.qvel_index] = joint_rows(v)

    def from_mujoco(self, qpos: np.ndarray, qvel: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Pinocchio's (q Shape (nq,), v Shape (nv,)) from MuJoCo's qpos and qvel."""
        q = np.empty(BASE_NQ + self.qpos_index.shape[0])
        q[:3] = qpos[:3]
        q[3:6], q[6] = qpos[4:7], qpos[3]
        q[3:7] /= np.linalg.norm(q[3:7])
        set_joint_positions(q, qpos[self.qpos_index])
        v = np.empty(BASE_NV + self.qvel_index.shape[0])
        v[:3] = _rotation(q[3:7]).T @ qvel[:3]
        v[3:6] = qvel[3:6]
        joint_rows(v)[:] = qvel[self.qvel_index]
        return q, v

    def controls(self, tau: np.ndarray, ctrl: np.ndarray) -> None:
        """Write the joint torques τ (Shape (nv - 6,), Pinocchio's order) into MuJoCo's ctrl."""
        ctrl[self.actuator_index] = tau


def _rotation(quaternion_xyzw: np.ndarray) -> np.ndarray:
    x, y, z, w = quaternion_xyzw / np.linalg.norm(quaternion_xyzw)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


@dataclass(frozen=True, eq=False)
class MujocoModel:
    """The compiled MuJoCo model of a robot in a scene (`build_model`).

    Attributes:
        model: The `mujoco.MjModel`.
        state_map: The `StateMap` to and from Pinocchio's state.
        surface_geoms: Robot surface name -> its geom id (the box or capsule that touches).
        block_geoms: Scene block name -> its geom id.
        motor_limits: Whether the motors are limited to the URDF's efforts.
        cone: The `FrictionCone`.
    """

    model: object
    state_map: StateMap
    surface_geoms: dict
    block_geoms: dict
    motor_limits: bool
    cone: FrictionCone

    def data(self):
        """A fresh `mujoco.MjData` for this model."""
        return _mujoco().MjData(self.model)


def build_model(robot, scene, motor_limits: bool = False, cone: FrictionCone = FrictionCone.ELLIPTIC,
                friction_scale: float = 1.0) -> MujocoModel:
    """The MuJoCo model of `robot` (built from `robot.urdf`) standing in `scene` (see the module docstring).

    Args:
        robot: The `Robot` (its `urdf` names the file; ``package://`` paths are resolved against
            the nearest folder above it that holds them).
        scene: The `Scene`: its blocks become box geoms.
        motor_limits: Clamp each motor to the URDF's effort limit (else unlimited).
        cone: The `FrictionCone` (elliptic: the Coulomb cone).
        friction_scale: Every block's μ times this, > 0: a scene more (or less) slippery than
            the one the controller plans with.

    Raises:
        InvalidArgument: `cone` is not a `FrictionCone`, `friction_scale` is not > 0, or the robot
            has no URDF.
        MissingDependency: mujoco is not installed.
    """
    mujoco = _mujoco()
    if not isinstance(cone, FrictionCone):
        raise InvalidArgument(f"cone must be a FrictionCone ({', '.join(c.value for c in FrictionCone)}), got {cone!r}")
    if not (isinstance(friction_scale, (int, float)) and np.isfinite(friction_scale) and friction_scale > 0):
        raise InvalidArgument(f"friction_scale must be a number > 0, got {friction_scale!r}")
    if not getattr(robot, "urdf", None):
        raise InvalidArgument(f"robot {robot.name!r} has no URDF (Robot.urdf): MuJoCo builds its model from it")
    spec = mujoco.MjSpec.from_string(_urdf_with_paths(Path(robot.urdf)))
    spec.worldbody.first_body().add_freejoint()
    spec.option.timestep = TIMESTEP
    spec.option.integrator = getattr(mujoco.mjtIntegrator, f"mjINT_{INTEGRATOR.upper()}")
    spec.option.cone = getattr(mujoco.mjtCone, f"mjCONE_{cone.value.upper()}")
    spec.option.noslip_iterations = NOSLIP_ITERATIONS
    spec.option.impratio = IMPRATIO
    model = robot.model
    bodies = {b.name: b for b in spec.bodies}
    # the links that move with a surface: every URDF link on the same joint (fixed links included)
    surface_joints = {int(model.frames[robot.frame_id(s.frame)].parentJoint) for s in robot.surfaces.values()}
    surface_joints |= carried_joints(model, surface_joints)  # and the links they carry (a gripper's finger)
    for g in spec.geoms:
        on_surface_link = model.existFrame(g.parent.name) and model.frames[model.getFrameId(g.parent.name)].parentJoint in surface_joints
        g.contype, g.conaffinity = (0, 0) if on_surface_link else (1, 0)
        g.friction = [0.0, 0.0, 0.0]
        g.condim = 3
    for j in spec.joints:
        j.damping, j.armature, j.frictionloss = [0.0, 0.0, 0.0], 0.0, 0.0
        # MuJoCo's URDF reader turns each <limit effort> into a clamp on the joint's actuator force;
        # the motors below carry the limits (or none), so the joints do not clamp a second time
        j.actfrclimited = mujoco.mjtLimited.mjLIMITED_FALSE
    surface_names = []
    for s in robot.surfaces.values():
        fid = robot.frame_id(s.name)
        link = link_of(model, model.frames[fid].parentJoint)
        placement = model.frames[fid].placement  # the surface frame in its joint's (= link's) frame
        R, p = np.array(placement.rotation), np.array(placement.translation)
        _add_surface_geom(mujoco, bodies[link], s, R, p)
        surface_names.append(s.name)
    for block in scene.blocks:
        mu = friction_scale * min((sf.mu for sf in scene.surfaces.values() if sf.block is block), default=1.0)
        spec.worldbody.add_geom(name=f"block:{block.name}", type=mujoco.mjtGeom.mjGEOM_BOX, size=block.size / 2.0,
                                pos=block.center, quat=_quaternion_wxyz(block.rotation), contype=0, conaffinity=1,
                                condim=3, friction=[mu, 0.0, 0.0], solref=SOLREF, solimp=SOLIMP,
                                rgba=[0.6, 0.6, 0.65, 1.0])
    limits = np.asarray(joint_effort_limits(model), dtype=float)
    names = joint_names(model)
    for name, limit in zip(names, limits, strict=True):
        act = spec.add_actuator(name=f"motor:{name}", target=name, trntype=mujoco.mjtTrn.mjTRN_JOINT)
        act.gear = [1.0, 0, 0, 0, 0, 0]
        if motor_limits:
            act.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
            act.ctrlrange = [-limit, limit]
        else:
            act.ctrllimited = mujoco.mjtLimited.mjLIMITED_FALSE
    compiled = spec.compile()
    qpos_index = np.array([compiled.jnt_qposadr[compiled.joint(n).id] for n in names])
    qvel_index = np.array([compiled.jnt_dofadr[compiled.joint(n).id] for n in names])
    actuator_index = np.array([compiled.actuator(f"motor:{n}").id for n in names])
    surface_geoms = {n: compiled.geom(f"surface:{n}").id for n in surface_names}
    block_geoms = {b.name: compiled.geom(f"block:{b.name}").id for b in scene.blocks}
    return MujocoModel(compiled, StateMap(qpos_index, qvel_index, actuator_index), surface_geoms, block_geoms,
                       motor_limits, cone)


def _urdf_with_paths(urdf: Path) -> str:
    """The URDF's text with each ``package://`` prefix replaced by the folder that resolves it.

    A ``package://name/rest`` path is ``ancestor/name/rest`` for the nearest ancestor of the URDF's
    folder where that file exists (example-robot-data keeps its packages in ``share/``).
    """
    text = urdf.read_text()
    paths = re.findall(r'"package://([^"]+)"', text)
    if not paths:
        return text
    for ancestor in urdf.parents:
        if (ancestor / paths[0]).exists():
            return text.replace("package://", str(ancestor) + "/")
    raise InvalidArgument(f"{urdf}: no folder above it holds {paths[0]!r} (its package:// meshes)")


def link_of(model, joint: int) -> str:
    """The URDF link (MuJoCo's body) whose frame is a Pinocchio joint's frame."""
    for f in model.frames:
        if f.parentJoint == joint and f.type == f.type.BODY and np.allclose(f.placement.homogeneous, np.eye(4)):
            return f.name
    raise InvalidArgument(f"no link carries joint {model.names[joint]!r} at its origin")


def _add_surface_geom(mujoco, body, surface, R: np.ndarray, p: np.ndarray) -> None:
    """The box (rectangle) or capsule (edge) whose outer face or line is the surface, in its link's frame."""
    corners = surface.corners @ R.T + p  # in the link's frame
    normal = R[:, 2]  # outward
    common = dict(name=f"surface:{surface.name}", contype=1, conaffinity=0, condim=3, friction=[0.0, 0.0, 0.0],
                  solref=SOLREF, solimp=SOLIMP, rgba=[0.9, 0.4, 0.1, 0.6])
    if len(surface.corners) == 2:
        a, b = corners - EDGE_RADIUS * normal
        body.add_geom(type=mujoco.mjtGeom.mjGEOM_CAPSULE, fromto=np.concatenate([a, b]), size=[EDGE_RADIUS, 0, 0], **common)
        return
    lo, hi = surface.corners.min(axis=0), surface.corners.max(axis=0)
    span = hi - lo
    if np.any(span[:2] <= 0.0) or len(surface.corners) != 4:
        raise InvalidArgument(f"surface {surface.name!r}: MuJoCo's contact geometry needs 4 rectangle corners or 2 edge corners, "
                              f"got {len(surface.corners)} corners")
    centre_local = np.array([(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, -SURFACE_BOX_DEPTH / 2])
    body.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=[span[0] / 2, span[1] / 2, SURFACE_BOX_DEPTH / 2],
                  pos=R @ centre_local + p, quat=_quaternion_wxyz(R), **common)


def _quaternion_wxyz(R: np.ndarray) -> np.ndarray:
    mujoco = _mujoco()
    q = np.zeros(4)
    mujoco.mju_mat2Quat(q, np.ascontiguousarray(R, dtype=float).ravel())
    return q
