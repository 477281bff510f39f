"""Closed-loop simulation in MuJoCo: the same controller, torque-controlled, on independent physics.

Every step the controller sees MuJoCo's state (mapped to Pinocchio's, `StateMap`) and returns
joint torques, which drive MuJoCo's motors; MuJoCo's soft contacts with Coulomb friction decide
what the robot does (`mujoco_model`). Nothing is welded: a foot can slip, a hand can slide off,
the robot can fall. Contact switches follow the plan's times as in the welded simulator; a surface
is *in contact* when MuJoCo reports a contact between its geom and the scene.

Logged each step, besides what the welded simulator logs (`SimulationLog`):
- **contact forces** MuJoCo computed, summed per surface into a wrench about the surface's origin
  at the phase's start and checked against that surface's cone (its corner pyramids, true μ);
- **slip**: per planned contact surface, the tangential drift (along the surface plane) of its
  origin since the step it first touched in this phase;
- **a fall**: a link other than a surface's leaning on the scene with more than `FALL_LOAD` of
  the weight, or the CoM more than `FALL_DISTANCE` from the motion's reference (the tracked
  motion's, also under an MPC: `Command.plan_reference`). A fall ends the run.
  The links the stance solver lets touch the scene next to a contact, the ones a surface's link
  carries (a hand's fingers) and the `robots.stance_problem.NEIGHBOUR_LINKS` before it (wrist
  and forearm, ankle and shin), never fall; nor does a lighter touch. Both are logged
  (`SimulationLog.grazes`). The stances do leave such links on the scene: MuJoCo's convex hulls
  of the meshes reach up to 0.6 mm beyond the vertices the IK keeps out (the wall top's left
  knee on the wall, the chimney's forearms on its walls, the fingers beside a hand on the wall top).
"""

from __future__ import annotations

import time

import numpy as np

from mcwcm.exceptions import InvalidArgument
from mcwcm.linalg import cross3
from mcwcm.robots.configuration import joint_names
from mcwcm.robots.stance_problem import ancestors, carried_joints

from ..control.torques import torque_limits
from .disturbances import StateFeed, perturb_mujoco, push_link
from .log import DT, FRAME_EVERY, SimulationLog
from .loop import LoopSetup, SimulationSpan
from .mujoco_model import TIMESTEP, build_model, link_of
from .progress import steps_with_progress
from .surface_cones import cone_margins, surface_cones
from .welded import SLIP_TOL, stop_reason

#: The CoM this far from its reference (metres) is a fall: the robot is no longer on the motion.
FALL_DISTANCE = 0.10
#: A link other than a surface's pressing on the scene with more than this share of the weight
#: is a fall: the robot leans on something the plan did not give it. A link grazing the scene
#: (the stances leave some within a millimetre) pushes with a few newtons at most.
FALL_LOAD = 0.1


def simulate_mujoco(loop: LoopSetup, span: SimulationSpan | None, progress, settings) -> SimulationLog:
    """Run the controller in MuJoCo (see the module docstring; `simulator.MuJoCo` runs this).

    Args:
        loop: The robot, the controller (a `WholeBodyController` or TSID's, with torques), the
            `MotionReference`, the contact sets per phase (true μ), the `Scene` the robot stands
            in, and optionally the WCMs (for the logged margin of the commanded wrench) and the
            phase names.
        span: How long, from which state (Pinocchio's coordinates; MuJoCo's solver starts cold
            there: its warm start is not kept), under which disturbances (pushes through
            `mj_applyFT`, the bodies' masses and inertias changed, the controller's noisy,
            delayed view); None: the whole plan from the first stance at rest, undisturbed.
        progress: Called with the fraction done, every 100 steps.
        settings: The `simulator.MuJoCo` value: its friction cone, friction scale and whether
            the motors are limited to the URDF's efforts (`MuJoCo()` for its defaults; given by
            the caller, since `simulator` imports this module).

    Returns:
        The `SimulationLog`; its `slip` is per step, `fell` None or (time, what touched or how far).
    """
    import mujoco

    span = span or SimulationSpan()
    robot, controller, reference, contact_sets, scene = loop.robot, loop.controller, loop.reference, loop.contact_sets, loop.scene
    wcms, disturbances, start = loop.wcms, span.disturbances, span.start
    if not getattr(controller, "torques", True):
        raise InvalidArgument("the simulation drives the motors: make the controller with torques=True")
    if abs(TIMESTEP - DT) > 1e-15:
        raise InvalidArgument(f"the MuJoCo step ({TIMESTEP}) must be the control period ({DT})")
    built = build_model(robot, scene, settings.motor_limits, settings.cone, settings.friction_scale)
    m, d, smap = built.model, built.data(), built.state_map
    perturb_mujoco(m, disturbances.model)
    feed = StateFeed(robot.model, disturbances.sensing, DT)
    truth = None if feed.exact else robot.model.createData()  # the true placements, when the controller's are not
    push_bodies = {p.body: _body_id(mujoco, m, push_link(robot, p)) for p in disturbances.pushes}
    geom_surface = {g: s for s, g in built.surface_geoms.items()}
    end_effectors = _carried_bodies(robot) | _neighbour_bodies(robot)
    scene_geoms = set(built.block_geoms.values())
    t_start, q0, v0 = (0.0, reference.stances[0].q.copy(), np.zeros(robot.nv)) if start is None else start
    smap.to_mujoco(np.asarray(q0, dtype=float), np.asarray(v0, dtype=float), d.qpos, d.qvel)
    mujoco.mj_forward(m, d)
    first = round(t_start / DT)
    steps = round((reference.duration if span.duration is None else span.duration) / DT) - first
    weight, limits = robot.weight, torque_limits(robot)
    log = SimulationLog(phase_names=list(loop.phase_names or map(str, range(len(contact_sets)))),
                        joint_names=joint_names(robot.model), simulator="mujoco")
    phase, cones, failed, anchors, origins = -1, {}, 0, {}, {}
    force = np.zeros(6)
    for i in steps_with_progress(steps, progress):
        t = (first + i) * DT
        q, v = smap.from_mujoco(d.qpos, d.qvel)
        t0 = time.perf_counter()
        command = controller.tick(t, *feed(q, v))
        tick_s = time.perf_counter() - t0
        placements = command.terms.placements  # every planned contact's, at the state the controller saw
        if truth is not None:
            placements = _placements(robot, truth, q, placements)
        if command.phase != phase:
            phase = command.phase
            origins = {s: placements[s][1].copy() for s in reference.contacts[phase]}
            cones = surface_cones(contact_sets[phase], origins)
            anchors = {}
            _log_arrivals(robot, reference, phase, placements, t, log)
        smap.controls(command.tau, d.ctrl)
        _apply_pushes(mujoco, m, d, disturbances.active_pushes(t), push_bodies)
        mujoco.mj_step(m, d)
        wrenches, touching, other = _contacts(mujoco, m, d, geom_surface, scene_geoms, origins, force)
        slip = _slip(placements, reference.contacts[phase], touching, anchors)
        log.slip.append(max(slip.values(), default=0.0))
        log.slip_surfaces.append(slip)
        margins = cone_margins({s: cones[s] for s in wrenches}, wrenches, weight)
        wcm_margin = np.inf if wcms is None else wcms[phase].at(command.terms.com).margin(command.wrench) / weight
        log.record(t, q, v, command, tick_s, margins, wcm_margin, np.abs(command.tau) / limits, SLIP_TOL,
                   com=None if truth is None and disturbances.model.none else np.array(d.subtree_com[0]))
        if i % FRAME_EVERY == 0:
            log.frames.append((t, q.copy(), {s: (origins[s], w[:3]) for s, w in wrenches.items() if s in origins}))
        failed = 0 if command.solved else failed + 1
        drift = float(np.linalg.norm(log.com[-1] - command.plan_reference.com))
        log.grazes.append(max(other.values(), default=0.0) / weight)
        leaning = {b: f for b, f in other.items() if f > FALL_LOAD * weight and b not in end_effectors}
        if leaning:
            log.fell = (t, ", ".join(f"{b} leans on the scene with {f:.0f} N" for b, f in sorted(leaning.items())))
        elif drift > FALL_DISTANCE:
            log.fell = (t, f"the CoM is {drift * 1e3:.0f} mm from its reference")
        reason = log.fell[1] if log.fell else stop_reason(d.qpos, d.qvel, failed, span.max_failed_ticks, command, log)
        if reason is not None:
            log.stopped = (t, reason)
            break
    log.arrays()
    return log


def _body_id(mujoco, m, name: str) -> int:
    """MuJoCo's id of the body (URDF link) `name`. Raises InvalidArgument, naming it, if none."""
    body = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, name)
    if body < 0:
        raise InvalidArgument(f"push.body: the robot has no link {name!r}")
    return int(body)


def _apply_pushes(mujoco, m, d, pushes, bodies: dict) -> None:
    """This step's pushes as generalised forces (`qfrc_applied`), each at its body's frame origin."""
    d.qfrc_applied[:] = 0.0
    if not pushes:
        return
    mujoco.mj_kinematics(m, d)  # the bodies' frames at this step's state (mj_step left the last one's)
    for push in pushes:
        b = bodies[push.body]
        mujoco.mj_applyFT(m, d, np.asarray(push.force, dtype=float), np.zeros(3), d.xpos[b].copy(), b, d.qfrc_applied)


def _placements(robot, data, q: np.ndarray, seen: dict) -> dict:
    """The true placements of the surfaces in `seen` (surface -> (R, p)) at the simulated q."""
    import pinocchio as pin

    pin.framesForwardKinematics(robot.model, data, q)
    out = {}
    for s in seen:
        M = data.oMf[robot.frame_id(s)]
        out[s] = (M.rotation.copy(), M.translation.copy())
    return out


def _contacts(mujoco, m, d, geom_surface: dict, scene_geoms: set, origins: dict, force: np.ndarray):
    """This step's contacts, as (surface wrenches, surfaces touching, other links touching).

    Surface -> wrench on the robot about its origin (world axes); the set of surfaces MuJoCo sees
    touching; other link -> the magnitude of its contact force, N.
    """
    wrenches: dict = {}
    touching, other = set(), {}
    for i in range(d.ncon):
        c = d.contact[i]
        g1, g2 = int(c.geom1), int(c.geom2)
        if g1 in scene_geoms:
            robot_geom, sign = g2, 1.0  # MuJoCo's force acts on geom2 along the normal, which points from geom1 to geom2
        elif g2 in scene_geoms:
            robot_geom, sign = g1, -1.0
        else:
            continue
        mujoco.mj_contactForce(m, d, i, force)
        f = sign * (c.frame.reshape(3, 3).T @ force[:3])  # world frame, on the robot
        surface = geom_surface.get(robot_geom)
        if surface is None:
            body = m.body(m.geom_bodyid[robot_geom]).name
            other[body] = other.get(body, 0.0) + float(np.linalg.norm(f))
            continue
        touching.add(surface)
        origin = origins.get(surface)
        if origin is None:  # a surface the phase does not plan: its touch is logged, not checked
            continue
        w = wrenches.setdefault(surface, np.zeros(6))
        w[:3] += f
        w[3:] += cross3(c.pos - origin, f)
    return wrenches, touching, other


def _surface_joints(robot) -> list[int]:
    """The joints that carry the robot's surfaces (Pinocchio's indices)."""
    return sorted({int(robot.model.frames[robot.frame_id(s.frame)].parentJoint) for s in robot.surfaces.values()})


def _carried_bodies(robot) -> set:
    """The links a surface's link carries (a hand's fingers), as the stance solver counts them."""
    return {link_of(robot.model, j) for j in carried_joints(robot.model, _surface_joints(robot))}


def _neighbour_bodies(robot) -> set:
    """The `NEIGHBOUR_LINKS` links before each surface's link, as the stance solver counts them."""
    return {link_of(robot.model, j) for j in ancestors(robot.model, _surface_joints(robot))}


def _slip(placements: dict, planned, touching: set, anchors: dict) -> dict:
    """Planned surface in contact -> its tangential drift (m) since it first touched in this phase.

    `placements`: surface -> (rotation, position), world frame, at this step's state.
    """
    out = {}
    for s in planned:
        if s not in touching:
            continue
        R, p = placements[s]
        anchor = anchors.setdefault(s, p.copy())
        d = p - anchor
        n = R[:, 2]
        out[s] = float(np.linalg.norm(d - (d @ n) * n))
    return out


def _log_arrivals(robot, reference, k: int, placements: dict, t: float, log: SimulationLog) -> None:
    """At a phase start: how far each arriving surface is from where stance k puts it."""
    if k == 0:
        return
    for s in reference.contacts[k]:
        if s in reference.contacts[k - 1]:
            continue
        target = robot.frame_placement(reference.stances[k].q, s)[1]
        log.arrivals.append({"time": t, "surface": s, "position_error": float(np.linalg.norm(placements[s][1] - target)),
                             "speed": None})
