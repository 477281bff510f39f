"""Stances by inverse kinematics, on every robot: residuals, joint limits, clearance, clear failures, and the stance
nearest a CoM (exact where the CoM is reachable, the nearest one where it is not)."""

import numpy as np
import pytest

from mcwcm import InvalidArgument, InvalidContact, UnknownName, UnreachableComTarget, UnreachableStance
from mcwcm.robots.nearest_stance import nearest_stance
from mcwcm.robots.placement import Placement
from mcwcm.robots.robots import load_robot, robot_names
from mcwcm.robots.scenario import ScenarioPhase, solve_phases
from mcwcm.robots.scene import wall_top_scene
from mcwcm.robots.stance import COM_TOL, solve_stance
from mcwcm.robots.stance_problem import PENETRATION_TOL

pytestmark = pytest.mark.slow  # Pinocchio (IK)

FORWARD = (1.0, 0.0, 0.0)


@pytest.fixture(scope="module", params=robot_names())
def robot(request):
    return load_robot(request.param)


@pytest.fixture(scope="module")
def scene():
    return wall_top_scene(wall_x=0.55)


def _within_limits(robot, q):
    lo, hi = robot.model.lowerPositionLimit[7:], robot.model.upperPositionLimit[7:]
    return bool(np.all(q[7:] >= lo) and np.all(q[7:] <= hi))


def test_standing_stance_meets_its_placements(robot, scene):
    placements = [Placement("left_sole", "ground", (0.0, 0.1), FORWARD), Placement("right_sole", "incline", (0.0, -0.12), FORWARD)]
    st = solve_stance(robot, scene, placements)
    assert st.position_residual < 1e-6 and st.rotation_residual < 1e-6 and st.penetration < PENETRATION_TOL
    assert _within_limits(robot, st.q)
    R, p = robot.frame_placement(st.q, "right_sole")
    incline = scene.surface("incline")
    assert np.linalg.norm(p - incline.point(0.0, -0.12)) < 1e-6
    assert np.linalg.norm(-R[:, 2] - incline.normal) < 1e-6  # sole pressed flat on the incline
    corners = robot.surface_corners(st.q, "right_sole")
    assert np.all(np.abs((corners - incline.center) @ incline.normal) < 1e-6)
    cs = st.contact_set()
    assert len(cs) == 8
    assert all(np.allclose(c.normal, incline.normal) for c in cs.contacts[4:])


def test_out_of_reach_is_an_unreachable_stance(robot, scene):
    far = [Placement("left_sole", "ground", (0.0, 0.1), FORWARD), Placement("left_hand", "wall.top", (-0.17, 2.5))]
    with pytest.raises(UnreachableStance, match="no stance puts") as info:
        solve_stance(robot, scene, far, max_iterations=60)
    # the hand target is 2.7 m from the sole; neither robot spans 2.5 m from sole to palm
    assert info.value.position_residual > 0.2
    assert info.value.q.shape == (robot.nq,)


def test_feet_too_far_apart_is_unreachable(robot, scene):
    """A scene with no reachable stance for the request: soles 2 m apart."""
    wide = [Placement("left_sole", "ground", (0.0, 1.0), FORWARD), Placement("right_sole", "ground", (0.0, -1.0), FORWARD)]
    with pytest.raises(UnreachableStance):
        solve_stance(robot, scene, wide, max_iterations=80)


def test_bad_requests(robot, scene):
    with pytest.raises(UnknownName, match="no surface 'left_paw'"):
        solve_stance(robot, scene, [Placement("left_paw", "ground")])
    with pytest.raises(UnknownName, match="no surface 'roof'"):
        solve_stance(robot, scene, [Placement("left_sole", "roof")])
    with pytest.raises(InvalidContact, match="at least one"):
        solve_stance(robot, scene, [])
    with pytest.raises(InvalidContact, match="each robot surface once"):
        solve_stance(robot, scene, [Placement("left_sole", "ground"), Placement("left_sole", "ground", (0.5, 0.0))])
    with pytest.raises(InvalidContact, match=r"\.at must lie within"):
        solve_stance(robot, scene, [Placement("left_sole", "wall.top", (0.0, 5.0))])
    with pytest.raises(InvalidContact, match="heading must not be along the surface normal"):
        solve_stance(robot, scene, [Placement("left_sole", "ground", heading=(0, 0, 1))])


# -- the nearest stance to a CoM (robots/nearest_stance.py) --------------------------------------

FEET = [Placement("left_sole", "ground", (0.0, 0.1), FORWARD), Placement("right_sole", "ground", (0.0, -0.1), FORWARD)]


@pytest.fixture(scope="module")
def standing(robot, scene):
    return solve_stance(robot, scene, FEET)


def _met(st):
    return st.position_residual < 1e-6 and st.rotation_residual < 1e-6 and st.penetration < PENETRATION_TOL


def test_a_reachable_com_is_met_to_rounding(robot, scene, standing):
    """3 cm forward and 4 cm down from standing: inside what the legs allow, so met exactly."""
    target = standing.com + np.array([0.03, 0.0, -0.04])
    st = nearest_stance(robot, scene, standing.as_met(FEET), target, q_start=standing.q)
    assert _met(st)
    assert np.linalg.norm(robot.com(st.q) - target) < 1e-9


def test_an_unreachable_com_gives_the_nearest_stance_with_the_contacts_met(robot, scene, standing):
    """1 m above standing is out of reach: the answer stands as tall as it can, contacts exact,
    and no stance the plain IK finds on the way up is nearer."""
    target = standing.com + np.array([0.0, 0.0, 1.0])
    st = nearest_stance(robot, scene, standing.as_met(FEET), target, q_start=standing.q)
    assert _met(st)
    reached = robot.com(st.q)
    error = np.linalg.norm(reached - target)
    assert 0.8 < error < 1.0 - 0.02  # the CoM rose by more than 2 cm, and is still far below
    assert abs(reached[0] - standing.com[0]) < 0.05 and abs(reached[1] - standing.com[1]) < 0.05
    with pytest.raises(UnreachableComTarget, match=r"com_target \(.*\) is out of reach: the closest CoM found is") as info:
        solve_stance(robot, scene, standing.as_met(FEET), q_start=standing.q, com_target=target)
    assert info.value.distance == pytest.approx(np.linalg.norm(info.value.closest - target))
    assert info.value.distance <= error + 1e-6  # it carried on with the nearest stance's descent
    assert info.value.position_residual == 0.0 and info.value.q.shape == (robot.nq,)


@pytest.mark.parametrize("shift", [(0.04, 0.0), (0.0, 0.05), (-0.03, 0.03)])
def test_a_com_target_is_met_when_the_contacts_already_are(robot, scene, standing, shift):
    """The start meets the contacts (a lift-off phase): the target must still be reached, not the
    previous stance returned at iteration 0 with its CoM where it was."""
    target = standing.com[:2] + np.array(shift)
    st = solve_stance(robot, scene, standing.as_met(FEET), q_start=standing.q, com_target=target)
    assert _met(st)
    assert np.linalg.norm(st.com[:2] - target) <= COM_TOL
    assert np.linalg.norm(st.com[:2] - standing.com[:2]) > 0.02  # it moved


def test_an_unreachable_com_target_names_the_phase(robot, scene):
    """In a scenario, the error names the phase, the target and the closest CoM (one line)."""
    phases = [ScenarioPhase("1: both feet", tuple(FEET)), ScenarioPhase("2: far over the toes", tuple(FEET), com_target=(0.5, 0.0))]
    with pytest.raises(UnreachableComTarget) as info:
        solve_phases(robot, scene, phases)
    text = str(info.value)
    assert text.startswith("phase '2: far over the toes': com_target (0.500, 0.000) is out of reach") and "\n" not in text
    assert 0.05 < info.value.distance < 0.5 and info.value.closest[0] < 0.45  # leaning far out, on its toes


def test_a_bad_com_target_is_named(robot, scene, standing):
    for bad in ([0.0], [0.0, np.nan, 1.0], [0.0, 0.0, 0.0, 0.0]):
        with pytest.raises(InvalidArgument, match="com_target"):
            nearest_stance(robot, scene, FEET, bad)
