"""The motion rehearsed before it is run: the controller's tasks on a kinematic robot that keeps out of the scene.

The whole-body controller tracks references: the planned CoM, a posture, the base orientation,
paths for the swinging limbs. Interpolated between stances, they know nothing of the scene, and a
robot that follows them closely walks its thighs into the incline and sweeps its arms through the
walls (a welded simulator cannot see that; MuJoCo does, and the robot falls). The rehearsal makes
references that are free of the scene and that the controller can follow: it runs the same kind
of tasks as the controller, on q̈, for a robot without dynamics, with the scene as constraints,
and integrates the answer (`dt`, semi-implicit Euler). Each tick:

    minimise   Σ w |A q̈ - b|² + ε|q̈|²       CoM on the plan, base and posture on `KnotPostures`,
                                             each swinging surface on its `SwingPath` (PD, feed-forward)
    subject to J_s q̈ + J̇_s v = -Kp e_s - Kd J_s v     every contact, held on its stance's pose
               q̈_min <= q̈_j <= q̈_max                 the controller's joint bounds, braking earlier (`BrakingLimits`)
               C q̈ >= d                                the scene (`SceneClearance`)

The first three lines are the controller's own (`cost_and_constraints` with the controller's
task classes, `RehearsalSettings.tasks`), for a `Reference` made each tick from the plan, the
postures and the swing paths, its anchors the stances' contact poses.

quadprog (exact, dual active set) solves it. Where the scene rows cannot all hold with the rest,
they get a slack each (weight `slack_weight`), and the tick is counted in `Rehearsal.softened`.

What comes out (`Rehearsal`) is q, v, q̈ at every tick: a smooth motion (q̈ within the joint
bounds) inside the joint limits, whose links keep `clearance` out of the blocks, whose swinging
surfaces land on their targets, and whose CoM follows the plan as closely as the contacts, the
limits and the scene allow (how closely: `com_deviation_m`). `RehearsedReference` feeds it to the
controller.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mcwcm.exceptions import SolverError
from mcwcm.robots.mesh_vertices import mesh_vertices
from mcwcm.robots.stance_problem import carried_joints

from ...solvers import INFINITY, Problem, active_set_solve
from ..acceleration_problem import cost_and_constraints
from ..dynamics_terms import dynamics_terms
from ..limits import BrakingLimits
from ..motion_reference import FrameReference, MotionReference, Reference
from ..tasks import TaskSettings
from ..tasks.task_cost import TaskCost
from .knot_postures import KnotPostures
from .scene_clearance import SceneClearance
from .swing_path import SwingPath

#: Weight of the contact rows where they must leave the constraints for the cost (a tick whose
#: contacts and joint bounds contradict each other): far above every task.
CONTACT_PENALTY = 1e6


@dataclass(frozen=True)
class RehearsalSettings:
    """What the rehearsal asks (see the module docstring); the defaults are the measured runs'.

    Attributes:
        dt: Seconds per tick (5 ms: a hundred ticks for the shortest swing leg).
        clearance: Metres every link not next to a contact keeps out of the blocks: MuJoCo
            collides convex hulls, which a block's edge can enter between vertices (0.6 mm seen),
            and the controller tracks within a few millimetres.
        band: Metres beyond its limit within which a vertex gets a row: at `clearance_gains` a
            vertex 4 cm out approaching at 1 m/s is stopped in time.
        weights: (CoM, base, posture, swing) per unit squared residual (m s⁻², rad s⁻²). The CoM
            first: it is what the WCM plan guarantees; the posture last: it only chooses among
            the configurations that meet the rest.
        landing_weight: The swing weight's factor while a surface lands: it must arrive.
        task_gains: (Kp s⁻², Kd s⁻¹) of every task.
        contact_gains: (Kp, Kd) holding each contact on its stance's pose.
        clearance_gains: (Kp, Kd) of the scene rows (critically damped at 20 rad/s).
        acceleration_limit: rad s⁻², half the controller's `ACCELERATION_LIMIT`: the controller
            keeps the other half for its feedback.
        slack_weight: Weight of a scene row's slack where the rows cannot all hold.
        regularization: ε.
    """

    dt: float = 5e-3
    clearance: float = 0.01
    band: float = 0.04
    weights: tuple[float, float, float, float] = (100.0, 1.0, 0.1, 10.0)
    landing_weight: float = 10.0
    task_gains: tuple[float, float] = (100.0, 20.0)
    contact_gains: tuple[float, float] = (100.0, 20.0)
    clearance_gains: tuple[float, float] = (400.0, 40.0)
    acceleration_limit: float = 30.0
    slack_weight: float = 1e3
    regularization: float = 1e-6

    def tasks(self, landing: bool = False) -> TaskSettings:
        """The controller's `TaskSettings` with these gains and weights (no angular momentum task)."""
        w_com, w_base, w_posture, w_swing = self.weights
        g = self.task_gains
        return TaskSettings(com_gains=g, posture_gains=g, base_gains=g, swing_gains=g, contact_gains=self.contact_gains,
                            weights=(("com", w_com), ("angular_momentum", 0.0), ("posture", w_posture), ("base", w_base),
                                     ("swing", w_swing * (self.landing_weight if landing else 1.0))),
                            regularization=self.regularization)


@dataclass(frozen=True, eq=False)
class Rehearsal:
    """The rehearsed motion, tick by tick.

    Attributes:
        times: Shape (T + 1,), seconds, `dt` apart. q, v, a: Shape (T + 1, nq), (T + 1, nv) twice:
            the state and the q̈ applied from it (the last q̈ zero).
        dt: Seconds.
        softened: Ticks at which the scene rows needed slack.
        contacts_softened: Ticks at which the contacts went into the cost (`CONTACT_PENALTY`).
        arrivals: Per swing, {"phase", "surface", "position_error_m", "rotation_error_rad"} at the
            end of its phase, against its target.
        com_deviation_m: Per phase, the largest |c - c_plan|, metres.
    """

    times: np.ndarray
    q: np.ndarray
    v: np.ndarray
    a: np.ndarray
    dt: float
    softened: int
    contacts_softened: int
    arrivals: list
    com_deviation_m: list

    def state(self, t: float) -> tuple[int, float]:
        """The tick at or before t and the time since it (t clipped into the motion)."""
        i = int(min(max(np.floor(t / self.dt + 1e-9), 0), len(self.times) - 2))
        return i, float(t - self.times[i])


def rehearse(robot, scene, stances, plan, postures: KnotPostures, settings: RehearsalSettings | None = None) -> Rehearsal:
    """Rehearse the motion along `plan` from the first stance at rest (see the module docstring).

    Args:
        robot: The robot.
        scene: The `Scene`.
        stances: Per phase, its stance.
        plan: The CoM `Plan`.
        postures: `KnotPostures` along the same plan.
        settings: `RehearsalSettings`.

    Raises:
        SolverError: A tick's QP has no answer even with its contacts and the scene in the cost.
    """
    import pinocchio as pin

    cfg = settings or RehearsalSettings()
    model, data = robot.model, robot.data
    guide = MotionReference(robot, stances, plan)  # the phases' contacts, swings and normals
    clearance = SceneClearance(robot, scene, cfg.clearance, cfg.band, cfg.clearance_gains)
    limits = BrakingLimits(robot, cfg.acceleration_limit)
    tasks, landing_tasks = TaskCost(cfg.tasks().tasks(robot.mass)), TaskCost(cfg.tasks(landing=True).tasks(robot.mass))
    carriers = {s: int(model.frames[robot.frame_id(s)].parentJoint) for s in robot.surfaces}
    starts = guide.starts
    n = round(guide.duration / cfg.dt)
    q, v = stances[0].q.copy(), np.zeros(model.nv)
    qs, vs, accs = [], [], []
    softened = contacts_softened = 0
    arrivals, deviation = [], [0.0] * len(stances)
    phase, paths, targets = -1, {}, {}
    for i in range(n):
        t = i * cfg.dt
        k = guide.phase_at(t)
        if k != phase:
            if phase >= 0:
                arrivals += _arrivals(pin, robot, q, phase, paths)
            phase = k
            targets = {s: robot.frame_placement(stances[k].q, s) for s in guide.contacts[k]}
            paths = _swing_paths(pin, robot, guide, stances, k, q, float(plan.durations[k]), cfg.clearance)
            clearance.set_phase(sorted({carriers[s] for s in guide.contacts[k]}), sorted({carriers[s] for s in paths}))
        s_phase = (t - starts[k]) / (starts[k + 1] - starts[k])
        landing = any(s_phase > p.landing_start for p in paths.values())
        ref = _reference(plan, postures, paths, guide.contacts[k], targets, k, t, s_phase)
        terms = dynamics_terms(robot, q, v, list(ref.contacts) + list(paths))  # leaves data at (q, v, q̈ = 0), Jacobians
        H, g, A_eq, b_eq, lower, upper = cost_and_constraints(landing_tasks if landing else tasks, cfg.regularization, limits,
                                                              terms, ref.contacts, ref, cfg.dt, cfg.contact_gains)
        C, d = clearance.rows(data, landing=landing)
        a = _solve(H, g, A_eq, b_eq, C, d, lower, upper)
        if a is None:
            softened += 1
            a = _solve_with_slack(H, g, A_eq, b_eq, C, d, lower, upper, cfg.slack_weight)
        if a is None:  # the contacts and the joint bounds contradict each other: hold the contacts in the cost
            contacts_softened += 1
            a = _solve(H + CONTACT_PENALTY * A_eq.T @ A_eq, g - CONTACT_PENALTY * A_eq.T @ b_eq, A_eq[:0], b_eq[:0], C[:0],
                       d[:0], lower, upper)
        if a is None:
            raise SolverError(f"the rehearsal's QP has no answer at t = {t:.3f} s (phase {k + 1}), even with its contacts "
                              "and the scene in the cost", solver="quadprog")
        deviation[k] = max(deviation[k], float(np.linalg.norm(terms.com - ref.com)))
        qs.append(q.copy())
        vs.append(v.copy())
        accs.append(a)
        q = pin.integrate(model, q, (v + 0.5 * cfg.dt * a) * cfg.dt)
        v = v + cfg.dt * a
    arrivals += _arrivals(pin, robot, q, phase, paths)
    qs.append(q)
    vs.append(v)
    accs.append(np.zeros(model.nv))
    return Rehearsal(cfg.dt * np.arange(n + 1), np.array(qs), np.array(vs), np.array(accs), cfg.dt, softened,
                     contacts_softened, arrivals, deviation)


def _reference(plan, postures: KnotPostures, paths: dict, contacts, targets: dict, k: int, t: float,
               s_phase: float) -> Reference:
    """The tick's `Reference`: the plan's CoM, the knot postures, the swing paths, the stances' contact poses."""
    c, c_dot, c_ddot, l_dot = plan.sample(t)
    q, v, a, R, w, dw = postures.at(k, t)
    base = FrameReference(R, np.zeros(3), np.concatenate([np.zeros(3), w]), np.concatenate([np.zeros(3), dw]))
    return Reference(k, c, c_dot, c_ddot, l_dot, q, v, a, base, {s: p.at(s_phase) for s, p in paths.items()}, contacts,
                     targets)


def _swing_paths(pin, robot, guide, stances, k: int, q: np.ndarray, duration: float, clearance: float) -> dict:
    """Phase k's `SwingPath` per swinging surface, from where it is at q (`clearance`: metres the links keep out)."""
    paths = {}
    for s in guide.swing_surfaces(k):
        left = guide.normals[k - 1].get(s) if k > 0 else None
        face = next(t.scene_surface for t in stances[k + 1].targets if t.surface.name == s)
        start = _placement(pin, robot, q, s)
        reach = _reach(robot, s, start[1], face.normal) + clearance  # on the kinematics `_placement` left at q
        paths[s] = SwingPath.between(start, robot.frame_placement(stances[k + 1].q, s), guide.normals[k + 1][s], duration,
                                     left, face=face, reach=reach)
    return paths


def _reach(robot, surface: str, origin: np.ndarray, normal: np.ndarray) -> float:
    """How far the link carrying `surface` (and what it carries) extends from `origin` across `normal`, metres.

    Its mesh vertices where the robot's data last put them (`_placement` updated the kinematics).
    """
    model = robot.model
    joint = int(model.frames[robot.frame_id(surface)].parentJoint)
    points, owner = mesh_vertices(robot).world(robot.data)
    mine = points[np.isin(owner, sorted({joint} | carried_joints(model, [joint])))] - origin
    across = mine - np.outer(mine @ normal, normal)
    return float(np.linalg.norm(across, axis=1).max(initial=0.0))


def _placement(pin, robot, q: np.ndarray, frame: str) -> tuple[np.ndarray, np.ndarray]:
    """A frame's (rotation, position) at q, which may sit a hair beyond a joint limit (no check)."""
    pin.framesForwardKinematics(robot.model, robot.data, q)
    M = robot.data.oMf[robot.frame_id(frame)]
    return M.rotation.copy(), M.translation.copy()


def _arrivals(pin, robot, q, k: int, paths: dict) -> list:
    out = []
    for s, path in paths.items():
        R, p = _placement(pin, robot, q, s)
        out.append({"phase": k, "surface": s, "position_error_m": float(np.linalg.norm(p - path.via[-1])),
                    "rotation_error_rad": float(np.linalg.norm(pin.log3(path.target_rotation.T @ R)))})
    return out


def _solve(H, g, A_eq, b_eq, C, d, lower, upper) -> np.ndarray | None:
    """The argmin of ½xᵀHx + gᵀx s.t. A_eq x = b_eq, C x >= d, lower <= x <= upper, or None (`active_set_solve`)."""
    answer = active_set_solve(Problem(H, g, A_eq, b_eq, C, d, l_box=lower, u_box=upper))
    return answer.x if answer.solved else None


def _solve_with_slack(H, g, A_eq, b_eq, C, d, lower, upper, weight: float) -> np.ndarray | None:
    """As `_solve`, with C x + σ >= d, σ >= 0 and weight |σ|² in the cost: q̈ only is returned."""
    n, m = H.shape[0], C.shape[0]
    if m == 0:
        return None
    Hs = np.zeros((n + m, n + m))
    Hs[:n, :n] = H
    Hs[n:, n:] = weight * np.eye(m)
    Cs = np.vstack([np.hstack([C, np.eye(m)]), np.hstack([np.zeros((m, n)), np.eye(m)])])
    x = _solve(Hs, np.concatenate([g, np.zeros(m)]), np.hstack([A_eq, np.zeros((A_eq.shape[0], m))]), b_eq, Cs,
               np.concatenate([d, np.zeros(m)]), np.concatenate([lower, np.full(m, -INFINITY)]),
               np.concatenate([upper, np.full(m, INFINITY)]))
    return None if x is None else x[:n]
