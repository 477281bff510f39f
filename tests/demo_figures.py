"""The demo's figures as plain numbers: what `mcwcm demo --json` prints, less what is measured.

Timings (``timing_ms``, ``wall_s``, ``tick_ms_median``, the planner's ``build_s`` and ``solve_s``)
and the paths of written files change from run to run; every other number the demo prints is a
result and must not change when the code is reorganised. `figures` keeps those; `numerics_key`
names the floating-point behaviour of the machine's linear algebra (see its docstring).

Run as a script, it writes the stored figures the test compares with:
``python tests/demo_figures.py OUT.json`` (it runs the whole demo, about two minutes).
"""

from __future__ import annotations

import hashlib
import json
import sys

import numpy as np

#: Keys whose values are measured, not computed: left out of the figures.
MEASURED = {"timing_ms", "wall_s", "tick_ms_median", "build_s", "solve_s", "replay_page", "files"}


def figures(demo: dict) -> dict:
    """The demo's JSON without its measured values (`MEASURED`), keys sorted."""
    if isinstance(demo, dict):
        return {k: figures(v) for k, v in sorted(demo.items()) if k not in MEASURED}
    if isinstance(demo, list):
        return [figures(v) for v in demo]
    return demo


def numerics_key() -> str:
    """A digest of a few BLAS and LAPACK results on fixed data.

    The stance IK and Qhull run thousands of such products; where two machines' BLAS kernels
    round differently (another instruction set picks another kernel), the IK's iterates part after
    many steps and the stances end apart within the IK's tolerance, so the figures that follow
    from them differ by more than rounding. Figures stored on one machine are therefore compared
    exactly only on a machine whose linear algebra gives the same bits.
    """
    rng = np.random.default_rng(7)
    A, B = rng.normal(size=(96, 96)), rng.normal(size=(96, 40))
    parts = [A @ B, np.linalg.solve(A, B), np.linalg.qr(A)[1], np.linalg.svd(A, compute_uv=False)]
    return hashlib.sha256(b"".join(np.ascontiguousarray(p).tobytes() for p in parts)).hexdigest()[:16]


def demo_json(out_dir: str) -> dict:
    """Run ``mcwcm demo --json --out out_dir`` in this process and return what it printed."""
    import contextlib
    import io

    from mcwcm.cli import main

    buffer, errors = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(buffer), contextlib.redirect_stderr(errors):
        status = main(["demo", "--json", "--out", out_dir])
    if status != 0:
        raise RuntimeError(f"mcwcm demo exited {status}: {errors.getvalue()[-2000:]}")
    return json.loads(buffer.getvalue())


if __name__ == "__main__":
    import tempfile
    from pathlib import Path

    # from a demo JSON already printed, or from a run of the demo
    demo = json.loads(Path(sys.argv[2]).read_text()) if len(sys.argv) == 3 else demo_json(tempfile.mkdtemp())
    stored = {"numerics_key": numerics_key(), "figures": figures(demo)}
    with open(sys.argv[1], "w") as f:
        json.dump(stored, f, indent=0, sort_keys=True)
