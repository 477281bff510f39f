"""The joint box on q̈ (`JointLimits`): braking to the position and velocity limits, within the
acceleration bound, and braking winning where the bounds cross (the box never crosses).

The robot is synthetic (three joints with known limits), so every expected bound is the formula
of the docstring computed by hand."""

from types import SimpleNamespace

import numpy as np
import pytest

from mcwcm.controllers.control.limits import JointLimits
from mcwcm.controllers.control.limits.joint_limits import (
    ACCELERATION_LIMIT,
    POSITION_LIMIT_HORIZON,
    VELOCITY_LIMIT_HORIZON,
)

A = ACCELERATION_LIMIT
T = POSITION_LIMIT_HORIZON
TV = VELOCITY_LIMIT_HORIZON
DT = 1e-3
LOWER, UPPER, SPEED = np.array([-1.0, -0.5, -2.0]), np.array([1.0, 0.5, 0.1]), np.array([2.0, 5.0, 1.0])


@pytest.fixture(scope="module")
def limits():
    model = SimpleNamespace(lowerPositionLimit=np.concatenate([np.full(7, -1e10), LOWER]),
                            upperPositionLimit=np.concatenate([np.full(7, 1e10), UPPER]),
                            velocityLimit=np.concatenate([np.full(6, 1e10), SPEED]))
    return JointLimits(SimpleNamespace(model=model, acceleration_limit=ACCELERATION_LIMIT))


def _state(qj, vj):
    return np.concatenate([np.zeros(3), [0, 0, 0, 1.0], qj]), np.concatenate([np.zeros(6), vj])


def test_at_rest_in_the_middle_the_box_is_the_acceleration_bound(limits):
    lower, upper = limits.acceleration_bounds(*_state(np.zeros(3), np.zeros(3)), DT)
    assert np.array_equal(lower, np.full(3, -A)) and np.array_equal(upper, np.full(3, A))


def test_near_a_position_limit_the_joint_brakes_to_it_within_the_horizon(limits):
    qj, vj = np.array([0.9, 0.0, 0.0]), np.array([1.0, 0.0, 0.0])
    _, upper = limits.acceleration_bounds(*_state(qj, vj), DT)
    assert upper[0] == pytest.approx(2 * (UPPER[0] - qj[0] - vj[0] * T) / T**2)  # 40 rad/s², inside ±A
    assert -A < upper[0] < A


def test_just_over_its_velocity_limit_a_joint_sheds_the_excess_within_the_horizon(limits):
    vj = np.array([SPEED[0] + 0.2, 0.0, 0.0])  # 0.2 rad/s over: -20 rad/s² within 10 ms
    _, upper = limits.acceleration_bounds(*_state(np.zeros(3), vj), DT)
    assert upper[0] == pytest.approx(-0.2 / max(DT, TV))


TOO_FAST = [
    (np.array([0.0, 0.0, 0.0]), np.array([SPEED[0] + 3.0, 0.0, 0.0]), 0),  # 3 rad/s over its speed: -300 asked
    (np.array([0.0, 0.45, 0.0]), np.array([0.0, 4.0, 0.0]), 1),  # 4 rad/s, 50 mrad from its limit: -3000 asked
    (np.array([0.0, 0.0, 0.2]), np.array([0.0, 0.0, 0.5]), 2),  # past its upper limit and moving on
]


@pytest.mark.parametrize(("qj", "vj", "joint"), TOO_FAST)
def test_a_joint_too_fast_for_its_limits_is_asked_its_braking_demand(limits, qj, vj, joint):
    """Braking wins, at the demand itself: a finger that MuJoCo's scene drags needs it (see the module
    docstring of `elastic_bounds` for what was tried instead)."""
    lower, upper = limits.acceleration_bounds(*_state(qj, vj), DT)
    assert upper[joint] < -A and lower[joint] == upper[joint]


def test_the_box_never_crosses_and_asks_more_than_the_bound_only_to_brake(limits):
    rng = np.random.default_rng(3)
    for _ in range(2000):  # anywhere in and past the range, at up to 10x the speed limits
        qj = rng.uniform(2 * LOWER - 0.5, 2 * UPPER + 0.5)
        vj = rng.uniform(-10 * SPEED, 10 * SPEED)
        lower, upper = limits.acceleration_bounds(*_state(qj, vj), DT)
        assert np.all(lower <= upper) and np.all(upper <= A) and np.all(lower >= np.minimum(-A, upper))
        # whoever is past its upper limit and moving on brakes (never speeds up toward it)
        beyond = (qj > UPPER) & (vj > 0)
        assert np.all(upper[beyond] < 0)
