"""The rows that bind a whole-body tick, and the optimum they give when they are the right ones.

An answer of the tick's QP (`whole_body_qp`: contact equalities, WCM rows W (TA q̈ + Td) >=
ROW_MARGIN, joint bounds lo <= q̈ <= hi) is the optimum exactly when, with the binding rows held
as equalities, it solves the KKT system, meets every other row, and each binding row's multiplier
pushes the right way (proxsuite's signs: z <= 0 on a lower bound, z >= 0 on an upper one). From
one tick to the next the binding rows seldom change, so the last tick's `ActiveRows` is tried
first: one KKT solve and these checks certify it, or send the tick to proxsuite.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import lapack

#: A row or a bound is met when it is off by at most this (newtons for the WCM's unit rows, rad
#: s⁻² for a joint): the rounding of products of unit rows with wrenches of 1e3 N and accelerations
#: of 1e2 rad s⁻², far below any tolerance a solver meets.
PRIMAL_TOL = 1e-9
#: The largest residual |K s - rhs| of the KKT solve accepted, relative to 1 + |rhs|: a solve of a
#: non-singular system leaves rounding (1e-16 times its conditioning, 1e4-1e6 for a whole-body
#: tick); one of a singular system (dependent rows) leaves what its rounding made of the lost
#: direction, and is refused.
RESIDUAL_RTOL = 1e-8
#: A solver's row counts as binding within this of its bound (newtons, rad s⁻²): ten times
#: proxsuite's tolerance (`solvers.EPS_ABS`), so that a row it meets to its tolerance is counted,
#: and one it leaves by more is not. A wrong count costs only the certification (the tick keeps
#: proxsuite's answer), never a wrong answer.
BINDING_TOL = 1e-5
#: ... and within this, whatever its multiplier, for the second guess (`ActiveRows.near`): a
#: hundred times the largest miss of a binding row seen in proxsuite's answers (1e-5 on the chimney).
NEAR_TOL = 1e-3
#: A binding row's multiplier with the wrong sign by at most this (newtons per unit of the cost's
#: residual) is zero to rounding: the row is on its bound and does not push.
DUAL_TOL = 1e-9


@dataclass(frozen=True, eq=False)
class ActiveRows:
    """Which rows bind: WCM rows at their lower bound, joints at their lower or upper bound.

    Attributes:
        wcm: Indices into the phase's W.
        lower: Indices into q̈ of joints at their lower bound.
        upper: ... at their upper bound.
    """

    wcm: np.ndarray
    lower: np.ndarray
    upper: np.ndarray

    @classmethod
    def none(cls) -> ActiveRows:
        """No row binds."""
        empty = np.zeros(0, dtype=int)
        return cls(empty, empty, empty)

    @classmethod
    def of_solver(cls, wcm_rows: np.ndarray, joints: slice, z: np.ndarray, lower_slack: np.ndarray,
                  upper_slack: np.ndarray) -> ActiveRows:
        """The rows a solver's answer says bind: a multiplier on (proxsuite's sign) and the row at that bound.

        proxsuite's proximal iterates leave small multipliers on rows that are near their bound
        but do not bind; a row counts only within `BINDING_TOL` of the bound its multiplier pushes.

        Args:
            wcm_rows: Indices into W of the r WCM rows it had.
            joints: The joints' slice of q̈ (its rows follow the WCM rows, one per joint).
            z: The multipliers, Shape (r + nj,) (< 0 at a lower bound, > 0 at an upper one).
            lower_slack: Each row's value less its lower bound, Shape (r + nj,).
            upper_slack: Its upper bound less its value.
        """
        return cls._of(wcm_rows, joints, (z < 0.0) & (lower_slack <= BINDING_TOL), (z > 0.0) & (upper_slack <= BINDING_TOL))

    @classmethod
    def near(cls, wcm_rows: np.ndarray, joints: slice, lower_slack: np.ndarray, upper_slack: np.ndarray) -> ActiveRows:
        """The rows within `NEAR_TOL` of a bound, each at the nearer one, whatever their multipliers.

        The second guess when a solver's own binding rows fail (`of_solver`): its answer can stop
        short of rows that bind, by more than `BINDING_TOL` when it converged loosely.
        """
        at_lower = (lower_slack <= NEAR_TOL) & (lower_slack <= upper_slack)
        return cls._of(wcm_rows, joints, at_lower, (upper_slack <= NEAR_TOL) & ~at_lower)

    @classmethod
    def _of(cls, wcm_rows: np.ndarray, joints: slice, at_lower: np.ndarray, at_upper: np.ndarray) -> ActiveRows:
        r = wcm_rows.shape[0]
        return cls(wcm_rows[at_lower[:r]], np.flatnonzero(at_lower[r:]) + joints.start, np.flatnonzero(at_upper[r:]) + joints.start)


@dataclass(frozen=True, eq=False)
class CertifiedOptimum:
    """The QP's optimum on an `ActiveRows`, every KKT condition checked.

    Attributes:
        x: Shape (nv,): q̈.
        y: Shape (e,): the equalities' multipliers.
        z_wcm: Shape (a,): the binding WCM rows' (the rest are zero).
        z_lower: Shape (l,), z_upper: Shape (u,): the binding joints'.
        values: Shape (k,): every WCM row's value W (TA q̈ + Td).
        rows: The `ActiveRows`.
    """

    x: np.ndarray
    y: np.ndarray
    z_wcm: np.ndarray
    z_lower: np.ndarray
    z_upper: np.ndarray
    values: np.ndarray
    rows: ActiveRows

    def multipliers(self, k: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(y, z Shape (k,) of every WCM row, z_box Shape (nv,)), as `Solution` holds them."""
        z = np.zeros(k)
        z[self.rows.wcm] = self.z_wcm
        z_box = np.zeros(self.x.shape[0])
        z_box[self.rows.lower] = self.z_lower
        z_box[self.rows.upper] = self.z_upper
        return self.y, z, z_box


class ActiveRowsKKT:
    """`certify` for one robot: the KKT matrices by shape, each assembled in its own buffer."""

    def __init__(self, nv: int) -> None:
        self.nv = nv
        self._buffers: dict = {}
        self._lwork = 64 * 2 * nv  # LAPACK's work array: its block size times the largest system

    def certify(self, rows: ActiveRows, H, g, A, b, W, TA, Td, margin: float, lo, hi) -> CertifiedOptimum | None:
        """The optimum if `rows` are the binding ones, else None (see the module docstring).

        Args:
            rows: The guess.
            H: The cost's Hessian, Shape (nv, nv).
            g: Its linear term, Shape (nv,).
            A: The equalities, Shape (e, nv).
            b: Their right-hand side, Shape (e,).
            W: The phase's WCM, Shape (k, 6).
            TA: Its rows act on TA q̈ + Td, Shape (6, nv).
            Td: Shape (6,).
            margin: W (TA q̈ + Td) >= margin.
            lo: The lower bounds on q̈, Shape (nv,).
            hi: The upper bounds, Shape (nv,).
        """
        n, e = self.nv, A.shape[0]
        a, nl, nu = rows.wcm.shape[0], rows.lower.shape[0], rows.upper.shape[0]
        m = e + a + nl + nu
        K, rhs = self._buffer(n, m)
        # K = [H Eᵀ; E 0], E = [A; W_a TA; unit rows of the bound joints]; rhs = [-g; b; bounds]
        K[:n, :n] = H
        E = K[n:, :n]
        E[:e] = A
        np.negative(g, out=rhs[:n])
        rhs[n:n + e] = b
        if a:
            Wa = W[rows.wcm]
            E[e:e + a] = Wa @ TA
            np.subtract(margin, Wa @ Td, out=rhs[n + e:n + e + a])
        if nl or nu:
            joints = np.concatenate([rows.lower, rows.upper])
            E[e + a:] = 0.0
            E[e + a + np.arange(nl + nu), joints] = 1.0
            rhs[n + e + a:n + e + a + nl] = lo[rows.lower]
            rhs[n + e + a + nl:] = hi[rows.upper]
        K[:n, n:] = E.T
        _, _, s, info = lapack.dsysv(K, rhs, lwork=self._lwork)  # Bunch-Kaufman LDLᵀ: K is symmetric indefinite
        if info != 0:
            return None
        r = K @ s
        r -= rhs
        if not np.abs(r).max() <= RESIDUAL_RTOL * (1.0 + np.abs(rhs).max()):  # singular: what rounding made of it (NaN fails too)
            return None
        x = s[:n]
        z = s[n + e:]  # the binding rows' multipliers: WCM rows and lower joints <= 0, upper joints >= 0
        if (a + nl and z[: a + nl].max() > DUAL_TOL) or (nu and z[a + nl:].min() < -DUAL_TOL):
            return None
        values = W @ (TA @ x + Td)
        if not (values.min(initial=np.inf) >= margin - PRIMAL_TOL and (x - lo).min() >= -PRIMAL_TOL
                and (hi - x).min() >= -PRIMAL_TOL):
            return None
        return CertifiedOptimum(x, s[n:n + e], z[:a], z[a:a + nl], z[a + nl:], values, rows)

    def _buffer(self, n: int, m: int) -> tuple[np.ndarray, np.ndarray]:
        """The KKT matrix and right-hand side buffers for m rows (the lower-right block stays zero)."""
        found = self._buffers.get(m)
        if found is None:
            found = self._buffers[m] = (np.zeros((n + m, n + m)), np.zeros(n + m))
        return found
