"""The nearest stance to a CoM: exact where the CoM is reachable, the nearest stance where it is
not, and always with the contacts met."""

import numpy as np
import pytest

from mcwcm import InvalidArgument
from mcwcm.robots import load_talos
from mcwcm.robots.nearest_stance import nearest_stance
from mcwcm.robots.placement import Placement
from mcwcm.robots.scene import wall_top_scene
from mcwcm.robots.stance import PENETRATION_TOL, solve_stance

pytestmark = pytest.mark.slow  # Pinocchio (IK)

FORWARD = (1.0, 0.0, 0.0)
FEET = [Placement("left_sole", "ground", (0.0, 0.1), FORWARD), Placement("right_sole", "ground", (0.0, -0.1), FORWARD)]


@pytest.fixture(scope="module")
def talos():
    return load_talos()


@pytest.fixture(scope="module")
def scene():
    return wall_top_scene(wall_x=0.55)


@pytest.fixture(scope="module")
def standing(talos, scene):
    return solve_stance(talos, scene, FEET)


def _met(st):
    return st.position_residual < 1e-6 and st.rotation_residual < 1e-6 and st.penetration < PENETRATION_TOL


def test_a_reachable_com_is_met_to_rounding(talos, scene, standing):
    """3 cm forward and 4 cm down from standing: inside what the legs allow, so met exactly."""
    target = standing.com + np.array([0.03, 0.0, -0.04])
    st = nearest_stance(talos, scene, standing.as_met(FEET), target, q_start=standing.q)
    assert _met(st)
    assert np.linalg.norm(talos.com(st.q) - target) < 1e-9


def test_an_unreachable_com_gives_the_nearest_stance_with_the_contacts_met(talos, scene, standing):
    """1 m above standing is out of reach: the answer stands as tall as it can, contacts exact,
    and no stance the plain IK finds on the way up is nearer."""
    target = standing.com + np.array([0.0, 0.0, 1.0])
    st = nearest_stance(talos, scene, standing.as_met(FEET), target, q_start=standing.q)
    assert _met(st)
    reached = talos.com(st.q)
    error = np.linalg.norm(reached - target)
    assert 0.8 < error < 1.0 - 0.02  # the CoM rose by more than 2 cm, and is still far below
    assert abs(reached[0] - standing.com[0]) < 0.05 and abs(reached[1] - standing.com[1]) < 0.05
    pulled = solve_stance(talos, scene, standing.as_met(FEET), q_start=standing.q, com_target=target)
    assert error <= np.linalg.norm(pulled.com - target) + 1e-6


def test_a_bad_com_target_is_named(talos, scene, standing):
    for bad in ([0.0, 0.0], [0.0, np.nan, 1.0]):
        with pytest.raises(InvalidArgument, match="com_target"):
            nearest_stance(talos, scene, FEET, bad)
