"""Scenario 1: climbing between two parallel walls, on Talos."""

import numpy as np
import pytest
from conftest import compare_with_lp, positively_spans, sample_wrenches

from mcwcm.friction_threshold import with_mu
from mcwcm.robots import chimney, load_talos
from mcwcm.robots.report import run_scenario
from mcwcm.robots.scenarios import scenario

pytestmark = pytest.mark.slow  # Pinocchio (Talos stances by IK)


@pytest.fixture(scope="module")
def report():
    return run_scenario(scenario("chimney"), runs=1, spacing_search=False)


def test_stances_have_the_cycles_contacts_and_meet_them(report):
    assert [len(r.contact_set) for r in report.results] == [4, 12, 8]
    for r in report.results:
        st = r.stance
        assert st.position_residual < 1e-6 and st.rotation_residual < 1e-6 and st.penetration < 1e-3
        walls = {"left_wall": 1.0, "right_wall": -1.0}
        for t in st.targets:  # every contact corner lies on its wall's inner face
            corners = st.robot.surface_corners(st.q, t.surface.name)
            np.testing.assert_allclose(corners[:, 1], walls[t.scene_surface.name] * chimney.SPACING / 2, atol=2e-6)


def test_hanging_by_the_hands_brings_the_feet_off_the_walls(report):
    hands_only = report.results[2].stance
    for foot, wall_y in (("left_sole_front", 0.5), ("right_sole_front", -0.5)):
        _, p = hands_only.robot.frame_placement(hands_only.q, foot)
        assert abs(p[1] - wall_y) > 0.02  # measured: 6 cm and 3 cm


def test_every_stance_allows_any_com_acceleration_by_the_lp(report):
    for r in report.results:
        assert r.contact_set.allows_arbitrary_com_acceleration()
        assert positively_spans(r.contact_set.force_generators())  # independent LP
        assert r.wcm.k == 0  # the contact wrench cone is all of R^6


def test_w_agrees_with_the_lp_on_sampled_wrenches(report, rng):
    for r in report.results:
        G = r.contact_set.wrench_generators(r.wcm.point)
        wrenches = [w for _ in range(5) for w in sample_wrenches(rng, G, r.wcm)]
        bad, checked = compare_with_lp(r.contact_set, r.wcm, r.wcm.point, wrenches)
        assert checked >= 20 and bad == []


def test_parallel_walls_need_no_friction_and_lose_it_only_at_zero(report):
    for p, r in zip(report.phases, report.results, strict=True):
        assert p["mu_threshold"] == {"lower": 0.0, "upper": 1e-6, "vanishes": True}
        assert positively_spans(with_mu(r.contact_set, 1e-6).force_generators())


def test_spacing_where_the_feet_stance_is_lost(report):
    robot = load_talos()
    feet = report.results[0]
    limit = chimney.spacing_limit(robot, feet.phase, feet.stance, widest=2.0, tol=0.05, max_iterations=150)
    # measured: reached 1.80 m with tol 0.02; Talos's legs span under 2 m with the hips turned out
    assert 1.3 < limit.reached < limit.lost <= 2.0 and limit.lost - limit.reached <= 0.05
    assert limit.stance.contact_set().allows_arbitrary_com_acceleration()
