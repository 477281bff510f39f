"""Where the planner lets the CoM go in each phase: a box spanned by IK stances.

For each switch between two phases, IK finds a stance with **both** phases' contacts (the moment
a limb is placed or lifted): its CoM is a point the robot can hold with either set. A phase's
box is the bounding box of its own stance's CoM and the CoMs of the switch stances at its two
ends, inflated by `MARGIN` (and by `HEIGHT_SPAN` vertically). Where IK finds no switch stance,
the point halfway between the two phases' stance CoMs stands in for it, and the problem says so.

The box is an estimate: IK reached its defining points, not every point inside. `ik_check` asks
IK, after planning, for stances at sampled knots with the planned CoM, and says how close it got.
"""

from __future__ import annotations

import numpy as np

#: Horizontal inflation of each box, metres.
MARGIN = 0.02
#: Vertical inflation, metres.
HEIGHT_SPAN = 0.02


def switch_placements(stance_a, phase_a, phase_b) -> list:
    """Both phases' placements: phase_b's, and phase_a's on the surfaces phase_b leaves free."""
    b_surfaces = {p.surface for p in phase_b.placements}
    kept = [p for p in stance_a.as_met(phase_a.placements) if p.surface not in b_surfaces]
    return kept + list(phase_b.placements)


def switch_stances(robot, scene, phases, stances) -> list:
    """Per switch (P - 1 of them), the IK stance with both phases' contacts, or None."""
    from mcwcm.exceptions import UnreachableStance
    from mcwcm.robots.stance import solve_stance

    out = []
    for p in range(len(phases) - 1):
        try:
            out.append(solve_stance(robot, scene, switch_placements(stances[p], phases[p], phases[p + 1]),
                                    q_start=stances[p].q, max_iterations=300))
        except UnreachableStance:
            out.append(None)
    return out


def com_regions(stance_coms, switch_coms) -> list[np.ndarray]:
    """Per phase, Shape (2, 3): the lower and upper corner of its CoM box (world frame, metres).

    Args:
        stance_coms: Shape (P, 3): each phase's stance CoM.
        switch_coms: P - 1 entries, Shape (3,) or None: the switch stances' CoMs.
    """
    coms = np.asarray(stance_coms, dtype=float)
    ends = [0.5 * (coms[p] + coms[p + 1]) if c is None else np.asarray(c, dtype=float) for p, c in enumerate(switch_coms)]
    inflate = np.array([MARGIN, MARGIN, HEIGHT_SPAN])
    regions = []
    for p in range(len(coms)):
        points = np.array([coms[p]] + ([ends[p - 1]] if p > 0 else []) + ([ends[p]] if p < len(coms) - 1 else []))
        regions.append(np.vstack([points.min(axis=0) - inflate, points.max(axis=0) + inflate]))
    return regions


def ik_check(robot, scene, phases, stances, plan, knots, iterations: int = 150) -> list[dict]:
    """For each knot, IK with its phase's contacts pulling the CoM to the planned one.

    Returns:
        Per knot: ``{"knot", "phase", "com_error_m"}``: how far the CoM of the nearest stance IK
        found (contacts met to the stance tolerances) is from the plan's; None where IK found none.
    """
    from mcwcm.exceptions import UnreachableStance
    from mcwcm.robots.stance import solve_stance

    out = []
    for k in knots:
        p = int(plan.phase_of_knot[k])
        start = stances[p]
        try:
            st = solve_stance(robot, scene, start.as_met(phases[p].placements), q_start=start.q, com_target=plan.com[k],
                              max_iterations=2 * iterations, min_iterations=iterations)
            error = float(np.linalg.norm(st.com - plan.com[k]))
        except UnreachableStance:
            error = None
        out.append({"knot": int(k), "phase": p, "com_error_m": error})
    return out
