"""Peer controllers run beside the project's for comparison: TSID, in its own environment.

May import `mcwcm`, the solvers, `mcwcm.robots` and the planning and control layers.
"""

from .tsid_controller import TSIDController
from .tsid_environment import make_environment, tsid_python

__all__ = ["TSIDController", "make_environment", "tsid_python"]
