"""The Talos model: mass, surfaces from its meshes, and frames/CoM exactly as Pinocchio says."""

import numpy as np
import pinocchio as pin
import pytest
from conftest import assert_close

from mcwcm import InvalidConfiguration, UnknownName
from mcwcm.robots import load_talos
from mcwcm.robots.model_files import data_directory
from mcwcm.robots.robots import description

pytestmark = pytest.mark.slow  # Pinocchio (Talos)


@pytest.fixture(scope="module")
def talos():
    return load_talos()


def test_model_sizes_and_mass(talos):
    assert (talos.nq, talos.nv) == (39, 38)
    assert_close(talos.mass, 90.272192, atol=1e-6, what="Talos mass (kg)")
    assert (data_directory(description("talos").urdf) / "example-robot-data" / description("talos").urdf).is_file()


def test_surface_dimensions_are_the_documented_ones(talos):
    s = talos.surfaces
    assert sorted(s) == ["left_hand", "left_sole", "left_sole_front", "right_hand", "right_sole", "right_sole_front"]
    assert_close(np.array(s["left_sole"].size), [0.1951, 0.1174], atol=1e-4, what="sole length x width")
    assert_close(np.array(s["right_sole"].size), [0.1951, 0.1174], atol=1e-4)
    assert_close(s["left_sole_front"].size[0], 0.1046, atol=1e-4, what="front edge length")
    assert_close(np.array(s["left_hand"].size), [0.0322, 0.0725], atol=1e-4, what="left hand patch")
    assert_close(np.array(s["right_hand"].size), [0.0496, 0.0996], atol=1e-4, what="right hand patch")
    assert len(s["left_sole"].corners) == 4 and len(s["left_sole_front"].corners) == 2 and len(s["left_hand"].corners) == 4


def test_hand_patch_is_the_outermost_face_of_the_hand(talos):
    """No collision vertex of the hand lies beyond the patch's plane (1 mm tolerance)."""
    m, cm = talos.model, talos.collision_model
    d = m.createData()
    pin.framesForwardKinematics(m, d, talos.q_reference)
    for side in ("left", "right"):
        oMs = d.oMf[m.getFrameId(f"{side}_hand")]
        for obj in cm.geometryObjects:
            if m.frames[obj.parentFrame].name.startswith(f"gripper_{side}_") and hasattr(obj.geometry, "vertices"):
                M = oMs.actInv(d.oMi[obj.parentJoint] * obj.placement)
                z = np.asarray(obj.geometry.vertices()) @ M.rotation[2] + M.translation[2]
                assert z.max() <= 1e-3, (side, obj.name, z.max())


def test_contacts_and_com_follow_pinocchio_when_a_joint_moves(talos):
    q = talos.q_reference.copy()
    knee = talos.model.joints[talos.model.getJointId("leg_left_4_joint")].idx_q
    before = talos.contact_set(q, {"left_sole": (None, 0.8)})
    com_before = talos.com(q)
    q[knee] += 0.3
    after = talos.contact_set(q, {"left_sole": (None, 0.8)})
    d = talos.model.createData()
    pin.framesForwardKinematics(talos.model, d, q)
    M = d.oMf[talos.model.getFrameId("left_sole")]
    expected = talos.surface("left_sole").corners @ M.rotation.T + M.translation
    assert_close(np.array([c.position for c in after]), expected, atol=1e-12, what="corners vs Pinocchio")
    assert np.linalg.norm(after.contacts[0].position - before.contacts[0].position) > 0.05
    assert_close(talos.com(q), pin.centerOfMass(talos.model, d, q), atol=1e-12, what="CoM vs Pinocchio")
    assert np.linalg.norm(talos.com(q) - com_before) > 1e-3
    # the normal is the surface's own (into the robot) when no scene normal is given
    assert_close(after.contacts[0].normal, -M.rotation[:, 2], atol=1e-12)


def test_centroidal_momentum_matrix_gives_the_com_velocity(talos):
    rng = np.random.default_rng(3)
    v = rng.normal(size=talos.nv)
    A = talos.centroidal_momentum_matrix(talos.q_reference)
    Jc = pin.jacobianCenterOfMass(talos.model, talos.model.createData(), talos.q_reference)
    assert A.shape == (6, 38)
    assert_close(A[:3] @ v, talos.mass * Jc @ v, atol=1e-9, what="linear momentum = m * CoM velocity")


def test_bad_names_and_configurations(talos):
    with pytest.raises(UnknownName, match=r"no surface 'left_foot'.*left_sole"):
        talos.surface("left_foot")
    with pytest.raises(UnknownName, match="no frame 'nose_link'"):
        talos.frame_placement(talos.q_reference, "nose_link")
    with pytest.raises(InvalidConfiguration, match="q must have shape"):
        talos.com(np.zeros(7))
    q = talos.q_reference.copy()
    q[3:7] = [0, 0, 0, 2.0]
    with pytest.raises(InvalidConfiguration, match="quaternion"):
        talos.com(q)
    q = talos.q_reference.copy()
    q[10] = 5.0
    with pytest.raises(InvalidConfiguration, match=r"q\[10\] \(leg_left_4_joint\) must be within"):
        talos.com(q)
    q = talos.q_reference.copy()
    q[0] = np.nan
    with pytest.raises(InvalidConfiguration, match="finite"):
        talos.com(q)


def test_joint_bounds_are_the_models_limits_without_the_free_flyer(talos):
    b, m = talos.joint_bounds, talos.model
    assert b.lower.shape == b.upper.shape == (talos.nq - 7,) and b.velocity.shape == b.effort.shape == (talos.nv - 6,)
    assert np.array_equal(b.lower, m.lowerPositionLimit[7:]) and np.array_equal(b.upper, m.upperPositionLimit[7:])
    assert np.array_equal(b.velocity, m.velocityLimit[6:]) and np.array_equal(b.effort, m.effortLimit[6:])
    assert np.all(b.lower <= b.upper) and np.all(b.effort > 0)


def test_with_joints_sets_named_joints_and_checks_them(talos):
    q = talos.with_joints(talos.q_reference, {"leg_left_4_joint": 1.2})
    assert q[talos.model.joints[talos.model.getJointId("leg_left_4_joint")].idx_q] == 1.2
    assert np.count_nonzero(q != talos.q_reference) == 1
    with pytest.raises(UnknownName, match="no joint 'leg_left_9_joint'"):
        talos.with_joints(talos.q_reference, {"leg_left_9_joint": 0.0})
    with pytest.raises(InvalidConfiguration, match="leg_left_4_joint"):
        talos.with_joints(talos.q_reference, {"leg_left_4_joint": 3.5})
