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
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .exceptions import SolverError
from .hull import hull_facets
from .linalg import complement_of_direction, positive_null_combination, span_and_complement
from .lp import centred_direction, max_support_direction
from .tolerances import CLEAR_RANK_RTOL, GENERATOR_CHECK_TOL, RANK_RTOL, WELL_CENTRED_MARGIN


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
    d, N = G.shape
    Gs = G / np.sqrt((G * G).sum(axis=0))  # unit generators: the same cone, and order-one numbers for every tolerance
    y_ok = y is not None and float(np.min(y @ Gs)) > 0.0
    if y_ok and _clearly_full_rank(Gs):
        span, complement = None, np.zeros((d, 0))
    else:
        span, complement = span_and_complement(Gs, RANK_RTOL)
    r = d if span is None else span.shape[1]
    if r == d and y_ok:
        A = _centred_facets(Gs, y, frame)
        result = ConeFacets(A, np.zeros((0, d)), d, 0, used_lp=False)
    else:
        H = span.T @ Gs  # coordinates in the span, shape (r, N)
        used_lp = False
        if y_ok:
            yr, inside_lineality = span.T @ y, np.zeros(N, dtype=bool)
        elif positive_null_combination(H) is not None:  # a strictly positive dependency:
            yr, inside_lineality = None, np.ones(N, dtype=bool)  # the cone is its whole span
        else:
            yr, inside_lineality = max_support_direction(H)
            used_lp = True
        lin_basis, lin_complement = span_and_complement(H[:, inside_lineality], RANK_RTOL)
        lineality = lin_basis.shape[1] if inside_lineality.any() else 0
        if lineality == r:
            A = np.zeros((0, d))
        else:
            Q = lin_complement if lineality else np.eye(r)  # (r, r - l)
            Hp = Q.T @ H[:, ~inside_lineality]
            A = _centred_facets(Hp, Q.T @ yr, None) @ Q.T @ span.T  # orthonormal maps: rows stay unit
        result = ConeFacets(A, complement.T.copy(), r, lineality, used_lp=used_lp)
    _check_generators(result, Gs)
    return result


def _clearly_full_rank(Gs: np.ndarray) -> bool:
    """True when Gs (unit columns) has full row rank by a wide margin.

    That is, the smallest eigenvalue of Gs Gs^T is above CLEAR_RANK_RTOL times the largest
    (singular values within 1e-4). Cheaper than an SVD; anything closer goes through the SVD with
    RANK_RTOL.
    """
    eig = np.linalg.eigvalsh(Gs @ Gs.T)
    return bool(eig[0] > CLEAR_RANK_RTOL * eig[-1])


def _centred_facets(H: np.ndarray, y: np.ndarray, frame: np.ndarray | None) -> np.ndarray:
    """`_pointed_facets` with y when y is well centred, else (or when Qhull fails) with the best-centred y.

    Each generator is scaled by 1 / (y_hat . h): a y nearly orthogonal to some generator spreads the
    projected points over a factor 1 / margin, and Qhull's merging then loses facets of nearly
    coplanar points (seen: margin 2.6e-4, points 440 apart, a duplicated-ridge error; with the
    centred y, margin 0.107 and the exact 619 facets cdd finds). The cone and its facets do not
    depend on y, only the conditioning does.
    """
    margin = float(np.min((y / np.linalg.norm(y)) @ H))
    if margin >= WELL_CENTRED_MARGIN:
        try:
            return _pointed_facets(H, y, frame)
        except SolverError:
            pass
    return _pointed_facets(H, centred_direction(H), None)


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
