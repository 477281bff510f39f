"""Scenarios as values, and the one registry that the CLI, the demo, the reports and the planner read.

A `Scenario` holds what differs between scenarios as data: its scene and phases, the direction
its replay pages look from, the table its report prints, and any analysis it adds per phase.
Code that runs "a scenario" asks `scenario(name)` for it and never branches on the name.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

from mcwcm.exceptions import UnknownName

from .scenario import Phase, PhaseResult
from .scene import Scene


@dataclass(frozen=True)
class Scenario:
    """One scenario on a robot.

    Attributes:
        name: How the CLI and the reports name it, e.g. ``"wall-top"``.
        summary: One line for ``--help``.
        scene: Builds the scene (blocks and their contact surfaces).
        phases: Builds the contact phases, in order (placements, CoM targets, postures).
        camera_offset: Shape (3,), world frame: the direction replay pages look from (the distance
            frames the robot, see `playback.frame_view`).
        table: Formats the scenario's report (`report.run_scenario`) as text.
        phase_extras: ``(robot, result, spacing_search) -> dict`` of analysis added to each phase's
            record, or None.
        report_fields: Fields added to the report as they are (e.g. the chimney's wall spacing).
        source: What it was made from: a built-in scenario's name, or a scenario file's path
            (what an experiment file names it by; default: `name`).
    """

    name: str
    summary: str
    scene: Callable[[], Scene]
    phases: Callable[[], list[Phase]]
    camera_offset: tuple[float, float, float]
    table: Callable[[dict], str]
    phase_extras: Callable[[object, PhaseResult, bool], dict] | None = None
    report_fields: dict = field(default_factory=dict)
    source: str = ""

    def __post_init__(self) -> None:
        if not self.source:
            object.__setattr__(self, "source", self.name)


def registry() -> dict[str, Scenario]:
    """Every built-in scenario by name (imported here, so that each module can use the type)."""
    from . import chimney, wall_top

    return {s.name: s for s in (chimney.SCENARIO, wall_top.SCENARIO)}


def names() -> tuple[str, ...]:
    """The built-in scenarios' names, in the order the demo runs them."""
    return tuple(registry())


def scenario(name: str) -> Scenario:
    """The scenario of that name, or the one a scenario file (.yaml, .yml, .json) describes.

    Raises:
        UnknownName: No scenario has that name; the message lists those that do.
        ConfigError: The scenario file is missing or malformed (`scenario_file`).
    """
    from .scenario_file import is_scenario_file, load_scenario

    if is_scenario_file(name):
        return load_scenario(name)
    found = registry().get(name)
    if found is None:
        raise UnknownName(f"scenario must be one of {list(names())} or a scenario file (.yaml, .json), got {name!r}")
    return found
