"""Facets of point hulls: the low-level Qhull path and the public ConvexHull path agree."""

from __future__ import annotations

import numpy as np
import pytest

import mcwcm.hull as hull
from mcwcm.hull import hull_facets, merge_rows


def _sorted(a, c):
    rows = np.column_stack([a, c])
    return rows[np.lexsort(rows.T[::-1])]


@pytest.mark.parametrize("dim", [2, 3, 4, 5])
def test_both_qhull_paths_give_the_same_facets(dim, monkeypatch):
    rng = np.random.default_rng(dim)
    points = rng.normal(size=(40, dim))
    # coplanar structure too: a cube's corners give non-simplicial facets
    cube = np.array(np.meshgrid(*[[0.0, 1.0]] * dim)).reshape(dim, -1).T
    for pts in (points, cube):
        fast = _sorted(*hull_facets(pts))
        monkeypatch.setattr(hull, "_Qhull", None)
        slow = _sorted(*hull_facets(pts))
        monkeypatch.undo()
        assert fast.shape == slow.shape and np.allclose(fast, slow, atol=1e-12)
    assert len(hull_facets(cube)[0]) == 2 * dim  # one row per facet of the cube


def test_one_dimensional_hull_is_an_interval():
    a, c = hull_facets(np.array([[0.3], [-1.0], [2.0]]))
    assert np.allclose(a, [[-1.0], [1.0]]) and np.allclose(c, [-1.0, -2.0])


def test_merge_rows_keeps_one_of_each():
    rows = np.array([[1.0, 0.0], [0.0, 1.0], [1.0, 0.0], [1.0, 1e-12], [0.6, 0.8]])
    merged = merge_rows(rows)
    assert len(merged) == 3
