"""The robot's collision-mesh vertices, each in its joint's frame, for keeping the robot out of the scene."""

from __future__ import annotations

import weakref
from dataclasses import dataclass

import numpy as np

from .robot import Robot
from .scene import Scene

#: Metres added to each mesh's bounding sphere before it is tested against the scene: the sphere
#: bounds the vertices exactly, but its centre and the vertices are transformed separately, and
#: their rounding (about 1e-15 m at a few metres) must not drop a vertex on the sphere.
SPHERE_MARGIN = 1e-9


@dataclass(frozen=True, eq=False)
class NearScene:
    """The vertices that may be within a band of the scene, and their depths (`MeshVertices.near`).

    Attributes:
        index: Shape (c,), ascending: which vertices (in `MeshVertices.world`'s order).
        points: Shape (c, 3), world frame. depth, out: Shape (c,), (c, 3): `Scene.depth_within`
            of those points. Every vertex not listed is farther than the band outside every block.
    """

    index: np.ndarray
    points: np.ndarray
    depth: np.ndarray
    out: np.ndarray


class MeshVertices:
    """Every collision-mesh vertex of the robot, kept in its joint's frame.

    Attributes:
        joints: The joint of each mesh. points: Per mesh, Shape (n, 3), in its joint's frame.
        owner: Shape (p,): the joint of every vertex, in `world`'s order (it never changes).
    """

    def __init__(self, robot: Robot) -> None:
        geometry = robot.collision_model
        joints, points = [], []
        for obj in geometry.geometryObjects:
            try:
                V = np.asarray(obj.geometry.vertices())
            except AttributeError:  # primitives (the wrists' cylinders, the camera's box)
                V = _primitive_corners(obj.geometry)
            if V is None or len(V) == 0:
                continue
            M = obj.placement  # relative to the parent joint
            joints.append(obj.parentJoint)
            points.append(V @ M.rotation.T + M.translation)
        self.joints = joints
        self.points = points
        self.owner = np.concatenate([np.full(len(P), j) for j, P in zip(joints, points, strict=True)])
        ends = np.cumsum([len(P) for P in points])
        self._ranges = [np.arange(e - len(P), e) for e, P in zip(ends, points, strict=True)]
        # each mesh's bounding sphere in its joint's frame: the centre of its box, the farthest vertex
        self._centres = np.array([(P.min(axis=0) + P.max(axis=0)) / 2.0 for P in points]).reshape(-1, 3)
        self._radii = np.array([np.linalg.norm(P - c, axis=1).max() for P, c in zip(points, self._centres, strict=True)])

    def world(self, data) -> tuple[np.ndarray, np.ndarray]:
        """All vertices in the world frame, Shape (p, 3), and the joint of each (`owner`), Shape (p,)."""
        out = [P @ data.oMi[j].rotation.T + data.oMi[j].translation for j, P in zip(self.joints, self.points, strict=True)]
        return np.concatenate(out), self.owner

    def near(self, data, scene: Scene, band: float) -> NearScene:
        """The vertices of the meshes whose bounding spheres come within `band` of a block, and their depths.

        The same depths `scene.depth_within(world(data)[0], band)` gives at those vertices, without
        placing the meshes far from every block: a sphere wholly outside the world-axis box around
        a block grown by `band` holds no vertex less than `band` outside it, and every vertex not
        listed would have had depth -band.

        Args:
            data: Pinocchio data with the joints placed (`data.oMi`).
            scene: The blocks.
            band: Metres, > 0.
        """
        R = np.array([data.oMi[j].rotation for j in self.joints]).reshape(-1, 3, 3)
        t = np.array([data.oMi[j].translation for j in self.joints]).reshape(-1, 3)
        centres = np.einsum("mij,mj->mi", R, self._centres) + t
        spheres = (self._radii + SPHERE_MARGIN)[:, None]
        close = np.zeros(len(self.joints), dtype=bool)
        for block in scene.blocks:
            # a point less than `band` outside the block lies in the block grown by `band` along its
            # own axes, whose world-axis half extents these are (as in `Scene.depth_within`)
            half = np.abs(block.rotation) @ (block.size / 2.0 + band)
            close |= np.all(np.abs(centres - block.center) <= half + spheres, axis=1)
        meshes = np.flatnonzero(close)
        if meshes.size == 0:
            return NearScene(np.zeros(0, dtype=int), np.zeros((0, 3)), np.zeros(0), np.zeros((0, 3)))
        points = np.concatenate([self.points[m] @ R[m].T + t[m] for m in meshes])
        depth, out = scene.depth_within(points, band)
        return NearScene(np.concatenate([self._ranges[m] for m in meshes]), points, depth, out)


def _primitive_corners(geometry) -> np.ndarray | None:
    """Corners of the bounding box of a primitive shape, or None if it has no box."""
    if hasattr(geometry, "halfSide"):  # a box
        h = np.asarray(geometry.halfSide)
        return np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * h
    if hasattr(geometry, "radius") and hasattr(geometry, "halfLength"):
        r, h = geometry.radius, geometry.halfLength
        return np.array([[sx * r, sy * r, sz * h] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
    return None


# per robot object, dropped with it (an id()-keyed dict would hand a new robot a dead one's vertices)
_CACHE: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def mesh_vertices(robot: Robot) -> MeshVertices:
    """The robot's `MeshVertices`, read once per robot object."""
    if robot not in _CACHE:
        _CACHE[robot] = MeshVertices(robot)
    return _CACHE[robot]
