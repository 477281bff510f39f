"""CoM regions between stances and cuts from IK misses (controllers/planning/reachability.py, the part without IK)."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
from conftest import assert_close

from mcwcm.controllers.planning.reachability import HEIGHT_SPAN, MARGIN, KnotReach, com_regions, reach_cuts


def test_each_region_spans_its_stance_and_its_switches_with_a_margin():
    coms = np.array([[0.0, 0.0, 0.9], [0.2, 0.1, 0.95], [0.4, 0.0, 1.0]])
    switches = [np.array([0.1, 0.2, 0.9]), None]  # the second switch has no IK stance: the midpoint stands in
    regions = com_regions(coms, switches)
    inflate = np.array([MARGIN, MARGIN, HEIGHT_SPAN])
    assert len(regions) == 3 and all(r.shape == (2, 3) for r in regions)
    assert_close(regions[0], [coms[0] - inflate, switches[0] + inflate])
    middle = 0.5 * (coms[1] + coms[2])
    assert_close(regions[1], [np.minimum.reduce([coms[1], switches[0], middle]) - inflate,
                              np.maximum.reduce([coms[1], switches[0], middle]) + inflate])
    for r, c in zip(regions, coms, strict=True):  # every stance lies inside its own region
        assert np.all(r[0] < c) and np.all(c < r[1])


def test_a_miss_cuts_its_phase_through_the_nearest_stance_and_hits_and_failures_do_not():
    plan = SimpleNamespace(com=np.array([[0.0, 0.0, 1.0], [0.1, 0.0, 1.0], [0.2, 0.0, 1.0], [0.3, 0.0, 1.0]]))
    reached = np.array([0.1, 0.03, 0.96])  # knot 1 missed by 5 cm
    checks = [KnotReach(0, 0, 0.0, plan.com[0], None), KnotReach(1, 0, 0.05, reached, None),
              KnotReach(2, 1, 4e-4, plan.com[2], None), KnotReach(3, 1, None, None, None)]
    cuts = reach_cuts(checks, plan, 5e-4)
    assert list(cuts) == [0] and len(cuts[0]) == 1  # the 0.4 mm miss is within 0.5 mm; no stance: no cut
    n, b = cuts[0][0][:3], cuts[0][0][3]
    assert_close(n, [0.0, -0.6, 0.8])
    assert abs(n @ reached - b) < 1e-15  # the plane passes through the nearest stance's CoM
    assert abs(n @ plan.com[1] - b - 0.05) < 1e-15  # and cuts the knot off by its miss
