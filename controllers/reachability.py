"""Where the planner lets the CoM go in each phase: a box around the phase's stance CoM.

Each phase's box spans its own stance's CoM and the points halfway to the neighbouring phases'
stance CoMs (where the plan switches phases), inflated by `MARGIN` horizontally and `HEIGHT_SPAN`
vertically. It is a kinematic estimate from the IK stances, not a proven reachable set: IK found
the robot with the phase's contacts at the stance's CoM, and the box keeps the plan within a few
centimetres of the straight path between such stances. (Probing the reach by IK, pulling the CoM
away from each stance with the contacts kept, moved it only 1-3 cm on the wall-top stances and
took 20 s, too little and too slow to plan with; `tests/test_planner.py` checks sampled plan
points by IK instead.)
"""

from __future__ import annotations

import numpy as np

#: Horizontal inflation of each box, metres.
MARGIN = 0.05
#: Vertical inflation, metres.
HEIGHT_SPAN = 0.05


def com_regions(stance_coms) -> list[np.ndarray]:
    """Per phase, Shape (2, 3): the lower and upper corner of its CoM box (world frame, metres).

    Args:
        stance_coms: Shape (P, 3): each phase's stance CoM.
    """
    coms = np.asarray(stance_coms, dtype=float)
    inflate = np.array([MARGIN, MARGIN, HEIGHT_SPAN])
    regions = []
    for p in range(len(coms)):
        points = [coms[p]]
        if p > 0:
            points.append(0.5 * (coms[p - 1] + coms[p]))
        if p < len(coms) - 1:
            points.append(0.5 * (coms[p] + coms[p + 1]))
        points = np.array(points)
        regions.append(np.vstack([points.min(axis=0) - inflate, points.max(axis=0) + inflate]))
    return regions
