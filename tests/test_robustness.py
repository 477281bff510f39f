"""The robustness sweep: its bisection, its survival rule, and a small sweep on a local Dask cluster."""

import json

import numpy as np
import pytest

from mcwcm.controllers.pipeline.robustness import SweepSettings, _Bisection, robustness_table, survived, sweep
from mcwcm.controllers.simulation.log import SimulationLog
from mcwcm.exceptions import InvalidArgument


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


def _log(simulator="pinocchio", margin=0.0, error=0.0, fell=None, stopped=None):
    log = SimulationLog(simulator=simulator)
    log.times, log.contact_margin = [0.0, 0.001], [margin, margin]
    log.com, log.com_reference = [np.zeros(3), np.array([error, 0.0, 0.0])], [np.zeros(3), np.zeros(3)]
    log.fell, log.stopped = fell, stopped
    log.arrays()
    return log


def test_the_survival_rule():
    assert survived(_log()) == (True, "")
    assert not survived(_log(fell=(1.0, "knee on the wall")))[0]
    assert "stopped at 2.000 s" in survived(_log(stopped=(2.0, "the QP failed")))[1]
    assert "went 150 mm" in survived(_log(error=0.15))[1]
    assert "beyond its cone" in survived(_log(margin=-0.3))[1]
    assert survived(_log("mujoco", margin=-0.3))[0]  # MuJoCo's contacts say for themselves: a slip would be a fall


def test_bad_sweep_arguments_are_refused_before_a_cluster_starts(tmp_path):
    with pytest.raises(InvalidArgument, match="controller"):
        sweep("chimney", controllers=("pid",), out_dir=tmp_path)
    with pytest.raises(InvalidArgument, match="direction"):
        sweep("chimney", settings=SweepSettings(directions=("up",)), out_dir=tmp_path)


@pytest.mark.slow
def test_a_small_sweep_on_a_local_cluster_of_two_workers_resumes_from_its_lines(tmp_path):
    """The chimney's first phase, one direction, one halving, the mass error and one noise level,
    for both controllers, on `LocalCluster(n_workers=2)`; run again, it simulates nothing."""
    settings = SweepSettings(bisections=1, directions=("+y",), mass_bisections=1, noise_levels=(1e-3,), phases=(0,))
    lines = []
    summary = sweep("chimney", "pinocchio", ("tracking", "mpc"), settings, tmp_path, workers=2, log=lines.append)
    assert "2 workers" in lines[0]
    rows = [json.loads(line) for line in (tmp_path / "robustness.jsonl").read_text().splitlines()]
    # per controller: the undisturbed run, up to 2 pushes, 2 masses (1.5, 0.5 first), 1 noise level
    assert len(rows) == summary["simulations_run"] and 8 <= len(rows) <= 12
    assert {r["controller"] for r in rows} == {"tracking", "mpc"}
    assert all(r["kind"] != "push" or (r["phase"] == 0 and r["direction"] == "+y") for r in rows)
    for controller in ("tracking", "mpc"):
        result = summary["controllers"][controller]
        assert result["nominal"]["survived"]
        push = result["pushes"][0]
        assert push["largest_survived_N"] in (0.0, 1000.0, 2000.0)
        assert push["first_failed_N"] is None or push["first_failed_N"] > push["largest_survived_N"]
        assert 0.5 <= result["mass_scale"]["lowest_survived"] <= 1.0 <= result["mass_scale"]["highest_survived"] <= 1.5
    assert json.loads((tmp_path / "robustness.json").read_text())["machine"]["cores"] >= 1
    assert (tmp_path / "robustness.png").stat().st_size > 1000
    assert "phase" in robustness_table(summary)
    again = sweep("chimney", "pinocchio", ("tracking", "mpc"), settings, tmp_path, workers=2, log=lines.append)
    assert again["simulations_run"] == 0 and again["controllers"] == summary["controllers"]
