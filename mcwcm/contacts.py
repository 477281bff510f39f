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
from .limits import MAX_COORDINATE, MAX_LENGTH, MAX_MU, MAX_SIDES, MAX_VERTICES, MIN_MU
from .linalg import rotation_from_z
from .tolerances import MIN_NORMAL_NORM
from .validation import (
    bounded_number,
    coordinates,
    positive_number,
    real_array,
    rotation_matrix,
    row_count,
    show,
    unit_vector,
    whole_number,
)

#: What the friction range is for, said where mu is refused.
_MU_RANGE = " (the range where a pyramid is resolved exactly; see mcwcm.limits)"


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


def check_friction(mu: object, sides: object, field_prefix: str) -> tuple[float, int]:
    """Mu and sides checked against the stated range (`mcwcm.limits`), named `{field_prefix}.mu` and `.sides`."""
    return (bounded_number(mu, f"{field_prefix}.mu", InvalidContact, MIN_MU, MAX_MU, _MU_RANGE),
            whole_number(sides, f"{field_prefix}.sides", InvalidContact, 3, MAX_SIDES))


def _rotated_generators(R: np.ndarray, mu: float, sides: int) -> np.ndarray:
    """R @ U: a pyramid's edges in the world frame. Shape (3, sides), read-only."""
    U = R @ pyramid_generators_local(mu, sides)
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
        field_prefix: How messages name this contact (e.g. ``contacts[2]``).
        surface: The name of the surface this contact is a corner of (a sole, a plate), ``""`` for
            a contact of its own. The surface builders set it; consumers group corners by it.
    """

    position: np.ndarray
    rotation: np.ndarray
    mu: float
    sides: int = 4
    name: str = ""
    field_prefix: str = field(default="contact", repr=False, compare=False)
    surface: str = field(default="", compare=False)

    def __post_init__(self) -> None:
        p = self.field_prefix
        R = rotation_matrix(self.rotation, f"{p}.rotation", InvalidContact)
        mu, sides = check_friction(self.mu, self.sides, p)
        position = coordinates(self.position, f"{p}.position", InvalidContact, MAX_COORDINATE)
        self._set(position, R, mu, sides, _rotated_generators(R, mu, sides))

    @classmethod
    def _trusted(cls, position: np.ndarray, rotation: np.ndarray, mu: float, sides: int, name: str, field_prefix: str,
                 generators: np.ndarray, surface: str = "") -> Contact:
        """A contact from values this module has already checked (a surface's corners share them)."""
        out = object.__new__(cls)
        out.__dict__.update(name=name, field_prefix=field_prefix, surface=surface)
        out._set(position, rotation, mu, sides, generators)
        return out

    def _set(self, position: np.ndarray, rotation: np.ndarray, mu: float, sides: int, generators: np.ndarray) -> None:
        if not isinstance(self.name, str):
            raise InvalidContact(f"{self.field_prefix}.name must be a string, got {show(self.name)}")
        if not isinstance(self.surface, str):
            raise InvalidContact(f"{self.field_prefix}.surface must be a string, got {show(self.surface)}")
        d = self.__dict__  # a frozen dataclass's fields, set once here
        d["position"], d["rotation"], d["mu"], d["sides"], d["_force_generators"] = position, rotation, mu, sides, generators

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
    R = rotation_from_z(n)  # orthonormal by construction: no check needed
    R.flags.writeable = False
    mu, sides = check_friction(mu, sides, field_prefix)
    position = coordinates(position, f"{field_prefix}.position", InvalidContact, MAX_COORDINATE)
    return Contact._trusted(position, R, mu, sides, name, field_prefix, _rotated_generators(R, mu, sides))


def polygon(
    center, rotation, vertices, mu: float, sides: int = 4, name: str = "", *, field_prefix: str = "contact"
) -> list[Contact]:
    """A flat convex surface contact: one point contact at each vertex, all with the surface's frame.

    The frame, mu and sides are checked once for the whole surface, and its corners share one
    array of rotated pyramid edges.

    Args:
        center: Shape (3,), world frame: the origin of the polygon's own coordinates.
        rotation: Shape (3, 3): columns are the polygon's x and y axes and its normal.
        vertices: Shape (V, 2), 3 <= V <= MAX_VERTICES, polygon coordinates in metres, in order
            around the polygon (either sense); the polygon must be convex with non-zero area.
        mu: Friction coefficient, > 0.
        sides: Number of pyramid sides, >= 3.
        name: The surface's name: its corners are named ``{name}[i]`` and have ``surface == name``.
        field_prefix: How messages name this surface.

    Returns:
        V contacts.
    """
    c = coordinates(center, f"{field_prefix}.center", InvalidContact, MAX_COORDINATE)
    R = rotation_matrix(rotation, f"{field_prefix}.rotation", InvalidContact)
    V = _vertices(vertices, f"{field_prefix}.vertices")
    return _surface(c, R, V, mu, sides, name, field_prefix)


def _surface(c: np.ndarray, R: np.ndarray, V: np.ndarray, mu: object, sides: object, name: str, field_prefix: str) -> list[Contact]:
    """The corner contacts of a checked surface frame (c, R) and convex vertices V (shape (V, 2))."""
    mu, sides = check_friction(mu, sides, field_prefix)
    P = (c[:, None] + R[:, :2] @ V.T).T  # corner positions, one per row
    if not float(np.max(np.abs(P))) <= MAX_COORDINATE:
        raise InvalidContact(f"{field_prefix}.vertices must keep every corner within ±{MAX_COORDINATE:g} m, got {show(P)}")
    P.flags.writeable = False
    U = _rotated_generators(R, mu, sides)
    return [Contact._trusted(P[i], R, mu, sides, f"{name}[{i}]", f"{field_prefix}.vertices[{i}]", U, name) for i in range(len(V))]


def _vertices(vertices: object, field_name: str) -> np.ndarray:
    """Polygon vertices: shape (V, 2), 3 <= V <= MAX_VERTICES, within ±MAX_LENGTH, convex."""
    count = row_count(vertices, field_name, InvalidContact, "of shape (V, 2) with V >= 3")
    if not 3 <= count <= MAX_VERTICES:
        raise InvalidContact(f"{field_name} must hold 3 to {MAX_VERTICES} vertices, got {count}")
    V = real_array(vertices, (count, 2), field_name, InvalidContact, MAX_LENGTH, " m")
    _check_convex(V, field_name)
    return V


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
        name: The surface's name: its corners are named ``{name}[0]`` to ``{name}[3]`` and have ``surface == name``.
        field_prefix: How messages name this surface.
    """
    a = positive_number(length, f"{field_prefix}.length", InvalidContact, MAX_LENGTH, " m") / 2.0
    b = positive_number(width, f"{field_prefix}.width", InvalidContact, MAX_LENGTH, " m") / 2.0
    c = coordinates(center, f"{field_prefix}.center", InvalidContact, MAX_COORDINATE)
    R = rotation_matrix(rotation, f"{field_prefix}.rotation", InvalidContact)
    corners = np.array([(a, b), (-a, b), (-a, -b), (a, -b)])  # convex by construction
    return _surface(c, R, corners, mu, sides, name, field_prefix)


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
