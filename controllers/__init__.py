"""Controllers: CoM planning, whole-body QPs, and the closed-loop simulation.

The CoM planner through contact phases (CasADi), the whole-body QP with the WCM (proxsuite), its
force-variable baseline, and the closed-loop simulation (Pinocchio).

Installed as `mcwcm.controllers`. CasADi, proxsuite and Pinocchio are imported when a plan is
solved or a controller is built, not before.
"""

from .closed_loop import ClosedLoopRun, least_torque_ratio, prepare, run_closed_loop, torque_answer
from .com_planner import CoMPlanner, Plan, PlannerOptions
from .controller import Command, WholeBodyController
from .force_distribution import ForceDistribution, ForceDistributor, distribute
from .force_qp import ForceQP
from .motion_reference import MotionReference, Reference
from .simulation import SimulationLog, simulate
from .tasks import TaskSettings
from .verification import PlanCheck, verify_plan
from .whole_body_qp import QPStep, WholeBodyQP

__all__ = [
    "ClosedLoopRun",
    "CoMPlanner",
    "Command",
    "ForceDistribution",
    "ForceDistributor",
    "ForceQP",
    "MotionReference",
    "Plan",
    "PlanCheck",
    "PlannerOptions",
    "QPStep",
    "Reference",
    "SimulationLog",
    "TaskSettings",
    "WholeBodyController",
    "WholeBodyQP",
    "distribute",
    "least_torque_ratio",
    "prepare",
    "run_closed_loop",
    "simulate",
    "torque_answer",
    "verify_plan",
]
