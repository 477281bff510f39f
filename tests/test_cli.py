"""The ``mcwcm`` command, run as a user would (subprocesses) and in-process for error paths."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import mcwcm
from mcwcm import cli
from mcwcm.cli import example_configurations

EXAMPLES = {p.name: p for p in example_configurations()}


def run(*args, timeout=120):
    return subprocess.run([sys.executable, "-m", "mcwcm", *map(str, args)], capture_output=True, text=True, timeout=timeout)


def test_analyze_text():
    res = run("analyze", EXAMPLES["flat_ground.yaml"])
    assert res.returncode == 0, res.stderr
    assert "arbitrary CoM acceleration: no (all normals parallel, LP skipped" in res.stdout
    assert "16 rows" in res.stdout and "standing still (90 kg): feasible" in res.stdout


def test_analyze_json_has_the_fields_of_design_md():
    res = run("analyze", EXAMPLES["incline_45.yaml"], "--json", "--com", 0.1, 0, 0.8)
    assert res.returncode == 0, res.stderr
    out = json.loads(res.stdout)
    assert out["arbitrary_com_acceleration"] is False and out["point"] == [0.1, 0.0, 0.8]
    assert len(out["W"]) == out["rows"] > 0 and all(len(r) == 6 for r in out["W"])
    assert set(out["timing_ms"]) == {"force_cone", "wcm", "shift"} and out["static_margin"] > 0
    # the printed W is the library's W
    cfg = mcwcm.config.load_configuration(EXAMPLES["incline_45.yaml"])
    assert len(cfg.contact_set.wcm([0.1, 0, 0.8]).W) == out["rows"]


def test_analyze_chimney_json():
    out = json.loads(run("analyze", EXAMPLES["chimney.yaml"], "--json").stdout)
    assert out["arbitrary_com_acceleration"] is True and out["W"] == [] and out["dimension"] == 6


def test_demo_prints_one_table():
    res = run("demo", "--no-scenarios")
    assert res.returncode == 0, res.stderr
    for name in EXAMPLES:
        assert name in res.stdout
    assert res.stdout.splitlines()[0].startswith("configuration")


REQUIRED_PHASE_FIELDS = {"name", "contacts", "com", "mass", "arbitrary_com_acceleration", "W", "timing_ms"}


@pytest.mark.slow  # Pinocchio, IPOPT or the closed loop
def test_scenario_chimney_json(capsys):
    assert cli.main(["scenario", "chimney", "--json", "--no-spacing-search"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["scenario"] == "chimney" and len(out["phases"]) == 3
    for p in out["phases"]:
        assert set(p) >= REQUIRED_PHASE_FIELDS and {"lp", "wcm", "shifted", "cdd"} <= set(p["timing_ms"])
        assert all({"name", "position", "rotation", "mu", "sides"} <= set(c) for c in p["contacts"])
        assert p["arbitrary_com_acceleration"] is True and p["W"] == [] and p["mu_threshold"]["vanishes"]
        assert p["mass"] == pytest.approx(90.272, abs=1e-3)


@pytest.mark.slow  # Pinocchio, IPOPT or the closed loop
def test_scenario_wall_top_prints_the_paper_beside_ours(capsys):
    assert cli.main(["scenario", "wall-top"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert "WCM paper" in lines[1] and "WCM ours" in lines[1]
    rows = [line for line in lines if line[:2] in {f"{i}:" for i in range(1, 7)}]
    assert len(rows) == 6
    assert "2.34" in rows[0] and "0.038" in rows[0] and rows[5].split()[-2] == "yes"  # paper's figures; phase 6 skips the LP


@pytest.mark.slow  # Pinocchio, IPOPT or the closed loop
def test_plan_json_has_knots_and_phases(capsys, tmp_path):
    assert cli.main(["plan", "wall-top", "--json", "--knots", "4", "--no-reach", "--plot", str(tmp_path / "p.png")]) == 0
    out = json.loads(capsys.readouterr().out)
    assert len(out["knots"]) == 6 * 4 + 1 and len(out["phases"]) == 6
    k = out["knots"][5]
    assert {"t", "phase", "com", "com_acceleration", "angular_momentum_rate"} <= set(k) and k["phase"] == 1
    assert all({"name", "contacts", "mass"} <= set(p) for p in out["phases"])
    assert {"name", "position", "rotation", "mu", "sides"} <= set(out["phases"][0]["contacts"][0])
    assert out["verification"]["passed"] and (tmp_path / "p.png").stat().st_size > 10_000
    assert out["reach"] == {"checked": False} and k["reach_error_m"] is None
    assert out["stats"]["rows"] == "lazy" and sum(out["stats"]["rows_per_knot"]) == out["stats"]["rows_used"]
    assert all(isinstance(knot["margin"], float) and knot["margin"] >= 0 for knot in out["knots"])


@pytest.mark.slow  # Pinocchio, IPOPT and IK at every knot
def test_plan_reach_checks_every_knot_by_ik(capsys):
    assert cli.main(["plan", "chimney", "--json", "--knots", "2"]) == 0
    out = json.loads(capsys.readouterr().out)
    errors = [k["reach_error_m"] for k in out["knots"]]
    assert len(errors) == 7 and all(e is not None and 0 <= e <= 1e-3 for e in errors)
    r = out["reach"]
    assert r["checked"] and r["knots"] == r["knots_within"] == 7 and r["worst_m"] == max(errors)
    assert r["plans"] >= 1 and len(r["cuts_per_phase"]) == 3


def test_plan_with_too_few_knots_is_a_usage_error():
    res = run("plan", "chimney", "--knots", "1")
    assert res.returncode == 2 and "error: --knots must be 2 to 100, got 1" in res.stderr


def test_unknown_scenario_is_a_usage_error():
    res = run("scenario", "moon")
    assert res.returncode == 2 and res.stderr.count("\n") == 1
    assert "error: scenario must be one of ['chimney', 'wall-top'] or a scenario file (.yaml, .json), got 'moon'" in res.stderr


BAD_FILE = """contacts:
  - {position: [0, 0, 0], normal: [0, 0, 1], mu: 0.8}
  - {position: [0, 1, 0], normal: [0, 0, 1], mu: -0.5}
"""


@pytest.mark.parametrize(
    "args,message",
    [
        (["analyze", "{bad}"], "error: contacts[1].mu must be > 0, got -0.5"),
        (["analyze", "{missing}"], "no such file"),
        (["analyze", "{malformed}"], "not valid YAML"),
        (["analyze", "{flat}", "--com", "1", "nan", "0"], "error: argument --com: must be a finite number, got 'nan'"),
        (["analyze", "{flat}", "--com", "1", "2"], "error: argument --com: expected 3 arguments"),
        (["analyze"], "error: the following arguments are required: file"),
        (["frobnicate"], "error: argument command: invalid choice"),
        ([], "error: the following arguments are required: command"),
    ],
)
def test_bad_input_is_one_line_and_status_2(args, message, tmp_path):
    (tmp_path / "bad.yaml").write_text(BAD_FILE)
    (tmp_path / "malformed.yaml").write_text("contacts: [\n")
    paths = {"bad": tmp_path / "bad.yaml", "missing": tmp_path / "missing.yaml", "malformed": tmp_path / "malformed.yaml",
             "flat": EXAMPLES["flat_ground.yaml"]}
    res = run(*[a.format(**paths) for a in args])
    assert res.returncode == 2
    assert res.stdout == ""
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ") and message in lines[0], res.stderr
    assert "Traceback" not in res.stderr


def test_solver_failure_is_status_3_with_its_status(monkeypatch, capsys):
    def failing(self, point):
        raise mcwcm.SolverError("qhull failed on 48 points in 5-D: QH6154 flat", solver="qhull", status="QH6154")

    monkeypatch.setattr(mcwcm.ContactSet, "wcm", failing)
    assert cli.main(["analyze", str(EXAMPLES["flat_ground.yaml"])]) == 3
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "solver qhull" in err[0] and "QH6154" in err[0]


def test_bench_quick_writes_json_and_plot(tmp_path):
    pytest.importorskip("cdd")
    pytest.importorskip("matplotlib")
    res = run("bench", "--quick", "--json", tmp_path / "b.json", "--plot", tmp_path / "b.png", timeout=300)
    assert res.returncode == 0, res.stderr
    assert "| 12 x 4 |" in res.stdout
    data = json.loads((tmp_path / "b.json").read_text())
    assert {r["contacts"] for r in data["sizes"]} == {4, 12, 32}
    for r in data["sizes"]:
        assert r["rows"] == r["cdd_rows"] and r["wcm_ms"]["median"] > 0 and r["wcm_ms"]["runs"] >= 5
    assert [f["family"] for f in data["families"]] == ["hemisphere", "sphere", "mixed-sides", "clustered", "spread"]
    for f in data["families"]:
        (r,) = f["sizes"]
        assert r["contacts"] == 12 and r["rows"] == r["cdd_rows"] and r["cdd_over_wcm"] > 0 and r["shift_bare_us"]["median"] > 0
    assert "| clustered | 12 x 4 |" in res.stdout and "| mixed-sides | 12 x 3-8 |" in res.stdout
    assert (tmp_path / "b.png").stat().st_size > 10_000


def test_benchmark_script_runs_the_same_code():
    import runpy

    assert "main" in runpy.run_path("benchmarks/wcm.py", run_name="not_main")


def test_a_closed_pipe_ends_quietly(tmp_path):
    # a W of well over the 64 kB a pipe buffers, so that the writer meets the closed pipe
    rng = np.random.default_rng(0)
    contacts = [{"position": rng.uniform(-1, 1, 3).tolist(), "normal": [float(rng.normal(scale=0.3)), 0.0, 1.0], "mu": 0.8, "sides": 12}
                for _ in range(10)]
    (tmp_path / "big.json").write_text(json.dumps({"contacts": contacts}))
    proc = subprocess.Popen([sys.executable, "-m", "mcwcm", "analyze", str(tmp_path / "big.json"), "--json"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    assert proc.stdout.read(10) == b'{"file": "'
    proc.stdout.close()
    proc.wait(timeout=120)
    assert proc.returncode == 141 and "Traceback" not in proc.stderr.read().decode()


# --- bad input found by hand and by fuzzing: one line, status 2, no traceback ---------------------

def _point(position="[0, 0, 0]", mu=0.5, sides=4, extra=""):
    return f"contacts:\n  - {{position: {position}, normal: [0, 0, 1], mu: {mu}, sides: {sides}}}\n{extra}"


BAD_FILES = {
    "non-scalar key": ("? [1, 2]\n: 3\n" + _point(), "mapping key must be a plain name"),
    "300-digit mass": (_point(extra="mass: " + "9" * 300), "mass must be at most 1e+06 kg"),
    "300-digit position": (_point(position="[" + "1" * 300 + ", 0, 0]"), "contacts[0].position must lie within"),
    "300-digit mu": (_point(mu="9" * 300), "contacts[0].mu must lie within [1e-06, 1000]"),
    "5000-digit mu": (_point(mu="9" * 5000), "contacts[0].mu must be finite"),
    "sides 1e13": (_point(sides=10**13), "contacts[0].sides must be at most 64"),
    "sides 20000": (_point(sides=20000), "contacts[0].sides must be at most 64"),
    "ragged vertices": ("contacts:\n  - {polygon: {center: [0, 0, 0], vertices: [[0, 0], [1], [0, 1]]}, normal: [0, 0, 1], mu: 0.5}\n",
                        "contacts[0].polygon.vertices must have shape (3, 2), got a ragged value"),
    "alias bomb": ("a0: &a0 [0, 0, 0, 0, 0, 0, 0, 0, 0]\n"
                   + "".join(f"a{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * 9) + "]\n" for i in range(1, 10))
                   + "com: *a9\ncontacts: []\n", "expands to more than"),
    "rotation with NaN": ("contacts:\n  - {position: [0, 0, 0], rotation: [[.nan, 0, 0], [0, 1, 0], [0, 0, 1]], mu: 0.5}\n",
                          "contacts[0].rotation must be finite"),
    "polygon with NaN": ("contacts:\n  - {polygon: {center: [0, 0, 0], vertices: [[0, 0], [.nan, 0], [0, 1]]}, "
                         "normal: [0, 0, 1], mu: 0.5}\n", "contacts[0].polygon.vertices must be finite"),
    "1e200 m rectangle": ("contacts:\n  - {rectangle: {center: [0, 0, 0], length: 1e200, width: 1e200}, "
                          "normal: [0, 0, 1], mu: 0.5}\n", "contacts[0].rectangle.length must be at most 1e+06 m"),
    "duplicate JSON key": ('{"contacts": [{"position": [0, 0, 0], "normal": [0, 0, 1], "mu": -5, "mu": 0.8}]}', "duplicate key 'mu'"),
    "YAML 1.1 yes": (_point(mu="yes"), "contacts[0].mu must be a number, got 'yes'"),
}


@pytest.mark.parametrize("name", BAD_FILES)
def test_bad_files_are_one_line_and_status_2(name, tmp_path):
    text, message = BAD_FILES[name]
    path = tmp_path / ("bad.json" if text.startswith("{") else "bad.yaml")
    path.write_text(text)
    res = run("analyze", path, "--json")
    lines = res.stderr.strip().splitlines()
    assert res.returncode == 2 and res.stdout == "" and "Traceback" not in res.stderr and "Warning" not in res.stderr, res.stderr
    assert len(lines) == 1 and lines[0].startswith("error: ") and message in lines[0], res.stderr


@pytest.mark.parametrize(
    "args,message",
    [
        (["analyze", "{flat}", "--com", "1e300", "0", "0"], "error: --com must lie within ±1e+06 m"),
        (["analyze", "{flat}", "--com", "0x10", "0", "0"], "error: argument --com: must be a finite number, got '0x10'"),
        (["analyze", "/dev/zero"], "error: /dev/zero: larger than 16 MiB"),
        (["analyze", "{newline}"], "a\\nb.yaml: no such file"),
        (["plan", "wall-top", "--knots", "100000"], "error: --knots must be 2 to 100, got 100000"),
    ],
)
def test_bad_arguments_are_one_line_and_status_2(args, message, tmp_path):
    paths = {"flat": EXAMPLES["flat_ground.yaml"], "newline": tmp_path / "a\nb.yaml"}
    res = run(*[a.format(**paths) for a in args])
    lines = res.stderr.strip().splitlines()
    assert res.returncode == 2 and len(lines) == 1 and message in lines[0] and "Traceback" not in res.stderr, res.stderr


def test_negative_numbers_in_any_spelling_are_values():
    assert cli.main(["analyze", str(EXAMPLES["flat_ground.yaml"]), "--com", "-1e-3", "-.5", "0.9"]) == 0


def _unwritable(tmp_path) -> dict:
    (tmp_path / "a_file").write_text("")
    return {"missing": str(tmp_path / "no" / "such" / "x.png"), "under_a_file": str(tmp_path / "a_file" / "x.png"),
            "read_only": "/proc/mcwcm-cannot-write-here.png", "a_folder": str(tmp_path)}


@pytest.mark.parametrize("where", ["missing", "under_a_file", "read_only", "a_folder"])
@pytest.mark.parametrize("command", [["plan", "wall-top", "--plot"], ["scenario", "chimney", "--html"], ["bench", "--quick", "--json"],
                                     ["bench", "--quick", "--plot"], ["demo", "--out"]])
def test_outputs_that_cannot_be_written_fail_before_any_work(command, where, tmp_path, monkeypatch, capsys):
    import mcwcm.benchmark
    from mcwcm.controllers.pipeline import scenario_plan
    from mcwcm.robots import report

    def work(*args, **kwargs):
        raise AssertionError("the work started before the output was checked")

    for module, name in [(scenario_plan, "run_plan"), (report, "run_scenario"), (mcwcm.benchmark, "run"), (cli, "analyze")]:
        monkeypatch.setattr(module, name, work)
    target = _unwritable(tmp_path)[where]
    if command[0] == "demo" and where == "a_folder":
        target = str(tmp_path / "a_file")  # a folder is what --out wants; a file is not
    if command[0] == "demo" and where == "missing":  # an output folder that is missing is made
        with pytest.raises(AssertionError, match="the work started"):
            cli.main([*command, target])
        assert Path(target).is_dir()
        return
    assert cli.main([*command, target]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith(f"error: --{command[-1].lstrip('-')} "), err


def test_run_options_of_the_other_simulator_are_refused(capsys):
    assert cli.main(["run", "wall-top", "--cone", "pyramidal"]) == 2
    assert capsys.readouterr().err.strip() == "error: --cone is MuJoCo's: use --simulator mujoco"


def test_run_refuses_a_phase_duration_out_of_range(capsys):
    assert cli.main(["run", "wall-top", "--phase-duration", "0.01"]) == 2
    assert capsys.readouterr().err.strip() == "error: --phase-duration must be 0.2 to 20 s, got 0.01"


@pytest.mark.slow
def test_run_of_a_scenario_file_names_its_files_after_the_scenario(tmp_path, capfd):
    """`mcwcm run FILE.yaml --out DIR` once crashed: it named the files after the file's path. Its
    table names the controller and shows the torque ratios; no meshcat URL is printed (the page's
    server stops once the page is written)."""
    path = Path(__file__).resolve().parents[1] / "examples" / "scenarios" / "wall_top.yaml"
    status = cli.main(["run", str(path), "--reference", "direct", "--phase-duration", "1", "--out", str(tmp_path),
                       "--json", str(tmp_path / "run.json"), "--save-experiment", str(tmp_path / "experiment.yaml")])
    report = json.loads((tmp_path / "run.json").read_text())
    out, err = capfd.readouterr()
    assert "visualizer" not in out + err and "127.0.0.1" not in out + err
    table = out[out.index("wall-top-file in pinocchio"):].splitlines()
    assert table[0] == ("wall-top-file in pinocchio on talos (90.27 kg): tracking controller (wcm contacts), direct reference, "
                        "motors not limited")
    for p, row in zip(report["phases"], table[3:], strict=False):
        assert row.startswith(p["name"][:52]) and row.endswith(f"{p['torque_ratio_max']:.2f}{'!' if p['torque_ratio_max'] > 1 else ' '} "
                                                              f"{p['torque_joint']}"), row
    assert any(line.startswith("torques: ") for line in table)
    files = report["files"]
    assert status in (0, 1) and sorted(Path(f).name for f in files.values()) == sorted(p.name for p in tmp_path.glob("*-pinocchio-*"))
    assert all(Path(f).exists() and Path(f).parent == tmp_path for f in files.values())
    from mcwcm.controllers.pipeline import load_experiment

    saved = load_experiment(tmp_path / "experiment.yaml")  # the run as a file: it reads back as what ran
    assert saved.to_json() == report["experiment"] and saved.scenario.source == str(path) and saved.phase_duration == 1.0


@pytest.mark.parametrize("argv, message", [
    (["run"], "error: mcwcm run needs a scenario (NAME or FILE.yaml) or --experiment FILE"),
    (["run", "chimney", "--experiment", "x.yaml"], "error: give a scenario or --experiment FILE, not both"),
    (["run", "--experiment", "x.yaml", "--simulator", "mujoco"], "error: --simulator does not apply with --experiment"),
    (["run", "chimney", "--mpc-formulation", "forces"], "error: --mpc-formulation is the MPC's: use --controller mpc"),
])
def test_run_refuses_an_experiment_given_twice_or_not_at_all(argv, message, capsys):
    assert cli.main(argv) == 2
    assert capsys.readouterr().err.strip().startswith(message)


def test_run_names_a_bad_experiment_file_and_its_field(tmp_path, capsys):
    path = tmp_path / "bad.yaml"
    path.write_text("scenario: chimney\nsimulator: {kind: mujoco, cone: round}\n")
    assert cli.main(["run", "--experiment", str(path)]) == 2
    err = capsys.readouterr().err.strip()
    assert err == f"error: {path}: simulator.cone must be one of elliptic, pyramidal, got 'round'"


@pytest.mark.parametrize("flags, message", [
    (["--push", "1,2,3"], "error: --push takes T,FX,FY,FZ,DURATION (5 finite numbers separated by commas), got '1,2,3'"),
    (["--push", "1,nan,0,0,0.1"], "error: --push takes T,FX,FY,FZ,DURATION (5 finite numbers separated by commas), got '1,nan,0,0,0.1'"),
    (["--push", "1,100,0,0,0"], "error: --push duration must be"),
    (["--push", "-1,100,0,0,0.1"], "error: --push time must be"),
    (["--mass-scale", "0"], "error: --mass-scale must be"),
    (["--noise", "0.001"], "error: --noise takes SIGMA_Q,SIGMA_V (2 finite numbers separated by commas), got '0.001'"),
    (["--noise", "-1,0"], "error: --noise sigma_q must be"),
    (["--delay", "0.0005"], "error: --delay must be a whole number of control periods"),
])
def test_run_refuses_bad_disturbances_naming_the_flag(flags, message, capsys):
    assert cli.main(["run", "chimney", *flags]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith(message), err


def test_robustness_refuses_bad_input_before_a_cluster_starts(capsys, tmp_path):
    assert cli.main(["robustness", "moon", "--out", str(tmp_path)]) == 2
    assert capsys.readouterr().err.startswith("error: ")
    assert cli.main(["robustness", "chimney", "--workers", "0", "--out", str(tmp_path)]) == 2
    assert capsys.readouterr().err.strip() == "error: --workers must be 1 to 64, got 0"
    (tmp_path / "file").write_text("")
    assert cli.main(["robustness", "chimney", "--out", str(tmp_path / "file")]) == 2
    assert capsys.readouterr().err.startswith("error: --out ")


@pytest.mark.slow
def test_run_with_the_mpc_and_a_push_reports_its_solve_times(tmp_path):
    """`mcwcm run chimney --controller mpc --push ... --json`: the MPC's timing is in the report."""
    path = tmp_path / "run.json"
    status = cli.main(["run", "chimney", "--controller", "mpc", "--push", "1.0,0,150,0,0.1", "--mass-scale", "1.02",
                       "--json", str(path)])
    report = json.loads(path.read_text())
    assert status == 0 and report["completed"] and report["controller"] == "mpc"
    assert report["mpc_solve_ms"]["median"] > 0 and report["mpc_solve_ms"]["p95"] >= report["mpc_solve_ms"]["median"]
    assert report["mpc_solve_ms"]["replans"] == pytest.approx(9.0 / 0.04, abs=2) and report["mpc_solve_ms"]["failed"] == 0
    assert report["disturbances"]["mass_scale"] == 1.02 and report["disturbances"]["pushes"][0]["force"] == [0.0, 150.0, 0.0]
