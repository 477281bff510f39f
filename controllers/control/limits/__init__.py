"""Limits of the whole-body QP: the joints' position, velocity and acceleration limits as bounds on q̈."""

from .braking_limits import BrakingLimits
from .joint_limits import ACCELERATION_LIMIT, POSITION_LIMIT_HORIZON, VELOCITY_LIMIT_HORIZON, JointLimits

__all__ = ["ACCELERATION_LIMIT", "POSITION_LIMIT_HORIZON", "VELOCITY_LIMIT_HORIZON", "BrakingLimits", "JointLimits"]
