"""Benchmark the CoM planner: the WCM formulation against contact forces, same plan, same run.

For each scenario (the wall-top sequence, the chimney cycle) both formulations are built and
solved `--runs` times from the same initial guess; the table gives the median solve time (IPOPT,
including CasADi's derivative set-up), the cost, the largest CoM difference between the two
plans, the problem sizes, and the LP check of each plan.

Usage: python benchmarks/planner.py [--knots N] [--runs R] [--json PATH]
"""

from __future__ import annotations

import argparse
import json
import platform
import time

import numpy as np

from mcwcm.controllers import PlannerOptions, verify_plan
from mcwcm.controllers.pipeline.scenario_plan import planning_problem


def bench(name: str, knots: int, runs: int) -> dict:
    problem = planning_problem(name)
    out = {"scenario": name, "knots_per_phase": knots, "phases": len(problem.phases)}
    plans = {}
    for formulation in ("wcm", "forces"):
        times, setup = [], []
        for _ in range(runs):
            t0 = time.perf_counter()
            planner = problem.planner(PlannerOptions(knots_per_phase=knots), formulation=formulation)
            setup.append(time.perf_counter() - t0)  # the WCM formulation computes each phase's W here
            plan = planner.solve(log=lambda line: None)
            times.append(plan.stats["solve_s"])
        check = verify_plan(plan, problem.phases, problem.mass)
        plans[formulation] = plan
        out[formulation] = {
            "solve_s_median": float(np.median(times)), "solve_s_min": float(np.min(times)), "solve_s_max": float(np.max(times)),
            "setup_s_median": float(np.median(setup)), "iterations": plan.stats["iterations"], "cost": plan.cost,
            "variables": plan.stats["variables"], "constraints": plan.stats["constraints"], "lp_check": check.to_json(),
            "rows_per_phase": [w.k for w in planner.wcms] if formulation == "wcm" else None,
        }
    out["speedup_wcm_over_forces"] = out["forces"]["solve_s_median"] / out["wcm"]["solve_s_median"]
    out["cost_rel_diff"] = abs(out["wcm"]["cost"] - out["forces"]["cost"]) / abs(out["forces"]["cost"])
    out["max_com_diff_m"] = float(np.abs(plans["wcm"].com - plans["forces"].com).max())
    return out


def table(results: list[dict]) -> str:
    header = (f"{'scenario':<9} {'formulation':<11} {'solve s':>8} {'setup s':>8} {'iters':>5} {'cost':>10} "
              f"{'vars':>6} {'constr':>7} {'LP check':>14}")
    lines = [header, "-" * len(header)]
    for r in results:
        for f in ("wcm", "forces"):
            x = r[f]
            check = f"{x['lp_check']['points'] - x['lp_check']['failures']}/{x['lp_check']['points']} ok"
            lines.append(f"{r['scenario']:<9} {f:<11} {x['solve_s_median']:>8.3f} {x['setup_s_median']:>8.3f} {x['iterations']:>5} "
                         f"{x['cost']:>10.6f} {x['variables']:>6} {x['constraints']:>7} {check:>14}")
        lines.append(f"{'':<9} forces/wcm solve time {r['speedup_wcm_over_forces']:.2f}x, cost differs by "
                     f"{100 * r['cost_rel_diff']:.4f} %, CoM by up to {1e3 * r['max_com_diff_m']:.3f} mm")
    return "\n".join(lines)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--knots", type=int, default=20, help="intervals per phase (default 20)")
    parser.add_argument("--runs", type=int, default=3, help="solves per formulation (median reported)")
    parser.add_argument("--json", metavar="PATH", help="write the results as JSON")
    args = parser.parse_args(argv)
    results = [bench(name, args.knots, args.runs) for name in ("wall-top", "chimney")]
    print(table(results))
    if args.json:
        with open(args.json, "w", encoding="utf-8") as fh:
            json.dump({"machine": {"python": platform.python_version(), "processor": platform.processor()},
                       "results": results}, fh, indent=1)
        print(f"results: {args.json}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
