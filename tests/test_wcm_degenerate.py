"""Each degenerate family of cones (docs/equations.md) has its own test against the LP."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import cdd_inequalities, compare_with_lp, rows_match, sample_wrenches
from scipy.optimize import linprog

import mcwcm
from mcwcm.cone import cone_facets

UP = [0.0, 0.0, 1.0]


def check_against_lp(cs, point, rng, trials=6, min_checked=5):
    """The WCM about `point` and about shifted points agrees with the LP; returns the WCM."""
    wcm = cs.wcm(point)
    total = 0
    for t in range(trials):
        p = np.asarray(point, float) + (rng.normal(scale=0.3, size=3) if t else 0.0)
        w = wcm.at(p)
        bad, checked = compare_with_lp(cs, w, p, sample_wrenches(rng, cs.wrench_generators(p), w))
        assert not bad, f"disagreements with the LP: {bad}"
        total += checked
    assert total >= min_checked * trials
    return wcm


def test_one_point_contact_is_a_three_dimensional_cone(rng):
    cs = mcwcm.ContactSet([mcwcm.point_contact([0.1, 0.2, 0.0], UP, 0.6, sides=5)])
    wcm = check_against_lp(cs, [0, 0, 1], rng)
    # wrenches (f, r x f): a 3-D cone with the pyramid's 5 facets, so 3 equality pairs
    assert wcm.dimension == 3 and wcm.n_equalities == 3 and wcm.k == 5 + 6 and wcm.lineality == 0


def test_two_point_contacts_span_five_dimensions(rng):
    cs = mcwcm.ContactSet([mcwcm.point_contact([0.1, 0, 0], UP, 0.5), mcwcm.point_contact([-0.1, 0.05, 0], [0, 0.3, 1], 0.7)])
    wcm = check_against_lp(cs, [0, 0, 0.8], rng)
    # the moment about the line through both contacts is zero for every wrench
    assert wcm.dimension == 5 and wcm.n_equalities == 1


def test_contacts_on_a_line_lose_the_moment_about_it(rng):
    line = np.array([1.0, 2.0, 0.5]) / np.linalg.norm([1.0, 2.0, 0.5])
    contacts = [mcwcm.point_contact(0.3 * t * line, n, 0.8, sides=6)
                for t, n in zip((-1, 0, 1, 2), ([0, 0, 1], [0.2, 0, 1], [0, -0.3, 1], [0.1, 0.1, 1]), strict=True)]
    cs = mcwcm.ContactSet(contacts)
    wcm = check_against_lp(cs, [0.2, -0.1, 1.0], rng)
    assert wcm.dimension == 5 and wcm.n_equalities == 1
    # the equality row is the moment about the contact line, taken about a point on it
    eq = wcm.at([0.0, 0.0, 0.0]).W[-1]
    assert abs(abs(eq[3:] @ line) - 1) < 1e-9 and np.allclose(eq[:3], 0, atol=1e-9)


def test_exactly_duplicated_contacts_give_the_same_cone(rng):
    base = [mcwcm.point_contact([0.2, 0.1, 0], UP, 0.7), mcwcm.point_contact([-0.2, 0.1, 0], UP, 0.7),
            mcwcm.point_contact([0, -0.2, 0.1], [0, 0.2, 1], 0.7)]
    once = mcwcm.ContactSet(base).wcm([0, 0, 1])
    twice = check_against_lp(mcwcm.ContactSet(base + base + base[:1]), [0, 0, 1], rng)
    assert twice.k == once.k and rows_match(twice.W, once.W) and rows_match(once.W, twice.W)


def test_coplanar_contacts_with_parallel_normals_skip_the_lp(rng):
    contacts = mcwcm.rectangle([0, 0.1, 0], np.eye(3), 0.21, 0.13, 0.8) + mcwcm.rectangle([0.05, -0.1, 0], np.eye(3), 0.21, 0.13, 0.5)
    cs = mcwcm.ContactSet(contacts)
    assert cs.force_cone().lp_skipped and cs.force_cone().method == "parallel normals"
    assert np.allclose(cs.force_cone().v, UP)
    check_against_lp(cs, [0, 0, 0.9], rng)


def test_parallel_normals_on_different_planes_skip_the_lp(rng):
    # the paper's phase 6: foot on the ground, hands on a wall top, all normals +z
    contacts = (mcwcm.rectangle([0, 0.1, 0], np.eye(3), 0.2, 0.1, 0.8)
                + mcwcm.rectangle([0.4, 0.25, 1.1], np.eye(3), 0.06, 0.06, 0.8)
                + mcwcm.rectangle([0.4, -0.25, 1.1], np.eye(3), 0.06, 0.06, 0.8))
    cs = mcwcm.ContactSet(contacts)
    assert cs.force_cone().lp_skipped
    check_against_lp(cs, [0.1, 0, 0.9], rng)


def _chimney(mu=0.8, width=0.6, sides=4):
    """Feet edges and hands on two exactly opposite vertical walls y = +-width."""
    contacts = []
    for side in (1.0, -1.0):
        n = [0.0, -side, 0.0]
        for x, z in ((0.1, 0.2), (-0.03, 0.2), (0.05, 1.3), (-0.05, 1.3)):
            contacts.append(mcwcm.point_contact([x, side * width, z], n, mu, sides))
    return mcwcm.ContactSet(contacts)


def test_chimney_force_arbitrary_and_full_wrench_space_has_no_rows(rng):
    cs = _chimney()
    assert cs.allows_arbitrary_com_acceleration()
    wcm = check_against_lp(cs, [0, 0, 0.9], rng)
    assert wcm.k == 0 and wcm.dimension == 6 and wcm.lineality == 6
    assert wcm.contains(rng.normal(size=6) * 1e3)
    assert wcm.margin(np.ones(6)) == float("inf")


def test_force_unbounded_on_a_line_of_contacts_is_a_five_dimensional_subspace(rng):
    # two opposite walls touched at one point each: any force, but the moment about the line
    # through the two contacts is always zero, and every other wrench is feasible
    contacts = [mcwcm.point_contact([0.0, 0.5, 1.0], [0, -1, 0], 0.8), mcwcm.point_contact([0.0, -0.5, 1.0], [0, 1, 0], 0.8)]
    cs = mcwcm.ContactSet(contacts)
    assert cs.allows_arbitrary_com_acceleration()
    wcm = check_against_lp(cs, [0.1, 0, 0.7], rng, min_checked=2)
    assert wcm.dimension == 5 and wcm.lineality == 5 and wcm.k == 2


def _torsion_chimney(mu=0.3):
    """Two opposite walls y = +-0.5, touched at x = -0.3 on one and x = +0.3 on the other: the body
    can twist out about the vertical axis, so one sense of the vertical moment is not available."""
    return mcwcm.ContactSet([mcwcm.point_contact([-0.3, 0.5, z], [0, -1, 0], mu) for z in (0.5, 1.5)]
                            + [mcwcm.point_contact([0.3, -0.5, z], [0, 1, 0], mu) for z in (0.5, 1.5)])


def test_force_unbounded_but_wrench_cone_not_the_whole_space(rng):
    cs = _torsion_chimney()
    assert cs.allows_arbitrary_com_acceleration() and cs.force_cone().v is None
    wcm = check_against_lp(cs, [0.0, 0.0, 1.0], rng, min_checked=3)
    assert wcm.k > 0 and wcm.dimension == 6
    # twisting one way about the vertical is impossible, the other way is fine
    assert not wcm.contains([0, 0, 0, 0, 0, -10.0]) and wcm.contains([0, 0, 0, 0, 0, 10.0])


def test_force_unbounded_pointed_wrench_cone_needs_a_six_dimensional_dual_vector(rng):
    wcm = check_against_lp(_torsion_chimney(), [0.0, 0.0, 1.0], rng)
    assert wcm.lineality == 0 and wcm.force_cone.v is None and wcm.k > 6


def test_cone_that_contains_a_line_but_is_not_the_whole_space(rng):
    # three contacts found by a random search: their wrench cone is a half-space of R^6
    cs = mcwcm.ContactSet([mcwcm.point_contact([0.7, 0.07, 0.34], [0.32, 0.26, -0.91], 1.16, 14),
                           mcwcm.point_contact([0.88, -0.09, -0.79], [-0.22, 0.12, 0.97], 0.09, 7),
                           mcwcm.point_contact([-0.48, -0.67, 0.69], [0.11, 0.66, 0.74], 0.08, 5)])
    wcm = check_against_lp(cs, [0.0, 0.0, 0.0], rng, min_checked=3)
    assert wcm.k == 1 and wcm.lineality == 5 and wcm.dimension == 6
    # every wrench on the boundary hyperplane is feasible in both senses
    rng2 = np.random.default_rng(1)
    r = wcm.W[0]
    for _ in range(5):
        w = rng2.normal(size=6)
        w -= (w @ r) * r
        assert mcwcm.wrench_feasible_lp(cs, w, np.zeros(3)) and mcwcm.wrench_feasible_lp(cs, -w, np.zeros(3))


def test_non_pointed_cone_with_rows_from_generic_generators():
    # a line (+-e1) plus generators on one side of the plane x3 = 0 in R^4: lineality 1
    G = np.array([[1.0, -1.0, 0.2, 0.0, -0.4, 0.1],
                  [0.0, 0.0, 1.0, -1.0, 0.3, 0.2],
                  [0.0, 0.0, 0.5, 0.5, 1.0, 0.0],
                  [0.0, 0.0, 0.0, 0.3, -0.2, 1.0]])
    facets = cone_facets(G)
    assert facets.used_lp and facets.lineality == 1 and facets.dimension == 4 and len(facets.inequalities) > 0
    rng = np.random.default_rng(3)
    for _ in range(200):
        x = rng.normal(size=4)
        res = linprog(np.zeros(G.shape[1]), A_eq=G, b_eq=x, bounds=(0, None), method="highs")
        margin = float(np.min(facets.inequalities @ x))
        if abs(margin) > 1e-6:
            assert (res.status == 0) == (margin >= 0)


def test_half_space_cone_from_generic_generators():
    # generators spanning a closed half-space of R^3 plus its boundary plane: lineality 2, one row
    G = np.array([[1.0, -1.0, 0.0, 0.0, 0.3], [0.0, 0.0, 1.0, -1.0, 0.2], [0.0, 0.0, 0.0, 0.0, 1.0]])
    facets = cone_facets(G)
    assert facets.used_lp and facets.lineality == 2 and facets.dimension == 3
    assert np.allclose(facets.inequalities, [[0, 0, 1]])


def test_whole_space_of_r3_from_generic_generators():
    G = np.hstack([np.eye(3), -np.eye(3), np.ones((3, 1))])
    facets = cone_facets(G)
    assert facets.inequalities.shape == (0, 3) and facets.lineality == 3


def test_lower_dimensional_cone_matches_cdd():
    cs = mcwcm.ContactSet([mcwcm.point_contact([0.1, 0, 0], UP, 0.5), mcwcm.point_contact([-0.1, 0.05, 0], [0, 0.3, 1], 0.7)])
    G = cs.wrench_generators([0, 0, 0.8])
    wcm = cs.wcm([0, 0, 0.8])
    A, E = cdd_inequalities(G)
    ours = wcm.W[: wcm.k - 2 * wcm.n_equalities]
    assert len(E) == wcm.n_equalities == 1
    # in a lower-dimensional cone a row is only defined up to the equality rows: project cdd's
    A = A - np.outer(A @ E[0], E[0])
    A /= np.linalg.norm(A, axis=1, keepdims=True)
    assert len(A) == len(ours) and rows_match(ours, A) and rows_match(A, ours)
    assert rows_match(E, np.vstack([wcm.W[-1:], -wcm.W[-1:]]))


@pytest.mark.parametrize("sides", [3, 4, 7, 16])
def test_single_contact_any_number_of_sides(sides, rng):
    cs = mcwcm.ContactSet([mcwcm.point_contact([0, 0, 0], [0.3, -0.2, 1], 1.2, sides)])
    wcm = check_against_lp(cs, [0.1, 0.2, 0.9], rng, trials=3)
    assert wcm.k == sides + 6


def test_whole_space_by_certificate_and_by_lp_agree(monkeypatch):
    import mcwcm.cone as cone

    G = _chimney().wrench_generators([0, 0, 0.9])
    by_certificate = cone_facets(G)
    assert not by_certificate.used_lp and by_certificate.lineality == 6 and len(by_certificate.inequalities) == 0
    certify = cone.positive_combination_depth  # the LP's split is still certified from the LP's weights
    monkeypatch.setattr(cone, "positive_combination_depth", lambda H, start=None: 0.0 if start is None else certify(H, start))
    by_lp = cone_facets(G)
    assert by_lp.used_lp and by_lp.lineality == 6 and len(by_lp.inequalities) == 0
    # a subspace (two opposite point contacts: 5-D) takes the same two routes to the same answer
    two = mcwcm.ContactSet([mcwcm.point_contact([0.0, 0.5, 1.0], [0, -1, 0], 0.8), mcwcm.point_contact([0.0, -0.5, 1.0], [0, 1, 0], 0.8)])
    assert cone_facets(two.wrench_generators([0, 0, 0.7])).lineality == 5
    monkeypatch.undo()
    assert cone_facets(two.wrench_generators([0, 0, 0.7])).lineality == 5
