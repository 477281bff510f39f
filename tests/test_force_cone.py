"""The paper's first case: `allows_arbitrary_com_acceleration` against an independent LP check."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import FAMILIES, positively_spans, random_contact_count, random_contact_set, wall_contacts

import mcwcm
from mcwcm.force_cone import classify_force_cone

#: Configurations within this of the decision boundary (hull inradius or separating margin of the
#: unit generators) are left out of the comparison with the LP, whose tolerance is 1e-7.
DECISION_BAND = 1e-6


def _decisive(fc):
    return abs(fc.margin) > DECISION_BAND


def test_agrees_with_positive_spanning_lp_on_random_configurations():
    rng = np.random.default_rng(11)
    compared, arbitrary = 0, 0
    for i in range(600):
        cs = random_contact_set(rng, random_contact_count(rng), FAMILIES[i % len(FAMILIES)])
        fc = cs.force_cone()
        if not _decisive(fc):
            continue
        assert fc.arbitrary == positively_spans(cs.force_generators()), f"configuration {i}: {fc}"
        compared += 1
        arbitrary += fc.arbitrary
    assert compared > 500 and 50 < arbitrary < compared - 50  # both answers occur often


@pytest.mark.parametrize("mu", [0.02, 0.3, 0.8, 1.5])
def test_vertical_chimney_allows_any_acceleration_for_any_friction(mu):
    cs = wall_contacts(mu)
    assert cs.allows_arbitrary_com_acceleration() and positively_spans(cs.force_generators())
    _, s = cs.paper_lp()
    assert s == pytest.approx(0.0, abs=1e-7)  # the paper's LP agrees: no dual vector but 0


def _critical_mu(tilt, sides):
    """The smallest mu at which overhanging walls positively span R^3, by bisection on the LP."""
    lo, hi = 1e-3, 20.0
    for _ in range(40):
        mid = np.sqrt(lo * hi)
        if positively_spans(wall_contacts(mid, tilt, sides=sides).force_generators()):
            hi = mid
        else:
            lo = mid
    return hi


@pytest.mark.parametrize("tilt_deg,sides", [(10, 4), (25, 4), (25, 8), (40, 6)])
def test_overhanging_walls_whose_friction_is_just_too_low(tilt_deg, sides):
    tilt = np.radians(tilt_deg)
    mu_c = _critical_mu(tilt, sides)
    # a circular cone would need mu = tan(tilt); the pyramid, an inner... outer approximation, needs
    # at least that much and at most tan(tilt) / cos(pi / sides)
    assert np.tan(tilt) * 0.999 <= mu_c <= np.tan(tilt) / np.cos(np.pi / sides) * 1.001
    for factor, expected in ((0.99, False), (1.01, True)):
        cs = wall_contacts(mu_c * factor, tilt, sides=sides)
        assert cs.allows_arbitrary_com_acceleration() is expected
        assert positively_spans(cs.force_generators()) is expected


def test_random_chimney_like_configurations():
    rng = np.random.default_rng(12)
    compared = 0
    for _ in range(300):
        cs = wall_contacts(float(np.exp(rng.uniform(np.log(0.05), np.log(1.5)))), rng.uniform(-0.2, 0.8),
                    per_wall=int(rng.integers(1, 4)), rng=rng, sides=int(rng.integers(3, 9)))
        fc = cs.force_cone()
        if _decisive(fc):
            assert fc.arbitrary == positively_spans(cs.force_generators())
            compared += 1
    assert compared > 250


def test_separating_direction_is_valid_and_matches_the_paper_lp(rng):
    for i in range(100):
        cs = random_contact_set(rng, random_contact_count(rng), FAMILIES[i % len(FAMILIES)])
        fc = cs.force_cone()
        U = cs.force_generators()
        v, s = cs.paper_lp()
        if fc.v is not None:
            assert np.isclose(np.linalg.norm(fc.v), 1.0)
            assert float(np.min(fc.v @ (U / np.linalg.norm(U, axis=0)))) == pytest.approx(fc.margin)
            assert fc.margin > 0 and s == pytest.approx(-1.0, abs=1e-6)
            assert np.all(U.T @ v > 0)
        elif fc.arbitrary:
            assert s == pytest.approx(0.0, abs=1e-6)


def test_dual_cone_without_interior_is_not_arbitrary():
    # a line of forces (+-x) and forces that only push up: s = 0 in the paper's LP, yet -z is not
    # available, so the acceleration is not arbitrary (docs/equations.md, the case s = 0)
    U = np.array([[1.0, -1.0, 0.0, 0.0], [0.0, 0.0, 1.0, -1.0], [0.0, 0.0, 1.0, 1.0]])
    fc = classify_force_cone(U)
    assert not fc.arbitrary and fc.v is None and fc.margin == 0.0
    assert not positively_spans(U)
    _, s = mcwcm.lp.paper_lp(U)
    assert s == pytest.approx(0.0, abs=1e-9)


def test_parallel_normals_skip_the_lp_and_use_the_normal():
    n = np.array([0.3, -0.2, 1.0]) / np.linalg.norm([0.3, -0.2, 1.0])
    cs = mcwcm.ContactSet([mcwcm.point_contact(p, n, mu, s) for p, mu, s in (([0, 0, 0], 0.5, 4), ([1, 0, 0.3], 1.2, 7))])
    fc = cs.force_cone()
    assert fc.lp_skipped and np.allclose(fc.v, n) and not fc.arbitrary
    # the margin is the cosine of the widest pyramid edge
    assert fc.margin == pytest.approx(1 / np.sqrt(1 + 1.2**2))


def test_single_contact_is_never_arbitrary(rng):
    for _ in range(20):
        cs = mcwcm.ContactSet([mcwcm.point_contact(rng.normal(size=3), rng.normal(size=3), rng.uniform(0.05, 3), int(rng.integers(3, 12)))])
        assert not cs.allows_arbitrary_com_acceleration() and cs.force_cone().v is not None


def test_positive_combination_depth_is_a_lower_bound_of_the_hull_inradius():
    from mcwcm.force_cone import _classify_by_hull
    from mcwcm.linalg import positive_combination_depth as _positive_combination_depth

    rng = np.random.default_rng(13)
    certified = 0
    for i in range(300):
        cs = random_contact_set(rng, random_contact_count(rng), ("around", "mixed")[i % 2])
        U = cs.force_generators()
        Uh = U / np.linalg.norm(U, axis=0)
        bound, exact = _positive_combination_depth(Uh), _classify_by_hull(Uh)
        if bound > 0:
            certified += 1
            assert exact.arbitrary and bound <= -exact.margin + 1e-12
        if exact.arbitrary and bound > mcwcm.tolerances.FORCE_SPAN_TOL:
            assert cs.force_cone().method == "positive combination"
    assert certified > 30


def test_the_nearest_point_decides_as_the_hull_and_its_v_is_at_least_as_centred():
    """Where Wolfe's nearest point decides (method "nearest point"), the exact 3-D hull says "not
    arbitrary" too, and the hull's own v (if any) is no better centred; across the benchmark's
    families (up to the edge of the second case) and the tests' random ones."""
    from mcwcm.benchmark import FAMILIES as BENCH_FAMILIES
    from mcwcm.force_cone import _classify_by_hull

    rng = np.random.default_rng(2027)
    decided = 0
    sets = [mcwcm.ContactSet(f.draw(rng, n, m)) for f in BENCH_FAMILIES for n, m in ((4, 4), (12, 4), (32, 8)) for _ in range(8)]
    sets += [random_contact_set(rng, random_contact_count(rng), f) for f in FAMILIES for _ in range(30)]
    for cs in sets:
        U = cs.wrench_generators(np.zeros(3))[:3]
        Uh = U / np.linalg.norm(U, axis=0)
        fc = classify_force_cone(U, cs.normals)
        if fc.method != "nearest point":
            continue
        decided += 1
        hull = _classify_by_hull(Uh)
        assert not fc.arbitrary and not hull.arbitrary
        assert fc.margin == float(np.min(fc.v @ Uh)) > 1e-9 and abs(np.linalg.norm(fc.v) - 1.0) < 1e-15
        assert hull.v is None or float(np.min(hull.v @ Uh)) <= fc.margin + 1e-12
    assert decided >= 100, decided
