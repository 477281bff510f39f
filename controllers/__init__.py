"""Controllers by concern: CoM planning, whole-body control, closed-loop simulation, and the experiments pipeline.

Subpackages, each importing only those before it (docs/architecture.md): `planning` (the CoM
planner through contact phases, CasADi), `control` (the whole-body QP with the WCM, proxsuite, its
force-variable baseline, forces and torques), `simulation` (the closed loop in Pinocchio) and
`pipeline` (scenarios as planning problems, closed-loop runs, the demo, plots).

Installed as `mcwcm.controllers`. CasADi, proxsuite and Pinocchio are imported when a plan is
solved or a controller is built, not before.
"""

from .control import (
    Command,
    ForceDistribution,
    ForceDistributor,
    ForceQP,
    MotionReference,
    QPStep,
    Reference,
    TaskSettings,
    WholeBodyController,
    WholeBodyQP,
    distribute,
)
from .pipeline.closed_loop import ClosedLoopRun, least_torque_ratio, prepare, run_closed_loop, torque_answer
from .planning import CoMPlanner, ContactModel, ForceVariables, Plan, PlanCheck, PlannerOptions, RowMode, WCMRows, verify_plan
from .simulation import SimulationLog, simulate

__all__ = [
    "ClosedLoopRun",
    "CoMPlanner",
    "Command",
    "ContactModel",
    "ForceDistribution",
    "ForceDistributor",
    "ForceQP",
    "ForceVariables",
    "MotionReference",
    "Plan",
    "PlanCheck",
    "PlannerOptions",
    "QPStep",
    "Reference",
    "RowMode",
    "SimulationLog",
    "TaskSettings",
    "WCMRows",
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
