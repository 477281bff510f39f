"""The point of a polytope nearest the origin (Wolfe's algorithm), for a cone's best-centred direction.

For unit generators h_j of a cone, the point x* of conv{h_j} nearest the origin gives the best
centred direction: y* = x* / |x*| maximises min_j y . h_j, and that maximum is |x*| (0 when the
cone is not pointed). Any x in conv{h_j} bounds it from above, since for every unit y,
min_j y . h_j <= y . x <= |x|. `mcwcm.cone` uses both facts: y* replaces an LP (HiGHS, about 2 ms
with scipy's overhead) when it is well centred, and |x| < WELL_CENTRED_MARGIN proves that no
direction is, without any LP.

Wolfe's algorithm (P. Wolfe, "Finding the nearest point in a polytope", Math. Programming 11,
1976) keeps a corral: at most d + 1 affinely independent points whose affine hull's nearest point to
the origin lies inside their convex hull. A major step adds the point that most reduces x . h, a
minor step drops corral points whose weight would turn negative. It ends after finitely many
steps; in R^6 the corral holds at most seven points, so each step is a matrix-vector product and
a 7 x 7 solve.
"""

from __future__ import annotations

import numpy as np

from .compiled import FLOAT, INT, MATRIX, helper, kernel

#: Wolfe's stopping rule: x is the nearest point when x . x - min_j x . h_j is at most this times
#: max_j |h_j|^2. Rounding of x . h on unit points is about 1e-16; 1e-12 stops at the optimum to
#: far better than the direction needs (its margin is always checked by the caller).
WOLFE_TOL = 1e-12

#: Major steps before giving up (the caller then takes another method). Wolfe's algorithm needs a
#: few more steps than the corral size on the cones met here (measured: 2-21 corral solves on 50
#: sets of the benchmark's random families, 12 x 4 and 32 x 8, in R^3 and R^6); cycling by
#: rounding is what the cap guards against.
WOLFE_MAX_STEPS = 200

#: A corral weight at or below this is zero: the point leaves the corral (weights sum to one).
_WEIGHT_FLOOR = 1e-14


def nearest_point(H: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
    """The point of conv(columns of H) nearest the origin.

    Args:
        H: Shape (d, N), N >= 1, finite columns of order one (unit preferred).

    Returns:
        (x, support, weights): x shape (d,), support the corral's column indices (shape (s,)),
        weights shape (s,), > 0 and summing to one, with x = H[:, support] @ weights. None when
        the steps ran out or a corral's linear system was singular (rounding); the caller then
        uses another method.
    """
    x, support, weights = _wolfe(np.ascontiguousarray(H.T, dtype=float), WOLFE_TOL, WOLFE_MAX_STEPS)
    return None if support.shape[0] == 0 else (x, support, weights)


@helper
def _dot(a, b):
    """The dot product a . b, summed in order: numpy's @ on short vectors calls BLAS, whose call costs more than the sum."""
    total = 0.0
    for i in range(a.shape[0]):
        total += a[i] * b[i]
    return total


@helper
def _affine_nearest(Ht, support, s, mu):
    """Weights mu[:s] (summing to one) of the point of aff(Ht[support[:s]]) nearest the origin; False if singular.

    The optimality system [[Q Q^T, 1], [1^T, 0]] [mu; nu] = [0; 1] with Q = Ht[support[:s]] (it
    also holds when the affine hull holds the origin: d + 1 points in R^d), by Gaussian elimination
    with partial pivoting, as LAPACK's dgesv does. False when a pivot is zero or the weights are
    not finite (affinely dependent points, by rounding).
    """
    m = s + 1
    K = np.zeros((m, m))
    b = np.zeros(m)
    for a in range(s):
        for c in range(a, s):
            K[a, c] = K[c, a] = _dot(Ht[support[a]], Ht[support[c]])
        K[a, s] = K[s, a] = 1.0
    b[s] = 1.0
    for col in range(m):
        pivot = col
        for r in range(col + 1, m):
            if abs(K[r, col]) > abs(K[pivot, col]):
                pivot = r
        if K[pivot, col] == 0.0:
            return False
        if pivot != col:
            for c in range(m):
                K[col, c], K[pivot, c] = K[pivot, c], K[col, c]
            b[col], b[pivot] = b[pivot], b[col]
        for r in range(col + 1, m):
            f = K[r, col] / K[col, col]
            for c in range(col, m):
                K[r, c] -= f * K[col, c]
            b[r] -= f * b[col]
    for r in range(m - 1, -1, -1):
        total = b[r]
        for c in range(r + 1, m):
            total -= K[r, c] * b[c]
        b[r] = total / K[r, r]
    total = 0.0
    for a in range(s):
        mu[a] = b[a]
        total += b[a]
    return np.isfinite(total)


@kernel(MATRIX, FLOAT, INT)
def _wolfe(Ht, tol, max_steps):
    """Wolfe's steps on the points Ht (Shape (N, d), one per row): (x, support, weights), an empty support on failure."""
    n, d = Ht.shape
    cap = d + 2  # a corral holds at most d + 1 points, and one more while it takes in a new one
    support = np.empty(cap, dtype=np.int64)
    weights = np.empty(cap)
    mu = np.empty(cap)
    failed = (np.zeros(d), np.empty(0, dtype=np.int64), np.empty(0))
    sq = np.empty(n)
    for i in range(n):
        sq[i] = _dot(Ht[i], Ht[i])
    stop = tol * sq.max()
    first = int(np.argmin(sq))
    s = 1
    support[0], weights[0] = first, 1.0
    x = Ht[first].copy()
    xx = sq[first]
    for _ in range(max_steps):
        j, lowest = 0, np.inf
        for i in range(n):  # the major step: the point that most reduces x . h
            value = _dot(Ht[i], x)
            if value < lowest:
                j, lowest = i, value
        known = False
        for k in range(s):
            known = known or support[k] == j
        if xx - lowest <= stop or known:
            return x, support[:s].copy(), weights[:s].copy()
        if s == cap:
            return failed
        support[s], weights[s] = j, 0.0  # the new point enters with weight zero
        s += 1
        while True:  # minor steps: the corral's affine nearest point, kept inside its hull
            if not _affine_nearest(Ht, support, s, mu):
                return failed
            smallest = mu[:s].min()
            if smallest > _WEIGHT_FLOOR:
                weights[:s] = mu[:s]
                break
            theta = np.inf  # move towards mu until the first weight that would turn negative reaches zero
            for k in range(s):
                if mu[k] <= _WEIGHT_FLOOR:
                    theta = min(theta, weights[k] / max(weights[k] - mu[k], _WEIGHT_FLOOR))
            kept, total = 0, 0.0
            for k in range(s):
                w = weights[k] + theta * (mu[k] - weights[k])
                if w > _WEIGHT_FLOOR:
                    support[kept], weights[kept] = support[k], w
                    kept += 1
                    total += w
            if kept == 0:  # rounding took every weight to zero: no corral is left to continue from
                return failed
            s = kept
            weights[:s] /= total
        x = np.zeros(d)
        for k in range(s):
            for c in range(d):
                x[c] += weights[k] * Ht[support[k], c]
        xx = _dot(x, x)
    return failed
