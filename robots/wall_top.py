"""Scenario 2 of the paper: moving sideways while hanging from the top of a wall (its Table I).

The scene (`wall_top_scene`): ground at z = 0; a wall whose front face is at x = 0.55 m, 1.2 m
high; a 45° incline 0.3 m high along the wall's foot. Hands go on the wall top (palm face down,
7 cm beyond its edge), the right foot on the incline, the left foot on the ground or, with its
front edge only, on the wall's face. Each phase repositions one limb (left foot, left hand, right
hand, right foot), and the robot moves to its left (+y). μ = 0.8, 4-sided pyramids.
"""

from __future__ import annotations

import dataclasses

from .placement import Placement
from .scenario import Phase
from .scene import Scene, wall_top_scene

FORWARD = (1.0, 0.0, 0.0)
#: The wall's front face is 1.2 m tall, centred at z = 0.6: (u, v) on it are (height - 0.6, y).
LEFT_FOOT_ON_WALL = Placement("left_sole_front", "wall.front", (-0.15, 0.2), (0.0, 1.0, 0.0))

#: Phase 1's CoM in the x-y plane: between the left sole (ground) and the right (incline).
FEET_ONLY_COM = (0.25, -0.04)

#: Table I of the paper: contacts, WCM and shifted-WCM times in ms.
PAPER_TABLE = [
    {"contacts": 8, "wcm_ms": 2.34, "shifted_ms": 0.038},
    {"contacts": 12, "wcm_ms": 4.29, "shifted_ms": 0.047},
    {"contacts": 10, "wcm_ms": 2.75, "shifted_ms": 0.041},
    {"contacts": 10, "wcm_ms": 3.55, "shifted_ms": 0.042},
    {"contacts": 12, "wcm_ms": 4.2, "shifted_ms": 0.046},
    {"contacts": 12, "wcm_ms": 3.17, "shifted_ms": 0.038},
]


def _hand(side: str, y: float) -> Placement:
    return Placement(f"{side}_hand", "wall.top", (-0.17, y))


def scene() -> Scene:
    """The wall-top scene with μ = 0.8."""
    return wall_top_scene(mu=0.8, wall_x=0.55)


def phases() -> list[Phase]:
    """The six phases of Table I, with exactly its contacts (8, 12, 10, 10, 12, 12)."""
    right_foot = Placement("right_sole", "incline", (0.0, -0.12), FORWARD)
    right_foot_moved = Placement("right_sole", "incline", (0.0, 0.0), FORWARD)
    table = [
        ("1: right foot inclined, left foot ground", [right_foot, Placement("left_sole", "ground", (0.1, 0.1), FORWARD)]),
        ("2: right foot inclined, both hands top", [right_foot, _hand("left", 0.25), _hand("right", -0.25)]),
        ("3: right foot inclined, left foot vertical, right hand top", [right_foot, LEFT_FOOT_ON_WALL, _hand("right", -0.25)]),
        ("4: left foot vertical, both hands top", [LEFT_FOOT_ON_WALL, _hand("left", 0.4), _hand("right", -0.25)]),
        ("5: right foot inclined, both hands top", [right_foot_moved, _hand("left", 0.4), _hand("right", -0.25)]),
        ("6: left foot ground, both hands top",
         [Placement("left_sole", "ground", (0.1, 0.2), FORWARD), _hand("left", 0.4), _hand("right", -0.25)]),
    ]
    phases = [Phase(name, tuple(placements), paper) for (name, placements), paper in zip(table, PAPER_TABLE, strict=True)]
    # on its feet alone the robot stands only with its CoM over them (between the two soles)
    phases[0] = dataclasses.replace(phases[0], com_target=FEET_ONLY_COM)
    return phases
