"""One proxsuite dense QP, allocated once and re-solved every control tick, warm-started.

    minimise ½ xᵀ H x + gᵀ x   subject to   A x = b,   l <= C x <= u,   l_box <= x <= u_box

The call sequence is the one found safe (docs/solvers.md, proxsuite) (a warm start with no previous result crashes
proxsuite 0.8.0): the first `solve` runs `init` with the default initial guess and one `solve`,
then switches to `WARM_START_WITH_PREVIOUS_RESULT`; every later call is `update` + `solve`.
`tests/test_whole_body_qp.py` runs this sequence for thousands of ticks in a subprocess.

Every answer carries proxsuite's status and the KKT residuals computed here from the problem
data, so a caller never mistakes a failed solve for an answer.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

#: proxsuite's absolute tolerance on the primal and dual residuals: 1e-6 of a newton (or m s⁻²)
#: is far below anything a motor or a contact feels, and tighter costs iterations.
EPS_ABS = 1e-6
#: proxsuite's dense factorisation. Its `Automatic` choice picks PrimalLDLT once there are more
#: inequality rows than variables, which is every whole-body QP here; PrimalDualLDLT measured
#: faster on both (benchmarks/wbc.py, docs/solvers.md).
DENSE_BACKEND = "PrimalDualLDLT"
#: A warm-started tick needs a handful of iterations; a problem that needs more than this is not
#: converging and gets its status back instead of stalling the control loop.
MAX_ITER = 200
#: proxsuite takes ±INFINITY as "no bound" on a box entry.
INFINITY = 1e20


@dataclass(frozen=True, eq=False)
class QPSolution:
    """One solve.

    Attributes:
        x: Shape (n,): the primal answer.
        y: Shape (n_eq,): multipliers of A x = b.
        z: Shape (n_in,): multipliers of l <= C x <= u (positive on an active upper bound).
        z_box: Shape (n,) or None: multipliers of the box.
        solved: True when proxsuite reports PROXQP_SOLVED.
        status: proxsuite's status name (e.g. ``"PROXQP_SOLVED"``, ``"PROXQP_PRIMAL_INFEASIBLE"``).
        iterations: proxsuite's iteration count.
        problem: The data it solved, (H, g, A, b, C, l, u, l_box, u_box), or a function
            returning it (built only when `kkt` is read).
    """

    x: np.ndarray
    y: np.ndarray
    z: np.ndarray
    z_box: np.ndarray | None
    solved: bool
    status: str
    iterations: int
    problem: tuple = field(repr=False, default=())

    @cached_property
    def kkt(self) -> dict:
        """The KKT residuals, computed when first read (not in the tick).

        ``{"stationarity", "equality", "inequality", "complementarity"}``, each the largest
        absolute residual (see `kkt_residuals`).
        """
        H, g, A, b, C, lower, upper, l_box, u_box = self.problem() if callable(self.problem) else self.problem
        return kkt_residuals(H, g, A, b, C, lower, upper, self.x, self.y, self.z, l_box, u_box, self.z_box)


class DenseQP:
    """A proxsuite dense QP of fixed dimensions.

    Args:
        n: Variables.
        n_eq: Equality rows.
        n_in: Inequality rows (two-sided).
        box: Whether the variables have bounds of their own.
    """

    def __init__(self, n: int, n_eq: int, n_in: int, box: bool = False) -> None:
        from proxsuite import proxqp

        self.n, self.n_eq, self.n_in, self.box = n, n_eq, n_in, box
        self._proxqp = proxqp
        self._qp = proxqp.dense.QP(n, n_eq, n_in, box, dense_backend=getattr(proxqp.dense.DenseBackend, DENSE_BACKEND))
        self._qp.settings.eps_abs = EPS_ABS
        self._qp.settings.eps_rel = 0.0
        self._qp.settings.max_iter = MAX_ITER
        self._qp.settings.verbose = False
        self._started = False
        self.cold_retries = 0  # warm-started solves that failed and were solved again from cold
        self.active_set_solves = 0  # solves proxsuite left at its iteration cap, finished by quadprog
        self.no_upper = np.full(n_in, INFINITY)  # for rows bounded below only
        self.no_upper.flags.writeable = False

    def solve(self, H, g, A, b, C, lower, upper, l_box=None, u_box=None) -> QPSolution:
        """Solve with this tick's data (shapes as the constructor's dimensions say)."""
        args = (H, g, _rows(A, self.n), b, _rows(C, self.n), lower, upper)
        box = (l_box, u_box) if self.box else ()
        qp = self._qp
        if not self._started:
            qp.init(*args, *box)
            qp.solve()
            qp.settings.initial_guess = self._proxqp.InitialGuess.WARM_START_WITH_PREVIOUS_RESULT
            self._started = True
        else:
            qp.update(*args, *box)
            qp.solve()
            if qp.results.info.status != self._proxqp.QPSolverOutput.PROXQP_SOLVED:
                # a warm start far from this tick's answer can stall where a cold one converges:
                # try once more from the equality-constrained guess before reporting the status
                self.cold_retries += 1
                qp.settings.initial_guess = self._proxqp.InitialGuess.EQUALITY_CONSTRAINED_INITIAL_GUESS
                qp.solve()
                qp.settings.initial_guess = self._proxqp.InitialGuess.WARM_START_WITH_PREVIOUS_RESULT
        r = qp.results
        status = r.info.status
        if status == self._proxqp.QPSolverOutput.PROXQP_MAX_ITER_REACHED:
            exact = active_set_solve(H, g, args[2], b, args[4], lower, upper, l_box if self.box else None,
                                     u_box if self.box else None)
            if exact is not None:
                self.active_set_solves += 1
                x, y, z_in, z_box = exact
                return QPSolution(x, y, z_in, z_box, True, "ACTIVE_SET_SOLVED", int(r.info.iter),
                                  (H, g, args[2], b, args[4], lower, upper, l_box, u_box))
        x, y, z = np.array(r.x), np.array(r.y), np.array(r.z)
        z_in, z_box = (z[: self.n_in], z[self.n_in:]) if self.box else (z, None)
        return QPSolution(x, y, z_in, z_box, status == self._proxqp.QPSolverOutput.PROXQP_SOLVED, status.name,
                          int(r.info.iter), (H, g, args[2], b, args[4], lower, upper, l_box, u_box))


def active_set_solve(H, g, A, b, C, lower, upper, l_box=None, u_box=None):
    """The QP of `DenseQP` by quadprog's exact dual active set: (x, y, z, z_box) in proxsuite's signs, or None.

    For the ticks proxsuite leaves at MAX_ITER on a problem that has an answer (its ADMM stalls on
    ill-conditioned ones), and for the rehearsal's QPs. Rows with an absent bound (±INFINITY) are
    left out; a box entry or row with equal bounds becomes an equality (quadprog calls two
    opposite inequalities on one variable inconsistent). None when quadprog finds the constraints
    inconsistent or H not positive definite.
    """
    import quadprog

    n = H.shape[0]
    fixed = np.zeros(n, dtype=bool) if l_box is None else (u_box - l_box) < 1e-12
    tight = np.abs(upper - lower) < 1e-12  # a row with equal bounds: an equality, for the same reason
    eye = np.eye(n)
    rows = [A, C[tight], eye[fixed]]
    rhs = [b, lower[tight], l_box[fixed] if l_box is not None else np.zeros(0)]
    owner = []
    blocks = [(C, lower, upper, (np.abs(lower) < INFINITY) & ~tight, (np.abs(upper) < INFINITY) & ~tight, "in")]
    if l_box is not None:
        blocks.append((eye, l_box, u_box, (np.abs(l_box) < INFINITY) & ~fixed, (np.abs(u_box) < INFINITY) & ~fixed, "box"))
    for M, lo, up, has_lo, has_up, name in blocks:
        for sign, bound, has in ((1.0, lo, has_lo), (-1.0, up, has_up)):
            for i in np.flatnonzero(has):  # sign M_i x >= sign bound_i; its multiplier has the opposite sign in proxsuite's
                rows.append(sign * M[i:i + 1])
                rhs.append(sign * bound[i:i + 1])
                owner.append((name, i, -sign))
    n_eq = A.shape[0] + int(tight.sum()) + int(fixed.sum())
    try:
        x, _, _, _, lam, _ = quadprog.solve_qp(0.5 * (H + H.T), -g, np.vstack(rows).T, np.concatenate(rhs), n_eq)
    except ValueError:  # inconsistent or not positive definite
        return None
    if not np.all(np.isfinite(x)):
        return None
    y = -lam[: A.shape[0]]
    z_in, z_box = np.zeros(C.shape[0]), (np.zeros(n) if l_box is not None else None)
    z_in[tight] = -lam[A.shape[0]:A.shape[0] + int(tight.sum())]
    if z_box is not None:
        z_box[fixed] = -lam[A.shape[0] + int(tight.sum()):n_eq]
    for (name, i, sign), value in zip(owner, lam[n_eq:], strict=True):
        target = z_in if name == "in" else z_box
        target[i] += sign * value
    return x, y, z_in, z_box


def kkt_residuals(H, g, A, b, C, lower, upper, x, y, z, l_box=None, u_box=None, z_box=None) -> dict:
    """The largest residual of each KKT condition of the QP at (x, y, z), in proxsuite's signs.

    Stationarity: H x + g + Aᵀ y + Cᵀ z (+ z_box) = 0. Feasibility: A x = b and l <= C x <= u
    (and the box). Complementarity: a multiplier is zero unless its row is on the bound its sign
    says (positive: upper, negative: lower); measured as |z| times the distance to that bound,
    or |z| itself when that bound is ±INFINITY (absent).
    """
    station = H @ x + g + A.T @ y + C.T @ z
    violations = [np.abs(A @ x - b)]
    comp = [_complementarity(C @ x, lower, upper, z)]
    if z_box is not None:
        station = station + z_box
        violations.append(np.maximum(np.maximum(l_box - x, x - u_box), 0.0))
        comp.append(_complementarity(x, l_box, u_box, z_box))
    if C.shape[0]:
        violations.append(np.maximum(np.maximum(lower - C @ x, C @ x - upper), 0.0))
    return {"stationarity": _max(station), "equality": _max(violations[0]),
            "inequality": max((_max(v) for v in violations[1:]), default=0.0), "complementarity": max(map(_max, comp))}


def _complementarity(value: np.ndarray, lower: np.ndarray, upper: np.ndarray, z: np.ndarray) -> np.ndarray:
    if not value.size:
        return value
    bound = np.where(z > 0, upper, lower)
    gap = np.abs(np.where(z > 0, upper - value, value - lower))
    # a multiplier pushing on a bound that is not there (±INFINITY) must itself vanish
    return np.where(np.abs(bound) >= INFINITY, np.abs(z), np.abs(z) * gap)


def _max(v: np.ndarray) -> float:
    return float(np.max(np.abs(v))) if v.size else 0.0


def _rows(M, n: int) -> np.ndarray:
    return np.zeros((0, n)) if M is None else M
