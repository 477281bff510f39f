"""Scenarios as files (robots/scenario_file.py): the paper's two written as YAML equal the built-ins; bad files name the field."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import mcwcm
from mcwcm.robots.scenario_file import load_scenario, scenario_from_document
from mcwcm.robots.scenarios import scenario

FILES = Path(__file__).resolve().parent.parent / "examples" / "scenarios"
PAIRS = [("chimney", "chimney.yaml"), ("wall-top", "wall_top.yaml")]


@pytest.mark.parametrize("name,file", PAIRS)
def test_the_paper_scenarios_as_files_equal_the_built_ins(name, file):
    built, written = scenario(name), load_scenario(FILES / file)
    a, b = built.scene(), written.scene()
    assert [x.name for x in a.blocks] == [x.name for x in b.blocks]
    for x, y in zip(a.blocks, b.blocks, strict=True):
        assert np.allclose(x.center, y.center, atol=1e-9) and np.allclose(x.rotation, y.rotation, atol=1e-9)
        assert np.allclose(x.size, y.size, atol=1e-9)
    def faces(scene):
        return {k: (s.block.name, s.face, s.mu) for k, s in scene.surfaces.items()}

    assert faces(a) == faces(b)
    for p, q in zip(built.phases(), written.phases(), strict=True):
        assert (p.name, p.posture, p.joint_margin) == (q.name, q.posture, q.joint_margin)
        assert [(x.surface, x.on, x.heading, x.mu) for x in p.placements] == [(x.surface, x.on, x.heading, x.mu) for x in q.placements]
        assert np.allclose([x.at for x in p.placements], [x.at for x in q.placements], atol=1e-9)
        assert (p.com_target is None) == (q.com_target is None) and (p.com_target is None or np.allclose(p.com_target, q.com_target))
    assert tuple(built.camera_offset) == written.camera_offset


GOOD = {"name": "t", "blocks": [{"name": "ground", "center": [0, 0, -0.1], "size": [8, 8, 0.2], "surfaces": {"ground": "+z"}}],
        "phases": [{"name": "stand", "contacts": [{"surface": "left_sole", "on": "ground", "at": [0, 0.1]},
                                                  {"surface": "right_sole", "on": "ground", "at": [0, -0.1]}]}]}


def _with(path: str, value):
    doc = json.loads(json.dumps(GOOD))
    target, keys = doc, path.split(".")
    for k in keys[:-1]:
        target = target[int(k)] if k.isdigit() else target[k]
    target[int(keys[-1]) if keys[-1].isdigit() else keys[-1]] = value
    return doc


@pytest.mark.parametrize(
    "doc,message",
    [
        (_with("phases.0.contacts.0.on", "floor"), "phases[0].contacts[0].on must be one of the scene's surfaces (ground), got 'floor'"),
        (_with("phases.0.contacts.0.surface", "left_foot"),
         "phases[0].contacts[0].surface must be one of the robot's surfaces (left_sole,"),
        (_with("blocks.0.surfaces", {"ground": "top"}), "blocks[0].surfaces.ground must be one of +x, -x, +y, -y, +z, -z, got 'top'"),
        (_with("blocks.0.size", [8, 8, -1]), "block 'ground'.size must be > 0"),
        (_with("blocks.0.rotate", {"axis": [0, 0, 0], "degrees": 3}), "blocks[0].rotate.axis must be a non-zero vector"),
        (_with("phases.0.contacts.1.surface", "left_sole"), "phases[0].contacts puts the robot surface 'left_sole' down twice"),
        (_with("phases.0.duration", -1), "phases[0].duration must be > 0"),
        (_with("phases.0.com_target", [0, "a"]), "phases[0].com_target must be numbers"),
        (_with("phases.0.colour", "red"), "phases[0] has an unknown key 'colour'"),
        (_with("phases", []), "phases must be a non-empty list"),
        (_with("camera", [1, 2]), "camera must have shape (3,)"),
        (_with("camera", [0, 0, 0]), "camera must be a non-zero direction, got [0.0, 0.0, 0.0]"),
        ({"blocks": [], "phases": []}, "the top level needs 'name'"),
    ],
)
def test_bad_scenario_files_name_the_field(doc, message):
    with pytest.raises(mcwcm.ConfigError) as err:
        scenario_from_document(doc)
    assert message in str(err.value) and "\n" not in str(err.value), str(err.value)


def test_a_file_without_a_camera_leaves_the_pages_to_choose_one():
    """No `camera` key: None, which the replay pages read as "a direction no block hides the robot from"."""
    assert scenario_from_document(GOOD).camera_offset is None
    assert scenario_from_document(_with("camera", [0, 1, 2])).camera_offset == (0.0, 1.0, 2.0)


def test_a_bad_scenario_file_through_the_cli_is_one_line_and_status_2(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: t\nblocks: []\nphases: []\n")
    res = subprocess.run([sys.executable, "-m", "mcwcm", "plan", str(bad)], capture_output=True, text=True, timeout=120)
    assert res.returncode == 2 and res.stderr.count("\n") == 1 and "blocks must be a non-empty list" in res.stderr, res.stderr


@pytest.mark.slow  # Pinocchio (IK for every stance)
def test_a_scenario_file_runs_where_a_name_runs(capsys):
    from mcwcm import cli

    assert cli.main(["scenario", str(FILES / "chimney.yaml"), "--json", "--no-spacing-search"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["scenario"] == "chimney-file" and [len(p["contacts"]) for p in out["phases"]] == [4, 12, 8]
    assert all(p["arbitrary_com_acceleration"] for p in out["phases"])
    assert cli.main(["plan", str(FILES / "wall_top.yaml"), "--json", "--knots", "4"]) == 0
    plan = json.loads(capsys.readouterr().out)
    assert len(plan["phases"]) == 6 and plan["verification"]["passed"]


@pytest.mark.slow  # Pinocchio, IPOPT and a closed-loop run (about 20 s)
def test_the_third_scenario_is_planned_and_run_in_closed_loop():
    from mcwcm.controllers.pipeline.closed_loop import prepare, run_closed_loop
    from mcwcm.controllers.planning import verify_plan

    problem, plan = prepare(scenario(str(FILES / "lean_on_table.yaml")))
    assert [len(r.contact_set) for r in problem.results] == [8, 12, 16, 12]
    assert verify_plan(plan, problem.phases, problem.mass).passed
    summary = run_closed_loop(problem, plan).log.summary()
    assert summary["stopped"] is None and summary["violations"] == 0 and summary["qp_failures"] == 0
    assert summary["tracking_error_max_m"] < 0.01  # measured: 2.5 mm
