"""Contact configuration files (YAML or JSON), read strictly.

Every mistake is a ConfigError whose message names the field, e.g.
``contacts[1].mu must be > 0, got -0.5``.

Format (DESIGN.md)::

    com: [0.0, 0.0, 0.9]          # optional, world frame, m: the point for the WCM
    mass: 90.0                    # optional, kg
    contacts:
      - name: left_hand           # optional
        position: [0.3, 0.2, 0.4] # one of position / rectangle / polygon
        normal: [0, -1, 0]        # one of normal / rotation (3 rows of 3 numbers)
        mu: 0.8
        sides: 4                  # optional, default 4
      - name: right_sole
        rectangle: {center: [0, -0.1, 0], length: 0.21, width: 0.13}
        normal: [0, 0, 1]
        mu: 0.8
      - name: plate
        polygon: {center: [0, 0, 0], vertices: [[0.1, 0], [0, 0.1], [-0.1, 0]]}
        rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
        mu: 0.5

Top-level ``name`` and ``description`` strings are allowed and ignored.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yaml

from .contact_set import ContactSet
from .contacts import Contact, polygon, rectangle
from .exceptions import ConfigError, InvalidContact
from .linalg import rotation_from_z
from .tolerances import MIN_NORMAL_NORM
from .validation import positive_number, real_array, rotation_matrix, unit_vector, whole_number

TOP_KEYS = {"com", "mass", "contacts", "name", "description"}
CONTACT_KEYS = {"name", "position", "rectangle", "polygon", "normal", "rotation", "mu", "sides"}
PLACEMENT_KEYS = ("position", "rectangle", "polygon")
RECTANGLE_KEYS = {"center", "length", "width"}
POLYGON_KEYS = {"center", "vertices"}


@dataclass(frozen=True)
class Configuration:
    """A contact configuration read from a file.

    Attributes:
        contact_set: The contacts (surfaces expanded into their corner points).
        com: Shape (3,), world frame, metres, or None when the file gives none.
        mass: kg, or None.
        source: Where it was read from.
    """

    contact_set: ContactSet
    com: np.ndarray | None
    mass: float | None
    source: str = ""


class _StrictLoader(yaml.SafeLoader):
    """A safe YAML loader that refuses duplicate keys instead of keeping the last one."""


def _mapping_without_duplicates(loader, node, deep=False):
    seen = set()
    for key_node, _ in node.value:
        key = loader.construct_object(key_node, deep=deep)
        if key in seen:
            raise ConfigError(f"duplicate key {key!r} (line {key_node.start_mark.line + 1})")
        seen.add(key)
    return loader.construct_mapping(node, deep=deep)


_StrictLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _mapping_without_duplicates)


def load_configuration(path) -> Configuration:
    """Read a configuration file (``.json`` as JSON, anything else as YAML).

    Raises:
        ConfigError: the file is missing or unreadable, or anything in it is malformed.
    """
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ConfigError(f"{p}: no such file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ConfigError(f"{p}: cannot be read ({exc.__class__.__name__}: {exc})") from None
    return parse_configuration(text, json_format=p.suffix.lower() == ".json", source=str(p))


def parse_configuration(text: str, json_format: bool = False, source: str = "<string>") -> Configuration:
    """Parse configuration text; see `load_configuration`."""
    try:
        doc = json.loads(text) if json_format else yaml.load(text, Loader=_StrictLoader)
    except json.JSONDecodeError as exc:
        raise ConfigError(f"{source}: not valid JSON: {exc.msg} (line {exc.lineno}, column {exc.colno})") from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" (line {mark.line + 1}, column {mark.column + 1})" if mark is not None else ""
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        raise ConfigError(f"{source}: not valid YAML: {problem}{where}") from None
    except RecursionError:
        raise ConfigError(f"{source}: nested too deeply") from None
    return configuration_from_document(doc, source)


def configuration_from_document(doc: object, source: str = "<document>") -> Configuration:
    """Build a Configuration from an already parsed document (a dict)."""
    if doc is None:
        raise ConfigError(f"{source}: the file is empty")
    _check_mapping(doc, TOP_KEYS, "the top level")
    for key in ("name", "description"):
        if key in doc and not isinstance(doc[key], str):
            raise ConfigError(f"{key} must be a string, got {doc[key]!r}")
    com = real_array(doc["com"], (3,), "com", ConfigError) if doc.get("com") is not None else None
    mass = positive_number(doc["mass"], "mass", ConfigError) if doc.get("mass") is not None else None
    if "contacts" not in doc:
        raise ConfigError("contacts is missing: a configuration needs at least one contact")
    entries = doc["contacts"]
    if not isinstance(entries, list):
        raise ConfigError(f"contacts must be a list, got {type(entries).__name__}")
    if not entries:
        raise ConfigError("contacts must hold at least one contact, got an empty list")
    contacts: list[Contact] = []
    for i, entry in enumerate(entries):
        contacts.extend(_contacts_of_entry(entry, f"contacts[{i}]"))
    return Configuration(ContactSet(contacts), com, mass, source)


def _check_mapping(value: object, allowed: set[str], field: str) -> None:
    if not isinstance(value, dict):
        raise ConfigError(f"{field} must be a mapping, got {type(value).__name__}")
    for key in value:
        if not isinstance(key, str) or key not in allowed:
            raise ConfigError(f"{field} has an unknown key {key!r} (allowed: {', '.join(sorted(allowed))})")


def _contacts_of_entry(entry: object, f: str) -> list[Contact]:
    _check_mapping(entry, CONTACT_KEYS, f)
    placements = [k for k in PLACEMENT_KEYS if k in entry]
    if len(placements) != 1:
        raise ConfigError(f"{f} needs exactly one of position, rectangle, polygon; got {placements or 'none'}")
    frames = [k for k in ("normal", "rotation") if k in entry]
    if len(frames) != 1:
        raise ConfigError(f"{f} needs exactly one of normal, rotation; got {frames or 'none'}")
    if "mu" not in entry:
        raise ConfigError(f"{f}.mu is missing")
    name = entry.get("name", f)
    if not isinstance(name, str):
        raise ConfigError(f"{f}.name must be a string, got {name!r}")
    mu = positive_number(entry["mu"], f"{f}.mu", ConfigError)
    sides = whole_number(entry.get("sides", 4), f"{f}.sides", ConfigError, 3)
    if "normal" in entry:
        R = rotation_from_z(unit_vector(entry["normal"], f"{f}.normal", ConfigError, MIN_NORMAL_NORM))
    else:
        R = rotation_matrix(entry["rotation"], f"{f}.rotation", ConfigError)
    try:
        if "position" in entry:
            return [Contact(real_array(entry["position"], (3,), f"{f}.position", ConfigError), R, mu, sides, name, f)]
        if "rectangle" in entry:
            rect = entry["rectangle"]
            _check_mapping(rect, RECTANGLE_KEYS, f"{f}.rectangle")
            for key in sorted(RECTANGLE_KEYS - set(rect)):
                raise ConfigError(f"{f}.rectangle.{key} is missing")
            return rectangle(rect["center"], R, rect["length"], rect["width"], mu, sides, name, field_prefix=f"{f}.rectangle")
        poly = entry["polygon"]
        _check_mapping(poly, POLYGON_KEYS, f"{f}.polygon")
        for key in sorted(POLYGON_KEYS - set(poly)):
            raise ConfigError(f"{f}.polygon.{key} is missing")
        return polygon(poly["center"], R, poly["vertices"], mu, sides, name, field_prefix=f"{f}.polygon")
    except InvalidContact as exc:
        raise ConfigError(str(exc)) from None


__all__ = ["Configuration", "configuration_from_document", "load_configuration", "parse_configuration"]
