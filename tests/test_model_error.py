"""A controller on a model that is not exact: the simulated robot 5 % heavier than the controller's.

Both scenarios, 3 s phases, the rehearsed reference (`mcwcm run`'s settings): the tracker in both
simulators and the MPC in MuJoCo complete every phase, without a fall and without a run of
failed QP ticks."""

import pytest

from mcwcm.controllers.pipeline.controller_spec import MPC, Tracking
from mcwcm.controllers.simulation.disturbances import Disturbances, ModelError
from mcwcm.controllers.simulation.simulator import MuJoCo, SimulationSpan, Welded
from mcwcm.robots.scenarios import scenario

pytestmark = pytest.mark.slow

HEAVIER = Disturbances(model=ModelError(mass_scale=1.05))


@pytest.fixture(scope="module", params=["wall-top", "chimney"])
def rehearsed(request):
    from mcwcm.controllers.pipeline.closed_loop import prepare, rehearsed_reference

    problem, plan = prepare(scenario(request.param), duration=3.0)
    return problem, plan, rehearsed_reference(problem, plan)


@pytest.mark.parametrize("simulator, controller", [(Welded(), Tracking()), (MuJoCo(), Tracking()), (MuJoCo(), MPC())],
                         ids=["pinocchio-tracking", "mujoco-tracking", "mujoco-mpc"])
def test_five_percent_heavier_completes(rehearsed, simulator, controller):
    if simulator.can_slip:
        pytest.importorskip("mujoco")
    from mcwcm.controllers.pipeline.closed_loop import ReferenceMode, run_closed_loop

    problem, plan, reference = rehearsed
    run = run_closed_loop(problem, plan, controller, simulator, ReferenceMode.REHEARSED, SimulationSpan(disturbances=HEAVIER),
                          rehearsed=reference)
    log, s = run.log, run.log.summary()
    assert log.stopped is None and log.fell is None, (log.stopped, log.fell)
    assert s["duration_s"] == pytest.approx(float(plan.durations.sum()))
    assert len(s["phases"]) == len(plan.durations)
    assert s["tracking_error_max_m"] < 0.02  # m: 2 cm at most from the tracked CoM in every phase
    if simulator.can_slip:
        assert max(p["slip_max_m"] for p in s["phases"]) < 0.01
    if controller == "mpc":
        assert not run.controller.mpc.failures
