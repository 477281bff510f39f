"""Scenes: solid blocks whose faces are planar contact surfaces with a friction coefficient.

A `Block` is a box in the world. A `SceneSurface` is one face of a block, with its own frame
(third column = the face's outward normal, which is the normal of a contact on it: it points
from the surface into the robot), its extent and μ. A `Scene` is the blocks plus the named
surfaces; it also answers how deep a point is inside the solids (for keeping the robot off them).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from mcwcm.exceptions import InvalidContact, UnknownName
from mcwcm.validation import positive_number, real_array, rotation_matrix

_FACES = {"+x": (0, 1), "-x": (0, -1), "+y": (1, 1), "-y": (1, -1), "+z": (2, 1), "-z": (2, -1)}


def rotation_about_y(angle: float) -> np.ndarray:
    """The rotation by `angle` (rad) about the world y axis. Shape (3, 3)."""
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


@dataclass(frozen=True, eq=False)
class Block:
    """A solid box.

    Attributes:
        name: The block's name.
        center: Shape (3,), world frame, metres.
        rotation: Shape (3, 3): the box's axes in the world frame.
        size: Shape (3,), metres: full edge lengths along the box's axes.
    """

    name: str
    center: np.ndarray
    rotation: np.ndarray
    size: np.ndarray

    def __post_init__(self) -> None:
        f = f"block {self.name!r}"
        object.__setattr__(self, "center", real_array(self.center, (3,), f"{f}.center", InvalidContact))
        object.__setattr__(self, "rotation", rotation_matrix(self.rotation, f"{f}.rotation", InvalidContact))
        size = real_array(self.size, (3,), f"{f}.size", InvalidContact)
        if np.any(size <= 0):
            raise InvalidContact(f"{f}.size must be > 0 along every axis, got {size}")
        object.__setattr__(self, "size", size)

    def depth(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """How deep points are inside the box, and the way out.

        Args:
            points: Shape (p, 3), world frame.

        Returns:
            depth: Shape (p,), metres: > 0 inside (distance to the nearest face), <= 0 outside.
            out: Shape (p, 3), world frame: the unit outward normal of that nearest face.
        """
        local = (points - self.center) @ self.rotation
        gap = self.size / 2.0 - np.abs(local)
        axis = np.argmin(gap, axis=1)[:, None]
        depth = np.take_along_axis(gap, axis, axis=1)[:, 0]
        sign = np.where(np.take_along_axis(local, axis, axis=1)[:, 0] < 0.0, -1.0, 1.0)  # on the mid-plane: +
        return depth, self.rotation.T[axis[:, 0]] * sign[:, None]


@dataclass(frozen=True, eq=False)
class SceneSurface:
    """One face of a block, as a contact surface.

    Attributes:
        name: The surface's name, e.g. ``"wall.top"``.
        block: The block it is a face of.
        face: Which face: ``"+x"``, ``"-x"``, ``"+y"``, ``"-y"``, ``"+z"`` or ``"-z"`` (block axes).
        mu: Friction coefficient of contacts on it, > 0.
        rotation: Shape (3, 3), world frame: columns tangent, bitangent, outward normal (derived).
        center: Shape (3,), world frame: the face's centre (derived).
        extent: (length, width), metres, along the tangent and bitangent (derived).
    """

    name: str
    block: Block
    face: str
    mu: float
    rotation: np.ndarray = field(init=False)
    center: np.ndarray = field(init=False)
    extent: tuple[float, float] = field(init=False)

    def __post_init__(self) -> None:
        if self.face not in _FACES:
            raise InvalidContact(f"surface {self.name!r}.face must be one of {sorted(_FACES)}, got {self.face!r}")
        object.__setattr__(self, "mu", positive_number(self.mu, f"surface {self.name!r}.mu", InvalidContact))
        axis, sign = _FACES[self.face]
        a, b = (axis + 1) % 3, (axis + 2) % 3  # cyclic, so that [t, b, n] is right-handed
        R = self.block.rotation
        normal = sign * R[:, axis]
        tangent, bitangent = (R[:, a], R[:, b]) if sign > 0 else (R[:, b], R[:, a])
        rotation = np.column_stack([tangent, bitangent, normal])
        rotation.flags.writeable = False
        size = self.block.size
        extent = (float(size[a]), float(size[b])) if sign > 0 else (float(size[b]), float(size[a]))
        center = self.block.center + normal * size[axis] / 2.0
        center.flags.writeable = False
        object.__setattr__(self, "rotation", rotation)
        object.__setattr__(self, "center", center)
        object.__setattr__(self, "extent", extent)

    @property
    def normal(self) -> np.ndarray:
        """Shape (3,), world frame: the outward normal (into the robot for a contact)."""
        return self.rotation[:, 2]

    def point(self, u: float, v: float) -> np.ndarray:
        """The point at (u, v) metres from the centre along tangent and bitangent. Shape (3,)."""
        return self.center + u * self.rotation[:, 0] + v * self.rotation[:, 1]

    def contains(self, point, tol: float = 1e-6) -> bool:
        """Whether a world point lies on this face (in its plane and within its extent)."""
        local = (np.asarray(point, dtype=float) - self.center) @ self.rotation
        half = np.array(self.extent) / 2.0 + tol
        return bool(abs(local[2]) <= tol and abs(local[0]) <= half[0] and abs(local[1]) <= half[1])


class Scene:
    """Blocks and their named contact surfaces.

    Args:
        name: The scene's name.
        blocks: The solids (the robot must stay out of them).
        surfaces: The faces contacts may be made on; names must be unique.
    """

    def __init__(self, name: str, blocks: list[Block], surfaces: list[SceneSurface]) -> None:
        self.name = name
        self.blocks = tuple(blocks)
        names = [s.name for s in surfaces]
        if len(set(names)) != len(names):
            raise InvalidContact(f"scene {name!r} has duplicate surface names: {names}")
        self._surfaces = {s.name: s for s in surfaces}

    @property
    def surfaces(self) -> dict[str, SceneSurface]:
        """The contact surfaces by name."""
        return dict(self._surfaces)

    def surface(self, name: str) -> SceneSurface:
        """The surface called `name`. Raises UnknownName, listing the surfaces, if there is none."""
        try:
            return self._surfaces[name]
        except (KeyError, TypeError):
            raise UnknownName(f"scene {self.name!r} has no surface {name!r}; its surfaces are {sorted(self._surfaces)}") from None

    def depth_within(self, points: np.ndarray, band: float) -> tuple[np.ndarray, np.ndarray]:
        """`depth`, exact where it is >= -band; elsewhere -band and no way out (zeros).

        A point farther than `band` outside a block (along any of the block's axes) lies outside
        the world-axis box around the block grown by `band`, so only the points inside such a box
        are transformed: the IK, which cares about the few vertices near the scene, skips the
        thousands far from it.

        Args:
            points: Shape (p, 3), world frame.
            band: Metres, > 0.
        """
        depth = np.full(len(points), -band)
        out = np.zeros((len(points), 3))
        for block in self.blocks:
            reach = np.abs(block.rotation) @ (block.size / 2.0 + band)  # half extents of the grown box, world axes
            d = np.abs(points - block.center)
            idx = np.flatnonzero((d[:, 0] <= reach[0]) & (d[:, 1] <= reach[1]) & (d[:, 2] <= reach[2]))  # np.all(axis=1) is 3x slower
            if idx.size == 0:
                continue
            d, o = block.depth(points[idx])
            deeper = d > depth[idx]
            depth[idx[deeper]], out[idx[deeper]] = d[deeper], o[deeper]
        return depth, out

    def block_at(self, point) -> str | None:
        """The name of the block `point` (Shape (3,), world frame) lies deepest in, or None if it is in none."""
        p = np.asarray(point, dtype=float).reshape(1, 3)
        depths = [float(b.depth(p)[0][0]) for b in self.blocks]
        k = int(np.argmax(depths)) if depths else -1
        return self.blocks[k].name if k >= 0 and depths[k] > 0.0 else None

    def depth(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The deepest penetration of each point into any block, and the way out.

        Args:
            points: Shape (p, 3), world frame.

        Returns:
            depth: Shape (p,), metres (> 0 inside a block). out: Shape (p, 3), unit, world frame.
        """
        depth = np.full(len(points), -np.inf)
        out = np.zeros((len(points), 3))
        for block in self.blocks:
            d, o = block.depth(points)
            deeper = d > depth
            depth[deeper], out[deeper] = d[deeper], o[deeper]
        return depth, out


def box_surfaces(block: Block, faces: dict[str, str], mu: float) -> list[SceneSurface]:
    """The named faces of one block: `faces` maps a surface name to a face (``"+z"``...)."""
    return [SceneSurface(name, block, face, mu) for name, face in faces.items()]


def ground_block(size: float = 8.0, thickness: float = 0.2) -> Block:
    """Flat ground, its top face at z = 0, centred on the origin."""
    return Block("ground", [0.0, 0.0, -thickness / 2.0], np.eye(3), [size, size, thickness])


def chimney_scene(spacing: float, mu: float = 0.8, height: float = 3.0, length: float = 2.0, thickness: float = 0.3) -> Scene:
    """Two parallel vertical walls, their inner faces at y = ±spacing/2, no ground (the paper's section 6).

    The walls run along x for `length` and from z = 0 to z = `height`.
    """
    spacing = positive_number(spacing, "spacing", InvalidContact)
    half = spacing / 2.0 + thickness / 2.0
    left = Block("left_wall", [0.0, half, height / 2.0], np.eye(3), [length, thickness, height])
    right = Block("right_wall", [0.0, -half, height / 2.0], np.eye(3), [length, thickness, height])
    surfaces = box_surfaces(left, {"left_wall": "-y"}, mu) + box_surfaces(right, {"right_wall": "+y"}, mu)
    return Scene(f"chimney {spacing:g} m", [left, right], surfaces)


def wall_top_scene(
    mu: float = 0.8, wall_x: float = 0.45, wall_height: float = 1.2, incline_height: float = 0.3, incline_y=(-3.0, 3.0)
) -> Scene:
    """Ground, a wall in front (+x) with a top to hang from, and a 45° incline at its foot.

    Surfaces: ``ground`` (z = 0), ``incline`` (45°, rising towards the wall, over `incline_y`),
    ``wall.front`` (the vertical face x = `wall_x`, normal -x) and ``wall.top`` (z = `wall_height`).
    """
    wall_depth, wall_length = 0.4, 6.0
    ground = ground_block()
    wall = Block("wall", [wall_x + wall_depth / 2.0, 0.0, wall_height / 2.0], np.eye(3), [wall_depth, wall_length, wall_height])
    # the incline: a box turned 45° about y, its upper face from (wall_x - h, z = 0) to (wall_x, z = h)
    h = incline_height
    y0, y1 = incline_y
    side = h * np.sqrt(2.0)
    R = rotation_about_y(-np.pi / 4.0)  # box z axis -> (-1, 0, 1)/√2: the incline's normal
    top_center = np.array([wall_x - h / 2.0, (y0 + y1) / 2.0, h / 2.0])
    incline = Block("incline", top_center - R[:, 2] * side / 2.0, R, [side, y1 - y0, side])
    surfaces = (
        box_surfaces(ground, {"ground": "+z"}, mu)
        + box_surfaces(wall, {"wall.front": "-x", "wall.top": "+z"}, mu)
        + box_surfaces(incline, {"incline": "+z"}, mu)
    )
    return Scene("wall top", [ground, wall, incline], surfaces)
