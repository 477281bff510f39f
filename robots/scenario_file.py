"""Scenarios written as YAML (or JSON) files: scene blocks and surfaces, phases as placements.

A file runs wherever a built-in scenario name runs (`mcwcm scenario FILE.yaml`, `mcwcm plan
FILE.yaml`, `mcwcm demo --scenario FILE.yaml`). It is read by `mcwcm.documents` (YAML 1.2, strict
keys, bounded size), and every mistake is a ConfigError of one line that names the field; an
unknown scene surface or robot surface lists the names that exist. Format::

    name: box-step                       # how reports and output files name it
    robot: g1                            # optional: the robot (`mcwcm robots`; default talos)
    summary: stepping up onto a box      # optional, one line
    mu: 0.8                              # friction of every surface (a surface may give its own)
    camera: [-1.2, -3.2, 0.9]            # optional: the direction replay pages look from (default:
                                         # one from which no block hides the robot)
    blocks:
      - name: ground
        center: [0, 0, -0.1]             # world frame, metres
        size: [8, 8, 0.2]                # full edge lengths along the block's axes
        rotate: {axis: [0, 1, 0], degrees: -45}   # optional (or rotation: 3 rows of 3 numbers)
        surfaces: {ground: +z}           # contact surfaces: name -> face (+x, -x, +y, -y, +z, -z)
    phases:
      - name: "1: both feet on the ground"
        duration: 1.0                    # optional, seconds in a plan (default 1 s)
        com_target: [0.0, 0.0]           # optional: the CoM over the stance (x, y), or x, y, z
        posture: {leg_left_4_joint: 2.0}  # optional: joint angles set before the IK, radians
        limit_margin: 0.03               # optional: keep every joint this far inside its limits, radians
        contacts:
          - {surface: left_sole, on: ground, at: [0.0, 0.1], heading: [1, 0, 0]}   # heading, mu optional

A robot surface in contact in two phases in a row stays where it is (the closed loop keeps it
where it was made): to move a foot, give a phase without it in between, in which it swings.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from mcwcm.documents import check_mapping, read_document
from mcwcm.exceptions import ConfigError, McwcmError
from mcwcm.limits import MAX_COORDINATE
from mcwcm.linalg import skew
from mcwcm.validation import coordinates, positive_number, real_array, real_number, show, text

from .placement import Placement
from .robots import DEFAULT_ROBOT, description, robot_names
from .scenario import ScenarioPhase, ms_text, residual_text
from .scenario_value import Scenario
from .scene import Block, Scene, SceneSurface

TOP_KEYS = {"name", "summary", "robot", "mu", "camera", "blocks", "phases"}
BLOCK_KEYS = {"name", "center", "size", "rotation", "rotate", "surfaces"}
PHASE_KEYS = {"name", "duration", "com_target", "posture", "contacts", "limit_margin"}
#: The largest `limit_margin` a phase may ask, radians (about 11°): more leaves most joints no range.
MAX_LIMIT_MARGIN = 0.2
CONTACT_KEYS = {"surface", "on", "at", "heading", "mu"}
FACES = ("+x", "-x", "+y", "-y", "+z", "-z")

#: The direction replay pages prefer when a file gives no `camera` (as `playback.CAMERA_OFFSET`):
#: they look from it unless a block would hide the robot (`view.clear_direction`).
DEFAULT_CAMERA = (-1.2, -3.2, 0.9)
#: The most phases and blocks a file may have: a scenario is a handful of each.
MAX_PHASES = 32
MAX_BLOCKS = 64


def is_scenario_file(name: str) -> bool:
    """Whether a scenario argument names a file (by its ending) rather than a built-in scenario."""
    return str(name).lower().endswith((".yaml", ".yml", ".json"))


def load_scenario(path) -> Scenario:
    """The scenario a file describes (see the module docstring).

    Raises:
        ConfigError: the file is missing, unreadable, or anything in it is malformed.
    """
    doc = read_document(path)
    try:
        return scenario_from_document(doc, str(path))
    except ConfigError as exc:
        raise ConfigError(f"{path}: {exc}") from None


def scenario_from_document(doc: object, source: str = "<document>") -> Scenario:
    """Build a Scenario from a parsed document (a dict).

    Raises:
        ConfigError: anything in it is malformed (a block's or surface's own check included).
    """
    try:
        return _scenario(doc, source)
    except ConfigError:
        raise
    except McwcmError as exc:  # a block or surface refused by its own checks
        raise ConfigError(str(exc)) from None


def _scenario(doc: object, source: str) -> Scenario:
    _keys(doc, TOP_KEYS, "the top level", required={"name", "blocks", "phases"})
    name = _text(doc["name"], "name")
    robot = doc.get("robot", DEFAULT_ROBOT)
    if robot not in robot_names():
        raise ConfigError(f"robot must be one of {', '.join(robot_names())}, got {show(robot)}")
    mu = positive_number(doc.get("mu", 0.8), "mu", ConfigError)
    camera = None if "camera" not in doc else tuple(real_array(doc["camera"], (3,), "camera", ConfigError).tolist())
    if camera is not None and not any(camera):
        raise ConfigError(f"camera must be a non-zero direction, got {show(list(camera))}")
    blocks, surfaces = _blocks(doc["blocks"], mu)
    scene = Scene(name, blocks, surfaces)
    known = sorted(s.name for s in surfaces)
    phases = _phases(doc["phases"], known, description(robot).surface_names)
    summary = _text(doc.get("summary", f"a scenario from {Path(source).name}"), "summary")
    return Scenario(name=name, summary=summary, scene=_Given(scene), phases=_Given(tuple(phases)), camera_offset=camera,
                    table=table, source=source, robot=robot)


@dataclass(frozen=True)
class _Given:
    """A scenario file's scene or phases, returned as read (a list for phases); picklable, unlike a lambda."""

    value: object

    def __call__(self):
        return list(self.value) if isinstance(self.value, tuple) else self.value


def _keys(value: object, allowed: set[str], field: str, required: set[str] = frozenset()) -> None:
    check_mapping(value, allowed, field)
    for key in sorted(required - set(value)):
        raise ConfigError(f"{field} needs {key!r}")


def _text(value: object, field: str) -> str:
    return text(value, field, ConfigError)


def _items(value: object, field: str, maximum: int) -> list:
    if not isinstance(value, list) or not value:
        raise ConfigError(f"{field} must be a non-empty list, got {show(value)}")
    if len(value) > maximum:
        raise ConfigError(f"{field} must hold at most {maximum} entries, got {len(value)}")
    return value


def _rotation(entry: dict, field: str) -> np.ndarray:
    if "rotation" in entry and "rotate" in entry:
        raise ConfigError(f"{field} gives both rotation and rotate; give one")
    if "rotate" in entry:
        spec = entry["rotate"]
        _keys(spec, {"axis", "degrees"}, f"{field}.rotate", required={"axis", "degrees"})
        axis = real_array(spec["axis"], (3,), f"{field}.rotate.axis", ConfigError)
        n = float(np.linalg.norm(axis))
        if n == 0.0:
            raise ConfigError(f"{field}.rotate.axis must be a non-zero vector, got {show(axis)}")
        a = np.radians(real_number(spec["degrees"], f"{field}.rotate.degrees", ConfigError))
        K = skew(axis / n)
        return np.eye(3) + np.sin(a) * K + (1.0 - np.cos(a)) * (K @ K)  # Rodrigues
    return np.asarray(entry.get("rotation", np.eye(3)))


def _blocks(value: object, mu: float) -> tuple[list[Block], list[SceneSurface]]:
    blocks, surfaces = [], []
    for i, entry in enumerate(_items(value, "blocks", MAX_BLOCKS)):
        f = f"blocks[{i}]"
        _keys(entry, BLOCK_KEYS, f, required={"name", "center", "size"})
        name = _text(entry["name"], f"{f}.name")
        centre = coordinates(entry["center"], f"{f}.center", ConfigError, MAX_COORDINATE)
        size = real_array(entry["size"], (3,), f"{f}.size", ConfigError, MAX_COORDINATE, " m")
        block = Block(name, centre, _rotation(entry, f), size)
        faces = entry.get("surfaces", {})
        if not isinstance(faces, dict):
            raise ConfigError(f"{f}.surfaces must be a mapping of surface name to face, got {show(faces)}")
        for surface, face in faces.items():
            if face not in FACES:
                raise ConfigError(f"{f}.surfaces.{surface} must be one of {', '.join(FACES)}, got {show(face)}")
            surfaces.append(SceneSurface(str(surface), block, face, mu))
        blocks.append(block)
    names = [s.name for s in surfaces]
    for s in names:
        if names.count(s) > 1:
            raise ConfigError(f"blocks: the surface name {s!r} is used twice")
    return blocks, surfaces


def _phases(value: object, known: list[str], robot_surfaces: tuple[str, ...]) -> list[ScenarioPhase]:
    phases = []
    for i, entry in enumerate(_items(value, "phases", MAX_PHASES)):
        f = f"phases[{i}]"
        _keys(entry, PHASE_KEYS, f, required={"name", "contacts"})
        contacts = enumerate(_items(entry["contacts"], f"{f}.contacts", 8))
        placements = tuple(_placement(c, f"{f}.contacts[{j}]", known, robot_surfaces) for j, c in contacts)
        used = [p.surface for p in placements]
        for s in used:
            if used.count(s) > 1:
                raise ConfigError(f"{f}.contacts puts the robot surface {s!r} down twice")
        target = entry.get("com_target")
        if target is not None:
            n = len(target) if isinstance(target, list) else 0
            target = tuple(real_array(target, (n if n in (2, 3) else 2,), f"{f}.com_target", ConfigError, MAX_COORDINATE, " m").tolist())
        posture = entry.get("posture", {})
        if not isinstance(posture, dict):
            raise ConfigError(f"{f}.posture must be a mapping of joint name to angle, got {show(posture)}")
        posture = {str(k): real_number(v, f"{f}.posture.{k}", ConfigError) for k, v in posture.items()}
        duration = entry.get("duration")
        if duration is not None:
            duration = positive_number(duration, f"{f}.duration", ConfigError, 60.0, " s")
        margin = entry.get("limit_margin")
        if margin is not None:
            margin = positive_number(margin, f"{f}.limit_margin", ConfigError, MAX_LIMIT_MARGIN, " rad")
        phases.append(ScenarioPhase(_text(entry["name"], f"{f}.name"), placements, {}, posture, target, duration, margin))
    return phases


def _placement(entry: object, f: str, known: list[str], robot_surfaces: tuple[str, ...]) -> Placement:
    _keys(entry, CONTACT_KEYS, f, required={"surface", "on"})
    surface, on = entry["surface"], entry["on"]
    if surface not in robot_surfaces:
        raise ConfigError(f"{f}.surface must be one of the robot's surfaces ({', '.join(robot_surfaces)}), got {show(surface)}")
    if on not in known:
        raise ConfigError(f"{f}.on must be one of the scene's surfaces ({', '.join(known)}), got {show(on)}")
    at = tuple(real_array(entry.get("at", [0.0, 0.0]), (2,), f"{f}.at", ConfigError, MAX_COORDINATE, " m").tolist())
    heading = entry.get("heading")
    if heading is not None:
        heading = tuple(real_array(heading, (3,), f"{f}.heading", ConfigError).tolist())
    mu = entry.get("mu")
    if mu is not None:
        mu = positive_number(mu, f"{f}.mu", ConfigError)
    return Placement(surface, on, at, heading, mu)


def table(report: dict) -> str:
    """A scenario file's report: contacts, the first case, rows and times per phase."""
    header = (f"{'phase':<48} {'contacts':>8} {'arbitrary':>9} {'rows':>5} {'WCM':>7} {'shifted':>8} {'cdd':>7} "
              f"{'residual mm/mrad':>16}")
    lines = [f"{report['scenario']}: times in ms (medians)", header, "-" * len(header)]
    for p in report["phases"]:
        t = p["timing_ms"]
        lines.append(f"{p['name']:<48} {len(p['contacts']):>8} {'yes' if p['arbitrary_com_acceleration'] else 'no':>9} "
                     f"{p['rows']:>5} {t['wcm']:>7.3f} {t['shifted']:>8.3f} {ms_text(t['cdd']):>7} {residual_text(p):>16}")
    return "\n".join(lines)
