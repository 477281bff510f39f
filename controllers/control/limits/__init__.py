"""Limits of the whole-body QP: the joints' position, velocity and acceleration limits as bounds on q̈, hard or elastic."""

from .braking_limits import BrakingLimits
from .elastic_bounds import ELASTIC_WEIGHT, ElasticQP, elastic_problem
from .joint_limits import ACCELERATION_LIMIT, POSITION_LIMIT_HORIZON, VELOCITY_LIMIT_HORIZON, JointLimits

__all__ = ["ACCELERATION_LIMIT", "ELASTIC_WEIGHT", "POSITION_LIMIT_HORIZON", "VELOCITY_LIMIT_HORIZON", "BrakingLimits",
           "ElasticQP", "JointLimits", "elastic_problem"]
