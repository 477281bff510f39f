"""The benchmark's random families (`mcwcm.benchmark.FAMILIES`) against cdd and the LP ground truth.

These are the contact sets users have rather than the project's own: normals anywhere in a
hemisphere or in any direction, mu 0.2-1.2 and 3-8 sides per contact, corners clustered on
surfaces (exactly coplanar), positions spread over metres; each drawn up to the edge of the
paper's second case, where the force cone is nearly a half-space and the cone's best-centred
direction comes from Wolfe's nearest point (`mcwcm.min_norm`) instead of an LP.
"""

from __future__ import annotations

import numpy as np
import pytest
from conftest import cdd_inequalities, compare_with_lp, rows_match, sample_wrenches

from mcwcm.benchmark import FAMILIES
from mcwcm.contact_set import ContactSet
from mcwcm.force_cone import classify_force_cone
from mcwcm.lp import centred_direction
from mcwcm.min_norm import nearest_point

pytest.importorskip("cdd")

NAMES = [f.name for f in FAMILIES]


@pytest.mark.parametrize("family", FAMILIES, ids=NAMES)
def test_rows_are_cdds_rows(family):
    rng = np.random.default_rng(41 + NAMES.index(family.name))
    for n in (4, 6, 8, 10, 12, 12, 16, 16):
        cs = ContactSet(family.draw(rng, n, 4))
        point = rng.uniform(-0.5, 0.5, 3)
        wcm = cs.wcm(point)
        A, E = cdd_inequalities(cs.wrench_generators(point))
        assert wcm.n_equalities == len(E) == 0 and wcm.lineality == 0
        assert wcm.k == len(A) > 0, (family.name, n, wcm.k, len(A))
        assert rows_match(wcm.W, A) and rows_match(A, wcm.W)


@pytest.mark.parametrize("family", FAMILIES, ids=NAMES)
def test_contains_agrees_with_the_lp_before_and_after_a_shift(family):
    rng = np.random.default_rng(97 + NAMES.index(family.name))
    checked = 0
    for n, m in ((6, 4), (12, 4), (12, 4), (16, 4), (32, 8)):
        cs = ContactSet(family.draw(rng, n, m))
        for point in (rng.uniform(-0.5, 0.5, 3), rng.uniform(-0.5, 0.5, 3) + rng.normal(scale=0.4, size=3)):
            wcm = cs.wcm(point)
            bad, count = compare_with_lp(cs, wcm, point, sample_wrenches(rng, cs.wrench_generators(point), wcm))
            assert not bad, (family.name, n, bad)
            checked += count
    assert checked >= 80


@pytest.mark.parametrize("family", FAMILIES, ids=NAMES)
def test_the_force_cones_direction_is_nearly_the_best_one(family):
    # the families sit at the edge of the first case: the force cone's v clears the generators by a
    # hair, and no direction does much better (Wolfe's nearest point gives the best one's margin)
    rng = np.random.default_rng(5 + NAMES.index(family.name))
    for n in (8, 12, 12, 32, 32):
        cs = ContactSet(family.draw(rng, n, 4))
        U = cs.force_generators()
        Uh = U / np.linalg.norm(U, axis=0)
        fc = classify_force_cone(U, cs.normals)
        assert not fc.arbitrary and fc.margin == pytest.approx(float(np.min(fc.v @ Uh)), abs=1e-15)
        best = float(np.linalg.norm(nearest_point(Uh)[0]))
        assert 0.0 < fc.margin <= best + 1e-12
        assert float(np.min(fc.v @ Uh)) > 0.0


def test_the_nearest_point_is_the_lps_centred_direction():
    rng = np.random.default_rng(3)
    for family in FAMILIES:
        cs = ContactSet(family.draw(rng, 12, 4))
        G = cs.wrench_generators(cs.centroid)
        Gs = G / np.linalg.norm(G, axis=0)
        x, support, weights = nearest_point(Gs)
        assert weights.min() > 0 and weights.sum() == pytest.approx(1.0, abs=1e-12)
        assert np.abs(Gs[:, support] @ weights - x).max() < 1e-14
        reach = float(np.linalg.norm(x))
        margin = float(np.min(x / reach @ Gs))
        assert margin == pytest.approx(reach, abs=1e-10)  # optimal: every generator at least |x| along x
        _, lp_margin = centred_direction(Gs)
        assert lp_margin <= reach + 1e-9 and lp_margin >= 0.5 * reach  # no direction beats it; the LP's is boxed


def test_the_nearest_point_of_a_polytope_around_the_origin_is_the_origin():
    H = np.array([[1.0, -1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 1.0, -1.0, 0.0], [0.2, 0.2, 0.2, 0.2, -1.0]])
    x, _, _ = nearest_point(H)
    assert np.linalg.norm(x) < 1e-12
    # a segment's nearest point is its foot of the perpendicular: (1, 0) to (0, 1) gives (1/2, 1/2)
    x, support, weights = nearest_point(np.array([[1.0, 0.0], [0.0, 1.0]]))
    assert np.allclose(weights, [0.5, 0.5], atol=1e-15)
    assert np.allclose(x, [0.5, 0.5], atol=1e-15) and sorted(support.tolist()) == [0, 1]
