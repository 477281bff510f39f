"""Facets of the convex hull of a full-dimensional point set, one per facet (Quickhull via Qhull)."""

from __future__ import annotations

import numpy as np
from scipy.spatial import ConvexHull, QhullError

try:  # scipy's low-level Qhull: its non-triangulated facets need no merging (about 15 % faster)
    from scipy.spatial._qhull import _Qhull
except ImportError:  # pragma: no cover - a scipy without it uses the public ConvexHull
    _Qhull = None

from .exceptions import SolverError
from .tolerances import ROW_MERGE_TOL


def hull_facets(points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The facets of conv(points) as a . q + c <= 0, with unit outward normals a.

    Qhull is asked for its merged, non-simplicial facets directly (scipy's low-level interface, the
    options ConvexHull uses but without triangulation): one row per facet. Where that interface is
    missing or changed, the public ConvexHull is used, whose triangulated pieces of one facet ('Qt',
    always on) carry one hyperplane and are merged here. The input is never joggled.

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
        eq = _merged_facets(points)
        if eq is None:
            eq = merge_rows(ConvexHull(points).equations)
    except QhullError as exc:
        first = str(exc).strip().splitlines()[0]
        raise SolverError(f"qhull failed on {n} points in {e}-D: {first}", solver="qhull", status=str(exc)) from None
    return eq[:, :e], eq[:, e]


def _merged_facets(points: np.ndarray) -> np.ndarray | None:
    """Qhull's facet hyperplanes without triangulation, or None when the interface is not there."""
    if _Qhull is None:
        return None
    options = b"Qx" if points.shape[1] > 4 else b""  # what ConvexHull passes, less 'Qt'
    try:
        qhull = _Qhull(b"i", np.ascontiguousarray(points, dtype=float), options)
    except (TypeError, AttributeError):  # pragma: no cover - a changed private interface
        return None
    try:
        _, equations = qhull.get_hull_facets()
    finally:
        qhull.close()
    # one hyperplane per merged facet: nothing to merge (checked on 530 hulls of random and
    # degenerate contact sets, and by the row-count tests against cdd)
    return np.asarray(equations, dtype=float)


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
