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

import numpy as np

from mcwcm.exceptions import InvalidArgument, SolverError

from ..control.controller import WholeBodyController
from ..control.motion_reference import MotionReference
from ..control.tasks import TaskSettings
from ..control.torques import ContactPoints, point_jacobians
from ..peers.tsid_controller import TSIDController
from ..planning.contact_model import WCM_ROWS, ContactModel
from ..planning.plan import Plan
from ..planning.receding_horizon import HorizonSettings, MPCOptions
from ..simulation.welded import SimulationLog, simulate
from .scenario_plan import PlanningProblem

#: The LP of `torque_answer` runs at every this many control ticks (50 ms).
TORQUE_SAMPLE_EVERY = 50
#: The references a closed loop can track: the plan with interpolated posture and straight swings
#: (`MotionReference`), or a rehearsal of it that keeps out of the scene (`RehearsedReference`).
REFERENCES = ("direct", "rehearsed")
#: The tasks for tracking a rehearsal: its posture is a whole-body motion that meets the contacts,
#: the limits and the scene, so it is tracked as firmly as the base (weight 1, 10 rad/s), where the
#: direct reference's posture, a mere interpolation between stances, only breaks ties (0.01). Each
#: contact is held to where its phase found it (`TaskSettings.contact_gains`), and the CoM and the
#: posture have integral action (`integral_action`: a model error must not stop the run).
REHEARSED_TASKS = TaskSettings(posture_gains=(100.0, 20.0), contact_gains=(100.0, 20.0), integral_gains=(200.0, 200.0),
                               weights=(("com", 100.0), ("angular_momentum", 1.0), ("posture", 1.0), ("base", 1.0),
                                        ("swing", 10.0)))


@dataclass(frozen=True, eq=False)
class ClosedLoopRun:
    """One simulated run.

    Attributes:
        scenario: The scenario's name.
        formulation: The controller's `ContactModel`, or None for TSID itself (`TSIDController`).
        problem, plan: What was tracked (`PlanningProblem`, `Plan`).
        controller: The `WholeBodyController` (or `TSIDController`).
        log: The `SimulationLog`.
        wall_s: Seconds the simulation took.
        rehearsal: The `Rehearsal` the controller tracked (None: the direct reference).
    """

    scenario: str
    formulation: ContactModel | None
    problem: PlanningProblem
    plan: Plan
    controller: WholeBodyController | TSIDController
    log: SimulationLog
    wall_s: float
    rehearsal: object = None

    @property
    def label(self) -> str:
        """E.g. ``"wcm"``, ``"forces"``, ``"forces + torque limits"``, ``"tsid"``."""
        return "tsid" if self.formulation is None else self.formulation.label


def prepare(name: str, knots: int = 20, log=None, with_visuals: bool = False, duration: float | None = None):
    """The scenario's planning problem and its CoM plan: (problem, plan).

    `duration`: each phase's seconds, where the scenario does not give its own (None: the
    default, `scenario_plan.PHASE_DURATION`).
    """
    from ..planning.com_planner import PlannerOptions
    from .scenario_plan import PHASE_DURATION, planning_problem

    problem = planning_problem(name, PHASE_DURATION if duration is None else duration, with_visuals=with_visuals)
    plan = problem.planner(PlannerOptions(knots_per_phase=knots)).solve(log=log)
    return problem, plan


#: What gives the whole-body QP its CoM: the tracked reference, or a receding-horizon re-plan of it.
CONTROLLERS = ("tracking", "mpc")
#: The closed-loop simulators: welded contacts in Pinocchio, or MuJoCo's own contact and friction.
SIMULATORS = ("pinocchio", "mujoco")


def rehearsed_reference(problem, plan, log=None):
    """The plan rehearsed (`control.rehearsal`): (`RehearsedReference`, `Rehearsal`).

    IK stances at every knot give the posture (`knot_stances`, 3-20 s on Talos), and the rehearsal
    runs the motion on a kinematic robot that keeps out of the scene (about 1 s per simulated 2 s).
    """
    from ..control.rehearsal import KnotPostures, RehearsedReference, knot_stances, rehearse

    say = log or (lambda line: None)
    robot, stances = problem.robot, [r.stance for r in problem.results]
    say(f"rehearsing: IK stances at the plan's {len(plan.times)} knots, then the motion kept out of the scene")
    knots = knot_stances(robot, problem.scene, [r.phase for r in problem.results], stances, plan)
    rehearsal = rehearse(robot, problem.scene, stances, plan, KnotPostures(plan, knots))
    return RehearsedReference(robot, stances, plan, rehearsal), rehearsal


def run_closed_loop(problem, plan, contact_model: ContactModel | None = WCM_ROWS, progress=None,
                    duration: float | None = None, simulator: str = "pinocchio", motor_limits: bool = False,
                    cone: str = "elliptic", friction_scale: float = 1.0, reference: str = "direct",
                    log=None, disturbances=None, controller: str = "tracking", mpc_model: ContactModel = WCM_ROWS,
                    mpc_settings=None, start=None, rehearsed=None) -> ClosedLoopRun:
    """Simulate a controller along `plan` from the first stance.

    Args:
        problem: The `PlanningProblem`.
        plan: The `Plan` to track.
        contact_model: `WCMRows` or `ForceVariables` (`WholeBodyController`; with
            ``torque_limits=True`` the force-variable controller keeps its torques within the
            URDF's limits), or None: TSID itself (`peers.TSIDController`; needs TSID's environment).
        progress: Called with the fraction done.
        duration: Seconds (default: the whole plan).
        simulator: ``"pinocchio"`` (`simulation.welded.simulate`) or ``"mujoco"``
            (`simulation.mujoco_sim.simulate_mujoco`).
        motor_limits: The simulated motors saturate at the URDF's efforts (the controller is not
            told: see `ForceVariables.torque_limits` for one that plans within them).
        cone: MuJoCo's friction cone (`mujoco_model`).
        friction_scale: MuJoCo's μ times this.
        reference: ``"direct"`` (`MotionReference`, the controller's default tasks) or
            ``"rehearsed"`` (`rehearsed_reference`, tracked with `REHEARSED_TASKS`).
        log: Called with progress lines (the rehearsal's).
        disturbances: `simulation.disturbances.Disturbances` (pushes, model error, noise, delay)
            for the simulated world; None: none.
        controller: ``"tracking"`` (the reference's CoM) or ``"mpc"`` (re-planned every 40 ms by
            the receding-horizon planner, `planning.receding_horizon`).
        mpc_model: The MPC's contacts: `WCMRows` or `ForceVariables` (the baseline).
        mpc_settings: Its `HorizonSettings` (None: the defaults).
        start: None, or (t, q, v): the simulation starts from this state at t (`simulate`).
        rehearsed: (`RehearsedReference`, `Rehearsal`) already made for this plan (a sweep
            reuses one; None: rehearsed here when `reference` is ``"rehearsed"``).

    Raises:
        InvalidArgument: An unknown simulator or reference, or an option the simulator does not have.
    """
    if simulator not in SIMULATORS:
        raise InvalidArgument(f"simulator must be one of {list(SIMULATORS)}, got {simulator!r}")
    if simulator == "pinocchio" and (cone != "elliptic" or friction_scale != 1.0):
        raise InvalidArgument("cone and friction_scale are MuJoCo's: use simulator='mujoco'")
    if reference not in REFERENCES:
        raise InvalidArgument(f"reference must be one of {list(REFERENCES)}, got {reference!r}")
    if controller not in CONTROLLERS:
        raise InvalidArgument(f"controller must be one of {list(CONTROLLERS)}, got {controller!r}")
    if controller == "mpc" and contact_model is None:
        raise InvalidArgument("the MPC feeds this project's whole-body QP: use contact_model WCMRows() or ForceVariables()")
    robot = problem.robot
    stances = [r.stance for r in problem.results]
    contact_sets = [r.contact_set for r in problem.results]
    rehearsal, settings = None, None
    if reference == "rehearsed":
        tracked, rehearsal = rehearsed if rehearsed is not None else rehearsed_reference(problem, plan, log)
        settings = REHEARSED_TASKS
    else:
        tracked = MotionReference(robot, stances, plan)
    mpc = MPCOptions(mpc_model, mpc_settings or HorizonSettings()) if controller == "mpc" else None
    if contact_model is None:
        controller = TSIDController(robot, tracked, contact_sets, settings=settings)
    else:
        controller = WholeBodyController(robot, tracked, contact_sets, contact_model, settings=settings, mpc=mpc)
    t = time.perf_counter()
    try:
        names = [p.name for p in problem.phases]
        if simulator == "mujoco":
            from ..simulation.mujoco_sim import simulate_mujoco

            sim_log = simulate_mujoco(robot, controller, tracked, contact_sets, problem.scene, problem.wcms, names,
                                      duration, progress, torque_limits_on=motor_limits, cone=cone,
                                      friction_scale=friction_scale, disturbances=disturbances, start=start)
        else:
            sim_log = simulate(robot, controller, tracked, contact_sets, problem.wcms, names, duration, progress,
                               motor_limits=motor_limits, disturbances=disturbances, start=start)
    finally:
        if contact_model is None:
            controller.close()
    return ClosedLoopRun(problem.name, contact_model, problem, plan, controller, sim_log, time.perf_counter() - t, rehearsal)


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
    Jj = J[:, 6:].T
    A_ub = np.vstack([np.hstack([-F, np.zeros((F.shape[0], 1))]),
                      np.hstack([-Jj, -limits[:, None]]), np.hstack([Jj, -limits[:, None]])])
    b_ub = np.concatenate([np.zeros(F.shape[0]), -tau0[6:], tau0[6:]])
    A_eq = np.hstack([J[:, :6].T, np.zeros((6, 1))])
    c = np.zeros(n3 + 1)
    c[-1] = 1.0
    for method in ("highs-ds", "highs-ipm"):  # the dual simplex, and when it reports trouble, the interior point
        res = linprog(c, A_ub=A_ub, b_ub=b_ub, A_eq=A_eq, b_eq=tau0[:6], bounds=[(None, None)] * n3 + [(0, None)],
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
