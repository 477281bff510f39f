"""The LPs (mcwcm/lp.py): the paper's eq. 5, the lineality split, the centred direction, the residual."""

from __future__ import annotations

import numpy as np
import pytest

from mcwcm.lp import centred_direction, max_support_direction, paper_lp, residual_to_cone


def test_the_papers_lp_is_minus_one_when_a_direction_sees_every_generator():
    U = np.array([[0.5, -0.5, 0.0], [0.0, 0.0, 0.5], [1.0, 1.0, 1.0]])
    v, s = paper_lp(U)
    assert s == pytest.approx(-1.0, abs=1e-9) and (U.T @ v).min() > 0


def test_the_papers_lp_is_zero_for_a_line_plus_one_side_yet_that_is_not_arbitrary():
    U = np.array([[1.0, -1.0, 0.0, 0.0], [0.0, 0.0, 1.0, -1.0], [0.0, 0.0, 1.0, 1.0]])
    _, s = paper_lp(U)
    assert s == pytest.approx(0.0, abs=1e-9)


def test_max_support_splits_the_lineality_space_off():
    H = np.array([[1.0, -1.0, 0.0], [0.0, 0.0, 1.0]])  # +-x span a line; +y is one-sided
    y, in_lineality, weights = max_support_direction(H)
    assert in_lineality.tolist() == [True, True, False] and y @ H[:, 2] >= 1 - 1e-7
    # the dual weights are the certificate: positive on the line's two generators, summing to zero
    assert weights[:2].min() >= 1 - 1e-7 and np.abs(H @ weights).max() <= 1e-9


def test_the_centred_direction_maximises_the_least_margin():
    rng = np.random.default_rng(0)
    H = np.array([0.0, 0.0, 1.0])[:, None] + 0.6 * rng.normal(size=(3, 12)) * np.array([[1], [1], [0]])
    H /= np.linalg.norm(H, axis=0)
    y, margin = centred_direction(H)
    best = float((y @ H).min())
    assert margin == best and best > 0.1
    for _ in range(200):  # no random unit direction does better
        d = rng.normal(size=3)
        assert float((d / np.linalg.norm(d) @ H).min()) <= best + 1e-9
    # a cone with a line has no interior direction: not an error, the caller takes another route
    assert centred_direction(np.array([[1.0, -1.0, 0.0], [0.0, 0.0, 1.0]])) == (None, 0.0)


def test_the_residual_is_zero_inside_and_the_distance_outside():
    G = np.eye(3)
    assert residual_to_cone(G, np.array([1.0, 2.0, 0.5])) == pytest.approx(0.0, abs=1e-9)
    assert residual_to_cone(G, np.array([-1.0, 2.0, 0.5])) == pytest.approx(1.0, abs=1e-9)
