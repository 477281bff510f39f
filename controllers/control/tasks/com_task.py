"""CoM tracking: (1/m)(A_g,lin q̈ + Ȧ_g,lin v) = c̈* + Kp (c* - c) + Kd (ċ* - ċ), m s⁻²."""

from __future__ import annotations

from dataclasses import dataclass

from .feedback import pd_acceleration
from .task import TaskRows


@dataclass(frozen=True)
class CoMTask:
    """Track the plan's CoM with PD feedback on the measured CoM and its velocity.

    Attributes:
        mass: The robot's mass, kg (the linear rows of A_g are m times the CoM's Jacobian).
        gains: (Kp s⁻², Kd s⁻¹).
        weight, strict: As the `Task` Protocol.
    """

    mass: float
    gains: tuple[float, float] = (100.0, 20.0)
    weight: float = 100.0
    strict: bool = False
    name: str = "com"

    def rows(self, terms, ref) -> tuple[TaskRows, ...]:
        """Three rows on all of q̈."""
        kp, kd = self.gains
        b = pd_acceleration(ref.com_acceleration, ref.com - terms.com, ref.com_velocity, terms.com_velocity, kp, kd)
        m = self.mass
        return (TaskRows(slice(0, terms.v.shape[0]), terms.centroidal_map[:3] / m, b - terms.centroidal_drift[:3] / m),)
