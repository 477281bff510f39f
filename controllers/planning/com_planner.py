"""CoM trajectories through contact phases, with the WCM as constraints (CasADi + IPOPT).

The plan: CoM position, velocity and acceleration at the knots of `com_trajectory` (constant
jerk between them), L̇ = 0 or free with a cost, minimising ∫|jerk|² (+ optional terms) subject to
- each phase's contact constraints at each of its knots (the WCM computed once per phase and
  shifted to the knot's CoM by eq. 14, or, for the baseline, contact forces);
- each phase's CoM region (a box, see `reachability`), if given;
- start and goal CoM at rest.

The NLP (`trajectory_nlp`) is built once per structure and re-solved with new numbers. In the WCM
formulation the rows are **lazy** by default (`working_set`): each knot imposes a few rows, every
row is checked at the answer, the violated ones join and IPOPT solves again from the answer,
until none is violated; the result is the full-row problem's answer (`WCMRows(rows=RowMode.ALL)`
solves that problem directly, for comparison). The contact model (`contact_model`) is a value:
the planner picks its solve for it once (`_solver_for`), and compares no names.

`CoMPlanner(...).solve()` returns a `Plan`; a failure raises `SolverError` naming the phase and
knot where the constraints are most violated.
"""

from __future__ import annotations

import functools
import sys
import time
from dataclasses import dataclass

import numpy as np

from mcwcm.exceptions import InvalidArgument, MissingDependency, SolverError
from mcwcm.phases import ContactPhase, check_sequence
from mcwcm.validation import positive_number, real_array, whole_number
from mcwcm.wcm import GRAVITY

from .com_trajectory import KnotGrid, knot_times
from .contact_constraints import wcm_rows_numeric
from .contact_model import WCM_ROWS, ContactModel, ForceVariables, RowMode, WCMRows, unknown_contact_model
from .plan import Plan
from .trajectory_nlp import NLPStructure, TrajectoryNLP
from .verification import BETWEEN
from .working_set import WorkingSet

#: A row below its bound by more than this (units of the robot's weight) at an answer is violated
#: and joins the working set: IPOPT's own tolerance (ipopt.tol), so that a plan that passes holds
#: every row as exactly as the rows IPOPT was given.
LAZY_ROW_TOL = 1e-8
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
        initial_rows: Rows per knot in the first round (lazy rows, `RowMode.LAZY`: each knot starts
            with this many rows, least value at the guess, and gains the rows an answer violates,
            until none is).
        near_rows: With a violated row, the rows within this of their bound (units of the
            weight) join too, so that the next round does not have to find them (lazy).
        max_rounds: Lazy rounds before giving up (each adds at least one row).
        linear_solver: IPOPT's linear solver (``"mumps"``, the one its wheels ship).
    """

    knots_per_phase: int = 20
    free_angular_momentum: bool = False
    angular_momentum_weight: float = 1e-3
    robustness_weight: float = 0.0
    duration_bounds: tuple[float, float] | None = None
    max_iterations: int = 1000
    prune_tol: float | None = None
    initial_rows: int = 4
    near_rows: float = 0.02
    max_rounds: int = 50
    linear_solver: str = "mumps"


#: A cut's normal must be a unit vector to this (a row of b in metres needs |n| = 1).
UNIT_TOL = 1e-9
#: Cut slots per phase come in multiples of this, so that a cut more rarely rebuilds the NLP.
CUT_SLOTS = 4


@dataclass(frozen=True, eq=False)
class CoMLimits:
    """Where one solve lets the CoM go.

    Attributes:
        lower, upper: Shape (K + 1, 3): each knot's box (start and goal pinned).
        cuts: Per phase, Shape (m, 4): half-spaces n·c <= b at each of its knots.
    """

    lower: np.ndarray
    upper: np.ndarray
    cuts: tuple[np.ndarray, ...]

    @property
    def cut_slots(self) -> tuple[int, ...]:
        """Per phase, its cuts rounded up to `CUT_SLOTS` (() without any cut)."""
        if not any(len(c) for c in self.cuts):
            return ()
        return tuple(-(-len(c) // CUT_SLOTS) * CUT_SLOTS for c in self.cuts)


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
        contact_model: `WCMRows` (the paper's, lazy or all rows) or `ForceVariables` (contact
            forces, the baseline).
    """

    def __init__(self, phases, mass: float, start, goal, references=None, regions=None,
                 options: PlannerOptions | None = None, contact_model: ContactModel = WCM_ROWS) -> None:
        self.phases: tuple[ContactPhase, ...] = check_sequence(phases)
        self.mass = positive_number(mass, "mass", InvalidArgument)
        self.start = real_array(start, (3,), "start", InvalidArgument)
        self.goal = real_array(goal, (3,), "goal", InvalidArgument)
        self.options = options or PlannerOptions()
        whole_number(self.options.knots_per_phase, "knots_per_phase", InvalidArgument, 2)
        whole_number(self.options.initial_rows, "initial_rows", InvalidArgument, 1)
        whole_number(self.options.max_rounds, "max_rounds", InvalidArgument, 1)
        self.contact_model = contact_model
        self._solve_contacts = self._solver_for(contact_model)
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
        self._nlps: dict = {}  # NLPStructure -> TrajectoryNLP, built once each
        self.build_s = 0.0  # seconds spent building NLPs so far

    def initial_guess(self) -> np.ndarray:
        """Shape (K + 1, 3): the CoM guess, straight lines through the phases' region centres."""
        waypoints = [self.start] + [0.5 * (a + b) for a, b in zip(self.references[:-1], self.references[1:], strict=True)] + [self.goal]
        n = self.options.knots_per_phase
        return np.vstack([np.linspace(waypoints[p], waypoints[p + 1], n + 1)[: n if p < len(self.phases) - 1 else n + 1]
                          for p in range(len(self.phases))])

    def solve(self, warm_start: Plan | None = None, log=None, progress_after_s: float = PROGRESS_AFTER_S,
              start=None, knot_boxes=None, cuts=None) -> Plan:
        """Solve the NLP (see the module docstring).

        The NLP is built on the first solve and kept: a second solve of this planner (a re-plan
        from a new start, warm-started from the last plan) pays only IPOPT.

        Args:
            warm_start: A plan of the same phases and knots: its trajectory, multipliers and
                working set start this solve (a re-plan after a small change).
            start: Shape (3,): this solve's start CoM (at rest) instead of the planner's.
            knot_boxes: Shape (K + 1, 2, 3): a lower and upper corner per knot, on top of the
                phases' regions (a knot's CoM kept where IK has shown it reachable); None: none.
            cuts: None, or per phase None or Shape (m, 4): half-spaces n·c <= b (rows n, b; n a
                unit vector, world frame, b metres) on the CoM at every knot of the phase (where
                IK has shown the CoM cannot go, `reachability.reach_cuts`).
            log: Called with a line per round once the solve has run `progress_after_s`
                (default: stderr).
            progress_after_s: Seconds after which each round is reported.

        Raises:
            MissingDependency: casadi is not installed.
            SolverError: IPOPT failed; the message names the phase and knot most violated.
        """
        try:
            import casadi  # noqa: F401
        except ImportError as exc:  # pragma: no cover - casadi is a dependency
            raise MissingDependency("the planner needs casadi: pip install casadi") from exc
        log = log or (lambda line: sys.stderr.write(line + "\n"))
        started = time.perf_counter()
        limits = self._limits(self.start if start is None else real_array(start, (3,), "start", InvalidArgument), knot_boxes, cuts)
        return self._solve_contacts(warm_start, started, limits, log, progress_after_s)

    # -- the contact model's solve -------------------------------------------------------------

    @functools.singledispatchmethod
    def _solver_for(self, model):
        """The solve for this contact model: called as (warm_start, started, limits, log, progress_after_s).

        Raises:
            InvalidArgument: `model` is no contact model.
        """
        raise unknown_contact_model(model)

    @_solver_for.register(WCMRows)
    def _wcm_rows_solver(self, model: WCMRows):
        return {RowMode.LAZY: self._solve_lazy, RowMode.ALL: self._solve_all_rows}[model.rows]

    @_solver_for.register(ForceVariables)
    def _force_variables_solver(self, model: ForceVariables):
        return self._solve_forces

    # -- the NLPs ------------------------------------------------------------------------------

    def _structure(self, limits: CoMLimits, slots=(), fixed_rows: bool = False, sample_slots=(), generators=()) -> NLPStructure:
        """The NLP's shape: row slots (the WCM's rows), or `generators` per phase (force variables)."""
        o = self.options
        return NLPStructure(o.knots_per_phase, len(self.phases), tuple(slots), tuple(generators), o.free_angular_momentum,
                            o.duration_bounds is not None, o.robustness_weight > 0 and not generators, fixed_rows,
                            tuple(sample_slots) if any(sample_slots) else (), BETWEEN if any(sample_slots) else 0,
                            limits.cut_slots)

    def _cuts(self, cuts) -> tuple[np.ndarray, ...]:
        """Per phase, Shape (m, 4) (m may be 0), checked.

        Raises:
            InvalidArgument: Not one entry per phase, or an entry not rows (n, b) with |n| = 1.
        """
        P = len(self.phases)
        if cuts is None:
            return tuple(np.zeros((0, 4)) for _ in range(P))
        if len(cuts) != P:
            raise InvalidArgument(f"cuts must have one entry per phase ({P}), got {len(cuts)}")
        out = []
        for p, c in enumerate(cuts):
            c = np.zeros((0, 4)) if c is None or len(c) == 0 else real_array(c, (len(c), 4), f"cuts[{p}]", InvalidArgument)
            if not np.allclose(np.linalg.norm(c[:, :3], axis=1), 1.0, atol=UNIT_TOL):
                raise InvalidArgument(f"cuts[{p}]: each row's normal n must be a unit vector")
            out.append(c)
        return tuple(out)

    def _nlp(self, structure: NLPStructure) -> TrajectoryNLP:
        """The NLP of this structure, built on first use and kept (a re-plan reuses it)."""
        nlp = self._nlps.get(structure)
        if nlp is None:
            t = time.perf_counter()
            nlp = TrajectoryNLP(structure, self.mass, [p.contact_set for p in self.phases],
                                self.options.angular_momentum_weight, self.options.robustness_weight,
                                {"linear_solver": self.options.linear_solver}, [w.W for w in self.wcms])
            self._nlps[structure] = nlp
            self.build_s += time.perf_counter() - t
        return nlp

    def _limits(self, start: np.ndarray, knot_boxes, cuts) -> CoMLimits:
        """This solve's `CoMLimits`: each knot's box and each phase's cuts (`_cuts`).

        The boxes are the regions (a switch knot in both), `knot_boxes` on top, the start and goal
        fixed.

        Raises:
            InvalidArgument: `knot_boxes` malformed, a knot's bounds empty (named by knot and axis),
                or bad cuts.
        """
        K1, inf = self.grid.n_knots, np.inf
        lo_c, hi_c = np.full((K1, 3), -inf), np.full((K1, 3), inf)
        for p, region in enumerate(self.regions):
            if region is not None:
                knots = list(self.grid.knots_of(p))
                lo_c[knots] = np.maximum(lo_c[knots], region[0])
                hi_c[knots] = np.minimum(hi_c[knots], region[1])
        if knot_boxes is not None:
            boxes = np.array(knot_boxes, dtype=float)  # ±inf allowed: a side left open
            if boxes.shape != (K1, 2, 3) or np.isnan(boxes).any():
                raise InvalidArgument(f"knot_boxes must have shape ({K1}, 2, 3) without NaN, got shape {boxes.shape}")
            lo_c, hi_c = np.maximum(lo_c, boxes[:, 0]), np.minimum(hi_c, boxes[:, 1])
        lo_c[0] = hi_c[0] = start
        lo_c[-1] = hi_c[-1] = self.goal
        crossed = np.argwhere(lo_c > hi_c)
        if crossed.size:  # IPOPT would refuse the problem as ill-posed; say which knot and why
            k, i = (int(v) for v in crossed[0])
            raise InvalidArgument(f"knot {k}'s CoM bounds are empty along {'xyz'[i]}: [{lo_c[k, i]:.6g}, {hi_c[k, i]:.6g}] m "
                                  "(its phase's region, knot_boxes, and the start or goal at the ends)")
        return CoMLimits(lo_c, hi_c, self._cuts(cuts))

    def _bounds(self, nlp: TrajectoryNLP, limits: CoMLimits) -> tuple[np.ndarray, np.ndarray]:
        """lbx, ubx: the CoM bounds, start and goal at rest, α >= 0, T and s within their ranges."""
        K1, inf = self.grid.n_knots, np.inf
        lo_v, hi_v = np.full((K1, 3), -inf), np.full((K1, 3), inf)
        lo_v[0] = hi_v[0] = lo_v[-1] = hi_v[-1] = 0.0
        lower = {"C": limits.lower.T, "V": lo_v.T}  # blocks are (3, K + 1)
        upper = {"C": limits.upper.T, "V": hi_v.T}
        if "T" in nlp.blocks:
            low, high = self.options.duration_bounds
            lower["T"], upper["T"] = low * self._durations(), high * self._durations()
        if "s" in nlp.blocks:
            lower["s"], upper["s"] = 0.0, 1.0
        for p in range(len(self.phases)):
            if f"alpha{p}" in nlp.blocks:
                lower[f"alpha{p}"] = 0.0
        return nlp.pack(lower, -inf), nlp.pack(upper, inf)

    def _start(self, nlp: TrajectoryNLP, warm_start: Plan | None) -> np.ndarray:
        """x0: the warm plan's trajectory, else the straight-line CoM guess (α spread evenly)."""
        values = {}
        if warm_start is not None and warm_start.com.shape == (self.grid.n_knots, 3):
            values = {"C": warm_start.com.T, "V": warm_start.com_velocity.T, "A": warm_start.com_acceleration.T,
                      "J": warm_start.jerk.T}
            if "Ld" in nlp.blocks:
                values["Ld"] = warm_start.angular_momentum_rate.T
        else:
            values["C"] = self.initial_guess().T
        if "T" in nlp.blocks:
            values["T"] = self._durations() if warm_start is None else warm_start.durations
        for p, phase in enumerate(self.phases):
            if f"alpha{p}" in nlp.blocks:
                values[f"alpha{p}"] = 1.0 / phase.contact_set.n_generators
        return nlp.pack(values)

    def _run(self, nlp: TrajectoryNLP, x0, lam_g0, lam_x0, p, lbx, ubx, lbg, ubg) -> dict:
        warm = lam_g0 is not None
        solver = nlp.solver(warm, self.options.max_iterations)
        args = {"x0": x0, "p": p, "lbx": lbx, "ubx": ubx, "lbg": lbg, "ubg": ubg}
        if warm:
            args.update({"lam_g0": lam_g0, "lam_x0": lam_x0})
        try:
            out = solver(**args)
        except RuntimeError as exc:  # CasADi refuses the call (it does not, for IPOPT's own failures)
            raise SolverError(f"IPOPT could not be called: {str(exc).strip().splitlines()[-1]}", solver="ipopt",
                              status="call_failed") from None
        stats = solver.stats()
        return {"x": np.asarray(out["x"]).reshape(-1), "lam_g": np.asarray(out["lam_g"]).reshape(-1),
                "lam_x": np.asarray(out["lam_x"]).reshape(-1), "f": float(out["f"]), "success": bool(stats["success"]),
                "status": str(stats["return_status"]), "iterations": int(stats["iter_count"])}

    def _solve_forces(self, warm_start: Plan | None, started: float, limits: CoMLimits, log, progress_after_s: float) -> Plan:
        """Contact forces, one α per generator of each phase at each knot: one NLP, one solve."""
        nlp = self._nlp(self._structure(limits, generators=[p.contact_set.n_generators for p in self.phases]))
        return self._solve_once(nlp, None, warm_start, started, limits)

    def _solve_all_rows(self, warm_start: Plan | None, started: float, limits: CoMLimits, log, progress_after_s: float) -> Plan:
        """Every row of every phase at every knot: one NLP, one solve."""
        nlp = self._nlp(self._structure(limits, [w.k for w in self.wcms], fixed_rows=True))
        active = [np.ones((self.grid.knots_per_phase + 1, w.k), bool) for w in self.wcms]
        return self._solve_once(nlp, active, warm_start, started, limits)

    def _solve_once(self, nlp: TrajectoryNLP, active: list[np.ndarray] | None, warm_start: Plan | None, started: float,
                    limits: CoMLimits) -> Plan:
        """One solve of `nlp`: `active` per phase Shape (N + 1, k), every row (None: force variables, no rows)."""
        lbx, ubx = self._bounds(nlp, limits)
        lbg, ubg = nlp.row_bounds(active or [])
        p = nlp.parameters(self._durations(), self.references, cuts=limits.cuts)
        state = warm_start.solver_state if warm_start is not None else None
        same = state is not None and state.get("structure") == nlp.structure
        result = self._run(nlp, self._start(nlp, warm_start), warm_start.duals if same else None,
                           state["lam_x"] if same else None, p, lbx, ubx, lbg, ubg)
        if not result["success"]:
            raise self._failure(nlp, result)
        rows_per_knot = None
        if active is not None:
            rows_per_knot = np.zeros(self.grid.n_knots, int)
            for p, w in enumerate(self.wcms):
                rows_per_knot[list(self.grid.knots_of(p))] += w.k
        return self._plan(nlp, result, started, rounds=1, rows_used=None if active is None else sum(int(a.sum()) for a in active),
                          solver_state={"structure": nlp.structure, "lam_x": result["lam_x"]}, rows=RowMode.ALL,
                          rows_per_knot=rows_per_knot)

    def _solve_lazy(self, warm_start: Plan | None, started: float, limits: CoMLimits, log, progress_after_s: float) -> Plan:
        """The WCM's rows, lazily: constraint generation (`working_set`) until no row is violated.

        Solve with each knot's working set of rows, add the rows the answer violates at the knots
        and at the LP check's points between them, and re-solve from the answer.
        """
        o = self.options
        state = warm_start.solver_state if warm_start is not None else None
        if state is not None and "working" in state:
            knots, samples = state["working"].copy(), state["samples"].copy()
        else:
            knots, samples = self._initial_working_set(warm_start), self._empty_samples()
        nlp, x, lam_g, lam_x = None, None, None, None
        rounds = iterations = 0
        Ws = [w.W for w in self.wcms]
        while True:
            rounds += 1
            slots, sample_slots = self._slots(knots, o.initial_rows), self._slots(samples, o.initial_rows)
            structure = self._structure(limits, slots, sample_slots=sample_slots)
            if nlp is None or nlp.structure != structure:
                previous, nlp = nlp, self._nlp(structure)
                lbx, ubx = self._bounds(nlp, limits)
                if previous is None:
                    x = self._start(nlp, warm_start)
                    if state is not None and state.get("structure") == structure:
                        lam_g, lam_x = warm_start.duals, state["lam_x"]
                else:  # the trajectory carries over; the slots moved, so the multipliers start again
                    x, lam_g, lam_x = _carry(previous, nlp, x), None, None
            rows, active = knots.slot_rows(Ws, list(slots))
            sample_rows, sample_active = samples.slot_rows(Ws, list(sample_slots))
            lbg, ubg = nlp.row_bounds(active, sample_active)
            imposed = knots.size + samples.size
            p = nlp.parameters(self._durations(), self.references, rows, sample_rows, limits.cuts)
            result = self._run(nlp, x, lam_g, lam_x, p, lbx, ubx, lbg, ubg)
            iterations += result["iterations"]
            if not result["success"]:
                raise self._failure(nlp, result)
            x, lam_g, lam_x = result["x"], result["lam_g"], result["lam_x"]
            at_knots, between = self._slack(nlp, x)
            # between knots only the violated rows join: the points are ten times the knots, and a
            # neighbour band there would give every point slots it does not need
            added = (knots.add_violated(at_knots, LAZY_ROW_TOL, o.near_rows)
                     + samples.add_violated(between, LAZY_ROW_TOL, -LAZY_ROW_TOL))
            elapsed = time.perf_counter() - started
            if elapsed > progress_after_s:
                log(f"  lazy rows: round {rounds}, {result['iterations']} IPOPT iterations on {imposed} rows, "
                    f"{added} violated, {elapsed:.2f} s")
            if not added:
                break
            if rounds >= o.max_rounds:
                raise SolverError(f"the lazy rows did not settle in {o.max_rounds} rounds ({added} rows still violated)",
                                  solver="ipopt", status="max_rounds")
        return self._plan(nlp, {**result, "iterations": iterations}, started, rounds=rounds, rows_used=knots.size + samples.size,
                          solver_state={"structure": nlp.structure, "lam_x": lam_x, "working": knots,
                                        "samples": samples}, rows=RowMode.LAZY,
                          rows_per_knot=knots.per_knot(self.grid), rows_between=samples.size)

    def _slots(self, working: WorkingSet, initial: int) -> tuple[int, ...]:
        """Per phase, the slots its points need (0 where none needs one; never more than W's rows)."""
        return tuple(0 if w.k == 0 or n == 0 else min(w.k, _slots_for(n, initial))
                     for w, n in zip(self.wcms, working.largest(), strict=True))

    def _empty_samples(self) -> WorkingSet:
        """No row yet at any of the points between knots."""
        return WorkingSet([[[] for _ in range(self.grid.knots_per_phase * BETWEEN)] for _ in self.phases])

    def _durations(self) -> np.ndarray:
        return np.array([p.duration for p in self.phases])

    def _initial_working_set(self, warm_start: Plan | None) -> WorkingSet:
        """Each knot's `initial_rows` rows of least value at the warm plan, else at the guess (at rest)."""
        if warm_start is not None and warm_start.com.shape == (self.grid.n_knots, 3):
            C, A, Ld = warm_start.com, warm_start.com_acceleration, warm_start.angular_momentum_rate
        else:
            C = self.initial_guess()
            A, Ld = np.zeros_like(C), np.zeros_like(C)
        return WorkingSet.least_values(self._values(C, A, Ld), self.options.initial_rows)

    def _values(self, C: np.ndarray, A: np.ndarray, Ld: np.ndarray) -> list[np.ndarray | None]:
        """Per phase, Shape (k, N + 1): every row at its knots, units of the weight (None: no rows)."""
        knots = [list(self.grid.knots_of(p)) for p in range(len(self.phases))]
        return [self._rows_at(p, C[k], A[k], Ld[k]) for p, k in enumerate(knots)]

    def _rows_at(self, p: int, c: np.ndarray, a: np.ndarray, ld: np.ndarray) -> np.ndarray | None:
        """Shape (k, n): phase p's rows at n points, in units of the weight (None: no rows).

        c, a, ld: Shape (n, 3) each: the CoM, its acceleration and L̇ at the points.
        """
        wcm = self.wcms[p]
        if wcm.k == 0:
            return None
        F = self.mass * (a.T - np.asarray(GRAVITY)[:, None])
        return wcm_rows_numeric(wcm.W, self.references[p], c.T, F, ld.T) / self.weight

    def _slack(self, nlp: TrajectoryNLP, x: np.ndarray) -> tuple[list, list]:
        """Every row less its bound at the NLP's answer (at knots the phase's robustness level, else 0).

        Returns:
            At the knots, per phase Shape (k, N + 1), and at the points between them, Shape
            (k, N between) (None for a phase without rows).
        """
        C, V, A, J, Ld, durations, level = self._trajectory(nlp, x)
        at_knots = self._values(C, A, Ld)
        between = self._between_values(C, V, A, J, Ld, durations)
        # between knots the rows are held >= 0 (what the LP check asks), not >= the knots' level
        return [None if r is None else r - level[p] for p, r in enumerate(at_knots)], between

    def _trajectory(self, nlp: TrajectoryNLP, x: np.ndarray) -> tuple:
        """The NLP's x as (C, V, A, J, L̇, durations, robustness levels).

        C, V, A, L̇ Shape (K + 1, 3), J (K, 3); L̇ zero, the durations as given and the levels 0
        where they are not variables.
        """
        v = nlp.unpack(x)
        C, V, A, J = (v[k].T for k in ("C", "V", "A", "J"))
        return (C, V, A, J, v["Ld"].T if "Ld" in v else np.zeros_like(C), v["T"] if "T" in v else self._durations(),
                v["s"] if "s" in v else np.zeros(len(self.phases)))

    def _between_values(self, C, V, A, J, Ld, durations) -> list[np.ndarray | None]:
        """Per phase, Shape (k, N between): every row at the LP check's points inside its intervals."""
        N = self.grid.knots_per_phase
        lam = np.tile(np.arange(1, BETWEEN + 1) / (BETWEEN + 1), N)[:, None]
        out = []
        for p in range(len(self.phases)):
            k = np.repeat(np.arange(p * N, (p + 1) * N), BETWEEN)
            tau = lam * durations[p] / N  # the cubic of each interval (`com_trajectory`), L̇ linear
            c = C[k] + tau * V[k] + tau**2 / 2 * A[k] + tau**3 / 6 * J[k]
            out.append(self._rows_at(p, c, A[k] + tau * J[k], (1 - lam) * Ld[k] + lam * Ld[k + 1]))
        return out

    # -- results -------------------------------------------------------------------------------

    def _plan(self, nlp: TrajectoryNLP, result: dict, started: float, rounds: int, rows_used: int | None,
              solver_state: dict, rows: RowMode, rows_per_knot: np.ndarray | None = None, rows_between: int = 0) -> Plan:
        """The `Plan` of an answer; `rows` how it was solved (`RowMode.ALL` for force variables: one solve)."""
        C, V, A, J, Ld, durations, _ = self._trajectory(nlp, result["x"])
        times = knot_times(self.grid, durations)
        per_phase, per_knot = self.margins(C, A, Ld)
        stats = {"formulation": self.contact_model.name, "rows": rows.value, "status": result["status"],
                 "iterations": int(result["iterations"]), "solve_s": time.perf_counter() - started,
                 "build_s": self.build_s, "rounds": rounds, "rows_used": rows_used, "variables": nlp.nx,
                 "constraints": nlp.ng, "linear_solver": self.options.linear_solver}
        if rows_per_knot is not None:
            stats["rows_per_knot"] = [int(r) for r in rows_per_knot]
            stats["rows_between_knots"] = int(rows_between)
        return Plan(times, C, V, A, J, Ld, durations, np.array([self.grid.phase_of_knot(k) for k in range(len(times))]),
                    result["f"], per_phase, stats, duals=result["lam_g"], knot_margins=per_knot, solver_state=solver_state)

    def margins(self, C: np.ndarray, A: np.ndarray, Ld: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Smallest row value / (m |g|): per phase, Shape (P,), and per knot, Shape (K + 1,) (inf: no rows)."""
        table = self._row_minima(C, A, Ld)
        return table.min(axis=1), table.min(axis=0)

    def _row_minima(self, C: np.ndarray, A: np.ndarray, Ld: np.ndarray) -> np.ndarray:
        """Shape (P, K + 1): phase p's smallest row value / (m |g|) at each of its knots (inf elsewhere)."""
        table = np.full((len(self.phases), len(C)), np.inf)
        for p, values in enumerate(self._values(C, A, Ld)):
            if values is not None:
                table[p, list(self.grid.knots_of(p))] = values.min(axis=0)
        return table

    def _failure(self, nlp: TrajectoryNLP, result: dict) -> SolverError:
        """IPOPT's failure as a SolverError naming the phase and knot most violated at its last iterate."""
        status = result["status"]
        C, _, A, _, Ld, _, _ = self._trajectory(nlp, result["x"])
        table = self._row_minima(C, A, Ld)
        p, k = np.unravel_index(int(np.argmin(table)), table.shape)  # the first of equal minima, phase order
        value = float(table[p, k])
        if not np.isfinite(value):
            where = "no contact row is violated (the boundary conditions or regions cannot be met)"
        else:
            t = knot_times(self.grid, self._durations())[k]
            where = (f"most violated in phase {p} ({self.phases[p].name!r}) at knot {k} (t = {t:.3f} s): "
                     f"a contact row is {value:.3g} times the robot's weight")
        return SolverError(f"no CoM plan found ({self.contact_model.name} formulation, IPOPT: {status}); {where}",
                           solver="ipopt", status=status)


def _slots_for(needed: int, initial: int) -> int:
    """Row slots for a knot that needs `needed`: `initial`, doubled until they fit.

    Doubling keeps the distinct structures, and so the builds, few.
    """
    n = max(initial, 1)
    while n < needed:
        n *= 2
    return n


def _carry(previous: TrajectoryNLP, nlp: TrajectoryNLP, x: np.ndarray) -> np.ndarray:
    """X of one structure as a start for another (same trajectory blocks; row slots do not enter x)."""
    return nlp.pack(previous.unpack(x))
