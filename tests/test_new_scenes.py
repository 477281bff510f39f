"""Scenes nobody tuned, written from the docs alone: each completes welded and in MuJoCo.

A step up onto a 15 cm platform holding a narrow side rail (the shipped example), a step across a
gap with a hand on a wall, and a crouch under a low beam with a hand on a table (test fixtures), on
Talos; on G1, its step onto a platform holding a rail (the shipped example; G1's chimney is checked
stance by stance in test_g1.py, and its closed loop measured in docs/g1.md).
Each runs on `Experiment`'s defaults, as `mcwcm run FILE` does: every contact made within
`ARRIVAL_TOL` of its target, no stop, no fall, and MuJoCo's slip under 5 mm in every phase. The
check of the example is in test_check.py with the other shipped scenarios.
"""

from pathlib import Path

import numpy as np
import pytest

from mcwcm.controllers.pipeline import Experiment, MuJoCo
from mcwcm.controllers.simulation.log import ARRIVAL_TOL
from mcwcm.robots.robots import load_robot
from mcwcm.robots.scenarios import scenario
from mcwcm.robots.stance import COM_TOL

pytestmark = pytest.mark.slow  # each scene: IK, IPOPT, the rehearsal and two closed loops (about a minute)

ROOT = Path(__file__).resolve().parent.parent
SCENES = {"step-up": ROOT / "examples" / "scenarios" / "step_up_rail.yaml",
          "gap-step": ROOT / "tests" / "data" / "scenarios" / "gap_step.yaml",
          "crouch-beam": ROOT / "tests" / "data" / "scenarios" / "crouch_beam.yaml",
          "g1-step-up": ROOT / "examples" / "scenarios" / "g1_step_up_rail.yaml"}


@pytest.mark.parametrize("name", sorted(SCENES))
def test_a_new_scene_completes_welded_and_in_mujoco(name):
    pytest.importorskip("mujoco")
    welded = Experiment(scenario(str(SCENES[name])))
    assert welded.scenario.name == name
    prepared = welded.prepare()
    robot = prepared.problem.robot
    assert robot.name == welded.robot == welded.scenario.robot and prepared.problem.mass == load_robot(robot.name).mass
    for r in prepared.problem.results:  # every com_target met (the IK's tolerance, well inside 1 cm)
        if r.phase.com_target is not None:
            target = np.asarray(r.phase.com_target)
            assert np.linalg.norm(r.stance.com[: len(target)] - target) <= COM_TOL, r.phase.name
    landings = [a["position_error_m"] for a in prepared.rehearsed[1].arrivals]
    assert max(landings) < ARRIVAL_TOL, landings
    for experiment in (welded, Experiment(welded.scenario, simulator=MuJoCo())):
        result = experiment.run(prepared)
        assert result.completed and not result.fell and result.stopped is None, (experiment.simulator.name, result.stopped)
        assert result.landed, result.arrivals
        assert result.to_json()["robot"] == {"name": robot.name, "mass_kg": robot.mass}  # the report names whose run it was
        assert result.simulated_s == pytest.approx(result.planned_s)
        assert len(result.phases) == len(prepared.problem.phases)
        for p in result.phases:
            assert p.tracking_max_mm < 30.0, p  # mm: the reference is followed in every phase
            if experiment.simulator.can_slip:
                assert 0.0 <= p.slip_max_mm <= 5.0, p
