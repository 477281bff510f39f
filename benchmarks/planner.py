"""Benchmark the CoM planner: lazy WCM rows, every WCM row, and contact forces, in the same run.

Cases, per robot (`robot_cases.SCENARIOS`): its first scenario (Talos: the wall-top sequence; G1:
the step onto a platform) at 1 s per phase, the same with the robustness objective (every phase's
smallest row as large as it can be, so rows bind), on Talos the same at a faster pace (`--fast`
seconds per phase; `robot_cases.PLANNER_VARIANTS`), and its other scenarios (the chimney cycle)
at 1 s per phase. For each case and formulation, `--runs`
times: a new planner's first solve (building its NLP included), a second solve of the same
planner (built: what a re-plan pays), and a re-plan from a start moved 2 cm, warm-started from the
plan. Reported: medians and p90 of each, IPOPT iterations, lazy rounds, rows imposed, cost, and
the LP check of the plan (every knot and 10 points inside every interval). Ratios are of medians
in the same run. The machine is named in the JSON.

Usage: python benchmarks/planner.py [--knots N] [--runs R] [--fast S] [--linear-solver NAME] [--json PATH]
       [--robot talos|g1 ...]
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import time

import numpy as np
from robot_cases import PLANNER_VARIANTS, SCENARIOS, add_robot_option, chosen_scenarios, short_name

from mcwcm import benchmark
from mcwcm.controllers import CoMPlanner, ForceVariables, PlannerOptions, RowMode, WCMRows, verify_plan
from mcwcm.controllers.pipeline.scenario_plan import planning_problem
from mcwcm.exceptions import SolverError
from mcwcm.robots.scenarios import scenario

COMPARED = (("lazy", WCMRows()), ("all rows", WCMRows(rows=RowMode.ALL)), ("forces", ForceVariables()))
#: The re-plan's start moves this far (metres, along x).
REPLAN_SHIFT = 0.02
#: IPOPT linear solvers probed: which of them work here is reported beside the results.
LINEAR_SOLVERS = ("mumps", "ma27", "ma57", "ma86", "ma97", "pardiso", "spral")


def machine() -> dict:
    """The machine (`mcwcm.benchmark.machine`) and CasADi's version."""
    import casadi

    return {**benchmark.machine(), "casadi": casadi.__version__}


def cases(fast: float, robots: list[str] | None) -> list[tuple[str, str, object, dict]]:
    """(robot, label, planning problem, extra `PlannerOptions` fields) of each case."""
    out = []
    for robot, name in chosen_scenarios(robots):
        problem, short = planning_problem(scenario(name), robot=robot), short_name(name)
        out.append((robot, short, problem, {}))
        variants = PLANNER_VARIANTS.get(robot, ()) if name == SCENARIOS[robot][0] else ()
        if "robust" in variants:
            out.append((robot, f"{short} robust", problem, {"robustness_weight": 1.0}))
        if "fast" in variants:
            quick = dataclasses.replace(problem, phases=tuple(dataclasses.replace(p, duration=fast) for p in problem.phases))
            out.append((robot, f"{short} {fast:g} s/phase", quick, {}))
    return out


def _stats(values: list[float]) -> dict:
    return {"median": float(np.median(values)), "p90": float(np.percentile(values, 90)), "min": float(np.min(values))}


def bench_case(robot: str, label: str, problem, extra: dict, knots: int, runs: int, linear_solver: str = "mumps") -> dict:
    out = {"robot": robot, "case": label, "mass_kg": problem.mass, "knots_per_phase": knots, "phases": len(problem.phases)}
    plans = {}
    for name, contact_model in COMPARED:
        if isinstance(contact_model, ForceVariables) and extra.get("robustness_weight"):
            continue  # the robustness objective is the WCM's rows; forces have none to maximise
        options = PlannerOptions(knots_per_phase=knots, linear_solver=linear_solver, **extra)
        first, built, replan, build = [], [], [], []
        for _ in range(runs):
            planner = CoMPlanner(problem.phases, problem.mass, problem.start, problem.goal,
                                 references=problem.stance_coms, regions=problem.regions, options=options,
                                 contact_model=contact_model)
            t = time.perf_counter()
            try:
                plan = planner.solve(log=lambda line: None)
            except SolverError as exc:  # an infeasible case is a finding: recorded, not a crash
                out[name] = {"failed": f"{exc} (after {time.perf_counter() - t:.2f} s)"}
                break
            first.append(time.perf_counter() - t)
            build.append(planner.build_s)
            t = time.perf_counter()
            planner.solve(log=lambda line: None)
            built.append(time.perf_counter() - t)
            moved = problem.start + np.array([REPLAN_SHIFT, 0.0, 0.0])
            planner.solve(warm_start=plan, start=moved, log=lambda line: None)  # makes the warm solver
            t = time.perf_counter()
            again = planner.solve(warm_start=plan, start=moved, log=lambda line: None)
            replan.append(time.perf_counter() - t)
        if name in out:
            continue
        check = verify_plan(plan, problem.phases, problem.mass)
        plans[name] = plan
        s = plan.stats
        out[name] = {"first_s": _stats(first), "built_s": _stats(built), "replan_s": _stats(replan),
                     "build_s": _stats(build), "iterations": s["iterations"], "replan_iterations": again.stats["iterations"],
                     "rounds": s["rounds"], "rows_used": s["rows_used"], "variables": s["variables"],
                     "constraints": s["constraints"], "cost": plan.cost, "min_margin": float(np.min(plan.margins)),
                     "max_rows_per_knot": max(s["rows_per_knot"]) if "rows_per_knot" in s else None,
                     "lp_check": check.to_json()}
    if COMPARED[0][0] not in plans:
        return out
    first_name, *others = plans  # the first of COMPARED, the lazy rows, is what the others are compared with
    lazy = plans[first_name]
    for name in others:
        out[f"{first_name}_vs_{name.replace(' ', '_')}"] = {
            "cost_rel_diff": abs(lazy.cost - plans[name].cost) / max(abs(plans[name].cost), 1e-12),
            "max_com_diff_m": float(np.abs(lazy.com - plans[name].com).max())}
    for key in ("first_s", "built_s", "replan_s"):
        for name in others:
            out.setdefault("ratios", {})[f"{name}/{first_name} {key}"] = out[name][key]["median"] / out[first_name][key]["median"]
    return out


PROBE = """
import casadi as ca
x = ca.SX.sym("x")
solver = ca.nlpsol("probe", "ipopt", {"x": x, "f": (x - 1) ** 2},
                   {"print_time": False, "ipopt.print_level": 0, "ipopt.sb": "yes", "ipopt.linear_solver": %r})
solver(x0=0)
print(solver.stats()["return_status"])
"""


def linear_solvers() -> dict:
    """Which of IPOPT's linear solvers work here: a one-variable NLP solved with each, each in its
    own process (asking IPOPT for a solver whose library is missing can kill the process)."""
    import subprocess
    import sys

    found = {}
    for name in LINEAR_SOLVERS:
        run = subprocess.run([sys.executable, "-c", PROBE % name], capture_output=True, text=True, timeout=120)
        if run.returncode == 0 and "Solve_Succeeded" in run.stdout:
            found[name] = "ok"
        elif run.returncode < 0:
            found[name] = f"the process died (signal {-run.returncode})"
        else:
            last = (run.stdout + run.stderr).strip().splitlines()
            found[name] = "fails: " + (last[-1][:120] if last else f"exit {run.returncode}")
    return found


def table(results: list[dict]) -> str:
    header = (f"{'robot':<6} {'case':<26} {'formulation':<9} {'first s':>8} {'p90':>7} {'built s':>8} {'re-plan s':>9} {'iters':>5} "
              f"{'rounds':>6} {'rows':>6} {'cost':>12} {'LP check':>13}")
    lines = [header, "-" * len(header)]
    for r in results:
        for name, _ in COMPARED:
            if name not in r:
                continue
            x = r[name]
            if "failed" in x:
                lines.append(f"{r['robot']:<6} {r['case']:<26} {name:<9} no plan: {x['failed'][:110]}")
                continue
            check = f"{x['lp_check']['points'] - x['lp_check']['failures']}/{x['lp_check']['points']}"
            rows = "-" if x["rows_used"] is None else str(x["rows_used"])
            lines.append(f"{r['robot']:<6} {r['case']:<26} {name:<9} {x['first_s']['median']:>8.3f} {x['first_s']['p90']:>7.3f} "
                         f"{x['built_s']['median']:>8.3f} {x['replan_s']['median']:>9.3f} {x['iterations']:>5} "
                         f"{x['rounds']:>6} {rows:>6} {x['cost']:>12.6f} {check:>13}")
        if "ratios" not in r:
            continue
        ratios = ", ".join(f"{k} {v:.1f}x" for k, v in r["ratios"].items() if "first" in k or "built" in k)
        diffs = ", ".join(f"{k[8:]}: cost {v['cost_rel_diff']:.1e}, CoM {1e3 * v['max_com_diff_m']:.4f} mm"
                          for k, v in r.items() if k.startswith("lazy_vs_"))
        lines.append(f"{'':<33} {ratios}; lazy against {diffs}")
    return "\n".join(lines)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--knots", type=int, default=20, help="intervals per phase (default 20)")
    parser.add_argument("--runs", type=int, default=3, help="planners per formulation and case (medians reported)")
    parser.add_argument("--fast", type=float, default=0.15, help="seconds per phase of the fast case (default 0.15)")
    parser.add_argument("--linear-solver", default="mumps", help="IPOPT's linear solver (default mumps; spral loads too)")
    parser.add_argument("--json", metavar="PATH", help="write the results as JSON")
    add_robot_option(parser)
    args = parser.parse_args(argv)
    results = [bench_case(robot, label, problem, extra, args.knots, args.runs, args.linear_solver)
               for robot, label, problem, extra in cases(args.fast, args.robot)]
    print(table(results))
    solvers = linear_solvers()
    print("IPOPT linear solvers: " + "; ".join(f"{k}: {v}" for k, v in solvers.items()))
    if args.json:
        with open(args.json, "w", encoding="utf-8") as fh:
            json.dump({"machine": machine(), "linear_solver": args.linear_solver, "linear_solvers": solvers, "runs": args.runs,
                       "results": results}, fh, indent=1)
        print(f"results: {args.json}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
