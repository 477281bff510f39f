"""The compiled feedback and kinematics kernels against their definitions and Pinocchio.

log₃ is checked against the rotation vector that made the rotation (exp₃ of a known θ a), where
Pinocchio's own log₃ (through acos) loses up to 4e-11 near π; our exp₃ against Pinocchio's and
against Rodrigues' formula in its series form at small angles; the base rotation against
Pinocchio's forward kinematics bit for bit; the stacked frame rows, origins and centroidal terms
against the per-frame and per-call ones.
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pinocchio as pin
import pytest

from mcwcm.controllers.control.dynamics_terms import dynamics_terms, quaternion_rotation
from mcwcm.controllers.control.rotations import NEAR_PI_COS, SMALL_ANGLE, exp3, log3
from mcwcm.controllers.control.tasks.feedback import frame_feedback, rotation_error


def _axis(rng) -> np.ndarray:
    a = rng.normal(size=3)
    return a / np.linalg.norm(a)


@pytest.mark.parametrize("angles", ["uniform", "tiny", "near pi", "around the switch"])
def test_log3_gives_back_the_rotation_vector_to_rounding(angles):
    rng = np.random.default_rng(3)
    switch = np.arccos(NEAR_PI_COS)
    draw = {"uniform": lambda: rng.uniform(0.0, np.pi), "tiny": lambda: 10.0 ** rng.uniform(-14, -2),
            "near pi": lambda: np.pi - 10.0 ** rng.uniform(-9, -1), "around the switch": lambda: switch + rng.uniform(-1e-6, 1e-6)}
    for _ in range(2000):
        theta, a = draw[angles](), _axis(rng)
        np.testing.assert_allclose(log3(pin.exp3(theta * a)), theta * a, rtol=0.0, atol=4e-15)


def test_log3_of_the_identity_and_of_half_turns():
    assert np.array_equal(log3(np.eye(3)), np.zeros(3))
    for a in np.eye(3):
        w = log3(pin.exp3(np.pi * a))  # ±π a: the same rotation
        np.testing.assert_allclose(np.abs(w), np.pi * a, atol=1e-15)


@pytest.mark.parametrize("angles", ["uniform", "tiny", "around the series' switch", "near pi"])
def test_exp3_is_pinocchios_to_rounding_and_a_rotation(angles):
    rng = np.random.default_rng(6)
    draw = {"uniform": lambda: rng.uniform(0.0, np.pi), "tiny": lambda: 10.0 ** rng.uniform(-16, -5),
            "around the series' switch": lambda: SMALL_ANGLE * (1.0 + rng.uniform(-1e-3, 1e-3)),
            "near pi": lambda: np.pi - 10.0 ** rng.uniform(-9, -1)}
    for _ in range(2000):
        w = draw[angles]() * _axis(rng)
        R = exp3(w)
        np.testing.assert_allclose(R, pin.exp3(w), rtol=0.0, atol=2e-15)
        np.testing.assert_allclose(R @ R.T, np.eye(3), rtol=0.0, atol=4e-15)
        assert np.linalg.det(R) > 0.0
    w = np.array([3e-5, -2e-5, 1e-5])  # in the series branch: exp's own series to K⁵ (the rest is below 1e-28)
    K = np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])
    series = np.eye(3) + sum(np.linalg.matrix_power(K, n) / np.prod(np.arange(1.0, n + 1)) for n in range(1, 6))
    np.testing.assert_allclose(exp3(w), series, rtol=0.0, atol=4e-16)
    assert np.array_equal(exp3(np.zeros(3)), np.eye(3))


def test_rotation_error_and_frame_feedback_are_their_formulas():
    rng = np.random.default_rng(4)
    M = np.eye(4)
    for _ in range(200):
        M[:3, :3], M[:3, 3] = pin.exp3(rng.normal(size=3)), rng.normal(size=3)
        R, p = M[:3, :3], M[:3, 3]  # views, as a placement's are
        R_ref, p_ref = pin.exp3(rng.normal(size=3)), rng.normal(size=3)
        expected_error = R @ pin.log3(R.T @ R_ref)
        np.testing.assert_allclose(rotation_error(R, R_ref), expected_error, atol=1e-9)  # pin.log3's own error
        J, v, drift = rng.normal(size=(6, 9)), rng.normal(size=9), rng.normal(size=6)
        velocity, acceleration = rng.normal(size=6), rng.normal(size=6)
        kp, kd = 400.0, 40.0
        expected = acceleration + kp * np.concatenate([p_ref - p, rotation_error(R, R_ref)]) + kd * (velocity - J @ v) - drift
        np.testing.assert_allclose(frame_feedback(R, p, R_ref, p_ref, velocity, acceleration, J, v, drift, kp, kd), expected,
                                   rtol=1e-13, atol=1e-10)


def _humanoid():
    model = pin.buildSampleModelHumanoidRandom()
    model.lowerPositionLimit[:7], model.upperPositionLimit[:7] = -1.0, 1.0
    ids = {f.name: i for i, f in enumerate(model.frames)}
    return SimpleNamespace(model=model, data=model.createData(), frame_id=ids.__getitem__, mass=sum(i.mass for i in model.inertias))


def test_base_rotation_is_pinocchios_bit_for_bit_and_frame_rows_stack_in_order():
    robot = _humanoid()
    rng = np.random.default_rng(5)
    frames = ("lleg6_body", "rarm6_body", "chest_body")
    for _ in range(50):
        q = pin.randomConfiguration(robot.model)
        v = rng.normal(size=robot.model.nv)
        terms = dynamics_terms(robot, q, v, frames)
        assert np.array_equal(terms.base_rotation, robot.data.oMi[1].rotation)
        assert np.array_equal(quaternion_rotation(q[3:7]), terms.base_rotation)
        for name in frames:
            fid = robot.frame_id(name)
            np.testing.assert_array_equal(terms.jacobians[name],
                                          pin.getFrameJacobian(robot.model, robot.data, fid, pin.LOCAL_WORLD_ALIGNED))
        Ag = pin.computeCentroidalMap(robot.model, robot.data, q)
        np.testing.assert_array_equal(terms.centroidal_map, Ag)
        np.testing.assert_allclose(terms.momentum, Ag @ v, rtol=1e-13, atol=1e-13)
        pin.computeCentroidalMapTimeVariation(robot.model, robot.data, q, v)
        np.testing.assert_allclose(terms.centroidal_drift, robot.data.dAg @ v, rtol=1e-13, atol=1e-12)
        origins = terms.origins_of(frames[:2])
        assert np.shares_memory(origins, terms.stacked_placements)
        np.testing.assert_array_equal(origins, [terms.placements[s][1] for s in frames[:2]])
        np.testing.assert_array_equal(terms.origins_of(frames[::-1]), [terms.placements[s][1] for s in frames[::-1]])
        J, drift = terms.rows_of(frames[:2])
        assert np.shares_memory(J, terms.stacked_jacobians)  # the leading frames: views
        np.testing.assert_array_equal(J, np.concatenate([terms.jacobians[s] for s in frames[:2]]))
        J, drift = terms.rows_of(frames[::-1])  # another order: stacked anew
        np.testing.assert_array_equal(drift, np.concatenate([terms.drifts[s] for s in frames[::-1]]))
        assert terms.rows_of(())[0].shape == (0, robot.model.nv)


def test_the_terms_take_a_state_of_any_stride():
    """q and v as views with a stride (a caller's columns of its own log): the same terms, not a TypeError."""
    from mcwcm.controllers.control.dynamics_terms import all_finite

    robot = _humanoid()
    rng = np.random.default_rng(7)
    q = pin.randomConfiguration(robot.model)
    v = rng.normal(size=robot.model.nv)
    qs, vs = np.repeat(q, 2)[::2], np.repeat(v, 2)[::2]
    assert not vs.flags.c_contiguous and all_finite(qs, vs)
    vs_bad = vs.copy()[::1]
    vs_bad[3] = np.nan
    assert not all_finite(qs, np.repeat(vs_bad, 2)[::2])
    frames = ("lleg6_body", "rarm6_body")
    terms = dynamics_terms(robot, q, v, frames)
    strided = dynamics_terms(robot, qs, vs, frames)
    np.testing.assert_array_equal(strided.momentum, terms.momentum)
    np.testing.assert_array_equal(strided.base_rotation, terms.base_rotation)
    np.testing.assert_array_equal(strided.centroidal_map, terms.centroidal_map)
