"""The stance whose CoM is nearest a wanted point: how a planner asks whether a CoM is reachable.

`solve_stance` meets the contacts and serves a CoM target only as well as the contacts' null
space happens to allow on the way; its merit is the contact error alone, so once the contacts are
met nothing makes the CoM keep approaching its target. Here the CoM distance is part of the merit:

    merit(q) = |contact error| + VIOLATION_WEIGHT × clearance violation + REACH_WEIGHT |c(q) - c*|

and a step is taken only if it lowers it (the same two-level step and trust region). This is an
exact penalty: at its minimum the contacts are met exactly, as long as breaking a contact by δ
cannot bring the CoM closer by more than δ / REACH_WEIGHT, and the CoM is as near c* as the
contacts, joint limits and clearances allow from where the search started. A reachable c* is met
to rounding (about 1e-16 m); an unreachable one gives the nearest stance this descent finds, whose
distance to c* is then the CoM's reach error. The search is local: from a far start it may stop at
a worse stance than exists, so a planner checks a trajectory knot by knot, each knot starting
from the last one's answer (`controllers.planning.reachability`).
"""

from __future__ import annotations

import math

import numpy as np

from mcwcm.exceptions import InvalidArgument

from .placement import Placement
from .robot import Robot
from .scene import Scene
from .stance import MAX_STEP, MIN_STEP, Stance, _stance, met, solve_stance, stance_problem
from .stance_problem import LIMIT_MARGIN, Iterate

#: Metres of contact error one metre of CoM distance is worth in the merit. Breaking a contact by
#: δ moves the robot's CoM by at most about δ (the whole body shifted with it), so the merit's
#: minimum keeps the contacts exact with a factor 10 to spare.
REACH_WEIGHT = 0.1
#: With the contacts met, a step that lowers the merit by less than this has converged, metres:
#: the CoM then moves by less than 1e-9 m per step (the reach error is wanted to a micrometre).
STATIONARY = 1e-10
#: Iterations before giving up: a reachable target a few centimetres away takes 5-60.
NEAREST_ITERATIONS = 300


def nearest_stance(robot: Robot, scene: Scene, placements: list[Placement], com_target, q_start=None, q_posture=None,
                   max_iterations: int = NEAREST_ITERATIONS, limit_margin: float = LIMIT_MARGIN) -> Stance:
    """The stance on these placements with its CoM nearest `com_target` (see the module docstring).

    Args:
        robot: The robot.
        scene: The scene (its blocks kept clear of the robot).
        placements: The contacts, as `solve_stance`'s.
        com_target: Shape (3,) or (2,): the wanted CoM, world frame, metres (x-y only: its
            height is free).
        q_start: Shape (nq,): where the search starts (default: the robot's reference).
        q_posture: Shape (nq,): the posture level 2 pulls towards (default: q_start).
        max_iterations: Iteration budget.
        limit_margin: How far inside its limits each joint is kept, radians (as `solve_stance`'s).

    Returns:
        The stance (contacts met to `POSITION_TOL` and `ORIENTATION_TOL`, no penetration beyond
        `PENETRATION_TOL`); `robot.com(stance.q)` is where its CoM got to.

    Raises:
        InvalidArgument: `com_target` is not 2 or 3 finite coordinates.
        UnreachableStance: No stance meeting the contacts was found at all (the descent stalled
            with them open, and `solve_stance` from there could not close them).
    """
    target = np.asarray(com_target, dtype=float).reshape(-1)
    if target.shape not in ((2,), (3,)) or not np.isfinite(target).all():
        raise InvalidArgument(f"com_target must be 2 or 3 finite coordinates, got {com_target!r}")
    problem, state = stance_problem(robot, scene, placements, q_start, q_posture, target, limit_margin)

    def merit(s: Iterate) -> float:
        return s.merit + REACH_WEIGHT * float(np.linalg.norm(robot.com(s.q)[: len(target)] - target))

    value, radius, iteration = merit(state), MAX_STEP, 0
    while iteration < max_iterations and radius >= MIN_STEP:
        iteration += 1
        trial = problem.trial(state, radius)
        trial_value = merit(trial)
        if trial_value > value:  # a trust region: a step that makes things worse is retried shorter
            radius /= 4.0
            continue
        settled = met(state) and met(trial) and value - trial_value < STATIONARY
        state, value, radius = trial, trial_value, min(MAX_STEP, 2.0 * radius)
        if settled:
            break
    if not met(state):  # the descent stalled with the contacts open: close them where the CoM got to
        return solve_stance(robot, scene, placements, q_start=state.q, com_target=robot.com(state.q), q_posture=problem.q_posture,
                            max_iterations=max_iterations, limit_margin=limit_margin, com_tolerance=math.inf)
    return _stance(problem, state, iteration)
