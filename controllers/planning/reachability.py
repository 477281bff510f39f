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

from dataclasses import dataclass

import numpy as np

#: Horizontal inflation of each box, metres.
MARGIN = 0.02
#: Vertical inflation, metres.
HEIGHT_SPAN = 0.02
#: A knot IK meets to this, metres, is reached (the nearest stance's CoM is then exact to rounding).
EXACT = 1e-6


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
                                    q_start=stances[p].q, max_iterations=300,
                                    limit_margin=min(phases[p].joint_margin, phases[p + 1].joint_margin)))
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


@dataclass(frozen=True)
class KnotReach:
    """How near IK gets a knot's CoM with its phase's contacts.

    Attributes:
        knot: The knot's index. phase: Its phase.
        error_m: Distance from the plan's CoM to the nearest stance's, metres (None: IK met the
            contacts nowhere).
        reached: Shape (3,) or None: that stance's CoM, world frame.
        q: Shape (nq,) or None: that stance.
    """

    knot: int
    phase: int
    error_m: float | None
    reached: np.ndarray | None
    q: np.ndarray | None


def knot_reach(robot, scene, placements, plan, k: int, phase: int, q_start, q_posture, limit_margin: float | None = None) -> KnotReach:
    """Knot k's nearest stance to its CoM on `placements` (`nearest_stance` from `q_start`, pulled to `q_posture`).

    `limit_margin`: the phase's (`ScenarioPhase.joint_margin`; None: the stance solver's default).
    """
    from mcwcm.exceptions import UnreachableStance
    from mcwcm.robots.nearest_stance import nearest_stance

    try:
        extra = {} if limit_margin is None else {"limit_margin": limit_margin}
        st = nearest_stance(robot, scene, placements, plan.com[k], q_start=q_start, q_posture=q_posture, **extra)
    except UnreachableStance:
        return KnotReach(int(k), phase, None, None, None)
    return KnotReach(int(k), phase, float(np.linalg.norm(st.com - plan.com[k])), st.com, st.q)


def reach_check(robot, scene, phases, stances, plan, knots=None) -> list[KnotReach]:
    """Per knot (all, or `knots` in the order given), the nearest stance to its CoM (`knot_reach`).

    The search is local, so it follows the plan: each knot starts from the answer of the knot
    checked before it in the same phase (a few millimetres away), the first from the phase's
    stance; a knot not met to `EXACT` from there is tried again from the stance, and the nearer
    answer counts. About 0.1 s per knot on Talos.
    """
    def nearest(p, k, q0):
        return knot_reach(robot, scene, stances[p].as_met(phases[p].placements), plan, k, p, q0, stances[p].q,
                          phases[p].joint_margin)

    out, last = [], {}
    for k in range(len(plan.times)) if knots is None else knots:
        p = int(plan.phase_of_knot[k])
        r = nearest(p, k, last.get(p, stances[p].q))
        if (r.error_m is None or r.error_m > EXACT) and p in last:
            again = nearest(p, k, stances[p].q)
            if again.error_m is not None and (r.error_m is None or again.error_m < r.error_m):
                r = again
        if r.q is not None:
            last[p] = r.q
        out.append(r)
    return out


def reach_cuts(checks: list[KnotReach], plan, tol: float) -> dict[int, list[np.ndarray]]:
    """Per phase, a half-space n·c <= b (Shape (4,): n, b) for each knot IK missed by more than `tol`.

    The plane passes through the nearest stance's CoM r, normal to the miss n = (c - r) / |c - r|:
    the CoM set IK reaches lies on r's side of it where that set is convex about r (the nearest
    point of a convex set separates it from any point outside). Knots IK met nowhere get no cut.
    """
    cuts: dict[int, list[np.ndarray]] = {}
    for r in checks:
        if r.error_m is None or r.error_m <= tol:
            continue
        n = (plan.com[r.knot] - r.reached) / r.error_m
        cuts.setdefault(r.phase, []).append(np.append(n, n @ r.reached))
    return cuts
