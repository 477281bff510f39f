"""Posture: q̈_j = q̈*_j + Kp (q*_j - q_j) + Kd (q̇*_j - q̇_j) for every actuated joint, rad s⁻²."""

from __future__ import annotations

from dataclasses import dataclass

from mcwcm.robots.configuration import joint_positions, joint_rows, joint_slice

from .feedback import pd_acceleration
from .task import TaskRows


@dataclass(frozen=True)
class PostureTask:
    """Follow the reference posture (from stance to stance) joint by joint.

    Attributes:
        gains: (Kp s⁻², Kd s⁻¹).
        weight, strict: As the `Task` Protocol.
    """

    gains: tuple[float, float] = (25.0, 10.0)
    weight: float = 0.01
    strict: bool = False
    name: str = "posture"

    def rows(self, terms, ref) -> tuple[TaskRows, ...]:
        """One row per joint (nv - 6 of them), the identity on the joints' columns of q̈."""
        kp, kd = self.gains
        q, v = joint_positions(terms.q), joint_rows(terms.v)
        b = pd_acceleration(ref.posture_acceleration, ref.posture - q, ref.posture_velocity, v, kp, kd)
        return (TaskRows(joint_slice(terms.v.shape[0]), None, b),)
