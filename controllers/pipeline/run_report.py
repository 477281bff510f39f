"""One experiment's run as `mcwcm run` shows it: a text table, and optionally its plot and replay page.

`run_table(result.to_json())` names the controller, prints per phase the tracking, how far the CoM
went from the plan, the worst contact margin, the slip, the QP failures and the largest torque
ratio with its joint, then whether the run completed and where the torques exceeded the motors' limits;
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
    title = f"{e.scenario.name} in {e.simulator.name}: {controller_text(result.to_json())}"  # the file's name, not its path
    plot_runs([result.run], plot, title=title)
    page = out / f"{label}-motion.html"
    run_page(result.run, page, e.scenario.camera_offset)
    return {"control_plot": str(plot), "motion_page": str(page)}


#: A joint whose largest |τ| / τ_max in a phase exceeds this is over its motor's effort limit
#: (the URDF's); the ratio is of the torque the controller asked for.
TORQUE_LIMIT_RATIO = 1.0


def controller_text(report: dict) -> str:
    """The controller a run's report names, e.g. ``"tracking controller (wcm contacts)"``.

    From the report's ``experiment.controller`` (its kind, contact model, torque limits and, for
    the MPC, the re-plan's model); ``report["controller"]`` alone when the report has no experiment.
    """
    c = report.get("experiment", {}).get("controller") or {"kind": report["controller"]}
    options = []
    if "contact" in c:
        options.append(f"{c['contact']} contacts" + (" + torque limits" if c.get("torque_limits") else ""))
    if "horizon" in c:
        options.append(f"re-planned with {c['horizon']}")
    return f"{c['kind']} controller" + (f" ({', '.join(options)})" if options else "")


def run_table(report: dict) -> str:
    """The report as a text table: the controller, then one row per phase, then the run's end and the torques.

    Per phase: the tracking, how far the CoM went from the plan, the worst contact margin, the
    slip, the QP failures, and the largest |τ| / τ_max with its joint (over TORQUE_LIMIT_RATIO:
    the motor could not give that torque).
    """
    header = (f"{'phase':<52} {'track max':>9} {'rms':>6} {'plan':>6} {'contact':>8} {'slip':>7} {'QP fail':>7} "
              f"{'tau/max':>8} joint")
    limits = "motors limited to their effort limits" if report["motor_limits"] else "motors not limited"
    robot = report.get("robot") or {}
    on = f" on {robot['name']} ({robot['mass_kg']:.2f} kg)" if robot.get("mass_kg") is not None else ""
    lines = [f"{report['scenario']} in {report['simulator']}{on}: {controller_text(report)}, {report['reference']} reference, "
             f"{limits}", header, "-" * len(header)]
    for p in report["phases"]:
        contact = "-" if p["contact_margin_min"] is None else f"{p['contact_margin_min']:+.4f}"
        slip = "-" if p["slip_max_mm"] is None else f"{p['slip_max_mm']:.2f}"
        over = "!" if p["torque_ratio_max"] > TORQUE_LIMIT_RATIO else " "
        lines.append(f"{p['name'][:52]:<52} {p['tracking_max_mm']:>7.1f}mm {p['tracking_rms_mm']:>6.1f} "
                     f"{p['plan_deviation_max_mm']:>6.1f} {contact:>8} {slip:>7} {p['qp_failures']:>7} "
                     f"{p['torque_ratio_max']:>7.2f}{over} {p['torque_joint']}")
    state = "completed" if report["completed"] else ("FELL " if report["fell"] else "STOPPED ") + (report["stopped"] or "")
    began = report.get("began")
    if began is not None and report["completed"]:  # a stopped run names it in `stopped`
        lines.append(f"trouble began in phase {began['phase_name']!r} at {began['time']:.3f} s: {began['reason']}")
    rtf = report["real_time_factor"]
    lines.append(f"{state}; {report['simulated_s']:.2f} of {report['planned_s']:.2f} s simulated in {report['wall_s']:.1f} s "
                 f"(real-time factor {np.nan if rtf is None else rtf:.2f}), tick {report['tick_ms_median']:.3f} ms median")
    lines.append(torque_line(report))
    lines.append(arrival_line(report))
    lines.append(f"track: |CoM - reference| ({report['reference']} reference, mm); plan: largest |CoM - plan| (mm); "
                 "contact: worst cone margin of the simulated contact wrenches (x weight); "
                 "slip: largest tangential drift of a contact surface in contact (mm); "
                 "tau/max: largest |τ|/τ_max the controller asked for, and its joint (!: over the motor's limit)")
    return "\n".join(lines)


def arrival_line(report: dict) -> str:
    """One line on the contacts the run made: how many, the farthest from its target, and whether any missed."""
    arrivals = report.get("arrivals", [])
    if not arrivals:
        return "contacts made: none (no surface landed)"
    worst = max(arrivals, key=lambda a: a["position_error_mm"])
    line = (f"contacts made: {len(arrivals)}, farthest {worst['position_error_mm']:.1f} mm from its target "
            f"({worst['surface']} at {worst['time']:.2f} s)")
    if report.get("landed", True):
        return line
    return f"{line}: OFF TARGET, beyond {report['arrival_tolerance_mm']:g} mm (the contact was taken where the surface was)"


def torque_line(report: dict) -> str:
    """One line on the torques: the worst ratio, its joint and phase, and the phases over the motors' limits.

    Phases are numbered from 1 in the order run (the report's ``phases``).
    """
    phases = report["phases"]
    if not phases:
        return "torques: no phase was simulated"
    k = max(range(len(phases)), key=lambda i: phases[i]["torque_ratio_max"])
    over = [str(i + 1) for i, p in enumerate(phases) if p["torque_ratio_max"] > TORQUE_LIMIT_RATIO]
    where = f"{phases[k]['torque_ratio_max']:.2f} x the limit at {phases[k]['torque_joint']} in phase {k + 1}"
    if not over:
        return f"torques: within the motors' limits (worst {where})"
    applied = ("clipped to the limits in simulation" if report["motor_limits"]
               else "applied as asked: the simulated motors are not limited (--torque-limits limits them)")
    return f"torques: over the motors' limits in phase{'s' if len(over) > 1 else ''} {', '.join(over)} (worst {where}); {applied}"
