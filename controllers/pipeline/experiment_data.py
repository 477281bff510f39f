"""An experiment as plain data, in its file's layout: what `experiment_file` writes and `Experiment.to_json` gives.

A module of its own below the value (`experiment`) and its file (`experiment_file`), which reads
files into the value, so that the imports go one way.
"""

from __future__ import annotations

from dataclasses import fields
from enum import Enum

from . import controller_spec


def experiment_json(experiment) -> dict:
    """The experiment as plain data, in the file's layout (every field spelled out)."""
    c, s = experiment.controller, experiment.simulator
    controller = {"kind": c.name}
    if not isinstance(c, controller_spec.TSIDPeer):
        controller["contact"] = c.contact_model.name
        if getattr(c.contact_model, "torque_limits", False):
            controller["torque_limits"] = True
    if isinstance(c, controller_spec.MPC):
        controller["horizon"] = c.horizon_model.name
        controller["settings"] = {f.name: _plain(getattr(c.settings, f.name)) for f in fields(c.settings)}
    simulator = {"kind": s.name, **{f.name: _plain(getattr(s, f.name)) for f in fields(s)}}
    d = experiment.disturbances
    return {"scenario": experiment.scenario.source, "robot": experiment.robot, "controller": controller, "simulator": simulator,
            "reference": experiment.reference.value, "phase_duration": experiment.phase_duration, "knots": experiment.knots,
            "disturbances": {"pushes": [{"time": p.time, "force": list(p.force), "duration": p.duration, "body": p.body}
                                        for p in d.pushes],
                             **{f.name: _plain(getattr(d.model, f.name)) for f in fields(d.model)},
                             **{f.name: _plain(getattr(d.sensing, f.name)) for f in fields(d.sensing)}}}


def _plain(value: object) -> object:
    if isinstance(value, Enum):
        return value.value
    if isinstance(value, tuple):
        return [_plain(v) for v in value]
    return value
