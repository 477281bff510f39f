"""The demo's figures are those stored before the code was reorganised (tests/data/demo_figures.json).

Every number `mcwcm demo --json` prints, less what is measured (`demo_figures.MEASURED`), equals
the stored one to 1e-9 relative: the example configurations' WCMs, the scenarios' stances and
rows, the plans and the closed-loop runs. The stored file was written by
``python tests/demo_figures.py tests/data/demo_figures.json``; write it again only for a change
that is meant to change results, and say so in its commit.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest
from demo_figures import demo_json, figures, numerics_key

STORED = Path(__file__).parent / "data" / "demo_figures.json"
#: Relative agreement asked of every number: rounding noise only.
RTOL = 1e-9
#: Absolute floor for numbers that are zero in one run and rounding noise in the other.
ATOL = 1e-12


def differences(actual, expected, path="", out=None) -> list[str]:
    """Where two JSON values differ (numbers beyond RTOL/ATOL), as 'path: actual != expected'."""
    out = [] if out is None else out
    if isinstance(expected, dict) and isinstance(actual, dict):
        for k in sorted(set(expected) | set(actual)):
            if k not in actual or k not in expected:
                out.append(f"{path}.{k}: present in only one")
            else:
                differences(actual[k], expected[k], f"{path}.{k}", out)
    elif isinstance(expected, list) and isinstance(actual, list):
        if len(actual) != len(expected):
            out.append(f"{path}: {len(actual)} items != {len(expected)}")
        else:
            for i, (a, e) in enumerate(zip(actual, expected, strict=True)):
                differences(a, e, f"{path}[{i}]", out)
    elif isinstance(expected, bool) or isinstance(actual, bool) or not isinstance(expected, (int, float)):
        if actual != expected or type(actual) is not type(expected):
            out.append(f"{path}: {actual!r} != {expected!r}")
    elif not isinstance(actual, (int, float)) or not math.isclose(actual, expected, rel_tol=RTOL, abs_tol=ATOL):
        out.append(f"{path}: {actual!r} != {expected!r}")
    return out


def test_differences_finds_a_changed_number():
    assert differences({"a": [1.0, 2.0]}, {"a": [1.0, 2.0 + 1e-12]}) == []
    assert differences({"a": [1.0, 2.0]}, {"a": [1.0, 2.0 + 1e-6]}) == [".a[1]: 2.0 != 2.000001"]
    assert differences({"a": True}, {"a": 1}) == [".a: True != 1"]
    assert differences({"a": [1]}, {"a": [1, 2]}) == [".a: 1 items != 2"]


@pytest.mark.slow
def test_the_demo_runs_end_to_end_writes_its_pages_and_prints_the_stored_figures(tmp_path):
    """`mcwcm demo --json --out DIR` (one run of the demo serves both checks: it takes minutes).

    What holds on any machine: every configuration and both scenarios, their phases' contacts,
    plans that pass the LP check, closed loops with no stop, violation or failed tick, pages and
    plots written. Then, where the machine's floating point matches the stored figures', every
    number equals the stored one."""
    replay = tmp_path / "replay"
    js = demo_json(str(replay))
    assert [s["scenario"] for s in js["scenarios"]] == ["chimney", "wall-top"]
    assert [len(p["contacts"]) for s in js["scenarios"] for p in s["phases"]] == [4, 12, 8, 8, 12, 10, 10, 12, 12]
    for name, motion in zip(["chimney", "wall-top"], js["motions"], strict=True):
        assert motion["plan"]["scenario"] == name and motion["plan"]["verification"]["passed"]
        loop = motion["closed_loop"]
        assert loop["stopped"] is None and loop["violations"] == 0 and loop["qp_failures"] == 0
        assert [t["phase"] for t in motion["torques"]] == [p["name"] for p in loop["phases"]]
        assert Path(motion["files"]["motion_page"]).stat().st_size > 1_000_000
        for plot in ("plan_plot", "control_plot"):
            assert Path(motion["files"][plot]).stat().st_size > 10_000
    for s in js["scenarios"]:
        page = replay / f"{s['scenario']}.html"
        assert s["replay_page"] == str(page) and page.stat().st_size > 1_000_000
        assert "meshcat" in page.read_text(encoding="utf-8")
    stored = json.loads(STORED.read_text())
    assert len(js["configurations"]) == len(stored["figures"]["configurations"])
    if stored["numerics_key"] != numerics_key():
        pytest.skip("the stored figures were made on a machine whose BLAS rounds differently "
                    f"(key {stored['numerics_key']}, here {numerics_key()}): the stances part within the IK's tolerance")
    found = differences(figures(js), stored["figures"])
    assert not found, f"{len(found)} figures changed, the first: " + "; ".join(found[:10])
