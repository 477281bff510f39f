"""A CoM plan through contact phases: the interface between planning and control.

The planner (`com_planner`) produces it; the whole-body controller's references
(`mcwcm.controllers.control.motion_reference`) sample it at every tick; the LP check
(`verification`) and the plots read it.
"""

from __future__ import annotations

import bisect
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np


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
        """(c, ċ, c̈, L̇) at time t, each Shape (3,) (L̇ linear between knots), t clipped to the plan.

        Every one of them is a cubic in τ = t - t_k on interval k (`_polynomials`): one product.
        """
        times = self._knot_times
        t = min(max(float(t), times[0]), times[-1])
        k = min(max(bisect.bisect_right(times, t) - 1, 0), len(times) - 2)
        tau = t - times[k]
        out = self._polynomials[k] @ np.array((1.0, tau, tau * tau, tau * tau * tau))
        return out[0:3], out[3:6], out[6:9], out[9:12]

    @cached_property
    def _knot_times(self) -> tuple[float, ...]:
        return tuple(float(t) for t in self.times)

    @cached_property
    def _polynomials(self) -> np.ndarray:
        """Shape (K, 12, 4): on interval k, [c; ċ; c̈; L̇] = P_k [1, τ, τ², τ³] (constant jerk j_k).

        c = c_k + τ ċ_k + τ²/2 c̈_k + τ³/6 j_k, ċ = ċ_k + τ c̈_k + τ²/2 j_k, c̈ = c̈_k + τ j_k, and
        L̇ = L̇_k + τ (L̇_{k+1} - L̇_k) / (t_{k+1} - t_k).
        """
        K = self.jerk.shape[0]
        P = np.zeros((K, 12, 4))
        c, v, a, j, L = self.com[:-1], self.com_velocity[:-1], self.com_acceleration[:-1], self.jerk, self.angular_momentum_rate
        P[:, 0:3, 0], P[:, 0:3, 1], P[:, 0:3, 2], P[:, 0:3, 3] = c, v, a / 2, j / 6
        P[:, 3:6, 0], P[:, 3:6, 1], P[:, 3:6, 2] = v, a, j / 2
        P[:, 6:9, 0], P[:, 6:9, 1] = a, j
        P[:, 9:12, 0], P[:, 9:12, 1] = L[:-1], (L[1:] - L[:-1]) / np.diff(self.times)[:, None]
        return P

    @cached_property
    def phase_ends(self) -> np.ndarray:
        """Shape (P,): the time each phase ends, seconds."""
        return np.cumsum(self.durations)

    def phase_at(self, t: float) -> int:
        """The phase running at time t."""
        ends = self._phase_ends
        return min(bisect.bisect_right(ends, t), len(ends) - 1)

    @cached_property
    def _phase_ends(self) -> tuple[float, ...]:
        return tuple(float(t) for t in self.phase_ends)
