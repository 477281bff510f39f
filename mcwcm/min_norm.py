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
from scipy.linalg.lapack import dgesv

#: Wolfe's stopping rule: x is the nearest point when x . x - min_j x . h_j is at most this times
#: max_j |h_j|^2. Rounding of x . h on unit points is about 1e-16; 1e-12 stops at the optimum to
#: far better than the direction needs (it is only used when its margin is checked to be >= 1e-2).
WOLFE_TOL = 1e-12

#: Major steps before giving up (the caller then takes the LP). Wolfe's algorithm needs a few
#: more steps than the corral size on the cones met here (measured: 2-21 corral solves on 50 sets
#: of the benchmark's random families, 12 x 4 and 32 x 8, in R^3 and R^6); cycling by rounding is
#: what the cap guards against.
WOLFE_MAX_STEPS = 200

_INF = float("inf")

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
    Ht = np.ascontiguousarray(H.T)  # one point per row: x . h for all points is one product
    sq = np.einsum("ij,ij->i", Ht, Ht)
    stop = WOLFE_TOL * float(sq.max())
    first = int(np.argmin(sq))
    support = [first]
    weights = np.ones(1)
    x = Ht[first].copy()
    xx = float(sq[first])
    # each numpy call costs about a microsecond here, as much as the arithmetic of a corral of
    # seven points in R^6: a step makes as few calls as it can (measured: 30 us a step before)
    for _ in range(WOLFE_MAX_STEPS):
        values = Ht.dot(x)  # ndarray.dot: half the call overhead of @ on these sizes, the same BLAS call
        j = int(values.argmin())
        if xx - float(values[j]) <= stop or j in support:
            return x, np.array(support), weights
        support.append(j)
        while True:  # minor steps: the corral's affine nearest point, kept inside its hull
            Q = Ht.take(support, 0)  # a third of Ht[support]'s cost on a short list
            found = _affine_nearest(Q)
            if found is None:
                return None
            mu, smallest = found
            if smallest > _WEIGHT_FLOOR:
                weights = mu
                break
            if weights.shape[0] < mu.shape[0]:
                weights = np.append(weights, 0.0)  # the point just added enters with weight zero
            out = mu <= _WEIGHT_FLOOR  # those that would leave the hull: stop where the first reaches zero
            theta = float(np.min(weights[out] / np.maximum(weights[out] - mu[out], _WEIGHT_FLOOR)))
            weights = weights + theta * (mu - weights)
            keep = weights > _WEIGHT_FLOOR
            support = [s for s, k in zip(support, keep.tolist(), strict=True) if k]
            weights = weights[keep] / weights[keep].sum()
        x = weights.dot(Q)
        xx = float(x.dot(x))
    return None


def _bordered(s: int) -> np.ndarray:
    """[[0, 1], [1^T, 0]] of size s + 1: the optimality system's border, its Gram block left zero."""
    K = np.ones((s + 1, s + 1))
    K[:s, :s] = 0.0
    K[s, s] = 0.0
    return K


#: The border of `_affine_nearest`'s system and its right-hand side e_s, per corral size s
#: (at most d + 1 = 7 in R^6; larger corrals, in higher dimensions, are made when met).
_BORDERS = {s: _bordered(s) for s in range(1, 9)}
_RHS = {s: np.eye(s + 1)[s] for s in range(1, 9)}


def _affine_nearest(Q: np.ndarray) -> tuple[np.ndarray, float] | None:
    """Weights mu (summing to one) of the point of aff(rows of Q) nearest the origin, and min(mu); or None.

    From the optimality system [[Q Q^T, 1], [1^T, 0]] [mu; nu] = [0; 1] (which also holds when
    the affine hull holds the origin: d + 1 points in R^d), solved by LAPACK's dgesv directly:
    numpy's solve costs ten times more on a 7 x 7 system, in its checks. None when the system is
    singular (affinely dependent rows, by rounding).
    """
    s = Q.shape[0]
    border = _BORDERS.get(s)
    if border is None:
        border = _BORDERS.setdefault(s, _bordered(s))
        _RHS.setdefault(s, np.eye(s + 1)[s])
    K = border.copy()
    K[:s, :s] = Q.dot(Q.T)
    _, _, sol, info = dgesv(K, _RHS[s], overwrite_a=1)
    mu = sol[:s]
    if info != 0 or not -_INF < float(mu.sum()) < _INF:
        return None
    return mu, float(mu.min())
