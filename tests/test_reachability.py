"""CoM regions between stances (controllers/planning/reachability.py, the part without IK)."""

from __future__ import annotations

import numpy as np
from conftest import assert_close

from mcwcm.controllers.planning.reachability import HEIGHT_SPAN, MARGIN, com_regions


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
