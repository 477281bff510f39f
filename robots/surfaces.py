"""End-effector surfaces: the flat patches of a robot that touch the scene.

A surface is a frame fixed to one link of the robot, whose z axis is the surface's *outward*
normal (out of the robot, into the scene), with the contact points ("corners") lying in its
x-y plane. A contact on a surface has the opposite normal: the scene's normal, pointing into the
robot (the contact convention of docs/architecture.md).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mcwcm.exceptions import InvalidContact
from mcwcm.validation import real_array, rotation_matrix

#: Turns a surface frame (z out of the robot) into the frame of a contact on it (z into the
#: robot): a half turn about x, so the contact's tangent is the surface's x axis.
SURFACE_TO_CONTACT = np.diag([1.0, -1.0, -1.0])
SURFACE_TO_CONTACT.flags.writeable = False


@dataclass(frozen=True, eq=False)
class RobotSurface:
    """A flat patch of one link, with the points where it can push.

    Attributes:
        name: The surface's name, e.g. ``"left_sole"``.
        frame: The robot frame (link) it is fixed to, e.g. ``"left_sole_link"``.
        rotation_local: Shape (3, 3): the surface frame in `frame`; third column = outward normal.
        position_local: Shape (3,), metres: the surface frame's origin in `frame`.
        corners: Shape (c, 3), metres, in the surface frame (z = 0): the contact points.
        source: Where the dimensions come from (which mesh, which face), for the record.
    """

    name: str
    frame: str
    rotation_local: np.ndarray
    position_local: np.ndarray
    corners: np.ndarray
    source: str = ""

    def __post_init__(self) -> None:
        f = f"surface {self.name!r}"
        object.__setattr__(self, "rotation_local", rotation_matrix(self.rotation_local, f"{f}.rotation_local", InvalidContact))
        object.__setattr__(self, "position_local", real_array(self.position_local, (3,), f"{f}.position_local", InvalidContact))
        corners = np.asarray(self.corners, dtype=float)
        if corners.ndim != 2 or corners.shape[1] != 3 or len(corners) < 1:
            raise InvalidContact(f"{f}.corners must have shape (c, 3) with c >= 1, got shape {corners.shape}")
        corners = real_array(corners, corners.shape, f"{f}.corners", InvalidContact)
        if np.any(np.abs(corners[:, 2]) > 1e-12):
            raise InvalidContact(f"{f}.corners must lie in the surface plane (z = 0), got z = {corners[:, 2]}")
        object.__setattr__(self, "corners", corners)

    @property
    def size(self) -> tuple[float, float]:
        """Extent of the corners along the surface's x and y axes, metres."""
        span = np.ptp(self.corners, axis=0)
        return float(span[0]), float(span[1])


def rectangle_corners(length: float, width: float) -> np.ndarray:
    """The 4 corners (±length/2, ±width/2, 0) of a rectangle centred on its frame. Shape (4, 3)."""
    a, b = length / 2.0, width / 2.0
    return np.array([[a, b, 0.0], [-a, b, 0.0], [-a, -b, 0.0], [a, -b, 0.0]])


def segment_corners(length: float) -> np.ndarray:
    """The 2 ends (±length/2, 0, 0) of an edge centred on its frame. Shape (2, 3)."""
    return np.array([[length / 2.0, 0.0, 0.0], [-length / 2.0, 0.0, 0.0]])
