"""The paper's two scenarios run end to end, as one JSON-ready record and as a table.

`run_scenario("chimney")` or `run_scenario("wall-top")` loads Talos, solves every phase's stance,
analyses each (classification, WCM, shifted WCM, cdd, timings) and, for the chimney, adds what
the paper does not give: each stance's friction threshold and the wall spacing where it is lost.
`table` prints the paper's figures beside ours. `mcwcm scenario NAME [--json]` is this module.
"""

from __future__ import annotations

import numpy as np

from mcwcm.exceptions import UnknownName
from mcwcm.friction_threshold import friction_threshold

from . import chimney, wall_top
from .scenario import TIMING_RUNS, PhaseResult, analyze_phase, solve_phases
from .scene import Scene
from .talos import load_talos

SCENARIOS = ("chimney", "wall-top")


def scene_json(scene: Scene) -> dict:
    """The scene's surfaces as plain data (world frame, metres)."""
    return {
        "name": scene.name,
        "surfaces": [
            {"name": s.name, "center": s.center.tolist(), "rotation": s.rotation.tolist(), "extent": list(s.extent), "mu": s.mu}
            for s in scene.surfaces.values()
        ],
    }


def solve_scenario(name: str, runs: int = TIMING_RUNS, with_visuals: bool = False):
    """Talos, the scenario's scene, and each phase solved by IK and analysed: (robot, scene, results).

    Raises:
        UnknownName: Not one of `SCENARIOS`.
    """
    if name not in SCENARIOS:
        raise UnknownName(f"scenario must be one of {list(SCENARIOS)}, got {name!r}")
    module = chimney if name == "chimney" else wall_top
    robot = load_talos(with_visuals=with_visuals)
    scene, phases = module.scene(), module.phases()
    stances = solve_phases(robot, scene, phases)
    return robot, scene, [analyze_phase(p, s, runs=runs) for p, s in zip(phases, stances, strict=True)]


def run_scenario(name: str, runs: int = TIMING_RUNS, spacing_search: bool = True, with_visuals: bool = False) -> dict:
    """Run one scenario.

    Args:
        name: ``"chimney"`` or ``"wall-top"``.
        runs: Repetitions of each timed step (medians are reported).
        spacing_search: For the chimney, bisect for the spacing where each stance is lost (about
            10 s of IK).
        with_visuals: Load the robot's visual meshes too (for `replay`).

    Returns:
        ``{"scenario", "robot", "scene", "phases": [...]}`` with each phase as
        `PhaseResult.to_json` and, for the chimney, ``mu_threshold`` and ``spacing_limit``.
        The `PhaseResult` objects are under ``"results"`` and the robot and scene under
        ``"objects"`` (not JSON: `json_ready` drops both).

    Raises:
        UnknownName: Not one of `SCENARIOS`.
    """
    robot, scene, results = solve_scenario(name, runs, with_visuals)
    out = []
    for r in results:
        record = r.to_json()
        if name == "chimney":
            record.update(_chimney_extras(robot, r, spacing_search))
        out.append(record)
    return {
        "scenario": name,
        "robot": {"name": robot.name, "mass": robot.mass, "nq": robot.nq},
        "scene": scene_json(scene),
        "spacing_m": chimney.SPACING if name == "chimney" else None,
        "phases": out,
        "results": results,
        "objects": {"robot": robot, "scene": scene},
    }


def _chimney_extras(robot, r: PhaseResult, spacing_search: bool) -> dict:
    threshold = friction_threshold(r.contact_set)
    extras = {"mu_threshold": None if threshold is None else {"lower": threshold.lower, "upper": threshold.upper,
                                                              "vanishes": threshold.vanishes}}
    if spacing_search:
        limit = chimney.spacing_limit(robot, r.phase, r.stance)
        extras["spacing_limit"] = {"reached_m": limit.reached, "lost_m": limit.lost,
                                   "arbitrary_at_reached": limit.stance.contact_set().allows_arbitrary_com_acceleration()}
    return extras


def _ms(x) -> str:
    return "-" if x is None else f"{x:.3f}"


def table(report: dict) -> str:
    """The paper's figures beside ours, one row per phase."""
    phases = report["phases"]
    if report["scenario"] == "chimney":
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
                f"{p['paper']['lp_ms']:>8.2f} {t['lp']:>7.3f} {t['lp_linprog']:>8.3f} {mu:>12} {lost:>9} {_residual(p):>16}"
            )
        lines.append("mu threshold: smallest mu still allowing any CoM acceleration (0+: any mu > 0; the walls are parallel). "
                     "lost at: widest spacing where IK still finds the stance.")
        return "\n".join(lines)
    header = (f"{'phase':<58} {'contacts':>8} {'WCM paper':>9} {'WCM ours':>8} {'shift paper':>11} {'shift ours':>10} "
              f"{'cdd':>7} {'rows':>5} {'cdd rows':>8} {'LP skipped':>10} {'residual mm/mrad':>16}")
    lines = ["Table I: hanging from the top of a wall, mu = 0.8, 4-sided pyramids; times in ms (medians)", header, "-" * len(header)]
    for p in phases:
        t, paper = p["timing_ms"], p["paper"]
        rows = "-" if p["cdd_rows"] is None else str(p["cdd_rows"])
        lines.append(
            f"{p['name']:<58} {len(p['contacts']):>4} ({paper['contacts']:>2}) {paper['wcm_ms']:>9.2f} {t['wcm']:>8.3f} "
            f"{paper['shifted_ms']:>11.3f} {t['shifted']:>10.3f} {_ms(t['cdd']):>7} {p['rows']:>5} {rows:>8} "
            f"{'yes' if p['lp_skipped'] else 'no':>10} {_residual(p):>16}"
        )
    lines.append("contacts: ours (paper's). cdd: pycddlib's double description of the same cone, same run "
                 "('-' where its float mode fails).")
    return "\n".join(lines)


def _residual(p: dict) -> str:
    r = p["residual"]
    return f"{1e3 * r['position_m']:.1e}/{1e3 * r['rotation_rad']:.1e}"


def json_ready(report: dict) -> dict:
    """The report without its Python objects, for `json.dumps`."""
    return {k: v for k, v in report.items() if k not in ("results", "objects")}


def replay(report: dict, path) -> int:
    """Write the scenario's replay page (see `playback.replay_page`); returns its size in bytes."""
    from .playback import replay_page

    objects = report["objects"]
    camera = chimney.CAMERA_OFFSET if report["scenario"] == "chimney" else None
    return replay_page(path, objects["scene"], report["results"], objects["robot"], camera)


def check_against_lp(results: list[PhaseResult], draws: int = 20, seed: int = 0) -> list[dict]:
    """Each phase's W against the LP on sampled wrenches: the examples' self-check.

    Wrenches come from `mcwcm.ground_truth.sample_wrenches` (inside, random, and on both sides of
    facets), `draws` batches per phase; those within its boundary band are not compared.

    Returns:
        Per phase: ``{"name", "checked", "disagreements"}``.
    """
    from mcwcm.ground_truth import compare_with_lp, sample_wrenches

    rng = np.random.default_rng(seed)
    out = []
    for r in results:
        G = r.contact_set.wrench_generators(r.wcm.point)
        wrenches = [w for _ in range(draws) for w in sample_wrenches(rng, G, r.wcm)]
        bad, checked = compare_with_lp(r.contact_set, r.wcm, r.wcm.point, wrenches)
        out.append({"name": r.phase.name, "checked": checked, "disagreements": len(bad)})
    return out
