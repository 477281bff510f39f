"""The paper's first case: do the force generators positively span R^3?

If they do, every total contact force F, hence every CoM acceleration, is feasible (Theorem 2).
If they do not, a direction v with v . u_j > 0 for every generator u_j, when one exists, is the
paper's LP vector (eq. 5, s < 0) and the frame of the second case.

The decision is exact and needs no LP solver:

1. All contact normals parallel (the paper's phase 6): v is the common normal, skip the rest.
2. A central direction (the mean unit generator) that makes an acute angle with every unit
   generator certifies "not arbitrary" and is a valid v.
3. A strictly positive combination of the unit generators that sums to zero (the all-ones vector
   projected onto their null space) certifies "arbitrary" when the depth it proves,
   min(alpha) sigma_min / (2 sum(alpha)), exceeds FORCE_SPAN_TOL (see `mcwcm.linalg.positive_combination_depth`).
4. Wolfe's nearest point of the unit generators' hull (`mcwcm.min_norm`): a nonzero one whose
   direction v makes v . u_j > FORCE_SPAN_TOL with every unit generator certifies "not arbitrary",
   and v is the best-centred direction there is.
5. Otherwise the 3-D convex hull (Qhull) of the unit generators together with the origin decides:
   the origin is deep inside it (inradius > FORCE_SPAN_TOL) exactly when the generators positively
   span R^3; else the hull's facets through the origin are the facets of the force cone, and the
   sum of their inward normals is a v when the dual cone has an interior.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .exceptions import SolverError
from .hull import origin_hull
from .linalg import positive_combination_depth
from .tolerances import CENTRAL_DIRECTION_MIN_MARGIN, FORCE_SPAN_TOL, PARALLEL_NORMALS_TOL


@dataclass(frozen=True)
class ForceCone:
    """How the force generators sit in R^3.

    Attributes:
        arbitrary: True when the generators positively span R^3 (any CoM acceleration).
        v: Shape (3,), unit, world frame: a direction with v . u_j > FORCE_SPAN_TOL for every unit
            generator, or None (when arbitrary, or when the dual cone has no interior to that
            tolerance: the force cone is a half-space or contains a line, or is within rounding of
            one).
        margin: For arbitrary cones, minus the inradius (< 0) of the hull of the unit generators
            about the origin; otherwise min_j v . u_j / |u_j| (> 0 when v exists, 0 when it does not).
        method: ``"parallel normals"``, ``"central direction"``, ``"positive combination"``,
            ``"nearest point"`` or ``"hull"``: what decided it. With ``"positive combination"``
            the margin is minus a lower bound of the inradius.
    """

    arbitrary: bool
    v: np.ndarray | None
    margin: float
    method: str

    @property
    def lp_skipped(self) -> bool:
        """True when no LP-like step was needed (the paper's phase 6: all normals parallel)."""
        return self.method == "parallel normals"


def common_normal(normals: np.ndarray) -> np.ndarray | None:
    """The common direction of unit normals (shape (3, n)) if they are all parallel, else None."""
    n0 = normals[:, 0]
    # |n_k - n0| = 2 sin(angle / 2): full resolution near 0, unlike 1 - cos(angle)
    if float(np.abs(normals - n0[:, None]).max()) <= PARALLEL_NORMALS_TOL:
        return n0
    return None


def classify_force_cone(U: np.ndarray, normals: np.ndarray | None = None) -> ForceCone:
    """Classify the cone spanned by force generators.

    Args:
        U: Shape (3, N), world frame: the force generators (columns of the paper's Upsilon).
        normals: Shape (3, n): the contacts' unit normals, for the parallel-normals shortcut.

    Returns:
        A ForceCone.

    Raises:
        SolverError: Qhull failed on input it should handle (it carries Qhull's message).
    """
    Uh = U / np.sqrt((U * U).sum(axis=0))
    if normals is not None:
        n = common_normal(normals)
        if n is not None:
            return ForceCone(False, n, float(np.min(n @ Uh)), "parallel normals")
    mean = Uh.sum(axis=1)
    norm = float(np.sqrt(mean @ mean))
    central_margin = float(np.min((mean / norm) @ Uh)) if norm > 0 else -1.0
    if central_margin >= CENTRAL_DIRECTION_MIN_MARGIN:
        return ForceCone(False, mean / norm, central_margin, "central direction")
    depth = positive_combination_depth(Uh)
    if depth > FORCE_SPAN_TOL:
        return ForceCone(True, None, -depth, "positive combination")
    nearest = _nearest_direction(Uh)
    if nearest is not None:
        return nearest
    hull_cone = _classify_by_hull(Uh)
    # the central direction only where it beats the hull's v by the hull's own standard: a margin of
    # rounding size (seen: 1e-17 on a force cone that is a half-space) is not a dual vector
    if not hull_cone.arbitrary and central_margin > max(hull_cone.margin, FORCE_SPAN_TOL):
        return ForceCone(False, mean / norm, central_margin, "central direction")
    return hull_cone


def _nearest_direction(Uh: np.ndarray) -> ForceCone | None:
    """"Not arbitrary" and the best-centred v, from Wolfe's nearest point of the unit generators' hull; or None.

    x, the point of conv(u_j) nearest the origin, gives v = x / |x| with the largest min_j v . u_j
    (`mcwcm.min_norm`). A margin above FORCE_SPAN_TOL, evaluated on the generators themselves,
    proves what the hull would decide (no positive spanning, and a dual vector at least as good
    as its v); anything less (the origin within rounding of the hull, or Wolfe out of steps)
    leaves the decision to the hull.
    """
    from .min_norm import nearest_point  # compiled: numba is imported only when a cone needs it

    found = nearest_point(Uh)
    if found is None:
        return None
    reach = float(np.sqrt(found[0] @ found[0]))
    if not reach > FORCE_SPAN_TOL:
        return None
    v = found[0] / reach
    margin = float(np.min(v @ Uh))
    return ForceCone(False, v, margin, "nearest point") if margin > FORCE_SPAN_TOL else None


def _classify_by_hull(Uh: np.ndarray) -> ForceCone:
    """The exact decision from the 3-D hull of the unit generators and the origin."""
    try:
        normals, offsets = origin_hull(Uh)  # outward unit normals: n . x <= offsets inside
    except SolverError as exc:  # the unit generators and the origin are coplanar
        raise SolverError(f"on the force generators: {exc}", solver=exc.solver, status=exc.status) from None
    inradius = float(np.min(offsets))
    if inradius > FORCE_SPAN_TOL:
        return ForceCone(True, None, -inradius, "hull")
    through_origin = offsets <= FORCE_SPAN_TOL
    v = -normals[through_origin].sum(axis=0)
    norm = float(np.linalg.norm(v))
    if norm > 0:
        v = v / norm
        margin = float(np.min(v @ Uh))
        if margin > FORCE_SPAN_TOL:
            return ForceCone(False, v, margin, "hull")
    return ForceCone(False, None, 0.0, "hull")
