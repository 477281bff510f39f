"""Contact models and modes are values: an invalid combination cannot be built, a name is refused
where a model is asked for, and no code under controllers/ chooses a mode by comparing strings."""

from __future__ import annotations

import ast
import pickle
import re
from pathlib import Path

import numpy as np
import pytest

import mcwcm
from mcwcm.controllers import CoMPlanner, ForceVariables, RowMode, WCMRows
from mcwcm.controllers.control.controller import WholeBodyController
from mcwcm.controllers.control.model_qp import whole_body_qp
from mcwcm.controllers.planning.contact_model import CONTACT_MODELS, check_contact_model
from mcwcm.controllers.planning.receding_horizon import HorizonSettings, HorizonSolver, MPCOptions, RecedingHorizonPlanner

CONTROLLERS = Path(__file__).resolve().parent.parent / "controllers"
#: The names of the contact models and of the modes that used to be strings: none of them may be
#: compared against under controllers/ (the CLI and the file readers turn names into values).
MODE_NAMES = {"wcm", "forces", "tsid", "lazy", "all", "quadprog", "proxsuite", "tracking", "mpc", "pinocchio", "mujoco",
              "elliptic", "pyramidal", "direct", "rehearsed", "push", "mass", "noise"}
#: Variables that held such a name.
MODE_VARIABLES = {"formulation", "mpc_formulation", "rows", "solver"}


def test_options_live_with_the_model_they_belong_to():
    with pytest.raises(TypeError):
        ForceVariables(torques=False)  # the force-variable QP makes its torques anyway
    with pytest.raises(TypeError):
        WCMRows(torque_limits=True)  # torque limits need the force variables
    with pytest.raises(TypeError):
        ForceVariables(rows=RowMode.ALL)  # row modes are the WCM's


@pytest.mark.parametrize("build, field", [
    (lambda: WCMRows(rows="all"), "WCMRows.rows"), (lambda: WCMRows(torques=0), "WCMRows.torques"),
    (lambda: ForceVariables(torque_limits="yes"), "ForceVariables.torque_limits"),
    (lambda: HorizonSettings(solver="quadprog"), "HorizonSettings.solver"),
    (lambda: MPCOptions(contact_model="wcm"), "MPCOptions.contact_model"),
    (lambda: MPCOptions(settings={"horizon": 1.0}), "MPCOptions.settings"),
])
def test_a_name_where_a_value_belongs_is_refused_with_its_field(build, field):
    with pytest.raises(mcwcm.InvalidArgument, match=field):
        build()


def test_models_are_frozen_picklable_values_with_their_names():
    for model in (WCMRows(), WCMRows(rows=RowMode.ALL, torques=False), ForceVariables(), ForceVariables(torque_limits=True)):
        assert pickle.loads(pickle.dumps(model)) == model and hash(model) == hash(pickle.loads(pickle.dumps(model)))
        with pytest.raises(AttributeError):
            model.name = "other"
    assert [m.name for m in CONTACT_MODELS] == ["wcm", "forces"]
    assert WCMRows().label == "wcm" and ForceVariables(torque_limits=True).label == "forces + torque limits"
    assert WCMRows().torques and not WCMRows(torques=False).torques and ForceVariables().torques
    assert RowMode("lazy") is RowMode.LAZY and HorizonSolver("quadprog") is HorizonSolver.QUADPROG  # the readers' way in
    assert pickle.loads(pickle.dumps(MPCOptions(ForceVariables()))) == MPCOptions(ForceVariables())


def test_every_consumer_refuses_what_is_no_contact_model():
    cs = mcwcm.ContactSet(mcwcm.rectangle([0, 0, 0], np.eye(3), 0.2, 0.1, 0.8))
    phases = [mcwcm.ContactPhase(1.0, cs, "stand")]
    with pytest.raises(mcwcm.InvalidArgument, match="contact_model must be WCMRows"):
        check_contact_model("wcm")
    with pytest.raises(mcwcm.InvalidArgument, match="contact_model"):
        CoMPlanner(phases, 90.0, [0, 0, 0.9], [0, 0, 0.9], contact_model="wcm")
    grid = np.linspace(0.0, 1.0, 11)
    with pytest.raises(mcwcm.InvalidArgument, match="contact_model"):
        RecedingHorizonPlanner(lambda t: (np.zeros(3),) * 3, grid, lambda t: 0, lambda t: (0,), 90.0, [], contact_model="forces")
    with pytest.raises(mcwcm.InvalidArgument, match="contact_sets"):
        RecedingHorizonPlanner(lambda t: (np.zeros(3),) * 3, grid, lambda t: 0, lambda t: (0,), 90.0, [],
                               contact_model=ForceVariables())
    with pytest.raises(mcwcm.InvalidArgument, match="contact_model"):
        whole_body_qp("forces", None, [], [], None, 1e-3)
    with pytest.raises(mcwcm.InvalidArgument, match="mpc must be None or MPCOptions"):
        WholeBodyController(None, None, [], mpc="wcm")


def _compares(path: Path):
    """Every ==, !=, in, not in of the module, with its operands."""
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Compare) and any(isinstance(op, (ast.Eq, ast.NotEq, ast.In, ast.NotIn)) for op in node.ops):
            yield node, [node.left, *node.comparators]


def _named(node) -> str | None:
    if isinstance(node, ast.Name):
        return node.id
    if isinstance(node, ast.Attribute):
        return node.attr
    return None


#: Where modes may be read from strings: the command line (the file readers compare none: they look names up).
READERS = {"mcwcm/cli.py"}
SOURCES = sorted(p for folder in ("controllers", "robots", "mcwcm", "benchmarks", "examples")
                 for p in (CONTROLLERS.parent / folder).rglob("*.py") if str(p.relative_to(CONTROLLERS.parent)) not in READERS)


@pytest.mark.parametrize("path", SOURCES, ids=lambda p: str(p.relative_to(CONTROLLERS.parent)))
def test_no_mode_is_chosen_by_comparing_names(path):
    for node, operands in _compares(path):
        leaves = [e for o in operands for e in (o.elts if isinstance(o, (ast.Tuple, ast.List, ast.Set)) else [o])]
        strings = {o.value for o in leaves if isinstance(o, ast.Constant) and isinstance(o.value, str)}
        assert not strings & MODE_NAMES, f"{path.name} line {node.lineno} compares with {sorted(strings & MODE_NAMES)}"
        named = {_named(o) for o in operands} & MODE_VARIABLES
        assert not (named and strings), f"{path.name} line {node.lineno} compares {sorted(named)} with a string"
    source = path.read_text(encoding="utf-8")
    for tuple_name in ("FORMULATIONS", "ROW_MODES", "SOLVERS"):
        assert not re.search(rf"^{tuple_name} = \(", source, re.MULTILINE), f"{path.name} defines {tuple_name}, a tuple of mode names"
