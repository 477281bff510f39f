"""The joint limits, read from the URDF once, as bounds on q̈ for one tick."""

from __future__ import annotations

import numpy as np

from mcwcm.robots.configuration import joint_position_limits, joint_positions, joint_rows, joint_velocity_limits
from mcwcm.robots.description import ACCELERATION_LIMIT  # the default of a robot's acceleration_limit

from ...compiled import FLOAT, OUT_VECTOR, VECTOR, kernel

__all__ = ["ACCELERATION_LIMIT", "POSITION_LIMIT_HORIZON", "VELOCITY_LIMIT_HORIZON", "JointLimits"]
#: A joint brakes to its position limit within this horizon, seconds.
POSITION_LIMIT_HORIZON = 0.05
#: ... and to its velocity limit within this one.
VELOCITY_LIMIT_HORIZON = 0.01


class JointLimits:
    """The robot's joint limits, read once: position (rad), velocity (rad/s), acceleration (rad s⁻²).

    The acceleration bound is the robot's `acceleration_limit` (from its description: URDFs give none).

    Args:
        robot: The robot (its first 7 q and 6 v coordinates are the free-flyer).
    """

    def __init__(self, robot) -> None:
        m = robot.model
        lower, upper = joint_position_limits(m)
        self.lower, self.upper = np.array(lower), np.array(upper)
        self.velocity = np.array(joint_velocity_limits(m))
        self.acceleration = np.full(self.velocity.shape, robot.acceleration_limit)

    def acceleration_bounds(self, q: np.ndarray, v: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper bounds on the joints' q̈, Shape (nv - 6,) each, rad s⁻².

        The tightest of: reaching the position limit at rest within POSITION_LIMIT_HORIZON, the
        velocity limit within max(dt, VELOCITY_LIMIT_HORIZON), and ± the acceleration limit. Where a
        joint is already beyond what its bounds allow (lower > upper), the lower bound is lowered
        to the upper: braking wins, and the QP stays feasible.
        """
        qj, vj = joint_positions(q), joint_rows(v)
        lower, upper = np.empty(qj.shape), np.empty(qj.shape)
        _bounds(qj, vj, self.lower, self.upper, self.velocity, self.acceleration, POSITION_LIMIT_HORIZON,
                max(dt, VELOCITY_LIMIT_HORIZON), lower, upper)
        return lower, upper


@kernel(VECTOR, VECTOR, VECTOR, VECTOR, VECTOR, VECTOR, FLOAT, FLOAT, OUT_VECTOR, OUT_VECTOR)
def _bounds(q, v, q_min, q_max, v_max, a_max, T, Tv, lower, upper) -> None:
    """`JointLimits.acceleration_bounds`' arithmetic, joint by joint, into `lower` and `upper`."""
    for i in range(q.shape[0]):
        at_rest = v[i] * T + q[i]  # where the joint is after T at its speed
        hi = min((q_max[i] - at_rest) * (2 / T**2), (v_max[i] - v[i]) / Tv, a_max[i])
        lo = max((q_min[i] - at_rest) * (2 / T**2), (v_max[i] + v[i]) / -Tv, -a_max[i])
        lower[i], upper[i] = min(lo, hi), hi
