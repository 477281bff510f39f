"""Small linear-algebra helpers: cross-product matrices, ranks and orthonormal bases."""

from __future__ import annotations

import numpy as np

from .tolerances import CLEAR_RANK_RTOL, POSITIVE_DEPENDENCY_MIN, RANK_RTOL


def skew(v: np.ndarray) -> np.ndarray:
    """The cross-product matrix [v]x, with [v]x @ w == cross(v, w).

    Args:
        v: Shape (3,).

    Returns:
        Shape (3, 3).
    """
    x, y, z = v
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def cross3(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The cross product of two Shape (3,) vectors, a x b: `np.cross` for the one case a tick needs.

    `np.cross` checks and broadcasts its arguments, which for two 3-vectors costs some ten times
    the arithmetic.
    """
    a0, a1, a2 = a.tolist()  # Python floats: the same IEEE products, without numpy's per-scalar overhead
    b0, b1, b2 = b.tolist()
    return np.array([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0])


def cross_rows(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row by row cross products a x b, bit for bit `np.cross`'s, at a fraction of its overhead.

    Args:
        a: Shape (n, 3) or (3,) (a (3,) one is crossed with every row of `b`).
        b: Shape (n, 3) or (3,).

    Returns:
        Shape (n, 3), or (3,) if both are.
    """
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    return np.stack([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0], axis=-1)


def span_and_complement(A: np.ndarray, rtol: float = RANK_RTOL) -> tuple[np.ndarray, np.ndarray]:
    """Orthonormal bases of the column space of A and of its orthogonal complement.

    Args:
        A: Shape (d, n).
        rtol: Singular values at most rtol times the largest count as zero.

    Returns:
        (span, complement): shapes (d, r) and (d, d - r), where r is the numerical rank.
    """
    d = A.shape[0]
    if A.shape[1] == 0:
        return np.zeros((d, 0)), np.eye(d)
    U, s, _ = np.linalg.svd(A, full_matrices=True)
    r = int(np.sum(s > rtol * s[0])) if s[0] > 0 else 0
    return U[:, :r], U[:, r:]


def positive_null_combination(A: np.ndarray, start: np.ndarray | None = None) -> tuple[np.ndarray, float] | None:
    """A strictly positive alpha with A alpha = 0, if the candidate is one; else None.

    The candidate is `start` (by default the all-ones vector) projected onto the null space of A,
    alpha = start - A^T (A A^T)^-1 A start (one eigendecomposition of A A^T, which also gives
    sigma_min). It counts only when every entry stays above POSITIVE_DEPENDENCY_MIN: with a trivial
    null space alpha is rounding noise (about 1e-16), which must not pass for a dependency.

    Args:
        A: Shape (r, N), columns of order one.
        start: Shape (N,), entries of order one or more: a near-dependency to polish (such as an
            LP's dual), or None for the all-ones vector.

    Returns:
        (alpha, sigma_min): shape (N,) and the smallest singular value of A; or None (also when
        A is not clearly of full row rank, see CLEAR_RANK_RTOL).
    """
    eig, V = np.linalg.eigh(A @ A.T)
    if eig[0] <= CLEAR_RANK_RTOL * eig[-1]:  # not clearly full rank: leave it to the exact methods
        return None
    base = np.ones(A.shape[1]) if start is None else start
    alpha = base - A.T @ (V @ ((V.T @ (A @ base)) / eig))
    if alpha.min() > POSITIVE_DEPENDENCY_MIN and np.abs(A @ alpha).max() < POSITIVE_DEPENDENCY_MIN * 1e-3:
        return alpha, float(np.sqrt(eig[0]))
    return None


def positive_combination_depth(A: np.ndarray, start: np.ndarray | None = None) -> float:
    """A lower bound of the inradius of conv(columns of A) about the origin, or 0.

    alpha from `positive_null_combination` satisfies A alpha = r (rounding, |r| tiny), alpha > 0.
    For any unit d, sum_j alpha_j (d . a_j) = d . r, so the negative terms balance the positive ones
    up to |r|, and both together are at least min(alpha) |A^T d|_1 >= min(alpha) sigma_min(A); hence
    some column has d . a_j <= -(min(alpha) sigma_min - |r|) / (2 sum(alpha)): the bound returned.
    It is positive only when the columns positively span their space at least that deep.

    Args:
        A: Shape (r, N), unit columns (the bound is a distance on their scale).
        start: Shape (N,), optional: the candidate to polish (`positive_null_combination`).
    """
    found = positive_null_combination(A, start)
    if found is None:
        return 0.0
    alpha, sigma_min = found
    residual = float(np.linalg.norm(A @ alpha))
    return max(0.0, (float(alpha.min()) * sigma_min - residual) / (2.0 * float(alpha.sum())))


def complement_of_direction(y: np.ndarray) -> np.ndarray:
    """An orthonormal basis of the hyperplane orthogonal to a unit vector y.

    Uses a Householder reflection, so the basis is exact to rounding in any dimension.

    Args:
        y: Shape (d,), unit norm.

    Returns:
        Shape (d, d - 1); its columns are orthonormal and orthogonal to y.
    """
    d = y.shape[0]
    e = np.zeros(d)
    i = int(np.argmax(np.abs(y)))
    e[i] = 1.0
    w = y - np.sign(y[i]) * e
    nw = np.linalg.norm(w)
    H = np.eye(d) if nw == 0 else np.eye(d) - 2.0 * np.outer(w, w) / (nw * nw)
    # H maps e_i to +-y, so the other columns of H span y's complement.
    return np.delete(H, i, axis=1)


def rotation_from_z(normal: np.ndarray) -> np.ndarray:
    """The smallest rotation that takes the world z axis onto a unit normal.

    Its third column is the normal; for normal = +z it is the identity and for -z a half turn
    about the x axis. Rodrigues' formula about z x n.

    Args:
        normal: Shape (3,), unit norm.

    Returns:
        Shape (3, 3), orthonormal with det +1.
    """
    x, y, c = (float(a) for a in normal)
    if c < -1.0 + 1e-12:
        return np.diag([1.0, -1.0, -1.0])
    # I + K + K^2 / (1 + c) with K = [z x n]x, written out
    h = 1.0 / (1.0 + c)
    return np.array([[1.0 - x * x * h, -x * y * h, x], [-x * y * h, 1.0 - y * y * h, y], [-x, -y, c]])
