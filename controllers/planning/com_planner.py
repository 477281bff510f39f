"""CoM trajectories through contact phases, with the WCM as constraints (CasADi Opti + IPOPT).

The plan: CoM position, velocity and acceleration at the knots of `com_trajectory` (constant
jerk between them), L̇ = 0 or free with a cost, minimising ∫|jerk|² (+ optional terms) subject to
- each phase's contact constraints at each of its knots (`contact_constraints`: the WCM computed
  once per phase and shifted to the knot's CoM, or, for the baseline, contact forces);
- each phase's CoM region (a box, see `reachability`), if given;
- start and goal CoM at rest.

`CoMPlanner(...).solve()` returns a `Plan`; a failure raises `SolverError` naming the phase and
knot where the constraints are most violated.
"""

from __future__ import annotations

import sys
import time
from dataclasses import dataclass

import numpy as np

from mcwcm.exceptions import InvalidArgument, MissingDependency, SolverError
from mcwcm.phases import ContactPhase, check_sequence
from mcwcm.validation import positive_number, real_array, whole_number
from mcwcm.wcm import GRAVITY

from .com_trajectory import KnotGrid, knot_times
from .contact_constraints import force_balance, wcm_rows, wcm_rows_numeric
from .plan import Plan

FORMULATIONS = ("wcm", "forces")
#: A progress line is printed to stderr once IPOPT has run this long, seconds.
PROGRESS_AFTER_S = 1.0


@dataclass(frozen=True)
class PlannerOptions:
    """How a plan is set up.

    Attributes:
        knots_per_phase: Intervals per phase, >= 2.
        free_angular_momentum: False: L̇ = 0 throughout; True: L̇ free, costing
            `angular_momentum_weight` ∫|L̇|².
        angular_momentum_weight: (N m)⁻² s⁻¹ per unit of cost, relative to jerk (m s⁻³)⁻² s⁻¹.
        robustness_weight: > 0: also maximise each phase's smallest normalised row value (WCM
            formulation only), with this weight per phase.
        duration_bounds: None: durations fixed; (low, high): each phase's duration free within
            [low, high] times its given duration.
        max_iterations: IPOPT's iteration cap.
        prune_tol: None: each phase's W as computed; a number: W without the rows the others
            imply to that depth (`mcwcm.redundancy.prune`, an LP per row, once per phase).
    """

    knots_per_phase: int = 20
    free_angular_momentum: bool = False
    angular_momentum_weight: float = 1e-3
    robustness_weight: float = 0.0
    duration_bounds: tuple[float, float] | None = None
    max_iterations: int = 1000
    prune_tol: float | None = None


class CoMPlanner:
    """Plans the CoM through a sequence of contact phases.

    Args:
        phases: The contact phases, in order.
        mass: Robot mass, kg.
        start: Shape (3,): CoM at t = 0 (at rest).
        goal: Shape (3,): CoM at the end (at rest).
        references: Shape (P, 3): where each phase's WCM is computed (default: the midpoint of
            the phase's region, else of start and goal); the plan does not depend on it.
        regions: Per phase, None or Shape (2, 3) (lower and upper corner of a CoM box).
        options: `PlannerOptions`.
        formulation: ``"wcm"`` (the paper's) or ``"forces"`` (contact forces, the baseline).
    """

    def __init__(self, phases, mass: float, start, goal, references=None, regions=None,
                 options: PlannerOptions | None = None, formulation: str = "wcm") -> None:
        self.phases: tuple[ContactPhase, ...] = check_sequence(phases)
        self.mass = positive_number(mass, "mass", InvalidArgument)
        self.start = real_array(start, (3,), "start", InvalidArgument)
        self.goal = real_array(goal, (3,), "goal", InvalidArgument)
        self.options = options or PlannerOptions()
        whole_number(self.options.knots_per_phase, "knots_per_phase", InvalidArgument, 2)
        if formulation not in FORMULATIONS:
            raise InvalidArgument(f"formulation must be one of {list(FORMULATIONS)}, got {formulation!r}")
        self.formulation = formulation
        P = len(self.phases)
        self.regions = [None] * P if regions is None else [None if r is None else real_array(r, (2, 3), f"regions[{i}]", InvalidArgument)
                                                           for i, r in enumerate(regions)]
        if len(self.regions) != P:
            raise InvalidArgument(f"regions must have one entry per phase ({P}), got {len(self.regions)}")
        if references is None:
            references = [0.5 * (self.start + self.goal) if r is None else r.mean(axis=0) for r in self.regions]
        self.references = real_array(references, (P, 3), "references", InvalidArgument)
        # the WCM of each phase, computed once (the planner shifts it to every knot)
        self.wcms = [p.contact_set.wcm(r) for p, r in zip(self.phases, self.references, strict=True)]
        if self.options.prune_tol is not None:
            from mcwcm.redundancy import prune

            self.wcms = [prune(w, self.options.prune_tol) for w in self.wcms]
        self.grid = KnotGrid(self.options.knots_per_phase, P)
        self.weight = self.mass * float(np.linalg.norm(GRAVITY))

    def initial_guess(self) -> np.ndarray:
        """Shape (K + 1, 3): the CoM guess, straight lines through the phases' region centres."""
        waypoints = [self.start] + [0.5 * (a + b) for a, b in zip(self.references[:-1], self.references[1:], strict=True)] + [self.goal]
        n = self.options.knots_per_phase
        return np.vstack([np.linspace(waypoints[p], waypoints[p + 1], n + 1)[: n if p < len(self.phases) - 1 else n + 1]
                          for p in range(len(self.phases))])

    def solve(self, warm_start: Plan | None = None, log=None) -> Plan:
        """Build and solve the NLP. `log` gets a progress line when IPOPT runs > 1 s (default stderr).

        Raises:
            MissingDependency: casadi is not installed.
            SolverError: IPOPT failed; the message names the phase and knot most violated.
        """
        try:
            import casadi as ca
        except ImportError as exc:  # pragma: no cover - casadi is a dependency
            raise MissingDependency("the planner needs casadi: pip install casadi") from exc
        opti = ca.Opti()
        built = self._build(ca, opti)
        self._initialise(opti, built, warm_start)
        log = log or (lambda line: sys.stderr.write(line + "\n"))
        started = time.perf_counter()

        def progress(iteration):
            elapsed = time.perf_counter() - started
            if elapsed > PROGRESS_AFTER_S and iteration % 10 == 0:
                log(f"  IPOPT iteration {iteration}, {elapsed:.1f} s")

        opti.callback(progress)
        options = {"print_time": False, "ipopt.print_level": 0, "ipopt.sb": "yes",
                   "ipopt.max_iter": self.options.max_iterations, "ipopt.tol": 1e-8}
        if warm_start is not None and warm_start.duals is not None and len(warm_start.duals) == opti.ng:
            # primal and dual warm start: IPOPT starts near the old answer instead of pushing it inwards
            opti.set_initial(opti.lam_g, warm_start.duals)
            options.update({"ipopt.warm_start_init_point": "yes", "ipopt.mu_init": 1e-6, "ipopt.warm_start_bound_push": 1e-9,
                            "ipopt.warm_start_mult_bound_push": 1e-9})
        opti.solver("ipopt", options)
        try:
            sol = opti.solve()
        except RuntimeError as exc:
            raise self._failure(opti, built, exc) from None
        stats = sol.stats()
        duals = np.asarray(sol.value(opti.lam_g)).reshape(-1)
        return self._plan(sol.value, built, duals, {
            "formulation": self.formulation, "status": stats["return_status"], "iterations": int(stats["iter_count"]),
            "solve_s": time.perf_counter() - started, "variables": int(opti.nx), "constraints": int(opti.ng),
        })

    # -- building ------------------------------------------------------------------------------

    def _build(self, ca, opti) -> dict:
        K1, P, n = self.grid.n_knots, len(self.phases), self.options.knots_per_phase
        C, V, A = opti.variable(3, K1), opti.variable(3, K1), opti.variable(3, K1)
        J = opti.variable(3, K1 - 1)
        Ld = opti.variable(3, K1) if self.options.free_angular_momentum else None
        given = np.array([p.duration for p in self.phases])
        if self.options.duration_bounds is None:
            T = ca.DM(given)
        else:
            low, high = self.options.duration_bounds
            T = opti.variable(P)
            opti.subject_to(opti.bounded(low * given, T, high * given))
            opti.set_initial(T, given)
        cost = 0
        for k in range(K1 - 1):
            h = T[self.grid.phase_of_interval(k)] / n
            opti.subject_to(C[:, k + 1] == C[:, k] + h * V[:, k] + h**2 / 2 * A[:, k] + h**3 / 6 * J[:, k])
            opti.subject_to(V[:, k + 1] == V[:, k] + h * A[:, k] + h**2 / 2 * J[:, k])
            opti.subject_to(A[:, k + 1] == A[:, k] + h * J[:, k])
            cost += h * ca.sumsqr(J[:, k])
            if Ld is not None:
                cost += self.options.angular_momentum_weight * h * ca.sumsqr(Ld[:, k])
        opti.subject_to(C[:, 0] == self.start)
        opti.subject_to(C[:, -1] == self.goal)
        opti.subject_to(V[:, 0] == 0)
        opti.subject_to(V[:, -1] == 0)
        g = ca.DM(GRAVITY)
        for p, phase in enumerate(self.phases):
            knots = list(self.grid.knots_of(p))
            Cp, Ap = C[:, knots], A[:, knots]
            Fp = self.mass * (Ap - ca.repmat(g, 1, len(knots)))
            Ldp = None if Ld is None else Ld[:, knots]
            if self.regions[p] is not None:
                lo, hi = self.regions[p]
                opti.subject_to(opti.bounded(ca.repmat(ca.DM(lo), 1, len(knots)), Cp, ca.repmat(ca.DM(hi), 1, len(knots))))
            if self.formulation == "forces":
                force_balance(ca, opti, phase.contact_set, Cp, Fp, Ldp, self.weight)
                continue
            if self.wcms[p].k == 0:
                continue  # the contact wrench cone is all of R^6: no row applies
            rows = wcm_rows(ca, self.wcms[p].W, self.references[p], Cp, Fp, Ldp, self.weight)
            if self.options.robustness_weight > 0:
                s = opti.variable()
                opti.subject_to(ca.vec(rows) >= s)
                opti.subject_to(opti.bounded(0, s, 1))
                cost -= self.options.robustness_weight * s
            else:
                opti.subject_to(ca.vec(rows) >= 0)
        opti.minimize(cost)
        return {"C": C, "V": V, "A": A, "J": J, "Ld": Ld, "T": T, "cost": cost}

    def _initialise(self, opti, built, warm_start: Plan | None) -> None:
        if warm_start is not None and warm_start.com.shape == (self.grid.n_knots, 3):
            opti.set_initial(built["C"], warm_start.com.T)
            opti.set_initial(built["V"], warm_start.com_velocity.T)
            opti.set_initial(built["A"], warm_start.com_acceleration.T)
            opti.set_initial(built["J"], warm_start.jerk.T)
            if built["Ld"] is not None:
                opti.set_initial(built["Ld"], warm_start.angular_momentum_rate.T)
            return
        opti.set_initial(built["C"], self.initial_guess().T)

    # -- results -------------------------------------------------------------------------------

    def _plan(self, value, built, duals: np.ndarray, stats: dict) -> Plan:
        C, V, A = (np.atleast_2d(np.asarray(value(built[k]))).reshape(3, -1).T for k in ("C", "V", "A"))
        J = np.asarray(value(built["J"])).reshape(3, -1).T
        Ld = np.zeros_like(C) if built["Ld"] is None else np.asarray(value(built["Ld"])).reshape(3, -1).T
        durations = np.asarray(value(built["T"]), dtype=float).reshape(-1)
        times = knot_times(self.grid, durations)
        per_phase, per_knot = self.margins(C, A, Ld)
        return Plan(times, C, V, A, J, Ld, durations, np.array([self.grid.phase_of_knot(k) for k in range(len(times))]),
                    float(value(built["cost"])), per_phase, stats, duals=duals, knot_margins=per_knot)

    def margins(self, C: np.ndarray, A: np.ndarray, Ld: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Smallest row value / (m |g|): per phase, Shape (P,), and per knot, Shape (K + 1,) (inf: no rows)."""
        table = self._row_minima(C, A, Ld)
        return table.min(axis=1), table.min(axis=0)

    def _row_minima(self, C: np.ndarray, A: np.ndarray, Ld: np.ndarray) -> np.ndarray:
        """Shape (P, K + 1): phase p's smallest row value / (m |g|) at each of its knots (inf elsewhere)."""
        table = np.full((len(self.phases), len(C)), np.inf)
        for p in range(len(self.phases)):
            knots = list(self.grid.knots_of(p))
            if self.wcms[p].k == 0:
                continue
            F = self.mass * (A[knots].T - np.asarray(GRAVITY)[:, None])
            rows = wcm_rows_numeric(self.wcms[p].W, self.references[p], C[knots].T, F, Ld[knots].T)
            table[p, knots] = rows.min(axis=0) / self.weight
        return table

    def _failure(self, opti, built, exc: RuntimeError) -> SolverError:
        """The solver's failure as a SolverError naming the phase and knot most violated."""
        status = str(exc).strip().splitlines()[-1]
        try:
            C, A = (np.asarray(opti.debug.value(built[k])).reshape(3, -1).T for k in ("C", "A"))
            Ld = np.zeros_like(C) if built["Ld"] is None else np.asarray(opti.debug.value(built["Ld"])).reshape(3, -1).T
        except RuntimeError:  # pragma: no cover - no iterate to inspect
            return SolverError(f"IPOPT failed before a first iterate ({status})", solver="ipopt", status=status)
        table = self._row_minima(C, A, Ld)
        p, k = np.unravel_index(int(np.argmin(table)), table.shape)  # the first of equal minima, phase order
        value = float(table[p, k])
        if not np.isfinite(value):
            where = "no contact row is violated (the boundary conditions or regions cannot be met)"
        else:
            t = knot_times(self.grid, [ph.duration for ph in self.phases])[k]
            where = (f"most violated in phase {p} ({self.phases[p].name!r}) at knot {k} (t = {t:.3f} s): "
                     f"a contact row is {value:.3g} times the robot's weight")
        return SolverError(f"no CoM plan found ({self.formulation} formulation, IPOPT: {status}); {where}",
                           solver="ipopt", status=status)
