"""The scenarios as `mcwcm run` runs them (3 s phases, the rehearsed reference), in MuJoCo and on a model that is not exact.

Each scenario is prepared once for this module (stances, plan, rehearsal: minutes), and every run
here starts from that preparation:
- undisturbed in MuJoCo, both scenarios complete with no fall and under 5 mm of slip per phase
  (what `mcwcm run NAME --simulator mujoco` prints: `ExperimentResult.to_json()` is its report);
- the simulated robot 5 % heavier than the controller's: the tracker in both simulators and the
  MPC in MuJoCo (the chimney) complete every phase, without a fall and without a run of failed QP
  ticks.
"""

import pytest

from mcwcm.controllers.pipeline import Experiment
from mcwcm.controllers.pipeline.controller_spec import MPC, Tracking
from mcwcm.controllers.pipeline.run_report import run_table
from mcwcm.controllers.simulation.disturbances import Disturbances, ModelError
from mcwcm.controllers.simulation.simulator import MuJoCo, Welded
from mcwcm.robots.scenarios import scenario

pytestmark = pytest.mark.slow

HEAVIER = Disturbances(model=ModelError(mass_scale=1.05))


@pytest.fixture(scope="module")
def prepared():
    """``prepared(name)``: the scenario's `Experiment` (as `mcwcm run` makes it) and its `Prepared` motion,
    made once per module whichever test asks first (a parametrised fixture would be made again
    whenever the order of the tests changes its parameter)."""
    made = {}

    def get(name: str):
        if name not in made:
            experiment = Experiment(scenario(name))
            made[name] = (experiment, experiment.prepare())
        return made[name]

    return get


@pytest.mark.parametrize("name, phases", [("wall-top", 6), ("chimney", 3)])
def test_both_scenarios_complete_in_mujoco_without_a_fall_or_slip(prepared, name, phases):
    pytest.importorskip("mujoco")
    base, motion = prepared(name)
    experiment = Experiment(base.scenario, simulator=MuJoCo())
    result = experiment.run(motion)
    report = result.to_json()
    assert report["completed"] and not report["fell"] and report["stopped"] is None, report["stopped"]
    assert report["simulator"] == "mujoco" and report["cone"] == "elliptic" and report["reference"] == "rehearsed"
    assert len(report["phases"]) == phases and report["simulated_s"] == pytest.approx(3.0 * phases)
    for p in report["phases"]:
        assert {"name", "tracking_max_mm", "plan_deviation_max_mm", "contact_margin_min", "slip_max_mm", "qp_failures"} <= set(p)
        assert 0.0 <= p["slip_max_mm"] < 5.0, p  # under 5 mm per phase
        assert p["tracking_max_mm"] < 10.0, p
    rehearsal = report["rehearsal"]
    assert rehearsal["softened_ticks"] == 0 and max(a["position_error_mm"] for a in rehearsal["arrivals"]) < 10.0
    assert f"{base.scenario.name} in mujoco" in run_table(report)
    assert report["experiment"]["simulator"]["kind"] == "mujoco"


@pytest.mark.parametrize("name, simulator, controller", [
    ("wall-top", Welded(), Tracking()), ("chimney", Welded(), Tracking()),
    ("wall-top", MuJoCo(), Tracking()), ("chimney", MuJoCo(), Tracking()), ("chimney", MuJoCo(), MPC()),
], ids=["wall-top-pinocchio-tracking", "chimney-pinocchio-tracking", "wall-top-mujoco-tracking",
                               "chimney-mujoco-tracking", "chimney-mujoco-mpc"])
def test_five_percent_heavier_completes(prepared, name, simulator, controller):
    if simulator.can_slip:
        pytest.importorskip("mujoco")
    base, motion = prepared(name)
    result = Experiment(base.scenario, controller=controller, simulator=simulator, disturbances=HEAVIER).run(motion)
    run, plan = result.run, motion.plan
    log, s = run.log, run.log.summary()
    assert log.stopped is None and log.fell is None, (log.stopped, log.fell)
    assert s["duration_s"] == pytest.approx(float(plan.durations.sum()))
    assert len(s["phases"]) == len(plan.durations)
    assert s["tracking_error_max_m"] < 0.02  # m: 2 cm at most from the tracked CoM in every phase
    if simulator.can_slip:
        assert max(p["slip_max_m"] for p in s["phases"]) < 0.01
    if isinstance(controller, MPC):
        assert not run.controller.mpc.failures
        assert result.timings.mpc is not None and result.timings.mpc.failed == 0
