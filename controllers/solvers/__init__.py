"""The QP solvers the planner, the controller and the IK share: proxsuite's dense QP, quadprog's exact active set.

The bottom layer above the core, so that robots, planning and control can all use it. May import
`mcwcm` only. A QP is a `Problem` and its answer a `Solution` (`problem`); `active_set` is the one
module that calls quadprog, `qp_solver.DenseQP` the one that calls proxsuite.
"""

from .active_set import QuadprogForm, active_set_solve
from .problem import INFINITY, Problem, QPSolution, Solution, kkt_residuals
from .qp_solver import EPS_ABS, MAX_ITER, DenseQP

__all__ = ["EPS_ABS", "INFINITY", "MAX_ITER", "DenseQP", "Problem", "QPSolution", "QuadprogForm", "Solution",
           "active_set_solve", "kkt_residuals"]
