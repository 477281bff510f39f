"""Scenario 2 (Table I): six phases with the table's contacts, stances within 1 mm / 1 mrad,
phase 6 without an LP, and every phase's W against the LP on sampled wrenches."""

import itertools

import numpy as np
import pytest
from conftest import cdd_inequalities, certify_facet, compare_with_lp, rows_match, sample_wrenches

from mcwcm.robots import load_talos, wall_top
from mcwcm.robots.scenario import analyze_phase, solve_phases
from mcwcm.robots.timing import phase_timings

pytestmark = pytest.mark.slow  # Pinocchio (Talos stances by IK)


@pytest.fixture(scope="module")
def results():
    robot = load_talos()
    phases = wall_top.phases()
    stances = solve_phases(robot, wall_top.scene(), phases)
    return [analyze_phase(p, s) for p, s in zip(phases, stances, strict=True)]


def test_contact_counts_are_table_one(results):
    assert [len(r.contact_set) for r in results] == [8, 12, 10, 10, 12, 12]
    assert [r.phase.paper["contacts"] for r in results] == [8, 12, 10, 10, 12, 12]


def test_stances_within_one_millimetre_and_milliradian(results):
    for r in results:
        s = r.stance
        assert s.position_residual < 1e-3 and s.rotation_residual < 1e-3 and s.penetration < 1e-3, r.phase.name


def test_only_phase_six_skips_the_lp(results):
    assert [r.lp_skipped for r in results] == [False] * 5 + [True]
    assert not any(r.contact_set.allows_arbitrary_com_acceleration() for r in results)


def test_hands_lie_palm_face_down_on_the_wall_top(results):
    """The hands' heading is left free (IK turns them); their patch must still face down."""
    for r in results[1:]:
        for name in ("left_hand", "right_hand"):
            if any(t.surface.name == name for t in r.stance.targets):
                R, _ = r.stance.robot.frame_placement(r.stance.q, name)
                assert np.linalg.norm(R[:, 2] - [0, 0, -1]) < 1e-3, (r.phase.name, name)


def test_carried_over_contacts_stay_put(results):
    """A hand that stays on the wall top from one phase to the next does not move."""
    right_hand = [np.array([c.position for c in r.contact_set if c.name.startswith("right_hand")]) for r in results[1:]]
    for a, b in itertools.pairwise(right_hand):
        assert np.abs(a - b).max() < 1e-5


def test_every_phase_w_agrees_with_the_lp(results):
    rng = np.random.default_rng(11)
    for r in results:
        com = r.stance.com
        G = r.contact_set.wrench_generators(com)
        wrenches = [w for _ in range(6) for w in sample_wrenches(rng, G, r.wcm)]
        bad, checked = compare_with_lp(r.contact_set, r.wcm, com, wrenches)
        assert checked >= 30 and not bad, (r.phase.name, bad[:3])
        shifted = r.wcm.shift([0.02, -0.01, 0.03])
        bad, checked = compare_with_lp(r.contact_set, shifted, com + np.array([0.02, -0.01, 0.03]), wrenches)
        assert checked >= 30 and not bad, (r.phase.name, "shifted", bad[:3])


def test_json_has_the_documented_fields(results):
    doc = results[0].to_json()
    for key in ("name", "contacts", "com", "mass", "arbitrary_com_acceleration", "W"):
        assert key in doc
    timing, cdd_rows = phase_timings(results[0], runs=1)
    assert set(timing) >= {"lp", "wcm", "shifted", "cdd"} and timing["wcm"] > 0
    assert cdd_rows is None or cdd_rows > 0
    assert set(doc["contacts"][0]) >= {"name", "position", "rotation", "mu", "sides"}
    assert np.array(doc["W"]).shape == (results[0].wcm.k, 6)


def test_each_surface_is_exactly_planar_and_normal_to_its_pyramids(results):
    for r in results:
        for surface in {c.surface for c in r.contact_set}:
            own = [c for c in r.contact_set if c.surface == surface]
            n = own[0].normal
            assert all(np.array_equal(c.normal, n) for c in own), (r.phase.name, surface)
            heights = [float(n @ c.position) for c in own]  # every corner at one height along n
            assert max(heights) - min(heights) < 1e-15, (r.phase.name, surface, np.ptp(heights))


def test_rows_do_not_depend_on_the_ik_noise(results):
    """Each phase's row count is the same for its stance moved by 1e-8 in every coordinate (what
    separates two IK runs): consistent contacts leave no sliver facets to appear or vanish.

    The counts themselves are not pinned here: they follow from where the stance IK ends within its
    1 mm / 1 mrad tolerance, and machines whose floating-point kernels round differently end it
    elsewhere (phases 5 and 6 have been seen with 289/516 and 291/521 rows). What every count must
    be is checked facet by facet against the generators and cdd
    (`test_every_row_is_a_facet_and_cdd_finds_only_ours`)."""
    robot = results[0].stance.robot
    rng = np.random.default_rng(7)
    assert all(r.wcm.k > 0 for r in results)  # no phase of the wall top allows any wrench
    for r in results:
        q = r.stance.q.copy()
        q[:3] += rng.uniform(-1e-8, 1e-8, 3)
        q[7:] += rng.uniform(-1e-8, 1e-8, len(q) - 7)
        request = {t.surface.name: (t.normal, t.mu) for t in r.stance.targets}
        moved = robot.contact_set(q, request).wcm(r.stance.com)
        assert moved.k == r.wcm.k, r.phase.name


def test_every_row_is_a_facet_and_cdd_finds_only_ours(results):
    """Table I's rows against cdd's double description of the same cone: every row of ours is a
    facet certified by the generators it touches, and every row cdd reports is one of ours (where
    the counts differ, cdd's float mode has dropped facets)."""
    for r in results:
        point = r.stance.com
        G = r.contact_set.wrench_generators(point)
        Gs = G / np.linalg.norm(G, axis=0)
        W = r.contact_set.wcm(point).W
        assert all(certify_facet(row, Gs) for row in W), r.phase.name
        cdd = cdd_inequalities(G)
        if cdd is not None:
            assert rows_match(cdd[0], W), r.phase.name
