"""The tasks' gains, weights and priorities, and the task objects they make."""

from __future__ import annotations

from dataclasses import dataclass

from mcwcm.exceptions import InvalidArgument
from mcwcm.validation import positive_number, tolerance

from .angular_momentum_task import AngularMomentumTask
from .base_orientation_task import BaseOrientationTask
from .com_task import CoMTask
from .posture_task import PostureTask
from .swing_task import SwingTask
from .task import Task

#: The tasks' names, in the order the QP sums them.
TASKS = ("com", "angular_momentum", "posture", "base", "swing")


@dataclass(frozen=True)
class TaskSettings:
    """Gains (Kp s⁻², Kd s⁻¹), weights and priorities of the tasks.

    Attributes:
        com_gains, posture_gains, base_gains, swing_gains: (Kp, Kd).
        contact_gains: (Kp, Kd) of each contact surface's feedback toward where it was when its
            phase began: its acceleration is -Kp e - Kd ė instead of zero (`cost_and_constraints`).
            (0, 0) by default: welded contacts do not move. Real (or MuJoCo's) contacts give a
            little, and without it nothing brings back a foot that has rolled on its edge (the
            chimney's feet edges in MuJoCo: 0.16 rad at the ankle within 0.6 s);
            `closed_loop.REHEARSED_TASKS` uses (100, 20).
        integral_gains: (Ki of the CoM, Ki of the posture), s⁻³: integral action on the two tasks
            (`integral_action`); (0, 0) by default. `closed_loop.REHEARSED_TASKS` uses (200, 200):
            with the simulated mass 10 % off, it is what lets the wall top complete in MuJoCo.
        integral_limit: Each integral is clipped to ± this (m s, rad s): anti-windup.
        integral_band: (CoM, joint), m and rad: an error beyond it is not integrated
            (conditional integration). A model error leaves millimetres and centiradians; a
            push leaves tens of millimetres for a second, and integrated, it wound the integral
            up into a swing of its own (see `integral_action`).
        angular_momentum_gain: K, s⁻¹.
        weights: (task name, weight) pairs, per unit of its squared residual; every name of
            `TASKS` once.
        regularization: Weight of |q̈|² (and, in the force-variable controller, of the forces
            in units of the robot's weight): keeps the QP strictly convex.
        strict: Names of tasks held exactly, as equality constraints.

    Raises:
        InvalidArgument: A gain or weight not a finite number >= 0 (gains > 0), a task name not
            in `TASKS`, a weight missing or given twice.
    """

    com_gains: tuple[float, float] = (100.0, 20.0)
    angular_momentum_gain: float = 10.0
    posture_gains: tuple[float, float] = (25.0, 10.0)
    base_gains: tuple[float, float] = (100.0, 20.0)
    swing_gains: tuple[float, float] = (400.0, 40.0)
    contact_gains: tuple[float, float] = (0.0, 0.0)
    integral_gains: tuple[float, float] = (0.0, 0.0)
    integral_limit: float = 0.05
    integral_band: tuple[float, float] = (0.03, 0.3)
    weights: tuple = (("com", 100.0), ("angular_momentum", 1.0), ("posture", 0.01), ("base", 1.0), ("swing", 10.0))
    regularization: float = 1e-6
    strict: tuple = ()

    def __post_init__(self) -> None:
        for field in ("com_gains", "posture_gains", "base_gains", "swing_gains", "contact_gains", "integral_gains"):
            gains = getattr(self, field)
            if not isinstance(gains, tuple | list) or len(gains) != 2:
                raise InvalidArgument(f"TaskSettings.{field} must be a pair (Kp, Kd), got {gains!r}")
            check = tolerance if field in ("contact_gains", "integral_gains") else positive_number  # zero: no such feedback
            for name, x in zip(("Kp", "Kd"), gains, strict=True):
                check(x, f"TaskSettings.{field} {name}", InvalidArgument)
        tolerance(self.angular_momentum_gain, "TaskSettings.angular_momentum_gain", InvalidArgument)
        positive_number(self.integral_limit, "TaskSettings.integral_limit", InvalidArgument)
        if not isinstance(self.integral_band, tuple | list) or len(self.integral_band) != 2:
            raise InvalidArgument(f"TaskSettings.integral_band must be a pair (CoM m, joint rad), got {self.integral_band!r}")
        for name, x in zip(("CoM", "joint"), self.integral_band, strict=True):
            positive_number(x, f"TaskSettings.integral_band {name}", InvalidArgument)
        positive_number(self.regularization, "TaskSettings.regularization", InvalidArgument)
        for pair in self.weights:
            if not isinstance(pair, tuple | list) or len(pair) != 2:
                raise InvalidArgument(f"TaskSettings.weights must hold (task, weight) pairs, got {pair!r}")
            if pair[0] not in TASKS:
                raise InvalidArgument(f"TaskSettings.weights: unknown task {pair[0]!r} (tasks: {', '.join(TASKS)})")
            tolerance(pair[1], f"TaskSettings.weights[{pair[0]!r}]", InvalidArgument)
        names = [pair[0] for pair in self.weights]
        missing = [t for t in TASKS if names.count(t) != 1]
        if missing:
            raise InvalidArgument(f"TaskSettings.weights must give each task one weight; not so for {', '.join(missing)}")
        for name in self.strict:
            if name not in TASKS:
                raise InvalidArgument(f"TaskSettings.strict: unknown task {name!r} (tasks: {', '.join(TASKS)})")

    def weight(self, task: str) -> float:
        """The weight of a task."""
        return float(dict(self.weights)[task])

    def tasks(self, mass: float) -> tuple[Task, ...]:
        """The task objects, in `TASKS` order, for a robot of this mass (kg)."""
        w, strict = self.weight, set(self.strict)
        return (CoMTask(mass, self.com_gains, w("com"), "com" in strict),
                AngularMomentumTask(mass, self.angular_momentum_gain, w("angular_momentum"), "angular_momentum" in strict),
                PostureTask(self.posture_gains, w("posture"), "posture" in strict),
                BaseOrientationTask(self.base_gains, w("base"), "base" in strict),
                SwingTask(self.swing_gains, w("swing"), "swing" in strict))
