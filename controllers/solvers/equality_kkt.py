"""The optimum of a QP with equalities only, from its KKT system in one solve, its residual checked.

    minimise ½ xᵀ H x + gᵀ x   subject to   A x = b        <=>      [H  Aᵀ] [x]   [-g]
                                                                     [A  0 ] [y] = [ b]

with H positive definite and A of full row rank (then the matrix is non-singular), y in
proxsuite's sign (H x + g + Aᵀ y = 0). A QP with inequality rows too has this x as its optimum
exactly when x meets every row: the rows are then inactive, their multipliers zero, and every
KKT condition holds. A control tick where no row binds (most ticks: the rows bind at the edges of
what the contacts and the joints allow) is answered so, in one LU of a (n + e) matrix instead of a
solver's iterations; and a tick whose binding rows are the last tick's, with those rows as
equalities (`controllers.control.active_rows`).
"""

from __future__ import annotations

import numpy as np

#: The largest residual |K s - rhs| accepted, relative to 1 + |rhs|: a solve of a non-singular
#: system leaves rounding (1e-16 times its conditioning, 1e4-1e6 for a whole-body tick); one of a
#: singular system (dependent rows) leaves what its rounding made of the lost direction.
RESIDUAL_RTOL = 1e-8


class EqualityKKT:
    """The KKT system of one shape, its matrix assembled into one buffer each call.

    Args:
        n: Variables.
        n_eq: Equality rows.
    """

    def __init__(self, n: int, n_eq: int) -> None:
        self.n, self.n_eq = n, n_eq
        self._K = np.zeros((n + n_eq, n + n_eq))  # the lower-right block stays zero
        self._rhs = np.zeros(n + n_eq)

    def solve(self, H: np.ndarray, g: np.ndarray, A: np.ndarray, b: np.ndarray) -> np.ndarray | None:
        """[x; y], Shape (n + e,), or None when the system is singular or its answer misses it (`RESIDUAL_RTOL`)."""
        n, K, rhs = self.n, self._K, self._rhs
        K[:n, :n] = H
        K[:n, n:] = A.T
        K[n:, :n] = A
        np.negative(g, out=rhs[:n])
        rhs[n:] = b
        try:
            s = np.linalg.solve(K, rhs)
        except np.linalg.LinAlgError:
            return None
        residual = np.abs(K @ s - rhs).max()
        return s if residual <= RESIDUAL_RTOL * (1.0 + np.abs(rhs).max()) else None  # NaN fails too
