"""The feasible CoM accelerations at L̇ = 0, against the LP on the generators."""

import numpy as np
import pytest
from conftest import FAMILIES, random_contact_set
from scipy.spatial import Delaunay

import mcwcm
from mcwcm.acceleration_set import feasible_accelerations
from mcwcm.wcm import GRAVITY


def _wrench(a):
    """The centroidal wrench per unit mass for acceleration a at L̇ = 0 (moments about the CoM)."""
    return np.concatenate([np.asarray(a) - GRAVITY, np.zeros(3)])


def _feasible(cs, com, a):
    return mcwcm.wrench_feasible_lp(cs, _wrench(a), com)


def test_sole_allows_the_support_polygon_cone_and_no_more():
    """A 0.2 x 0.1 m sole 0.9 m under the CoM: the force line must cross the sole, so at a_z = 20
    the widest a_x is 29.81 * 0.1 / 0.9 (friction 0.8 is looser)."""
    cs = mcwcm.ContactSet(mcwcm.rectangle([0, 0, 0], np.eye(3), 0.2, 0.1, 0.8))
    s = feasible_accelerations(cs.wcm([0, 0, 0.9]))
    assert s.dimension == 3 and s.truncated
    assert s.vertices[:, 0].max() == pytest.approx(29.81 * 0.1 / 0.9, rel=1e-9)
    assert s.vertices[:, 1].max() == pytest.approx(29.81 * 0.05 / 0.9, rel=1e-9)
    assert s.vertices[:, 2].min() == pytest.approx(-9.81, abs=1e-9)


def test_point_contact_gives_a_segment_and_outside_its_cone_only_free_fall():
    cs = mcwcm.ContactSet([mcwcm.point_contact([0, 0, 0], [0, 0, 1], 0.8)])
    seg = feasible_accelerations(cs.wcm([0.1, 0, 0.9]))
    assert seg.dimension == 1
    np.testing.assert_allclose(sorted(seg.vertices[:, 2]), [-9.81, 20.0], atol=1e-9)
    np.testing.assert_allclose(seg.vertices[:, 1], 0.0, atol=1e-12)
    fall = feasible_accelerations(cs.wcm([0.9, 0, 0.1]))  # CoM outside the friction cone
    assert fall.dimension == 0
    np.testing.assert_allclose(fall.vertices[0], GRAVITY, atol=1e-9)


def test_two_point_contacts_give_a_polygon_in_their_plane():
    cs = mcwcm.ContactSet([mcwcm.point_contact([0, 0, 0], [0, 0, 1], 0.8), mcwcm.point_contact([0.5, 0, 0], [0, 0, 1], 0.8)])
    s = feasible_accelerations(cs.wcm([0.1, 0, 0.9]))
    assert s.dimension == 2 and len(s.triangles) >= 1
    np.testing.assert_allclose(s.vertices[:, 1], 0.0, atol=1e-9)


def test_whole_space_wcm_gives_the_box():
    cs = mcwcm.ContactSet([mcwcm.point_contact([0, y, 1], [0, -np.sign(y), 0], 0.8) for y in (0.5, -0.5, 0.5, -0.5)][:2]
                          + [mcwcm.point_contact([0.3, y, 1.5], [0, -np.sign(y), 0], 0.8) for y in (0.5, -0.5)])
    s = feasible_accelerations(cs.wcm([0, 0, 1.2]), bound=5.0)
    assert s.dimension == 3
    np.testing.assert_allclose(np.sort(np.abs(s.vertices), axis=None)[-1], 5.0)
    assert len(s.vertices) == 8


@pytest.mark.parametrize("family", FAMILIES)
def test_vertices_and_samples_agree_with_the_lp(rng, family):
    for _ in range(4):
        cs = random_contact_set(rng, int(rng.integers(1, 6)), family)
        com = rng.normal(size=3) * 0.3 + [0, 0, 0.8]
        s = feasible_accelerations(cs.wcm(com), bound=15.0)
        for v in s.vertices:  # every vertex is feasible (up to the LP's tolerance)
            assert mcwcm.wrench_residual_lp(cs, _wrench(v), com) < 1e-6 * (1 + np.linalg.norm(_wrench(v)))
        if s.dimension != 3:
            continue
        inside = Delaunay(s.vertices)
        for a in rng.uniform(-15, 15, size=(25, 3)):
            # skip points within 1e-4 of the boundary: too close for a float comparison
            here = inside.find_simplex(a) >= 0
            near = any((inside.find_simplex(a + 3e-3 * e) >= 0) != here for e in np.vstack([np.eye(3), -np.eye(3)]))
            if near:
                continue
            assert here == _feasible(cs, com, a), a


def test_bad_bound_is_a_clear_error():
    cs = mcwcm.ContactSet([mcwcm.point_contact([0, 0, 0], [0, 0, 1], 0.8)])
    with pytest.raises(ValueError, match="bound"):
        feasible_accelerations(cs.wcm([0, 0, 1]), bound=0.0)
