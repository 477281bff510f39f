"""The joint limits, read from the URDF once, as bounds on q̈ for one tick."""

from __future__ import annotations

import numpy as np

from mcwcm.robots.configuration import joint_position_limits, joint_positions, joint_rows, joint_velocity_limits
from mcwcm.robots.description import ACCELERATION_LIMIT  # the default of a robot's acceleration_limit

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
        T, Tv = POSITION_LIMIT_HORIZON, max(dt, VELOCITY_LIMIT_HORIZON)
        qj, vj = joint_positions(q), joint_rows(v)
        at_rest = vj * T
        at_rest += qj  # where the joint is after T at its speed
        upper = self.upper - at_rest
        upper *= 2 / T**2
        lower = self.lower - at_rest
        lower *= 2 / T**2
        np.minimum(upper, (self.velocity - vj) / Tv, out=upper)
        np.maximum(lower, (self.velocity + vj) / -Tv, out=lower)
        np.minimum(upper, self.acceleration, out=upper)
        np.maximum(lower, -self.acceleration, out=lower)
        return np.minimum(lower, upper, out=lower), upper
