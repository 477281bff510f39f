"""A robot described by data: one YAML file per robot in `robots/descriptions/` (`RobotDescription`).

Everything the framework needs to know about a robot that its URDF does not say is in its file,
so that the code shared by every robot holds no robot's constants. Format::

    name: g1                                   # how scenarios, experiments and the CLI name it
    summary: Unitree G1, 29 joints, rubber hands
    urdf: robots/g1_description/urdf/g1_29dof_rev_1_0.urdf   # in example-robot-data's share folder
    reference:                                 # the reference posture: an SRDF's named configuration ...
      srdf: robots/talos_data/srdf/talos.srdf  #   (Talos: {srdf: ..., configuration: half_sitting})
      configuration: half_sitting
    reference:                                 # ... or the base and the joints given here
      base: [0, 0, 0.76]                       #   base position, metres (orientation: upright)
      joints: {left_knee_joint: 0.3}           #   radians; unnamed joints at 0
    collision_from_visual: [left_rubber_hand]  # optional: links whose visual mesh is their collision
                                               #   geometry (the URDF gives them none, or spheres)
    acceleration_limit: 60.0                   # optional: the joints' acceleration bound, rad s⁻²
    surfaces:                                  # the contact surfaces, measured from the meshes
      - name: left_sole                        #   every robot has left_sole, right_sole,
        frame: left_ankle_roll_link            #   left_hand and right_hand
        links: [left_ankle_roll_link]          #   the meshes that make it ("gripper_left_*": a prefix)
        normal: [0, 0, -1]                     #   outward, in `frame`
        x_axis: [1, 0, 0]                      #   in `frame` (projected off the normal)
        shape: rectangle                       #   optional: rectangle (default) or edge
        band: 0.001                            #   optional: the face's depth, metres
        source: bottom face of the foot        #   optional: for the record

A third robot is added by writing its file (see docs/robots.md); `robots.robot_names` lists every
file in the folder.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from mcwcm.documents import check_mapping, read_document
from mcwcm.exceptions import ConfigError, McwcmError
from mcwcm.validation import positive_number, real_array, real_number, sequence_of, show, text

from .surface_measure import MESH_FACE_TOL, SurfaceSpec

#: The folder of the robots' description files.
DESCRIPTIONS = Path(__file__).parent / "descriptions"
#: The surfaces every robot has, so that a scenario file moves between robots by changing one line.
SHARED_SURFACES = ("left_sole", "right_sole", "left_hand", "right_hand")
#: Joints' acceleration bound when a description gives none, rad s⁻²: URDFs give none, and this is
#: well above what the plans ask of any joint while keeping a bad tick from commanding a jump.
ACCELERATION_LIMIT = 60.0
#: A direction shorter than this is no direction (it is read in a description's own units, O(1)).
MIN_DIRECTION_NORM = 1e-9
#: The thickest face a description may ask for, metres: beyond, a "face" is a slice of the link.
MAX_BAND = 0.02

TOP_KEYS = {"name", "summary", "urdf", "reference", "collision_from_visual", "acceleration_limit", "surfaces"}
SURFACE_KEYS = {"name", "frame", "links", "normal", "x_axis", "shape", "band", "source"}
SHAPES = ("rectangle", "edge")


@dataclass(frozen=True)
class RobotDescription:
    """One robot as data (see the module docstring).

    Attributes:
        name: The robot's name.
        summary: One line.
        urdf: The URDF's path inside example-robot-data's ``share/example-robot-data`` folder.
        srdf: The SRDF's path there, or None (then `base` and `joints` give the reference).
        configuration: The SRDF's reference configuration, or None.
        base: Shape (3,), metres: the reference base position (upright), when there is no SRDF.
        joints: (joint, radians) pairs of the reference posture, when there is no SRDF.
        collision_from_visual: Links whose visual meshes replace their collision geometry.
        acceleration_limit: The joints' acceleration bound, rad s⁻².
        surfaces: The contact surfaces' `SurfaceSpec`s.
        path: The file it was read from.
    """

    name: str
    summary: str
    urdf: str
    srdf: str | None
    configuration: str | None
    base: tuple[float, float, float]
    joints: tuple[tuple[str, float], ...]
    collision_from_visual: tuple[str, ...]
    acceleration_limit: float
    surfaces: tuple[SurfaceSpec, ...]
    path: str

    @property
    def surface_names(self) -> tuple[str, ...]:
        """The surfaces' names, in the file's order."""
        return tuple(s.name for s in self.surfaces)


def description_files() -> dict[str, Path]:
    """Each description file in `DESCRIPTIONS` by robot name (the file's stem)."""
    return {p.stem: p for p in sorted(DESCRIPTIONS.glob("*.yaml"))}


def read_description(path) -> RobotDescription:
    """The `RobotDescription` in a file.

    Raises:
        ConfigError: The file is missing, unreadable or malformed (one line naming the file and field).
    """
    doc = read_document(path)
    try:
        return _description(doc, str(path))
    except ConfigError as exc:
        raise ConfigError(f"{path}: {exc}") from None
    except McwcmError as exc:
        raise ConfigError(f"{path}: {exc}") from None


def _text(value: object, field: str) -> str:
    return text(value, field, ConfigError)


def _names(value: object, field: str) -> tuple[str, ...]:
    return tuple(_text(v, f"{field}[{i}]") for i, v in enumerate(sequence_of(value, str, field, "name", ConfigError)))


def _description(doc: object, path: str) -> RobotDescription:
    check_mapping(doc, TOP_KEYS, "the top level")
    for key in ("name", "urdf", "reference", "surfaces"):
        if key not in doc:
            raise ConfigError(f"{key} is required")
    name = _text(doc["name"], "name")
    if name != Path(path).stem:
        raise ConfigError(f"name must be the file's name ({Path(path).stem!r}), got {show(name)}")
    ref = doc["reference"]
    check_mapping(ref, {"srdf", "configuration", "base", "joints"}, "reference")
    srdf = configuration = None
    base, joints = (0.0, 0.0, 0.0), ()
    if "srdf" in ref:
        srdf, configuration = _text(ref["srdf"], "reference.srdf"), _text(ref.get("configuration"), "reference.configuration")
    elif "base" in ref:
        base = tuple(real_array(ref["base"], (3,), "reference.base", ConfigError).tolist())
        given = ref.get("joints", {})
        if not isinstance(given, dict):
            raise ConfigError(f"reference.joints must be a mapping of joint name to angle, got {show(given)}")
        joints = tuple((_text(j, "reference.joints"), real_number(a, f"reference.joints.{j}", ConfigError)) for j, a in given.items())
    else:
        raise ConfigError("reference must give srdf and configuration, or base (and joints)")
    surfaces = doc["surfaces"]
    if not isinstance(surfaces, list) or not surfaces:
        raise ConfigError(f"surfaces must be a non-empty list, got {show(surfaces)}")
    specs = tuple(_surface(s, f"surfaces[{i}]") for i, s in enumerate(surfaces))
    names = [s.name for s in specs]
    missing = [s for s in SHARED_SURFACES if s not in names]
    if missing:
        raise ConfigError(f"surfaces must include {', '.join(SHARED_SURFACES)}; missing {', '.join(missing)}")
    twice = sorted({n for n in names if names.count(n) > 1})
    if twice:
        raise ConfigError(f"surfaces: {', '.join(twice)} given twice")
    return RobotDescription(
        name=name, summary=_text(doc.get("summary", name), "summary"), urdf=_text(doc["urdf"], "urdf"), srdf=srdf,
        configuration=configuration, base=base, joints=joints,
        collision_from_visual=_names(doc["collision_from_visual"], "collision_from_visual") if "collision_from_visual" in doc else (),
        acceleration_limit=positive_number(doc.get("acceleration_limit", ACCELERATION_LIMIT), "acceleration_limit", ConfigError),
        surfaces=specs, path=path)


def _surface(doc: object, f: str) -> SurfaceSpec:
    check_mapping(doc, SURFACE_KEYS, f)
    for key in ("name", "frame", "links", "normal", "x_axis"):
        if key not in doc:
            raise ConfigError(f"{f}.{key} is required")
    shape = doc.get("shape", "rectangle")
    if shape not in SHAPES:
        raise ConfigError(f"{f}.shape must be one of {', '.join(SHAPES)}, got {show(shape)}")
    normal, x_axis = (_direction(doc[key], f"{f}.{key}") for key in ("normal", "x_axis"))
    return SurfaceSpec(
        name=_text(doc["name"], f"{f}.name"), frame=_text(doc["frame"], f"{f}.frame"), links=_names(doc["links"], f"{f}.links"),
        normal=normal, x_axis=x_axis, shape=shape,
        band=positive_number(doc.get("band", MESH_FACE_TOL), f"{f}.band", ConfigError, maximum=MAX_BAND, unit="m"),
        source=_text(doc.get("source", f"the {'edge' if shape == 'edge' else 'face'} of {', '.join(doc['links'])}"), f"{f}.source"))


def _direction(value: object, field: str) -> tuple[float, float, float]:
    """A direction as given (not normalised: `measure_surface` does, once), refused when it is zero."""
    v = real_array(value, (3,), field, ConfigError)
    if not np.linalg.norm(v) > MIN_DIRECTION_NORM:
        raise ConfigError(f"{field} must be a non-zero direction, got {show(value)}")
    return tuple(v.tolist())
