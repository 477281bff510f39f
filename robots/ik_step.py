"""One inverse-kinematics step: two prioritised least-squares levels under hard inequalities.

Level 1 is the stance itself (contacts), level 2 what is wanted of the rest of the body (CoM,
posture). Both respect the same hard constraints: a box on the step (joint limits, step length)
and linear inequalities (robot vertices kept out of the scene). Each level is a small, strictly
convex QP (both levels are damped) solved exactly by quadprog's dual active-set method
(Goldfarb-Idnani). proxsuite, tried first, needed up to 36 s on some of these steps (an
ill-conditioned level 1 near the answer); quadprog takes at most a few milliseconds.

A least-squares penalty on the inequalities cannot do this: where a contact and a clearance pull
against each other the penalty settles between them and the contact stays off by a fraction of a
millimetre. As hard constraints the clearance is met exactly and the contact converges in what
freedom is left.
"""

from __future__ import annotations

import numpy as np

from mcwcm.controllers.solvers import INFINITY, Problem, active_set_solve
from mcwcm.controllers.solvers.active_set import INCONSISTENT, NOT_CONVEX
from mcwcm.exceptions import SolverError

#: Damping of level 2 (regularises its null-space coordinates).
LEVEL2_DAMPING = 1e-3
#: Singular values of the level-1 matrix below this (relative to the largest) count as zero.
NULL_SPACE_RCOND = 1e-8


def _solve_qp(H, g, C, lower_c, lower_box, upper_box) -> np.ndarray | None:
    """Argmin ½xᵀHx + gᵀx s.t. C x >= lower_c and lower_box <= x <= upper_box, or None if infeasible.

    H must be positive definite (both levels are damped). Goldfarb-Idnani dual active set (quadprog,
    `active_set_solve`: the rows C x >= lower_c, then the box's lower and upper bounds, the infinite
    ones left out). An answer quadprog gives as NaN is returned as it is.
    """
    answer = active_set_solve(Problem(H, g, C=C, lower=lower_c, l_box=lower_box, u_box=upper_box))
    if answer.status == INCONSISTENT:  # "constraints are inconsistent, no solution"
        return None
    if answer.status == NOT_CONVEX:  # "matrix G is not positive definite": a damping too small for the rows' scale
        raise SolverError(f"an IK step's QP is not strictly convex ({answer.message}): raise the damping", solver="quadprog",
                          status=answer.message)
    return answer.x


def _null_space(A: np.ndarray) -> np.ndarray:
    """Orthonormal basis of A's null space, Shape (n, r)."""
    _, s, Vt = np.linalg.svd(A)
    rank = int(np.sum(s > NULL_SPACE_RCOND * (s[0] if len(s) else 1.0)))
    return Vt[rank:].T


def prioritised_step(
    A: np.ndarray,
    e: np.ndarray,
    damping: float,
    B: np.ndarray,
    f: np.ndarray,
    C: np.ndarray,
    d: np.ndarray,
    lower: np.ndarray,
    upper: np.ndarray,
) -> np.ndarray:
    """The step x: level 1 min |A x - e|² + damping²|x|², then level 2 min |B x - f|² in its null space.

    Args:
        A: Shape (k1, n): level-1 task rows.
        e: Shape (k1,): level-1 targets.
        damping: Level-1 damping (Levenberg-Marquardt), > 0.
        B: Shape (k2, n): level-2 task rows.
        f: Shape (k2,): level-2 targets.
        C: Shape (m, n): hard inequality rows, C x >= d.
        d: Shape (m,): their bounds.
        lower: Shape (n,): hard lower bound on x (<= 0).
        upper: Shape (n,): hard upper bound on x (>= 0).

    Returns:
        Shape (n,). When the inequalities cannot all hold within the box (a vertex too deep to come
        out in one step), they become least-squares rows of level 1 for this step instead, and
        level 2 moves only in the null space of all of level 1's rows.

    Raises:
        SolverError: A level's QP is not strictly convex (`damping` too small for A's scale).
    """
    n = A.shape[1]
    H1 = A.T @ A + damping**2 * np.eye(n)
    x1 = _solve_qp(H1, -A.T @ e, C, d, lower, upper)
    if x1 is None:  # soften: the inequalities join level 1 as targets (and level 2 keeps out of them)
        A, e = np.vstack([A, C]), np.concatenate([e, d])
        x1 = _solve_qp(A.T @ A + damping**2 * np.eye(n), -A.T @ e, C[:0], d[:0], lower, upper)
        C, d = C[:0], d[:0]
        if x1 is None:
            return np.zeros(n)
    N = _null_space(A)
    if N.shape[1] == 0:
        return x1
    BN = B @ N
    H2 = BN.T @ BN + LEVEL2_DAMPING**2 * np.eye(N.shape[1])
    g2 = BN.T @ (B @ x1 - f)
    # the box on x = x1 + N z becomes rows of N
    C2 = np.vstack([C @ N, N, -N])
    d2 = np.concatenate([d - C @ x1, lower - x1, x1 - upper])
    z = _solve_qp(H2, g2, C2, d2, np.full(N.shape[1], -INFINITY), np.full(N.shape[1], INFINITY))
    return x1 if z is None else x1 + N @ z
