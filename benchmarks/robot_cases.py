"""The scenarios each benchmark runs per robot, and the ``--robot`` option that picks robots.

Talos runs the paper's two scenarios; G1 its two shipped scenario files. A robot without an entry
here is benchmarked on nothing (the option says so).
"""

from __future__ import annotations

from pathlib import Path

from mcwcm.robots.robots import robot_names

EXAMPLES = Path(__file__).resolve().parent.parent / "examples" / "scenarios"
#: Robot name -> the scenarios (built-in names or scenario files) its benchmarks run.
SCENARIOS = {
    "talos": ("wall-top", "chimney"),
    "g1": (str(EXAMPLES / "g1_step_up_rail.yaml"), str(EXAMPLES / "g1_chimney.yaml")),
}


#: The planner benchmark's variants of each robot's first scenario: the robustness objective, and a
#: fast pace (`--fast` s per phase). G1's step-up has no fast variant: at 0.15 s per phase its
#: swings are infeasible, and IPOPT takes minutes to say so.
PLANNER_VARIANTS = {"talos": ("robust", "fast"), "g1": ("robust",)}


def add_robot_option(parser) -> None:
    """``--robot NAME`` (repeatable; default: every robot with scenarios here)."""
    parser.add_argument("--robot", action="append", choices=[r for r in robot_names() if r in SCENARIOS],
                        help=f"benchmark this robot's scenarios (repeatable; default: {', '.join(SCENARIOS)})")


def chosen_scenarios(robots: list[str] | None) -> list[tuple[str, str]]:
    """(robot, scenario) of every case the chosen robots run, in order."""
    return [(robot, name) for robot in (robots or list(SCENARIOS)) for name in SCENARIOS[robot]]


def short_name(name: str) -> str:
    """A scenario's short name for a table: a built-in name, or a file's stem."""
    return Path(name).stem if name.endswith((".yaml", ".yml", ".json")) else name
