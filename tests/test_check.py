"""`mcwcm check`: every cheap check of a scenario, per phase, and the margins flagged on the edge.

The shipped scenarios pass; a file whose CoM target is out of reach, or whose stance and plan sit
on the edge of their support, fails naming the phase, and `mcwcm scenario` / `plan` exit 1 on an
edge margin unless `--allow-edge`.
"""

import json
from pathlib import Path

import pytest

from mcwcm import cli
from mcwcm.controllers.pipeline.scenario_check import CHECKS, check_scenario
from mcwcm.margins import EDGE_MARGIN
from mcwcm.robots.scenarios import scenario

pytestmark = pytest.mark.slow  # IK, IPOPT and the rehearsal

DATA = Path(__file__).resolve().parent / "data" / "scenarios"
EXAMPLES = Path(__file__).resolve().parent.parent / "examples" / "scenarios"


@pytest.mark.parametrize("name", ["wall-top", "chimney", str(EXAMPLES / "lean_on_table.yaml"), str(EXAMPLES / "step_up_rail.yaml")])
def test_every_shipped_scenario_passes(name):
    result = check_scenario(scenario(name))
    assert result.passed, result.failures
    for p in result.phases:
        assert set(p.checks) == set(CHECKS) and p.verdict == "pass"
        assert p.checks["stance"].data["position_residual_m"] < 1e-6
        plan = p.checks["plan"].data["margin"]
        assert plan is None or plan >= EDGE_MARGIN
        assert p.checks["rehearsal"].data["depth_beyond_allowed_m"] >= 0.0
    assert result.table().splitlines()[-1].startswith(f"{len(result.phases)} of {len(result.phases)} phases pass")


def test_an_edge_margin_fails_naming_the_phase(capsys):
    path = str(DATA / "on_the_edge.yaml")
    assert cli.main(["check", path, "--json"]) == cli.EXIT_FAILED
    report = json.loads(capsys.readouterr().out)
    assert not report["passed"] and [p["verdict"] for p in report["phases"]] == ["pass", "FAIL"]
    edge = report["phases"][1]["checks"]
    assert edge["static_margin"]["passed"] is False and 0.0 < edge["static_margin"]["margin"] < EDGE_MARGIN
    assert edge["plan"]["passed"] is False and 0.0 < edge["plan"]["margin"] < EDGE_MARGIN
    assert edge["com_target"]["passed"] is True and edge["com_target"]["error_m"] < 1e-3
    assert report["failures"][0].startswith("phase '2: over the toes': standing still has margin")
    # mcwcm scenario says so in its summary line and exits 1, unless the user accepts the edge
    assert cli.main(["scenario", path]) == cli.EXIT_FAILED
    out, err = capsys.readouterr()
    assert "stance margins: 1 phase(s) ON THE EDGE" in out and "'2: over the toes'" in out
    assert err.count("\n") == 1 and err.startswith("error: phase '2: over the toes': the stance's margin")
    assert cli.main(["scenario", path, "--json", "--allow-edge"]) == 0
    phases = json.loads(capsys.readouterr().out)["phases"]
    assert [p["on_edge"] for p in phases] == [False, True]
    assert cli.main(["plan", path, "--no-reach", "--knots", "6"]) == cli.EXIT_FAILED
    out, err = capsys.readouterr()
    assert "ON THE EDGE" in out and err.startswith("error: phase '2: over the toes': the plan's margin")
    assert cli.main(["plan", path, "--no-reach", "--knots", "4", "--phase-duration", "2", "--json", "--allow-edge"]) == 0
    assert [p["duration"] for p in json.loads(capsys.readouterr().out)["phases"]] == [2.0, 2.0]


def test_an_unreachable_com_target_fails_naming_the_phase(capsys):
    path = str(DATA / "out_of_reach.yaml")
    assert cli.main(["check", path]) == cli.EXIT_FAILED
    lines = capsys.readouterr().out.splitlines()
    verdicts = [line.split()[-1] for line in lines[3:6]]
    assert verdicts == ["pass", "FAIL", "n/c"]
    failure = next(line for line in lines if line.startswith("phase '2: far past the toes': com_target (1.500, 0.000)"))
    assert "is out of reach: the closest CoM found is" in failure
    assert lines[-1].startswith("1 of 3 phases pass, 1 not checked")
    # every other command refuses the file in one line naming the phase
    assert cli.main(["scenario", path]) == cli.EXIT_SOLVER
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("error: phase '2: far past the toes': com_target (1.500, 0.000) is out of reach")


def test_torques_over_the_limits_fail_only_when_the_run_limits_the_motors(capsys):
    """The wall top's stances 3 and 4 need 7-9 times a joint's limit with the best split (Talos)."""
    assert cli.main(["check", "wall-top", "--json", "--torque-limits"]) == cli.EXIT_FAILED
    report = json.loads(capsys.readouterr().out)
    torque = [p["checks"]["torque"] for p in report["phases"]]
    assert report["torque_limits"] and [t["passed"] for t in torque][2:4] == [False, False]
    assert all(t["least_ratio_max"] > 1.0 for t in torque[2:4])
    assert any(f.startswith("phase '3: right foot inclined, left foot vertical") and "torque limit" in f for f in report["failures"])


def test_check_refuses_bad_input_in_one_line(capsys):
    assert cli.main(["check", str(DATA / "on_the_edge.yaml"), "--knots", "1"]) == cli.EXIT_BAD_INPUT
    assert capsys.readouterr().err == f"error: --knots must be 2 to {cli.MAX_KNOTS}, got 1\n"
    assert cli.main(["check", str(DATA / "on_the_edge.yaml"), "--phase-duration", "100"]) == cli.EXIT_BAD_INPUT
    assert capsys.readouterr().err.startswith("error: --phase-duration must lie within [0.2, 20]")
    assert cli.main(["plan", str(DATA / "on_the_edge.yaml"), "--phase-duration", "0.1"]) == cli.EXIT_BAD_INPUT
    assert capsys.readouterr().err.startswith("error: --phase-duration must lie within [0.2, 20]")
    assert cli.main(["check", "no_such_file.yaml"]) == cli.EXIT_BAD_INPUT
