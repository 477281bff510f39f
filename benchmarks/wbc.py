"""Benchmark the whole-body controllers: the WCM QP, the force-variable QP, and TSID itself.

Each scenario is planned once; then each controller runs the same plan in closed loop (1 kHz,
Pinocchio constraint dynamics), `--runs` times, the controllers in turn within each round (a
machine's slow minutes then fall on all of them, not on one). Per controller: the tick's median and 90th
percentile, its parts, the CoM tracking error, the worst contact-cone margin, and the largest
distance between its CoM path and the WCM controller's. Then the force-variable controller with
torque limits: how far it gets, and its largest torque ratio.

Our ticks are Pinocchio terms and references + QP + force distribution + torques; a WCM
controller made with ``torques=False`` skips the last two, and its tick is the first two parts. TSID's
(`peers.TSIDController`, in its own environment: `python controllers/peers/tsid_environment.py` makes it) are
what its server measures: references and `computeProblemData`, the HQP solve, reading q̈, τ and
the forces out; the pipe between the processes is not counted. Without TSID's environment its
rows say so and the rest runs.

Usage: python benchmarks/wbc.py [--runs R] [--json PATH] [--no-limits] [--robot talos|g1 ...]

Each robot runs its scenarios (`robot_cases.SCENARIOS`: Talos the paper's two, G1 its two files).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import platform

import numpy as np
from robot_cases import add_robot_option, chosen_scenarios, short_name

from mcwcm.benchmark import machine
from mcwcm.controllers.peers import tsid_python
from mcwcm.controllers.pipeline import Experiment, ReferenceMode, Tracking, TSIDPeer
from mcwcm.controllers.pipeline.closed_loop import torque_answer
from mcwcm.controllers.pipeline.scenario_plan import PHASE_DURATION
from mcwcm.controllers.planning.contact_model import FORCE_VARIABLES, ForceVariables
from mcwcm.controllers.simulation.log import QP_PARTS
from mcwcm.controllers.simulation.welded import TICK_PARTS
from mcwcm.robots.scenarios import scenario

#: The controllers compared, by the label their results are filed under.
CONTROLLERS = {"wcm": Tracking(), "forces": Tracking(FORCE_VARIABLES), "tsid": TSIDPeer()}


def _summary(runs) -> dict:
    """Medians over repeated runs of one controller (the motion is the same every run).

    TSID's tick is the sum of the parts its server measured (`round_trip_ms_median` adds the pipe,
    the pickling and this process's terms for the log); ours is the whole `tick` call. Every part
    of ours is listed (`parts_ms_median`): terms and references, the QP's cost and null space and
    the rest of it (``solver``: the certification or proxsuite), forces, torques, and the tick's
    own bookkeeping (what the parts leave of it). `statuses` counts the QP's answers by kind.
    """
    parts = np.concatenate([r.log.tick_parts for r in runs])
    qp_parts = np.concatenate([r.log.qp_parts for r in runs])
    round_trip = np.concatenate([r.log.tick_s for r in runs])
    ticks = parts.sum(axis=1) if isinstance(runs[0].choice, TSIDPeer) else round_trip
    s = runs[0].log.summary()
    cheap = parts[:, 0] + parts[:, 1]  # terms and references + QP: the tick of a caller who wants no torques
    named = {p: parts[:, i] for i, p in enumerate(TICK_PARTS)}
    if not np.isnan(qp_parts).all():
        named.update({p: qp_parts[:, i] for i, p in enumerate(QP_PARTS)})
        named["solver"] = parts[:, 1] - qp_parts.sum(axis=1)
    named["bookkeeping"] = ticks - parts.sum(axis=1)
    statuses, counts = np.unique(np.concatenate([r.log.qp_status for r in runs]), return_counts=True)
    return {"tick_ms_median": float(np.median(ticks) * 1e3), "tick_ms_p90": float(np.percentile(ticks, 90) * 1e3),
            "tick_ms_p99": float(np.percentile(ticks, 99) * 1e3), "tick_ms_max": float(ticks.max() * 1e3),
            "round_trip_ms_median": float(np.median(round_trip) * 1e3),
            "tick_without_torques_ms_median": float(np.median(cheap) * 1e3),
            "tick_without_torques_ms_p90": float(np.percentile(cheap, 90) * 1e3),
            "parts_ms_median": {p: float(np.median(v) * 1e3) for p, v in named.items()},
            "parts_share_of_mean": {p: float(np.mean(v) / np.mean(ticks)) for p, v in named.items()},
            "statuses": {str(k): int(c) for k, c in zip(statuses, counts, strict=True)},
            "tracking_error_max_mm": 1e3 * s["tracking_error_max_m"], "tracking_error_rms_mm": 1e3 * s["tracking_error_rms_m"],
            "contact_margin_min": s["contact_margin_min"], "violations": s["violations"], "qp_failures": s["qp_failures"],
            "stopped": s["stopped"], "steps": s["steps"], "sim_wall_s_median": float(np.median([r.wall_s for r in runs])),
            "full_solves": getattr(getattr(runs[0].controller, "qp", None), "full_solves", None)}


def bench(robot: str, name: str, runs: int, limits: bool, with_tsid: bool) -> dict:
    # the demo's motion: the plan tracked directly, 1 s phases, welded
    base = Experiment(scenario(name), robot=robot, reference=ReferenceMode.DIRECT, phase_duration=PHASE_DURATION)
    prepared = base.prepare()
    plan = prepared.plan
    out = {"robot": robot, "scenario": short_name(name), "source": name, "phases": len(prepared.problem.phases),
           "mass_kg": prepared.problem.robot.mass, "duration_s": float(plan.durations.sum())}
    chosen = {label: dataclasses.replace(base, controller=controller) for label, controller in CONTROLLERS.items()
              if with_tsid or not isinstance(controller, TSIDPeer)}
    done: dict = {label: [] for label in chosen}
    for _ in range(runs):  # interleaved, so that a slow spell of the machine falls on every controller alike
        for label, experiment in chosen.items():
            done[label].append(experiment.run(prepared).run)
    motions = {label: runs_[0] for label, runs_ in done.items()}
    out.update({label: _summary(runs_) for label, runs_ in done.items()})
    if with_tsid:
        out["tsid"]["version"] = motions["tsid"].controller.version
    w, f = out["wcm"], out["forces"]
    out["tick_ratio_forces_over_wcm"] = f["tick_ms_median"] / w["tick_ms_median"]
    out["tick_p90_ratio_forces_over_wcm"] = f["tick_ms_p90"] / w["tick_ms_p90"]
    out["tracking_ratio_wcm_over_forces"] = w["tracking_error_rms_mm"] / f["tracking_error_rms_mm"]
    out["com_path_difference_mm"] = float(1e3 * np.abs(motions["wcm"].log.com - motions["forces"].log.com).max())
    if with_tsid:
        t = out["tsid"]
        out["tick_ratio_tsid_over_wcm"] = t["tick_ms_median"] / w["tick_ms_median"]
        out["tick_p90_ratio_tsid_over_wcm"] = t["tick_ms_p90"] / w["tick_ms_p90"]
        out["com_path_difference_tsid_mm"] = float(1e3 * np.abs(motions["wcm"].log.com - motions["tsid"].log.com).max())
    out["torques_wcm"] = torque_answer(motions["wcm"])
    if limits:
        limited = dataclasses.replace(base, controller=Tracking(ForceVariables(torque_limits=True))).run(prepared).run
        s = limited.log.summary()
        out["forces_torque_limits"] = {
            "stopped": s["stopped"], "steps": s["steps"], "qp_failures": s["qp_failures"],
            "phases": [{"name": p["name"], "steps": p["steps"], "torque_ratio_max": p["torque_ratio_max"],
                        "joint": p["torque_joint"], "qp_failures": p["qp_failures"],
                        "tracking_error_max_mm": 1e3 * p["tracking_error_max_m"]} for p in s["phases"]],
            "tick_ms_median": s["tick_ms_median"]}
    return out


def table(results: list[dict]) -> str:
    lines = [f"{'robot':<6} {'scenario':<16} {'controller':<8} {'tick ms':>8} {'p90':>6} {'p99':>6} {'max':>6} {'terms':>6} {'QP':>6} "
             f"{'forces':>6} {'torques':>7} {'track max mm':>12} {'rms mm':>7} {'contact':>8} {'fails':>5}"]
    for r in results:
        for c in (c for c in CONTROLLERS if c in r):
            s, p = r[c], r[c]["parts_ms_median"]
            lines.append(f"{r['robot']:<6} {r['scenario']:<16} {c:<8} {s['tick_ms_median']:>8.3f} {s['tick_ms_p90']:>6.3f} "
                         f"{s['tick_ms_p99']:>6.3f} {s['tick_ms_max']:>6.3f} {p['terms']:>6.3f} "
                         f"{p['qp']:>6.3f} {p['forces']:>6.3f} {p['torques']:>7.3f} {s['tracking_error_max_mm']:>12.2f} "
                         f"{s['tracking_error_rms_mm']:>7.2f} {s['contact_margin_min']:>+8.4f} {s['qp_failures']:>5}")
        w = r["wcm"]
        wp = w["parts_ms_median"]
        lines.append(f"{'':<23} wcm QP parts (medians): cost {wp['cost']:.3f}, null space {wp['null_space']:.3f}, solver "
                     f"{wp['solver']:.3f}; bookkeeping {wp['bookkeeping']:.3f} ms; answers: "
                     + ", ".join(f"{k} {v}" for k, v in w["statuses"].items()))
        lines.append(f"{'':<23} wcm without torques (terms + QP of the same ticks): {w['tick_without_torques_ms_median']:.3f} ms, "
                     f"p90 {w['tick_without_torques_ms_p90']:.3f}")
        lines.append(f"{'':<23} forces/wcm tick time {r['tick_ratio_forces_over_wcm']:.3f}; wcm/forces RMS tracking "
                     f"{r['tracking_ratio_wcm_over_forces']:.4f}; CoM paths differ by {r['com_path_difference_mm']:.4f} mm")
        if "tick_ratio_tsid_over_wcm" in r:
            lines.append(f"{'':<23} tsid/wcm tick time {r['tick_ratio_tsid_over_wcm']:.3f} (p90 {r['tick_p90_ratio_tsid_over_wcm']:.3f}); "
                         f"CoM paths differ by {r['com_path_difference_tsid_mm']:.4f} mm")
        else:
            lines.append(f"{'':<23} tsid: not run (no TSID environment; python controllers/peers/tsid_environment.py makes it)")
        if "forces_torque_limits" in r:
            t = r["forces_torque_limits"]
            how = "ran through" if t["stopped"] is None else f"stopped at {t['stopped']['time']:.3f} s"
            lines.append(f"{'':<23} with torque limits: {how}, {t['qp_failures']} failed QP ticks")
    return "\n".join(lines)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=3, help="closed-loop runs per controller (default 3)")
    ap.add_argument("--json", metavar="PATH", help="write the results as JSON")
    ap.add_argument("--no-limits", action="store_true", help="skip the torque-limited runs")
    add_robot_option(ap)
    args = ap.parse_args()
    with_tsid = tsid_python() is not None
    results = [bench(robot, name, args.runs, not args.no_limits, with_tsid) for robot, name in chosen_scenarios(args.robot)]
    host = machine()
    print(f"machine: {host['cpu']}, {host['cores']} cores")
    print(table(results))
    if args.json:
        with open(args.json, "w", encoding="utf-8") as fh:
            json.dump({"machine": platform.platform(), "processor": platform.processor(), "host": host, "runs": args.runs,
                       "results": results}, fh, indent=1)


if __name__ == "__main__":
    main()
