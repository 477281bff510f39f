"""The robots the project knows, by name: the one place a robot's name becomes a loaded `Robot`.

Each robot is a description file in `robots/descriptions/` (`description`); `robot_names()` lists
them, `load_robot(name)` builds one (cached), `robot_summary(name)` is its line in ``mcwcm robots``.
A robot is added by adding its file.
"""

from __future__ import annotations

import functools

import numpy as np

from mcwcm.exceptions import UnknownName

from .description import RobotDescription, description_files, read_description

#: The robot a scenario is for when it names none (the paper's robot).
DEFAULT_ROBOT = "talos"


def robot_names() -> tuple[str, ...]:
    """The robots' names (their description files'), sorted."""
    return tuple(description_files())


@functools.cache
def description(name: str) -> RobotDescription:
    """The robot's description (read once).

    Raises:
        UnknownName: No robot has that name; the message lists those that do.
        ConfigError: Its file is malformed.
    """
    files = description_files()
    if not isinstance(name, str) or name not in files:
        raise UnknownName(f"robot must be one of {list(files)}, got {name!r}")
    return read_description(files[name])


@functools.lru_cache(maxsize=4)
def load_robot(name: str, with_visuals: bool = False):
    """The robot called `name`, as a `Robot` (with its visual meshes when asked: for replay pages); cached.

    Raises:
        UnknownName: No robot has that name; the message lists those that do.
        MissingDependency: pinocchio or example-robot-data is not installed.
    """
    from .model_files import build_robot

    return build_robot(description(name), with_visuals=with_visuals)


def robot_summary(name: str) -> dict:
    """``{"name", "summary", "dof", "mass_kg", "height_m", "surfaces", "surface_sizes_m"}`` of a robot (loads it).

    ``dof`` counts the actuated joints (nv - 6); ``height_m`` is the reference posture's height,
    from the lowest to the highest point of its collision meshes; ``surface_sizes_m`` gives each
    surface's extent along its x and y axes (an edge's width is 0).
    """
    from .mesh_vertices import mesh_vertices

    robot = load_robot(name)
    robot.frame_origins(robot.q_reference)  # places the joints for the vertices
    points, _ = mesh_vertices(robot).world(robot.data)
    return {"name": robot.name, "summary": description(name).summary, "dof": robot.nv - 6, "mass_kg": robot.mass,
            "height_m": float(np.ptp(points[:, 2])), "surfaces": list(robot.surfaces),
            "surface_sizes_m": {name: list(s.size) for name, s in robot.surfaces.items()}}
