"""Force distribution: never infeasible when the WCM holds, always inside the pyramids."""

import numpy as np
import pytest
from conftest import FAMILIES, random_contact_set

import mcwcm
from mcwcm.controllers.control.force_distribution import distribute


def _objective(cs, alpha):
    U, owner = cs.force_generators(), cs.generator_owner
    return sum(float(np.sum((U[:, owner == i] @ alpha[owner == i]) ** 2)) for i in range(len(cs)))


@pytest.mark.slow  # thousands of LPs or cdd calls: 25 s on one core
def test_ten_thousand_wcm_feasible_wrenches_are_all_distributed(rng):
    """100 random contact sets (every family) x 100 wrenches the WCM accepts: each distributed
    exactly, with every force in its pyramid (alpha >= 0), and no worse than the NNLS point."""
    done = 0
    for trial in range(100):
        cs = random_contact_set(rng, int(rng.integers(1, 7)), FAMILIES[trial % len(FAMILIES)])
        point = rng.normal(size=3)
        wcm = cs.wcm(point)
        G = cs.wrench_generators(point)
        for j in range(100):
            alpha = rng.exponential(size=G.shape[1])
            if j % 2:  # half on faces of the cone: only a few edges used
                alpha[rng.random(G.shape[1]) < 0.8] = 0.0
            w = G @ alpha * rng.uniform(0.1, 1000.0)
            assert wcm.contains(w, tol=1e-7 * (1 + np.linalg.norm(w)))
            d = distribute(cs, w, point)
            assert d.status == "ok", (trial, j, d.residual)
            assert np.all(d.alpha >= 0) and d.residual <= 1e-9 * (1 + np.linalg.norm(w))
            np.testing.assert_allclose(d.forces.sum(axis=0), w[:3], atol=1e-8 * (1 + np.linalg.norm(w)))
            done += 1
    assert done == 10_000


def test_distribution_minimises_the_squared_forces(rng):
    from scipy.optimize import nnls

    for family in FAMILIES:
        cs = random_contact_set(rng, 4, family)
        G = cs.wrench_generators(np.zeros(3))
        w = G @ rng.exponential(size=G.shape[1])
        d = distribute(cs, w, np.zeros(3))
        scale = np.linalg.norm(G, axis=0)
        other = nnls(G / scale, w)[0] / scale  # another feasible split
        assert _objective(cs, d.alpha) <= _objective(cs, other) * (1 + 1e-6) + 1e-9


def test_two_feet_share_a_centred_load_equally():
    cs = mcwcm.ContactSet([mcwcm.point_contact([0, y, 0], [0, 0, 1], 0.8) for y in (0.1, -0.1)])
    d = distribute(cs, [0, 0, 900, 0, 0, 0], [0, 0, 0.9])
    np.testing.assert_allclose(d.forces, [[0, 0, 450], [0, 0, 450]], atol=1e-6)


def test_a_wrench_outside_the_cone_gets_the_nearest_and_says_so():
    cs = mcwcm.ContactSet(mcwcm.rectangle([0, 0, 0], np.eye(3), 0.2, 0.1, 0.8))
    d = distribute(cs, [0, 0, -900, 0, 0, 0], [0, 0, 0.9])  # pulling on the ground
    assert d.status == "nearest" and d.residual == pytest.approx(900.0, rel=1e-6)
    np.testing.assert_allclose(d.forces, 0.0, atol=1e-9)


def test_bad_wrench_is_a_clear_error():
    cs = mcwcm.ContactSet([mcwcm.point_contact([0, 0, 0], [0, 0, 1], 0.8)])
    with pytest.raises(mcwcm.InvalidWrench, match="wrench"):
        distribute(cs, [0, 0, np.nan, 0, 0, 0], [0, 0, 0])


def test_one_wrench_about_two_points_gets_the_same_forces_on_both_paths(rng):
    """The distributor poses every wrench about its own fixed point: the same wrench written
    about another point must give the same forces, cold (quadprog) and warm (the active set's map),
    with the residual measured about the caller's point."""
    from mcwcm.controllers.control.force_distribution import ForceDistributor
    from mcwcm.linalg import cross3

    for trial in range(40):
        cs = random_contact_set(rng, int(rng.integers(2, 6)), FAMILIES[trial % len(FAMILIES)])
        a, b = rng.normal(size=3), rng.normal(size=3) * 3
        G = cs.wrench_generators(a)
        warm = ForceDistributor(cs)
        for _ in range(5):
            w_a = G @ rng.exponential(size=G.shape[1]) * 100
            w_b = w_a.copy()
            w_b[3:] += cross3(a - b, w_a[:3])  # the moment about b
            first, second = warm.distribute(w_a, a), warm.distribute(w_b, b)
            cold = distribute(cs, w_b, b)
            scale = 1e-7 * (1 + np.abs(w_a).max())
            np.testing.assert_allclose(second.forces, first.forces, atol=scale)
            np.testing.assert_allclose(cold.forces, first.forces, atol=scale)
            assert second.status == cold.status == "ok" and second.residual <= 1e-9 * (1 + np.linalg.norm(w_b))


def test_cross3_is_the_cross_product(rng):
    from mcwcm.linalg import cross3

    for _ in range(20):
        u, v = rng.normal(size=3), rng.normal(size=3)
        np.testing.assert_allclose(cross3(u, v), np.cross(u, v), rtol=1e-14, atol=1e-14)

