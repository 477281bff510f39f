"""Closed-loop simulation of the robot under a controller: welded contacts in Pinocchio, or MuJoCo's own.

A simulator is a value (`simulator.Welded`, `simulator.MuJoCo`, both `simulator.Simulator`s) that
runs a `loop.LoopSetup` (robot, controller, reference, contacts) over a `loop.SimulationSpan`
(duration, start, `disturbances.Disturbances`) and returns a `log.SimulationLog`. `welded.simulate`
integrates `pinocchio.constraintDynamics` at 1 kHz with every contact held as a rigid constraint,
and checks each surface's constraint wrench against its true friction cone at every step;
`mujoco_sim.simulate_mujoco` lets MuJoCo's soft contacts decide. May import `mcwcm`, the solvers,
`mcwcm.robots` and the planning, control and peers layers.
"""

from .disturbances import Disturbances, ModelError, Push, Sensing
from .log import SimulationLog
from .loop import LoopSetup, SimulationSpan
from .simulator import MuJoCo, Simulator, Welded
from .welded import simulate

__all__ = ["Disturbances", "LoopSetup", "ModelError", "MuJoCo", "Push", "Sensing", "SimulationLog", "SimulationSpan", "Simulator",
           "Welded", "simulate"]
