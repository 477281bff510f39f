"""Where a robot surface goes: on which scene surface, at which point, turned which way."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mcwcm.exceptions import InvalidContact
from mcwcm.validation import real_array

from .scene import Scene, SceneSurface
from .surfaces import SURFACE_TO_CONTACT, RobotSurface


@dataclass(frozen=True)
class Placement:
    """A request: put robot surface `surface` on scene surface `on`.

    Attributes:
        surface: Name of the robot surface (e.g. ``"left_sole"``).
        on: Name of the scene surface (e.g. ``"ground"``).
        at: (u, v), metres: the point of the scene surface, along its tangent and bitangent from
            its centre, where the robot surface's frame origin goes (for an edge: its middle).
        heading: Shape (3,), world frame, or None: the direction the robot surface's x axis should
            point, projected onto the scene surface's plane. None leaves the turn about the normal
            free (inverse kinematics chooses it).
        mu: Friction coefficient, or None for the scene surface's own.
    """

    surface: str
    on: str
    at: tuple[float, float] = (0.0, 0.0)
    heading: tuple[float, float, float] | None = None
    mu: float | None = None


@dataclass(frozen=True, eq=False)
class Target:
    """A placement resolved against a robot and a scene: the pose the surface frame must reach.

    Attributes:
        surface: The robot surface.
        scene_surface: The scene surface it touches.
        rotation: Shape (3, 3), world frame: the surface frame's target orientation.
        position: Shape (3,), world frame: the surface frame's target origin.
        free_axes: Shape (f, 3), world frame, f in 0..1: the direction the surface may turn about
            (the normal, when the placement leaves its heading free).
        mu: Friction coefficient of its contacts.
    """

    surface: RobotSurface
    scene_surface: SceneSurface
    rotation: np.ndarray
    position: np.ndarray
    free_axes: np.ndarray
    mu: float

    @property
    def normal(self) -> np.ndarray:
        """Shape (3,), world frame: the contact normal (the scene surface's, into the robot)."""
        return self.scene_surface.normal


def resolve(placement: Placement, surface: RobotSurface, scene: Scene) -> Target:
    """The target pose of `placement` (validated: the point must lie on the scene surface)."""
    face = scene.surface(placement.on)
    field = f"placement of {placement.surface!r} on {placement.on!r}"
    u, v = real_array(placement.at, (2,), f"{field}.at", InvalidContact)
    half = np.array(face.extent) / 2.0
    if abs(u) > half[0] or abs(v) > half[1]:
        raise InvalidContact(f"{field}.at must lie within ±{half[0]:g} by ±{half[1]:g} m of the surface centre, got ({u:g}, {v:g})")
    mu = face.mu if placement.mu is None else placement.mu
    t, n = face.rotation[:, 0], face.rotation[:, 2]
    free = []
    if placement.heading is None:
        heading, free = t, [n]
    else:
        h = real_array(placement.heading, (3,), f"{field}.heading", InvalidContact)
        heading = h - (h @ n) * n
        if np.linalg.norm(heading) < 1e-6 * max(np.linalg.norm(h), 1e-300):
            raise InvalidContact(f"{field}.heading must not be along the surface normal {n.round(6).tolist()}, got {h.tolist()}")
    heading = heading / np.linalg.norm(heading)
    contact_rotation = np.column_stack([heading, np.cross(n, heading), n])
    rotation = contact_rotation @ SURFACE_TO_CONTACT
    return Target(surface, face, rotation, face.point(u, v), np.array(free).reshape(-1, 3), mu)
