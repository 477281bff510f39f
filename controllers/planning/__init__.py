"""CoM planning through contact phases: the planner (CasADi + IPOPT), its plan, its regions and its LP check.

`CoMPlanner` plans with the WCM rows shifted to each knot's CoM (eq. 14) or, as the baseline, with
contact forces (the contact models `WCMRows` and `ForceVariables`, which the MPC and the
controller take too); `Plan` is what it returns and what control follows; `reachability` gives the CoM
regions IK has shown reachable; `verify_plan` checks every knot and points between knots against
the LP, independently of W. May import `mcwcm`, the solvers and `mcwcm.robots`; CasADi is imported when a plan
is solved.
"""

from .com_planner import CoMPlanner, PlannerOptions
from .contact_model import ContactModel, ForceVariables, RowMode, WCMRows
from .plan import Plan
from .verification import PlanCheck, verify_plan

__all__ = ["CoMPlanner", "ContactModel", "ForceVariables", "Plan", "PlanCheck", "PlannerOptions", "RowMode", "WCMRows",
           "verify_plan"]
