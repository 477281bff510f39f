"""The robots the project knows, by name: the one place a robot's name becomes a loaded `Robot`.

`load_robot("talos")` loads Talos (`talos.load_talos`); `robot_names()` lists the names a scenario,
an experiment or the command line may use. A robot is added by adding its loader here.
"""

from __future__ import annotations

from collections.abc import Callable

from mcwcm.exceptions import UnknownName

from . import talos

#: Each robot's loader: ``(with_visuals: bool) -> Robot`` (cached by the loader).
LOADERS: dict[str, Callable] = {"talos": talos.load_talos}


def robot_names() -> tuple[str, ...]:
    """The robots' names."""
    return tuple(LOADERS)


def load_robot(name: str, with_visuals: bool = False):
    """The robot called `name`, as a `Robot` (with its visual meshes when asked: for replay pages).

    Raises:
        UnknownName: No robot has that name; the message lists those that do.
        MissingDependency: pinocchio or example-robot-data is not installed.
    """
    loader = LOADERS.get(name)
    if loader is None:
        raise UnknownName(f"robot must be one of {list(LOADERS)}, got {name!r}")
    return loader(with_visuals=with_visuals)
