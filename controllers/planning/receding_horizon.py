"""Receding-horizon CoM planning (MPC): the next second re-planned from the measured CoM, as QPs.

Every re-plan starts at the measured CoM c₀ and velocity ċ₀ at time t and runs over the target's
knots in the window: t itself, then the target grid's knots (the offline plan's; past the plan's
end, knots at its last spacing) up to the first at or after t + `HorizonSettings.horizon`. Between knots the jerk is
constant (as in `com_trajectory`), so with the free start acceleration a₀ and the jerks
z = [a₀; j₀ … j_{N-1}] every knot's c, ċ, c̈ is affine in z, and the offline plan itself is one
such trajectory: undisturbed, the re-plan *is* the plan.

    minimise  Σ_k w_c|c_k - c*_k|² + w_v|ċ_k - ċ*_k|² + w_a|c̈_k - c̈*_k|² + w_j h_k|j_k - j*_k|²
              (the last knot's position and velocity weighted `terminal` times more)
    subject to the contacts at every knot of the window, for the phase that knot is in:

- `WCMRows`: the phase's WCM, computed once about r_p and shifted to the knot's CoM by eq. 14,
  W_F F + W_M ((c - r_p) × F + L̇) >= 0, F = m (c̈ - g). The moment is bilinear in c and c̈; each
  round linearises it about the last answer, (c - r) × F ≈ (c̄ - r) × F + (c - c̄) × F̄, and the
  rows are **lazy**: a knot imposes the rows of least value at the linearisation point, every row
  is checked exactly (bilinear) at the answer, the violated and nearly violated ones join, and the
  QP is solved again, until no row is violated. A phase whose contacts allow any wrench has no row.
- `ForceVariables` (the baseline): one α >= 0 per friction-pyramid generator and knot, with
  [Υ; Γ_r] α = [F; (c - r_p) × F + L̇] linearised the same way; rounds until the equalities hold
  at the bilinear answer.

The planner picks its rounds for the contact model once (`_rounds_for`), and compares no names.
Each round is one proxsuite dense QP (`DenseQP`) of fixed dimensions, warm-started from the last
re-plan's answer: a WCM window has 3 (N + 1) variables and a few rows per knot, the baseline 3 (N
+ 1) + N_knots × generators variables. The answer's `HorizonPlan` gives the whole-body QP its
CoM reference until the next re-plan.
"""

from __future__ import annotations

import enum
import functools
import time
from dataclasses import dataclass

import numpy as np

from mcwcm.exceptions import InvalidArgument
from mcwcm.linalg import skew
from mcwcm.validation import positive_number, whole_number
from mcwcm.wcm import GRAVITY

from ..solvers import INFINITY, DenseQP, Problem, active_set_solve
from .com_trajectory import evaluate
from .contact_constraints import wcm_rows_numeric
from .contact_model import WCM_ROWS, ContactModel, ForceVariables, WCMRows, check_contact_model, unknown_contact_model


class HorizonSolver(enum.Enum):
    """The QP solver a round uses (benchmarks/mpc.py times both on both contact models).

    Attributes:
        QUADPROG: An exact dual active set, dense, cold each round (`solvers.active_set_solve`).
        PROXSUITE: Dense ADMM, warm-started per shape (`solvers.DenseQP`).
    """

    QUADPROG = "quadprog"
    PROXSUITE = "proxsuite"

#: A row below this times the robot's weight at the answer (bilinear, exact) is violated. The QP
#: meets its rows to proxsuite's 1e-6 N; the linearisation's error is second order in the step,
#: micronewtons once the step is a millimetre: a millionth of the weight is below both's effect.
ROW_TOL = 1e-6
#: A row within this of its bound (units of the weight) at an answer with a violation joins too,
#: so that the next round does not have to find it (as the offline planner's `near_rows`).
NEAR_ROWS = 0.02
#: A Newton-Euler equality of the baseline off by more than this times the weight at the answer
#: (bilinear) needs another round.
EQUALITY_TOL = 1e-6


@dataclass(frozen=True)
class HorizonSettings:
    """How the MPC re-plans.

    Attributes:
        horizon: Seconds the window covers at least (it ends on a knot of the target's grid: at
            3 s phases of 20 knots, 7 or 8 knots 0.15 s apart).
        max_knots: The most knots after the start (a fine grid is not followed further).
        replan_every: Seconds between re-plans (the whole-body QP follows the last answer between).
        weights: (w_c m⁻², w_v (m/s)⁻², w_a (m/s²)⁻², w_j (m/s³)⁻² s⁻¹) of the deviations from the target.
        terminal: The last knot's position and velocity weights are this many times w_c, w_v.
        initial_rows: Rows per knot in a first round (least value at the linearisation point).
        max_rounds: Rounds (linearisation and lazy rows) before the answer is given as it is.
        solver: The rounds' QP solver (`HorizonSolver`).
    """

    horizon: float = 1.0
    max_knots: int = 40
    replan_every: float = 0.04
    weights: tuple = (100.0, 10.0, 0.1, 1e-2)
    terminal: float = 10.0
    initial_rows: int = 4
    max_rounds: int = 6
    solver: HorizonSolver = HorizonSolver.PROXSUITE

    def __post_init__(self) -> None:
        if not isinstance(self.solver, HorizonSolver):
            raise InvalidArgument(f"HorizonSettings.solver must be a HorizonSolver ({', '.join(m.name for m in HorizonSolver)}), "
                                  f"got {self.solver!r}")
        positive_number(self.horizon, "HorizonSettings.horizon", InvalidArgument)
        whole_number(self.max_knots, "HorizonSettings.max_knots", InvalidArgument, 2)
        positive_number(self.replan_every, "HorizonSettings.replan_every", InvalidArgument)
        if len(self.weights) != 4:
            raise InvalidArgument(f"HorizonSettings.weights must be (w_c, w_v, w_a, w_j), got {self.weights!r}")
        for name, w in zip(("w_c", "w_v", "w_a", "w_j"), self.weights, strict=True):
            positive_number(w, f"HorizonSettings.weights {name}", InvalidArgument)
        positive_number(self.terminal, "HorizonSettings.terminal", InvalidArgument)
        whole_number(self.initial_rows, "HorizonSettings.initial_rows", InvalidArgument, 1)
        whole_number(self.max_rounds, "HorizonSettings.max_rounds", InvalidArgument, 1)


@dataclass(frozen=True, eq=False)
class HorizonPlan:
    """One re-plan: the CoM over the window, piecewise constant jerk.

    Attributes:
        times: Shape (N + 1,), seconds (times[0]: when it was planned).
        com, com_velocity, com_acceleration: Shape (N + 1, 3), world frame.
        jerk: Shape (N, 3).
        solved: Every row holds at the answer (False: the last round's answer, with a violation
            of `violation` newtons, or the QP failed: `status`).
        status: ``"solved"``, ``"max_rounds"`` or the QP's status.
        rounds: QPs solved. rows: Rows imposed in the last round (WCM), or generators (forces).
        solve_s: Seconds this re-plan took.
        violation: The largest row violation (WCM) or equality residual (forces), newtons.
    """

    times: np.ndarray
    com: np.ndarray
    com_velocity: np.ndarray
    com_acceleration: np.ndarray
    jerk: np.ndarray
    solved: bool
    status: str
    rounds: int
    rows: int
    solve_s: float
    violation: float

    def sample(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(c, ċ, c̈) at t, Shape (3,) each (clipped to the window)."""
        return evaluate(self.times, self.com, self.com_velocity, self.com_acceleration, self.jerk, t)


def _propagation(h: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per axis, the knots' (c, ċ, c̈) as coefficients on z = [a₀, j₀ … j_{N-1}] (c₀ = ċ₀ = 0).

    Returns Pc, Pv, Pa, each Shape (N + 1, N + 1): row k gives knot k's value.
    """
    n = h.shape[0]
    Pc, Pv, Pa = (np.zeros((n + 1, n + 1)) for _ in range(3))
    Pa[0, 0] = 1.0
    for k in range(n):
        jk = np.zeros(n + 1)
        jk[k + 1] = 1.0
        Pc[k + 1] = Pc[k] + h[k] * Pv[k] + h[k] ** 2 / 2 * Pa[k] + h[k] ** 3 / 6 * jk
        Pv[k + 1] = Pv[k] + h[k] * Pa[k] + h[k] ** 2 / 2 * jk
        Pa[k + 1] = Pa[k] + h[k] * jk
    return Pc, Pv, Pa


class RecedingHorizonPlanner:
    """The MPC over a target CoM motion (see the module docstring).

    Args:
        target: Called with t, returns the target (c, ċ, c̈) at t (the tracked reference's CoM).
        knot_times: Shape (K + 1,): the target's knot grid (the offline plan's), seconds.
        phase_of: Called with t, returns the phase index running at t.
        switch_phases: Called with a knot time, returns the phases whose rows hold there (both
            phases at a switch knot).
        mass: Robot mass, kg.
        wcms: Per phase, its `WCM` (any point; rows are shifted).
        contact_sets: Per phase, its `ContactSet` (`ForceVariables`' generators).
        contact_model: `WCMRows` or `ForceVariables`.
        settings: `HorizonSettings`.
        angular_momentum_rate: Called with t, returns L̇ at t (the plan's; zero by default).

    Attributes:
        history: Every `HorizonPlan` made.
    """

    def __init__(self, target, knot_times, phase_of, switch_phases, mass: float, wcms, contact_sets=None,
                 contact_model: ContactModel = WCM_ROWS, settings: HorizonSettings | None = None,
                 angular_momentum_rate=None) -> None:
        self.target, self.phase_of, self.switch_phases = target, phase_of, switch_phases
        self.knot_times = np.asarray(knot_times, dtype=float)
        self.mass = positive_number(mass, "mass", InvalidArgument)
        self.weight = self.mass * float(np.linalg.norm(GRAVITY))
        self.wcms, self.contact_model = list(wcms), contact_model
        self.settings = settings or HorizonSettings()
        self.l_dot = angular_momentum_rate or (lambda t: np.zeros(3))
        self._gravity = np.asarray(GRAVITY, dtype=float)
        self._rounds = self._rounds_for(contact_model, contact_sets)
        self._qps: dict = {}
        self._last: HorizonPlan | None = None
        self.history: list[HorizonPlan] = []

    # -- the contact model's rounds ------------------------------------------------------------

    @functools.singledispatchmethod
    def _rounds_for(self, model, contact_sets):
        """The rounds of a re-plan for this contact model, with what they need made once.

        The rounds are called as (H, g, Mc, Ma, free_c, phases, l_dot, lin_c, lin_a) and return
        (z, solved, status, rounds, rows, violation).

        Raises:
            InvalidArgument: `model` is no contact model, or `ForceVariables` without `contact_sets`.
        """
        raise unknown_contact_model(model)

    @_rounds_for.register(WCMRows)
    def _wcm_rows_rounds(self, model: WCMRows, contact_sets):
        return self._solve_wcm

    @_rounds_for.register(ForceVariables)
    def _force_variables_rounds(self, model: ForceVariables, contact_sets):
        if contact_sets is None:
            raise InvalidArgument("the forces formulation needs the phases' contact_sets")
        self._generators = [cs.wrench_generators(w.point) for cs, w in zip(contact_sets, self.wcms, strict=True)]
        return self._solve_forces

    # -- the window ----------------------------------------------------------------------------

    def window(self, t: float) -> np.ndarray:
        """Shape (N + 1,): t and the grid's knots up to the first at or after t + horizon.

        Past the grid's end the knots go on at its last spacing; at least 2 and at most
        `max_knots` of them.
        """
        grid, s = self.knot_times, self.settings
        ahead = grid[grid > t + 1e-9]  # a knot within a nanosecond of t is t itself
        end = t + s.horizon
        if ahead.size == 0 or ahead[-1] < end:
            step = grid[-1] - grid[-2]
            last = ahead[-1] if ahead.size else max(t, grid[-1])
            extra = max(int(np.ceil((end - last) / step - 1e-9)), 0)
            ahead = np.concatenate([ahead, last + step * np.arange(1, extra + 1)])
        n = int(np.searchsorted(ahead, end - 1e-9)) + 1  # through the first knot at or after the end
        n = min(max(n, 2), s.max_knots, ahead.size)
        return np.concatenate([[t], ahead[:n]])

    def solve(self, t: float, com, com_velocity) -> HorizonPlan:
        """Re-plan from the measured CoM (Shape (3,), m) and its velocity (Shape (3,), m/s) at t."""
        started = time.perf_counter()
        times = self.window(float(t))
        h = np.diff(times)
        N = h.shape[0]
        Pc, Pv, Pa = _propagation(h)
        I3 = np.eye(3)
        Mc, Mv, Ma = (np.kron(P, I3) for P in (Pc, Pv, Pa))  # Shape (3(N+1), 3(N+1)): knot-major, axis-minor
        c0, v0 = np.asarray(com, dtype=float), np.asarray(com_velocity, dtype=float)
        free_c = np.concatenate([c0 + (times[k] - times[0]) * v0 for k in range(N + 1)])  # c with z = 0
        free_v = np.tile(v0, N + 1)
        targets = np.array([np.concatenate(self.target(s)) for s in times])  # Shape (N + 1, 9)
        tc, tv, ta = targets[:, :3].reshape(-1), targets[:, 3:6].reshape(-1), targets[:, 6:9].reshape(-1)
        tj = (targets[1:, 6:9] - targets[:-1, 6:9]) / h[:, None]
        H, g = self._cost(Mc, Mv, Ma, free_c - tc, free_v - tv, -ta, tj, h)
        phases = [self._phases_at(times, k) for k in range(N + 1)]
        l_dot = np.array([self.l_dot(s) for s in times])
        if self._last is not None and self._last.times[0] <= t <= self._last.times[-1]:
            guess = [self._last.sample(s) for s in times]
            lin_c, lin_a = np.array([g[0] for g in guess]), np.array([g[2] for g in guess])
        else:
            lin_c, lin_a = targets[:, :3], targets[:, 6:9]
        z, solved, status, rounds, rows, violation = self._rounds(H, g, Mc, Ma, free_c, phases, l_dot, lin_c, lin_a)
        C = (free_c + Mc @ z).reshape(N + 1, 3)
        V = (free_v + Mv @ z).reshape(N + 1, 3)
        A = (Ma @ z).reshape(N + 1, 3)
        plan = HorizonPlan(times, C, V, A, z[3:].reshape(N, 3), solved, status, rounds, rows, time.perf_counter() - started,
                           violation)
        self._last = plan
        self.history.append(plan)
        return plan

    def _phases_at(self, times: np.ndarray, k: int) -> tuple:
        """The phases whose contacts hold at window knot k (the start: the phase running then)."""
        return (self.phase_of(times[0]),) if k == 0 else tuple(self.switch_phases(times[k]))

    def _cost(self, Mc, Mv, Ma, ec, ev, ea, tj, h) -> tuple[np.ndarray, np.ndarray]:
        """H, g of the weighted deviations: ec, ev, ea are c, ċ, c̈ less their targets at z = 0."""
        w_c, w_v, w_a, w_j = self.settings.weights
        n = Mc.shape[0] // 3
        wc, wv = np.full(3 * n, w_c), np.full(3 * n, w_v)
        wc[-3:] *= self.settings.terminal
        wv[-3:] *= self.settings.terminal
        wa = np.full(3 * n, w_a)
        H = Mc.T @ (wc[:, None] * Mc) + Mv.T @ (wv[:, None] * Mv) + Ma.T @ (wa[:, None] * Ma)
        g = Mc.T @ (wc * ec) + Mv.T @ (wv * ev) + Ma.T @ (wa * ea)
        jerk_w = np.repeat(w_j * h, 3)  # the jerks are z[3:]
        H[3:, 3:] += np.diag(jerk_w)
        g[3:] -= jerk_w * tj.reshape(-1)
        return H, g

    def _knot_rows(self, p: int, c_bar: np.ndarray, F_bar: np.ndarray, l_dot: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Phase p's rows at a knot, linearised about (c̄, F̄): value ≈ G F + E c + e0 (G, E Shape (k, 3))."""
        W, r = self.wcms[p].W, self.wcms[p].point
        WF, WM = W[:, :3], W[:, 3:]
        G = WF + WM @ skew(c_bar - r)
        E = -WM @ skew(F_bar)
        e0 = WM @ (skew(F_bar) @ c_bar + l_dot)
        return G, E, e0

    def _solve_wcm(self, H, g, Mc, Ma, free_c, phases, l_dot, lin_c, lin_a):
        s, m, weight = self.settings, self.mass, self.weight
        n_knots = len(phases)
        working = [{p: set() for p in ps} for ps in phases]
        for k, ps in enumerate(phases):  # the least rows at the linearisation point
            for p in ps:
                if self.wcms[p].k:
                    values = self._true_rows(p, lin_c[k], lin_a[k], l_dot[k])
                    working[k][p].update(np.argsort(values)[: s.initial_rows].tolist())
        c_bar, a_bar = lin_c.copy(), lin_a.copy()
        z, status, violation, rounds = None, "no_rows", 0.0, 0
        for rounds in range(1, s.max_rounds + 1):
            C_rows, lows = [], []
            for k in range(n_knots):
                Sc, Sa = Mc[3 * k:3 * k + 3], Ma[3 * k:3 * k + 3]
                F_bar = m * (a_bar[k] - self._gravity)
                for p, chosen in working[k].items():
                    if not chosen:
                        continue
                    idx = sorted(chosen)
                    G, E, e0 = self._knot_rows(p, c_bar[k], F_bar, l_dot[k])
                    G, E, e0 = G[idx], E[idx], e0[idx]
                    # G (m (Sa z - g)) + E (free_c + Sc z) + e0 >= 0
                    C_rows.append(m * G @ Sa + E @ Sc)
                    lows.append(m * G @ self._gravity - E @ free_c[3 * k:3 * k + 3] - e0)
            if not C_rows:  # every phase in the window allows any wrench: an unconstrained least squares
                return np.linalg.solve(H, -g), True, "solved", rounds, 0, 0.0
            C, low = np.vstack(C_rows), np.concatenate(lows)
            sol = self._qp(H, g, C, low)
            if not sol.solved:
                return (z if z is not None else np.zeros(H.shape[0])), False, sol.status, rounds, C.shape[0], np.inf
            z = sol.x
            cs = (free_c + Mc @ z).reshape(n_knots, 3)
            acc = (Ma @ z).reshape(n_knots, 3)
            added, violation = 0, 0.0
            for k in range(n_knots):
                for p in working[k]:
                    if not self.wcms[p].k:
                        continue
                    values = self._true_rows(p, cs[k], acc[k], l_dot[k]) / weight
                    violation = max(violation, -float(values.min()) * weight)
                    if values.min() < -ROW_TOL:
                        new = set(np.flatnonzero(values < NEAR_ROWS).tolist()) - working[k][p]
                        working[k][p] |= new
                        added += len(new)
            if violation <= ROW_TOL * weight:
                return z, True, "solved", rounds, C.shape[0], max(violation, 0.0)
            c_bar, a_bar = cs, acc  # linearise about this answer, with the new rows
            status = "max_rounds"
        return z, False, status, rounds, C.shape[0], violation

    def _true_rows(self, p: int, c, a, l_dot) -> np.ndarray:
        """Phase p's rows at (c, c̈, L̇), exact (bilinear), newtons, Shape (k,)."""
        F = self.mass * (np.asarray(a) - self._gravity)
        return wcm_rows_numeric(self.wcms[p].W, self.wcms[p].point, np.asarray(c)[:, None], F[:, None], l_dot[:, None])[:, 0]

    def _solve_forces(self, H0, g0, Mc, Ma, free_c, phases, l_dot, lin_c, lin_a):
        m, weight = self.mass, self.weight
        n_knots = len(phases)
        nz = H0.shape[0]
        blocks = [self._generators[ps[-1]] for ps in phases]  # a switch knot: the arriving phase's contacts
        sizes = [b.shape[1] for b in blocks]
        n = nz + sum(sizes)
        # α in units of the weight, each with a small cost: keeps the QP strictly convex
        H = np.zeros((n, n))
        H[:nz, :nz] = H0
        H[nz:, nz:] = np.eye(n - nz) * 1e-6
        g = np.concatenate([g0, np.zeros(n - nz)])
        c_bar, a_bar = lin_c.copy(), lin_a.copy()
        z, violation, rounds = np.zeros(nz), np.inf, 0
        lo_box = np.concatenate([np.full(nz, -INFINITY), np.zeros(n - nz)])
        hi_box = np.full(n, INFINITY)
        for rounds in range(1, self.settings.max_rounds + 1):
            A = np.zeros((6 * n_knots, n))
            b = np.zeros(6 * n_knots)
            col = nz
            for k, (Y, size) in enumerate(zip(blocks, sizes, strict=True)):
                p = phases[k][-1]
                r = self.wcms[p].point
                Sc, Sa = Mc[3 * k:3 * k + 3], Ma[3 * k:3 * k + 3]
                F_bar = m * (a_bar[k] - self._gravity)
                # [F; (c̄ - r) × F + (c - c̄) × F̄ + L̇] = Y α (weight): F = m (Sa z - g), c = free + Sc z
                rows = slice(6 * k, 6 * k + 6)
                A[rows, col:col + size] = -weight * Y
                A[6 * k:6 * k + 3, :nz] = m * Sa
                A[6 * k + 3:6 * k + 6, :nz] = m * skew(c_bar[k] - r) @ Sa - skew(F_bar) @ Sc
                b[6 * k:6 * k + 3] = m * self._gravity
                b[6 * k + 3:6 * k + 6] = (m * skew(c_bar[k] - r) @ self._gravity + skew(F_bar) @ free_c[3 * k:3 * k + 3]
                                          - skew(F_bar) @ c_bar[k] - l_dot[k])
                col += size
            sol = self._qp(H, g, None, None, A, b, lo_box, hi_box)
            if not sol.solved:
                return z, False, sol.status, rounds, n - nz, np.inf
            x = sol.x
            z = x[:nz]
            cs = (free_c + Mc @ z).reshape(n_knots, 3)
            acc = (Ma @ z).reshape(n_knots, 3)
            violation, col = 0.0, nz
            for k, (Y, size) in enumerate(zip(blocks, sizes, strict=True)):
                p = phases[k][-1]
                F = m * (acc[k] - self._gravity)
                wrench = np.concatenate([F, np.cross(cs[k] - self.wcms[p].point, F) + l_dot[k]])
                violation = max(violation, float(np.abs(weight * Y @ x[col:col + size] - wrench).max()))
                col += size
            if violation <= EQUALITY_TOL * weight:
                return z, True, "solved", rounds, n - nz, violation
            c_bar, a_bar = cs, acc
        return z, False, "max_rounds", rounds, n - nz, violation

    def _qp(self, H, g, C, low, A=None, b=None, lo_box=None, hi_box=None):
        """One round's QP on a `DenseQP` kept per shape (warm-started from its last answer)."""
        n = H.shape[0]
        n_eq = 0 if A is None else A.shape[0]
        n_in = 0 if C is None else C.shape[0]
        box = lo_box is not None
        if self.settings.solver is HorizonSolver.QUADPROG:
            exact = active_set_solve(Problem(H, g, A, b, C, low, l_box=lo_box, u_box=hi_box))
            return _Answer(exact.x if exact.solved else None)
        key = (n, n_eq, n_in, box)
        qp = self._qps.get(key)
        if qp is None:
            qp = self._qps[key] = DenseQP(n, n_eq, n_in, box=box)
        upper = qp.no_upper if n_in else np.zeros(0)
        return qp.solve(H, g, A, np.zeros(0) if b is None else b, C, np.zeros(0) if low is None else low, upper,
                        lo_box, hi_box)


@dataclass(frozen=True)
class _Answer:
    """quadprog's answer in the shape the rounds read (`x`, `solved`, `status`)."""

    x: np.ndarray | None

    @property
    def solved(self) -> bool:
        return self.x is not None

    @property
    def status(self) -> str:
        return "solved" if self.x is not None else "QUADPROG_INFEASIBLE"


def plan_target(plan):
    """The target of an MPC that re-plans `plan` itself: t -> (c, ċ, c̈)."""
    return lambda t: plan.sample(t)[:3]


def plan_phases(plan):
    """(phase_of, switch_phases) for an MPC over `plan`'s grid: a switch knot holds both phases' rows."""
    ends = plan.phase_ends

    def switch_phases(t: float) -> tuple:
        k = plan.phase_at(t)
        for p, end in enumerate(ends[:-1]):
            if abs(t - end) < 1e-9:
                return (p, p + 1)
        return (k,)

    return plan.phase_at, switch_phases


def mpc_for(plan, mass: float, wcms, contact_sets=None, contact_model: ContactModel = WCM_ROWS,
            settings: HorizonSettings | None = None, target=None) -> RecedingHorizonPlanner:
    """The MPC re-planning `plan` (its knots, phases and L̇), tracking `target` (default: the plan)."""
    phase_of, switch = plan_phases(plan)
    return RecedingHorizonPlanner(target or plan_target(plan), plan.times, phase_of, switch, mass, wcms, contact_sets,
                                  contact_model, settings, angular_momentum_rate=lambda t: plan.sample(t)[3])


@dataclass(frozen=True)
class MPCOptions:
    """A controller's MPC: the receding-horizon planner that re-plans its CoM (`mpc_for`).

    Attributes:
        contact_model: The MPC's contacts (`WCMRows` or `ForceVariables`; its own, not
            necessarily the controller's).
        settings: Its `HorizonSettings`.

    Raises:
        InvalidArgument: `contact_model` is no contact model, or `settings` no `HorizonSettings`.
    """

    contact_model: ContactModel = WCM_ROWS
    settings: HorizonSettings = HorizonSettings()

    def __post_init__(self) -> None:
        check_contact_model(self.contact_model, "MPCOptions.contact_model")
        if not isinstance(self.settings, HorizonSettings):
            raise InvalidArgument(f"MPCOptions.settings must be a HorizonSettings, got {self.settings!r}")
