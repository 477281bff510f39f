"""The paper's two scenarios run end to end, as one JSON-ready record and as a table.

`run_scenario(scenario("chimney"))` or `run_scenario(scenario("wall-top"))` loads its robot, solves every phase's stance,
analyses each (classification, WCM, shifted WCM, cdd, timings) and, for the chimney, adds what
the paper does not give: each stance's friction threshold and the wall spacing where it is lost.
`table` prints the paper's figures beside ours. `mcwcm scenario NAME [--json]` is this module.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mcwcm.margins import EDGE_MARGIN, on_edge

from .robot import Robot
from .robots import load_robot
from .scenario import PhaseResult, analyze_phase, solve_phases
from .scenarios import Scenario, names
from .scene import Scene
from .timing import TIMING_RUNS, phase_timings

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


def solve_scenario(chosen: Scenario, with_visuals: bool = False, robot: str | None = None):
    """The robot, the scenario's scene, and each phase solved by IK and analysed: (robot, scene, results).

    Args:
        chosen: The `Scenario`.
        with_visuals: Load the robot's visual meshes (for a replay page).
        robot: The robot's name (`robots.robot_names`); None: the one the scenario is for.
    """
    model = load_robot(chosen.robot if robot is None else robot, with_visuals=with_visuals)
    scene, phases = chosen.scene(), chosen.phases()
    stances = solve_phases(model, scene, phases)
    return model, scene, [analyze_phase(p, s) for p, s in zip(phases, stances, strict=True)]


@dataclass(frozen=True, eq=False)
class ScenarioReport:
    """One scenario run: its stances analysed, as Python objects and as JSON (`to_json`).

    Attributes:
        scenario: The `Scenario` run.
        source: What the caller named it by (a built-in name or a file's path).
        robot: The robot, its stances solved.
        scene: The scene.
        results: Per phase, the `PhaseResult` (stance, contact set, WCM, timings).
        phases: Per phase, the JSON record: `PhaseResult.to_json` and the scenario's extras (the
            chimney's ``mu_threshold`` and ``spacing_limit``).
    """

    scenario: Scenario
    source: str
    robot: Robot
    scene: Scene
    results: list
    phases: list

    def to_json(self) -> dict:
        """``{"scenario", "source", "robot", "scene", "spacing_m", "phases": [...]}``, plain JSON data."""
        return {
            "scenario": self.scenario.name,
            "source": self.source,
            "robot": {"name": self.robot.name, "mass": self.robot.mass, "nq": self.robot.nq},
            "scene": scene_json(self.scene),
            "spacing_m": None,
            **self.scenario.report_fields,
            "phases": self.phases,
        }


def run_scenario(chosen: Scenario, runs: int = TIMING_RUNS, spacing_search: bool = True, with_visuals: bool = False) -> ScenarioReport:
    """Run one scenario: solve and analyse every phase's stance.

    Args:
        chosen: The `Scenario` (`scenarios.scenario(name_or_file)` makes one).
        runs: Repetitions of each timed step (medians are reported).
        spacing_search: Where the scenario has one (the chimney), bisect for the spacing where each
            stance is lost (about 10 s of IK).
        with_visuals: Load the robot's visual meshes too (for `replay`).
    """
    robot, scene, results = solve_scenario(chosen, with_visuals)
    records = []
    for r in results:
        timing, cdd_rows = phase_timings(r, runs)
        record = {**r.to_json(), "cdd_rows": cdd_rows, "timing_ms": timing}
        if chosen.phase_extras is not None:
            record.update(chosen.phase_extras(robot, r, spacing_search))
        records.append(record)
    return ScenarioReport(chosen, chosen.source, robot, scene, results, records)


def table(report: ScenarioReport) -> str:
    """The scenario's own table (the paper's figures beside ours, for the paper's scenarios) and its margins' line."""
    return report.scenario.table(report.to_json()) + "\n" + margin_line(report.phases, "static_margin", "stance")


def margin_line(phases: list[dict], field: str, what: str) -> str:
    """One line on the phases' margins (`mcwcm.margins`): the smallest, or the phases below `EDGE_MARGIN`.

    Args:
        phases: JSON phase records, each with ``name`` and `field` (a fraction of the weight, or None).
        field: The margin's key.
        what: What the margin is of, for the text ("stance", "plan").
    """
    edge = edge_phases(phases, field)
    if edge:
        listed = "; ".join(f"{p['name']!r} {p[field]:.3g}" for p in edge)
        return f"{what} margins: {len(edge)} phase(s) ON THE EDGE, below {EDGE_MARGIN:g} x weight: {listed}"
    known = [p for p in phases if p[field] is not None]
    if not known:
        return f"{what} margins: no rows in any phase (every wrench is feasible)"
    least = min(known, key=lambda p: p[field])
    return f"{what} margins: smallest {least[field]:.3g} x weight ({least['name']!r}), none below {EDGE_MARGIN:g}"


def edge_phases(phases: list[dict], field: str) -> list[dict]:
    """The phase records whose margin `field` is below `EDGE_MARGIN`."""
    return [p for p in phases if on_edge(p[field])]


def json_ready(report: ScenarioReport) -> dict:
    """The report as JSON data (`ScenarioReport.to_json`; kept for scripts that call it)."""
    return report.to_json()


def replay(report: ScenarioReport, path) -> int:
    """Write the scenario's replay page (see `playback.replay_page`); returns its size in bytes."""
    from .playback import replay_page

    return replay_page(path, report.scene, report.results, report.robot, report.scenario.camera_offset)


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
