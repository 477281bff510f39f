"""A CoM plan through contact phases: the interface between planning and control.

The planner (`com_planner`) produces it; the whole-body controller's references
(`mcwcm.controllers.control.motion_reference`) sample it at every tick; the LP check
(`verification`) and the plots read it.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from .com_trajectory import evaluate


@dataclass(frozen=True, eq=False)
class Plan:
    """A solved plan.

    Attributes:
        times: Shape (K + 1,), knot times, seconds.
        com, com_velocity, com_acceleration: Shape (K + 1, 3), world frame, SI units.
        jerk: Shape (K, 3), per interval.
        angular_momentum_rate: Shape (K + 1, 3), N m (zeros when fixed).
        durations: Shape (P,), seconds.
        phase_of_knot: Shape (K + 1,): the phase each knot is reported under.
        cost: The objective's value.
        margins: Shape (P,): each phase's smallest contact-row value over its knots, in units of
            the robot's weight (WCM formulation; for the baseline, recomputed from the WCM).
        knot_margins: Shape (K + 1,): the same per knot (a switch knot: the smaller of its two
            phases'; inf where no row applies).
        stats: ``{"formulation", "status", "iterations", "solve_s", "variables", "constraints"}``.
        duals: Shape (constraints,): IPOPT's multipliers, for a warm start of the same problem.
        solver_state: What a warm re-solve of the same planner reuses besides `duals`: the NLP's
            structure, the bounds' multipliers and, for lazy rows, each knot's working set.
    """

    times: np.ndarray
    com: np.ndarray
    com_velocity: np.ndarray
    com_acceleration: np.ndarray
    jerk: np.ndarray
    angular_momentum_rate: np.ndarray
    durations: np.ndarray
    phase_of_knot: np.ndarray
    cost: float
    margins: np.ndarray
    stats: dict = field(default_factory=dict)
    duals: np.ndarray | None = None
    knot_margins: np.ndarray | None = None
    solver_state: dict | None = None

    @classmethod
    def holding(cls, com, seconds: float) -> Plan:
        """One phase of `seconds` with the CoM still at `com` (Shape (3,)): a stance held."""
        c = np.asarray(com, dtype=float)
        still = np.zeros((2, 3))
        return cls(times=np.array([0.0, seconds]), com=np.array([c, c]), com_velocity=still, com_acceleration=still,
                   jerk=np.zeros((1, 3)), angular_momentum_rate=still, durations=np.array([seconds]),
                   phase_of_knot=np.array([0, 0]), cost=0.0, margins=np.zeros(1))

    def sample(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(c, ċ, c̈, L̇) at time t, each Shape (3,) (L̇ linear between knots)."""
        times, L = self.times, self.angular_momentum_rate
        t = min(max(float(t), times[0]), times[-1])
        k = min(int(np.searchsorted(times, t, side="right")) - 1, len(times) - 2)
        c, v, a = evaluate(self.times, self.com, self.com_velocity, self.com_acceleration, self.jerk, t, k)
        s = (t - times[k]) / (times[k + 1] - times[k])
        return c, v, a, (1.0 - s) * L[k] + s * L[k + 1]

    @cached_property
    def phase_ends(self) -> np.ndarray:
        """Shape (P,): the time each phase ends, seconds."""
        return np.cumsum(self.durations)

    def phase_at(self, t: float) -> int:
        """The phase running at time t."""
        ends = self.phase_ends
        return min(int(np.searchsorted(ends, t, side="right")), len(ends) - 1)
