"""Stances: a configuration q that puts chosen robot surfaces on scene surfaces, found by IK.

The solver is damped least squares on two levels. Level 1: every contact surface's frame on its
target (position, and orientation up to the turns the placement leaves free), and every robot
mesh vertex out of the scene's blocks. Level 2, in the null space of level 1: the CoM over a
wanted point (optional) and a pull towards a reference posture. Joints stay within their limits
(a joint that would cross one is locked there for the step). The answer is accepted only if the
contacts are met to `POSITION_TOL` and `ROTATION_TOL` and nothing penetrates more than
`PENETRATION_TOL`; otherwise `UnreachableStance` reports the best residuals found.
"""

from __future__ import annotations

import weakref
from dataclasses import dataclass

import numpy as np

from mcwcm.contact_set import ContactSet
from mcwcm.contacts import Contact
from mcwcm.exceptions import InvalidContact, UnreachableStance

from .placement import Placement, Target, resolve
from .robot import Robot
from .scene import Scene

#: Contact position error accepted, metres: a thousandth of the 1 mm a stance may be off. (The
#: contact normals are the scene's, exactly, whatever this residual.)
POSITION_TOL = 1e-6
#: Contact orientation error accepted, radians (see POSITION_TOL).
ROTATION_TOL = 1e-6
#: Deepest accepted penetration of a robot mesh vertex into a scene block, metres: the soles'
#: meshes are flat to about 1e-5 m, and 1 mm is below what a physical contact deforms.
PENETRATION_TOL = 1e-3
#: A vertex of a link that carries a contact and is deeper than this is pushed back to the surface
#: (level 1). Half of PENETRATION_TOL: a link's mesh may dip a fraction of a millimetre below its
#: own contact patch (Talos's wrist mesh does, by 0.12 mm, next to the hand patch), and pushing that
#: out would fight the contact itself.
PUSH_DEPTH = 5e-4
#: Every other link is pushed out of the blocks when it comes closer than this, metres (to half of it,
#: so that the push switches off before the vertex reaches the surface). Small: an arm lying along
#: the wall its hand presses on sits a few millimetres from it, and a larger margin would fight the
#: contact.
CLEARANCE = 1e-3
#: Weight of the posture pull on level 2 relative to the CoM task (metres vs radians).
POSTURE_WEIGHT = 0.05
#: Below this contact residual (metres + radians) the posture pull fades out linearly.
FADE_RESIDUAL = 1e-3
#: Joint limits are kept with this margin, radians, so that a stance is strictly inside them.
LIMIT_MARGIN = 1e-4


@dataclass(frozen=True, eq=False)
class Stance:
    """A configuration of the robot on its contacts.

    Attributes:
        robot: The robot.
        q: Shape (nq,): the configuration.
        targets: The resolved placements, in the order given.
        position_residual: Largest contact position error, metres.
        rotation_residual: Largest contact orientation error (ignoring free turns), radians.
        penetration: Deepest penetration of the robot into the scene, metres (<= 0: none).
        iterations: IK iterations used.
    """

    robot: Robot
    q: np.ndarray
    targets: tuple[Target, ...]
    position_residual: float
    rotation_residual: float
    penetration: float
    iterations: int

    @property
    def com(self) -> np.ndarray:
        """The CoM at q, Shape (3,), world frame (Pinocchio)."""
        return self.robot.com(self.q)

    def contacts(self, sides: int = 4, mu: float | None = None) -> list[Contact]:
        """Point contacts at the surface corners where Pinocchio puts them for q.

        Normals are the scene surfaces' (see `Robot.contacts`); `mu` overrides every placement's μ.
        """
        request = {t.surface.name: (t.normal, t.mu if mu is None else mu) for t in self.targets}
        return self.robot.contacts(self.q, request, sides)

    def contact_set(self, sides: int = 4, mu: float | None = None) -> ContactSet:
        """`contacts` as a `mcwcm.ContactSet`."""
        return ContactSet(self.contacts(sides, mu))


class _Vertices:
    """Every collision-mesh vertex of the robot, kept in its joint's frame."""

    def __init__(self, robot: Robot) -> None:
        geometry = robot.collision_model
        joints, points = [], []
        for obj in geometry.geometryObjects:
            try:
                V = np.asarray(obj.geometry.vertices())
            except AttributeError:  # primitives (the wrists' cylinders, the camera's box)
                V = _primitive_corners(obj.geometry)
            if V is None or len(V) == 0:
                continue
            M = obj.placement  # relative to the parent joint
            joints.append(obj.parentJoint)
            points.append(V @ M.rotation.T + M.translation)
        self.joints = joints
        self.points = points

    def world(self, data) -> tuple[np.ndarray, np.ndarray]:
        """All vertices in the world frame, Shape (p, 3), and the joint of each, Shape (p,)."""
        out = [P @ data.oMi[j].rotation.T + data.oMi[j].translation for j, P in zip(self.joints, self.points, strict=True)]
        owner = np.concatenate([np.full(len(P), j) for j, P in zip(self.joints, self.points, strict=True)])
        return np.concatenate(out), owner


def _primitive_corners(geometry) -> np.ndarray | None:
    """Corners of the bounding box of a primitive shape, or None if it has no box."""
    if hasattr(geometry, "halfSide"):  # a box
        h = np.asarray(geometry.halfSide)
        return np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * h
    if hasattr(geometry, "radius") and hasattr(geometry, "halfLength"):
        r, h = geometry.radius, geometry.halfLength
        return np.array([[sx * r, sy * r, sz * h] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
    return None


# per robot object, dropped with it (an id()-keyed dict would hand a new robot a dead one's vertices)
_VERTEX_CACHE: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def _vertices(robot: Robot) -> _Vertices:
    if robot not in _VERTEX_CACHE:
        _VERTEX_CACHE[robot] = _Vertices(robot)
    return _VERTEX_CACHE[robot]


def _unit(v: np.ndarray, fallback: np.ndarray) -> np.ndarray:
    n = np.linalg.norm(v)
    return v / n if n > 1e-9 else fallback


def _nearest_target(t: Target, R: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The target orientation nearest to the current one R that the free turn allows, and its axes.

    Aiming at the nearest target keeps the error small (no log3 near a half turn) and its
    projection off the free axis exact.
    """
    if len(t.free_axes) == 0:
        return t.rotation, t.free_axes
    # the only free turn is about the normal: keep the target normal, take the current heading
    x_t, z = t.rotation[:, 0], t.rotation[:, 2]
    x = _unit(R[:, 0] - (R[:, 0] @ z) * z, x_t)
    return np.column_stack([x, np.cross(z, x), z]), t.free_axes


def _complement(axes: np.ndarray) -> np.ndarray:
    """Orthonormal rows spanning the directions orthogonal to `axes` (Shape (f, 3)). Shape (3-f, 3)."""
    if len(axes) == 0:
        return np.eye(3)
    _, _, Vt = np.linalg.svd(axes)
    return Vt[len(axes):]


def solve_stance(
    robot: Robot,
    scene: Scene,
    placements: list[Placement],
    q_start=None,
    com_target=None,
    q_posture=None,
    max_iterations: int = 300,
) -> Stance:
    """Find q with the given surfaces on their placements, within joint limits, off the scene.

    Args:
        robot: The robot.
        scene: The scene the placements refer to (its blocks are kept clear of the robot).
        placements: At least one; each robot surface at most once.
        q_start: Shape (nq,): where the iterations start (default: the robot's reference).
        com_target: Shape (2,) or None: a wanted CoM position in the world x-y plane (level 2).
        q_posture: Shape (nq,): the posture pulled towards on level 2 (default: q_start).
        max_iterations: Iteration budget.

    Raises:
        UnknownName: A robot or scene surface does not exist.
        InvalidContact: A placement is malformed or off its scene surface.
        UnreachableStance: No configuration meeting the tolerances was found.
    """
    import pinocchio as pin

    if not placements:
        raise InvalidContact("placements must name at least one surface, got none")
    names = [p.surface for p in placements]
    if len(set(names)) != len(names):
        raise InvalidContact(f"placements must use each robot surface once, got {names}")
    targets = tuple(resolve(p, robot.surface(p.surface), scene) for p in placements)
    model, data = robot.model, robot.data
    q = robot.configuration(robot.q_reference if q_start is None else q_start).copy()
    q_post = q.copy() if q_posture is None else robot.configuration(q_posture)
    com_xy = None if com_target is None else np.asarray(com_target, dtype=float).reshape(2)
    frames = [robot.frame_id(t.surface.name) for t in targets]
    # the joints that carry a contact surface, and the ones they carry (a gripper's fingers)
    contact_joints = sorted({int(j) for f in frames for j in model.subtrees[model.frames[f].parentJoint]})
    vertices = _vertices(robot)
    lower = model.lowerPositionLimit[7:] + LIMIT_MARGIN
    upper = model.upperPositionLimit[7:] - LIMIT_MARGIN
    q[7:] = np.clip(q[7:], lower, upper)

    best = None
    for iteration in range(max_iterations + 1):
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        rows, errors = [], []
        pos_res = rot_res = 0.0
        for fid, t in zip(frames, targets, strict=True):
            M = data.oMf[fid]
            J = pin.getFrameJacobian(model, data, fid, pin.LOCAL_WORLD_ALIGNED)
            R_target, free_axes = _nearest_target(t, M.rotation)
            P = _complement(free_axes)
            e_p = t.position - M.translation
            e_r = P @ pin.log3(R_target @ M.rotation.T)
            rows += [J[:3], P @ J[3:]]
            errors += [e_p, e_r]
            pos_res = max(pos_res, float(np.linalg.norm(e_p)))
            rot_res = max(rot_res, float(np.linalg.norm(e_r)))
        points, owner = vertices.world(data)
        depth, out = scene.depth(points)
        penetration = float(depth.max()) if len(depth) else -np.inf
        if best is None or (pos_res + rot_res, penetration) < (best[1] + best[2], best[3]):
            best = (q.copy(), pos_res, rot_res, penetration)
        if pos_res < POSITION_TOL and rot_res < ROTATION_TOL and penetration < PENETRATION_TOL:
            return Stance(robot, q, targets, pos_res, rot_res, penetration, iteration)
        if iteration == max_iterations:
            break
        in_contact = np.isin(owner, contact_joints)
        pushed = np.flatnonzero(depth > np.where(in_contact, PUSH_DEPTH, -CLEARANCE))
        for j in np.unique(owner[pushed]):
            mine = pushed[owner[pushed] == j]
            Jj = pin.getJointJacobian(model, data, int(j), pin.LOCAL_WORLD_ALIGNED)
            r = points[mine] - data.oMi[int(j)].translation
            # a point moves by J_lin dq + w x r, and out . (w x r) = (r x out) . w
            rows.append(out[mine] @ Jj[:3] + np.cross(r, out[mine]) @ Jj[3:])
            errors.append(np.where(in_contact[mine], depth[mine], 0.5 * (depth[mine] + CLEARANCE)))
        J1 = np.vstack([np.atleast_2d(r) for r in rows])
        e1 = np.concatenate(errors)
        # the pull fades near the answer, so that the last steps are plain Gauss-Newton on level 1
        w = POSTURE_WEIGHT * min(1.0, (pos_res + rot_res) / FADE_RESIDUAL)
        secondary_J = [w * np.eye(model.nv)]
        secondary_e = [w * pin.difference(model, q, q_post)]
        if com_xy is not None:
            Jc = pin.jacobianCenterOfMass(model, data, q, False)
            secondary_J.insert(0, Jc[:2])
            secondary_e.insert(0, com_xy - data.com[0][:2])
        dq = _two_level_step(J1, e1, np.vstack(secondary_J), np.concatenate(secondary_e), q, lower, upper)
        q = pin.integrate(model, q, dq)
        q[7:] = np.clip(q[7:], lower, upper)

    q_best, pos_res, rot_res, penetration = best
    raise UnreachableStance(
        f"no stance puts {names} on {[p.on for p in placements]} in scene {scene.name!r}: after {max_iterations} iterations the best "
        f"has contact errors {pos_res * 1e3:.3g} mm / {rot_res * 1e3:.3g} mrad and penetration {max(penetration, 0.0) * 1e3:.3g} mm",
        position_residual=pos_res, rotation_residual=rot_res, penetration=max(penetration, 0.0), q=q_best,
    )


def _dls(J: np.ndarray, e: np.ndarray, damping: float) -> np.ndarray:
    """Argmin |J x - e|^2 + damping^2 |x|^2, via the rows' Gram matrix."""
    return J.T @ np.linalg.solve(J @ J.T + damping**2 * np.eye(len(J)), e)


def _two_level_step(J1, e1, J2, e2, q, lower, upper) -> np.ndarray:
    """One step: level 1 by damped least squares, level 2 in its null space.

    Joints that would cross a limit are locked at it and the step is recomputed without them.
    """
    nv = J1.shape[1]
    free = np.ones(nv, dtype=bool)
    for _ in range(4):
        mask = free.astype(float)
        A1 = J1 * mask
        # Levenberg-Marquardt-style damping: large far from the answer, vanishing near it
        damping = 1e-6 + 1e-2 * min(float(np.linalg.norm(e1)), 1.0)
        dq1 = _dls(A1, e1, damping)
        pinv = np.linalg.pinv(A1, rcond=1e-8)
        N = (np.eye(nv) - pinv @ A1) * mask
        dq = dq1 + N @ _dls(J2 @ N, e2 - J2 @ dq1, 1e-3)
        dq *= mask
        step = 1.0 / max(1.0, float(np.abs(dq).max()) / 0.3)  # no joint moves more than 0.3 rad a step
        dq *= step
        joints = q[7:] + dq[6:]
        crossing = np.flatnonzero((joints < lower - 1e-12) | (joints > upper + 1e-12))
        if crossing.size == 0:
            return dq
        free[6 + crossing] = False
    return dq
