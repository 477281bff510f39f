"""A robot surface measured from its link's meshes: the face (or edge) a mesh leads with along a direction.

A robot description (`description`) names, for each contact surface, the frame it is fixed to, the
links whose meshes make it, and the outward direction it faces in that frame. The surface is
then where those meshes lead along the direction:

- a **rectangle** (a sole, a palm): the vertices within `band` of the supporting plane, their
  bounding rectangle in that plane, its x axis along the description's `x_axis` (projected into
  the plane), its centre at the middle of their extent;
- an **edge** (a foot's front-bottom edge, for a foot meeting a wall at an angle): the same band,
  read as a segment along `x_axis`, centred on the middle of its extent along the segment and on
  the band's mean across it.

The surface frame's columns are (x, n × x, n) with n the outward normal, so that a contact on it
has the normal pointing into the robot (`surfaces.SURFACE_TO_CONTACT`).
"""

from __future__ import annotations

from dataclasses import dataclass
from fnmatch import fnmatchcase

import numpy as np

from mcwcm.exceptions import ConfigError

from .surfaces import RobotSurface, rectangle_corners, segment_corners

#: Vertices within this distance of a face's plane belong to the face (metres). Machined faces of a
#: link's mesh are flat to about 1e-5 m, and the next feature behind one is centimetres away.
MESH_FACE_TOL = 1e-3
#: A measured direction and its x axis must be at least this far from parallel (sine of the angle).
MIN_AXIS_SINE = 1e-6


@dataclass(frozen=True)
class SurfaceSpec:
    """How to find one contact surface on a robot's meshes.

    Attributes:
        name: The surface's name (``left_sole``...).
        frame: The robot frame it is fixed to (a link).
        links: The links whose meshes make it; a name ending in ``*`` matches every link it begins.
        normal: Shape (3,), in `frame`: the surface's outward direction (normalised when measured).
        x_axis: Shape (3,), in `frame`: the surface's x direction (projected off the normal).
        shape: ``"rectangle"`` or ``"edge"``.
        band: Vertices this close to the supporting plane (metres) make the face.
        source: Where the measurement comes from, for the record (e.g. "bottom face of the foot").
    """

    name: str
    frame: str
    links: tuple[str, ...]
    normal: tuple[float, float, float]
    x_axis: tuple[float, float, float]
    shape: str = "rectangle"
    band: float = MESH_FACE_TOL
    source: str = ""


def link_vertices(model, data, geometry_model, frame: str, links: tuple[str, ...]) -> np.ndarray:
    """The vertices of every mesh whose parent frame matches `links`, in `frame`. Shape (p, 3).

    `data` holds the frames' placements (any configuration: the links and the frame move together
    when they are one rigid body, which is what a surface's links must be).

    Raises:
        ConfigError: No mesh of those links has vertices.
    """
    oMt = data.oMf[model.getFrameId(frame)]
    out = []
    for obj in geometry_model.geometryObjects:
        owner = model.frames[obj.parentFrame].name
        if any(fnmatchcase(owner, pattern) for pattern in links) and hasattr(obj.geometry, "vertices"):
            M = oMt.actInv(data.oMi[obj.parentJoint] * obj.placement)  # a geometry's placement is relative to its joint
            out.append(np.asarray(obj.geometry.vertices()) @ M.rotation.T + M.translation)
    if not out:
        raise ConfigError(f"surface frame {frame!r}: no mesh of the links {list(links)} has vertices to measure")
    return np.concatenate(out)


def measure_surface(spec: SurfaceSpec, vertices: np.ndarray) -> RobotSurface:
    """The surface `spec` describes, from its links' vertices in its frame (`link_vertices`)."""
    n = np.asarray(spec.normal, dtype=float)
    n = n / np.linalg.norm(n)
    x = np.asarray(spec.x_axis, dtype=float)
    x = x - (x @ n) * n
    if np.linalg.norm(x) < MIN_AXIS_SINE:
        raise ConfigError(f"surface {spec.name!r}: x_axis must not be parallel to normal")
    x = x / np.linalg.norm(x)
    y = np.cross(n, x)
    height = vertices @ n
    support = height.max()
    face = vertices[height > support - spec.band]
    a, b = face @ x, face @ y
    if spec.shape == "edge":
        middle = face.mean(axis=0)
        middle += (support - middle @ n) * n  # onto the supporting plane
        middle += ((a.min() + a.max()) / 2 - middle @ x) * x
        return RobotSurface(spec.name, spec.frame, np.column_stack([x, y, n]), middle, segment_corners(np.ptp(a)), spec.source)
    centre = x * ((a.min() + a.max()) / 2) + y * ((b.min() + b.max()) / 2) + n * support
    return RobotSurface(spec.name, spec.frame, np.column_stack([x, y, n]), centre, rectangle_corners(np.ptp(a), np.ptp(b)),
                        spec.source)
