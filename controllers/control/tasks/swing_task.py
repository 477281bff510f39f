"""Swinging surfaces: each one's linear and angular acceleration toward its trajectory."""

from __future__ import annotations

from dataclasses import dataclass

from .feedback import frame_feedback
from .task import TaskRows


@dataclass(frozen=True)
class SwingTask:
    """Move every surface that swings in this phase along its reference.

    Per swinging surface, J q̈ + J̇ v = [a* + Kp (p* - p) + Kd (v* - v); orientation feedback], six
    rows on all of q̈ (frame Jacobians LOCAL_WORLD_ALIGNED, `dynamics_terms`).

    Attributes:
        gains: (Kp s⁻², Kd s⁻¹), for position and orientation alike.
        weight, strict: As the `Task` Protocol.
    """

    gains: tuple[float, float] = (400.0, 40.0)
    weight: float = 10.0
    strict: bool = False
    name: str = "swing"

    def rows(self, terms, ref) -> tuple[TaskRows, ...]:
        """Six rows per swinging surface; none in a phase without a swing."""
        kp, kd = self.gains
        every = slice(0, terms.v.shape[0])
        out = []
        for name, fr in ref.swings.items():
            R, p = terms.placements[name]
            J = terms.jacobians[name]
            out.append(TaskRows(every, J, frame_feedback(R, p, fr.rotation, fr.position, fr.velocity, fr.acceleration, J,
                                                         terms.v, terms.drifts[name], kp, kd)))
        return tuple(out)
