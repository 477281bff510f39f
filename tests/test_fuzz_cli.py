"""A short seeded run of the CLI fuzzer (tools/fuzz_cli.py; the full run is 10,000 documents)."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tools"))  # the workers import it by name too
import fuzz_cli

FUZZ = vars(fuzz_cli)


def test_a_seeded_fuzz_run_ends_every_document_with_status_0_2_or_3_and_one_line():
    report = FUZZ["fuzz"](300, seed=11, workers=2)
    assert not report["failures"], report["failures"][:3]
    counts = report["counts"]
    assert sum(counts.values()) == 300 and counts.get("ok 0", 0) > 30 and counts.get("ok 2", 0) > 100


def test_the_fuzzer_generates_what_it_says():
    cases = [FUZZ["generate"](np.random.default_rng([5, i])) for i in range(400)]
    texts = "\n".join(c["text"] for c in cases)
    for sign in ("*a", "<<", "? [", ".nan", "1:30", "9" * 300, "sides: 64"):
        assert sign in texts, f"no generated document holds {sign!r}"
    assert any(c["suffix"] == ".json" for c in cases) and any("--com" in c["args"] for c in cases)


def test_a_few_documents_through_a_real_process():
    for i in range(3):
        result = FUZZ["run_subprocess"](FUZZ["generate"](np.random.default_rng([2026, i])))
        assert FUZZ["verdict"](result, time_limit=60.0).startswith("ok"), result
