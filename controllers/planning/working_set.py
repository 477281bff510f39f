"""The lazy-row planner's working set: which rows of each phase's W each knot imposes.

At a feasible wrench only a handful of a cone's hundreds of rows are near their bound, so the
planner imposes, at each knot of each phase, only the rows in its working set. After each solve
every row of every phase is evaluated at every knot (numbers, not the NLP); the rows below their
bound join the working set, with the rows within a band of it, and the NLP is solved again. A
relaxation whose answer meets every row is an answer of the whole problem, so the loop ends with
a plan that holds all rows at every knot.

Rows keep their slot once added (new rows go after the old), so a re-solve starts from the last
answer's multipliers slot for slot.
"""

from __future__ import annotations

import numpy as np


class WorkingSet:
    """Per phase, per knot of that phase (both ends), the indices of the rows imposed there.

    Args:
        rows: Per phase, per knot, row indices into that phase's W.
    """

    def __init__(self, rows: list[list[list[int]]]) -> None:
        self.rows = [[list(dict.fromkeys(int(i) for i in knot)) for knot in phase] for phase in rows]

    @classmethod
    def least_values(cls, values: list[np.ndarray | None], n: int) -> WorkingSet:
        """Each knot's `n` rows of least value.

        Args:
            values: Per phase, Shape (k, knots) row values (None: the phase has no rows).
            n: Rows per knot (at most k).
        """
        out = []
        for v in values:
            if v is None:
                out.append([])
                continue
            m = min(n, v.shape[0])
            # stable order: least value first
            out.append([list(np.argsort(v[:, j], kind="stable")[:m]) for j in range(v.shape[1])])
        return cls(out)

    def add_violated(self, values: list[np.ndarray | None], tol: float, near: float) -> int:
        """Add each knot's rows below -tol, and with them its rows below `near`.

        Returns how many rows were below -tol and not yet in the set (0: the answer holds every row).

        Args:
            values: Per phase, Shape (k, knots): each row's value less its bound.
            tol: A value below -tol is violated.
            near: With a violated row, rows below this join too (so the next round need not find them).
        """
        violated = 0
        for phase, v in zip(self.rows, values, strict=True):
            if v is None:
                continue
            for j, knot in enumerate(phase):
                present = set(knot)
                fresh = [int(i) for i in np.flatnonzero(v[:, j] < -tol) if int(i) not in present]
                if not fresh:
                    continue
                violated += len(fresh)
                nearby = [int(i) for i in np.argsort(v[:, j], kind="stable") if v[i, j] < near and int(i) not in present]
                knot.extend(dict.fromkeys(fresh + nearby))
        return violated

    def largest(self) -> list[int]:
        """Per phase, the most rows any of its knots has."""
        return [max((len(k) for k in phase), default=0) for phase in self.rows]

    def slot_rows(self, Ws: list[np.ndarray], slots: list[int]) -> tuple[list[np.ndarray], list[np.ndarray]]:
        """Per phase, each knot's rows in its slots, and which slots hold one.

        Returns:
            Per phase Shape (knots, slots, 6) (zeros after the knot's rows), and per phase
            Shape (knots, slots) booleans.
        """
        rows, active = [], []
        for phase, W, n in zip(self.rows, Ws, slots, strict=True):
            R = np.zeros((len(phase), n, 6))
            on = np.zeros((len(phase), n), bool)
            for j, knot in enumerate(phase):
                R[j, : len(knot)] = W[knot]
                on[j, : len(knot)] = True
            rows.append(R)
            active.append(on)
        return rows, active

    def per_knot(self, grid) -> np.ndarray:
        """Shape (K + 1,): rows imposed at each knot of `grid` (a `KnotGrid`; a switch knot: both phases')."""
        out = np.zeros(grid.n_knots, int)
        for p, phase in enumerate(self.rows):
            for k, knot in zip(grid.knots_of(p), phase, strict=False):  # a phase without rows has no knot lists
                out[k] += len(knot)
        return out

    @property
    def size(self) -> int:
        """Rows imposed in all."""
        return sum(len(k) for phase in self.rows for k in phase)

    def copy(self) -> WorkingSet:
        """An independent copy (a plan keeps the set it ended with)."""
        return WorkingSet(self.rows)
