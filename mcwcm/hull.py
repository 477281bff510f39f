"""Facets of the convex hull of a full-dimensional point set, one per facet (Quickhull via Qhull)."""

from __future__ import annotations

import numpy as np
from scipy.spatial import ConvexHull, QhullError

from .exceptions import SolverError
from .tolerances import ROW_MERGE_TOL


def hull_facets(points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The facets of conv(points) as a . q + c <= 0, with unit outward normals a.

    Qhull triangulates non-simplicial facets (scipy always passes 'Qt'); the triangles of one facet
    carry one hyperplane, so they are merged here into a single facet. The input is never joggled.

    Args:
        points: Shape (n, e), e >= 1; the points must affinely span R^e.

    Returns:
        (a, c): shapes (k, e) and (k,).

    Raises:
        SolverError: Qhull failed (e.g. the points are flat); carries Qhull's message as status.
    """
    n, e = points.shape
    if e == 1:
        q = points[:, 0]
        return np.array([[-1.0], [1.0]]), np.array([q.min(), -q.max()])
    try:
        hull = ConvexHull(points)
    except QhullError as exc:
        first = str(exc).strip().splitlines()[0]
        raise SolverError(f"qhull failed on {n} points in {e}-D: {first}", solver="qhull", status=str(exc)) from None
    eq = merge_rows(hull.equations)
    return eq[:, :e], eq[:, e]


def merge_rows(rows: np.ndarray, tol: float = ROW_MERGE_TOL) -> np.ndarray:
    """Drop repeated rows: after a lexicographic sort, each row within tol of its predecessor.

    Qhull's triangulated pieces of one facet carry bitwise-identical hyperplanes, so they become
    neighbours in the sort and collapse to one row. (Measured on 255 hulls of random and
    degenerate contact sets: no two distinct facets closer than 3e-6, so no looser merge is needed;
    the row-count tests against cdd guard this.)

    Args:
        rows: Shape (k, d).
        tol: Euclidean distance below which a row repeats its predecessor.

    Returns:
        Shape (k', d), k' <= k, sorted lexicographically.
    """
    if rows.shape[0] <= 1:
        return rows
    rows = rows[np.lexsort(rows.T[::-1])]
    step = rows[1:] - rows[:-1]
    keep = np.ones(rows.shape[0], dtype=bool)
    keep[1:] = np.einsum("ij,ij->i", step, step) > tol * tol
    return rows[keep]
