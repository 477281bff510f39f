"""Contact configuration files (YAML or JSON), read strictly.

Every mistake is a ConfigError whose message names the field, e.g.
``contacts[1].mu must be > 0, got -0.5``.

Format (also in the README)::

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

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .contact_set import ContactSet
from .contacts import Contact, check_friction, polygon, rectangle
from .documents import check_mapping, parse_document, read_text
from .exceptions import ConfigError, InvalidContact
from .limits import MAX_CONTACTS, MAX_COORDINATE, MAX_MASS
from .linalg import rotation_from_z
from .tolerances import MIN_NORMAL_NORM
from .validation import coordinates, positive_number, rotation_matrix, show, unit_vector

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


def load_configuration(path) -> Configuration:
    """Read a configuration file (``.json`` as JSON, anything else as YAML).

    Raises:
        ConfigError: the file is missing or unreadable, or anything in it is malformed.
    """
    p = Path(path)
    return parse_configuration(read_text(p), json_format=p.suffix.lower() == ".json", source=str(p))


def parse_configuration(text: str, json_format: bool = False, source: str = "<string>") -> Configuration:
    """Parse configuration text (YAML 1.2 or JSON, read by `mcwcm.documents`); see `load_configuration`."""
    return configuration_from_document(parse_document(text, json_format, source), source)


def configuration_from_document(doc: object, source: str = "<document>") -> Configuration:
    """Build a Configuration from an already parsed document (a dict)."""
    if doc is None:
        raise ConfigError(f"{source}: the file is empty")
    check_mapping(doc, TOP_KEYS, "the top level")
    for key in ("name", "description"):
        if key in doc and not isinstance(doc[key], str):
            raise ConfigError(f"{key} must be a string, got {show(doc[key])}")
    com = coordinates(doc["com"], "com", ConfigError, MAX_COORDINATE) if doc.get("com") is not None else None
    mass = positive_number(doc["mass"], "mass", ConfigError, MAX_MASS, " kg") if doc.get("mass") is not None else None
    if "contacts" not in doc:
        raise ConfigError("contacts is missing: a configuration needs at least one contact")
    entries = doc["contacts"]
    if not isinstance(entries, list):
        raise ConfigError(f"contacts must be a list, got {type(entries).__name__}")
    if not entries:
        raise ConfigError("contacts must hold at least one contact, got an empty list")
    if len(entries) > MAX_CONTACTS:
        raise ConfigError(f"contacts must hold at most {MAX_CONTACTS} entries (see mcwcm.limits), got {len(entries)}")
    contacts: list[Contact] = []
    try:
        for i, entry in enumerate(entries):
            contacts.extend(_contacts_of_entry(entry, f"contacts[{i}]"))
        contact_set = ContactSet(contacts)
    except InvalidContact as exc:
        raise ConfigError(str(exc)) from None
    return Configuration(contact_set, com, mass, source)


def _contacts_of_entry(entry: object, f: str) -> list[Contact]:
    check_mapping(entry, CONTACT_KEYS, f)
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
        raise ConfigError(f"{f}.name must be a string, got {show(name)}")
    mu, sides = check_friction(entry["mu"], entry.get("sides", 4), f)
    if "normal" in entry:
        frame = rotation_from_z(unit_vector(entry["normal"], f"{f}.normal", InvalidContact, MIN_NORMAL_NORM))
    else:
        frame = rotation_matrix(entry["rotation"], f"{f}.rotation", InvalidContact)
    if "position" in entry:
        return [Contact(entry["position"], frame, mu, sides, name, f)]
    if "rectangle" in entry:
        rect = _fields(entry["rectangle"], RECTANGLE_KEYS, f"{f}.rectangle")
        return rectangle(rect["center"], frame, rect["length"], rect["width"], mu, sides, name, field_prefix=f"{f}.rectangle")
    poly = _fields(entry["polygon"], POLYGON_KEYS, f"{f}.polygon")
    return polygon(poly["center"], frame, poly["vertices"], mu, sides, name, field_prefix=f"{f}.polygon")


def _fields(value: object, required: set[str], field: str) -> dict:
    """A mapping with exactly the keys in `required`."""
    check_mapping(value, required, field)
    for key in sorted(required - set(value)):
        raise ConfigError(f"{field}.{key} is missing")
    return value


__all__ = ["Configuration", "configuration_from_document", "load_configuration", "parse_configuration"]
