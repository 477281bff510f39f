"""Every cheap check of a scenario, phase by phase, without simulating it (`mcwcm check FILE`).

What a closed-loop run would stumble on later is decided here, in seconds, and named by its phase:

- **stance**: IK meets the phase's contacts (`solve_stance`'s tolerances, no penetration).
- **CoM target**: the stance's CoM within `stance.COM_TOL` of the phase's `com_target`.
- **joints**: the stance's smallest distance to a joint limit keeps the margin the phase asks
  (less than `JOINT_ROOM` is a warning).
- **static margin**: standing still on the stance is feasible with `margins.EDGE_MARGIN` to spare.
- **plan**: the CoM plan the run would track (the experiment's phase duration and knots) is
  feasible by the LP at every sample of the phase, with a margin of at least `EDGE_MARGIN`.
- **reach** (a warning): IK finds a stance within `REACH_TOL` of every knot's CoM (the
  rehearsal's knot stances, computed once for both). A plan out of reach is followed by the
  rehearsal as closely as the limbs allow, which the closed loop can live with.
- **rehearsal**: the motion rehearsed out of the scene keeps every link out of the blocks (as
  deep as the rehearsal allows next to a contact, `PENETRATION_TOL` elsewhere), lands each swing
  within `ARRIVAL_TOL` (the table shows the arrival error); a CoM farther than `REHEARSAL_COM_TOL`
  from the plan's is a warning.
- **torque**: some force split inside the friction pyramids holds the stance with every joint
  within its torque limit (the least ratio max |τ|/τ_max of an LP, at most 1). A failure only for
  a run with motor limits (`torque_limits`); otherwise a warning (the paper's wall top needs 9×
  Talos's limits).

A phase whose stance fails stops the checks that need every stance (plan, reach, rehearsal);
they are reported as not checked. `ScenarioCheck.passed` is True when every check that ran passed;
warnings (``*`` in the table) are listed but do not fail it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mcwcm.exceptions import SolverError, UnreachableComTarget, UnreachableStance
from mcwcm.margins import EDGE_MARGIN, json_margin, on_edge
from mcwcm.robots.configuration import joint_names, joint_position_limits, joint_positions
from mcwcm.robots.mesh_vertices import mesh_vertices
from mcwcm.robots.robots import load_robot
from mcwcm.robots.scenario import analyze_phase, phase_stances
from mcwcm.robots.scenario_value import Scenario
from mcwcm.robots.stance import COM_TOL, com_error, penetration_site
from mcwcm.robots.stance_problem import PENETRATION_TOL, VIOLATION_SLACK, neighbourhood

from ..simulation.log import ARRIVAL_TOL
from .scenario_plan import REACH_TOL, problem_of

#: Beyond this, metres, the rehearsed CoM's distance from the plan's is a warning: the posture the
#: rehearsal gives the controller then differs from the plan's CoM by more than its tracking error
#: (the shipped scenarios run to the end with up to 5 cm, so it does not fail a phase).
REHEARSAL_COM_TOL = 0.02
#: The rehearsal's penetration is measured every this many of its ticks (of 1 ms): a link moves
#: well under a millimetre in 10 ms.
SAMPLE_EVERY = 10
#: Less room than this between a stance's joint and its limit, radians (0.6°), is a warning: the
#: controller's feedback moves joints by more than that, and the limit then bounds its answers.
JOINT_ROOM = 0.01
#: The least torque ratio the torque check accepts: every joint within its limit.
TORQUE_RATIO_MAX = 1.0

#: The checks, in the order of the table, with their column titles.
CHECKS = {"stance": "stance", "com_target": "CoM target", "joints": "joints", "static_margin": "static",
          "plan": "plan", "reach": "reach", "rehearsal": "rehearsal", "torque": "torque"}


@dataclass(frozen=True)
class Check:
    """One check of one phase.

    Attributes:
        passed: True, False, or None (does not apply, not checked, or a warning: `text` says which).
        text: The value for the table (a few characters).
        why: One line for a failure or a warning (empty when it passed).
        data: The figures, as JSON data.
    """

    passed: bool | None
    text: str
    why: str = ""
    data: dict | None = None

    @property
    def warning(self) -> bool:
        """Flagged, but not failed."""
        return self.passed is None and bool(self.why)

    def to_json(self) -> dict:
        """``{"passed", "warning", "text", "why"}`` and the figures, plain JSON data."""
        why = None if self.passed is True or not self.why else self.why
        return {"passed": self.passed, "warning": self.warning, "text": self.text, "why": why, **(self.data or {})}


@dataclass(frozen=True)
class PhaseCheck:
    """The checks of one phase, by name (`CHECKS`)."""

    name: str
    checks: dict

    @property
    def passed(self) -> bool:
        """No check failed."""
        return all(c.passed is not False for c in self.checks.values())

    @property
    def verdict(self) -> str:
        """``pass``, ``FAIL``, or ``n/c`` (not checked: an earlier phase's stance failed)."""
        if not self.passed:
            return "FAIL"
        return "n/c" if self.checks["stance"].passed is None else "pass"

    def to_json(self) -> dict:
        """``{"name", "passed", "checks": {name: Check.to_json()}}``."""
        return {"name": self.name, "passed": self.passed, "verdict": self.verdict,
                "checks": {k: c.to_json() for k, c in self.checks.items()}}


@dataclass(frozen=True)
class ScenarioCheck:
    """`check_scenario`'s answer.

    Attributes:
        scenario: The scenario's name. source: What it was made from (a file's path).
        robot: The robot's name (None: the one the scenario is for).
        phase_duration: Seconds per phase the plan used where a phase gives none. knots: Per phase.
        torque_limits: Whether torques over their limits fail a phase (a run with motor limits).
        phases: Per phase, its `PhaseCheck`.
        problems: Failures of the whole motion rather than of a phase (no plan found), one line each.
    """

    scenario: str
    source: str
    robot: str
    phase_duration: float
    knots: int
    torque_limits: bool
    phases: tuple
    problems: tuple = ()

    @property
    def passed(self) -> bool:
        """Every phase passed, and nothing failed the whole motion."""
        return not self.problems and all(p.passed for p in self.phases)

    @property
    def failures(self) -> list[str]:
        """One line per failed check (``phase '<name>': <why>``), then the `problems`."""
        return [f"phase {p.name!r}: {c.why}" for p in self.phases for c in p.checks.values()
                if c.passed is False and c.why] + list(self.problems)

    @property
    def warnings(self) -> list[str]:
        """One line per warning: ``phase '<name>' (warning): <why>``."""
        return [f"phase {p.name!r} (warning): {c.why}" for p in self.phases for c in p.checks.values() if c.warning]

    def to_json(self) -> dict:
        """What `mcwcm check --json` prints: the scenario, the verdict, each phase's checks, the failures' lines."""
        return {"scenario": self.scenario, "source": self.source, "robot": self.robot, "passed": self.passed,
                "phase_duration": self.phase_duration, "knots": self.knots, "edge_margin": EDGE_MARGIN,
                "torque_limits": self.torque_limits, "phases": [p.to_json() for p in self.phases], "failures": self.failures,
                "warnings": self.warnings}

    def table(self) -> str:
        """One line per phase with each check's value and its verdict, then the failures."""
        width = max([len(p.name) for p in self.phases] + [5])
        header = f"{'phase':<{width}} " + " ".join(f"{t:>11}" for t in CHECKS.values()) + "  verdict"
        lines = [f"check {self.source}: {len(self.phases)} phases on {self.robot} (plan: {self.phase_duration:g} s a phase, "
                 f"{self.knots} knots)", header, "-" * len(header)]
        for p in self.phases:
            cells = " ".join(f"{_cell(p.checks.get(k)):>11}" for k in CHECKS)
            lines.append(f"{p.name:<{width}} {cells}  {p.verdict}")
        lines += self.failures + self.warnings
        verdicts = [p.verdict for p in self.phases]
        unchecked = f", {verdicts.count('n/c')} not checked" if "n/c" in verdicts else ""
        lines.append(f"{verdicts.count('pass')} of {len(self.phases)} phases pass{unchecked}"
                     + ("" if self.passed else "; '!' marks a failed check")
                     + (f"; {len(self.warnings)} warning{'s' if len(self.warnings) > 1 else ''} ('*')" if self.warnings else ""))
        return "\n".join(lines)


def _cell(check: Check | None) -> str:
    if check is None:
        return "-"
    return check.text + ("!" if check.passed is False else "*" if check.warning else "")


def check_scenario(chosen: Scenario, robot: str | None = None, phase_duration: float = 3.0, knots: int = 20,
                   torque_limits: bool = False, log=None) -> ScenarioCheck:
    """Check a scenario phase by phase (see the module docstring).

    Args:
        chosen: The `Scenario`.
        robot: The robot's name (None: the one the scenario is for).
        phase_duration: Seconds per phase where the scenario gives none (as `Experiment`'s).
        knots: Plan intervals per phase (as `Experiment`'s).
        torque_limits: A torque over its limit fails its phase (else it is a warning).
        log: Called with progress lines.
    """
    say = log or (lambda line: None)
    robot = chosen.robot if robot is None else robot
    model, scene, phases = load_robot(robot), chosen.scene(), chosen.phases()
    checks, problems, results = [dict() for _ in phases], [], []
    say(f"checking {len(phases)} stances")
    try:
        for phase, stance in zip(phases, phase_stances(model, scene, phases), strict=False):
            results.append(analyze_phase(phase, stance))
    except UnreachableStance as exc:
        failed = len(results)
        which = "com_target" if isinstance(exc, UnreachableComTarget) else "stance"
        if which == "com_target":
            checks[failed]["stance"] = Check(True, "met")
        checks[failed][which] = Check(False, "no", str(exc).removeprefix(f"phase {phases[failed].name!r}: "), _unreached_data(exc))
        for later in range(failed + 1, len(phases)):
            checks[later]["stance"] = Check(None, "n/c", data={"reason": f"phase {failed + 1}'s stance failed"})
    for k, r in enumerate(results):
        checks[k].update(_stance_checks(r, torque_limits))
    if len(results) == len(phases):
        _plan_checks(chosen.name, model, scene, results, phase_duration, knots, checks, problems, say)
    return ScenarioCheck(chosen.name, chosen.source, robot, phase_duration, knots, torque_limits,
                         tuple(PhaseCheck(p.name, c) for p, c in zip(phases, checks, strict=True)), tuple(problems))


def _unreached_data(exc: UnreachableStance) -> dict:
    if isinstance(exc, UnreachableComTarget):
        return {"target": np.asarray(exc.target).tolist(), "closest": np.asarray(exc.closest).tolist(), "distance_m": exc.distance}
    return {"position_residual_m": exc.position_residual, "rotation_residual_rad": exc.rotation_residual,
            "penetration_m": exc.penetration}


def _stance_checks(r, torque_limits: bool) -> dict:
    """The checks of one solved stance: contacts, CoM target, joint limits, static margin, torques."""
    st, phase = r.stance, r.phase
    out = {"stance": Check(True, "met", data={"position_residual_m": st.position_residual,
                                               "rotation_residual_rad": st.rotation_residual, "penetration_m": st.penetration})}
    if phase.com_target is None:
        out["com_target"] = Check(None, "-")
    else:
        e = com_error(st, phase.com_target)
        out["com_target"] = Check(e <= COM_TOL, f"{e * 1e3:.1f} mm", f"the CoM is {e * 1e3:.1f} mm from its com_target",
                                  {"error_m": e, "tolerance_m": COM_TOL})
    lower, upper = joint_position_limits(st.robot.model)
    q = joint_positions(st.q)
    room = np.minimum(q - lower, upper - q)
    j = int(np.argmin(room))
    name = joint_names(st.robot.model)[j]
    asked = phase.joint_margin
    kept = float(room[j]) >= asked * (1 - 1e-6)  # the IK clips to the margin exactly; 1e-6 is its rounding
    tight = float(room[j]) < JOINT_ROOM
    why = (f"{name} is {room[j]:.4g} rad from its limit, the phase asks {asked:g}" if not kept
           else f"{name} is {room[j]:.4g} rad from its limit: little room for the controller "
                f"(give the phase limit_margin: {JOINT_ROOM:g} or more)"
           if tight else "")
    out["joints"] = Check(False if not kept else (None if tight else True), f"{room[j]:.4f}", why,
                          {"least_room_rad": float(room[j]), "joint": name, "asked_rad": asked})
    m = r.static_margin
    out["static_margin"] = Check(not on_edge(m), "any" if not np.isfinite(m) else f"{m:.3f}",
                                 f"standing still has margin {m:.3g} x weight, below {EDGE_MARGIN:g} (on the edge of its support)",
                                 {"margin": json_margin(m), "edge_margin": EDGE_MARGIN})
    ratio = static_torque_ratio(r)
    held = ratio <= TORQUE_RATIO_MAX
    out["torque"] = Check(held if torque_limits or held else None, "none" if not np.isfinite(ratio) else f"{ratio:.2f}",
                          "" if held else f"holding the stance needs {ratio:.3g} x some joint's torque limit at least"
                          + ("" if torque_limits else " (the run's motors have no limits unless asked)"),
                          {"least_ratio_max": None if not np.isfinite(ratio) else ratio})
    return out


def static_torque_ratio(r) -> float:
    """The least max |τ_i| / τ_i,max over force splits that hold the stance still (`least_torque_ratio`)."""
    from ..control.dynamics_terms import dynamics_terms
    from .closed_loop import least_torque_ratio

    robot = r.stance.robot
    frames = tuple(t.surface.name for t in r.stance.targets)
    terms = dynamics_terms(robot, r.stance.q, np.zeros(robot.model.nv), frames)
    return least_torque_ratio(robot, terms, np.zeros(robot.model.nv), r.contact_set)


def _plan_checks(name, robot, scene, results, phase_duration, knots, checks, problems, say) -> None:
    """The plan, reach and rehearsal checks, added to `checks` (every stance solved).

    A failure of the whole plan (no plan at all, a knot no stance meets) goes to `problems`.
    """
    from ..planning.verification import verify_plan
    from .closed_loop import rehearse_plan, solve_plan

    problem = problem_of(name, robot, scene, results, phase_duration)
    say("planning the CoM")
    try:
        plan = solve_plan(problem, knots)
    except SolverError as exc:
        for c in checks:
            c["plan"] = Check(False, "none")
        problems.append(f"the plan: {exc}")
        return
    verdict = verify_plan(plan, problem.phases, problem.mass)
    failed = {int(f[1]) for f in verdict.failures}
    for p, c in enumerate(checks):
        m = float(plan.margins[p])
        bad = p in failed or on_edge(m)
        why = (f"the LP finds the plan infeasible at {sum(int(f[1]) == p for f in verdict.failures)} samples" if p in failed
               else f"the plan's smallest margin is {m:.3g} x weight, below {EDGE_MARGIN:g} (on the edge)")
        c["plan"] = Check(not bad, "any" if not np.isfinite(m) else f"{m:.3f}", why, {"margin": json_margin(m)})
    say(f"IK stances at the plan's {len(plan.times)} knots, then the rehearsal")
    try:
        reach, rehearsal = rehearse_plan(problem, plan)
    except UnreachableStance as exc:
        for c in checks:
            c["reach"] = Check(False, "no")
        problems.append(f"the knots' stances: {exc}")
        return
    for p, c in enumerate(checks):
        errors = [r.error_m for r in reach if r.phase == p]
        within = sum(e <= REACH_TOL for e in errors)
        worst = max(errors)
        c["reach"] = Check(True if within == len(errors) else None, f"{within}/{len(errors)}",
                           "" if within == len(errors) else f"{len(errors) - within} knots are out of IK's reach "
                           f"(worst by {worst * 1e3:.1f} mm, tolerance {REACH_TOL * 1e3:g} mm)",
                           {"knots": len(errors), "within": within, "worst_m": worst})
    for p, found in enumerate(_rehearsal_checks(robot, scene, results, plan, rehearsal)):
        checks[p]["rehearsal"] = found


def _rehearsal_checks(robot, scene, results, plan, rehearsal) -> list[Check]:
    """Per phase: the rehearsal's depth into the scene beyond what it allows, swing arrivals and CoM deviation.

    The links that carry a surface in contact (or landing at the phase's end) are not checked, as
    in the stances (their contact is the arrival's); those next to one may lie `NEIGHBOUR_DEPTH`
    deep, as the rehearsal lets them; every other one `PENETRATION_TOL`; each up to the rehearsal's
    own first-order overshoot (`stance_problem.VIOLATION_SLACK`).
    """
    import pinocchio as pin

    from ..control.rehearsal.scene_clearance import NEIGHBOUR_DEPTH

    model, data = robot.model, robot.data
    vertices = mesh_vertices(robot)
    ends = np.cumsum(plan.durations)
    beyond = np.full(len(results), -np.inf)
    sites = [""] * len(results)
    allowed = []
    for p in range(len(results)):
        carriers, near = _contact_joints(robot, results, p)
        allowed.append(np.where(np.isin(vertices.owner, carriers), np.inf,
                                np.where(np.isin(vertices.owner, near), NEIGHBOUR_DEPTH, PENETRATION_TOL)))
    for i in range(0, len(rehearsal.times), SAMPLE_EVERY):
        p = min(int(np.searchsorted(ends, rehearsal.times[i], side="right")), len(results) - 1)
        pin.forwardKinematics(model, data, rehearsal.q[i])
        points, _ = vertices.world(data)
        depth, _ = scene.depth_within(points, PENETRATION_TOL)
        excess = depth - allowed[p]
        if float(excess.max()) > beyond[p]:
            beyond[p] = float(excess.max())
            sites[p] = f"{penetration_site(robot, scene, points, vertices.owner, excess)}, t = {rehearsal.times[i]:.2f} s"
    out = []
    for p in range(len(results)):
        landings = [a for a in rehearsal.arrivals if a["phase"] == p]
        worst = max(landings, key=lambda a: a["position_error_m"], default=None)
        arrival = 0.0 if worst is None else worst["position_error_m"]
        deviation = float(rehearsal.com_deviation_m[p])
        why, warn = [], []
        if beyond[p] > VIOLATION_SLACK:
            why.append(f"a link goes into the scene: {sites[p]}")
        if arrival > ARRIVAL_TOL:
            why.append(f"{worst['surface']} lands {arrival * 1e3:.1f} mm from its target at the phase's end "
                       f"(tolerance {ARRIVAL_TOL * 1e3:g} mm)")
        if deviation > REHEARSAL_COM_TOL:
            warn.append(f"the rehearsed CoM leaves the plan by {deviation * 1e3:.0f} mm (more than {REHEARSAL_COM_TOL * 1e3:g} mm)")
        passed = False if why else (None if warn else True)
        out.append(Check(passed, f"{arrival * 1e3:.1f} mm", "the rehearsal: " + "; ".join(why or warn) if why or warn else "",
                         {"depth_beyond_allowed_m": max(float(beyond[p]), 0.0), "arrival_error_m": arrival, "com_deviation_m": deviation}))
    return out


def _contact_joints(robot, results, p: int) -> tuple[list[int], list[int]]:
    """The joints carrying a surface in contact in phase p or landing at its end, and those next to them.

    Next to them: what they carry and the `stance_problem.NEIGHBOUR_LINKS` before them.
    """
    model = robot.model
    surfaces = {t.surface.name for r in results[p:p + 2] for t in r.stance.targets}
    carriers = {int(model.frames[robot.frame_id(s)].parentJoint) for s in surfaces}
    return sorted(carriers), sorted(neighbourhood(model, carriers) - carriers)
