"""The CoM trajectory as the planner sees it: piecewise-constant jerk between knots.

Each phase is cut into N equal intervals. On an interval of length h starting at knot k the jerk
j_k is constant, so c, ċ and c̈ at the next knot follow exactly (a triple integrator):

    c_{k+1} = c_k + h ċ_k + h²/2 c̈_k + h³/6 j_k,  ċ_{k+1} = ċ_k + h c̈_k + h²/2 j_k,
    c̈_{k+1} = c̈_k + h j_k.

Why this and not collocation: the dynamics stay linear (with fixed durations), so the only
nonlinear constraints of the NLP are the contact ones (bilinear in c and c̈), the trajectory is
defined between knots exactly (a cubic), which the verification samples, and c̈ is continuous,
which a whole-body controller can track. The knot where two phases meet belongs to both.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class KnotGrid:
    """Where the knots are.

    Attributes:
        knots_per_phase: N, intervals per phase.
        n_phases: Number of phases.
    """

    knots_per_phase: int
    n_phases: int

    @property
    def n_knots(self) -> int:
        """Knots in all, K + 1 (switch knots counted once)."""
        return self.n_phases * self.knots_per_phase + 1

    def knots_of(self, phase: int) -> range:
        """Knot indices of a phase, both ends included."""
        n = self.knots_per_phase
        return range(phase * n, (phase + 1) * n + 1)

    def phase_of_interval(self, k: int) -> int:
        """The phase interval k (from knot k to k + 1) lies in."""
        return k // self.knots_per_phase

    def phase_of_knot(self, k: int) -> int:
        """The phase a knot is reported under (a switch knot: the phase it starts)."""
        return min(k // self.knots_per_phase, self.n_phases - 1)


def knot_times(grid: KnotGrid, durations) -> np.ndarray:
    """Shape (K + 1,): the time of every knot, seconds."""
    steps = np.repeat(np.asarray(durations, dtype=float) / grid.knots_per_phase, grid.knots_per_phase)
    return np.concatenate([[0.0], np.cumsum(steps)])


def evaluate(times, c, v, a, jerk, t, interval: int | None = None):
    """(c, ċ, c̈) at time t on the piecewise-constant-jerk trajectory.

    Args:
        times: Shape (K + 1,), knot times.
        c: Shape (K + 1, 3), CoM at the knots.
        v: Shape (K + 1, 3), its velocity.
        a: Shape (K + 1, 3), its acceleration.
        jerk: Shape (K, 3), per interval.
        t: Time, seconds; clipped to [times[0], times[-1]].
        interval: The interval t lies in, when the caller knows it (else it is looked up).
    """
    t = min(max(float(t), times[0]), times[-1])
    k = interval if interval is not None else min(max(int(np.searchsorted(times, t, side="right")) - 1, 0), len(jerk) - 1)
    tau = t - times[k]
    j = jerk[k]
    return (c[k] + tau * v[k] + tau**2 / 2 * a[k] + tau**3 / 6 * j,
            v[k] + tau * a[k] + tau**2 / 2 * j,
            a[k] + tau * j)
