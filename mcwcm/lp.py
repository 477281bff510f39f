"""Linear programs, solved with HiGHS through scipy. None of them is on the fast path.

* `paper_lp`: the paper's eq. 5, kept so that its (v, s) can be compared with the exact decision.
* `max_support_direction`: splits a cone's generators into its lineality space and the rest.
* `centred_direction`: the direction best centred in a cone, for a well-conditioned hull.
* `residual_to_cone`: the ground truth of feasibility, min |G a - w|_1 over a >= 0.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import linprog

from .exceptions import SolverError
from .tolerances import LINEALITY_SUPPORT_THRESHOLD


def _solve(c, **kwargs):
    res = linprog(c, method="highs", **kwargs)
    if res.status != 0:
        raise SolverError(f"HiGHS did not solve the LP: {res.message}", solver="highs", status=res.status)
    return res


def paper_lp(U: np.ndarray) -> tuple[np.ndarray, float]:
    """The paper's LP (eq. 5): minimise s subject to U^T v + s 1 >= 0, s >= -1.

    The optimum is s = -1 when some v has v . u_j > 0 for every generator (v is then scaled up to
    reach it), and s = 0 otherwise; s = 0 alone does not prove that every force is feasible
    (a line of forces plus forces on one side of it; docs/equations.md). The paper's free v is boxed to |v_i| <= 1e6 so that HiGHS returns a
    bounded vertex; this changes nothing, since any valid v can be scaled into that box.

    Args:
        U: Shape (3, N), world frame: the force generators.

    Returns:
        (v, s): v shape (3,), s in {-1, 0} up to the solver's tolerance.
    """
    N = U.shape[1]
    A_ub = -np.hstack([U.T, np.ones((N, 1))])
    bounds = [(-1e6, 1e6)] * 3 + [(-1.0, None)]
    res = _solve(np.array([0.0, 0.0, 0.0, 1.0]), A_ub=A_ub, b_ub=np.zeros(N), bounds=bounds)
    return res.x[:3], float(res.x[3])


def max_support_direction(H: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A y with y . h_j >= 0 for all j and y . h_j > 0 for as many j as possible.

    By Goldman-Tucker the generators split into J0, those with a positive combination summing to
    zero (they span the cone's lineality space, and every dual vector is 0 on them), and J+, on
    which one dual vector is positive. The LP maximises sum t_j with H^T y >= t, 0 <= t <= 1: at
    the optimum t_j = 1 on J+ and 0 on J0, and the multipliers of H^T y >= t are that positive
    combination (the LP's dual), which the caller can check.

    Args:
        H: Shape (r, N): generators of a full-dimensional cone in R^r (unit columns preferred).

    Returns:
        (y, in_lineality, weights): y shape (r,) with y . h_j >= 1 on J+ (up to the LP tolerance),
        a boolean mask of shape (N,), True on J0, and weights shape (N,), >= 0, at least 1 on J0,
        with H weights = 0 up to the LP tolerance.
    """
    r, N = H.shape
    c = np.concatenate([np.zeros(r), -np.ones(N)])
    A_ub = np.hstack([-H.T, np.eye(N)])
    bounds = [(None, None)] * r + [(0.0, 1.0)] * N
    res = _solve(c, A_ub=A_ub, b_ub=np.zeros(N), bounds=bounds)
    return res.x[:r], res.x[r:] < LINEALITY_SUPPORT_THRESHOLD, -np.asarray(res.ineqlin.marginals, dtype=float)


def centred_direction(H: np.ndarray) -> tuple[np.ndarray | None, float]:
    """The unit y that maximises min_j y . h_j: the direction best centred in a cone.

    Solved as max t subject to H^T y >= t 1, |y_i| <= 1 (the box keeps the LP bounded; the optimum
    direction is then normalised). A cone that is not pointed has t = 0; so, to HiGHS's tolerance
    (about 1e-7), does a cone pointed by less than that. Neither is an error: the caller then
    takes the hull with the origin (`mcwcm.cone`).

    Args:
        H: Shape (e, N), unit columns spanning a full-dimensional cone.

    Returns:
        (y, margin): y shape (e,), unit norm, and margin = min_j y . h_j; or (None, 0.0) when the
        LP finds no direction with t > 0.

    Raises:
        SolverError: HiGHS failed.
    """
    e, N = H.shape
    c = np.concatenate([np.zeros(e), [-1.0]])
    A_ub = np.hstack([-H.T, np.ones((N, 1))])
    res = _solve(c, A_ub=A_ub, b_ub=np.zeros(N), bounds=[(-1.0, 1.0)] * e + [(None, None)])
    y = res.x[:e]
    norm = float(np.linalg.norm(y))
    if not (res.x[e] > 0.0 and norm > 0.0):
        return None, 0.0
    y = y / norm
    return y, float(np.min(y @ H))


def residual_to_cone(G: np.ndarray, w: np.ndarray) -> float:
    """Min |G a - w|_1 over a >= 0: zero exactly when w is in the cone of G's columns.

    Args:
        G: Shape (d, N), generators.
        w: Shape (d,).

    Returns:
        The 1-norm residual (same units as w).
    """
    d, N = G.shape
    # variables a (N), p (d), q (d) with G a + p - q = w, all >= 0; minimise sum p + q
    A_eq = np.hstack([G, np.eye(d), -np.eye(d)])
    c = np.concatenate([np.zeros(N), np.ones(2 * d)])
    res = _solve(c, A_eq=A_eq, b_eq=w, bounds=[(0.0, None)] * (N + 2 * d))
    return float(res.fun)
