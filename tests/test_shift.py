"""The shifted WCM (eq. 14) equals the WCM recomputed at the new point."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import FAMILIES, assert_close, random_contact_count, random_contact_set, same_cone

import mcwcm
from mcwcm.linalg import skew


def test_shift_equals_recomputation(rng):
    for i in range(150):
        cs = random_contact_set(rng, random_contact_count(rng), FAMILIES[i % len(FAMILIES)])
        point = rng.uniform(-0.5, 0.5, 3)
        delta = rng.normal(scale=0.5, size=3)
        shifted = cs.wcm(point).shift(delta)
        assert_close(shifted.point, point + delta)
        same_cone(shifted, cs.wcm(point + delta))


def test_shift_is_the_formula_of_eq_14_with_unit_rows(rng):
    cs = random_contact_set(rng, 6, "vertical")
    wcm = cs.wcm(np.zeros(3))
    delta = np.array([0.2, -0.1, 0.3])
    T = np.eye(6)
    T[3:, :3] = skew(delta)
    expected = wcm.W @ T
    expected /= np.linalg.norm(expected, axis=1, keepdims=True)
    assert_close(wcm.shift(delta).W, expected, atol=1e-14)
    assert_close(np.linalg.norm(wcm.shift(delta).W, axis=1), np.ones(wcm.k), atol=1e-13)


def test_shifts_compose_and_at_is_absolute(rng):
    cs = random_contact_set(rng, 8, "mixed")
    wcm = cs.wcm([0, 0, 1.0])
    a, b = np.array([0.1, 0.2, -0.1]), np.array([-0.3, 0.05, 0.2])
    assert_close(wcm.shift(a).shift(b).W, wcm.shift(a + b).W, atol=1e-12)
    assert_close(wcm.at([0.5, 0.5, 0.5]).W, wcm.shift(np.array([0.5, 0.5, -0.5])).W, atol=1e-12)
    assert_close(wcm.shift(np.zeros(3)).W, wcm.W, atol=1e-15)
    assert_close(wcm.shift(a).shift(-a).W, wcm.W, atol=1e-12)


def test_shift_keeps_equality_pairs():
    cs = mcwcm.ContactSet([mcwcm.point_contact([0, 0, 0], [0, 0, 1], 0.5)])
    shifted = cs.wcm([0, 0, 1]).shift([0.3, 0.1, -0.2])
    e = shifted.W[shifted.k - 2 * shifted.n_equalities :]
    n = shifted.n_equalities
    assert_close(e[:n], -e[n:], atol=1e-15)


def test_shift_leaves_the_original_untouched(rng):
    wcm = random_contact_set(rng, 5, "vertical").wcm(np.zeros(3))
    before = wcm.W.copy()
    wcm.shift([1.0, 2.0, 3.0])
    assert np.array_equal(wcm.W, before) and not wcm.W.flags.writeable


@pytest.mark.parametrize("bad", [[np.nan, 0, 0], [0, np.inf, 0], [1, 2], "abc", [[1, 2, 3]]])
def test_shift_rejects_bad_delta(bad, rng):
    wcm = random_contact_set(rng, 3, "vertical").wcm(np.zeros(3))
    with pytest.raises(mcwcm.InvalidWrench, match="delta"):
        wcm.shift(bad)
