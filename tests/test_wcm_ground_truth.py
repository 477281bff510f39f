"""`WCM.contains` against the LP ground truth on 2,000 random configurations, before and after a shift.

Configurations: 1-32 contacts, 3-16 pyramid sides, mu 0.05-1.5 per contact, normals near vertical,
all around, all parallel, mixed, as rectangles (coplanar corners) and with exact duplicates.
Wrenches: inside (positive combinations), random, in the span, and 1e-4 on either side of facets.
Wrenches within BOUNDARY_BAND (1e-6, unit wrenches) of the WCM boundary are left out.
"""

from __future__ import annotations

import numpy as np
import pytest
from conftest import FAMILIES, compare_with_lp, random_contact_count, random_contact_set, sample_wrenches

CHUNKS = 20
CONFIGS_PER_CHUNK = 100  # 2,000 configurations in all


@pytest.mark.parametrize("chunk", [0, *(pytest.param(c, marks=pytest.mark.slow) for c in range(1, CHUNKS))])  # one chunk in the fast tier
def test_contains_agrees_with_lp(chunk):
    rng = np.random.default_rng(1000 + chunk)
    disagreements, checked, kinds = [], 0, set()
    for i in range(CONFIGS_PER_CHUNK):
        family = FAMILIES[i % len(FAMILIES)]
        cs = random_contact_set(rng, random_contact_count(rng), family)
        point = rng.uniform(-0.5, 0.5, 3)
        wcm = cs.wcm(point)
        wrenches = sample_wrenches(rng, cs.wrench_generators(point), wcm)
        bad, n = compare_with_lp(cs, wcm, point, wrenches)
        disagreements += [(i, family, "before shift", *b) for b in bad]
        checked += n
        kinds |= {k for k, _ in wrenches}

        delta = rng.normal(scale=0.4, size=3)
        shifted = wcm.shift(delta)
        new_point = point + delta
        wrenches = sample_wrenches(rng, cs.wrench_generators(new_point), shifted)
        bad, n = compare_with_lp(cs, shifted, new_point, wrenches)
        disagreements += [(i, family, "after shift", *b) for b in bad]
        checked += n
    assert not disagreements, f"{len(disagreements)} disagreements with the LP, e.g. {disagreements[:5]}"
    # the comparison is not vacuous: many wrenches, of every kind, were compared
    assert checked >= 12 * CONFIGS_PER_CHUNK
    assert {"inside", "random", "span", "near-in", "near-out"} <= kinds
