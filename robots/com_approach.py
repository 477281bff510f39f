"""The descent that brings a stance's CoM to a wanted point, its contacts kept: `approach`.

`solve_stance`'s own merit is the contact error alone, so once the contacts are met nothing makes
the CoM keep approaching its target. Here the CoM distance is part of the merit:

    merit(q) = |contact error| + VIOLATION_WEIGHT × clearance violation + REACH_WEIGHT |c(q) - c*|

and a step is taken only if it lowers it (the same two-level step and trust region as
`solve_stance`). This is an exact penalty: at its minimum the contacts are met exactly, as long as
breaking a contact by δ cannot bring the CoM closer by more than δ / REACH_WEIGHT, and the CoM is
as near c* as the contacts, joint limits and clearances allow from where the search started. A
reachable c* is met to rounding (about 1e-16 m). The search is local: from a far start it may
stop at a worse stance than exists.

`solve_stance` uses it to meet a `com_target`; `nearest_stance` to measure how far a CoM is out
of reach.
"""

from __future__ import annotations

import numpy as np

from .stance_problem import MAX_STEP, MIN_STEP, Iterate, StanceProblem, met

#: Metres of contact error one metre of CoM distance is worth in the merit. Breaking a contact by
#: δ moves the robot's CoM by at most about δ (the whole body shifted with it), so the merit's
#: minimum keeps the contacts exact with a factor 10 to spare.
REACH_WEIGHT = 0.1
#: With the contacts met, a step that lowers the merit by less than this has converged, metres:
#: the CoM then moves by less than 1e-9 m per step (the reach error is wanted to a micrometre).
STATIONARY = 1e-10
#: Iterations before giving up: a reachable target a few centimetres away takes 5-60.
NEAREST_ITERATIONS = 300


def approach(problem: StanceProblem, state: Iterate, target: np.ndarray,
             max_iterations: int = NEAREST_ITERATIONS) -> tuple[Iterate, int]:
    """Descend from `state` on the merit above: (the last iterate, the iterations used).

    Args:
        problem: The stance's IK problem (its level 2 pulls the CoM to `target` too).
        state: Where the descent starts (`problem.measure`).
        target: Shape (2,) or (3,): the wanted CoM, world frame, metres (x-y only: its height free).
        max_iterations: Iteration budget.

    The last iterate may have its contacts open when the descent stalled (`met` says).
    """
    com = problem.robot.com

    def merit(s: Iterate) -> float:
        return s.merit + REACH_WEIGHT * float(np.linalg.norm(com(s.q)[: len(target)] - target))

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
    return state, iteration
