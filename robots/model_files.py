"""Building a `Robot` from its description: the URDF and meshes of example-robot-data, with Pinocchio.

Model files: the `example-robot-data` package (data only, no Python loader). It installs the
URDFs, SRDFs and meshes under ``site-packages/cmeel.prefix/share/example-robot-data``; this
module finds them through the package's installed-files record and builds the model with
Pinocchio directly. We do not depend on `example-robot-data-loaders`: it pins an older data
release (5.0.0), and all it would add here is the path lookup below.
"""

from __future__ import annotations

from importlib import metadata
from pathlib import Path

import numpy as np

from mcwcm.exceptions import ConfigError, MissingDependency

from .description import RobotDescription
from .surface_measure import link_vertices, measure_surface

_INSTALL_HINT = "pip install example-robot-data pin"


def data_directory(relative: str) -> Path:
    """The installed ``share/`` folder holding ``example-robot-data/``, found through one of its files.

    Args:
        relative: A file's path inside ``share/example-robot-data`` (a robot's URDF).

    Raises:
        MissingDependency: example-robot-data is not installed, or this release lacks that file.
    """
    try:
        dist = metadata.distribution("example-robot-data")
    except metadata.PackageNotFoundError:
        raise MissingDependency(f"the robot models need example-robot-data: {_INSTALL_HINT}") from None
    for entry in dist.files or ():
        if entry.as_posix().endswith(relative):
            return Path(dist.locate_file(entry)).parents[len(Path(relative).parts)]
    raise MissingDependency(f"example-robot-data {dist.version} does not contain {relative}: {_INSTALL_HINT}")


def build_robot(description: RobotDescription, with_visuals: bool = False):
    """The `Robot` a description gives: the URDF with a free-flyer root, its reference posture and surfaces.

    Raises:
        MissingDependency: pinocchio or example-robot-data (or the URDF in it) is missing.
        ConfigError: The description names a frame, link or joint the model lacks (one line
            naming the description's file and field).
    """
    try:
        import pinocchio as pin
    except ImportError:
        raise MissingDependency(f"the robot layer needs Pinocchio: {_INSTALL_HINT}") from None
    from .robot import Robot

    share = data_directory(description.urdf)
    root = share / "example-robot-data"
    urdf = str(root / description.urdf)
    want_visual = with_visuals or bool(description.collision_from_visual)
    types = [pin.GeometryType.COLLISION] + ([pin.GeometryType.VISUAL] if want_visual else [])
    built = pin.buildModelsFromUrdf(urdf, str(share), pin.JointModelFreeFlyer(), geometry_types=types)
    model, collision_model = built[0], built[1]
    visual_model = built[2] if want_visual else None
    where = description.path
    if description.collision_from_visual:
        collision_model = _collision_from_visual(model, collision_model, visual_model, description.collision_from_visual, where)
    q_reference = _reference(pin, model, root, description, where)
    data = model.createData()
    pin.framesForwardKinematics(model, data, q_reference)
    surfaces = []
    for i, spec in enumerate(description.surfaces):
        if not model.existFrame(spec.frame):
            raise ConfigError(f"{where}: surfaces[{i}].frame: {description.name} has no frame {spec.frame!r}")
        try:
            surfaces.append(measure_surface(spec, link_vertices(model, data, collision_model, spec.frame, spec.links)))
        except ConfigError as exc:
            raise ConfigError(f"{where}: surfaces[{i}]: {exc}") from None
    return Robot(description.name, model, collision_model, surfaces, q_reference, visual_model if with_visuals else None, urdf,
                 acceleration_limit=description.acceleration_limit)


def _reference(pin, model, root: Path, description: RobotDescription, where: str) -> np.ndarray:
    """The reference configuration: the SRDF's named one, or the description's base and joints."""
    if description.srdf is not None:
        pin.loadReferenceConfigurations(model, str(root / description.srdf), False)
        if description.configuration not in model.referenceConfigurations:
            raise ConfigError(f"{where}: reference.configuration: {description.srdf} has no configuration {description.configuration!r}")
        return np.array(model.referenceConfigurations[description.configuration])
    q = np.array(pin.neutral(model))
    q[:3] = description.base
    for joint, angle in description.joints:
        if not model.existJointName(joint) or model.joints[model.getJointId(joint)].nq != 1:
            raise ConfigError(f"{where}: reference.joints: {description.name} has no revolute joint {joint!r}")
        q[model.joints[model.getJointId(joint)].idx_q] = angle
    return q


def _collision_from_visual(model, collision_model, visual_model, links: tuple[str, ...], where: str):
    """The collision model with each named link's geometry replaced by its visual meshes."""
    chosen = set(links)
    unknown = [name for name in links if not model.existFrame(name)]
    if unknown:
        raise ConfigError(f"{where}: collision_from_visual: {model.name or 'the model'} has no link {unknown[0]!r}")
    out = type(collision_model)()
    for obj in collision_model.geometryObjects:
        if model.frames[obj.parentFrame].name not in chosen:
            out.addGeometryObject(obj)
    for obj in visual_model.geometryObjects:
        if model.frames[obj.parentFrame].name in chosen:
            out.addGeometryObject(obj)
    return out
