"""The scenario registry (robots/scenarios.py): every scenario a value, no code branching on a name."""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

import pytest

import mcwcm
from mcwcm.robots.scenarios import Scenario, names, registry, scenario

ROOT = Path(__file__).resolve().parent.parent


def test_the_registry_holds_the_paper_scenarios_as_values():
    assert names() == ("chimney", "wall-top")
    for name, s in registry().items():
        assert isinstance(s, Scenario) and s.name == name and len(s.summary) > 20 and len(s.camera_offset) == 3
        phases = s.phases()
        assert phases and s.scene().surfaces
    assert [len(p.placements) for p in scenario("wall-top").phases()] == [2, 3, 3, 3, 3, 3]
    assert scenario("chimney").report_fields == {"spacing_m": 1.0} and scenario("chimney").phase_extras is not None


def test_an_unknown_scenario_lists_the_known_ones():
    expected = "scenario must be one of ['chimney', 'wall-top'] or a scenario file (.yaml, .json), got 'moon'"
    with pytest.raises(mcwcm.UnknownName, match=re.escape(expected)):
        scenario("moon")


def _sources() -> list[Path]:
    out = subprocess.run(["git", "ls-files", "*.py"], cwd=ROOT, capture_output=True, text=True, check=True).stdout.split()
    return [ROOT / p for p in out if not p.startswith("tests/")]


def test_no_code_branches_on_a_scenario_name_or_parses_a_contact_name():
    offenders = []
    for path in _sources():
        text = path.read_text(encoding="utf-8")
        for pattern in (r"""==\s*["'](chimney|wall-top)["']""", r"""["'](chimney|wall-top)["']\s*==""", r"""\.split\(\s*["']\[["']\s*\)"""):
            offenders += [f"{path.relative_to(ROOT)}: {m.group(0)}" for m in re.finditer(pattern, text)]
    assert not offenders, offenders
