"""The robot's collision-mesh vertices, each in its joint's frame, for keeping the robot out of the scene."""

from __future__ import annotations

import weakref

import numpy as np

from .robot import Robot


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

    def world(self, data) -> tuple[np.ndarray, np.ndarray]:
        """All vertices in the world frame, Shape (p, 3), and the joint of each (`owner`), Shape (p,)."""
        out = [P @ data.oMi[j].rotation.T + data.oMi[j].translation for j, P in zip(self.joints, self.points, strict=True)]
        return np.concatenate(out), self.owner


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
