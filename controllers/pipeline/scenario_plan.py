"""The paper's scenarios as planning problems: contact phases, regions and the plan's report.

`planning_problem("wall-top")` solves the scenario's stances (`mcwcm.robots`), turns each into a
`ContactPhase` of `PHASE_DURATION` seconds with the contacts where Pinocchio puts them, and
gives each phase a CoM box spanned by IK stances (`reachability`). The plan starts at rest at the
first stance's CoM and ends at rest at the last's.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mcwcm.margins import json_margin, on_edge
from mcwcm.phases import ContactPhase
from mcwcm.robots.report import margin_line
from mcwcm.robots.robot import Robot
from mcwcm.robots.scenario import PhaseResult, contacts_json
from mcwcm.robots.scenarios import Scenario
from mcwcm.robots.scene import Scene
from mcwcm.robots.stance import Stance
from mcwcm.wcm import WCM

from ..planning.com_planner import CoMPlanner, PlannerOptions
from ..planning.contact_model import WCM_ROWS, ContactModel
from ..planning.plan import Plan
from ..planning.reachability import KnotReach, com_regions, reach_check, reach_cuts, switch_stances
from ..planning.verification import PlanCheck, verify_plan

#: Seconds per phase.
PHASE_DURATION = 1.0
#: A knot counts as reached when IK's nearest stance has its CoM within this of the plan's, metres.
REACH_TOL = 1e-3
#: A knot missed by more than this, metres, cuts its phase: half the tolerance, so that a knot
#: moved onto its cut lands well inside it.
CUT_TOL = 0.5 * REACH_TOL
#: Plans before `reachable_plan` gives up (each adds a cut per missed knot).
REACH_ROUNDS = 8


@dataclass(frozen=True, eq=False)
class PlanningProblem:
    """A scenario ready to plan.

    Attributes:
        name: The scenario.
        phases: The contact phases.
        mass: kg.
        start, goal: Shape (3,): the first and last stances' CoM.
        regions: Per phase, Shape (2, 3): the box the CoM plans in (lower and upper corners).
        stance_coms: Shape (P, 3): each stance's CoM.
        results: The scenario's `PhaseResult` list (stances, contact sets, WCMs).
        switches: Per switch, the IK stance with both phases' contacts (None where IK found none).
        scene: The scenario's `Scene`.
    """

    name: str
    phases: tuple[ContactPhase, ...]
    mass: float
    start: np.ndarray
    goal: np.ndarray
    regions: list
    stance_coms: np.ndarray
    results: list[PhaseResult]
    switches: list[Stance | None]
    scene: Scene | None = None

    @property
    def robot(self) -> Robot:
        """The robot every stance is of."""
        return self.results[0].stance.robot

    @property
    def wcms(self) -> list[WCM]:
        """Per phase, its WCM about the stance's CoM (computed once, with the scenario's report)."""
        return [r.wcm for r in self.results]

    def planner(self, options: PlannerOptions | None = None, contact_model: ContactModel = WCM_ROWS) -> CoMPlanner:
        """The planner for this problem; each phase's WCM is computed about its stance's CoM."""
        return CoMPlanner(self.phases, self.mass, self.start, self.goal, references=self.stance_coms,
                          regions=self.regions, options=options, contact_model=contact_model)


def planning_problem(chosen: Scenario, duration: float = PHASE_DURATION, with_visuals: bool = False,
                     robot: str | None = None) -> PlanningProblem:
    """Solve the scenario's stances and build its planning problem (see the module docstring).

    `duration` is each phase's, seconds, unless the phase gives its own; `with_visuals` loads the
    robot's visual meshes too (for a replay page); `robot` names the robot (`robots.robot_names`;
    None: the scenario's).
    """
    from mcwcm.robots.report import solve_scenario

    return problem_of(chosen.name, *solve_scenario(chosen, with_visuals, robot), duration)


def problem_of(name: str, robot: Robot, scene: Scene, results: list[PhaseResult], duration: float = PHASE_DURATION) -> PlanningProblem:
    """The planning problem of stances already solved and analysed (`planning_problem` without the IK)."""
    phases, stances = [r.phase for r in results], [r.stance for r in results]
    contact_phases = tuple(ContactPhase(duration if p.duration is None else p.duration, r.contact_set, p.name)
                           for p, r in zip(phases, results, strict=True))
    coms = np.array([s.com for s in stances])
    switches = switch_stances(robot, scene, phases, stances)
    regions = com_regions(coms, [None if s is None else s.com for s in switches])
    return PlanningProblem(name, contact_phases, robot.mass, coms[0], coms[-1], regions, coms, results, switches, scene)


def reach_checks(problem: PlanningProblem, plan: Plan, knots=None) -> list[KnotReach]:
    """Per knot (all, or `knots`), the nearest stance IK finds to its CoM (`reachability.reach_check`)."""
    phases, stances = [r.phase for r in problem.results], [r.stance for r in problem.results]
    return reach_check(problem.robot, problem.scene, phases, stances, plan, knots)


@dataclass(frozen=True, eq=False)
class ReachablePlan:
    """A plan every knot of which IK has checked.

    Attributes:
        plan: The last plan.
        checks: Its knots' `KnotReach`, in order.
        rounds: Plans solved (1: the first plan was within reach).
        cuts: Per phase, Shape (m, 4): the half-spaces the last plan was solved with.
    """

    plan: Plan
    checks: list[KnotReach]
    rounds: int
    cuts: tuple[np.ndarray, ...]

    @property
    def errors(self) -> list[float | None]:
        """Per knot, the reach error in metres (None where IK met the contacts nowhere)."""
        return [c.error_m for c in self.checks]


def reachable_plan(problem: PlanningProblem, planner: CoMPlanner, log=None, rounds: int = REACH_ROUNDS) -> ReachablePlan:
    """Plan, check every knot by IK, and re-plan with a cut at each miss until IK reaches every knot.

    A knot IK misses by more than `CUT_TOL` gives its phase a half-space through the nearest
    stance's CoM (`reachability.reach_cuts`); the cuts accumulate, and each re-plan starts from the
    last plan. After `rounds` plans the last one is returned as it is, its misses in `checks`.
    """
    say = log or (lambda line: None)
    plan = planner.solve(log=log)
    cuts = [np.zeros((0, 4)) for _ in problem.phases]
    for round_ in range(1, rounds + 1):
        say(f"checking {len(plan.times)} knots by IK (0.05-0.4 s each; --no-reach skips it)")
        checks = reach_checks(problem, plan)
        new = reach_cuts(checks, plan, CUT_TOL)
        if not new or round_ == rounds:
            return ReachablePlan(plan, checks, round_, tuple(cuts))
        for p, c in new.items():
            cuts[p] = np.vstack([cuts[p], c])
        say(f"{sum(len(c) for c in new.values())} knots out of reach: re-planning with {sum(len(c) for c in cuts)} cuts")
        plan = planner.solve(warm_start=plan, log=log, cuts=cuts)
    raise AssertionError("unreachable: the last round returns")  # pragma: no cover


def plan_report(problem: PlanningProblem, plan: Plan, check: PlanCheck, reached: ReachablePlan | None = None) -> dict:
    """The plan as plain JSON data (see `mcwcm plan --json`).

    Per knot: its time, phase, CoM and derivatives, the smallest row value of its phases' WCMs in
    units of the weight (`margin`, None where no row applies) and, when `reached` is given, the IK
    reach error (`reach_error_m`, metres; None where IK found no stance); the report's `reach`
    says how many knots are within `REACH_TOL`, the worst, the plans solved and the cuts per phase.
    """
    knots = [
        {"t": float(t), "phase": int(p), "com": c.tolist(), "com_velocity": v.tolist(), "com_acceleration": a.tolist(),
         "angular_momentum_rate": ld.tolist(), "margin": json_margin(m), "reach_error_m": e}
        for t, p, c, v, a, ld, m, e in zip(plan.times, plan.phase_of_knot, plan.com, plan.com_velocity, plan.com_acceleration,
                                           plan.angular_momentum_rate, plan.knot_margins,
                                           reached.errors if reached is not None else [None] * len(plan.times), strict=True)
    ]
    phases = [
        {"name": ph.name, "duration": float(d), "mass": problem.mass, "region": region.tolist(), "margin": json_margin(m),
         "on_edge": on_edge(m), "static_margin": json_margin(r.static_margin), "rows": r.wcm.k,
         "contacts": contacts_json(ph.contact_set)}
        for ph, d, region, m, r in zip(problem.phases, plan.durations, problem.regions, plan.margins, problem.results, strict=True)
    ]
    reach_summary = None
    if reached is not None:
        known = [e for e in reached.errors if e is not None]
        reach_summary = {"checked": True, "tolerance_m": REACH_TOL, "knots_within": sum(1 for e in known if e <= REACH_TOL),
                         "knots": len(reached.errors), "worst_m": max(known, default=None),
                         "not_found": len(reached.errors) - len(known), "plans": reached.rounds,
                         "cuts_per_phase": [len(c) for c in reached.cuts]}
    return {"scenario": problem.name, "mass": problem.mass, "cost": plan.cost, "stats": plan.stats,
            "switch_stances_found": [s is not None for s in problem.switches],
            "verification": check.to_json(), "reach": reach_summary or {"checked": False}, "phases": phases, "knots": knots}


def run_plan(chosen: Scenario, knots: int = 20, plot: str | None = None, log=None, reach: bool = True,
             duration: float = PHASE_DURATION) -> dict:
    """Plan a scenario, verify it by the LP (and, with `reach`, every knot by IK), optionally plot it.

    `duration` is each phase's seconds where the scenario gives none. Returns the plan's JSON
    report (`plan_report`).
    """
    problem = planning_problem(chosen, duration)
    planner = problem.planner(PlannerOptions(knots_per_phase=knots))
    reached = reachable_plan(problem, planner, log) if reach else None
    plan = planner.solve(log=log) if reached is None else reached.plan
    check = verify_plan(plan, problem.phases, problem.mass)
    report = plan_report(problem, plan, check, reached)
    if plot:
        from .plot import plot_plan

        plot_plan(plan, [p.name for p in problem.phases], plot, title=f"{chosen.name} CoM plan")
        report["plot"] = plot
    return report


def plan_summary(report: dict) -> str:
    """The plan's report as a few lines of text."""
    s, v = report["stats"], report["verification"]
    lines = [
        f"CoM plan through {report['scenario']}: {len(report['phases'])} phases, {len(report['knots'])} knots, "
        f"{s['formulation']} formulation",
        f"IPOPT: {s['status']}, {s['iterations']} iterations, {s['solve_s']:.2f} s, cost {report['cost']:.5g} "
        f"({s['variables']} variables, {s['constraints']} constraints)",
        f"LP check: {v['points']} points ({v['knots']} at knots), {v['failures']} infeasible, worst residual {v['worst_residual']:.2g}",
    ]
    r = report.get("reach", {"checked": False})
    if r["checked"]:
        worst = "none found" if r["worst_m"] is None else f"worst {1e3 * r['worst_m']:.2f} mm"
        lines.append(f"IK reach: {r['knots_within']} of {r['knots']} knots within {1e3 * r['tolerance_m']:g} mm of a stance IK "
                     f"finds ({worst}; no stance at {r['not_found']}; {r['plans']} plans, "
                     f"{sum(r['cuts_per_phase'])} cuts)")
    for p in report["phases"]:
        margin = "any wrench (no rows)" if p["margin"] is None else f"margin {p['margin']:.4f} x weight"
        edge = "  ON THE EDGE" if p.get("on_edge") else ""
        lines.append(f"  {p['name']:<58} {p['duration']:.2f} s  {p['rows']:>4} rows  {margin}{edge}")
    lines.append(margin_line(report["phases"], "margin", "plan"))
    if "plot" in report:
        lines.append(f"plot: {report['plot']}")
    return "\n".join(lines)
