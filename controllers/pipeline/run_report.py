"""One closed-loop run of a scenario, as `mcwcm run` reports it: plain data, a table, optional files.

`run_report("wall-top", simulator="mujoco")` plans the scenario, runs the WCM controller along the
plan in the chosen simulator and returns what a user reads: whether it completed, fell or
stopped, and per phase the tracking, the worst contact margin, the slip and the QP failures.
With `out_dir` it also writes the control plot and the replay page (`motion_demo` writes the
same two for the demo).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .closed_loop import prepare, run_closed_loop
from .motion_demo import run_page
from .plot import plot_runs


def run_report(name: str, simulator: str = "pinocchio", motor_limits: bool = False, cone: str = "elliptic",
               out_dir=None, progress=None, log=None, phase_duration: float | None = None) -> dict:
    """Plan and run one scenario; the report `mcwcm run` prints (see the module docstring).

    Args:
        name: A scenario name or file.
        simulator: ``"pinocchio"`` or ``"mujoco"`` (`closed_loop.SIMULATORS`).
        motor_limits: The simulated motors saturate at the URDF's efforts.
        cone: MuJoCo's friction cone.
        out_dir: A folder for ``NAME-SIMULATOR-control.png`` and ``NAME-SIMULATOR-motion.html``
            (None: no files).
        progress: Called with the simulation's fraction done.
        log: Called with progress lines.
        phase_duration: Seconds per phase where the scenario gives none (None: the default).

    Returns:
        ``completed``, ``fell``, ``stopped`` (None or a reason), ``phases`` (``name``,
        ``tracking_max_mm``, ``tracking_rms_mm``, ``contact_margin_min`` in units of the weight,
        ``slip_max_mm`` (None for the welded simulator), ``graze_max`` (MuJoCo), ``qp_failures``),
        and the run's settings, length, wall time and real-time factor.
    """
    say = log or (lambda line: None)
    with_visuals = out_dir is not None
    problem, plan = prepare(name, log=log, with_visuals=with_visuals, duration=phase_duration)
    say(f"closed loop in {simulator}: {problem.name}, {plan.durations.sum():.1f} s")
    run = run_closed_loop(problem, plan, progress=progress, simulator=simulator, motor_limits=motor_limits,
                          cone=cone if simulator == "mujoco" else "elliptic")
    s = run.log.summary()
    phases = [{"name": p["name"], "tracking_max_mm": 1e3 * p["tracking_error_max_m"],
               "tracking_rms_mm": 1e3 * p["tracking_error_rms_m"], "contact_margin_min": p["contact_margin_min"],
               "slip_max_mm": None if p["slip_max_m"] is None else 1e3 * p["slip_max_m"], "graze_max": p["graze_max"],
               "qp_failures": p["qp_failures"], "torque_ratio_max": p["torque_ratio_max"], "torque_joint": p["torque_joint"]}
              for p in s["phases"]]
    stopped = s["stopped"]
    report = {"scenario": problem.name, "simulator": simulator, "controller": "tracking", "motor_limits": motor_limits,
              "cone": cone if simulator == "mujoco" else None,
              "completed": stopped is None, "fell": s["fell"] is not None,
              "stopped": None if stopped is None else f"at {stopped['time']:.3f} s: {stopped['reason']}",
              "phases": phases, "phase_durations_s": plan.durations.tolist(), "planned_s": float(plan.durations.sum()),
              "simulated_s": s["duration_s"],
              "wall_s": run.wall_s, "real_time_factor": s["duration_s"] / run.wall_s if run.wall_s > 0 else None,
              "tick_ms_median": s["tick_ms_median"], "qp_failures": s["qp_failures"], "violations": s["violations"]}
    if out_dir is not None:
        from mcwcm.robots.scenarios import scenario

        chosen = scenario(name)  # a scenario file's own name, not its path, names its files (as the demo's)
        report["files"] = _write_files(run, Path(out_dir), f"{chosen.name}-{simulator}", chosen.camera_offset)
        say(f"files: {', '.join(report['files'].values())}")
    return report


def _write_files(run, out: Path, label: str, camera_offset) -> dict:
    out.mkdir(parents=True, exist_ok=True)
    plot = out / f"{label}-control.png"
    plot_runs([run], plot, title=f"{label}: whole-body control (WCM)")
    page = out / f"{label}-motion.html"
    run_page(run, page, camera_offset)
    return {"control_plot": str(plot), "motion_page": str(page)}


def run_table(report: dict) -> str:
    """The report as a text table, one row per phase."""
    header = f"{'phase':<52} {'track max':>9} {'rms':>6} {'contact':>8} {'slip':>7} {'QP fail':>7}"
    lines = [f"{report['scenario']} in {report['simulator']}" + (" (motors limited)" if report["motor_limits"] else ""),
             header, "-" * len(header)]
    for p in report["phases"]:
        contact = "-" if p["contact_margin_min"] is None else f"{p['contact_margin_min']:+.4f}"
        slip = "-" if p["slip_max_mm"] is None else f"{p['slip_max_mm']:.2f}"
        lines.append(f"{p['name'][:52]:<52} {p['tracking_max_mm']:>7.1f}mm {p['tracking_rms_mm']:>6.1f} {contact:>8} "
                     f"{slip:>7} {p['qp_failures']:>7}")
    state = "completed" if report["completed"] else ("FELL " if report["fell"] else "STOPPED ") + report["stopped"]
    rtf = report["real_time_factor"]
    lines.append(f"{state}; {report['simulated_s']:.2f} of {report['planned_s']:.2f} s simulated in {report['wall_s']:.1f} s "
                 f"(real-time factor {np.nan if rtf is None else rtf:.2f}), tick {report['tick_ms_median']:.3f} ms median")
    lines.append("track: |CoM - reference| (mm); contact: worst cone margin of the simulated contact wrenches (x weight); "
                 "slip: largest tangential drift of a contact surface in contact (mm)")
    return "\n".join(lines)
