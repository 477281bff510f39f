"""Facets of the convex hull of a full-dimensional point set, one per facet (Quickhull via Qhull).

* `hull_facets`: the facets of conv(points).
* `origin_hull`: the facets of conv({0} and some vectors), which give the facets of the cone the
  vectors span whatever its shape (pointed, containing a line or a half-space, or everything).
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import ConvexHull, QhullError

try:  # scipy's low-level Qhull: its non-triangulated facets need no merging (about 15 % faster)
    from scipy.spatial._qhull import _Qhull
except ImportError:  # pragma: no cover - a scipy without it uses the public ConvexHull
    _Qhull = None

from .exceptions import SolverError
from .tolerances import FACET_TIGHTNESS_TOL, ROW_MERGE_TOL

#: Qhull's options, in the order tried. 'Qx' (exact pre-merges, what ConvexHull passes in 5-D and
#: up) first. Nearly coplanar points, such as the corners of one surface that share a frame, can
#: make it stop on a duplicated ridge (QH6271, seen on a valid 14-contact configuration found by
#: fuzzing), or stop on a wide merge (QH6347); then 'Q14' merges the pinched vertices that create
#: the duplicated ridge, and 'Q12' accepts the wide merge. None of them joggles the input; the
#: answer of a retry is checked.
_OPTIONS_5D = (b"Qx", b"Qx Q14", b"Qx Q12")
_OPTIONS_LOW = (b"", b"Q14", b"Q12")

#: Qhull's messages for the failures a retry with other options can mend: a duplicated ridge
#: (QH6271), and a wide merge of facets a hair apart (QH6347, seen on the hull of the origin and a
#: cone pointed by 1e-9, whose 196 facets 'Q14' then finds tight).
_RETRYABLE = ("QH6271", "QH6347")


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
    ladder = _OPTIONS_5D if e > 4 else _OPTIONS_LOW
    for attempt, options in enumerate(ladder):
        try:
            eq = _merged_facets(points, options)
            if eq is None:
                eq = merge_rows(ConvexHull(points, qhull_options=options.decode() or None).equations)
        except QhullError as exc:
            message = str(exc).strip()
            if any(code in message for code in _RETRYABLE) and attempt < len(ladder) - 1:
                continue
            first = message.splitlines()[0]
            raise SolverError(f"qhull failed on {n} points in {e}-D: {first}", solver="qhull", status=message) from None
        if attempt:
            _check_tight(points, eq, options)
        return eq[:, :e], eq[:, e]
    raise AssertionError("unreachable: the last options either answer or raise")  # pragma: no cover


def origin_hull(H: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The facets of conv({0} and the columns of H) as n . x <= h: unit outward normals n, offsets h.

    Near the origin this hull coincides with cone(H), so its facets through the origin (h = 0, up to
    rounding) are exactly the facets of cone(H), and there are none when the origin is inside
    (cone(H) is everything). Nothing is divided by a margin: with unit columns the points stay on
    the unit sphere and the origin however thin or degenerate the cone is.

    Args:
        H: Shape (e, N), columns of order one (unit preferred) that linearly span R^e.

    Returns:
        (n, h): shapes (k, e) and (k,); h >= 0 up to rounding (the origin is one of the points).

    Raises:
        SolverError: Qhull failed (see `hull_facets`).
    """
    e = H.shape[0]
    a, c = hull_facets(np.vstack([np.zeros((1, e)), H.T]))
    return a, -c


def _check_tight(points: np.ndarray, eq: np.ndarray, options: bytes) -> None:
    """After a retry: every facet holds every point and touches at least e of them (a facet of a hull in R^e)."""
    e = points.shape[1]
    dist = points @ eq[:, :e].T + eq[:, e]
    on_facet = (np.abs(dist) <= FACET_TIGHTNESS_TOL).sum(axis=0)
    if float(dist.max()) > FACET_TIGHTNESS_TOL or int(on_facet.min()) < e:
        raise SolverError(f"qhull with options '{options.decode()}' gave facets that are not tight (a wide merge)",
                          solver="qhull", status="facet check failed")


def _merged_facets(points: np.ndarray, options: bytes) -> np.ndarray | None:
    """Qhull's facet hyperplanes without triangulation, or None when the interface is not there."""
    if _Qhull is None:
        return None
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
