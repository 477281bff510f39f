"""The motion rehearsed before it is run, free of the scene: swing paths, knot postures, scene rows, the rehearsal.

`rehearse` runs the controller's tasks on a kinematic robot with the scene as constraints
(`SceneClearance`), the swinging limbs on `SwingPath`s and the posture on `KnotPostures` (IK
stances at the plan's knots); `RehearsedReference` hands the result to the whole-body controller.
"""

from .knot_postures import KnotPostures, knot_stances
from .rehearsal import Rehearsal, RehearsalSettings, rehearse
from .rehearsed_reference import RehearsedReference
from .scene_clearance import SceneClearance
from .swing_path import SwingPath

__all__ = ["KnotPostures", "Rehearsal", "RehearsalSettings", "RehearsedReference", "SceneClearance", "SwingPath",
           "knot_stances", "rehearse"]
