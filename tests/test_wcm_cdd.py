"""The WCM is minimal: the same rows as cdd's H-representation (double description) of the cone.

cdd in floating point occasionally drops a facet of a thin cone; where the counts differ, every row
of ours must be a certified facet (valid on every generator, and touching generators that span a
5-D face) and every cdd row must be one of ours, so the difference is cdd's.
"""

from __future__ import annotations

import numpy as np
import pytest
from conftest import cdd_inequalities, certify_facet, random_contact_set, rows_match

import mcwcm

pytest.importorskip("cdd")


def _full_dimensional_configurations(rng, count):
    while count:
        family = ("vertical", "surfaces", "mixed", "around")[count % 4]
        cs = random_contact_set(rng, int(rng.integers(2, 13)), family)
        point = rng.uniform(-0.5, 0.5, 3)
        wcm = cs.wcm(point)
        if wcm.n_equalities == 0 and wcm.lineality == 0 and wcm.k > 0:
            count -= 1
            yield cs, point, wcm


@pytest.mark.slow  # thousands of LPs or cdd calls: 25 s on one core
def test_row_counts_equal_cdd_on_200_full_dimensional_cones():
    rng = np.random.default_rng(7)
    equal, explained = 0, []
    for cs, point, wcm in _full_dimensional_configurations(rng, 220):
        G = cs.wrench_generators(point)
        Gs = G / np.linalg.norm(G, axis=0)
        res = cdd_inequalities(G)
        if res is None:
            continue
        A, E = res
        assert len(E) == 0, "cdd found equalities in a full-dimensional cone"
        if len(A) == wcm.k:
            assert rows_match(wcm.W, A) and rows_match(A, wcm.W), "same counts but different rows"
            equal += 1
        else:
            assert all(certify_facet(r, Gs) for r in wcm.W), "a row of ours is not a facet"
            assert rows_match(A, wcm.W), "cdd has a row we do not"
            explained.append((len(A), wcm.k))
    assert equal >= 200, f"only {equal} configurations with equal counts; cdd short on {explained}"


def test_every_row_is_a_facet_touching_five_independent_generators(rng):
    for _ in range(40):
        cs = random_contact_set(rng, int(rng.integers(2, 20)), "vertical")
        wcm = cs.wcm(np.zeros(3))
        G = cs.wrench_generators(np.zeros(3))
        Gs = G / np.linalg.norm(G, axis=0)
        if wcm.n_equalities == 0 and wcm.lineality == 0:
            assert all(certify_facet(r, Gs) for r in wcm.W)
            # and no two rows are the same facet
            D = np.linalg.norm(wcm.W[:, None] - wcm.W[None], axis=2) + np.eye(wcm.k)
            assert D.min() > 1e-6


def test_flat_ground_biped_matches_cdd_exactly():
    contacts = mcwcm.rectangle([0, 0.1, 0], np.eye(3), 0.21, 0.13, 0.8) + mcwcm.rectangle([0, -0.1, 0], np.eye(3), 0.21, 0.13, 0.8)
    cs = mcwcm.ContactSet(contacts)
    wcm = cs.wcm([0, 0, 0.87])
    A, E = cdd_inequalities(cs.wrench_generators([0, 0, 0.87]))
    assert wcm.k == len(A) == 16 and len(E) == 0
    assert rows_match(wcm.W, A) and rows_match(A, wcm.W)
