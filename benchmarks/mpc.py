"""Benchmark the receding-horizon CoM planner (MPC): the WCM's lazy rows against contact forces.

For each scenario the offline plan is made once, with `mcwcm run`'s 3 s phases; then, every 40 ms along the motion, the MPC
re-plans the next second from a measured CoM and velocity: the plan's own (undisturbed) and the
plan's with a seeded error (CoM up to ±5 mm per axis, velocity up to ±0.05 m/s, what a push or a
model error leaves), as in the closed loop. Each re-plan is timed (`time.perf_counter`, one
re-plan per call, each after a warm-up pass over the same motion) for the WCM formulation and
the force-variable baseline, each with proxsuite (dense, warm-started) and quadprog (exact
active set), in the same process. The MPC runs with the contacts a controller uses (μ × 0.9,
`controller.FRICTION_SAFETY`). Printed: medians, p90 and p95 in ms, forces / WCM ratios; the
JSON names the machine.

Usage: python benchmarks/mpc.py [--runs R] [--json PATH]
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

from mcwcm.benchmark import machine
from mcwcm.controllers.control.controller import FRICTION_SAFETY, with_friction_safety
from mcwcm.controllers.pipeline import Experiment, ReferenceMode
from mcwcm.controllers.planning.contact_model import ForceVariables, WCMRows
from mcwcm.controllers.planning.receding_horizon import HorizonSettings, HorizonSolver, mpc_for
from mcwcm.robots.scenarios import scenario

SCENARIOS = ("wall-top", "chimney")
#: Re-plans every this many seconds along the motion (the closed loop's period).
EVERY = 0.04
#: The seeded error of a disturbed measurement: CoM (m) and velocity (m/s), uniform per axis.
COM_ERROR, VELOCITY_ERROR = 5e-3, 0.05


def _times(mpc, plan, disturbed: bool, rng) -> tuple[list[float], dict]:
    out, rounds, unsolved, rows = [], [], 0, []
    for t in np.arange(0.0, float(plan.times[-1]), EVERY):
        c, v, _, _ = plan.sample(t)
        if disturbed:
            c = c + rng.uniform(-COM_ERROR, COM_ERROR, 3)
            v = v + rng.uniform(-VELOCITY_ERROR, VELOCITY_ERROR, 3)
        t0 = time.perf_counter()
        hp = mpc.solve(t, c, v)
        out.append(time.perf_counter() - t0)
        rounds.append(hp.rounds)
        rows.append(hp.rows)
        unsolved += not hp.solved
    return out, {"rounds_max": int(max(rounds)), "rounds_median": float(np.median(rounds)), "rows_max": int(max(rows)),
                 "unsolved": unsolved}


def _stat(seconds: list[float]) -> dict:
    ms = 1e3 * np.asarray(seconds)
    return {"median_ms": float(np.median(ms)), "p90_ms": float(np.percentile(ms, 90)), "p95_ms": float(np.percentile(ms, 95)),
            "max_ms": float(ms.max()), "replans": int(ms.size)}


def bench(name: str, runs: int) -> dict:
    # as `mcwcm run` plans it (3 s phases): 1 s windows of 7-8 knots
    prepared = Experiment(scenario(name), reference=ReferenceMode.DIRECT).prepare()
    problem, plan = prepared.problem, prepared.plan
    sets = with_friction_safety([r.contact_set for r in problem.results], FRICTION_SAFETY)
    wcms = [cs.wcm(r.stance.com) for cs, r in zip(sets, problem.results, strict=True)]
    out = {"scenario": name, "duration_s": float(plan.durations.sum()), "wcm_rows_per_phase": [w.k for w in wcms],
           "generators_per_phase": [cs.n_generators for cs in sets], "cases": {}}
    for disturbed in (False, True):
        for solver in (HorizonSolver.PROXSUITE, HorizonSolver.QUADPROG):
            for contact_model in (WCMRows(), ForceVariables()):
                settings = HorizonSettings(solver=solver)
                mpc = mpc_for(plan, problem.robot.mass, wcms, sets, contact_model, settings)
                _times(mpc, plan, disturbed, np.random.default_rng(7))  # warm-up: builds, caches, warm starts
                seconds, info = [], {}
                for _ in range(runs):
                    s, info = _times(mpc, plan, disturbed, np.random.default_rng(7))
                    seconds += s
                key = f"{'disturbed' if disturbed else 'undisturbed'}/{solver.value}/{contact_model.name}"
                out["cases"][key] = {**_stat(seconds), **info}
                print(f"  {name:<9} {key:<32} median {out['cases'][key]['median_ms']:7.3f} ms  p90 {out['cases'][key]['p90_ms']:7.3f}"
                      f"  p95 {out['cases'][key]['p95_ms']:7.3f}  rounds <= {info['rounds_max']}  unsolved {info['unsolved']}")
            w, f = out["cases"][f"{'disturbed' if disturbed else 'undisturbed'}/{solver.value}/wcm"], out["cases"][
                f"{'disturbed' if disturbed else 'undisturbed'}/{solver.value}/forces"]
            ratio = f["median_ms"] / w["median_ms"]
            out["cases"][f"{'disturbed' if disturbed else 'undisturbed'}/{solver.value}/forces_over_wcm"] = ratio
            print(f"  {name:<9} {'disturbed' if disturbed else 'undisturbed'}/{solver.value}: forces / WCM median {ratio:.2f}x, "
                  f"p95 {f['p95_ms'] / w['p95_ms']:.2f}x")
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=3, help="passes over each motion (default 3)")
    parser.add_argument("--json", default="benchmarks/results/mpc.json")
    args = parser.parse_args()
    result = {"machine": machine(), "runs": args.runs, "every_s": EVERY, "results": [bench(n, args.runs) for n in SCENARIOS]}
    with open(args.json, "w") as f:
        json.dump(result, f, indent=1)
    print(f"machine: {result['machine']['cpu']}, {result['machine']['cores']} cores; written {args.json}")


if __name__ == "__main__":
    main()
