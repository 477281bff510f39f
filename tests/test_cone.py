"""The H-representation of a cone (mcwcm/cone.py) on cones whose facets are known in closed form."""

from __future__ import annotations

import numpy as np
from conftest import rows_match

from mcwcm.cone import cone_facets


def test_the_positive_orthant_has_the_coordinate_planes_as_facets():
    f = cone_facets(np.eye(4), np.ones(4))
    assert f.dimension == 4 and f.lineality == 0 and not f.used_lp
    assert len(f.inequalities) == 4 and rows_match(f.inequalities, np.eye(4)) and rows_match(np.eye(4), f.inequalities)


def test_a_square_pyramid_has_four_facets_whatever_y_is_given():
    G = np.array([[1.0, -1, -1, 1], [1, 1, -1, -1], [1, 1, 1, 1]])
    expected = np.array([[-1.0, 0, 1], [1, 0, 1], [0, -1, 1], [0, 1, 1]]) / np.sqrt(2)
    for y in (np.array([0, 0, 1.0]), np.array([0.3, 0.2, 1.0]), None):
        f = cone_facets(G, y)
        assert rows_match(f.inequalities, expected) and rows_match(expected, f.inequalities), y
    assert cone_facets(G, None).used_lp  # without a y, the max-support LP finds one


def test_a_wrong_y_is_ignored_not_trusted():
    G = np.array([[1.0, -1, -1, 1], [1, 1, -1, -1], [1, 1, 1, 1]])
    f = cone_facets(G, np.array([0, 0, -1.0]))
    assert len(f.inequalities) == 4 and (f.inequalities @ G).min() > -1e-12


def test_a_half_plane_in_three_d_has_an_equality_and_one_inequality():
    G = np.array([[1.0, -1.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.0, 0.0]])  # spans z = 0, with y >= 0
    f = cone_facets(G)
    assert f.dimension == 2 and f.lineality == 1
    assert rows_match(np.abs(f.equalities), np.array([[0, 0, 1.0]])) and rows_match(f.inequalities, np.array([[0, 1.0, 0]]))


def test_the_whole_space_has_no_rows():
    G = np.hstack([np.eye(3), -np.eye(3)])
    f = cone_facets(G)
    assert f.inequalities.shape == (0, 3) and f.equalities.shape == (0, 3) and f.lineality == 3
