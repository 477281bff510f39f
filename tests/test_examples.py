"""The scenario examples run end to end, headless, and report their self-check."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

pytestmark = pytest.mark.slow  # the example scripts on Talos

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


@pytest.mark.parametrize("script,phases", [("wall_top.py", 6), ("chimney.py", 3)])
def test_example_runs_and_checks_itself(tmp_path, script, phases):
    record = tmp_path / "record.json"
    res = subprocess.run([sys.executable, str(EXAMPLES / script), "--headless", "--json", str(record)],
                         capture_output=True, text=True, timeout=600, cwd=tmp_path)
    assert res.returncode == 0, res.stderr[-2000:]
    assert "self-check: every phase's W agrees with the LP" in res.stdout
    out = json.loads(record.read_text())
    assert len(out["phases"]) == phases and len(out["self_check"]) == phases
    assert all(c["disagreements"] == 0 and c["checked"] >= 100 for c in out["self_check"])


def test_example_writes_its_replay_page(tmp_path):
    page = tmp_path / "wall_top.html"
    res = subprocess.run([sys.executable, str(EXAMPLES / "wall_top.py"), "--headless", "--html", str(page)],
                         capture_output=True, text=True, timeout=600, cwd=tmp_path)
    assert res.returncode == 0, res.stderr[-2000:]
    assert page.stat().st_size > 1_000_000 and f"replay page: {page}" in res.stdout


def test_the_custom_experiment_example_is_short_runs_and_reports_every_phase(tmp_path):
    """examples/custom_experiment.py: at most 15 lines, builds its experiment from the typed value and
    prints one line per phase and its verdict; it exits 0 only when the run completed within 5 mm of slip."""
    script = EXAMPLES / "custom_experiment.py"
    assert len(script.read_text().splitlines()) <= 15
    res = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, timeout=900, cwd=tmp_path)
    assert res.returncode == 0, res.stdout[-2000:] + res.stderr[-2000:]
    lines = res.stdout.strip().splitlines()
    assert len(lines) == 4 and all("tracking" in line and "slip" in line for line in lines[:3])  # the chimney's 3 phases
    assert lines[-1] == "completed, no phase slipped past 5 mm"
