"""The paper's two scenarios run end to end, as one JSON-ready record and as a table.

`run_scenario("chimney")` or `run_scenario("wall-top")` loads Talos, solves every phase's stance,
analyses each (classification, WCM, shifted WCM, cdd, timings) and, for the chimney, adds what
the paper does not give: each stance's friction threshold and the wall spacing where it is lost.
`table` prints the paper's figures beside ours. `mcwcm scenario NAME [--json]` is this module.
"""

from __future__ import annotations

import numpy as np

from .scenario import TIMING_RUNS, PhaseResult, analyze_phase, solve_phases
from .scenarios import names, scenario
from .scene import Scene
from .talos import load_talos

#: The built-in scenarios' names (the registry's, `scenarios.names`).
SCENARIOS = names()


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
        UnknownName: No scenario has that name.
    """
    chosen = scenario(name)
    robot = load_talos(with_visuals=with_visuals)
    scene, phases = chosen.scene(), chosen.phases()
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
    chosen = scenario(name)
    robot, scene, results = solve_scenario(name, runs, with_visuals)
    out = []
    for r in results:
        record = r.to_json()
        if chosen.phase_extras is not None:
            record.update(chosen.phase_extras(robot, r, spacing_search))
        out.append(record)
    return {
        "scenario": chosen.name,
        "source": name,
        "robot": {"name": robot.name, "mass": robot.mass, "nq": robot.nq},
        "scene": scene_json(scene),
        "spacing_m": None,
        **chosen.report_fields,
        "phases": out,
        "results": results,
        "objects": {"robot": robot, "scene": scene, "scenario": chosen},
    }


def table(report: dict) -> str:
    """The paper's figures beside ours, one row per phase (the scenario's own table)."""
    chosen = report.get("objects", {}).get("scenario") or scenario(report["scenario"])
    return chosen.table(report)


def json_ready(report: dict) -> dict:
    """The report without its Python objects, for `json.dumps`."""
    return {k: v for k, v in report.items() if k not in ("results", "objects")}


def replay(report: dict, path) -> int:
    """Write the scenario's replay page (see `playback.replay_page`); returns its size in bytes."""
    from .playback import replay_page

    objects = report["objects"]
    camera = objects["scenario"].camera_offset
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
