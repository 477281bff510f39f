"""Placements resolved against a scene (robots/placement.py): where a robot surface must go, and refusals by name."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import assert_close

import mcwcm
from mcwcm.robots import wall_top
from mcwcm.robots.placement import Placement, resolve
from mcwcm.robots.surfaces import SURFACE_TO_CONTACT, RobotSurface, rectangle_corners

SOLE = RobotSurface("left_sole", "left_sole_link", np.diag([1.0, -1.0, -1.0]), [0, 0, 0], rectangle_corners(0.2, 0.1), "a test sole")
SCENE = wall_top.scene()


def test_a_placement_on_the_ground_goes_where_it_says_with_the_heading_asked():
    target = resolve(Placement("left_sole", "ground", (0.3, -0.2), (0.0, 1.0, 0.0)), SOLE, SCENE)
    assert_close(target.position, [0.3, -0.2, 0.0])
    contact_frame = target.rotation @ SURFACE_TO_CONTACT.T
    assert_close(contact_frame[:, 2], [0, 0, 1.0], atol=1e-12)  # the contact normal is the ground's
    assert_close(contact_frame[:, 0], [0, 1.0, 0], atol=1e-12)  # the heading, in the ground's plane
    assert target.free_axes.shape == (0, 3) and target.mu == pytest.approx(0.8)


def test_a_free_heading_leaves_the_turn_about_the_normal_to_the_ik():
    target = resolve(Placement("left_sole", "wall.top", (0.0, 0.0)), SOLE, SCENE)
    assert target.free_axes.shape == (1, 3) and np.allclose(np.abs(target.free_axes[0]), [0, 0, 1.0])


def test_a_heading_is_projected_onto_the_surface_and_a_normal_heading_is_refused():
    tilted = resolve(Placement("left_sole", "ground", (0, 0), (1.0, 0.0, 5.0)), SOLE, SCENE)
    assert_close((tilted.rotation @ SURFACE_TO_CONTACT.T)[:, 0], [1.0, 0, 0], atol=1e-12)
    with pytest.raises(mcwcm.InvalidContact, match="heading must not be along the surface normal"):
        resolve(Placement("left_sole", "ground", (0, 0), (0.0, 0.0, 1.0)), SOLE, SCENE)


def test_a_point_off_the_surface_and_an_unknown_surface_are_refused_by_name():
    with pytest.raises(mcwcm.InvalidContact, match=r"placement of 'left_sole' on 'wall.top'.at must lie within"):
        resolve(Placement("left_sole", "wall.top", (0.0, 5.0)), SOLE, SCENE)
    with pytest.raises(mcwcm.UnknownName, match="ground"):
        resolve(Placement("left_sole", "floor"), SOLE, SCENE)
