"""The whole-body QP with the WCM as its contact constraint: q̈ only, no force variables.

    minimise   Σ_tasks w |A q̈ - b|² + ε |q̈|²
    subject to J_s q̈ + J̇_s v = 0                       every surface s in contact (6 rows each)
               A q̈ = b                                 every strict task
               W_c (A_g q̈ + Ȧ_g v - [m g; 0]) >= 0     the phase's WCM shifted to the CoM c
               q̈_min <= q̈_j <= q̈_max                    joints (`tasks.JointLimits`)

A_g q̈ + Ȧ_g v = ḣ is the centroidal momentum rate (the paper's section 5; docs/equations.md), so the last block says the
contact wrench the motion needs, [m c̈ - m g; L̇] about the CoM, lies in the contacts' cone. The
WCM is computed once per phase and shifted every tick (eq. 14); a phase whose contacts allow any
CoM acceleration has no rows at all.

Each phase gets its own `DenseQP` (its row counts differ), made at its first tick and reused.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mcwcm.wcm import GRAVITY, moment_transfer

from .qp_solver import INFINITY, DenseQP, QPSolution
from .tasks import JointLimits, TaskSettings, task_rows


@dataclass(frozen=True, eq=False)
class QPStep:
    """One tick's QP answer.

    Attributes:
        qdd: Shape (nv,): the joint accelerations chosen (the fallback's when not solved).
        wrench: Shape (6,): the contact wrench they need, [F; M] about the CoM, world frame.
        forces: Shape (n, 3) or None: contact forces, when the QP has them as variables.
        solution: proxsuite's `QPSolution` (status, iterations, multipliers, KKT residuals), of
            the whole problem as the module docstring states it.
        torques: Shape (nv - 6,) or None: joint torques, when the QP computes them.
    """

    qdd: np.ndarray
    wrench: np.ndarray
    forces: np.ndarray | None
    solution: QPSolution
    torques: np.ndarray | None = None

    @property
    def solved(self) -> bool:
        """Whether proxsuite solved it (False: `qdd` is the fallback)."""
        return self.solution.solved

    @property
    def status(self) -> str:
        """Proxsuite's status name."""
        return self.solution.status


def cost_and_constraints(robot, limits: JointLimits, terms, ref, contacts, settings: TaskSettings, dt: float):
    """The parts both controllers share, for q̈ alone.

    Returns:
        H Shape (nv, nv), g (nv,), A_eq (e, nv), b_eq (e,) (contacts first, then strict tasks),
        lower and upper bounds on q̈ (nv,) (the base unbounded).
    """
    nv = terms.v.shape[0]
    H = np.zeros((nv, nv))
    diagonal = H.reshape(-1)[:: nv + 1]  # a view of H's diagonal
    diagonal += settings.regularization
    g = np.zeros(nv)
    eq_A = [terms.jacobians[s] for s in contacts]
    eq_b = [-terms.drifts[s] for s in contacts]
    dense_A, dense_b = [], []  # tasks on all of q̈, scaled by √weight: one product for all
    for task in task_rows(terms, ref, robot.mass, settings):
        if task.name in settings.strict:
            eq_A.append(task.matrix(nv))
            eq_b.append(task.b)
            continue
        w, c = settings.weight(task.name), task.cols
        if task.A is None:  # the identity on its columns
            diagonal[c] += w
            g[c] -= w * task.b
        elif c.start == 0 and c.stop == nv:
            dense_A.append(np.sqrt(w) * task.A)
            dense_b.append(np.sqrt(w) * task.b)
        else:
            H[c, c] += w * (task.A.T @ task.A)
            g[c] -= w * (task.A.T @ task.b)
    if dense_A:
        D, d = np.vstack(dense_A), np.concatenate(dense_b)
        H += D.T @ D
        g -= D.T @ d
    lo, hi = limits.acceleration_bounds(terms.q, terms.v, dt)
    lower = np.concatenate([np.full(6, -INFINITY), lo])
    upper = np.concatenate([np.full(6, INFINITY), hi])
    A_eq = np.vstack(eq_A) if eq_A else np.zeros((0, nv))
    b_eq = np.concatenate(eq_b) if eq_b else np.zeros(0)
    return H, g, A_eq, b_eq, lower, upper


def contact_wrench(terms, qdd: np.ndarray, mass: float) -> np.ndarray:
    """[m c̈ - m g; L̇] about the CoM for q̈: ḣ = A_g q̈ + Ȧ_g v less gravity's share."""
    w = terms.centroidal_map @ qdd + terms.centroidal_drift
    w[:3] -= mass * np.asarray(GRAVITY)
    return w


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
        self.dt, self.active_rows = dt, active_rows
        self.full_solves = 0
        self.limits = JointLimits(robot)
        self._qps: dict = {}
        self._last_wrench: dict = {}
        self._gravity = np.concatenate([robot.mass * np.asarray(GRAVITY), np.zeros(3)])

    def solve(self, terms, ref) -> QPStep:
        """This tick's q̈ for the measured `terms` and the `Reference`."""
        m = self.robot.mass
        H, g, A, b, lo, hi = cost_and_constraints(self.robot, self.limits, terms, ref, ref.contacts, self.settings, self.dt)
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
        sol = self._solve(ref.phase, rows.size, H, g, A, b, sub @ TA, ROW_MARGIN - sub @ Td, lo, hi)
        if sol.solved and rows.size < k and np.min(W @ (TA @ sol.x + Td)) < -ROW_TOL:
            self.full_solves += 1
            rows = np.arange(k)
            sol = self._solve(ref.phase, k, H, g, A, b, W @ TA, ROW_MARGIN - W @ Td, lo, hi)
        if sol.solved:
            z = np.zeros(k)
            z[rows] = sol.z
            full = QPSolution(sol.x, sol.y, z, sol.z_box, True, sol.status, sol.iterations,
                              lambda: (H, g, A, b, W @ TA, ROW_MARGIN - W @ Td, np.full(k, INFINITY), lo, hi))
            wrench = contact_wrench(terms, sol.x, m)
            self._last_wrench[ref.phase] = wrench
            return QPStep(sol.x, wrench, None, full)
        qdd = fallback_acceleration(terms, ref.contacts)
        return QPStep(qdd, contact_wrench(terms, qdd, m), None, sol)

    def _solve(self, phase: int, n_in: int, H, g, A, b, C, l_in, lo, hi) -> QPSolution:
        key = (phase, A.shape[0], n_in)
        qp = self._qps.get(key)
        if qp is None:
            qp = self._qps[key] = DenseQP(H.shape[0], A.shape[0], n_in, box=True)
        return qp.solve(H, g, A, b, C, l_in, qp.no_upper, lo, hi)


#: The fallback brakes every joint with this damping, s⁻¹.
FALLBACK_DAMPING = 20.0


def fallback_acceleration(terms, contacts) -> np.ndarray:
    """What a tick commands when its QP fails: brake, q̈ = -K v as far as the contacts allow.

    The least-squares q̈ nearest -FALLBACK_DAMPING v with J_s q̈ + J̇_s v = 0 for the contacts
    (an equality-constrained least squares, solved by its KKT system): the robot keeps its
    contacts and comes to rest. It ignores the WCM: the caller sees `solved = False` and decides.
    """
    target = -FALLBACK_DAMPING * terms.v
    if not contacts:
        return target
    J = np.vstack([terms.jacobians[s] for s in contacts])
    r = -np.concatenate([terms.drifts[s] for s in contacts]) - J @ target
    if not (np.all(np.isfinite(J)) and np.all(np.isfinite(r))):  # a state gone bad: brake only
        return np.nan_to_num(target)
    # the nearest point of the affine set {J q̈ = -drift}: target + J⁺ r (J may be rank-deficient)
    return target + np.linalg.lstsq(J, r, rcond=None)[0]
