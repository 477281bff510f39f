"""The whole-body tasks: each task's rows ask for the acceleration its feedback law states, and the
shared cost is Σ w |A q̈ - b|² + ε |q̈|² with strict tasks moved to the equalities.

The dynamics terms are synthetic (random A_g, Jacobians and drifts), so that every expected value
is the feedback law computed by hand, independent of Pinocchio's kinematics.
"""

from __future__ import annotations

import dataclasses
from types import SimpleNamespace

import numpy as np
import pytest
from conftest import assert_close

from mcwcm.controllers.control.acceleration_problem import cost_and_constraints
from mcwcm.controllers.control.dynamics_terms import DynamicsTerms
from mcwcm.controllers.control.motion_reference import FrameReference
from mcwcm.controllers.control.tasks import (
    TASKS,
    AngularMomentumTask,
    BaseOrientationTask,
    CoMTask,
    PostureTask,
    SwingTask,
    Task,
    TaskRows,
    TaskSettings,
)
from mcwcm.controllers.control.tasks.task_cost import TaskCost
from mcwcm.controllers.solvers.qp_solver import INFINITY
from mcwcm.exceptions import InvalidArgument

NV = 12  # a free-flyer (6) and six joints
MASS = 50.0


def _terms(rng, **changes):
    q = np.concatenate([np.zeros(3), [0, 0, 0, 1.0], rng.normal(size=NV - 6)])
    fields = {"q": q, "v": rng.normal(size=NV), "com": np.array([0.1, 0.0, 0.9]), "com_velocity": np.zeros(3),
              "momentum": np.zeros(6), "centroidal_map": rng.normal(size=(6, NV)), "centroidal_drift": rng.normal(size=6),
              "jacobians": {"hand": rng.normal(size=(6, NV))}, "drifts": {"hand": rng.normal(size=6)},
              "placements": {"hand": (np.eye(3), np.array([0.5, 0.2, 1.0]))}, "base_rotation": np.eye(3),
              "base_angular_velocity": np.zeros(3)}
    fields.update(changes)
    return DynamicsTerms(**fields)


def _still(position=None, rotation=None):
    """A frame reference at rest (at the origin, unrotated, unless told)."""
    return FrameReference(np.eye(3) if rotation is None else rotation, np.zeros(3) if position is None else position,
                          np.zeros(6), np.zeros(6))


def _reference(**changes):
    fields = {"phase": 0, "com": np.array([0.1, 0.0, 0.9]), "com_velocity": np.zeros(3), "com_acceleration": np.zeros(3),
              "angular_momentum_rate": np.zeros(3), "posture": np.zeros(NV - 6), "posture_velocity": np.zeros(NV - 6),
              "posture_acceleration": np.zeros(NV - 6), "base": _still(), "swings": {}, "contacts": ()}
    fields.update(changes)
    return SimpleNamespace(**fields)


def _exact(rows, nv=NV):
    """The least-norm q̈ meeting a task's rows exactly."""
    A = np.vstack([r.matrix(nv) for r in rows])
    b = np.concatenate([r.b for r in rows])
    return np.linalg.lstsq(A, b, rcond=None)[0]


def test_com_task_asks_the_pd_law_of_the_com():
    rng = np.random.default_rng(0)
    terms = _terms(rng, com=np.array([0.1, 0.0, 0.89]), com_velocity=np.array([-0.1, 0.0, 0.0]))
    ref = _reference(com_acceleration=np.array([0.0, 0.0, 1.0]))
    task = CoMTask(MASS, gains=(100.0, 20.0))
    qdd = _exact(task.rows(terms, ref))
    com_acceleration = (terms.centroidal_map[:3] @ qdd + terms.centroidal_drift[:3]) / MASS
    # c̈* + Kp (0.01 m up) + Kd (0.1 m/s forward) = (0, 0, 1) + (0, 0, 1) + (2, 0, 0)
    assert_close(com_acceleration, [2.0, 0.0, 2.0], atol=1e-9, what="CoM acceleration")


def test_angular_momentum_task_damps_the_momentum():
    rng = np.random.default_rng(1)
    terms = _terms(rng, momentum=np.array([0, 0, 0, 1.0, 0, 0]))
    task = AngularMomentumTask(MASS, gain=10.0)
    qdd = _exact(task.rows(terms, _reference(angular_momentum_rate=np.array([0.0, 2.0, 0.0]))))
    rate = terms.centroidal_map[3:] @ qdd + terms.centroidal_drift[3:]
    assert_close(rate, [-10.0, 2.0, 0.0], atol=1e-9, what="L̇ = L̇* - K L")


def test_posture_task_is_the_identity_on_the_joints():
    rng = np.random.default_rng(2)
    terms = _terms(rng)
    terms.q[7:], terms.v[6:] = 0.0, 0.0
    posture = np.full(NV - 6, 0.02)
    (rows,) = PostureTask(gains=(25.0, 10.0)).rows(terms, _reference(posture=posture, posture_velocity=np.full(NV - 6, 0.1)))
    assert rows.cols == slice(6, NV) and rows.A is None
    assert_close(rows.b, np.full(NV - 6, 25 * 0.02 + 10 * 0.1), what="q̈* + Kp Δq + Kd Δq̇")
    assert_close(rows.matrix(NV)[:, :6], np.zeros((NV - 6, 6)), what="the free-flyer's columns")


def test_base_task_turns_toward_its_target_about_the_right_axis():
    import pinocchio as pin

    rng = np.random.default_rng(3)
    yaw = pin.exp3(np.array([0.0, 0.0, 0.1]))  # the target: 0.1 rad about z
    R = pin.exp3(np.array([0.2, 0.0, 0.0]))  # measured: 0.2 rad about x
    terms = _terms(rng, base_rotation=R, base_angular_velocity=np.zeros(3))
    (rows,) = BaseOrientationTask(gains=(100.0, 20.0)).rows(terms, _reference(base=_still(rotation=yaw)))
    assert rows.cols == slice(3, 6)
    # the world angular acceleration R q̈[3:6] is asked to be Kp R e, the error rotation R Exp(e) = R*
    # with e in the base frame; R a rotation, the rows say it as q̈[3:6] = Rᵀ (Kp R e) = Kp e
    assert rows.A is None
    e = pin.log3(R.T @ yaw)
    assert_close(R @ rows.b, 100.0 * R @ e, what="Kp R log(Rᵀ R*) in world axes")
    assert_close(R @ pin.exp3(e), yaw, what="the error's rotation reaches the target")


def test_swing_task_pulls_each_swinging_surface_toward_its_reference():
    rng = np.random.default_rng(4)
    terms = _terms(rng)
    assert SwingTask().rows(terms, _reference()) == ()  # nothing swings: no rows
    target = terms.placements["hand"][1] + np.array([0.0, 0.0, 0.01])
    task = SwingTask(gains=(400.0, 40.0))
    rows = task.rows(terms, _reference(swings={"hand": _still(position=target)}))
    qdd = _exact(rows)
    J, drift = terms.jacobians["hand"], terms.drifts["hand"]
    velocity = J @ terms.v
    acceleration = J @ qdd + drift
    assert_close(acceleration[:3], [0, 0, 400.0 * 0.01] - 40.0 * velocity[:3], atol=1e-8, what="linear")
    assert_close(acceleration[3:], -40.0 * velocity[3:], atol=1e-8, what="angular (no rotation error)")


def test_settings_make_one_task_of_each_kind_in_order():
    s = TaskSettings(strict=("com",), weights=(("com", 5.0), ("angular_momentum", 1.0), ("posture", 0.5), ("base", 2.0),
                                               ("swing", 3.0)))
    tasks = s.tasks(MASS)
    assert tuple(t.name for t in tasks) == TASKS
    assert all(isinstance(t, Task) for t in tasks)
    assert [t.weight for t in tasks] == [5.0, 1.0, 0.5, 2.0, 3.0]
    assert [t.strict for t in tasks] == [True, False, False, False, False]
    assert tasks[0].mass == MASS and tasks[0].gains == s.com_gains


@pytest.mark.parametrize(("changes", "named"), [
    ({"weights": (("com", 1.0),)}, "angular_momentum"),
    ({"weights": (("elbow", 1.0),)}, "elbow"),
    ({"weights": (("com", -1.0), ("angular_momentum", 1.0), ("posture", 1.0), ("base", 1.0), ("swing", 1.0))},
     "weights['com']"),
    ({"strict": ("tilt",)}, "tilt"),
    ({"com_gains": (100.0,)}, "com_gains"),
    ({"swing_gains": (400.0, float("nan"))}, "swing_gains Kd"),
    ({"regularization": 0.0}, "regularization"),
])
def test_settings_refuse_what_no_task_can_use(changes, named):
    with pytest.raises(InvalidArgument, match=named.replace("[", r"\[").replace("]", r"\]")):
        TaskSettings(**changes)


class _NoLimits:
    def acceleration_bounds(self, q, v, dt):
        return np.full(NV - 6, -1e3), np.full(NV - 6, 1e3)


def test_cost_is_the_weighted_sum_of_squared_residuals():
    rng = np.random.default_rng(5)
    terms = _terms(rng)
    ref = _reference(swings={"hand": _still(position=np.array([0.4, 0.2, 1.0]))})
    settings = TaskSettings()
    tasks = settings.tasks(MASS)
    H, g, A, _b, lo, _hi = cost_and_constraints(tasks, settings.regularization, _NoLimits(), terms, (), ref, 1e-3)
    assert A.shape == (0, NV) and np.all(lo[:6] == -INFINITY) and np.all(lo[6:] == -1e3)

    def cost(x):
        total = settings.regularization * x @ x
        for t in tasks:
            for r in t.rows(terms, ref):
                total += t.weight * np.sum((r.matrix(NV) @ x - r.b) ** 2)
        return total

    x1, x2 = rng.normal(size=NV), rng.normal(size=NV)
    # the quadratic model x'Hx + 2 g'x differs from the cost by a constant
    assert_close(cost(x1) - cost(x2), (x1 @ H @ x1 + 2 * g @ x1) - (x2 @ H @ x2 + 2 * g @ x2), rtol=1e-9, atol=1e-6,
                 what="cost differences")


def test_strict_task_becomes_equalities_after_the_contacts():
    rng = np.random.default_rng(6)
    terms = _terms(rng)
    settings = TaskSettings(strict=("com",))
    tasks = tuple(t for t in settings.tasks(MASS) if t.name in ("com", "posture"))
    H, _g, A, b, *_ = cost_and_constraints(tasks, settings.regularization, _NoLimits(), terms, ("hand",), _reference(), 1e-3)
    (com_rows,) = tasks[0].rows(terms, _reference())
    assert A.shape == (9, NV)
    assert_close(A[:6], terms.jacobians["hand"], what="the contact first")
    assert_close(b[:6], -terms.drifts["hand"], what="J q̈ = -J̇ v")
    assert_close(A[6:], com_rows.matrix(NV), what="then the strict task")
    # the strict CoM task is not in the cost: H is the posture's identity and ε elsewhere
    assert_close(np.diag(H)[:6], np.full(6, settings.regularization), what="base columns")


def test_contact_feedback_pulls_a_contact_back_to_its_anchor():
    """With contact gains, J q̈ + J̇ v = -Kp e - Kd J v: e the surface's pose error from where its phase found it."""
    import pinocchio as pin

    rng = np.random.default_rng(8)
    terms = _terms(rng)
    R, p = terms.placements["hand"]
    turned = pin.exp3(np.array([0.0, 0.0, 0.02]))
    anchor = (turned.T @ R, p - np.array([0.003, 0.0, -0.001]))  # the surface has moved 3 mm, turned 0.02 rad
    tasks = TaskSettings().tasks(MASS)[:1]
    args = (tasks, 1e-6, _NoLimits(), terms, ("hand",))
    _, _, _, b, *_ = cost_and_constraints(*args, _reference(anchors={"hand": anchor}), 1e-3, (100.0, 20.0))
    expected = -100.0 * np.concatenate([p - anchor[1], pin.log3(R @ anchor[0].T)]) - 20.0 * (terms.jacobians["hand"] @ terms.v)
    assert_close(b[:6], expected - terms.drifts["hand"], what="the PD law toward the anchor")
    assert_close(pin.log3(R @ anchor[0].T), [0.0, 0.0, 0.02], atol=1e-12, what="the rotation error")
    # no gains (the default): the contact is held still, whatever its anchor
    _, _, _, b0, *_ = cost_and_constraints(*args, _reference(anchors={"hand": anchor}), 1e-3)
    assert_close(b0[:6], -terms.drifts["hand"], what="J q̈ = -J̇ v")
    with pytest.raises(InvalidArgument, match="contact_gains Kp must be >= 0"):
        TaskSettings(contact_gains=(-1.0, 20.0))


class _ElbowTask:
    """A caller's task on two columns of q̈ (the `Task` Protocol, none of the built-in classes)."""

    name, weight, strict = "elbow", 3.0, False

    def rows(self, terms, ref):
        return (TaskRows(slice(7, 9), np.array([[1.0, -1.0]]), np.array([0.5])),)


def _random_tick(rng):
    """Terms and a reference with every field the fixed tasks read away from zero, and a swing."""
    import pinocchio as pin

    terms = _terms(rng, com_velocity=rng.normal(size=3), momentum=rng.normal(size=6), base_rotation=pin.exp3(rng.normal(size=3)),
                   base_angular_velocity=rng.normal(size=3))
    base = FrameReference(pin.exp3(rng.normal(size=3)), np.zeros(3), rng.normal(size=6), rng.normal(size=6))
    ref = _reference(com=rng.normal(size=3), com_velocity=rng.normal(size=3), com_acceleration=rng.normal(size=3),
                     angular_momentum_rate=rng.normal(size=3), posture=rng.normal(size=NV - 6),
                     posture_velocity=rng.normal(size=NV - 6), posture_acceleration=rng.normal(size=NV - 6), base=base,
                     swings={"hand": FrameReference(pin.exp3(rng.normal(size=3)), rng.normal(size=3), rng.normal(size=6),
                                                    rng.normal(size=6))})
    return terms, ref


@pytest.mark.parametrize("case", ["defaults", "random gains and weights", "a strict task", "a subset", "a caller's task"])
def test_the_compiled_cost_is_the_sum_of_the_tasks_rows(case):
    """`TaskCost` computes the fixed-shape tasks in one kernel: its H, g and strict rows are those of every task's rows."""
    rng = np.random.default_rng(["defaults", "random gains and weights", "a strict task", "a subset", "a caller's task"].index(case))
    settings = TaskSettings()
    if case == "random gains and weights":
        pair = lambda: (float(rng.uniform(1, 500)), float(rng.uniform(1, 50)))  # noqa: E731
        settings = TaskSettings(com_gains=pair(), posture_gains=pair(), base_gains=pair(), swing_gains=pair(),
                                angular_momentum_gain=float(rng.uniform(0, 20)),
                                weights=tuple((t, float(rng.uniform(0, 100))) for t in TASKS), regularization=1e-3)
    if case == "a strict task":
        settings = TaskSettings(strict=("base",))
    tasks = settings.tasks(MASS)
    if case == "a subset":
        tasks = tuple(t for t in tasks if t.name in ("com", "base", "swing"))
    if case == "a caller's task":
        tasks = (*tasks, _ElbowTask())
    compiled, rows = TaskCost(tasks), TaskCost(tasks, compiled=False)
    expected_rows = {"defaults": ("swing",), "random gains and weights": ("swing",), "a strict task": ("base", "swing"),
                     "a subset": ("swing",), "a caller's task": ("swing", "elbow")}[case]
    assert tuple(t.name for t in compiled.rows_tasks) == expected_rows
    assert rows.rows_tasks == tasks
    for _ in range(20):
        terms, ref = _random_tick(rng)
        H, g, strict_A, strict_b = compiled(terms, ref, settings.regularization)
        H0, g0, strict_A0, strict_b0 = rows(terms, ref, settings.regularization)
        assert_close(H, H0, rtol=1e-13, atol=1e-13 * np.abs(H0).max(), what="H")
        assert_close(g, g0, rtol=1e-13, atol=1e-13 * np.abs(g0).max(), what="g")
        assert len(strict_A) == len(strict_A0) == (case == "a strict task")
        for a, a0, b, b0 in zip(strict_A, strict_A0, strict_b, strict_b0, strict=True):
            assert_close(a, a0, what="strict rows")
            assert_close(b, b0, rtol=1e-13, atol=1e-13, what="strict right-hand side")


def test_the_compiled_cost_takes_arrays_of_any_layout():
    """A caller's terms in column-major order (the kernel's types are row-major): the rows' sum, not a TypeError."""
    rng = np.random.default_rng(9)
    terms, ref = _random_tick(rng)
    tasks = TaskSettings().tasks(MASS)
    H0, g0, *_ = TaskCost(tasks, compiled=False)(terms, ref, 1e-6)
    terms = dataclasses.replace(terms, centroidal_map=np.asfortranarray(terms.centroidal_map), base_rotation=terms.base_rotation.T.copy().T)
    H, g, *_ = TaskCost(tasks)(terms, ref, 1e-6)
    assert_close(H, H0, rtol=1e-13, atol=1e-13 * np.abs(H0).max(), what="H")
    assert_close(g, g0, rtol=1e-13, atol=1e-13 * np.abs(g0).max(), what="g")
