"""The experiment as one value: built with one-line errors naming the field, pickled, read from and written to files."""

from __future__ import annotations

import dataclasses
import pickle
from pathlib import Path

import pytest

from mcwcm.controllers.pipeline import (
    MPC,
    Disturbances,
    Experiment,
    FrictionCone,
    ModelError,
    MuJoCo,
    Push,
    ReferenceMode,
    Sensing,
    Tracking,
    TSIDPeer,
    Welded,
    load_experiment,
    save_experiment,
)
from mcwcm.controllers.pipeline.experiment_file import experiment_from_document
from mcwcm.controllers.planning.contact_model import FORCE_VARIABLES, ForceVariables, WCMRows
from mcwcm.exceptions import ConfigError, InvalidArgument
from mcwcm.robots.scenarios import scenario

SCENARIO_FILE = str(Path(__file__).resolve().parent.parent / "examples" / "scenarios" / "lean_on_table.yaml")


@pytest.fixture(scope="module")
def wall_top():
    return scenario("wall-top")


def _custom(chosen):
    return Experiment(chosen, controller=MPC(horizon_model=FORCE_VARIABLES), simulator=MuJoCo(FrictionCone.PYRAMIDAL, 0.8),
                      reference=ReferenceMode.DIRECT, phase_duration=2.5, knots=12,
                      disturbances=Disturbances((Push(4.0, (0.0, 100.0, 0.0), 0.1),), ModelError(mass_scale=1.05),
                                                Sensing(1e-4, 1e-3, 0.002, seed=3)))


def test_defaults_are_the_run_command_s(wall_top):
    e = Experiment(wall_top)
    assert isinstance(e.controller, Tracking) and e.controller.contact_model.name == "wcm"
    assert e.simulator == Welded() and e.reference is ReferenceMode.REHEARSED and e.disturbances.none
    assert (e.robot, e.phase_duration, e.knots) == ("talos", 3.0, 20)


@pytest.mark.parametrize("change, field", [
    ({"scenario": "wall-top"}, "experiment.scenario"),
    ({"robot": "atlas"}, "experiment.robot"),
    ({"controller": "mpc"}, "experiment.controller"),
    ({"simulator": "mujoco"}, "experiment.simulator"),
    ({"reference": "direct"}, "experiment.reference"),
    ({"disturbances": None}, "experiment.disturbances"),
    ({"phase_duration": 0.01}, "experiment.phase_duration must be 0.2 to 20 s"),
    ({"phase_duration": float("nan")}, "experiment.phase_duration"),
    ({"knots": 1}, "experiment.knots"),
    ({"knots": 20.0}, "experiment.knots"),
])
def test_a_bad_field_is_one_error_naming_it(wall_top, change, field):
    with pytest.raises(InvalidArgument, match=field.replace(".", r"\.")) as info:
        dataclasses.replace(Experiment(wall_top), **change)
    assert "\n" not in str(info.value)


def test_settings_a_part_does_not_have_cannot_be_built():
    with pytest.raises(InvalidArgument, match="friction_scale"):
        MuJoCo(friction_scale=0.0)
    with pytest.raises(InvalidArgument, match="cone"):
        MuJoCo(cone="elliptic")
    with pytest.raises(InvalidArgument, match="motor_limits"):
        Welded(motor_limits="yes")
    with pytest.raises(InvalidArgument, match="horizon_model"):
        MPC(horizon_model=ForceVariables(torque_limits=True))
    with pytest.raises(InvalidArgument, match="contact model"):
        Tracking("wcm")
    with pytest.raises(InvalidArgument, match="drives the motors"):
        Tracking(WCMRows(torques=False))


def test_an_experiment_pickles_as_it_is(wall_top):
    e = _custom(wall_top)
    again = pickle.loads(pickle.dumps(e))
    assert again.to_json() == e.to_json() and again.controller == e.controller and again.simulator == e.simulator
    from_file = Experiment(scenario(SCENARIO_FILE))  # a scenario file's scenario too
    assert pickle.loads(pickle.dumps(from_file)).scenario.phases() == from_file.scenario.phases()


@pytest.mark.parametrize("suffix", [".yaml", ".json"])
def test_a_file_reads_back_as_the_same_experiment(tmp_path, wall_top, suffix):
    for e in (Experiment(wall_top), _custom(wall_top), Experiment(scenario(SCENARIO_FILE), controller=TSIDPeer()),
              Experiment(wall_top, controller=Tracking(ForceVariables(torque_limits=True)), simulator=Welded(True))):
        path = tmp_path / f"experiment{suffix}"
        save_experiment(e, path)
        back = load_experiment(path)
        assert back.to_json() == e.to_json()
        assert (back.controller, back.simulator, back.disturbances, back.reference) == (e.controller, e.simulator, e.disturbances,
                                                                                       e.reference)


def test_a_short_file_takes_the_defaults(tmp_path):
    path = tmp_path / "run.yaml"
    path.write_text("scenario: chimney\ncontroller: mpc\nsimulator: mujoco\n")
    e = load_experiment(path)
    assert isinstance(e.controller, MPC) and e.simulator == MuJoCo() and e.scenario.name == "chimney"
    assert e.reference is ReferenceMode.REHEARSED and e.phase_duration == 3.0


@pytest.mark.parametrize("doc, message", [
    ({}, "needs a scenario"),
    ({"scenario": "nowhere"}, "scenario must be one of"),
    ({"scenario": "chimney", "speed": 2}, "unknown key 'speed'"),
    ({"scenario": "chimney", "controller": "pid"}, "controller: controller must be one of"),
    ({"scenario": "chimney", "controller": {"kind": "tracking", "horizon": "forces"}}, "the MPC's"),
    ({"scenario": "chimney", "controller": {"kind": "tsid", "contact": "forces"}}, "TSID's own"),
    ({"scenario": "chimney", "controller": {"kind": "tracking", "settings": {}}}, "controller.settings are the MPC's"),
    ({"scenario": "chimney", "controller": {"kind": "mpc", "settings": {"horizon": -1}}}, "controller.settings"),
    ({"scenario": "chimney", "simulator": {"kind": "pinocchio", "cone": "elliptic"}}, "has no setting 'cone'"),
    ({"scenario": "chimney", "simulator": {"kind": "mujoco", "cone": "round"}}, "simulator.cone must be one of elliptic, pyramidal"),
    ({"scenario": "chimney", "reference": "replayed"}, "reference must be one of direct, rehearsed"),
    ({"scenario": "chimney", "phase_duration": 100}, "phase_duration must be 0.2 to 20 s"),
    ({"scenario": "chimney", "disturbances": {"pushes": [{"time": 1.0}]}}, r"pushes\[0\] needs duration, force"),
    ({"scenario": "chimney", "disturbances": {"mass_scale": -1}}, "mass_scale"),
    ({"scenario": "chimney", "disturbances": {"delay": 0.0005}}, "delay must be a whole number"),
])
def test_a_bad_file_is_one_config_error_naming_the_field(doc, message):
    with pytest.raises(ConfigError, match=message) as info:
        experiment_from_document(doc)
    assert "\n" not in str(info.value) and not str(info.value).startswith("experiment.")


def test_a_relative_scenario_file_is_found_beside_the_experiment(tmp_path):
    import shutil

    shutil.copy(SCENARIO_FILE, tmp_path / "scene.yaml")
    (tmp_path / "run.json").write_text('{"scenario": "scene.yaml"}')
    assert load_experiment(tmp_path / "run.json").scenario.name == scenario(SCENARIO_FILE).name
