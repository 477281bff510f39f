"""Talos (PAL Robotics) from example-robot-data, with its contact surfaces measured from its meshes.

Model files: the `example-robot-data` package (data only, no Python loader). It installs the
URDFs, SRDFs and meshes under ``site-packages/cmeel.prefix/share/example-robot-data``; this
module finds them through the package's installed-files record and builds the model with
Pinocchio directly. We do not depend on `example-robot-data-loaders`: it pins an older data
release (5.0.0), and all it would add here is the path lookup below.

The model is ``talos_reduced.urdf`` with a free-flyer root (nq = 39, nv = 38, 90.27 kg) and the
SRDF's ``half_sitting`` reference configuration.

Surfaces (measured by `measure_surfaces` from the collision meshes, in metres):
- ``left_sole``/``right_sole``: the bottom face of ``leg_*_6_link``'s collision mesh (vertices
  within 1 mm of its lowest point), as the axis-aligned rectangle in ``*_sole_link``: x from
  -0.1030 to 0.0921 (length 0.1951), y from -0.0553 to 0.0621 on the left (mirrored on the
  right; width 0.1174), 0.4 mm below the sole frame.
- ``left_sole_front``/``right_sole_front``: the foot's front-bottom edge, 2 corners: the
  vertices of that mesh that lead (within 1 mm) in the direction (1, 0, -1)/√2 of the sole frame,
  i.e. where the foot touches a wall when its sole meets the wall at 45° (toe up). The toe is
  rounded, so this edge (x ≈ 0.100, z ≈ 0.0035, 0.1045 long) lies ahead of the bottom face's
  front edge; the rest of the foot is then at least 1 mm behind the wall.
- ``left_hand``/``right_hand``: the -x face of ``gripper_*_base_link``'s collision mesh (the
  same mesh on both sides), 57 mm from the frame: 0.0322 (along the gripper's z) × 0.0725, the
  bounding rectangle of the face's vertices (within 1 mm of its plane). It is the outermost part of
  the whole hand along -x (fingers and motors included). On the left it points backwards in
  half-sitting, hence downwards when the arm reaches forward; the right gripper's frame is the
  left's turned half a turn about z, so the right forearm rolls to put that face on a wall top.
"""

from __future__ import annotations

import functools
from importlib import metadata
from pathlib import Path

import numpy as np

from mcwcm.exceptions import MissingDependency

from .surfaces import RobotSurface, rectangle_corners, segment_corners

URDF = "robots/talos_data/robots/talos_reduced.urdf"
SRDF = "robots/talos_data/srdf/talos.srdf"
REFERENCE_CONFIGURATION = "half_sitting"
_INSTALL_HINT = "pip install example-robot-data pin"

#: Vertices within this distance of a face's plane belong to the face. The meshes' flat faces are
#: flat to about 1e-5 m; the next feature behind a face is centimetres away.
MESH_FACE_TOL = 1e-3


def data_directory() -> Path:
    """The installed ``share/`` directory holding ``example-robot-data/``.

    Raises:
        MissingDependency: example-robot-data is not installed.
    """
    try:
        dist = metadata.distribution("example-robot-data")
    except metadata.PackageNotFoundError:
        raise MissingDependency(f"the Talos model needs example-robot-data: {_INSTALL_HINT}") from None
    for entry in dist.files or ():
        if entry.as_posix().endswith(URDF):
            urdf = Path(dist.locate_file(entry))
            return urdf.parents[len(Path(URDF).parts)]
    raise MissingDependency(f"example-robot-data {dist.version} does not contain {URDF}: {_INSTALL_HINT}")


def _face_vertices(points: np.ndarray, axis: int, side: int) -> np.ndarray:
    """The vertices on the extreme face of a mesh along ±axis. Shape (p, 3)."""
    extreme = side * np.max(side * points[:, axis])
    return points[np.abs(points[:, axis] - extreme) < MESH_FACE_TOL]


def measure_surfaces(model, collision_model, q_reference) -> list[RobotSurface]:
    """Talos's six end-effector surfaces, from the collision meshes (see the module docstring).

    Args:
        model: The `pinocchio.Model` of Talos.
        collision_model: Its collision `pinocchio.GeometryModel` (meshes loaded).
        q_reference: Shape (nq,): the posture in which "backwards" is judged (half-sitting).
    """
    import pinocchio as pin

    data = model.createData()
    pin.framesForwardKinematics(model, data, q_reference)

    def vertices_in(frame: str, owner) -> np.ndarray:
        """The collision vertices of every geometry whose parent frame passes `owner`, in `frame`."""
        oMt = data.oMf[model.getFrameId(frame)]
        out = []
        for obj in collision_model.geometryObjects:
            if owner(model.frames[obj.parentFrame].name) and hasattr(obj.geometry, "vertices"):
                # a geometry's placement is relative to its parent *joint*
                M = oMt.actInv(data.oMi[obj.parentJoint] * obj.placement)
                out.append(np.asarray(obj.geometry.vertices()) @ M.rotation.T + M.translation)
        return np.concatenate(out)

    surfaces = []
    for side in ("left", "right"):
        sole_frame = f"{side}_sole_link"
        foot = vertices_in(sole_frame, lambda f, s=side: f == f"leg_{s}_6_link")
        bottom = _face_vertices(foot, 2, -1)
        lo, hi = bottom.min(axis=0), bottom.max(axis=0)
        source = f"leg_{side}_6_link's collision mesh"
        surfaces.append(
            RobotSurface(
                f"{side}_sole", sole_frame, np.diag([1.0, -1.0, -1.0]), [(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, lo[2]],
                rectangle_corners(hi[0] - lo[0], hi[1] - lo[1]), f"bottom face of {source}",
            )
        )
        # the front edge: where the mesh leads when the foot meets a wall with its sole at 45°
        edge_out = np.array([1.0, 0.0, -1.0]) / np.sqrt(2.0)
        support = foot @ edge_out
        edge = foot[support > support.max() - MESH_FACE_TOL]
        middle = edge.mean(axis=0)
        middle += (support.max() - middle @ edge_out) * edge_out  # onto the supporting plane
        middle[1] = (edge[:, 1].min() + edge[:, 1].max()) / 2
        edge_rotation = np.column_stack([[0.0, 1.0, 0.0], np.cross(edge_out, [0.0, 1.0, 0.0]), edge_out])
        surfaces.append(
            RobotSurface(
                f"{side}_sole_front", sole_frame, edge_rotation, middle,
                segment_corners(np.ptp(edge[:, 1])), f"front-bottom edge of {source} (its support along (1, 0, -1)/sqrt 2)",
            )
        )
        hand_frame = f"gripper_{side}_base_link"
        # the side of the gripper's x axis that points backwards in the reference posture
        sign = -1.0 if data.oMf[model.getFrameId(hand_frame)].rotation[0, 0] > 0 else 1.0
        face = _face_vertices(vertices_in(hand_frame, lambda f, s=side: f.startswith(f"gripper_{s}_")), 0, int(sign))
        lo, hi = face.min(axis=0), face.max(axis=0)
        # outward normal along sign * x; surface x along the gripper's z (towards the forearm)
        normal = np.array([sign, 0.0, 0.0])
        rotation = np.column_stack([[0.0, 0.0, 1.0], np.cross(normal, [0.0, 0.0, 1.0]), normal])
        plane = lo[0] if sign < 0 else hi[0]
        surfaces.append(
            RobotSurface(
                f"{side}_hand", hand_frame, rotation, [plane, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2],
                rectangle_corners(hi[2] - lo[2], hi[1] - lo[1]), f"{'-' if sign < 0 else '+'}x face of the {side} hand's collision meshes",
            )
        )
    return surfaces


#: The names of Talos's contact surfaces (`talos_surfaces`), known without loading the model: what
#: a scenario file's placements may name.
SURFACE_NAMES = tuple(f"{side}_{part}" for side in ("left", "right") for part in ("sole", "sole_front", "hand"))


@functools.lru_cache(maxsize=2)
def load_talos(with_visuals: bool = False):
    """Talos as a `mcwcm.robots.Robot` (cached: the meshes take about a second to load).

    Args:
        with_visuals: Also load the visual meshes (for playback).

    Raises:
        MissingDependency: pinocchio or example-robot-data is not installed.
    """
    try:
        import pinocchio as pin
    except ImportError:
        raise MissingDependency(f"the robot layer needs Pinocchio: {_INSTALL_HINT}") from None
    from .robot import Robot

    share = data_directory()
    root = share / "example-robot-data"
    types = [pin.GeometryType.COLLISION] + ([pin.GeometryType.VISUAL] if with_visuals else [])
    built = pin.buildModelsFromUrdf(str(root / URDF), str(share), pin.JointModelFreeFlyer(), geometry_types=types)
    model, collision_model = built[0], built[1]
    visual_model = built[2] if with_visuals else None
    pin.loadReferenceConfigurations(model, str(root / SRDF), False)
    q_reference = np.array(model.referenceConfigurations[REFERENCE_CONFIGURATION])
    return Robot("talos", model, collision_model, measure_surfaces(model, collision_model, q_reference), q_reference, visual_model,
                 str(root / URDF))
