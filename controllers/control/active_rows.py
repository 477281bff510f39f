"""The rows that bind a whole-body tick, and the optimum they give when they are the right ones.

An answer of the tick's QP (`whole_body_qp`: contact equalities, WCM rows W (TA q̈ + Td) >=
ROW_MARGIN, joint bounds lo <= q̈ <= hi) is the optimum exactly when, with the binding rows held
as equalities, it solves the KKT system, meets every other row, and each binding row's multiplier
pushes the right way (proxsuite's signs: z <= 0 on a lower bound, z >= 0 on an upper one). From
one tick to the next the binding rows seldom change, so the last tick's `ActiveRows` is tried
first: one KKT solve and these checks certify it, or send the tick to proxsuite.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from ..compiled import FLOAT, INDICES, MATRIX, VECTOR, kernel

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
    """`certify` for one robot (the KKT assembly, solve and checks compiled: `_certify`).

    Made, it certifies a two-variable problem once (`warm_up_error`): the kernel's first call in a
    process binds its LAPACK routine (half a millisecond), which a controller's first tick should
    not pay.
    """

    def __init__(self, nv: int) -> None:
        self.nv = nv
        self.warm_up_error = _warm_up()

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
        C = np.ascontiguousarray  # the kernel's layout (a tick's matrices already are: no copy)
        try:
            held, s, values = _certify(C(H), C(g), C(A), C(b), C(W), C(TA), C(Td), float(margin), C(lo), C(hi), rows.wcm,
                                       rows.lower, rows.upper)
        except np.linalg.LinAlgError:  # exactly singular: dependent rows in the guess
            return None
        if not held:
            return None
        n, e = self.nv, A.shape[0]
        a, nl = rows.wcm.shape[0], rows.lower.shape[0]
        z = s[n + e:]
        return CertifiedOptimum(s[:n], s[n:n + e], z[:a], z[a:a + nl], z[a + nl:], values, rows)


@kernel(MATRIX, VECTOR, MATRIX, VECTOR, MATRIX, MATRIX, VECTOR, FLOAT, VECTOR, VECTOR, INDICES, INDICES, INDICES)
def _certify(H, g, A, b, W, TA, Td, margin, lo, hi, wcm, lower, upper):
    """(held, s = [x; y; z], values = W (TA x + Td)) for the guess (wcm, lower, upper): `certify`'s arithmetic.

    The KKT system is K = [H Eᵀ; E 0], E = [A; W_a TA; unit rows of the bound joints], rhs = [-g;
    b; bounds]. A bound joint's q̈ is its bound, so it is solved with those joints' columns moved
    to the right-hand side (a system smaller by two rows and columns per bound joint: an LU's cost
    grows with the cube), and each bound joint's multiplier is what its row of H x + g + Eᵀ μ = 0
    leaves. held is False when a joint is bound twice, the solve's residual shows a singular
    system, a multiplier pushes the wrong way, or a row or bound is not met.
    """
    n, e = H.shape[0], A.shape[0]
    a, nl, nu = wcm.shape[0], lower.shape[0], upper.shape[0]
    m = e + a + nl + nu
    s = np.zeros(n + m)
    values = np.empty(0)
    x = s[:n]
    bound = np.zeros(n, dtype=np.bool_)
    for i in range(nl):
        bound[lower[i]] = True
        x[lower[i]] = lo[lower[i]]
    for i in range(nu):
        if bound[upper[i]]:  # a joint at both bounds, or twice at one: dependent rows
            return False, s, values
        bound[upper[i]] = True
        x[upper[i]] = hi[upper[i]]
    free = np.flatnonzero(~bound)
    if free.shape[0] != n - nl - nu:  # a joint twice at its lower bound
        return False, s, values
    nf, ne = free.shape[0], e + a
    E = np.empty((ne, n))  # the equalities' rows on all of q̈: A, then the binding WCM rows
    E[:e] = A
    rhs_e = np.empty(ne)
    rhs_e[:e] = b
    for i in range(a):
        row = W[wcm[i]]
        E[e + i] = row @ TA
        rhs_e[e + i] = margin - row @ Td
    Hx = H @ x  # the bound joints' share (x is zero on the free ones)
    rhs_e -= E @ x
    K = np.zeros((nf + ne, nf + ne))
    rhs = np.empty(nf + ne)
    for i in range(nf):
        fi = free[i]
        for j in range(nf):
            K[i, j] = H[fi, free[j]]
        rhs[i] = -g[fi] - Hx[fi]
        for j in range(ne):
            K[i, nf + j] = E[j, fi]
            K[nf + j, i] = E[j, fi]
    rhs[nf:] = rhs_e
    reduced = np.linalg.solve(K, rhs)
    r = K @ reduced - rhs
    if not np.abs(r).max() <= RESIDUAL_RTOL * (1.0 + np.abs(rhs).max()):  # singular: what rounding made of it (NaN fails too)
        return False, s, values
    for i in range(nf):
        x[free[i]] = reduced[i]
    s[n:n + ne] = reduced[nf:]
    # the bound joints' multipliers: H x + g + Eᵀ μ_E + z = 0 on their rows
    stationarity = H @ x + g + E.T @ reduced[nf:]
    for i in range(nl):
        s[n + ne + i] = -stationarity[lower[i]]
    for i in range(nu):
        s[n + ne + nl + i] = -stationarity[upper[i]]
    z = s[n + e:]  # the binding rows' multipliers: WCM rows and lower joints <= 0, upper joints >= 0
    for i in range(a + nl):
        if z[i] > DUAL_TOL:
            return False, s, values
    for i in range(a + nl, a + nl + nu):
        if z[i] < -DUAL_TOL:
            return False, s, values
    for i in range(n):
        if x[i] - lo[i] < -PRIMAL_TOL or hi[i] - x[i] < -PRIMAL_TOL:
            return False, s, values
    values = W @ (TA @ x + Td)
    for i in range(values.shape[0]):
        if values[i] < margin - PRIMAL_TOL:
            return False, s, values
    return True, s, values


@functools.cache
def _warm_up() -> float:
    """`_certify` on min ½|x|² + (1, -1)·x in a box of ±5 (x = (-1, 1), no row binding): its error."""
    none = np.zeros(0, dtype=np.int64)
    held, s, _ = _certify(np.eye(2), np.array([1.0, -1.0]), np.zeros((0, 2)), np.zeros(0), np.zeros((0, 6)), np.zeros((6, 2)),
                          np.zeros(6), 0.0, np.full(2, -5.0), np.full(2, 5.0), none, none, none)
    return float(np.abs(s - [-1.0, 1.0]).max()) if held else np.inf
