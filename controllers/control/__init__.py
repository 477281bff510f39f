"""Whole-body control: tasks, references along a plan, the WCM QP and its force baseline, forces and torques, one tick.

`WholeBodyQP` solves for q̈ alone with the WCM on the centroidal momentum rate (proxsuite);
`ForceQP` is the force-variable baseline; `ForceDistributor` and `torques` turn the chosen motion
into contact forces and joint torques; `WholeBodyController` runs one control tick. May import
`mcwcm`, the solvers, `mcwcm.robots` and `mcwcm.controllers.planning`.
"""

from .controller import Command, WholeBodyController
from .force_distribution import ForceDistribution, ForceDistributor, distribute
from .force_qp import ForceQP
from .motion_reference import MotionReference, Reference
from .qp_step import QPStep, WholeBodyQPSolver
from .tasks import TaskSettings
from .whole_body_qp import WholeBodyQP

__all__ = ["Command", "ForceDistribution", "ForceDistributor", "ForceQP", "MotionReference", "QPStep", "Reference",
           "TaskSettings", "WholeBodyController", "WholeBodyQP", "WholeBodyQPSolver", "distribute"]
