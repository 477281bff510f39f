"""Queries on a WCM: contains, margin, com_acceleration_feasible, and the LP ground truth."""

from __future__ import annotations

import numpy as np
import pytest

import mcwcm

MASS = 90.0


@pytest.fixture
def biped():
    contacts = mcwcm.rectangle([0, 0.1, 0], np.eye(3), 0.2, 0.1, 0.7) + mcwcm.rectangle([0, -0.1, 0], np.eye(3), 0.2, 0.1, 0.7)
    return mcwcm.ContactSet(contacts)


def test_standing_and_tipping_on_flat_ground(biped):
    wcm = biped.wcm([0, 0, 0.9])
    assert wcm.com_acceleration_feasible(MASS, [0, 0, 0])
    assert wcm.com_acceleration_feasible(MASS, [0, 0, 3.0])  # push harder on the ground
    assert not wcm.com_acceleration_feasible(MASS, [0, 0, -10.0])  # faster than free fall: pulling
    # the ZMP x_zmp = -h a_x / g must stay within the feet's half-length 0.1: a_x < 0.1 g / 0.9
    limit = 0.1 * 9.81 / 0.9
    assert wcm.com_acceleration_feasible(MASS, [0.98 * limit, 0, 0])
    assert not wcm.com_acceleration_feasible(MASS, [1.02 * limit, 0, 0])
    # friction: the 4-sided pyramid has its edges on the diagonals (eq. 3), so along x it reaches
    # mu cos(45 deg) g, not mu g; along a diagonal it reaches mu g
    low = biped.wcm([0, 0, 0.01])
    reach = 0.7 * np.cos(np.pi / 4) * 9.81
    assert low.com_acceleration_feasible(MASS, [0.98 * reach, 0, 0]) and not low.com_acceleration_feasible(MASS, [1.02 * reach, 0, 0])
    diagonal = 0.7 * 9.81 * np.array([1, 1, 0]) / np.sqrt(2)
    assert low.com_acceleration_feasible(MASS, 0.98 * diagonal) and not low.com_acceleration_feasible(MASS, 1.02 * diagonal)


def test_angular_momentum_rate_and_gravity(biped):
    wcm = biped.wcm([0, 0, 0.9])
    assert not wcm.com_acceleration_feasible(MASS, [0, 0, 0], angular_momentum_rate=[0, 0, 500.0])
    assert wcm.com_acceleration_feasible(MASS, [0, 0, 0], angular_momentum_rate=[0, 0, 20.0])
    # on the Moon the same stance tolerates the same ratio a / g
    assert wcm.com_acceleration_feasible(MASS, [0.15, 0, 0], gravity=[0, 0, -1.62])
    assert not wcm.com_acceleration_feasible(MASS, [0.25, 0, 0], gravity=[0, 0, -1.62])
    assert np.allclose(mcwcm.WCM.centroidal_wrench(2.0, [1, 0, 0], [0, 0, 3]), [2, 0, 2 * 9.81, 0, 0, 3])


def test_margin_is_the_smallest_row_and_contains_uses_tol(biped):
    wcm = biped.wcm([0, 0, 0.9])
    w = mcwcm.WCM.centroidal_wrench(MASS, [0, 0, 0])
    assert wcm.margin(w) == pytest.approx(float(np.min(wcm.W @ w)))
    r = wcm.W[0]
    boundary = w - (wcm.W @ w).min() * wcm.W[np.argmin(wcm.W @ w)]
    assert abs(wcm.margin(boundary)) < 1e-9 or wcm.margin(boundary) > 0
    outside = w - (wcm.margin(w) + 1e-6) * wcm.W[np.argmin(wcm.W @ w)]
    assert not wcm.contains(outside) and wcm.contains(outside, tol=1e-5)
    assert r.shape == (6,)


def test_contains_agrees_with_lp_on_the_biped(biped, rng):
    point = np.array([0, 0, 0.9])
    wcm = biped.wcm(point)
    for _ in range(60):
        w = mcwcm.WCM.centroidal_wrench(MASS, rng.normal(scale=3, size=3), rng.normal(scale=30, size=3))
        if abs(wcm.margin(w)) > 1e-6 * np.linalg.norm(w):
            assert wcm.contains(w) == mcwcm.wrench_feasible_lp(biped, w, point)


@pytest.mark.parametrize("bad", [[np.nan] * 6, [0, 0, np.inf, 0, 0, 0], [1, 2, 3], "wrench", None, [[0] * 6]])
def test_bad_wrench_is_an_error_not_an_answer(bad, biped):
    wcm = biped.wcm([0, 0, 0.9])
    with pytest.raises(mcwcm.InvalidWrench, match="wrench"):
        wcm.contains(bad)
    with pytest.raises(mcwcm.InvalidWrench):
        mcwcm.wrench_feasible_lp(biped, bad, [0, 0, 0.9])


def test_bad_wrench_on_a_wcm_without_rows():
    wcm = mcwcm.WCM(np.zeros((0, 6)), np.zeros(3))
    assert wcm.contains(np.ones(6)) and wcm.margin(np.ones(6)) == float("inf")
    with pytest.raises(mcwcm.InvalidWrench):
        wcm.contains([np.nan] * 6)


@pytest.mark.parametrize(
    "kwargs,field",
    [({"mass": 0.0}, "mass"), ({"mass": -1.0}, "mass"), ({"mass": float("nan")}, "mass"),
     ({"acceleration": [0, 0]}, "acceleration"), ({"acceleration": [0, np.nan, 0]}, "acceleration"),
     ({"angular_momentum_rate": [0, 0, np.inf]}, "angular_momentum_rate"), ({"gravity": [0, 0]}, "gravity")],
)
def test_bad_motion_arguments(kwargs, field, biped):
    wcm = biped.wcm([0, 0, 0.9])
    args = {"mass": MASS, "acceleration": [0, 0, 0], **kwargs}
    with pytest.raises(mcwcm.InvalidWrench, match=field):
        wcm.com_acceleration_feasible(**args)


def test_wcm_constructor_validates():
    with pytest.raises(mcwcm.InvalidWrench, match="W"):
        mcwcm.WCM(np.zeros((3, 5)), np.zeros(3))
    with pytest.raises(mcwcm.InvalidWrench, match="W"):
        mcwcm.WCM(np.full((1, 6), np.nan), np.zeros(3))
    with pytest.raises(mcwcm.InvalidWrench, match="point"):
        mcwcm.WCM(np.zeros((0, 6)), [0, 0])


def test_wcm_arrays_are_read_only(biped):
    wcm = biped.wcm([0, 0, 0.9])
    with pytest.raises(ValueError):
        wcm.W[0, 0] = 1.0
    with pytest.raises(ValueError):
        wcm.point[0] = 1.0


def test_a_contact_set_computes_its_wcm_about_a_point_once(monkeypatch):
    import mcwcm.contact_set as module

    cs = mcwcm.ContactSet(mcwcm.rectangle([0, 0, 0], np.eye(3), 0.2, 0.1, 0.8))
    calls = []
    real = module.cone_facets
    monkeypatch.setattr(module, "cone_facets", lambda *a: calls.append(1) or real(*a))
    first = cs.wcm([0, 0, 0.9])
    assert cs.wcm(np.array([0, 0, 0.9])) is first and len(calls) == 1
    other = cs.wcm([0.1, 0, 0.9])
    assert other is not first and len(calls) == 2 and not np.allclose(other.W, first.W)
    for i in range(module.WCM_CACHE_SIZE):  # the oldest points are forgotten, the count stays bounded
        cs.wcm([0, 0, 1.0 + i])
    assert len(cs._wcms) == module.WCM_CACHE_SIZE and cs.wcm([0, 0, 0.9]) is not first
    assert mcwcm.ContactSet(cs.contacts).wcm([0, 0, 0.9]) is not first  # a new set computes its own
