"""The scenario as a value: what differs between scenarios, as data (`scenarios` is their registry).

A module of its own below the scenarios themselves (`chimney`, `wall_top`, `scenario_file`) and
the registry that imports them, so that the imports go one way.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

from .robots import DEFAULT_ROBOT
from .scenario import PhaseResult, ScenarioPhase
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
            frames the robot, see `playback.frame_view`); None: a direction from which no block
            of the scene hides the robot (`view.clear_direction`).
        table: Formats the scenario's report (`report.run_scenario`) as text.
        phase_extras: ``(robot, result, spacing_search) -> dict`` of analysis added to each phase's
            record, or None.
        report_fields: Fields added to the report as they are (e.g. the chimney's wall spacing).
        source: What it was made from: a built-in scenario's name, or a scenario file's path
            (what an experiment file names it by; default: `name`).
        robot: The robot it is for (`robots.robot_names`): its scene is sized for that robot.
    """

    name: str
    summary: str
    scene: Callable[[], Scene]
    phases: Callable[[], list[ScenarioPhase]]
    camera_offset: tuple[float, float, float] | None
    table: Callable[[dict], str]
    phase_extras: Callable[[object, PhaseResult, bool], dict] | None = None
    report_fields: dict = field(default_factory=dict)
    source: str = ""
    robot: str = DEFAULT_ROBOT

    def __post_init__(self) -> None:
        if not self.source:
            object.__setattr__(self, "source", self.name)
