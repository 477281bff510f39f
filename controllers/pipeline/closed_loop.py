"""A scenario from plan to closed-loop whole-body control, and what its motors would have to do.

`prepare("wall-top")` solves the scenario's stances and plans its CoM; `run_closed_loop(...)`
simulates a controller along that plan; `torque_answer(...)` answers the paper's open question
for the motion: per phase, the largest |τ_i| / τ_i,max with the controller's forces (least total
squared force), and the smallest largest ratio any force split inside the pyramids could give
for the same accelerations (an LP at sampled ticks). A ratio above 1 under the LP means no split
of the contact forces lets the motors make that motion.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from enum import Enum

import numpy as np

from mcwcm.exceptions import InvalidArgument, SolverError
from mcwcm.robots.configuration import BASE_NV, base_columns, base_rows, joint_columns, joint_rows
from mcwcm.robots.scenarios import Scenario

from ..control.controller import WholeBodyController
from ..control.motion_reference import MotionReference
from ..control.tasks import TaskSettings
from ..control.torques import ContactPoints, point_jacobians
from ..peers.tsid_controller import TSIDController
from ..planning.plan import Plan
from ..simulation.log import SimulationLog
from ..simulation.simulator import LoopSetup, SimulationSpan, Simulator, Welded
from .controller_spec import MPC, Tracking, TSIDPeer
from .scenario_plan import PlanningProblem

#: The LP of `torque_answer` runs at every this many control ticks (50 ms).
TORQUE_SAMPLE_EVERY = 50
#: The tasks for tracking a rehearsal: its posture is a whole-body motion that meets the contacts,
#: the limits and the scene, so it is tracked as firmly as the base (weight 1, 10 rad/s), where the
#: direct reference's posture, a mere interpolation between stances, only breaks ties (0.01). Each
#: contact is held to where its phase found it (`TaskSettings.contact_gains`), and the CoM and the
#: posture have integral action (`integral_action`: a model error must not stop the run).
REHEARSED_TASKS = TaskSettings(posture_gains=(100.0, 20.0), contact_gains=(100.0, 20.0), integral_gains=(200.0, 200.0),
                               weights=(("com", 100.0), ("angular_momentum", 1.0), ("posture", 1.0), ("base", 1.0),
                                        ("swing", 10.0)))
#: What `run_closed_loop` runs unless told otherwise: the WCM controller tracking the plan, welded.
DEFAULT_CONTROLLER, DEFAULT_SIMULATOR = Tracking(), Welded()


class ReferenceMode(Enum):
    """What a closed loop tracks: the plan as it is, or the plan rehearsed out of the scene first."""

    #: The plan with interpolated posture and straight swings (`MotionReference`), tracked with
    #: the controller's default tasks.
    DIRECT = "direct"
    #: A rehearsal of the plan that keeps out of the scene (`rehearsed_reference`), tracked with
    #: `REHEARSED_TASKS`.
    REHEARSED = "rehearsed"


@dataclass(frozen=True, eq=False)
class ClosedLoopRun:
    """One simulated run.

    Attributes:
        scenario: The scenario's name.
        choice: What ran: `Tracking`, `MPC` or `TSIDPeer` (`controller_spec`).
        simulator: Where: `Welded` or `MuJoCo` (`simulation.simulator`).
        problem, plan: What was tracked (`PlanningProblem`, `Plan`).
        controller: The `WholeBodyController` (or `TSIDController`).
        log: The `SimulationLog`.
        wall_s: Seconds the simulation took.
        rehearsal: The `Rehearsal` the controller tracked (None: the direct reference).
    """

    scenario: str
    choice: Tracking | MPC | TSIDPeer
    simulator: Simulator
    problem: PlanningProblem
    plan: Plan
    controller: WholeBodyController | TSIDController
    log: SimulationLog
    wall_s: float
    rehearsal: object = None

    @property
    def label(self) -> str:
        """E.g. ``"wcm"``, ``"forces"``, ``"forces + torque limits"``, ``"tsid"``."""
        if isinstance(self.choice, TSIDPeer):
            return self.choice.name
        return self.choice.contact_model.label


def prepare(scenario: Scenario, knots: int = 20, log=None, with_visuals: bool = False, duration: float | None = None,
            robot: str | None = None):
    """The scenario's planning problem and its CoM plan: (problem, plan).

    `duration`: each phase's seconds, where the scenario does not give its own (None: the
    default, `scenario_plan.PHASE_DURATION`); `robot`: the robot's name.
    """
    from .scenario_plan import PHASE_DURATION, planning_problem

    problem = planning_problem(scenario, PHASE_DURATION if duration is None else duration, with_visuals, robot)
    return problem, solve_plan(problem, knots, log)


def solve_plan(problem, knots: int = 20, log=None):
    """The `PlanningProblem`'s CoM `Plan`, `knots` intervals per phase (raises SolverError if IPOPT finds none)."""
    from ..planning.com_planner import PlannerOptions

    return problem.planner(PlannerOptions(knots_per_phase=knots)).solve(log=log)


def rehearse_plan(problem, plan):
    """The knots' IK stances (`knot_stances`, as `KnotReach`es) and the `Rehearsal` they pose.

    Raises:
        UnreachableStance: No stance meets a knot's contacts.
    """
    from ..control.rehearsal import KnotPostures, knot_stances, rehearse

    robot, stances = problem.robot, [r.stance for r in problem.results]
    knots = knot_stances(robot, problem.scene, [r.phase for r in problem.results], stances, plan)
    return knots, rehearse(robot, problem.scene, stances, plan, KnotPostures(plan, knots))


def rehearsed_reference(problem, plan, log=None):
    """The plan rehearsed (`control.rehearsal`): (`RehearsedReference`, `Rehearsal`).

    IK stances at every knot give the posture (`knot_stances`, 3-20 s on Talos), and the rehearsal
    runs the motion on a kinematic robot that keeps out of the scene (about 1 s per simulated 2 s).
    """
    from ..control.rehearsal import RehearsedReference

    say = log or (lambda line: None)
    say(f"rehearsing: IK stances at the plan's {len(plan.times)} knots, then the motion kept out of the scene")
    _, rehearsal = rehearse_plan(problem, plan)
    return RehearsedReference(problem.robot, [r.stance for r in problem.results], plan, rehearsal), rehearsal


def run_closed_loop(problem, plan, controller: Tracking | MPC | TSIDPeer = DEFAULT_CONTROLLER,
                    simulator: Simulator = DEFAULT_SIMULATOR, reference: ReferenceMode = ReferenceMode.DIRECT,
                    span: SimulationSpan | None = None, progress=None, log=None, rehearsed=None) -> ClosedLoopRun:
    """Simulate a controller along `plan` from the first stance (or `span.start`).

    Args:
        problem: The `PlanningProblem`.
        plan: The `Plan` to track.
        controller: `Tracking` (the reference's CoM), `MPC` (re-planned by the receding-horizon
            planner) or `TSIDPeer` (TSID itself; needs TSID's environment), each with its contacts.
        simulator: `Welded` or `MuJoCo`, each with its settings (`simulation.simulator`).
        reference: What is tracked (`ReferenceMode`).
        span: How long, from which state, under which disturbances (None: the whole plan from
            rest, undisturbed).
        progress: Called with the fraction done.
        log: Called with progress lines (the rehearsal's).
        rehearsed: (`RehearsedReference`, `Rehearsal`) already made for this plan (a sweep
            reuses one; None: rehearsed here when `reference` is `ReferenceMode.REHEARSED`).

    Raises:
        InvalidArgument: A controller, simulator or reference that is not one of their values.
    """
    if not isinstance(controller, (Tracking, MPC, TSIDPeer)):
        raise InvalidArgument(f"controller must be Tracking, MPC or TSIDPeer, got {controller!r}")
    if not isinstance(simulator, Simulator):
        raise InvalidArgument(f"simulator must be Welded or MuJoCo, got {simulator!r}")
    if not isinstance(reference, ReferenceMode):
        raise InvalidArgument(f"reference must be a ReferenceMode, got {reference!r}")
    robot = problem.robot
    stances = [r.stance for r in problem.results]
    contact_sets = [r.contact_set for r in problem.results]
    rehearsal, settings = None, None
    if reference is ReferenceMode.REHEARSED:
        tracked, rehearsal = rehearsed if rehearsed is not None else rehearsed_reference(problem, plan, log)
        settings = REHEARSED_TASKS
    else:
        tracked = MotionReference(robot, stances, plan)
    built = controller.build(robot, tracked, contact_sets, settings)
    t = time.perf_counter()
    try:
        loop = LoopSetup(robot, built, tracked, contact_sets, problem.scene, problem.wcms, [p.name for p in problem.phases])
        sim_log = simulator.simulate(loop, span or SimulationSpan(), progress)
    finally:
        if isinstance(controller, TSIDPeer):
            built.close()
    return ClosedLoopRun(problem.name, controller, simulator, problem, plan, built, sim_log, time.perf_counter() - t, rehearsal)


def least_torque_ratio(robot, terms, qdd: np.ndarray, contact_set, points: ContactPoints | None = None) -> float:
    """The smallest max_i |τ_i| / τ_i,max over every force split inside the pyramids, for q̈.

    An LP (HiGHS): minimise s over the contact forces f (stacked) and s with the base's
    Newton-Euler rows M_b q̈ + h_b = J_bᵀ f, every pyramid face a · f_i >= 0, and
    |M_j q̈ + h_j - J_jᵀ f| <= s τ_max. inf when no split balances the base at all.
    """
    import pinocchio as pin
    from scipy.optimize import linprog

    from ..control.force_distribution import stacked_pyramid_faces
    from ..control.torques import torque_limits

    model, data = robot.model, robot.data
    weight = robot.weight
    tau0 = np.asarray(pin.rnea(model, data, terms.q, terms.v, qdd))  # with no contact forces
    # forces in units of the weight, so that every column of the LP is of one scale
    J = weight * point_jacobians(terms, points or ContactPoints(contact_set))  # Shape (3n, nv)
    n3 = J.shape[0]
    limits = torque_limits(robot)
    F = stacked_pyramid_faces(contact_set)[0]
    # τ_j = tau0_j - J_jᵀ f; |τ_j| <= s τmax_j as two rows each: ±(tau0_j - J_jᵀ f) - s τmax_j <= 0
    Jj = joint_columns(J).T
    A_ub = np.vstack([np.hstack([-F, np.zeros((F.shape[0], 1))]),
                      np.hstack([-Jj, -limits[:, None]]), np.hstack([Jj, -limits[:, None]])])
    b_ub = np.concatenate([np.zeros(F.shape[0]), -joint_rows(tau0), joint_rows(tau0)])
    A_eq = np.hstack([base_columns(J).T, np.zeros((BASE_NV, 1))])
    c = np.zeros(n3 + 1)
    c[-1] = 1.0
    for method in ("highs-ds", "highs-ipm"):  # the dual simplex, and when it reports trouble, the interior point
        res = linprog(c, A_ub=A_ub, b_ub=b_ub, A_eq=A_eq, b_eq=base_rows(tau0), bounds=[(None, None)] * n3 + [(0, None)],
                      method=method)
        if res.status in (0, 2):
            break
    if res.status == 0:
        return float(res.x[-1])
    if res.status == 2:  # infeasible: no split balances the base
        return float("inf")
    raise SolverError(f"the torque LP failed: HiGHS status {res.status} ({res.message})", solver="highs", status=res.status)


def torque_answer(run: ClosedLoopRun, every: int = TORQUE_SAMPLE_EVERY) -> list[dict]:
    """Per phase of a run: the largest torque ratio with its forces, and the LP's least one.

    The LP replays the logged states (every `every` ticks), so it asks about the motion that
    was simulated: its accelerations fixed, only the force split free.
    """
    from ..control.dynamics_terms import dynamics_terms

    log, robot = run.log, run.problem.robot
    ctl = run.controller
    out = []
    for k, name in enumerate(log.phase_names):
        sel = np.flatnonzero(log.phase == k)
        if not sel.size:
            continue
        ratios = log.torque_ratios_max[sel].max(axis=0)
        j = int(np.argmax(ratios))
        cs = run.problem.results[k].contact_set
        points = ContactPoints(cs)
        least = []
        for i in sel[::every]:
            q, v, qdd = log.states[i]
            terms = dynamics_terms(robot, q, v, ctl.reference.contacts[k])
            least.append(least_torque_ratio(robot, terms, qdd, cs, points))
        out.append({"phase": name, "torque_ratio_max": float(ratios[j]), "joint": log.joint_names[j],
                    "least_ratio_max": float(max(least)), "samples": len(least)})
    return out
