"""How much disturbance a scenario's closed loop survives: a sweep of simulations on Dask.

`sweep("wall-top", ...)` measures, for each controller (the fixed-plan tracker and the MPC) in
one simulator:

- **pushes**, per phase and direction: the largest force on the pelvis, `SweepSettings.push_duration`
  long and starting `push_after` seconds into the phase, that the run survives, by bisection on
  the magnitude between 0 and `push_max` (to `push_max / 2^bisections`). Each push run starts from
  the undisturbed run's state at the phase's start (`closed_loop.run_closed_loop(start=...)`) and
  ends `settle` seconds after the push;
- **mass error**: the smallest and largest scale of the simulated robot's masses and inertias
  (`ModelError.mass_scale`) the whole motion survives, by bisection within `mass_range`;
- **noise**: the largest of `noise_levels` (σ_q, with σ_v = 10 σ_q) the whole motion survives.

A run survives (`survived`) when it neither stops nor falls, its CoM stays within
`mujoco_sim.FALL_DISTANCE` of the motion's reference (for the MPC too, not of its re-plan:
`SimulationLog.com_reference`), and, welded (where nothing can slip or fall), no
surface's wrench leaves its cone by more than `WELDED_MARGIN` of the weight.

Every simulation is one Dask task (`run_case`), on a local cluster by default or on the cluster
at `scheduler`. Each worker prepares a scenario once (plan, stances, rehearsal) and keeps it.
Results are appended to ``DIR/robustness.jsonl`` as they finish, one JSON object per
simulation; a sweep started again with the same settings reads that file first and runs only
what is missing, so an interrupted sweep resumes. The summary goes to ``DIR/robustness.json``
and a bar chart to ``DIR/robustness.png``.
"""

from __future__ import annotations

import json
import sys
import time
from dataclasses import asdict, dataclass, field
from functools import lru_cache
from pathlib import Path

import numpy as np

from mcwcm.benchmark import machine
from mcwcm.exceptions import InvalidArgument, MissingDependency

#: Welded contacts hold any wrench; a surface whose wrench leaves its cone by more than this share
#: of the weight would have slipped or lifted off (the undisturbed wall top in MuJoCo reaches
#: -0.11 and completes; a quarter of the weight is far past what friction's softness explains).
WELDED_MARGIN = 0.25
#: The directions pushes are swept along (world frame, horizontal: the scenarios' supports carry
#: vertical loads by design).
DIRECTIONS = {"+x": (1.0, 0.0, 0.0), "-x": (-1.0, 0.0, 0.0), "+y": (0.0, 1.0, 0.0), "-y": (0.0, -1.0, 0.0)}
CONTROLLERS = ("tracking", "mpc")


@dataclass(frozen=True)
class SweepSettings:
    """What a sweep tries (see the module docstring); `quick()` is a smaller one.

    Attributes:
        push_duration: Seconds each push lasts.
        push_after: Seconds into the phase it starts.
        settle: Seconds the run goes on after the push ends.
        push_max: The largest force tried, N.
        bisections: Halvings of the push interval after `push_max` fails.
        directions: Names of `DIRECTIONS` swept.
        mass_range: (lowest, highest) mass scale tried.
        mass_bisections: Halvings of each side's interval.
        noise_levels: σ_q values tried (rad), each with σ_v = 10 σ_q (rad/s); () skips noise.
        phase_duration: Seconds per phase of the scenario.
        phases: The phases pushed (indices from 0; None: every phase).
    """

    push_duration: float = 0.1
    push_after: float = 0.5
    settle: float = 1.5
    push_max: float = 2000.0
    bisections: int = 5
    directions: tuple = ("+x", "-x", "+y", "-y")
    mass_range: tuple = (0.5, 1.5)
    mass_bisections: int = 4
    noise_levels: tuple = (1e-4, 3e-4, 1e-3, 3e-3, 1e-2)
    phase_duration: float = 3.0
    phases: tuple | None = None

    @classmethod
    def quick(cls) -> SweepSettings:
        """Two directions, three halvings, two mass halvings per side, two noise levels."""
        return cls(bisections=3, directions=("+x", "+y"), mass_bisections=2, noise_levels=(1e-3, 1e-2))


def survived(log) -> tuple[bool, str]:
    """(whether the run survived, why not) — see the module docstring."""
    from ..simulation.mujoco_sim import FALL_DISTANCE

    if log.fell is not None:
        return False, f"fell at {log.fell[0]:.3f} s: {log.fell[1]}"
    if log.stopped is not None:
        return False, f"stopped at {log.stopped[0]:.3f} s: {log.stopped[1]}"
    worst = float(log.tracking_error.max()) if len(log.times) else 0.0
    if worst > FALL_DISTANCE:
        return False, f"the CoM went {worst * 1e3:.0f} mm from its reference"
    if log.simulator == "pinocchio" and len(log.times):
        margin = float(np.min(log.contact_margin))
        if margin < -WELDED_MARGIN:
            return False, f"a welded surface needed {-margin:.2f} of the weight beyond its cone"
    return True, ""


# ---- one simulation, on a worker ----------------------------------------------------------------

@lru_cache(maxsize=4)
def _prepared(scenario: str, phase_duration: float):
    """The scenario's problem, plan and rehearsal (once per worker process)."""
    from .closed_loop import prepare, rehearsed_reference

    problem, plan = prepare(scenario, duration=phase_duration, log=lambda line: None)
    return problem, plan, rehearsed_reference(problem, plan)


def run_case(case: dict) -> dict:
    """One simulation of the sweep: `case` as `cases` makes it; returns it with its outcome.

    Runs on a Dask worker (or anywhere): everything it needs is in `case` (the start state as
    lists of numbers).
    """
    from ..simulation.disturbances import Disturbances, ModelError, Push, Sensing
    from .closed_loop import run_closed_loop

    problem, plan, rehearsed = _prepared(case["scenario"], case["phase_duration"])
    pushes, model, sensing = (), ModelError(), Sensing()
    if case["kind"] == "push":
        force = case["value"] * np.asarray(DIRECTIONS[case["direction"]])
        pushes = (Push(case["push_time"], tuple(force), case["push_duration"]),)
    elif case["kind"] == "mass":
        model = ModelError(mass_scale=case["value"])
    elif case["kind"] == "noise":
        sensing = Sensing(sigma_q=case["value"], sigma_v=10.0 * case["value"], seed=1)
    start = None if case.get("start") is None else (case["start"][0], np.array(case["start"][1]), np.array(case["start"][2]))
    t0 = time.perf_counter()
    run = run_closed_loop(problem, plan, simulator=case["simulator"], reference="rehearsed", controller=case["controller"],
                          disturbances=Disturbances(pushes, model, sensing), start=start, duration=case.get("until"),
                          rehearsed=rehearsed)
    ok, why = survived(run.log)
    s = run.log.summary()
    out = {k: v for k, v in case.items() if k != "start"}
    out.update({"survived": ok, "why": why, "tracking_max_mm": 1e3 * s["tracking_error_max_m"],
                "contact_margin_min": s["contact_margin_min"], "qp_failures": s["qp_failures"],
                "softened_ticks": s["softened_ticks"], "simulated_s": s["duration_s"], "wall_s": time.perf_counter() - t0})
    mpc = run.controller.mpc
    if mpc is not None and mpc.solve_s:
        out["mpc_solve_ms"] = {"median": 1e3 * float(np.median(mpc.solve_s)), "p95": 1e3 * float(np.percentile(mpc.solve_s, 95))}
    if case.get("want_starts"):
        log = run.log
        starts = []
        for k in range(len(plan.durations)):
            i = int(np.searchsorted(log.times, float(np.concatenate([[0.0], plan.phase_ends])[k]) - 1e-9))
            starts.append(None if i >= len(log.times) else [float(log.times[i]), log.q[i].tolist(), log.v[i].tolist()])
        out["starts"] = starts
    return out


# ---- the sweep, on the driver --------------------------------------------------------------------

@dataclass
class _Bisection:
    """One searched quantity: the largest value that survives in [low, high] (low survives)."""

    low: float
    high: float
    steps: int
    tried_high: bool = False
    failed: float | None = None
    done: bool = False
    results: list = field(default_factory=list)

    def next_value(self) -> float | None:
        if self.done:
            return None
        return self.high if not self.tried_high else 0.5 * (self.low + self.high)

    def record(self, value: float, ok: bool) -> None:
        if not self.tried_high:
            self.tried_high = True
            if ok:
                self.low, self.done = value, True
            else:
                self.failed = value
            return
        if ok:
            self.low = value
        else:
            self.high = self.failed = value
        self.steps -= 1
        self.done = self.steps <= 0


def _key(case: dict) -> str:
    return json.dumps({k: case[k] for k in sorted(case) if k not in ("start", "want_starts")}, sort_keys=True)


class _Runner:
    """Submits cases to Dask, reads and appends the JSON lines, counts progress."""

    def __init__(self, client, lines: Path, progress) -> None:
        self.client, self.lines, self.progress = client, lines, progress
        self.done: dict = {}
        if lines.exists():
            for line in lines.read_text().splitlines():
                try:
                    row = json.loads(line)
                except json.JSONDecodeError:  # a line cut short by an interrupted sweep
                    continue
                self.done[row["key"]] = row
        self.ran = 0

    def run(self, cases: list[dict]) -> list[dict]:
        """Every case's result, in order: from the file where it is there, else simulated."""
        from distributed import as_completed

        results: dict = {}
        todo = []
        for i, case in enumerate(cases):
            key = _key(case)
            if key in self.done:
                results[i] = self.done[key]
            else:
                todo.append((i, key, case))
        futures = {self.client.submit(run_case, case, pure=False): (i, key) for i, key, case in todo}
        for future in as_completed(futures):
            i, key = futures[future]
            row = {**future.result(), "key": key}
            results[i] = row
            self.ran += 1
            with self.lines.open("a") as f:
                f.write(json.dumps(row) + "\n")
            self.done[key] = row
            self.progress(self.ran, row)
        return [results[i] for i in range(len(cases))]


def sweep(scenario: str, simulator: str = "pinocchio", controllers=CONTROLLERS, settings: SweepSettings | None = None,
          out_dir="robustness", scheduler: str | None = None, workers: int = 2, log=None) -> dict:
    """Run the sweep (module docstring) and write its files; returns the summary.

    Args:
        scenario: A scenario name or file.
        simulator: ``"pinocchio"`` or ``"mujoco"``.
        controllers: Any of ``"tracking"``, ``"mpc"``.
        settings: `SweepSettings` (None: the defaults).
        out_dir: Where ``robustness.jsonl``, ``robustness.json`` and ``robustness.png`` go.
        scheduler: A Dask scheduler's address (None: a local cluster of `workers` processes).
        workers: The local cluster's worker processes, one thread each.
        log: Called with progress lines (None: stderr).
    """
    try:
        from distributed import Client, LocalCluster
    except ImportError:
        raise MissingDependency("the robustness sweep runs on Dask: pip install 'dask[distributed]'") from None
    from mcwcm.robots.scenarios import scenario as find_scenario

    for c in controllers:
        if c not in CONTROLLERS:
            raise InvalidArgument(f"controller must be one of {list(CONTROLLERS)}, got {c!r}")
    if simulator not in ("pinocchio", "mujoco"):
        raise InvalidArgument(f"simulator must be 'pinocchio' or 'mujoco', got {simulator!r}")
    settings = settings or SweepSettings()
    for d in settings.directions:
        if d not in DIRECTIONS:
            raise InvalidArgument(f"direction must be one of {list(DIRECTIONS)}, got {d!r}")
    name = find_scenario(scenario).name
    say = log or (lambda line: sys.stderr.write(line + "\n"))
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    started = time.perf_counter()
    cluster = None
    if scheduler is None:
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=":0")
        client = Client(cluster)
    else:
        client = Client(scheduler)
    try:
        say(f"robustness of {name} in {simulator}: Dask at {client.scheduler.address}, "
            f"{len(client.scheduler_info()['workers'])} workers")
        runner = _Runner(client, out / "robustness.jsonl", _progress_line(say))
        base = {"scenario": scenario, "simulator": simulator, "phase_duration": settings.phase_duration}
        summary = {"scenario": name, "simulator": simulator, "settings": asdict(settings), "machine": machine(),
                   "controllers": {}}
        for controller in controllers:
            summary["controllers"][controller] = _sweep_controller(runner, {**base, "controller": controller}, settings)
        summary["wall_s"] = time.perf_counter() - started
        summary["simulations_run"] = runner.ran
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    (out / "robustness.json").write_text(json.dumps(summary, indent=1))
    plot_robustness(summary, out / "robustness.png")
    return summary


def _sweep_controller(runner: _Runner, base: dict, s: SweepSettings) -> dict:
    nominal = runner.run([{**base, "kind": "none", "value": 0.0, "want_starts": True}])[0]
    starts = nominal.get("starts") or []
    phases = len(starts)
    bisections = {}
    for k in range(phases):
        if starts[k] is None or (s.phases is not None and k not in s.phases):
            continue
        for d in s.directions:
            bisections[("push", k, d)] = _Bisection(0.0, s.push_max, s.bisections)
    if s.mass_bisections:
        bisections[("mass", "low")] = _Bisection(0.0, 1.0 - s.mass_range[0], s.mass_bisections)
        bisections[("mass", "high")] = _Bisection(0.0, s.mass_range[1] - 1.0, s.mass_bisections)
    ends = np.cumsum([base["phase_duration"]] * phases)
    while True:
        batch, owners = [], []
        for key, b in bisections.items():
            value = b.next_value()
            if value is None:
                continue
            if key[0] == "push":
                k = key[1]
                t_push = float(starts[k][0]) + s.push_after
                case = {**base, "kind": "push", "phase": k, "direction": key[2], "value": value, "push_time": t_push,
                        "push_duration": s.push_duration, "until": min(float(ends[-1]), t_push + s.push_duration + s.settle),
                        "start": starts[k]}
            else:
                scale = 1.0 - value if key[1] == "low" else 1.0 + value
                case = {**base, "kind": "mass", "value": round(scale, 6)}
            batch.append(case)
            owners.append((key, value))
        if not batch:
            break
        for (key, value), row in zip(owners, runner.run(batch), strict=True):
            bisections[key].record(value, row["survived"])
            bisections[key].results.append(row)
    noise = runner.run([{**base, "kind": "noise", "value": level} for level in s.noise_levels])
    pushes = []
    for (kind, *rest), b in bisections.items():
        if kind != "push":
            continue
        k, d = rest
        pushes.append({"phase": k, "direction": d, "largest_survived_N": b.low, "first_failed_N": b.failed,
                       "impulse_Ns": b.low * s.push_duration,
                       "why_failed": next((r["why"] for r in b.results if not r["survived"] and r["value"] == b.failed), None)})
    low, high = bisections.get(("mass", "low")), bisections.get(("mass", "high"))
    survived_noise = [r["value"] for r in noise if r["survived"]]
    solve = [r["mpc_solve_ms"]["median"] for rows in [b.results for b in bisections.values()] for r in rows if "mpc_solve_ms" in r]
    return {"nominal": {k: nominal.get(k) for k in ("survived", "why", "tracking_max_mm", "qp_failures", "softened_ticks")},
            "pushes": pushes,
            "mass_scale": None if low is None else {"lowest_survived": 1.0 - low.low, "highest_survived": 1.0 + high.low,
                                                    "first_failed": [None if b.failed is None else round(1.0 + sign * b.failed, 6)
                                                                     for sign, b in ((-1, low), (1, high))]},
            "noise": {"largest_survived_sigma_q": max(survived_noise, default=None),
                      "runs": [{"sigma_q": r["value"], "survived": r["survived"], "why": r["why"]} for r in noise]},
            "mpc_solve_ms_median_of_runs": float(np.median(solve)) if solve else None}


def _progress_line(say):
    def show(n: int, row: dict) -> None:
        what = (f"phase {row['phase']} {row['direction']} {row['value']:.0f} N" if row["kind"] == "push"
                else f"{row['kind']} {row['value']:g}")
        say(f"  [{n:4d}] {row['controller']:<8} {what:<24} {'survived' if row['survived'] else 'failed: ' + row['why'][:70]}")
    return show


def robustness_table(summary: dict) -> str:
    """The summary as text: per phase and direction, each controller's largest push; mass and noise ranges."""
    ctls = list(summary["controllers"])
    first = summary["controllers"][ctls[0]]
    header = f"{'phase':>5} {'dir':>4} " + " ".join(f"{c + ' N':>12}" for c in ctls) + ("   mpc/tracking" if len(ctls) == 2 else "")
    lines = [f"{summary['scenario']} in {summary['simulator']}: largest push on the pelvis survived "
             f"({summary['settings']['push_duration']} s, {summary['settings']['push_after']} s into the phase)", header,
             "-" * len(header)]
    for i, p in enumerate(first["pushes"]):
        values = [summary["controllers"][c]["pushes"][i]["largest_survived_N"] for c in ctls]
        ratio = ""
        if len(ctls) == 2:
            ratio = f"   {values[1] / values[0]:.2f}" if values[0] > 0 else "   -"
        lines.append(f"{p['phase'] + 1:>5} {p['direction']:>4} " + " ".join(f"{v:>12.0f}" for v in values) + ratio)
    for c in ctls:
        r = summary["controllers"][c]
        m, n = r["mass_scale"], r["noise"]["largest_survived_sigma_q"]
        mass = "not swept" if m is None else f"{m['lowest_survived']:.3f} to {m['highest_survived']:.3f}"
        lines.append(f"{c}: mass scale survived {mass}; "
                     f"noise sigma_q survived up to {'none' if n is None else f'{n:g} rad'}; undisturbed: "
                     f"{'survived' if r['nominal']['survived'] else r['nominal']['why']}")
    return "\n".join(lines)


def plot_robustness(summary: dict, path) -> None:
    """A bar chart: per phase and direction, each controller's largest push survived."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ctls = list(summary["controllers"])
    pushes = summary["controllers"][ctls[0]]["pushes"]
    labels = [f"{p['phase'] + 1} {p['direction']}" for p in pushes]
    x = np.arange(len(labels))
    width = 0.8 / len(ctls)
    fig, ax = plt.subplots(figsize=(max(6, 0.5 * len(labels) + 2), 4))
    for j, c in enumerate(ctls):
        ax.bar(x + j * width, [p["largest_survived_N"] for p in summary["controllers"][c]["pushes"]], width, label=c)
    ax.set_xticks(x + 0.4 - width / 2)
    ax.set_xticklabels(labels, rotation=60)
    ax.set_xlabel("phase and direction")
    ax.set_ylabel(f"largest push survived, N ({summary['settings']['push_duration']} s)")
    ax.set_title(f"{summary['scenario']} in {summary['simulator']}")
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
