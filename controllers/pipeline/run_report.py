"""One closed-loop run of a scenario, as `mcwcm run` reports it: plain data, a table, optional files.

`run_report("wall-top", simulator="mujoco")` plans the scenario, rehearses the motion out of the
scene (`closed_loop.rehearsed_reference`), runs the WCM controller along it in the chosen
simulator and returns what a user reads: whether it completed, fell or stopped, and per phase the
tracking, how far the CoM went from the plan, the worst contact margin, the slip and the QP
failures.

Phases last `RUN_PHASE_DURATION` unless told otherwise: at 1 s and 2 s the arms cannot carry the
hands to their targets within their velocity limits, the rehearsed limbs land centimetres short,
and MuJoCo's runs stop at the first contact switch (measured on both scenarios; README).
With `out_dir` it also writes the control plot and the replay page (`motion_demo` writes the
same two for the demo).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..planning.contact_model import WCM_ROWS, ContactModel
from ..simulation.disturbances import disturbances_json
from .closed_loop import prepare, run_closed_loop
from .motion_demo import run_page
from .plot import plot_runs

#: Seconds per phase of `mcwcm run` where the scenario gives none (see the module docstring).
RUN_PHASE_DURATION = 3.0


def run_report(name: str, simulator: str = "pinocchio", motor_limits: bool = False, cone: str = "elliptic",
               out_dir=None, progress=None, log=None, phase_duration: float = RUN_PHASE_DURATION,
               reference: str = "rehearsed", disturbances=None, controller: str = "tracking",
               mpc_model: ContactModel = WCM_ROWS) -> dict:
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
        phase_duration: Seconds per phase where the scenario gives none.
        reference: ``"rehearsed"`` or ``"direct"`` (`closed_loop.REFERENCES`).
        disturbances: `simulation.disturbances.Disturbances` for the simulated world (None: none).
        controller: ``"tracking"`` or ``"mpc"`` (`closed_loop.CONTROLLERS`).
        mpc_model: The MPC's contacts, `WCMRows` or `ForceVariables` (the report names it ``mpc_formulation``).

    Returns:
        ``completed``, ``fell``, ``stopped`` (None or a reason), ``phases`` (``name``,
        ``tracking_max_mm``, ``tracking_rms_mm`` against the tracked CoM, ``plan_deviation_max_mm``
        against the plan's, ``contact_margin_min`` in units of the weight, ``slip_max_mm`` (None
        for the welded simulator), ``graze_max`` (MuJoCo, units of the weight), ``qp_failures``),
        ``rehearsal`` (None, or its CoM deviation from the plan per phase, its swings' arrival
        errors and the ticks it softened the scene's rows), and the run's settings, length, wall
        time and real-time factor.
    """
    say = log or (lambda line: None)
    with_visuals = out_dir is not None
    problem, plan = prepare(name, log=log, with_visuals=with_visuals, duration=phase_duration)
    say(f"closed loop in {simulator}: {problem.name}, {plan.durations.sum():.1f} s")
    run = run_closed_loop(problem, plan, progress=progress, simulator=simulator, motor_limits=motor_limits,
                          cone=cone if simulator == "mujoco" else "elliptic", reference=reference, log=log,
                          disturbances=disturbances, controller=controller, mpc_model=mpc_model)
    s = run.log.summary()
    deviation = _plan_deviation(run.log, plan)
    phases = [{"name": p["name"], "tracking_max_mm": 1e3 * p["tracking_error_max_m"],
               "tracking_rms_mm": 1e3 * p["tracking_error_rms_m"], "plan_deviation_max_mm": deviation[k],
               "contact_margin_min": p["contact_margin_min"],
               "slip_max_mm": None if p["slip_max_m"] is None else 1e3 * p["slip_max_m"], "graze_max": p["graze_max"],
               "qp_failures": p["qp_failures"], "torque_ratio_max": p["torque_ratio_max"], "torque_joint": p["torque_joint"]}
              for k, p in enumerate(s["phases"])]
    stopped = s["stopped"]
    report = {"scenario": problem.name, "simulator": simulator, "controller": controller, "reference": reference,
              "motor_limits": motor_limits,
              "cone": cone if simulator == "mujoco" else None,
              "completed": stopped is None, "fell": s["fell"] is not None,
              "stopped": None if stopped is None else f"at {stopped['time']:.3f} s: {stopped['reason']}",
              "phases": phases, "phase_durations_s": plan.durations.tolist(), "planned_s": float(plan.durations.sum()),
              "simulated_s": s["duration_s"],
              "wall_s": run.wall_s, "real_time_factor": s["duration_s"] / run.wall_s if run.wall_s > 0 else None,
              "tick_ms_median": s["tick_ms_median"], "qp_failures": s["qp_failures"], "violations": s["violations"],
              "rehearsal": _rehearsal_summary(run.rehearsal), "softened_ticks": s["softened_ticks"],
              "disturbances": None if disturbances is None else disturbances_json(disturbances)}
    mpc = run.controller.mpc
    if mpc is not None:
        report["mpc_formulation"] = mpc_model.name
        report["mpc_solve_ms"] = {"median": 1e3 * float(np.median(mpc.solve_s)), "p95": 1e3 * float(np.percentile(mpc.solve_s, 95)),
                                  "replans": len(mpc.solve_s), "failed": len(mpc.failures)}
    if out_dir is not None:
        from mcwcm.robots.scenarios import scenario

        chosen = scenario(name)  # a scenario file's own name, not its path, names its files (as the demo's)
        report["files"] = _write_files(run, Path(out_dir), f"{chosen.name}-{simulator}", chosen.camera_offset)
        say(f"files: {', '.join(report['files'].values())}")
    return report


def _plan_deviation(log, plan) -> list[float]:
    """Per phase run, the largest |c - c_plan| of the simulated CoM, mm."""
    out = []
    for k in range(len(log.phase_names)):
        sel = np.flatnonzero(log.phase == k)
        if sel.size:
            out.append(1e3 * max(float(np.linalg.norm(log.com[i] - plan.sample(float(log.times[i]))[0])) for i in sel))
    return out


def _rehearsal_summary(rehearsal) -> dict | None:
    if rehearsal is None:
        return None
    return {"com_deviation_mm": [1e3 * d for d in rehearsal.com_deviation_m],
            "arrivals": [{"phase": a["phase"], "surface": a["surface"], "position_error_mm": 1e3 * a["position_error_m"],
                          "rotation_error_rad": a["rotation_error_rad"]} for a in rehearsal.arrivals],
            "softened_ticks": rehearsal.softened, "contacts_softened_ticks": rehearsal.contacts_softened}


def _write_files(run, out: Path, label: str, camera_offset) -> dict:
    out.mkdir(parents=True, exist_ok=True)
    plot = out / f"{label}-control.png"
    plot_runs([run], plot, title=f"{label}: whole-body control (WCM)")
    page = out / f"{label}-motion.html"
    run_page(run, page, camera_offset)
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
    state = "completed" if report["completed"] else ("FELL " if report["fell"] else "STOPPED ") + report["stopped"]
    rtf = report["real_time_factor"]
    lines.append(f"{state}; {report['simulated_s']:.2f} of {report['planned_s']:.2f} s simulated in {report['wall_s']:.1f} s "
                 f"(real-time factor {np.nan if rtf is None else rtf:.2f}), tick {report['tick_ms_median']:.3f} ms median")
    lines.append(f"track: |CoM - reference| ({report['reference']} reference, mm); plan: largest |CoM - plan| (mm); "
                 "contact: worst cone margin of the simulated contact wrenches (x weight); "
                 "slip: largest tangential drift of a contact surface in contact (mm)")
    return "\n".join(lines)
