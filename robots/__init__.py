"""The robot layer: robots described by data (Talos, G1) in Pinocchio, their contact surfaces, scenes, stances (IK), scenarios.

Installed as `mcwcm.robots`. May import `mcwcm` and `mcwcm.controllers.solvers` (the IK step's QP).
Pinocchio is imported when a robot is loaded, not before.
"""

from .placement import Placement, Target
from .robot import Robot
from .robots import load_robot, robot_names
from .scenario import PhaseResult, ScenarioPhase, analyze_phase, solve_phases
from .scene import Block, Scene, SceneSurface, chimney_scene, wall_top_scene
from .stance import Stance, solve_stance
from .surfaces import RobotSurface
from .talos import load_talos

__all__ = [
    "Block",
    "PhaseResult",
    "Placement",
    "Robot",
    "RobotSurface",
    "ScenarioPhase",
    "Scene",
    "SceneSurface",
    "Stance",
    "Target",
    "analyze_phase",
    "chimney_scene",
    "load_robot",
    "load_talos",
    "robot_names",
    "solve_phases",
    "solve_stance",
    "wall_top_scene",
]
