"""One proxsuite dense QP, allocated once and re-solved every control tick, warm-started.

    minimise ½ xᵀ H x + gᵀ x   subject to   A x = b,   l <= C x <= u,   l_box <= x <= u_box

The call sequence is the one found safe (docs/solvers.md, proxsuite) (a warm start with no previous result crashes
proxsuite 0.8.0): the first `solve` runs `init` with the default initial guess and one `solve`,
then switches to `WARM_START_WITH_PREVIOUS_RESULT`; every later call is `update` + `solve`.
`tests/test_whole_body_qp.py` runs this sequence for thousands of ticks in a subprocess.

Every answer is a `Solution` (`problem`) with proxsuite's status and the KKT residuals of its
`Problem`, so a caller never mistakes a failed solve for an answer. proxsuite takes ±INFINITY as
"no bound" on a row or a box entry.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from .active_set import active_set_solve
from .problem import INFINITY, Problem, QPSolution, Solution, kkt_residuals

__all__ = ["DENSE_BACKEND", "EPS_ABS", "INFINITY", "MAX_ITER", "DenseQP", "Problem", "QPSolution", "Solution", "active_set_solve",
           "kkt_residuals"]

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
        self._solved = proxqp.QPSolverOutput.PROXQP_SOLVED
        self.cold_retries = 0  # warm-started solves that failed and were solved again from cold
        self.active_set_solves = 0  # solves proxsuite left at its iteration cap, finished by quadprog
        self.no_upper = np.full(n_in, INFINITY)  # for rows bounded below only
        self.no_upper.flags.writeable = False

    def solve(self, H, g, A, b, C, lower, upper, l_box=None, u_box=None) -> Solution:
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
            if qp.results.info.status != self._solved:
                # a warm start far from this tick's answer can stall where a cold one converges:
                # try once more from the equality-constrained guess before reporting the status
                self.cold_retries += 1
                qp.settings.initial_guess = self._proxqp.InitialGuess.EQUALITY_CONSTRAINED_INITIAL_GUESS
                qp.solve()
                qp.settings.initial_guess = self._proxqp.InitialGuess.WARM_START_WITH_PREVIOUS_RESULT
        r = qp.results
        status = r.info.status
        problem = lambda: Problem(H, g, args[2], b, args[4], lower, upper, *box)  # noqa: E731 (built when the KKT residuals are read)
        if status == self._proxqp.QPSolverOutput.PROXQP_MAX_ITER_REACHED:
            exact = active_set_solve(problem())
            if exact.solved:
                self.active_set_solves += 1
                return dataclasses.replace(exact, iterations=int(r.info.iter))  # proxsuite's count, as before
        z = r.z.copy()  # proxsuite's results are views of its own buffers, rewritten by the next solve
        z_in, z_box = (z[: self.n_in], z[self.n_in:]) if self.box else (z, None)
        return Solution(r.x.copy(), r.y.copy(), z_in, z_box, status == self._solved, status.name, r.info.iter, problem)


def _rows(M, n: int) -> np.ndarray:
    return np.zeros((0, n)) if M is None else M
