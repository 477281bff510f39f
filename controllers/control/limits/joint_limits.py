"""The joint limits, read from the URDF once, as bounds on q̈ for one tick."""

from __future__ import annotations

import numpy as np

#: Joint accelerations are not in the URDF; this bound (rad s⁻²) is well above what the plans ask
#: of any joint and keeps a bad tick from commanding a jump.
ACCELERATION_LIMIT = 60.0
#: A joint brakes to its position limit within this horizon, seconds.
POSITION_LIMIT_HORIZON = 0.05
#: ... and to its velocity limit within this one.
VELOCITY_LIMIT_HORIZON = 0.01


class JointLimits:
    """The robot's joint limits, read from the model once: position (rad), velocity (rad/s).

    Args:
        robot: The robot (its first 7 q and 6 v coordinates are the free-flyer).
    """

    def __init__(self, robot) -> None:
        m = robot.model
        self.lower, self.upper = np.array(m.lowerPositionLimit[7:]), np.array(m.upperPositionLimit[7:])
        self.velocity = np.array(m.velocityLimit[6:])
        self.acceleration = np.full(self.velocity.shape, ACCELERATION_LIMIT)

    def acceleration_bounds(self, q: np.ndarray, v: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper bounds on the joints' q̈, Shape (nv - 6,) each, rad s⁻².

        The tightest of: reaching the position limit at rest within POSITION_LIMIT_HORIZON, the
        velocity limit within max(dt, VELOCITY_LIMIT_HORIZON), and ±ACCELERATION_LIMIT. Where a
        joint is already beyond what its bounds allow (lower > upper), the lower bound is lowered
        to the upper: braking wins, and the QP stays feasible.
        """
        T, Tv = POSITION_LIMIT_HORIZON, max(dt, VELOCITY_LIMIT_HORIZON)
        qj, vj = q[7:], v[6:]
        upper = np.minimum(np.minimum(2 * (self.upper - qj - vj * T) / T**2, (self.velocity - vj) / Tv), self.acceleration)
        lower = np.maximum(np.maximum(2 * (self.lower - qj - vj * T) / T**2, (-self.velocity - vj) / Tv), -self.acceleration)
        return np.minimum(lower, upper), upper


def within_reach(lower: np.ndarray, upper: np.ndarray, reach: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The box on q̈ with every bound beyond ±`reach` met at it, Shapes (n,) each (reach INFINITY: none).

    A joint too fast for its limits (a push drove it, a contact dragged it) is asked by
    `acceleration_bounds` to brake harder than ACCELERATION_LIMIT, and braking wins: its box is
    one value, hundreds of rad s⁻² at the wrists after a push. With welded hands and feet that
    often leaves no q̈ that keeps the contacts. Within reach, it brakes as hard as its bound
    allows instead, and the box stays consistent (lower <= upper). The hard box keeps the
    demand: a finger that MuJoCo's contacts drag needs the harder braking (the wall top's last
    phase diverged without it), so this box is only the elastic problem's (`ElasticQP`).
    """
    return np.clip(lower, -reach, reach), np.clip(upper, -reach, reach)
