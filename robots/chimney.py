"""Scenario 1 of the paper: climbing between two vertical walls (the paper's section 6).

The scene (`chimney_scene`): two parallel walls, inner faces at y = ±spacing/2, no ground. Only
the hands (palm patches) and the soles' front edges touch the walls. The cycle's three stances:
feet edges only (4 contacts), feet and hands (12), hands only (8). μ = 0.8, 4-sided pyramids.

The spacing, 1.0 m, suits Talos: its legs reach the walls with the hip turned out, and its
palms with the forearm along the wall.
"""

from __future__ import annotations

from dataclasses import dataclass

from mcwcm.exceptions import UnreachableStance
from mcwcm.friction_threshold import friction_threshold

from .placement import Placement
from .robot import Robot
from .scenario import PhaseResult, ScenarioPhase, residual_text
from .scenario_value import Scenario
from .scene import Scene, chimney_scene
from .stance import Stance, solve_stance

#: Wall spacing, metres.
SPACING = 1.0
#: Heights of the feet edges and the palms on the walls, metres (the walls' centre is at 1.5 m).
FEET_HEIGHT = 1.0
HANDS_HEIGHT = 1.9
WALL_CENTRE = 1.5

#: The replay's camera, relative to the CoM: looking into the chimney along its walls.
CAMERA_OFFSET = (-3.2, 0.0, 0.4)

#: Hanging by the hands, the climber bends its knees to bring the feet up off the walls.
LEGS_TUCKED = {"leg_left_4_joint": 2.0, "leg_right_4_joint": 2.0}

#: The paper's LP times, ms, by number of contacts.
PAPER_LP_MS = {4: 0.2, 8: 0.35, 12: 0.55}


def scene(spacing: float = SPACING, mu: float = 0.8) -> Scene:
    """The chimney: two parallel walls `spacing` apart."""
    return chimney_scene(spacing, mu)


def _on_left(surface: str, height: float) -> Placement:
    # the left wall's face (-y) has tangent x and bitangent z
    return Placement(surface, "left_wall", (0.0, height - WALL_CENTRE))


def _on_right(surface: str, height: float) -> Placement:
    # the right wall's face (+y) has tangent z and bitangent x
    return Placement(surface, "right_wall", (height - WALL_CENTRE, 0.0))


def phases() -> list[ScenarioPhase]:
    """The climbing cycle's stances: feet edges (4 contacts), feet and hands (12), hands (8)."""
    feet = [_on_left("left_sole_front", FEET_HEIGHT), _on_right("right_sole_front", FEET_HEIGHT)]
    hands = [_on_left("left_hand", HANDS_HEIGHT), _on_right("right_hand", HANDS_HEIGHT)]
    table = [("1: feet edges only", feet, {}), ("2: feet edges and hands", feet + hands, {}), ("3: hands only", hands, LEGS_TUCKED)]
    return [
        ScenarioPhase(name, tuple(placements), {"contacts": n, "lp_ms": PAPER_LP_MS[n], "arbitrary_com_acceleration": True}, posture)
        for (name, placements, posture), n in zip(table, (4, 12, 8), strict=True)
    ]


@dataclass(frozen=True)
class SpacingLimit:
    """Where a stance is lost as the walls move apart.

    Attributes:
        reached: The widest spacing tried where IK found the stance (metres).
        lost: The narrowest spacing tried where it did not (metres); None if none was tried.
        stance: The stance at `reached`.
    """

    reached: float
    lost: float | None
    stance: Stance


def spacing_limit(robot: Robot, phase: ScenarioPhase, start: Stance, widest: float = 2.0, tol: float = 0.02,
                  max_iterations: int = 200) -> SpacingLimit:
    """Bisection on the wall spacing for the widest at which IK still finds `phase`'s stance.

    The walls are parallel, so wherever the stance exists it allows arbitrary CoM acceleration;
    it is lost where Talos can no longer reach both walls. Each solve starts from the last stance
    found. Placements are given in the walls' own coordinates, so they carry over unchanged.

    Args:
        robot: The robot.
        phase: The phase (its placements).
        start: Its stance at `SPACING`, known to exist.
        widest: Upper end of the search, metres.
        tol: Width of the final bracket, metres.
        max_iterations: IK budget per spacing tried.
    """
    lo, hi, best = SPACING, widest, start
    try:
        best = solve_stance(robot, scene(hi), list(phase.placements), q_start=start.q, max_iterations=max_iterations)
        return SpacingLimit(hi, None, best)
    except UnreachableStance:
        pass
    while hi - lo > tol:
        mid = 0.5 * (lo + hi)
        try:
            best = solve_stance(robot, scene(mid), list(phase.placements), q_start=best.q, max_iterations=max_iterations)
            lo = mid
        except UnreachableStance:
            hi = mid
    return SpacingLimit(lo, hi, best)


def phase_extras(robot, r: PhaseResult, spacing_search: bool) -> dict:
    """What the paper does not give: each stance's friction threshold, and the spacing where it is lost."""
    threshold = friction_threshold(r.contact_set)
    extras = {"mu_threshold": None if threshold is None else {"lower": threshold.lower, "upper": threshold.upper,
                                                              "vanishes": threshold.vanishes}}
    if spacing_search:
        limit = spacing_limit(robot, r.phase, r.stance)
        extras["spacing_limit"] = {"reached_m": limit.reached, "lost_m": limit.lost,
                                   "arbitrary_at_reached": limit.stance.contact_set().allows_arbitrary_com_acceleration()}
    return extras


def table(report: dict) -> str:
    """The paper's LP times beside ours, with the friction threshold and the spacing where each stance is lost."""
    phases = report["phases"]
    header = (f"{'stance':<26} {'contacts':>8} {'arbitrary':>9} {'LP paper':>8} {'LP ours':>7} {'LP HiGHS':>8} "
              f"{'mu threshold':>12} {'lost at':>9} {'residual mm/mrad':>16}")
    lines = [f"Chimney: two parallel walls {report['spacing_m']:g} m apart, mu = 0.8, 4-sided pyramids; times in ms "
             "(medians)", header, "-" * len(header)]
    for p in phases:
        t, th, lim = p["timing_ms"], p["mu_threshold"], p.get("spacing_limit")
        mu = "none" if th is None else ("0+" if th["vanishes"] else f"{th['upper']:.4f}")
        lost = "-" if lim is None else ("> 2 m" if lim["lost_m"] is None else f"{lim['reached_m']:.2f} m")
        lines.append(
            f"{p['name']:<26} {len(p['contacts']):>8} {'yes' if p['arbitrary_com_acceleration'] else 'no':>9} "
            f"{p['paper']['lp_ms']:>8.2f} {t['lp']:>7.3f} {t['lp_linprog']:>8.3f} {mu:>12} {lost:>9} {residual_text(p):>16}"
        )
    lines.append("mu threshold: smallest mu still allowing any CoM acceleration (0+: any mu > 0; the walls are parallel). "
                 "lost at: widest spacing where IK still finds the stance.")
    return "\n".join(lines)


SCENARIO = Scenario(
    name="chimney",
    summary="climbing between two parallel walls (the paper's scenario 1)",
    scene=scene,
    phases=phases,
    camera_offset=CAMERA_OFFSET,
    table=table,
    phase_extras=phase_extras,
    report_fields={"spacing_m": SPACING},
    robot="talos",
)
