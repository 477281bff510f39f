"""The base's orientation: its angular acceleration, world axes, toward its target, rad s⁻²."""

from __future__ import annotations

from dataclasses import dataclass

from .orientation_feedback import orientation_feedback
from .task import TaskRows


@dataclass(frozen=True)
class BaseOrientationTask:
    """Hold the floating base's orientation on its reference.

    The base's world angular acceleration is R q̈[3:6]: ω = R v[3:6], and Ṙ v[3:6] = R (ω_b × ω_b)
    = 0, so the task is R q̈[3:6] = b. R is a rotation, so |R q̈[3:6] - b| = |q̈[3:6] - Rᵀ b|: the
    rows are the identity on the columns 3-5 of q̈ with Rᵀ b, the same residual (and, held strictly,
    the same equality) at the cost of a diagonal.

    Attributes:
        gains: (Kp s⁻², Kd s⁻¹).
        weight, strict: As the `Task` Protocol.
    """

    gains: tuple[float, float] = (100.0, 20.0)
    weight: float = 1.0
    strict: bool = False
    name: str = "base"

    def rows(self, terms, ref) -> tuple[TaskRows, ...]:
        """Three rows on q̈[3:6] (the identity: see the class docstring)."""
        R = terms.base_rotation
        b = orientation_feedback(ref.base, R, R @ terms.base_angular_velocity, self.gains)
        return (TaskRows(slice(3, 6), None, R.T @ b),)
