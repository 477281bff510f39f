"""One experiment's run as `mcwcm run` shows it: a text table, and optionally its plot and replay page.

`run_table(result.to_json())` prints per phase the tracking, how far the CoM went from the plan,
the worst contact margin, the slip and the QP failures, then whether the run completed;
`write_files(result, out_dir)` writes the control plot and the replay page (`motion_demo` writes
the same two for the demo). The run itself is an `Experiment`'s (`experiment.Experiment.run`).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .motion_demo import run_page
from .plot import plot_runs


def write_files(result, out_dir) -> dict:
    """Write ``NAME-SIMULATOR-control.png`` and ``NAME-SIMULATOR-motion.html`` into out_dir; their paths.

    `result` is an `ExperimentResult` whose experiment was prepared with visuals
    (`Experiment.prepare(with_visuals=True)`): the page draws the robot's meshes.
    """
    e = result.experiment
    label = f"{e.scenario.name}-{e.simulator.name}"
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    plot = out / f"{label}-control.png"
    plot_runs([result.run], plot, title=f"{label}: whole-body control (WCM)")
    page = out / f"{label}-motion.html"
    run_page(result.run, page, e.scenario.camera_offset)
    return {"control_plot": str(plot), "motion_page": str(page)}


def run_table(report: dict) -> str:
    """The report as a text table, one row per phase."""
    header = f"{'phase':<52} {'track max':>9} {'rms':>6} {'plan':>6} {'contact':>8} {'slip':>7} {'QP fail':>7}"
    lines = [f"{report['scenario']} in {report['simulator']}" + (" (motors limited)" if report["motor_limits"] else ""),
             header, "-" * len(header)]
    for p in report["phases"]:
        contact = "-" if p["contact_margin_min"] is None else f"{p['contact_margin_min']:+.4f}"
        slip = "-" if p["slip_max_mm"] is None else f"{p['slip_max_mm']:.2f}"
        lines.append(f"{p['name'][:52]:<52} {p['tracking_max_mm']:>7.1f}mm {p['tracking_rms_mm']:>6.1f} "
                     f"{p['plan_deviation_max_mm']:>6.1f} {contact:>8} {slip:>7} {p['qp_failures']:>7}")
    state = "completed" if report["completed"] else ("FELL " if report["fell"] else "STOPPED ") + (report["stopped"] or "")
    began = report.get("began")
    if began is not None and report["completed"]:  # a stopped run names it in `stopped`
        lines.append(f"trouble began in phase {began['phase_name']!r} at {began['time']:.3f} s: {began['reason']}")
    rtf = report["real_time_factor"]
    lines.append(f"{state}; {report['simulated_s']:.2f} of {report['planned_s']:.2f} s simulated in {report['wall_s']:.1f} s "
                 f"(real-time factor {np.nan if rtf is None else rtf:.2f}), tick {report['tick_ms_median']:.3f} ms median")
    lines.append(f"track: |CoM - reference| ({report['reference']} reference, mm); plan: largest |CoM - plan| (mm); "
                 "contact: worst cone margin of the simulated contact wrenches (x weight); "
                 "slip: largest tangential drift of a contact surface in contact (mm)")
    return "\n".join(lines)
