"""One scenario end to end: stances, CoM plan, whole-body control in simulation, page, plots.

`motion_demo(scenario("wall-top"), "replay")` writes into the folder
- ``wall-top-plan.png``: the CoM plan (`plot.plot_plan`);
- ``wall-top-control.png``: CoM tracking, WCM and contact margins, torque ratios (`plot.plot_runs`);
- ``wall-top-motion.html``: the simulated motion (`robots.motion_replay.motion_page`);
and returns the plan's report, the run's summary and the torque answer as plain data.
`motion_table` prints them. `mcwcm demo` runs this for each scenario it is given.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from mcwcm.robots.scenarios import Scenario

from ..planning.verification import verify_plan
from .closed_loop import ReferenceMode, torque_answer
from .experiment import Experiment
from .plot import plot_plan, plot_runs
from .scenario_plan import PHASE_DURATION, plan_report


def motion_demo(chosen: Scenario, out_dir, log=None, progress=None) -> dict:
    """Run the scenario end to end and write its page and plots (see the module docstring).

    The run is `demo_experiment(chosen)`: the WCM controller tracking the plan directly, welded.

    Args:
        chosen: The `Scenario`.
        out_dir: The output folder (made if missing).
        log: Called with progress lines (None: silent).
        progress: Called with the simulation's fraction done (None: silent).
    """
    from ..simulation.log import DT

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    say = log or (lambda line: None)
    label = chosen.name  # a scenario file's own name: what its output files are called
    experiment = demo_experiment(chosen)
    prepared = experiment.prepare(log=log, with_visuals=True)
    problem, plan = prepared.problem, prepared.plan
    check = verify_plan(plan, problem.phases, problem.mass)
    report = {"plan": plan_report(problem, plan, check)}
    plot_plan(plan, [p.name for p in problem.phases], out / f"{label}-plan.png", title=f"{label} CoM plan")
    say(f"closed loop: {label}, {plan.durations.sum():.1f} s at {1 / DT:.0f} Hz")
    run = experiment.run(prepared, progress=progress).run
    report["closed_loop"] = run.log.summary()
    report["closed_loop"]["wall_s"] = run.wall_s
    report["torques"] = torque_answer(run)
    plot_runs([run], out / f"{label}-control.png", title=f"{label}: whole-body control (WCM) in simulation")
    page = out / f"{label}-motion.html"
    size = run_page(run, page, chosen.camera_offset)
    say(f"motion page: {page} ({size / 1e6:.1f} MB)")
    report["files"] = {"motion_page": str(page), "plan_plot": str(out / f"{label}-plan.png"),
                       "control_plot": str(out / f"{label}-control.png")}
    return report


def demo_experiment(chosen: Scenario) -> Experiment:
    """The demo's run of a scenario: the WCM controller tracking the plan directly (1 s phases), welded."""
    return Experiment(chosen, reference=ReferenceMode.DIRECT, phase_duration=PHASE_DURATION)


def run_page(run, path, camera_offset) -> int:
    """Write the replay page of a closed-loop run (its frames, every `FRAME_EVERY` steps); its size, bytes.

    Args:
        run: A `closed_loop.ClosedLoopRun` (its problem needs the robot's visual meshes).
        path: The page's file.
        camera_offset: Shape (3,): the direction the page looks from (the scenario's).
    """
    from mcwcm.robots.motion_replay import motion_page

    from ..simulation.log import DT, FRAME_EVERY

    log, problem = run.log, run.problem
    frames = [(q, forces) for _, q, forces in log.frames]
    phase_of_frame = [int(log.phase[i * FRAME_EVERY]) for i in range(len(frames))]
    return motion_page(path, problem.scene, problem.robot, frames, phase_of_frame, log.phase_names, log.com,
                       log.com_reference, camera_offset, 1.0 / (FRAME_EVERY * DT))


def motion_table(report: dict) -> str:
    """The closed-loop summary and the torque answer as a text table, one row per phase."""
    s = report["closed_loop"]
    header = (f"{'phase':<58} {'track max':>9} {'rms':>6} {'contact':>8} {'tau/max':>8} {'best':>6} "
              f"{'joint':<18} {'QP fail':>7}")
    lines = [header, "-" * len(header)]
    torques = {t["phase"]: t for t in report["torques"]}
    for p in s["phases"]:
        t = torques[p["name"]]
        contact = "-" if p["contact_margin_min"] is None else f"{p['contact_margin_min']:+.4f}"
        lines.append(f"{p['name']:<58} {1e3 * p['tracking_error_max_m']:>7.1f}mm {1e3 * p['tracking_error_rms_m']:>6.1f} "
                     f"{contact:>8} {t['torque_ratio_max']:>8.2f} {t['least_ratio_max']:>6.2f} {t['joint']:<18} "
                     f"{p['qp_failures']:>7}")
    stopped = s["stopped"]
    lines.append(f"{s['steps']} steps, tick {s['tick_ms_median']:.3f} ms median, {s['violations']} contact-cone "
                 f"violations, {s['qp_failures']} failed QP ticks, simulated in {s['wall_s']:.1f} s"
                 + ("" if stopped is None else f"; STOPPED at {stopped['time']:.3f} s: {stopped['reason']}"))
    lines.append("contact: worst cone margin of the simulated contact wrenches (x weight); tau/max: largest "
                 "|τ|/τ_max with the controller's forces; best: the least any force split allows (LP)")
    worst = np.max([a["position_error"] for a in s["arrivals"]], initial=0.0)
    lines.append(f"contacts made: {len(s['arrivals'])}, farthest {1e3 * worst:.1f} mm from the stance they aimed at")
    return "\n".join(lines)
