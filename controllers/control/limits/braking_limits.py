"""Joint bounds that also keep a joint's speed towards its limit one it can stop from (the rehearsal's)."""

from __future__ import annotations

import numpy as np

from mcwcm.robots.configuration import joint_positions, joint_rows

from .joint_limits import JointLimits


class BrakingLimits(JointLimits):
    """`JointLimits` at `acceleration_limit`, with a joint's speed towards a limit at most √(a_max gap).

    `JointLimits` brakes to a limit within a fixed horizon, which asks more than `a_max` of a
    fast joint close to its limit; clipped to `a_max`, the joint then overshoots (11 mrad seen at
    an elbow). Keeping its speed on the curve it can stop on at half of `a_max` leaves the other
    half for the discrete steps. Where the bounds still cross, braking wins.
    """

    def __init__(self, robot, acceleration_limit: float) -> None:
        super().__init__(robot)
        self.acceleration = np.full(self.velocity.shape, acceleration_limit)
        self.a_max = acceleration_limit

    def acceleration_bounds(self, q: np.ndarray, v: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
        """As `JointLimits.acceleration_bounds`, tightened (see the class docstring)."""
        lower, upper = super().acceleration_bounds(q, v, dt)
        qj, vj = joint_positions(q), joint_rows(v)
        upper = np.minimum(upper, (np.sqrt(self.a_max * np.maximum(self.upper - qj, 0.0)) - vj) / dt)
        lower = np.maximum(lower, (-np.sqrt(self.a_max * np.maximum(qj - self.lower, 0.0)) - vj) / dt)
        return np.minimum(lower, upper), upper
