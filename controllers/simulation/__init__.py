"""Closed-loop simulation of the robot under a controller: the welded-contact Pinocchio simulator.

`welded.simulate` integrates `pinocchio.constraintDynamics` at 1 kHz with every contact held as a
rigid constraint, and checks each surface's constraint wrench against its true friction cone at
every step. May import `mcwcm`, the solvers, `mcwcm.robots` and the planning, control and peers layers.
"""

from .welded import SimulationLog, simulate

__all__ = ["SimulationLog", "simulate"]
