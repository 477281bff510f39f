"""The stance whose CoM is nearest a wanted point: how a planner asks whether a CoM is reachable.

`solve_stance` meets the contacts and then brings the CoM to a `com_target` within `COM_TOL`, or
refuses it. A planner asking whether a CoM is reachable wants more: the nearest stance when it
is not, and how far it is. Here `com_approach.approach` descends on the contact error plus the
CoM distance, and an unreachable c* gives the nearest stance this descent finds, whose distance
to c* is then the CoM's reach error. The search is local: from a far start it may stop at
a worse stance than exists, so a planner checks a trajectory knot by knot, each knot starting
from the last one's answer (`controllers.planning.reachability`).
"""

from __future__ import annotations

import numpy as np

from mcwcm.exceptions import InvalidArgument

from .com_approach import NEAREST_ITERATIONS
from .placement import Placement
from .robot import Robot
from .scene import Scene
from .stance import Stance, approached
from .stance_problem import LIMIT_MARGIN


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
    return approached(robot, scene, placements, target, q_start, q_posture, max_iterations, limit_margin)
