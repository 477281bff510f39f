"""Scenes: faces with the right normals and extents, and depth inside blocks."""

import numpy as np
import pytest
from conftest import assert_close

from mcwcm import InvalidContact, UnknownName
from mcwcm.robots.scene import Block, Scene, SceneSurface, chimney_scene, wall_top_scene


def test_wall_top_scene_surfaces():
    s = wall_top_scene(wall_x=0.55)
    assert sorted(s.surfaces) == ["ground", "incline", "wall.front", "wall.top"]
    assert_close(s.surface("ground").normal, [0, 0, 1])
    assert_close(s.surface("wall.front").normal, [-1, 0, 0])
    assert_close(s.surface("wall.top").center, [0.75, 0, 1.2])
    assert_close(s.surface("incline").normal, np.array([-1, 0, 1]) / np.sqrt(2), atol=1e-12)
    assert_close(s.surface("incline").point(0, 0), [0.4, 0, 0.15], atol=1e-12)
    for surface in s.surfaces.values():
        R = surface.rotation
        assert_close(R.T @ R, np.eye(3), atol=1e-12)
        assert np.linalg.det(R) > 0
        assert surface.contains(surface.point(0.01, -0.01))
        assert not surface.contains(surface.center + 0.01 * surface.normal)


def test_chimney_walls_face_each_other():
    s = chimney_scene(1.0)
    assert_close(s.surface("left_wall").normal, [0, -1, 0])
    assert_close(s.surface("right_wall").normal, [0, 1, 0])
    assert_close(s.surface("left_wall").center[1] - s.surface("right_wall").center[1], 1.0)


def test_depth_within_a_band_is_exact_there_and_a_floor_beyond():
    """Random points around a scene with a rotated block (the incline): where the depth is above
    -band the banded depth is the full one, bit for bit; beyond, it is -band with no way out."""
    s = wall_top_scene(wall_x=0.55)
    rng = np.random.default_rng(3)
    points = rng.uniform([-0.5, -0.8, -0.3], [1.5, 0.8, 1.6], size=(20000, 3))
    for band in (0.01, 0.05, 0.3):
        full, out_full = s.depth(points)
        near, out_near = s.depth_within(points, band)
        kept = full >= -band
        assert 0 < kept.sum() < len(points)
        assert np.array_equal(near[kept], full[kept]) and np.array_equal(out_near[kept], out_full[kept])
        assert np.all(near[~kept] == -band) and np.all(out_near[~kept] == 0.0)


def test_depth_inside_and_outside():
    s = wall_top_scene(wall_x=0.55)
    depth, out = s.depth(np.array([[0.0, 0.0, -0.01], [0.0, 0.0, 0.1], [0.6, 0.0, 1.0]]))
    assert_close(depth[:2], [0.01, -0.1], atol=1e-12)
    assert_close(out[0], [0, 0, 1])
    assert (depth[2] > 0 and out[2] @ [-1, 0, 0] > 0.99) or out[2] @ [0, 0, 1] > 0.99


def test_bad_scenes():
    b = Block("b", [0, 0, 0], np.eye(3), [1, 1, 1])
    with pytest.raises(InvalidContact, match="size must be > 0"):
        Block("b", [0, 0, 0], np.eye(3), [1, 0, 1])
    with pytest.raises(InvalidContact, match="face must be one of"):
        SceneSurface("s", b, "up", 0.8)
    with pytest.raises(InvalidContact, match="mu must be > 0"):
        SceneSurface("s", b, "+z", -0.1)
    with pytest.raises(InvalidContact, match="duplicate surface names"):
        Scene("x", [b], [SceneSurface("s", b, "+z", 0.8), SceneSurface("s", b, "-z", 0.8)])
    with pytest.raises(UnknownName, match="no surface 'roof'"):
        wall_top_scene().surface("roof")
    with pytest.raises(InvalidContact, match="spacing"):
        chimney_scene(0.0)
