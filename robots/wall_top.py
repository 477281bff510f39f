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
from .scenario import ScenarioPhase, ms_text, residual_text
from .scenario_value import Scenario
from .scene import Scene, wall_top_scene

FORWARD = (1.0, 0.0, 0.0)
#: The wall's front face is 1.2 m tall, centred at z = 0.6: (u, v) on it are (height - 0.6, y).
LEFT_FOOT_ON_WALL = Placement("left_sole_front", "wall.front", (-0.15, 0.2), (0.0, 1.0, 0.0))

#: The replay's camera direction: from the front left, a little above (as `playback.CAMERA_OFFSET`).
CAMERA_OFFSET = (-1.2, -3.2, 0.9)

#: Phase 1's CoM in the x-y plane: between the left sole (ground) and the right (incline).
FEET_ONLY_COM = (0.25, -0.04)
#: How far inside its joint limits each stance keeps every joint, radians (`ScenarioPhase.limit_margin`).
ROOM = 0.03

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


def phases() -> list[ScenarioPhase]:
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
    # every stance 0.03 rad inside the joint limits: at 0.1 mrad the second one had the torso and the
    # right shoulder on theirs, and a 5 % mass error in MuJoCo then asked them past (docs/robustness.md)
    phases = [ScenarioPhase(name, tuple(placements), paper, limit_margin=ROOM)
              for (name, placements), paper in zip(table, PAPER_TABLE, strict=True)]
    # on its feet alone the robot stands only with its CoM over them (between the two soles)
    phases[0] = dataclasses.replace(phases[0], com_target=FEET_ONLY_COM)
    return phases


def table(report: dict) -> str:
    """Table I of the paper beside ours: contacts, WCM and shifted-WCM times, rows, cdd."""
    phases = report["phases"]
    header = (f"{'phase':<58} {'contacts':>8} {'WCM paper':>9} {'WCM ours':>8} {'shift paper':>11} {'shift ours':>10} "
              f"{'cdd':>7} {'rows':>5} {'cdd rows':>8} {'LP skipped':>10} {'residual mm/mrad':>16}")
    lines = ["Table I: hanging from the top of a wall, mu = 0.8, 4-sided pyramids; times in ms (medians)", header, "-" * len(header)]
    for p in phases:
        t, paper = p["timing_ms"], p["paper"]
        rows = "-" if p["cdd_rows"] is None else str(p["cdd_rows"])
        lines.append(
            f"{p['name']:<58} {len(p['contacts']):>4} ({paper['contacts']:>2}) {paper['wcm_ms']:>9.2f} {t['wcm']:>8.3f} "
            f"{paper['shifted_ms']:>11.3f} {t['shifted']:>10.3f} {ms_text(t['cdd']):>7} {p['rows']:>5} {rows:>8} "
            f"{'yes' if p['lp_skipped'] else 'no':>10} {residual_text(p):>16}"
        )
    lines.append("contacts: ours (paper's). cdd: pycddlib's double description of the same cone, same run "
                 "('-' where its float mode fails).")
    return "\n".join(lines)


SCENARIO = Scenario(
    name="wall-top",
    summary="moving sideways while hanging from a wall top (the paper's Table I)",
    scene=scene,
    phases=phases,
    camera_offset=CAMERA_OFFSET,
    table=table,
    robot="talos",
)
