"""The QP solvers the planner and the controller share: proxsuite's dense QP, quadprog's exact active set.

A layer of its own below planning and control, so that both can use it. May import `mcwcm` only.
"""

from .qp_solver import EPS_ABS, INFINITY, MAX_ITER, DenseQP, QPSolution, active_set_solve, kkt_residuals

__all__ = ["EPS_ABS", "INFINITY", "MAX_ITER", "DenseQP", "QPSolution", "active_set_solve", "kkt_residuals"]
