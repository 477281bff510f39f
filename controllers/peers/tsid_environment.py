"""Where TSID's own Python environment is, and how to make it.

TSID 1.7.1's wheels are built against Pinocchio 3.4 (with older urdfdom and tinyxml2 builds), and
the project runs Pinocchio 4: the two cannot share an environment. `make_environment` creates a
virtual environment with exactly `REQUIREMENTS` (wheels only, no builds); `tsid_python` finds its
interpreter: ``$MCWCM_TSID_PYTHON`` if set, else ``.venv-tsid`` at the repository's root.
`python controllers/peers/tsid_environment.py [PATH]` makes it (this file needs only the standard
library, so it runs before the project is installed).
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

#: What TSID's environment holds. Plain `pip install tsid` picks Pinocchio 3.7 and newer cmeel
#: libraries, and `import tsid` then fails on a missing shared library; these pins import.
REQUIREMENTS = ("tsid==1.7.1", "pin==3.4.0", "cmeel-urdfdom<5", "cmeel-tinyxml2<11")
#: The environment's default place: beside the project's `.venv`.
DEFAULT_ENVIRONMENT = Path(__file__).resolve().parents[2] / ".venv-tsid"
ENV_VARIABLE = "MCWCM_TSID_PYTHON"


def tsid_python() -> str | None:
    """The TSID environment's Python, or None where there is none."""
    given = os.environ.get(ENV_VARIABLE)
    if given:
        return given if Path(given).exists() else None
    python = _python_in(DEFAULT_ENVIRONMENT)
    return str(python) if python.exists() else None


def _python_in(environment: Path) -> Path:
    """A virtual environment's interpreter."""
    return environment / ("Scripts/python.exe" if sys.platform == "win32" else "bin/python")


def make_environment(path: Path = DEFAULT_ENVIRONMENT, python: str = sys.executable) -> str:
    """Create the environment at `path` (if it has no Python yet) and install `REQUIREMENTS`; its Python."""
    path = Path(path)
    bin_python = _python_in(path)
    if not bin_python.exists():
        subprocess.run([python, "-m", "venv", str(path)], check=True)
    subprocess.run([str(bin_python), "-m", "pip", "install", "-q", "--only-binary", ":all:", *REQUIREMENTS], check=True)
    subprocess.run([str(bin_python), "-c", "import tsid.tsid_pywrap"], check=True)
    return str(bin_python)


if __name__ == "__main__":  # python controllers/peers/tsid_environment.py [PATH]: needs only the standard library
    print(make_environment(Path(sys.argv[1]) if len(sys.argv) > 1 else DEFAULT_ENVIRONMENT))
