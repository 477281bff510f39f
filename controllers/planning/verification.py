"""A plan checked independently of the planner: the LP at the true CoM, at and between knots.

At every knot, and at `BETWEEN` points inside every interval, the wrench the plan asks of the
contacts, [m (c̈ - g); L̇] with moments about the planned CoM c, is put to `wrench_feasible_lp`
with the phase's contacts (both phases' at a switch knot). Nothing of the planner is reused: not
its W, not its shift.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mcwcm.feasibility import wrench_residual_lp
from mcwcm.tolerances import LP_FEASIBILITY_TOL
from mcwcm.wcm import GRAVITY

from .com_trajectory import KnotGrid

#: Points checked inside each interval, besides its knots.
BETWEEN = 10


@dataclass(frozen=True)
class PlanCheck:
    """What the LP says of a plan.

    Attributes:
        points: Sample points checked (a switch knot counts once per phase).
        failures: Points the LP finds infeasible: (time, phase, relative residual).
        worst_residual: Largest relative LP residual (0: all exactly feasible).
        knots_checked: Of `points`, how many were knots.
    """

    points: int
    failures: list
    worst_residual: float
    knots_checked: int

    @property
    def passed(self) -> bool:
        """True when every sampled point is feasible by the LP."""
        return not self.failures

    def to_json(self) -> dict:
        """Plain data."""
        return {"points": self.points, "knots": self.knots_checked, "failures": len(self.failures),
                "worst_residual": self.worst_residual, "passed": self.passed}


def verify_plan(plan, phases, mass: float, between: int = BETWEEN) -> PlanCheck:
    """Check the plan with the LP (see the module docstring)."""
    g = np.asarray(GRAVITY)
    samples = []  # (t, phase, is_knot)
    grid = KnotGrid((len(plan.times) - 1) // len(phases), len(phases))
    for k, t in enumerate(plan.times):
        p = grid.phase_of_knot(k)
        samples.append((t, p, True))
        if k % grid.knots_per_phase == 0 and 0 < k < len(plan.times) - 1:
            samples.append((t, p - 1, True))  # a switch knot: the ending phase too
        if k < len(plan.times) - 1:
            for s in range(1, between + 1):
                samples.append((t + s * (plan.times[k + 1] - t) / (between + 1), grid.phase_of_interval(k), False))
    failures, worst = [], 0.0
    for t, p, _ in samples:
        c, _, a, ld = plan.sample(t)
        w = np.concatenate([mass * (a - g), ld])
        r = wrench_residual_lp(phases[p].contact_set, w, c) / (1.0 + float(np.linalg.norm(w)))
        worst = max(worst, r)
        if r > LP_FEASIBILITY_TOL:
            failures.append((float(t), p, r))
    return PlanCheck(len(samples), failures, worst, sum(1 for s in samples if s[2]))
