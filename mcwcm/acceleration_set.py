"""The CoM accelerations a WCM allows with no change of angular momentum (L̇ = 0), as a 3-D shape.

With moments about the CoM, the centroidal wrench is [m (a - g); L̇]. At L̇ = 0 the WCM's
condition W [F; M] >= 0 becomes W_F m (a - g) >= 0 with W_F = W[:, :3]: the set is g plus the
force cone {f : W_F f >= 0}, a polyhedral cone. It is unbounded, so it is cut by a box |a_i| <=
bound. It can be lower-dimensional (a plane, a line, the point g) or empty; that is found exactly,
with implicit-equality LPs, not by perturbing anything.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import linprog
from scipy.spatial import ConvexHull, HalfspaceIntersection

from .exceptions import InvalidArgument, SolverError
from .validation import positive_number
from .wcm import GRAVITY, WCM

#: Default half-width of the truncating box, m/s² (about two g).
DEFAULT_BOUND = 20.0
#: A row's slack below this (m/s², rows scaled to unit force part) counts as zero.
SLACK_TOL = 1e-7


@dataclass(frozen=True)
class AccelerationSet:
    """The feasible CoM accelerations at L̇ = 0 within the box, as vertices and triangles.

    Attributes:
        dimension: -1 (empty), 0 (a point), 1 (a segment), 2 (a polygon) or 3 (a polytope).
        vertices: Shape (n, 3), world frame, m/s².
        triangles: Shape (t, 3): indices into `vertices` (the surface for 3, the polygon for 2).
        truncated: True when the box cuts the set (the true set is unbounded there).
        bound: The box half-width, m/s².
    """

    dimension: int
    vertices: np.ndarray
    triangles: np.ndarray
    truncated: bool
    bound: float


def feasible_accelerations(wcm: WCM, bound: float = DEFAULT_BOUND, gravity=GRAVITY) -> AccelerationSet:
    """The set {a : W_F (a - g) >= 0, |a_i| <= bound}, exactly (see the module docstring).

    Args:
        wcm: A WCM with moments about the CoM.
        bound: Box half-width, m/s², > 0.
        gravity: Shape (3,), world frame, m/s².
    """
    bound = positive_number(bound, "bound", InvalidArgument)
    g = np.asarray(gravity, dtype=float).reshape(3)
    WF = wcm.W[:, :3]
    keep = np.linalg.norm(WF, axis=1) > 1e-12  # rows on moments only say nothing at L̇ = 0
    WF = WF[keep] / np.linalg.norm(WF[keep], axis=1, keepdims=True)
    # A a <= b: the cone's rows, then the box
    A = np.vstack([-WF, np.eye(3), -np.eye(3)])
    b = np.concatenate([-WF @ g, np.full(6, bound)])
    n_cone = len(WF)
    equal = _implicit_equalities(A, b)
    if equal is None:
        return AccelerationSet(-1, np.zeros((0, 3)), np.zeros((0, 3), int), False, bound)
    a0, eq_rows = equal
    _, s, Vt = np.linalg.svd(A[eq_rows]) if eq_rows.any() else (None, np.zeros(0), np.eye(3))
    rank = int(np.sum(s > 1e-9))
    N = Vt[rank:].T  # Shape (3, d): the set's directions
    d = N.shape[1]
    free = ~eq_rows
    A_red, b_red = A[free] @ N, b[free] - A[free] @ a0
    if d == 0:
        vertices, triangles = a0[None, :], np.zeros((0, 3), int)
    elif d == 1:
        t = b_red / np.where(np.abs(A_red[:, 0]) > 1e-15, A_red[:, 0], np.nan)
        hi = np.nanmin(np.where(A_red[:, 0] > 1e-15, t, np.nan))
        lo = np.nanmax(np.where(A_red[:, 0] < -1e-15, t, np.nan))
        vertices, triangles = a0 + np.outer([lo, hi], N[:, 0]), np.zeros((0, 3), int)
    else:
        y = _chebyshev_center(A_red, b_red)
        hs = HalfspaceIntersection(np.column_stack([A_red, -b_red]), y)
        Y = hs.intersections
        hull = ConvexHull(Y)
        if d == 2:
            ring = hull.vertices  # counter-clockwise in 2-D
            triangles = np.array([[ring[0], ring[i], ring[i + 1]] for i in range(1, len(ring) - 1)])
        else:
            triangles = hull.simplices
        vertices = a0 + Y @ N.T
    on_box = np.abs(A[n_cone:] @ vertices.T - b[n_cone:, None]) < 1e-9
    return AccelerationSet(d, vertices, np.asarray(triangles, dtype=int), bool(on_box.any()), bound)


def _lp(c, A_ub, b_ub, bounds):
    res = linprog(c, A_ub=A_ub, b_ub=b_ub, bounds=bounds, method="highs")
    if res.status not in (0, 2):
        raise SolverError(f"linprog failed on the acceleration set: {res.message}", solver="highs", status=res.status)
    return res


def _implicit_equalities(A: np.ndarray, b: np.ndarray):
    """(a point of the set, mask of rows that hold with equality everywhere), or None if empty."""
    m = len(A)
    # maximise the slacks s (capped at 1): A a + s <= b, 0 <= s <= 1
    res = _lp(np.concatenate([np.zeros(3), -np.ones(m)]), np.hstack([A, np.eye(m)]), b, [(None, None)] * 3 + [(0.0, 1.0)] * m)
    if res.status == 2:
        return None
    a = res.x[:3]
    equal = res.x[3:] < SLACK_TOL
    for i in np.flatnonzero(equal):  # a row left tight may still be slack elsewhere: ask it alone
        c = np.zeros(3 + m)
        c[3 + i] = -1.0
        r = _lp(c, np.hstack([A, np.eye(m)]), b, [(None, None)] * 3 + [(0.0, 1.0)] * m)
        if r.x[3 + i] >= SLACK_TOL:
            equal[i] = False
    return a, equal


def _chebyshev_center(A: np.ndarray, b: np.ndarray) -> np.ndarray:
    """A strictly interior point of {y : A y <= b} (full-dimensional), by the largest inscribed ball."""
    norms = np.linalg.norm(A, axis=1)
    d = A.shape[1]
    res = _lp(np.concatenate([np.zeros(d), [-1.0]]), np.hstack([A, norms[:, None]]), b, [(None, None)] * d + [(0.0, None)])
    return res.x[:d]
