"""Controllers: the CoM planner through contact phases (CasADi), and its verification.

Installed as `mcwcm.controllers`. CasADi is imported when a plan is solved, not before.
"""

from .com_planner import CoMPlanner, Plan, PlannerOptions
from .verification import PlanCheck, verify_plan

__all__ = ["CoMPlanner", "Plan", "PlanCheck", "PlannerOptions", "verify_plan"]
