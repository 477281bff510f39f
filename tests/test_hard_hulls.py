"""Valid configurations on which Qhull's default options stopped, found by fuzzing (tests/data).

Each must now give the exact cone: every row certified as a facet by the generators it touches,
every row cdd finds among ours (cdd's floating-point mode drops 400 of the 496 facets of one of
them), and W agreeing with the LP at sampled wrenches on both sides of its facets.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from conftest import cdd_inequalities, certify_facet, compare_with_lp, rows_match, sample_wrenches

from mcwcm.config import load_configuration

DATA = Path(__file__).parent / "data"
HARD = {"qhull_dupridge.yaml": 489, "qhull_precision_warning.yaml": 496, "badly_centred_cone.yaml": 619}


@pytest.mark.parametrize("name", HARD)
def test_hard_hulls_are_exact(name):
    cs = load_configuration(DATA / name).contact_set
    rng = np.random.default_rng(0)
    for point in (cs.centroid, np.zeros(3), np.array([0.0, 0.0, 0.9])):
        wcm = cs.wcm(point)
        assert wcm.k == HARD[name]
        wrenches = [w for _ in range(4) for w in sample_wrenches(rng, cs.wrench_generators(point), wcm)]
        bad, checked = compare_with_lp(cs, wcm, point, wrenches)
        assert not bad and checked > 20
    G = cs.wrench_generators(cs.centroid)
    W = cs.wcm(cs.centroid).W
    Gs = G / np.linalg.norm(G, axis=0)
    assert all(certify_facet(row, Gs) for row in W)
    A, E = cdd_inequalities(G)
    assert len(E) == 0 and rows_match(A, W)
