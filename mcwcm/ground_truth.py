"""The ground truth for a WCM: sampled wrenches, each decided by the LP and by W.

A wrench w is feasible iff some α >= 0 has [Υ; Γ] α = w (`wrench_feasible_lp`). These helpers
draw unit wrenches inside the cone, at random, and on both sides of its facets, and count where
W's answer differs from the LP's. The tests use them on many random and adversarial
configurations; the examples use them to check their own answers.
"""

from __future__ import annotations

import numpy as np

from .feasibility import wrench_feasible_lp

#: Wrenches (of unit norm) whose WCM margin is within this of zero are too close to the boundary
#: for a floating-point comparison with the LP (HiGHS's feasibility tolerance is 1e-7); they are
#: left out of the comparison.
BOUNDARY_BAND = 1e-6

#: Near-boundary test wrenches sit this far (relative to their norm) on either side of a facet.
NEAR_BOUNDARY_OFFSET = 1e-4

#: A generator is on a facet when |row . g| is below this (unit rows, unit generators).
ON_FACET_TOL = 1e-9


def sample_wrenches(rng: np.random.Generator, G: np.ndarray, wcm) -> list[tuple[str, np.ndarray]]:
    """Unit wrenches inside, outside and on both sides of facets of cone(G).

    Args:
        rng: Random generator.
        G: Shape (6, N): the wrench generators (moments about `wcm.point`).
        wcm: The WCM of cone(G).

    Returns:
        A list of (kind, wrench) with kind in {'inside', 'random', 'span', 'near-in', 'near-out'}.
    """
    N = G.shape[1]
    out = [("inside", G @ rng.exponential(size=N)) for _ in range(3)]
    out += [("random", rng.normal(size=6)) for _ in range(3)]
    if N > 1:
        out.append(("span", G @ rng.normal(size=N)))
    ineq = wcm.W[: wcm.k - 2 * wcm.n_equalities]
    Gs = G / np.linalg.norm(G, axis=0)
    for _ in range(3):
        if not len(ineq):
            break
        r = ineq[rng.integers(len(ineq))]
        on = np.abs(r @ Gs) < ON_FACET_TOL
        if not on.any():
            continue
        xf = Gs[:, on] @ rng.uniform(0.5, 1.5, size=on.sum())
        xf /= np.linalg.norm(xf)
        out.append(("near-in", xf + NEAR_BOUNDARY_OFFSET * r))
        out.append(("near-out", xf - NEAR_BOUNDARY_OFFSET * r))
    return [(kind, w / np.linalg.norm(w)) for kind, w in out if np.linalg.norm(w) > 0]


def compare_with_lp(cs, wcm, point, wrenches) -> tuple[list, int]:
    """Compare WCM membership with the LP on each wrench outside the boundary band.

    Args:
        cs: The ContactSet.
        wcm: Its WCM about `point`.
        point: Shape (3,), world frame: the moment point.
        wrenches: (kind, wrench) pairs, as from `sample_wrenches`.

    Returns:
        (disagreements, checked): a list of (kind, margin, lp) and the number compared.
    """
    bad, checked = [], 0
    for kind, w in wrenches:
        m = wcm.margin(w)
        if abs(m) < BOUNDARY_BAND:
            continue
        lp = wrench_feasible_lp(cs, w, point)
        checked += 1
        if lp != (m >= 0):
            bad.append((kind, m, lp))
    return bad, checked
