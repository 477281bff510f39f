"""The exact, minimal H-representation of a finitely generated cone: the heart of the WCM.

For generators g_j (columns of G, shape (d, N)) the cone C = {G a : a >= 0} is written as

    E x = 0        (equality rows: C lies in a proper subspace when G has rank < d)
    A x >= 0       (one unit row per facet of C, none redundant)

Case by case (the paper's section 3 and the cases it leaves open; docs/equations.md):

* Fast path, the paper's second case: G has full rank and a y with y . g_j > 0 for all j is known
  (y = (v, 0) from the force cone). Every generator is scaled to y . g = 1, the points are written
  in an orthonormal frame of y's complement (the paper's R_v frame when y = (v, 0)) and the facets
  of their (d-1)-dimensional hull are the facets of C.
* Lower-dimensional cones (one contact, contacts on a line): the hull is taken in the cone's own
  linear span, and the span's complement gives the equality rows.
* The whole span (a chimney: every wrench feasible): certified without an LP by a strictly
  positive combination of the generators that sums to zero.
* Otherwise, no y known, or cones that contain a line: one LP (max-support, Goldman-Tucker) splits the
  generators into those in the lineality space L of C and the others, and gives a y that is
  positive on the others. C = L + (pointed cone in the complement of L), whose hull gives the
  inequality rows; C = R^d gives none.
* Thin or degenerate cones, where no direction is positive on every generator by a usable margin
  (every y makes less than WELL_CENTRED_MARGIN with some generator: the cone is pointed by a hair,
  or it is not pointed at all, e.g. contacts exactly where the duals of their pyramids meet): the
  facets through the origin of conv({0} and the generators) are the facets of C, and the rank of
  the rows gives the lineality. Nothing is divided by a margin there, and nothing is perturbed.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .exceptions import SolverError
from .hull import hull_facets, origin_hull
from .linalg import complement_of_direction, positive_combination_depth, span_and_complement
from .lp import centred_direction, max_support_direction
from .tolerances import CLEAR_RANK_RTOL, GENERATOR_CHECK_TOL, ORIGIN_FACET_TOL, RANK_RTOL, WELL_CENTRED_MARGIN


@dataclass(frozen=True)
class ConeFacets:
    """An H-representation of a cone in R^d.

    Attributes:
        inequalities: Shape (k, d), unit rows, one per facet: A x >= 0.
        equalities: Shape (e, d), orthonormal rows: E x = 0 (empty when the cone is full-dimensional).
        dimension: Dimension of the cone's linear span, d - e.
        lineality: Dimension of the largest subspace the cone contains (0 for a pointed cone).
        used_lp: True when the max-support LP was needed (no y was known to be positive).
    """

    inequalities: np.ndarray
    equalities: np.ndarray
    dimension: int
    lineality: int
    used_lp: bool


def cone_facets(G: np.ndarray, y: np.ndarray | None = None, frame: np.ndarray | None = None) -> ConeFacets:
    """The facets and equalities of cone(G).

    Args:
        G: Shape (d, N): the generators, one per column, none zero.
        y: Shape (d,), optional: a vector claimed to satisfy y . g_j > 0 for every generator; it is
            checked, and ignored if the claim fails.
        frame: Shape (d, d-1), optional: an orthonormal basis of y's complement to use on the fast
            path (the paper's R_v frame); by default a Householder basis.

    Returns:
        ConeFacets.

    Raises:
        SolverError: a solver failed, or the rows fail the check that every generator satisfies them.
    """
    d = G.shape[0]
    Gs = G / np.sqrt((G * G).sum(axis=0))  # unit generators: the same cone, and order-one numbers for every tolerance
    y_ok = y is not None and float(np.min(y @ Gs)) > 0.0
    if y_ok and _clearly_full_rank(Gs):
        span, complement = None, np.zeros((d, 0))
    else:
        span, complement = span_and_complement(Gs, RANK_RTOL)
    r = d if span is None else span.shape[1]
    if r == d and y_ok:
        A, lineality = _centred_facets(Gs, y, frame)
        result = ConeFacets(A, np.zeros((0, d)), d, lineality, used_lp=False)
    else:
        H = span.T @ Gs  # coordinates in the span, shape (r, N)
        used_lp = False
        if y_ok:
            Ar, lineality = _centred_facets(H, span.T @ y, None)
        elif positive_combination_depth(H) > ORIGIN_FACET_TOL:  # a strictly positive dependency, deep enough:
            Ar, lineality = np.zeros((0, r)), r  # the cone is its whole span
        else:
            Ar, lineality = _split_facets(H)
            used_lp = True
        result = ConeFacets(Ar @ span.T, complement.T.copy(), r, lineality, used_lp=used_lp)  # orthonormal: rows stay unit
    _check_generators(result, Gs)
    return result


def _split_facets(H: np.ndarray) -> tuple[np.ndarray, int]:
    """The facets of a full-dimensional cone(H) in R^r and its lineality, with no y known.

    The max-support LP splits the generators into those in the lineality space L (J0) and the
    others; the rows are those of the pointed rest in L's complement (`_centred_facets`). The LP
    only proposes J0: its generators must positively span L with a depth above ORIGIN_FACET_TOL
    (`positive_combination_depth`, from the LP's own dual weights polished onto the null space), or
    L would hold directions that are not in the cone. When the split is not certified, or HiGHS
    stops on it (seen on a cone within 1e-10 of the edge of being everything), the rows come from
    the hull with the origin instead, which needs no LP.

    Returns:
        (rows, lineality): rows shape (k, r), unit.
    """
    r = H.shape[0]
    try:
        yr, inside_lineality, weights = max_support_direction(H)
    except SolverError:
        return _facets_through_origin(H)
    lineality, lin_complement = 0, np.eye(r)
    if inside_lineality.any():
        lin_basis, lin_complement = span_and_complement(H[:, inside_lineality], RANK_RTOL)
        J0 = lin_basis.T @ H[:, inside_lineality]  # unit columns in L's own coordinates
        if positive_combination_depth(J0, weights[inside_lineality]) <= ORIGIN_FACET_TOL:
            return _facets_through_origin(H)  # the split is not certified (seen: a cone pointed by 1e-10, all in J0)
        lineality = lin_basis.shape[1]
    if lineality == r:
        return np.zeros((0, r)), r
    Q = lin_complement  # (r, r - l)
    rows, more_lineality = _centred_facets(Q.T @ H[:, ~inside_lineality], Q.T @ yr, None)
    # a line the split missed (a cone within rounding of one) adds to the lineality
    return rows @ Q.T, lineality + more_lineality  # orthonormal: rows stay unit


def _clearly_full_rank(Gs: np.ndarray) -> bool:
    """True when Gs (unit columns) has full row rank by a wide margin.

    That is, the smallest eigenvalue of Gs Gs^T is above CLEAR_RANK_RTOL times the largest
    (singular values within 1e-4). Cheaper than an SVD; anything closer goes through the SVD with
    RANK_RTOL.
    """
    eig = np.linalg.eigvalsh(Gs @ Gs.T)
    return bool(eig[0] > CLEAR_RANK_RTOL * eig[-1])


def _centred_facets(H: np.ndarray, y: np.ndarray, frame: np.ndarray | None) -> tuple[np.ndarray, int]:
    """The facets of cone(H) in R^e and its lineality, for a cone believed pointed with y . h_j > 0.

    `_pointed_facets` with y when y is well centred, else (or when Qhull fails) with the
    best-centred y; when even that one makes less than WELL_CENTRED_MARGIN with some generator, or
    Qhull fails again, `_facets_through_origin`.

    Each generator is scaled by 1 / (y_hat . h): a y nearly orthogonal to some generator spreads the
    projected points over a factor 1 / margin, and Qhull's merging then loses facets of nearly
    coplanar points (seen: margin 2.6e-4, points 440 apart, a duplicated-ridge error; with the
    centred y, margin 0.107 and the exact 619 facets cdd finds). The cone and its facets do not
    depend on y, only the conditioning does. A cone whose best margin is a hair (1e-9 and less on
    contacts just inside the edge of positively spanning R^3) or nothing (a cone with a line, which
    a given y of rounding size, 1e-17, let through) has no usable y at all.

    Returns:
        (rows, lineality): rows shape (k, e), unit; lineality 0 unless the cone contains a subspace.
    """
    margin = float(np.min((y / np.linalg.norm(y)) @ H))
    if margin >= WELL_CENTRED_MARGIN:
        try:
            return _pointed_facets(H, y, frame), 0
        except SolverError:
            pass
    from .min_norm import nearest_point  # compiled: numba is imported only when a cone needs it

    nearest = nearest_point(H)
    if nearest is not None:
        x = nearest[0]
        reach = float(np.sqrt(x @ x))  # no unit y does better than this (x is in conv(H))
        if reach < WELL_CENTRED_MARGIN:
            return _facets_through_origin(H)
        centred_margin = float(np.min((x / reach) @ H))
        if centred_margin >= WELL_CENTRED_MARGIN:
            try:
                return _pointed_facets(H, x / reach, None), 0
            except SolverError:
                pass
    centred, centred_margin = centred_direction(H)
    if centred is not None and centred_margin >= WELL_CENTRED_MARGIN:
        try:
            return _pointed_facets(H, centred, None), 0
        except SolverError:
            pass
    return _facets_through_origin(H)


def _facets_through_origin(H: np.ndarray) -> tuple[np.ndarray, int]:
    """The facets of a full-dimensional cone(H) in R^e and its lineality, of any shape, from `origin_hull`.

    A hull facet is a facet of the cone when the origin lies on it (offset within ORIGIN_FACET_TOL);
    the others cap the hull. The lineality space is where every row vanishes: e minus the rank of
    the rows (e when there is no row, the cone is R^e).

    Returns:
        (rows, lineality): rows shape (k, e), unit, A x >= 0.
    """
    e = H.shape[0]
    normals, offsets = origin_hull(H)
    rows = -normals[offsets <= ORIGIN_FACET_TOL]
    if not len(rows):
        return np.zeros((0, e)), e
    return rows, e - span_and_complement(rows.T, RANK_RTOL)[0].shape[1]


def _pointed_facets(H: np.ndarray, y: np.ndarray, frame: np.ndarray | None) -> np.ndarray:
    """Facets of a pointed, full-dimensional cone in R^e given y with y . h_j > 0.

    Each generator is scaled to y_hat . h = 1 (eqs. 7-8); its coordinates in y_hat's complement are
    the points whose hull (eq. 10) gives a . q + c <= 0, i.e. the row -(B a + c y_hat) (eq. 12).

    Returns:
        Shape (k, e), unit rows.
    """
    e = H.shape[0]
    y_hat = y / np.linalg.norm(y)
    if e == 1:
        return np.sign(y_hat).reshape(1, 1)
    B = complement_of_direction(y_hat) if frame is None else frame
    points = (B.T @ (H / (y_hat @ H))).T
    a, c = hull_facets(points)
    rows = -(a @ B.T + c[:, None] * y_hat)
    # a is unit and B a is orthogonal to y_hat, so |row| = sqrt(1 + c^2)
    return rows / np.sqrt(1.0 + c * c)[:, None]


def _check_generators(result: ConeFacets, Gs: np.ndarray) -> None:
    """Every unit generator must satisfy every row: a wrong facet never leaves this module."""
    worst_in = float(np.min(result.inequalities @ Gs)) if result.inequalities.size else 0.0
    worst_eq = float(np.max(np.abs(result.equalities @ Gs))) if result.equalities.size else 0.0
    if worst_in < -GENERATOR_CHECK_TOL or worst_eq > GENERATOR_CHECK_TOL:
        raise SolverError(
            f"the computed cone rows cut a generator (worst inequality {worst_in:.3g}, worst equality {worst_eq:.3g})",
            solver="qhull",
            status="generator check failed",
        )
