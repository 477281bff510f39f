"""Both scenarios in closed loop: through every phase, tracking the plan, contacts that neither
slip nor pull (the simulated constraint forces against the true friction pyramids, every step),
and the torque answer."""

import numpy as np
import pytest

from mcwcm.controllers.control.dynamics_terms import dynamics_terms
from mcwcm.controllers.pipeline.closed_loop import least_torque_ratio, run_closed_loop, torque_answer
from mcwcm.controllers.pipeline.controller_spec import Tracking
from mcwcm.controllers.planning.contact_model import ForceVariables
from mcwcm.controllers.simulation.log import TRACKING_ALARM
from mcwcm.controllers.simulation.simulator import LoopSetup, SimulationSpan
from mcwcm.controllers.simulation.welded import DT, SLIP_TOL, simulate

pytestmark = pytest.mark.slow  # closed loop in simulation

#: CoM tracking error allowed, metres (measured: wall top 16.8 mm, chimney 47.1 mm; the chimney's
#: stances hold several leg joints at their limits, and its hands swing at the arms' speed limits).
TRACKING_LIMIT = {"wall_top_run": 0.025, "chimney_run": 0.06}


@pytest.mark.parametrize("name", ["chimney_run", "wall_top_run"])
def test_closed_loop_runs_through_every_phase_without_slip(name, request):
    run = request.getfixturevalue(name)
    s = run.log.summary()
    assert s["stopped"] is None
    assert s["steps"] == round(run.plan.durations.sum() / DT)
    assert [p["name"] for p in s["phases"]] == run.log.phase_names  # every phase was run
    assert s["qp_failures"] == 0
    assert s["tracking_error_max_m"] < TRACKING_LIMIT[name]
    # no slip, no pull: every step's simulated contact wrench inside its surface's true cone
    assert s["violations"] == 0
    assert s["contact_margin_min"] >= -SLIP_TOL
    # every contact was made where its stance put it
    assert all(a["position_error"] < 0.01 for a in s["arrivals"])
    assert len(s["arrivals"]) == sum(len(run.controller.reference.swing_surfaces(k)) for k in range(len(run.plan.durations)))


def test_the_commanded_wrench_stays_in_the_true_wcm(wall_top_run):
    # the controller works with 0.9 μ, so its wrenches keep a margin in the true cone
    assert np.min(wall_top_run.log.wcm_margin) >= -1e-6


def test_torque_answer_lp_never_exceeds_the_controllers_own_split(chimney_run):
    answer = torque_answer(chimney_run, every=200)
    assert [a["phase"] for a in answer] == chimney_run.log.phase_names
    for a in answer:
        assert 0.0 < a["least_ratio_max"] <= a["torque_ratio_max"] * (1 + 1e-6), a
    # hanging by the hands, Talos's wrists (3 N m) cannot carry it whatever the split
    assert answer[-1]["least_ratio_max"] > 10.0


def test_least_torque_ratio_is_the_lp_optimum(chimney_run):
    """At a logged state the LP's split beats (or ties) the controller's, and scaling every
    limit up by the ratio makes the controller's own torques fit, so the LP bound is tight."""
    log, ctl = chimney_run.log, chimney_run.controller
    i = len(log.times) // 2
    k = int(log.phase[i])
    terms = dynamics_terms(ctl.robot, log.q[i], log.v[i], ctl.reference.contacts[k])
    cs = chimney_run.problem.results[k].contact_set
    ratio = least_torque_ratio(ctl.robot, terms, log.qdd[i], cs)
    assert 0.0 < ratio <= log.torque_ratio[i] * (1 + 1e-6)


def test_torque_limited_controller_keeps_the_motors_within_limits(wall_top_problem):
    problem, plan = wall_top_problem
    run = run_closed_loop(problem, plan, Tracking(ForceVariables(torque_limits=True)), span=SimulationSpan(duration=0.5))
    assert run.log.stopped is None and run.log.solved.all()
    assert run.log.torque_ratio.max() <= 1.0 + 1e-4


def test_a_diverging_run_stops_and_says_why(chimney_problem):
    """Torques a hundred times too large: the run must stop with a reason, not raise."""
    from mcwcm.controllers.control.controller import WholeBodyController
    from mcwcm.controllers.control.motion_reference import MotionReference

    problem, plan = chimney_problem
    robot = problem.results[0].stance.robot
    reference = MotionReference(robot, [r.stance for r in problem.results], plan)
    ctl = WholeBodyController(robot, reference, [r.contact_set for r in problem.results])
    tick = ctl.tick

    class Wild:
        def tick(self, t, q, v):
            cmd = tick(t, q, v)
            object.__setattr__(cmd, "tau", 100.0 * cmd.tau + 500.0)
            return cmd

    log = simulate(LoopSetup(robot, Wild(), reference, [r.contact_set for r in problem.results]), SimulationSpan(duration=1.0))
    assert log.stopped is not None and "diverged" in log.stopped[1]
    summary = log.summary()
    assert summary["stopped"]["time"] < 1.0
    # where it began: the first step whose CoM left its reference by TRACKING_ALARM (none here: the
    # speed blows up first), never after the stop
    off = np.flatnonzero(log.tracking_error > TRACKING_ALARM)
    onset = summary["onset"]
    assert (onset is None) == (off.size == 0)
    assert onset is None or (onset["time"] == log.times[off[0]] <= summary["stopped"]["time"])


def test_the_onset_is_the_first_step_out_of_the_wcm_or_off_the_reference():
    """A synthetic log: tracking fine throughout, the commanded wrench leaves the WCM at step 30 of
    phase 1, the tracking error passes the alarm at step 50; the onset is step 30."""
    from mcwcm.controllers.simulation.log import MARGIN_ALARM, SimulationLog

    log = SimulationLog(phase_names=["1: a", "2: b"])
    log.times = np.arange(100) * 1e-3
    log.phase = np.repeat([0, 1], 50)[:100]
    log.com = np.zeros((100, 3))
    log.com_reference = np.zeros((100, 3))
    log.com_reference[60:, 0] = 2 * TRACKING_ALARM
    log.wcm_margin = np.full(100, 0.05)
    log.wcm_margin[80] = -0.5 * MARGIN_ALARM  # within the alarm: not trouble
    log.solved = np.ones(100, dtype=bool)
    log.solved[10] = False
    log.wcm_margin[10] = -1.0  # a failed tick's fallback command: counted as a QP failure, not here
    assert log.onset() == {"time": log.times[60], "phase": 1, "phase_name": "2: b",
                           "reason": f"the CoM was {2e3 * TRACKING_ALARM:.0f} mm from its reference (more than 100 mm)"}
    log.wcm_margin[30] = -0.02
    assert log.onset()["time"] == log.times[30] and log.onset()["phase_name"] == "1: a"
    assert log.onset()["reason"] == "the commanded wrench left the phase's WCM by 0.02 x weight"
    log.com_reference[:] = 0.0
    log.wcm_margin[:] = np.inf  # no rows: nothing to leave
    assert log.onset() is None


def test_a_bad_state_is_a_clear_error(chimney_run):
    import mcwcm

    ctl, log = chimney_run.controller, chimney_run.log
    q, v = log.q[0].copy(), log.v[0].copy()
    q[10] = np.nan
    with pytest.raises(mcwcm.InvalidConfiguration, match="non-finite"):
        ctl.tick(0.0, q, v)
    with pytest.raises(mcwcm.InvalidConfiguration, match="shape"):
        ctl.tick(0.0, log.q[0], v[:-1])
    with pytest.raises(mcwcm.InvalidArgument, match="contact_model"):
        type(ctl)(ctl.robot, ctl.reference, [r.contact_set for r in chimney_run.problem.results], contact_model="tsid")
