"""The replay pages' camera: which points a block hides, and the direction chosen so that none is."""

import numpy as np
import pytest

from mcwcm.robots.scene import Block, rotation_about_y
from mcwcm.robots.view import SIGHT_CLEARANCE, clear_direction, frame_view, hidden_points

CUBE = Block("cube", np.zeros(3), np.eye(3), np.ones(3))  # from -0.5 to 0.5 along each axis


def test_a_block_hides_what_is_behind_it_not_what_is_in_front_or_on_its_near_face():
    eye = np.array([-5.0, 0.0, 0.0])
    points = [[5.0, 0.0, 0.0], [0.5, 0.0, 0.0], [-1.0, 0.0, 0.0], [-0.5, 0.0, 0.0], [-0.49, 0.0, 0.0], [5.0, 0.0, 3.0]]
    # behind; on the far face (the line crosses the cube); in front; on the near face; 1 cm inside
    # (within the allowance); beside it
    assert hidden_points([CUBE], eye, points).tolist() == [True, True, False, False, False, False]


def test_a_line_along_a_face_touches_the_block_and_is_not_hidden_by_it():
    """Parallel to a pair of faces and in the plane of one: exactly on the boundary, not inside."""
    eye, point = np.array([-5.0, 0.0, 0.5]), np.array([5.0, 0.0, 0.5])
    assert not hidden_points([CUBE], eye, [point])[0]
    assert not hidden_points([CUBE], [-5.0, 0.5, 0.5], [[5.0, 0.5, 0.5]])[0]  # along an edge
    assert hidden_points([CUBE], [-5.0, 0.0, 0.4999], [[5.0, 0.0, 0.4999]])[0]  # just inside


def test_the_clearance_grows_each_block():
    eye, point = [-5.0, 0.0, 0.5 + SIGHT_CLEARANCE / 2], [[5.0, 0.0, 0.5 + SIGHT_CLEARANCE / 2]]
    assert not hidden_points([CUBE], eye, point)[0]
    assert hidden_points([CUBE], eye, point, clearance=SIGHT_CLEARANCE)[0]


def test_an_eye_inside_a_block_sees_nothing_and_a_turned_block_is_met_along_its_own_axes():
    assert hidden_points([CUBE], [0.1, 0.0, 0.0], [[3.0, 0.0, 0.0], [0.0, 3.0, 0.0]]).all()
    # a thin slab turned 45 degrees about y: it lies along the diagonal from (-0.49, 0.49) to (0.49, -0.49) in x, z
    slab = Block("slab", np.zeros(3), rotation_about_y(np.pi / 4), np.array([1.4, 2.0, 0.1]))
    eye = np.array([0.0, 0.0, 5.0])
    assert hidden_points([slab], eye, [[0.0, 0.0, -5.0]])[0]  # straight through its middle
    assert not hidden_points([slab], [0.9, 0.0, 5.0], [[0.9, 0.0, -5.0]])[0]  # past its end (0.53 m along x)
    assert hidden_points([slab], [-5.0, 0.0, 0.45], [[5.0, 0.0, 0.45]])[0]  # across its upper half


def test_no_block_keeps_the_preferred_direction():
    framed, preferred = np.array([[0.0, 0.0, 0.0], [1.0, 1.0, 1.0]]), np.array([-1.2, -3.2, 0.9])
    np.testing.assert_allclose(clear_direction([], framed, framed, preferred), preferred / np.linalg.norm(preferred))


def test_a_wall_before_the_preferred_eye_turns_the_view_round_at_the_same_height():
    """A wall between the preferred eye (+x, level) and the robot: the eye goes round it on the
    ring of elevation nearest the preferred one (5 degrees), to the first azimuth clear of it.

    The framed box is the unit cube about the origin (the eye at 0.866 / sin 37.5 deg = 1.42 m);
    the wall's faces, grown by the clearance, are at x = 0.85 and 1.15, y = +-0.35. At azimuth a
    the sight line to the origin crosses x = 0.85 at y = 0.85 tan a: 0.23 at 15 degrees (hidden),
    0.49 at 30 (clear); +30 and -30 are as near, and +30 comes first.
    """
    framed = np.array([[x, y, z] for x in (-0.5, 0.5) for y in (-0.5, 0.5) for z in (-0.5, 0.5)])
    sights = np.zeros((1, 3))
    wall = Block("wall", np.array([1.0, 0.0, 0.0]), np.eye(3), np.array([0.2, 0.6, 4.0]))
    target, offset = frame_view(framed, [1.0, 0.0, 0.0])
    assert hidden_points([wall], target + offset, sights, clearance=SIGHT_CLEARANCE)[0]
    e, a = np.radians(5.0), np.radians(30.0)
    expected = np.array([np.cos(e) * np.cos(a), np.cos(e) * np.sin(a), np.sin(e)])
    np.testing.assert_allclose(clear_direction([wall], sights, framed, [1.0, 0.0, 0.0]), expected, atol=1e-12)


@pytest.mark.parametrize("direction", [[-1.2, -3.2, 0.9], [-3.2, 0.0, 0.4], [0.0, 0.0, 1.0]])
def test_the_preferred_direction_is_kept_when_nothing_is_in_the_way(direction):
    far = Block("far", np.array([20.0, 20.0, 0.0]), np.eye(3), np.ones(3))
    framed = np.array([[0.0, 0.0, 0.0], [0.5, 0.5, 1.5]])
    chosen = clear_direction([far], framed, framed, direction)
    np.testing.assert_allclose(chosen, np.array(direction) / np.linalg.norm(direction))
