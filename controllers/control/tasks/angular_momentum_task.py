"""Angular momentum damping: (1/m)(A_g,ang q̈ + Ȧ_g,ang v) = (L̇* - K L)/m, m² s⁻²."""

from __future__ import annotations

from dataclasses import dataclass

from .task import TaskRows


@dataclass(frozen=True)
class AngularMomentumTask:
    """Follow the plan's rate of angular momentum about the CoM and damp the measured L.

    The rows are divided by the mass, so that their scale is the CoM task's.

    Attributes:
        mass: The robot's mass, kg.
        gain: K, s⁻¹.
        weight, strict: As the `Task` Protocol.
    """

    mass: float
    gain: float = 10.0
    weight: float = 1.0
    strict: bool = False
    name: str = "angular_momentum"

    def rows(self, terms, ref) -> tuple[TaskRows, ...]:
        """Three rows on all of q̈."""
        m = self.mass
        b = (ref.angular_momentum_rate - self.gain * terms.momentum[3:] - terms.centroidal_drift[3:]) / m
        return (TaskRows(slice(0, terms.v.shape[0]), terms.centroidal_map[3:] / m, b),)
