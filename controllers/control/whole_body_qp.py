"""The whole-body QP with the WCM as its contact constraint: q̈ only, no force variables.

    minimise   Σ_tasks w |A q̈ - b|² + ε |q̈|²
    subject to J_s q̈ + J̇_s v = 0                       every surface s in contact (6 rows each)
               A q̈ = b                                 every strict task
               W_c (A_g q̈ + Ȧ_g v - [m g; 0]) >= 0     the phase's WCM shifted to the CoM c
               q̈_min <= q̈_j <= q̈_max                    joints (`limits.JointLimits`), elastic when a
                                                       tick cannot meet them (`limits.elastic_bounds`)

A_g q̈ + Ȧ_g v = ḣ is the centroidal momentum rate (the paper's section 5; docs/equations.md), so the last block says the
contact wrench the motion needs, [m c̈ - m g; L̇] about the CoM, lies in the contacts' cone. The
WCM is computed once per phase and shifted every tick (eq. 14); a phase whose contacts allow any
CoM acceleration has no rows at all.

Each phase and row count gets its own `DenseQP` (`ElasticQP`), made at its first tick and reused.
"""

from __future__ import annotations

import numpy as np

from mcwcm.wcm import GRAVITY, moment_transfer

from ..solvers import INFINITY, Problem, Solution
from .acceleration_problem import contact_wrench, cost_and_constraints, fallback_acceleration
from .limits import JointLimits
from .limits.elastic_bounds import ELASTIC, ElasticQP
from .qp_step import QPStep
from .tasks import TaskSettings

#: Rows of the shifted WCM handed to proxsuite in a tick: those with the smallest values at the
#: last tick's wrench. Solving with a subset of the rows is a relaxation, so an answer that meets
#: every other row too is the optimum of the whole problem; when one is missed, the tick solves
#: again with all rows. A QP's cost grows with its rows, and of hundreds only a few are near.
ACTIVE_ROWS = 40
#: A row value below this (newtons: rows are unit vectors) at the answer counts as missed.
ROW_TOL = 1e-4
#: Every row is asked to hold with this much to spare, newtons (the rows of W T(Δ), within a few
#: per cent of unit norm for the CoM's travel in a phase): proxsuite meets a row to its tolerance
#: (1e-6), and a wrench that far outside the cone would leave the force distribution only its
#: nearest answer. A millinewton is nothing to the contacts.
ROW_MARGIN = 1e-3


class WholeBodyQP:
    """The paper's controller QP (see the module docstring).

    Args:
        robot: The robot.
        wcms: Per phase, its `WCM` (about any point; shifted every tick).
        settings: Gains, weights, priorities.
        dt: Control period, seconds (for the velocity-limit bound).
        active_rows: Rows per tick before the exact check (`ACTIVE_ROWS`); None: always all.

    Attributes:
        full_solves: Ticks that needed every row (the subset missed one).
    """

    def __init__(self, robot, wcms, settings: TaskSettings | None = None, dt: float = 1e-3,
                 active_rows: int | None = ACTIVE_ROWS) -> None:
        self.robot, self.wcms = robot, list(wcms)
        self.settings = settings or TaskSettings()
        self.tasks = self.settings.tasks(robot.mass)
        self.dt, self.active_rows = dt, active_rows
        self.full_solves = 0
        self.limits = JointLimits(robot)
        self._qp = ElasticQP()
        self._last_wrench: dict = {}
        self._gravity = np.concatenate([robot.mass * np.asarray(GRAVITY), np.zeros(3)])

    def solve(self, terms, ref) -> QPStep:
        """This tick's q̈ for the measured `terms` and the `Reference`."""
        m = self.robot.mass
        H, g, A, b, lo, hi = cost_and_constraints(self.tasks, self.settings.regularization, self.limits, terms, ref.contacts,
                                                  ref, self.dt, self.settings.contact_gains)
        wcm = self.wcms[ref.phase]
        W = wcm.W
        # eq. 14 without renormalising: W T(Δ) acts on wrenches about the CoM, Δ = c - W's point,
        # and W T(Δ) w = W (T(Δ) w), so only the 6-row products T A_g and T (Ȧ_g v - [m g; 0])
        # are formed, never the k rows of W T(Δ)
        T = moment_transfer(*(terms.com - wcm.point))
        TA = T @ terms.centroidal_map
        Td = T @ (terms.centroidal_drift - self._gravity)  # W (TA q̈ + Td) >= ROW_MARGIN
        k = W.shape[0]
        rows = np.arange(k)
        if self.active_rows is not None and k > self.active_rows:
            last = self._last_wrench.get(ref.phase)
            if last is None:  # the planned wrench
                last = np.concatenate([m * ref.com_acceleration, ref.angular_momentum_rate]) - self._gravity
            rows = np.argpartition(W @ (T @ last), self.active_rows)[: self.active_rows]
        sub = W[rows]
        sol, x, slack = self._solve(ref.phase, H, g, A, b, sub @ TA, ROW_MARGIN - sub @ Td, lo, hi)
        if sol.solved and rows.size < k and np.min(W @ (TA @ x + Td)) < -ROW_TOL:
            self.full_solves += 1
            rows = np.arange(k)
            sol, x, slack = self._solve(ref.phase, H, g, A, b, W @ TA, ROW_MARGIN - W @ Td, lo, hi)
        if not sol.solved:
            qdd = fallback_acceleration(terms, ref.contacts)
            return QPStep(qdd, contact_wrench(terms, qdd, m), None, sol)
        wrench = contact_wrench(terms, x, m)
        self._last_wrench[ref.phase] = wrench
        if sol.status == ELASTIC:  # the elastic problem's own answer (its rows and slack), as solved
            return QPStep(x, wrench, None, sol, softened=slack)
        z = np.zeros(k)
        z[rows] = sol.z
        full = Solution(sol.x, sol.y, z, sol.z_box, True, sol.status, sol.iterations,
                        lambda: Problem(H, g, A, b, W @ TA, ROW_MARGIN - W @ Td, np.full(k, INFINITY), lo, hi))
        return QPStep(x, wrench, None, full)

    def _solve(self, phase: int, H, g, A, b, C, l_in, lo, hi):
        """(solution, q̈, largest slack) with these rows: the joint bounds elastic if they must be (`ElasticQP`)."""
        return self._qp.solve(phase, H, g, A, b, C, l_in, np.full(C.shape[0], INFINITY), lo, hi)
