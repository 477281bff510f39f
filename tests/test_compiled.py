"""`kernel`: compiled for its declared types, cached on disk, and a first compilation says so."""

from __future__ import annotations

import subprocess
import sys
import textwrap

from mcwcm.controllers.compiled import COMPILING

KERNEL_MODULE = textwrap.dedent('''
    import numpy as np
    from mcwcm.controllers.compiled import FLOAT, VECTOR, kernel

    @kernel(VECTOR, FLOAT)
    def scaled(x, s):
        return s * x

    assert scaled(np.arange(3.0), 2.0).tolist() == [0.0, 2.0, 4.0]
    try:
        scaled(np.arange(3), 2.0)  # int64: not a declared type
    except TypeError:
        print("refused")
''')


def _run(folder):
    return subprocess.run([sys.executable, "-c", "import tiny_kernel"], cwd=folder, capture_output=True, text=True,
                          timeout=120, env={"PYTHONPATH": str(folder), "PATH": "/usr/bin:/bin"})


def test_a_first_compilation_says_so_and_a_cached_one_is_silent(tmp_path):
    (tmp_path / "tiny_kernel.py").write_text(KERNEL_MODULE)
    first = _run(tmp_path)
    assert first.returncode == 0, first.stderr
    assert COMPILING in first.stderr and first.stdout.strip() == "refused"
    second = _run(tmp_path)
    assert second.returncode == 0, second.stderr
    assert COMPILING not in second.stderr and second.stdout.strip() == "refused"
    assert list((tmp_path / "__pycache__").glob("tiny_kernel.scaled-*.nbi"))  # numba's index, next to the source
