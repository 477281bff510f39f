"""The robustness sweep: its bisection, its survival rule, and a small sweep on a local Dask cluster."""

import dataclasses
import json
import pickle

import numpy as np
import pytest

from mcwcm.controllers.pipeline import MPC, Experiment, MuJoCo, ReferenceMode
from mcwcm.controllers.pipeline.robustness import (
    CaseKind,
    SweepCase,
    SweepSettings,
    _Bisection,
    disturbed,
    robustness_table,
    survived,
    sweep,
)
from mcwcm.controllers.simulation.log import SimulationLog
from mcwcm.exceptions import InvalidArgument
from mcwcm.robots.scenarios import scenario


def test_a_bisection_finds_the_largest_surviving_value():
    b = _Bisection(0.0, 1000.0, 4)
    threshold = 370.0
    while (value := b.next_value()) is not None:
        b.record(value, value <= threshold)
    assert b.low == pytest.approx(312.5) and b.failed == pytest.approx(375.0)  # 1000 / 2^4 apart
    assert b.low <= threshold < b.failed
    always = _Bisection(0.0, 1000.0, 4)
    always.record(always.next_value(), True)
    assert always.done and always.low == 1000.0 and always.failed is None


def _log(margin=0.0, error=0.0, fell=None, stopped=None):
    log = SimulationLog()
    log.times, log.contact_margin = [0.0, 0.001], [margin, margin]
    log.com, log.com_reference = [np.zeros(3), np.array([error, 0.0, 0.0])], [np.zeros(3), np.zeros(3)]
    log.fell, log.stopped = fell, stopped
    log.arrays()
    return log


def test_the_survival_rule():
    assert survived(_log(), can_slip=False) == (True, "")
    assert not survived(_log(fell=(1.0, "knee on the wall")), can_slip=True)[0]
    assert "stopped at 2.000 s" in survived(_log(stopped=(2.0, "the QP failed")), can_slip=False)[1]
    assert "went 150 mm" in survived(_log(error=0.15), can_slip=False)[1]
    assert "beyond its cone" in survived(_log(margin=-0.3), can_slip=False)[1]
    assert survived(_log(margin=-0.3), can_slip=True)[0]  # MuJoCo's contacts say for themselves: a slip would be a fall


@pytest.fixture(scope="module")
def chimney():
    return Experiment(scenario("chimney"))


def test_bad_sweep_arguments_are_refused_before_a_cluster_starts(tmp_path, chimney):
    with pytest.raises(InvalidArgument, match="at least one"):
        sweep([], out_dir=tmp_path)
    with pytest.raises(InvalidArgument, match="direction"):
        sweep([chimney], settings=SweepSettings(directions=("up",)), out_dir=tmp_path)
    with pytest.raises(InvalidArgument, match="twice"):
        sweep([chimney, chimney], out_dir=tmp_path)
    with pytest.raises(InvalidArgument, match="one simulator"):
        sweep([chimney, dataclasses.replace(chimney, controller=MPC(), simulator=MuJoCo())], out_dir=tmp_path)
    pushed = disturbed(chimney, CaseKind.MASS, 1.1)
    with pytest.raises(InvalidArgument, match="disturbed"):
        sweep([pushed], out_dir=tmp_path)


def test_a_case_carries_its_one_disturbance_and_pickles(chimney):
    case = SweepCase(disturbed(chimney, CaseKind.PUSH, 500.0, (3.5, "-y", 0.1)), CaseKind.PUSH, 500.0, 1, "-y", until=5.6)
    push = case.experiment.disturbances.pushes[0]
    assert push.force == (0.0, -500.0, 0.0) and push.time == 3.5 and push.duration == 0.1
    assert case.fields()["push_time"] == 3.5 and case.fields()["until"] == 5.6
    again = pickle.loads(pickle.dumps(case))
    assert again.key() == case.key() and again.experiment.to_json() == case.experiment.to_json()
    noisy = disturbed(chimney, CaseKind.NOISE, 1e-3).disturbances.sensing
    assert (noisy.sigma_q, noisy.sigma_v) == (1e-3, pytest.approx(1e-2))


@pytest.mark.slow
def test_a_small_sweep_on_a_local_cluster_of_two_workers_resumes_from_its_lines(tmp_path, chimney):
    """The chimney's first phase, one direction, one halving, for the tracker, on
    `LocalCluster(n_workers=2)`; its last line lost, a second sweep simulates that case only and
    gives the same summary. The motion is the demo's (1 s phases, the plan tracked directly): the
    smallest that still has a phase to push, start states to ship and a resume to test."""
    settings = SweepSettings(bisections=1, directions=("+y",), mass_bisections=0, noise_levels=(), phases=(0,),
                             phase_duration=1.0)
    lines = []
    direct = dataclasses.replace(chimney, reference=ReferenceMode.DIRECT)
    summary = sweep([direct], settings, tmp_path, workers=2, log=lines.append)
    assert "2 workers" in lines[0]
    path = tmp_path / "robustness.jsonl"
    rows = [json.loads(line) for line in path.read_text().splitlines()]
    # the undisturbed run, then the push at push_max and, if that fails, at half of it
    assert len(rows) == summary["simulations_run"] and 2 <= len(rows) <= 3
    assert rows[0]["kind"] == "none" and all(r["phase"] == 0 and r["direction"] == "+y" for r in rows[1:])
    result = summary["controllers"]["tracking"]
    assert result["nominal"]["survived"] and result["mass_scale"] is None
    push = result["pushes"][0]
    assert push["largest_survived_N"] in (0.0, 1000.0, 2000.0)
    assert push["first_failed_N"] is None or push["first_failed_N"] > push["largest_survived_N"]
    assert json.loads((tmp_path / "robustness.json").read_text())["machine"]["cores"] >= 1
    assert (tmp_path / "robustness.png").stat().st_size > 1000
    assert "phase" in robustness_table(summary)
    path.write_text("\n".join(path.read_text().splitlines()[:-1]) + "\n")  # an interrupted sweep
    again = sweep([direct], settings, tmp_path, workers=2, log=lines.append)
    assert again["simulations_run"] == 1 and again["controllers"] == summary["controllers"]
