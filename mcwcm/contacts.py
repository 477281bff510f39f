"""Point contacts with linearised Coulomb friction (the paper's eq. 3) and surface contacts.

A contact's frame R has the tangent t, the bitangent b and the normal n as columns; n points from
the surface into the robot (along the normal force the environment applies). All vectors are in
the world frame, in metres.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from .exceptions import InvalidContact
from .linalg import rotation_from_z
from .tolerances import MIN_NORMAL_NORM
from .validation import positive_number, real_array, rotation_matrix, unit_vector, whole_number


@lru_cache(maxsize=1024)
def pyramid_generators_local(mu: float, sides: int) -> np.ndarray:
    """Edges of the linearised friction cone in the contact frame (the paper's eq. 3).

    u_i = (mu cos(2 pi (i - 1/2) / m), mu sin(2 pi (i - 1/2) / m), 1) for i = 1..m: the edges lie
    on the Coulomb cone, so the pyramid is an outer approximation of it.

    Args:
        mu: Friction coefficient, > 0.
        sides: Number of pyramid sides m, >= 3.

    Returns:
        Shape (3, m), contact frame, newtons per newton of normal force; read-only (cached).
    """
    angles = 2.0 * np.pi * (np.arange(1, sides + 1) - 0.5) / sides
    U = np.vstack([mu * np.cos(angles), mu * np.sin(angles), np.ones(sides)])
    U.flags.writeable = False
    return U


@dataclass(frozen=True, eq=False)
class Contact:
    """One unilateral point contact with a friction pyramid.

    Attributes:
        position: Shape (3,), world frame, metres.
        rotation: Shape (3, 3), world frame; columns tangent, bitangent, normal.
        mu: Friction coefficient, > 0.
        sides: Number of pyramid sides, >= 3.
        name: Free text, used in messages and outputs.
    """

    position: np.ndarray
    rotation: np.ndarray
    mu: float
    sides: int = 4
    name: str = ""
    field_prefix: str = field(default="contact", repr=False, compare=False)

    def __post_init__(self) -> None:
        p = self.field_prefix
        object.__setattr__(self, "position", real_array(self.position, (3,), f"{p}.position", InvalidContact))
        object.__setattr__(self, "rotation", rotation_matrix(self.rotation, f"{p}.rotation", InvalidContact))
        object.__setattr__(self, "mu", positive_number(self.mu, f"{p}.mu", InvalidContact))
        object.__setattr__(self, "sides", whole_number(self.sides, f"{p}.sides", InvalidContact, 3))
        if not isinstance(self.name, str):
            raise InvalidContact(f"{p}.name must be a string, got {self.name!r}")
        U = self.rotation @ pyramid_generators_local(self.mu, self.sides)
        U.flags.writeable = False
        object.__setattr__(self, "_force_generators", U)

    @property
    def normal(self) -> np.ndarray:
        """Shape (3,), world frame: the third column of the rotation."""
        return self.rotation[:, 2]

    def force_generators(self) -> np.ndarray:
        """The pyramid's edges in the world frame, R @ U. Shape (3, sides), read-only."""
        return self._force_generators

    def __repr__(self) -> str:
        pos = np.array2string(self.position, precision=4)
        normal = np.array2string(self.normal, precision=4)
        return f"Contact(name={self.name!r}, position={pos}, normal={normal}, mu={self.mu:g}, sides={self.sides})"


def point_contact(position, normal, mu: float, sides: int = 4, name: str = "", *, field_prefix: str = "contact") -> Contact:
    """A point contact from its normal.

    The tangent frame is the smallest rotation taking the world z axis onto the normal
    (`mcwcm.linalg.rotation_from_z`): on flat ground (normal +z) the tangent is world x and the
    bitangent world y. This fixes how the pyramid is turned about the normal.

    Args:
        position: Shape (3,), world frame, metres.
        normal: Shape (3,), any non-zero length; points from the surface into the robot.
        mu: Friction coefficient, > 0.
        sides: Number of pyramid sides, >= 3.
        name: Free text.
        field_prefix: How messages name this contact (e.g. ``contacts[2]``).
    """
    n = unit_vector(normal, f"{field_prefix}.normal", InvalidContact, MIN_NORMAL_NORM)
    return Contact(position, rotation_from_z(n), mu, sides, name, field_prefix)


def polygon(
    center, rotation, vertices, mu: float, sides: int = 4, name: str = "", *, field_prefix: str = "contact"
) -> list[Contact]:
    """A flat convex surface contact: one point contact at each vertex, all with the surface's frame.

    Args:
        center: Shape (3,), world frame: the origin of the polygon's own coordinates.
        rotation: Shape (3, 3): columns are the polygon's x and y axes and its normal.
        vertices: Shape (V, 2), V >= 3, polygon coordinates in metres, in order around the polygon
            (either sense); the polygon must be convex with non-zero area.
        mu: Friction coefficient, > 0.
        sides: Number of pyramid sides, >= 3.
        name: The vertices are named ``{name}[i]``.
        field_prefix: How messages name this surface.

    Returns:
        V contacts.
    """
    c = real_array(center, (3,), f"{field_prefix}.center", InvalidContact)
    R = rotation_matrix(rotation, f"{field_prefix}.rotation", InvalidContact)
    V = np.asarray(vertices, dtype=float) if not isinstance(vertices, str) else None
    if V is None or V.ndim != 2 or V.shape[1] != 2 or V.shape[0] < 3:
        raise InvalidContact(f"{field_prefix}.vertices must have shape (V, 2) with V >= 3, got {vertices!r}")
    V = real_array(V, V.shape, f"{field_prefix}.vertices", InvalidContact)
    _check_convex(V, f"{field_prefix}.vertices")
    return [
        Contact(c + R[:, :2] @ v, R, mu, sides, f"{name}[{i}]", f"{field_prefix}.vertices[{i}]")
        for i, v in enumerate(V)
    ]


def rectangle(
    center, rotation, length: float, width: float, mu: float, sides: int = 4, name: str = "", *, field_prefix: str = "contact"
) -> list[Contact]:
    """A rectangular surface contact (a sole, a palm): its 4 corners.

    The corners are center +- length/2 along the first column of rotation and +- width/2 along the
    second, in the order (+,+), (-,+), (-,-), (+,-), named ``{name}[0]`` to ``{name}[3]``.

    Args:
        center: Shape (3,), world frame, metres.
        rotation: Shape (3, 3); the third column is the surface normal.
        length: Extent along the first column, metres, > 0.
        width: Extent along the second column, metres, > 0.
        mu: Friction coefficient, > 0.
        sides: Number of pyramid sides, >= 3.
        name: Prefix of the corner names.
        field_prefix: How messages name this surface.
    """
    a = positive_number(length, f"{field_prefix}.length", InvalidContact) / 2.0
    b = positive_number(width, f"{field_prefix}.width", InvalidContact) / 2.0
    corners = [(a, b), (-a, b), (-a, -b), (a, -b)]
    return polygon(center, rotation, corners, mu, sides, name, field_prefix=field_prefix)


def _check_convex(V: np.ndarray, field_name: str) -> None:
    """Raise unless the closed polygon V (in order) is convex with non-zero area."""
    edges = np.roll(V, -1, axis=0) - V
    scale = float(np.max(np.linalg.norm(edges, axis=1)))
    if scale == 0.0:
        raise InvalidContact(f"{field_name} must span a non-zero area, got all vertices equal")
    nxt = np.roll(edges, -1, axis=0)
    turns = edges[:, 0] * nxt[:, 1] - edges[:, 1] * nxt[:, 0]
    tol = 1e-12 * scale * scale
    if np.any(turns > tol) and np.any(turns < -tol):
        raise InvalidContact(f"{field_name} must be a convex polygon in order, got a reflex or crossing vertex")
    area2 = float(np.sum(V[:, 0] * np.roll(V, -1, axis=0)[:, 1] - V[:, 1] * np.roll(V, -1, axis=0)[:, 0]))
    if abs(area2) <= tol:
        raise InvalidContact(f"{field_name} must span a non-zero area, got collinear vertices")
    if abs(float(np.sum(np.arctan2(turns, np.einsum("ij,ij->i", edges, nxt))))) > 2 * np.pi + 1e-9:
        raise InvalidContact(f"{field_name} must be a simple convex polygon, got one that winds more than once")
