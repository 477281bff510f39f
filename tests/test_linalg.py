"""Small linear algebra (mcwcm/linalg.py): cross-product matrices, spans, positive dependencies, frames."""

from __future__ import annotations

import numpy as np
from conftest import assert_close, random_unit

from mcwcm.linalg import complement_of_direction, positive_null_combination, rotation_from_z, skew, span_and_complement


def test_skew_is_the_cross_product():
    rng = np.random.default_rng(0)
    for _ in range(20):
        v, w = rng.normal(size=3), rng.normal(size=3)
        assert_close(skew(v) @ w, np.cross(v, w))
        assert_close(skew(v), -skew(v).T)


def test_span_and_complement_split_space_by_the_numerical_rank():
    A = np.array([[1.0, 0, 1], [0, 1, 1], [0, 0, 0], [0, 0, 1e-14]])  # rank 2 (the 1e-14 is rounding)
    span, comp = span_and_complement(A)
    assert span.shape == (4, 2) and comp.shape == (4, 2)
    assert_close(np.hstack([span, comp]).T @ np.hstack([span, comp]), np.eye(4), atol=1e-12)
    assert np.abs(comp.T @ A).max() < 1e-13
    assert span_and_complement(np.zeros((3, 0)))[1].shape == (3, 3)


def test_a_positive_dependency_is_found_only_where_one_exists():
    U = np.array([[1.0, -1, 0, 0], [0, 0, 1, -1], [0.1, 0.1, 0.1, 0.1]])
    assert positive_null_combination(U) is None  # every column has z > 0: no positive combination sums to 0
    V = np.array([[1.0, -1, 0, 0, 0.3], [0, 0, 1, -1, 0.2], [1, 1, -1, -1, 0.0]])
    found = positive_null_combination(V)
    assert found is not None
    alpha, sigma = found
    assert alpha.min() > 0 and np.abs(V @ alpha).max() < 1e-9 and sigma > 0


def test_frames_from_directions_are_orthonormal_and_exact():
    rng = np.random.default_rng(2)
    for y in [*random_unit(rng, 30), np.array([0, 0, 1.0]), np.array([0, 0, -1.0]), np.array([1.0, 0, 0])]:
        R = rotation_from_z(y)
        assert_close(R.T @ R, np.eye(3), atol=1e-12)
        assert_close(R[:, 2], y, atol=1e-12)
        assert abs(np.linalg.det(R) - 1) < 1e-12
        B = complement_of_direction(np.concatenate([y, [0.0, 0.0]]))
        assert B.shape == (5, 4) and np.abs(B.T @ np.concatenate([y, [0.0, 0.0]])).max() < 1e-12
        assert_close(B.T @ B, np.eye(4), atol=1e-12)


def test_cross_rows_is_np_cross_bit_for_bit(rng):
    from mcwcm.linalg import cross_rows

    a, b = rng.normal(size=(50, 3)), rng.normal(size=(50, 3)) * 1e3
    for x, y in ((a, b), (a[0], b), (a, b[0]), (a[0], b[0])):
        assert np.array_equal(cross_rows(x, y), np.cross(x, y))
