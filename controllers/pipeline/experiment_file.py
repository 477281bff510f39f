"""Experiments as files: `load_experiment(path)` and `save_experiment(experiment, path)`, YAML or JSON.

The file names everything by strings; this module is where they become values (and the one
place besides the CLI that may read them)::

    scenario: wall-top          # a built-in scenario, or a scenario file (relative to this file)
    robot: talos                # optional
    controller: mpc             # tracking (default), mpc or tsid; or a mapping:
    #   controller: {kind: mpc, contact: wcm, horizon: forces}   # contact: wcm | forces
    #   controller: {kind: tracking, contact: forces, torque_limits: true}
    simulator: {kind: mujoco, cone: elliptic, friction_scale: 1.0, motor_limits: false}   # or: pinocchio
    reference: rehearsed        # or direct
    phase_duration: 3.0         # seconds per phase where the scenario gives none
    knots: 20
    disturbances:
      pushes: [{time: 4.0, force: [150, 0, 0], duration: 0.1}]   # body: the root link by default
      mass_scale: 1.0           # inertia_scale, com_offset [x, y, z]
      sigma_q: 0.0              # sigma_v, delay, seed

Every mistake is one `ConfigError` naming the field (``controller.kind must be one of ...``).
`experiment_json` writes the same layout, every field spelled out, so a run's file reads back
as the same experiment.
"""

from __future__ import annotations

import json
from dataclasses import fields
from enum import Enum
from pathlib import Path

from mcwcm.documents import check_mapping, read_document
from mcwcm.exceptions import ConfigError, McwcmError, UnknownName
from mcwcm.validation import show

from ..simulation import simulator as simulators
from ..simulation.disturbances import Disturbances, ModelError, Push, Sensing
from ..simulation.mujoco_model import FrictionCone
from . import controller_spec
from .closed_loop import ReferenceMode
from .experiment_data import experiment_json

TOP_KEYS = {"scenario", "robot", "controller", "simulator", "reference", "phase_duration", "knots", "disturbances"}
CONTROLLER_KEYS = {"kind", "contact", "horizon", "torque_limits", "settings"}
SIMULATOR_KEYS = {"kind", "cone", "friction_scale", "motor_limits"}
PUSH_KEYS = {"time", "force", "duration", "body"}
MODEL_KEYS = {"mass_scale", "inertia_scale", "com_offset"}
SENSING_KEYS = {"sigma_q", "sigma_v", "delay", "seed"}


def load_experiment(path):
    """The experiment a file describes (see the module docstring).

    Raises:
        ConfigError: The file is missing, unreadable, or anything in it is malformed (one line,
            naming the file and the field).
    """
    doc = read_document(path)
    try:
        return experiment_from_document(doc, Path(path).parent)
    except ConfigError as exc:
        raise ConfigError(f"{path}: {exc}") from None


def experiment_from_document(doc: object, base: Path | None = None):
    """An `Experiment` from a parsed document; `base` resolves a relative scenario file.

    Raises:
        ConfigError: Anything in it is malformed.
    """
    from mcwcm.robots.scenario_file import is_scenario_file
    from mcwcm.robots.scenarios import scenario

    from .experiment import Experiment

    check_mapping(doc, TOP_KEYS, "the experiment")
    if "scenario" not in doc:
        raise ConfigError("the experiment needs a scenario (a built-in name or a scenario file)")
    source = doc["scenario"]
    if not isinstance(source, str) or not source:
        raise ConfigError(f"scenario must be a scenario's name or file, got {show(source)}")
    if is_scenario_file(source) and base is not None and not Path(source).is_absolute():
        source = str(base / source)
    try:
        chosen = scenario(source)
    except UnknownName as exc:
        raise ConfigError(str(exc)) from None
    values = {"scenario": chosen, "controller": _controller(doc.get("controller", "tracking")),
              "simulator": _simulator(doc.get("simulator", "pinocchio")),
              "reference": _enum(ReferenceMode, doc.get("reference", ReferenceMode.REHEARSED.value), "reference"),
              "disturbances": _disturbances(doc.get("disturbances", {}))}
    for key in ("robot", "phase_duration", "knots"):
        if key in doc:
            values[key] = doc[key]
    try:
        return Experiment(**values)
    except ConfigError:
        raise
    except McwcmError as exc:
        raise ConfigError(str(exc).removeprefix("experiment.")) from None


def save_experiment(experiment, path) -> None:
    """Write `experiment` as YAML (``.yaml``, ``.yml``) or JSON (any other ending)."""
    data = experiment_json(experiment)
    path = Path(path)
    if path.suffix.lower() in (".yaml", ".yml"):
        import yaml

        path.write_text(yaml.safe_dump(data, sort_keys=False))
    else:
        path.write_text(json.dumps(data, indent=1))


def _enum(kind: type[Enum], value: object, field: str):
    for member in kind:
        if value == member.value:
            return member
    raise ConfigError(f"{field} must be one of {', '.join(m.value for m in kind)}, got {show(value)}")


def _controller(value: object):
    entry = {"kind": value} if isinstance(value, str) else value
    check_mapping(entry, CONTROLLER_KEYS, "controller")
    kind = entry.get("kind", "tracking")
    try:
        chosen = controller_spec.by_name(kind, entry.get("contact"), entry.get("horizon"), entry.get("torque_limits", False))
    except McwcmError as exc:
        raise ConfigError(f"controller: {exc}") from None
    settings = entry.get("settings")
    if settings is None:
        return chosen
    if not isinstance(chosen, controller_spec.MPC):
        raise ConfigError("controller.settings are the MPC's: use kind mpc")
    from ..planning.receding_horizon import HorizonSettings

    allowed = {f.name for f in fields(HorizonSettings)}
    check_mapping(settings, allowed, "controller.settings")
    typed = {}
    for f in fields(HorizonSettings):
        if f.name in settings:
            default = f.default
            v = settings[f.name]
            typed[f.name] = (_enum(type(default), v, f"controller.settings.{f.name}") if isinstance(default, Enum)
                             else tuple(v) if isinstance(default, tuple) and isinstance(v, list) else v)
    try:
        return controller_spec.MPC(chosen.contact_model, chosen.horizon_model, HorizonSettings(**typed))
    except (McwcmError, TypeError) as exc:
        raise ConfigError(f"controller.settings: {exc}") from None


def _simulator(value: object):
    entry = {"kind": value} if isinstance(value, str) else value
    check_mapping(entry, SIMULATOR_KEYS, "simulator")
    settings = {k: v for k, v in entry.items() if k != "kind"}
    if "cone" in settings:
        settings["cone"] = _enum(FrictionCone, settings["cone"], "simulator.cone")
    try:
        return simulators.by_name(entry.get("kind", "pinocchio"), **settings)
    except McwcmError as exc:
        raise ConfigError(f"simulator: {exc}") from None


def _disturbances(value: object) -> Disturbances:
    check_mapping(value, {"pushes"} | MODEL_KEYS | SENSING_KEYS, "disturbances")
    pushes = value.get("pushes", [])
    if not isinstance(pushes, list):
        raise ConfigError(f"disturbances.pushes must be a list, got {show(pushes)}")
    try:
        made = []
        for i, p in enumerate(pushes):
            check_mapping(p, PUSH_KEYS, f"disturbances.pushes[{i}]")
            missing = sorted({"time", "force", "duration"} - set(p))
            if missing:
                raise ConfigError(f"disturbances.pushes[{i}] needs {', '.join(missing)}")
            made.append(Push(**p))
        model = ModelError(**{k: value[k] for k in MODEL_KEYS if k in value})
        sensing = Sensing(**{k: value[k] for k in SENSING_KEYS if k in value})
    except ConfigError:
        raise
    except McwcmError as exc:
        raise ConfigError(f"disturbances: {exc}") from None
    return Disturbances(tuple(made), model, sensing)
