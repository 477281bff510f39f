"""Scenarios as values, and the one registry that the CLI, the demo, the reports and the planner read.

A `Scenario` (`scenario_value`) holds what differs between scenarios as data: its scene and phases, the direction
its replay pages look from, the table its report prints, and any analysis it adds per phase.
Code that runs "a scenario" asks `scenario(name)` for it and never branches on the name.
"""

from __future__ import annotations

from mcwcm.exceptions import UnknownName

from . import chimney, wall_top
from .scenario_file import is_scenario_file, load_scenario
from .scenario_value import Scenario

__all__ = ["Scenario", "names", "registry", "scenario"]


def registry() -> dict[str, Scenario]:
    """Every built-in scenario by name."""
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
    if is_scenario_file(name):
        return load_scenario(name)
    found = registry().get(name)
    if found is None:
        raise UnknownName(f"scenario must be one of {list(names())} or a scenario file (.yaml, .json), got {name!r}")
    return found
