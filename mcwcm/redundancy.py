"""Dropping the rows of a WCM that the others imply (to a tolerance).

W is exact for the contact points it is given. When those come from inverse kinematics they are
coplanar only to about 1e-8, and Qhull keeps the sliver and near-repeated facets this creates:
on the wall-top stances 2-5 times the rows of a tolerance-aware double description. A planner or
a QP that carries W at every knot pays for each row. `prune` removes, one by one, every
inequality row r that the remaining rows imply to within `tol`:

    min r . x  subject to  W' x >= 0 (the other rows),  -1 <= x <= 1   is   >= -tol,

an LP per row (HiGHS). Equality pairs (a lower-dimensional cone) are kept as they are. The cone
{x : W x >= 0} grows by at most `tol` per dropped row on the unit box, so the pruned W still
agrees with the LP to that tolerance; `tests/test_redundancy.py` checks it on sampled wrenches.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import linprog

from .exceptions import SolverError
from .wcm import WCM

#: Depth below which a row is implied by the others (unit rows, unit box).
PRUNE_TOL = 1e-9
#: Rows closer than this (Euclidean, unit rows) are one row: dropped before any LP.
REPEAT_TOL = 1e-8


def prune(wcm: WCM, tol: float = PRUNE_TOL) -> WCM:
    """The WCM without the inequality rows the others imply (see the module docstring)."""
    k_ineq = wcm.k - 2 * wcm.n_equalities
    if k_ineq <= 1:
        return wcm
    rows = _without_repeats(wcm.W[:k_ineq])
    keep = np.ones(len(rows), dtype=bool)
    for i in range(len(rows)):
        keep[i] = False
        others = np.vstack([rows[keep], wcm.W[k_ineq:], -wcm.W[k_ineq:]])
        res = linprog(rows[i], A_ub=-others, b_ub=np.zeros(len(others)), bounds=(-1.0, 1.0), method="highs")
        if res.status != 0:
            raise SolverError(f"linprog failed while pruning row {i}: {res.message}", solver="highs", status=res.status)
        keep[i] = res.fun < -tol
    W = np.vstack([rows[keep], wcm.W[k_ineq:]])
    return WCM._trusted(W, wcm.point.copy(), wcm.n_equalities, wcm.lineality, wcm.force_cone)


def _without_repeats(rows: np.ndarray) -> np.ndarray:
    kept: list[np.ndarray] = []
    for r in rows:
        if not kept or np.min(np.linalg.norm(np.asarray(kept) - r, axis=1)) > REPEAT_TOL:
            kept.append(r)
    return np.asarray(kept)
