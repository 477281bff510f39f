"""A QP's equalities eliminated: x = x₀ + N z, with N an orthonormal basis of A's null space.

    A x = b,  A Shape (e, n), full row rank   <=>   x = x₀ + N z,  z Shape (n - e,)

From Householder's QR of Aᵀ, Aᵀ = Q R = [Q₁ Q₂] [R₁; 0]: x₀ = Q₁ R₁⁻ᵀ b is the particular answer
nearest the origin and N = Q₂ spans what the equalities leave free (the orthogonal decomposition
Mistry, Buchli and Schaal use for floating-base inverse dynamics, here only to shrink the QP). A
QP in x with these equalities is the QP in z with the cost and rows composed with x₀ + N z: the
same optimum, with n - e variables and no equality rows. Its multipliers of A x = b come back
from the reduced answer's stationarity (`EqualityMultipliers`).

LAPACK directly (dgeqrf, dtrtrs, dorgqr into buffers made once per shape): numpy's and scipy's
`qr` wrappers spend 40-50 µs on a 38 × 24 matrix where the three routines need about 15.
Householder's QR without pivoting is continuous in A (away from rank loss), so the basis N of one
tick is close to the last one's and a solver warm-started in z starts near its answer.
"""

from __future__ import annotations

import numpy as np
from scipy.linalg import lapack

#: A pivot |R_ii| below this share of the largest: the equalities are dependent (to rounding)
#: or so nearly so that N and x₀ would carry their conditioning into the QP. A humanoid's contact
#: Jacobian has entries of order one (metres and unit angular rows); its rows lose rank only when
#: two contacts pin the same link, where a pivot falls to ~1e-16. 1e-9 leaves that far below and
#: every non-singular stance far above; such a tick is left to a QP that keeps the equalities.
RANK_RTOL = 1e-9


class EqualityElimination:
    """x = x₀ + N z for one shape of A (e, n), re-factored every call to `eliminate`.

    Args:
        n_eq: e, rows of A (0 is allowed: N = I, x₀ = 0).
        n: n, variables; e < n.

    Attributes:
        x0: Shape (n,): the particular answer of the last `eliminate`.
        N: Shape (n, n - e): the null-space basis.
        basis: Shape (n, n - e + 1): [N x₀], so that one product M [N x₀] gives M N and M x₀.
        All three are views of one buffer, rewritten by the next `eliminate`.
    """

    def __init__(self, n_eq: int, n: int) -> None:
        if not 0 <= n_eq < n:
            raise ValueError(f"EqualityElimination needs 0 <= n_eq < n, got n_eq = {n_eq}, n = {n}")
        self.n_eq, self.n = n_eq, n
        # one buffer, Fortran order for LAPACK: Aᵀ, then its QR, then Q in the first n columns,
        # and x₀ in the last, so that [N x₀] is one contiguous block (`basis`)
        self._q = np.zeros((n, n + 1), order="F")
        self._lwork = 64 * n
        self._r = np.zeros((n_eq, n_eq), order="F")
        self.x0 = self._q[:, n]
        self.N = self._q[:, n_eq:n]
        self.basis = self._q[:, n_eq:]
        if n_eq == 0:
            self._q[:, :n] = np.eye(n)

    def eliminate(self, A: np.ndarray, b: np.ndarray) -> bool:
        """Factor A Shape (e, n) and b Shape (e,); False when A has (nearly) dependent rows (`RANK_RTOL`).

        On True, `x0` and `N` hold this A's answer; on False they are not to be used.
        """
        e = self.n_eq
        if e == 0:
            return True
        q = self._q
        q[:, :e] = A.T
        qr, tau, _, info = lapack.dgeqrf(q[:, :e], lwork=self._lwork, overwrite_a=1)
        r = self._r
        r[:] = qr[:e]  # R₁ in its upper triangle (dtrtrs reads only that)
        pivots = np.abs(r.diagonal())
        if info != 0 or not pivots.min() > RANK_RTOL * pivots.max():  # also False for NaN
            return False
        y, info = lapack.dtrtrs(r, b, trans=1)  # R₁ᵀ y = b
        if info != 0:
            return False
        _, _, info = lapack.dorgqr(q[:, : self.n], tau, lwork=self._lwork, overwrite_a=1)
        if info != 0:
            return False
        np.dot(q[:, :e], y, out=self.x0)
        return True

    def reduced_cost(self, H: np.ndarray, g: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """½ xᵀ H x + gᵀ x in z, up to a constant: (Nᵀ H N, Nᵀ (H x₀ + g)), Shape (n - e, n - e) and (n - e,).

        One product with [N x₀] gives H N and H x₀ together (`basis`).
        """
        nz = self.n - self.n_eq
        HM = H @ self.basis
        HM[:, nz] += g
        reduced = self.N.T @ HM
        return reduced[:, :nz], reduced[:, nz]

    def multipliers_map(self) -> EqualityMultipliers:
        """The map from stationarity's residual to the multipliers of A x = b, at this factorisation (a copy)."""
        e = self.n_eq
        return EqualityMultipliers(self._q[:, :e].copy(order="F"), self._r.copy(order="F"))


class Eliminations:
    """One `EqualityElimination` per shape of the equalities (e, n), made at its first use.

    Calling it with a shape gives that shape's elimination, or None where the equalities leave
    nothing free (e >= n): a QP then keeps them as rows.
    """

    def __init__(self) -> None:
        self._found: dict = {}

    def __call__(self, shape: tuple[int, int]) -> EqualityElimination | None:
        """The elimination for equalities of this shape (None: e >= n)."""
        if shape not in self._found:
            self._found[shape] = EqualityElimination(*shape) if shape[0] < shape[1] else None
        return self._found[shape]


class EqualityMultipliers:
    """The multipliers y of A x = b from the rest of a reduced answer's stationarity.

    At the reduced optimum, Nᵀ (H x + g + Cᵀ z) = 0: the full problem's stationarity residual
    r = H x + g + Cᵀ z lies in range(Aᵀ) = range(Q₁), and Aᵀ y = -r gives y = -R₁⁻¹ Q₁ᵀ r.

    Args:
        Q1: Shape (n, e): Q's first e columns.
        R1: Shape (e, e): R's upper triangle.
    """

    def __init__(self, Q1: np.ndarray, R1: np.ndarray) -> None:
        self.Q1, self.R1 = Q1, R1

    def __call__(self, residual: np.ndarray) -> np.ndarray:
        """y, Shape (e,), for `residual` Shape (n,)."""
        if self.R1.shape[0] == 0:
            return np.zeros(0)
        y, _ = lapack.dtrtrs(self.R1, -(self.Q1.T @ residual))
        return y
