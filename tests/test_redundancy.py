"""Pruning implied rows keeps the cone (to the tolerance): checked against the LP."""

import numpy as np
import pytest
from conftest import FAMILIES, compare_with_lp, random_contact_set, sample_wrenches

from mcwcm.redundancy import prune


@pytest.mark.slow  # thousands of LPs or cdd calls: 25 s on one core
def test_pruned_rows_are_a_subset_and_agree_with_the_lp(rng):
    for family in FAMILIES:
        for _ in range(3):
            cs = random_contact_set(rng, int(rng.integers(1, 8)), family)
            com = rng.normal(size=3)
            wcm = cs.wcm(com)
            small = prune(wcm)
            assert small.k <= wcm.k and small.n_equalities == wcm.n_equalities
            for row in small.W:  # every kept row is one of W's
                assert np.min(np.linalg.norm(wcm.W - row, axis=1)) < 1e-12
            G = cs.wrench_generators(com)
            wrenches = [w for _ in range(3) for w in sample_wrenches(rng, G, wcm)]
            bad, checked = compare_with_lp(cs, small, com, wrenches)
            assert bad == [] and checked > 0


def test_a_repeated_and_an_implied_row_are_dropped():
    import mcwcm

    cs = mcwcm.ContactSet(mcwcm.rectangle([0, 0, 0], np.eye(3), 0.2, 0.1, 0.8))
    wcm = cs.wcm([0, 0, 0.9])
    implied = wcm.W[0] + wcm.W[1]
    padded = mcwcm.WCM(np.vstack([wcm.W, wcm.W[:3], implied / np.linalg.norm(implied)]), wcm.point)
    assert prune(padded).k == wcm.k == 16
