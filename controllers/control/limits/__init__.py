"""Limits of the whole-body QP: the joints' position, velocity and acceleration limits as bounds on q̈."""

from .joint_limits import ACCELERATION_LIMIT, POSITION_LIMIT_HORIZON, VELOCITY_LIMIT_HORIZON, JointLimits

__all__ = ["ACCELERATION_LIMIT", "POSITION_LIMIT_HORIZON", "VELOCITY_LIMIT_HORIZON", "JointLimits"]
