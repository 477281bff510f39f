"""The free-flyer layout helper (robots/configuration.py), and the rule that nothing else slices the base off by hand."""

from __future__ import annotations

import ast
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from mcwcm.robots.configuration import (
    BASE_NQ,
    BASE_NV,
    JointBounds,
    base_columns,
    base_rows,
    joint_columns,
    joint_effort_limits,
    joint_position_limits,
    joint_positions,
    joint_rows,
    joint_slice,
    joint_velocity_limits,
    set_joint_positions,
)

ROOT = Path(__file__).resolve().parent.parent
#: The folders whose code must use the helper, and the one module allowed to hold the layout.
FOLDERS = ("robots", "controllers", "benchmarks", "examples")
HELPER = ROOT / "robots" / "configuration.py"
#: The free flyer's sizes in q and v, which a raw slice's bound would give away.
FREE_FLYER_BOUNDS = {BASE_NQ, BASE_NV}

NQ, NV = 12, 11  # a free flyer and five one-coordinate joints


def _q() -> np.ndarray:
    return np.arange(NQ, dtype=float) + 0.5


def test_the_layout_is_pinocchios_free_flyer():
    assert (BASE_NQ, BASE_NV) == (7, 6)
    assert joint_slice(NV) == slice(6, NV)
    assert np.arange(NV)[joint_slice(NV)].tolist() == list(range(6, NV))


def test_joint_positions_are_a_view_of_q_after_the_base():
    q = _q()
    joints = joint_positions(q)
    assert joints.shape == (NQ - 7,) and np.shares_memory(joints, q)
    assert np.array_equal(joints, q[7:])
    joints[0] = -1.0
    assert q[7] == -1.0


def test_set_joint_positions_writes_into_q_and_leaves_the_base():
    q = _q()
    base = q[:7].copy()
    set_joint_positions(q, np.full(NQ - 7, 2.0))
    assert np.array_equal(q[:7], base) and np.all(q[7:] == 2.0)
    set_joint_positions(q, 3.0)  # anything that broadcasts
    assert np.all(q[7:] == 3.0)


@pytest.mark.parametrize("shape", [(NV,), (NV, NV), (NV, 4)])
def test_rows_split_a_tangent_array_into_base_and_joints(shape):
    x = np.arange(np.prod(shape), dtype=float).reshape(shape)
    base, joints = base_rows(x), joint_rows(x)
    assert base.shape == (6, *shape[1:]) and joints.shape == (NV - 6, *shape[1:])
    assert np.array_equal(base, x[:6]) and np.array_equal(joints, x[6:])
    assert np.shares_memory(base, x) and np.shares_memory(joints, x)
    assert np.array_equal(np.concatenate([base, joints]), x)
    joint_rows(x)[:] = 0.0  # a write through the view lands in x
    assert not x[6:].any()


def test_columns_split_a_jacobian_into_base_and_joints():
    J = np.arange(3 * NV, dtype=float).reshape(3, NV)
    base, joints = base_columns(J), joint_columns(J)
    assert base.shape == (3, 6) and joints.shape == (3, NV - 6)
    assert np.array_equal(base, J[:, :6]) and np.array_equal(joints, J[:, 6:])
    assert np.shares_memory(base, J) and np.shares_memory(joints, J)


def _model() -> SimpleNamespace:
    """A stand-in for a Pinocchio model: its four limit vectors, the base's entries infinite."""
    return SimpleNamespace(lowerPositionLimit=np.concatenate([np.full(7, -np.inf), -np.arange(1.0, 6.0)]),
                           upperPositionLimit=np.concatenate([np.full(7, np.inf), np.arange(1.0, 6.0)]),
                           velocityLimit=np.concatenate([np.full(6, np.inf), np.arange(10.0, 15.0)]),
                           effortLimit=np.concatenate([np.full(6, np.inf), np.arange(100.0, 105.0)]))


def test_joint_limits_drop_the_base():
    m = _model()
    lower, upper = joint_position_limits(m)
    assert np.array_equal(lower, -np.arange(1.0, 6.0)) and np.array_equal(upper, np.arange(1.0, 6.0))
    assert np.array_equal(joint_velocity_limits(m), np.arange(10.0, 15.0))
    assert np.array_equal(joint_effort_limits(m), np.arange(100.0, 105.0))
    assert np.shares_memory(lower, m.lowerPositionLimit)  # the model's own numbers, not a copy


def test_joint_bounds_are_a_read_only_copy():
    m = _model()
    b = JointBounds.of(m)
    assert np.array_equal(b.lower, m.lowerPositionLimit[7:]) and np.array_equal(b.upper, m.upperPositionLimit[7:])
    assert np.array_equal(b.velocity, m.velocityLimit[6:]) and np.array_equal(b.effort, m.effortLimit[6:])
    for a in (b.lower, b.upper, b.velocity, b.effort):
        assert not a.flags.writeable and not np.shares_memory(a, m.lowerPositionLimit)
    with pytest.raises(ValueError, match="read-only"):
        b.lower[0] = 0.0


def _is_constant(node, values) -> bool:
    return isinstance(node, ast.Constant) and type(node.value) is int and node.value in values


def _is_free_flyer_slice(s: ast.Slice) -> bool:
    """``[7:]``, ``[6:]``, ``[:6]``, ``[:7]`` (or ``[0:6]``): a bound that is the base's size, the other end open."""
    if s.step is not None:
        return False
    after_base = _is_constant(s.lower, FREE_FLYER_BOUNDS) and s.upper is None
    the_base = (s.lower is None or _is_constant(s.lower, {0})) and _is_constant(s.upper, FREE_FLYER_BOUNDS)
    return after_base or the_base


def _raw_free_flyer_slices(text: str) -> list[tuple[int, str]]:
    """Each ``x[7:]``-like subscript (also ``J[:, 6:]``) and ``slice(6, ...)`` call in source text, as (line, code)."""
    out = []
    for node in ast.walk(ast.parse(text)):
        if isinstance(node, ast.Subscript):
            parts = node.slice.elts if isinstance(node.slice, ast.Tuple) else [node.slice]
            hit = any(isinstance(p, ast.Slice) and _is_free_flyer_slice(p) for p in parts)
        elif isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id == "slice":
            hit = bool(node.args) and _is_constant(node.args[0], FREE_FLYER_BOUNDS)
        else:
            continue
        if hit:
            out.append((node.lineno, ast.get_source_segment(text, node)))
    return sorted(out)


def test_the_scan_flags_each_raw_form_and_not_the_other_sixes():
    flagged = ["q[7:]", "v[6:]", "M[:6]", "x[:7]", "y[0:6]", "J[:, 6:]", "J[:, :6]", "slice(6, nv)", "slice(7)"]
    allowed = ["slice(6 * k, 6 * k + 6)", "t[:, 6:9]", "q[3:7]", "v[3:6]", "x[1:]", "w[:3]", "m[::6]", "s[6]"]
    text = "\n".join(flagged + allowed) + "\n"
    assert _raw_free_flyer_slices(text) == [(i + 1, code) for i, code in enumerate(flagged)]


def test_no_raw_free_flyer_slicing_outside_the_helper():
    """Code splits q, v and their matrices into base and joints through robots/configuration.py only.

    A slice with 6 or 7 as a bound (``q[7:]``, ``tau[6:]``, ``M[:6]``, ``J[:, 6:]``, ``slice(6, nv)``)
    is taken for the free flyer. A 6 that is something else (a wrench's rows) gets a name instead.
    """
    offenders = [f"{path.relative_to(ROOT)}:{line}: {code}" for folder in FOLDERS for path in sorted((ROOT / folder).rglob("*.py"))
                 if path != HELPER for line, code in _raw_free_flyer_slices(path.read_text())]
    assert not offenders, "raw free-flyer slicing (use mcwcm.robots.configuration):\n" + "\n".join(offenders)
