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

How a tick is solved (docs/solvers.md has the measurements):
1. The last answer's binding rows (`active_rows.ActiveRows`) are held as equalities and the KKT
   system solved once; when every other row holds and every binding multiplier has its sign, that
   is the optimum exactly (status `CERTIFIED`). Most ticks end here: the rows that bind change
   only at the edges of what the contacts and joints allow.
2. Otherwise proxsuite solves the tick with the contacts' equalities eliminated
   (`solvers.equality_elimination`: q̈ = q̈₀ + N z, nv - 6k variables, the WCM rows and joint
   bounds its only rows), and its answer is certified on its own binding rows (`POLISHED`), or
   kept as proxsuite's (its status) when that fails.
3. Dependent equalities, or no hard answer: the QP in q̈ with the equalities as rows, and the
   joint bounds elastic if they must be (`ElasticQP`), as before the reduction.
Each phase and row count gets its own `DenseQP`, made at its first tick and reused.
"""

from __future__ import annotations

import time

import numpy as np

from mcwcm.robots.configuration import joint_slice
from mcwcm.wcm import GRAVITY, moment_transfer

from ..compiled import MATRIX, VECTOR, cross, kernel
from ..solvers import INFINITY, DenseQP, Problem, Solution
from ..solvers.equality_elimination import Eliminations, EqualityElimination
from ..solvers.problem import DeferredSolution
from ..solvers.warm_up import warm_up
from .acceleration_problem import contact_wrench, cost_and_constraints, fallback_acceleration
from .active_rows import ActiveRows, ActiveRowsKKT, CertifiedOptimum
from .limits import JointLimits
from .limits.elastic_bounds import ELASTIC, ElasticQP
from .qp_step import QPStep
from .tasks import TaskSettings
from .tasks.task_cost import TaskCost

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
#: The status of a tick certified on the last tick's binding rows (`active_rows`): no solver ran.
CERTIFIED = "KKT_CERTIFIED"
#: The status of proxsuite's answer made exact on its own binding rows (the same certification).
POLISHED = "PROXQP_SOLVED_POLISHED"


_NO_EQUALITY = np.zeros(0)
_NO_EQUALITY.flags.writeable = False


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
        timing: The last tick's seconds on the cost (``cost``: tasks, bounds, equalities) and on the
            contacts' null space (``null_space``: 0 on a certified tick, which needs none).
    """

    def __init__(self, robot, wcms, settings: TaskSettings | None = None, dt: float = 1e-3,
                 active_rows: int | None = ACTIVE_ROWS) -> None:
        self.robot, self.wcms = robot, list(wcms)
        self.settings = settings or TaskSettings()
        self.tasks = self.settings.tasks(robot.mass)
        self._cost = TaskCost(self.tasks)  # the fixed-shape tasks in one kernel, the rest from their rows
        self.dt, self.active_rows = dt, active_rows
        self.full_solves = 0
        self.timing: dict = {}
        self.limits = JointLimits(robot)
        self._qp = ElasticQP()
        self._eliminations = Eliminations()
        self._reduced_qps: dict = {}  # per phase and shape of the reduced rows
        self._joints = joint_slice(robot.nv)
        self._last_values: dict = {}  # per phase, W's rows at the last answer's wrench
        self._binding: dict = {}  # per phase, the last answer's `ActiveRows` (None: unknown)
        self._active = ActiveRowsKKT(robot.nv)
        self._gravity = np.concatenate([robot.mass * np.asarray(GRAVITY), np.zeros(3)])
        warm_up()  # the solvers' first calls in this process, here rather than in the first tick

    def solve(self, terms, ref) -> QPStep:
        """This tick's q̈ for the measured `terms` and the `Reference`."""
        t0 = time.perf_counter()
        H, g, A, b, lo, hi = cost_and_constraints(self._cost, self.settings.regularization, self.limits, terms, ref.contacts,
                                                  ref, self.dt, self.settings.contact_gains)
        timing = self.timing = {"cost": time.perf_counter() - t0, "null_space": 0.0}
        wcm = self.wcms[ref.phase]
        W = wcm.W
        # eq. 14 without renormalising: W T(Δ) acts on wrenches about the CoM, Δ = c - W's point,
        # and W T(Δ) w = W (T(Δ) w), so only the 6-row products T A_g and T (Ȧ_g v - [m g; 0])
        # are formed, never the k rows of W T(Δ)
        TA, Td, drift = _about_com(terms.centroidal_map, terms.centroidal_drift, self._gravity, terms.com, wcm.point)
        phase = ref.phase
        problem = self._problem(H, g, A, b, W, TA, Td, lo, hi)
        guess = self._binding.get(phase)
        if guess is not None:  # the last answer's binding rows: certified, the optimum without a solver
            optimum = self._active.certify(guess, H, g, A, b, W, TA, Td, ROW_MARGIN, lo, hi)
            if optimum is not None:
                return self._certified(phase, optimum, terms.centroidal_map, drift, CERTIFIED, 0, problem)
        self._binding[phase] = None
        rows = self._rows(ref, W, terms.com - wcm.point)
        elimination = self._eliminations(A.shape)
        t1 = time.perf_counter()
        eliminated = elimination is not None and elimination.eliminate(A, b)
        timing["null_space"] = time.perf_counter() - t1
        if eliminated:
            found = self._reduced(phase, elimination, H, g, W, rows, TA, Td, lo, hi)
            if found is not None:
                x, sol, guesses, values, multipliers = found
                # proxsuite's answer meets its tolerance; on its binding rows the KKT system gives the optimum exactly
                for guess in guesses:
                    optimum = self._active.certify(guess, H, g, A, b, W, TA, Td, ROW_MARGIN, lo, hi)
                    if optimum is not None:
                        return self._certified(phase, optimum, terms.centroidal_map, drift, POLISHED, sol.iterations, problem)
                self._binding[phase], self._last_values[phase] = guesses[0], values
                return QPStep(x, terms.centroidal_map @ x + drift, None,
                              DeferredSolution(x, True, sol.status, sol.iterations, problem, multipliers))
        return self._full(phase, H, g, A, b, W, np.arange(W.shape[0]) if rows is None else rows, TA, Td, lo, hi, terms,
                          ref.contacts, problem)

    def _certified(self, phase: int, optimum: CertifiedOptimum, Ag, drift, status: str, iterations: int, problem) -> QPStep:
        """The step of a certified optimum; its binding rows are the next tick's guess."""
        self._binding[phase], self._last_values[phase] = optimum.rows, optimum.values
        x, k = optimum.x, optimum.values.shape[0]
        return QPStep(x, Ag @ x + drift, None, DeferredSolution(x, True, status, iterations, problem,
                                                                lambda: optimum.multipliers(k)))

    def _rows(self, ref, W, delta: np.ndarray) -> np.ndarray | None:
        """The WCM rows handed to proxsuite this tick (None: all): those nearest at the last answer."""
        if self.active_rows is None or W.shape[0] <= self.active_rows:
            return None
        values = self._last_values.get(ref.phase)  # W's rows at the last tick's wrench
        if values is None:  # at the planned one
            planned = np.concatenate([self.robot.mass * ref.com_acceleration, ref.angular_momentum_rate]) - self._gravity
            values = W @ (moment_transfer(*delta) @ planned)
        return np.argpartition(values, self.active_rows)[: self.active_rows]

    def _reduced(self, phase: int, elimination: EqualityElimination, H, g, W, rows, TA, Td, lo, hi):
        """Proxsuite on the tick in z (q̈ = q̈₀ + N z): the WCM rows and the joints' bounds its only rows.

        Returns (q̈, the reduced `Solution`, two guesses of its `ActiveRows`, every WCM row's value, a function
        giving the whole problem's multipliers), or None when the hard problem has no answer
        here (`_full` then solves it with the equalities and, when it must, elastic bounds).
        """
        N, M = elimination.N, elimination.basis  # M = [N q̈₀]: one product gives both images
        nz = N.shape[1]
        Hr, gr = elimination.reduced_cost(H, g)
        TM = TA @ M
        TM[:, nz] += Td  # [TA N, c₀]: the WCM's rows act on TA q̈ + Td = TA N z + c₀
        j = self._joints
        for attempt in ((None,) if rows is None else (rows, None)):
            sub = W if attempt is None else W[attempt]
            r = sub.shape[0]
            P = sub @ TM  # [sub TA N, sub c₀]
            qp, C, lower, upper = self._reduced_qp(phase, r, nz, lo.shape[0] - j.start)
            C[:r], C[r:] = P[:, :nz], M[j, :nz]
            np.subtract(ROW_MARGIN, P[:, nz], out=lower[:r])
            np.subtract(lo[j], M[j, nz], out=lower[r:])
            np.subtract(hi[j], M[j, nz], out=upper[r:])
            sol = qp.solve(Hr, gr, None, _NO_EQUALITY, C, lower, upper)
            if not sol.solved:
                return None
            z1 = np.append(sol.x, 1.0)  # [z; 1]
            values = W @ (TM @ z1)  # every WCM row at this answer's wrench
            if attempt is None or values.min() >= -ROW_TOL:
                break
            self.full_solves += 1
        x = M @ z1
        wcm_rows = np.arange(W.shape[0]) if attempt is None else attempt
        reduced_values = C @ sol.x
        lower_slack, upper_slack = reduced_values - lower, upper - reduced_values
        guesses = (ActiveRows.of_solver(wcm_rows, j, sol.z, lower_slack, upper_slack),
                   ActiveRows.near(wcm_rows, j, lower_slack, upper_slack))
        equality_multipliers = elimination.multipliers_map()

        def multipliers():
            # the WCM rows' from the reduced rows, the joints' box from theirs, the equalities'
            # from what is left of stationarity (it lies in range(Aᵀ))
            z_rows = np.zeros(W.shape[0])
            z_rows[wcm_rows] = sol.z[:r]
            z_box = np.zeros(x.shape[0])
            z_box[j] = sol.z[r:]
            residual = H @ x + g + TA.T @ (sub.T @ sol.z[:r]) + z_box  # H x + g + Cᵀ z + z_box
            return equality_multipliers(residual), z_rows, z_box

        return x, sol, guesses, values, multipliers

    def _reduced_qp(self, phase: int, r: int, nz: int, nj: int):
        """The `DenseQP` of a phase's reduced tick with r WCM rows, and its row buffers (C, lower, upper)."""
        key = (phase, r, nz)
        found = self._reduced_qps.get(key)
        if found is None:
            upper = np.full(r + nj, INFINITY)  # the WCM rows: lower bounds only
            found = self._reduced_qps[key] = (DenseQP(nz, 0, r + nj), np.empty((r + nj, nz)), np.empty(r + nj), upper)
        return found

    @staticmethod
    def _problem(H, g, A, b, W, TA, Td, lo, hi):
        """The tick's whole problem (module docstring), built when a caller reads it."""
        k = W.shape[0]
        return lambda: Problem(H, g, A, b, W @ TA, ROW_MARGIN - W @ Td, np.full(k, INFINITY), lo, hi)

    def _full(self, phase: int, H, g, A, b, W, rows, TA, Td, lo, hi, terms, contacts, problem) -> QPStep:
        """The tick with q̈ as the variables and the equalities as rows (dependent equalities, or no hard answer)."""
        m = self.robot.mass
        k = W.shape[0]
        sub = W[rows]
        sol, x, slack = self._solve(phase, H, g, A, b, sub @ TA, ROW_MARGIN - sub @ Td, lo, hi)
        values = W @ (TA @ x + Td) if sol.solved else None
        if sol.solved and rows.size < k and np.min(values) < -ROW_TOL:
            self.full_solves += 1
            rows = np.arange(k)
            sol, x, slack = self._solve(phase, H, g, A, b, W @ TA, ROW_MARGIN - W @ Td, lo, hi)
            values = W @ (TA @ x + Td)
        if not sol.solved:
            qdd = fallback_acceleration(terms, contacts)
            return QPStep(qdd, contact_wrench(terms, qdd, m), None, sol)
        self._last_values[phase] = values  # (the binding rows stay unknown: the next tick runs proxsuite)
        wrench = contact_wrench(terms, x, m)
        if sol.status == ELASTIC:  # the elastic problem's own answer (its rows and slack), as solved
            return QPStep(x, wrench, None, sol, softened=slack)
        z = np.zeros(k)
        z[rows] = sol.z
        return QPStep(x, wrench, None, Solution(sol.x, sol.y, z, sol.z_box, True, sol.status, sol.iterations, problem))

    def _solve(self, phase: int, H, g, A, b, C, l_in, lo, hi):
        """(solution, q̈, largest slack) with these rows: the joint bounds elastic if they must be (`ElasticQP`)."""
        return self._qp.solve(phase, H, g, A, b, C, l_in, np.full(C.shape[0], INFINITY), lo, hi)


@kernel(MATRIX, VECTOR, VECTOR, VECTOR, VECTOR)
def _about_com(Ag, drift_g, gravity, com, point):
    """(TA, Td, drift) for the WCM written about `point`, delta = com - point (Shapes (3,), metres).

    The contact wrench about the CoM is A_g q̈ + drift, drift = Ȧ_g v - [m g; 0]; the WCM's rows
    act on it as W T(Δ) (eq. 14), and T(Δ) = [[I, 0], [[Δ]x, I]] adds [Δ]x F to the moment: TA =
    T(Δ) A_g, Td = T(Δ) drift, formed row by row without the 6 x 6 product.
    """
    x, y, z = com[0] - point[0], com[1] - point[1], com[2] - point[2]
    TA = Ag.copy()
    for j in range(Ag.shape[1]):
        m0, m1, m2 = cross(x, y, z, Ag[0, j], Ag[1, j], Ag[2, j])
        TA[3, j] += m0
        TA[4, j] += m1
        TA[5, j] += m2
    drift = drift_g - gravity
    Td = drift.copy()
    m0, m1, m2 = cross(x, y, z, drift[0], drift[1], drift[2])
    Td[3] += m0
    Td[4] += m1
    Td[5] += m2
    return TA, Td, drift
