"""How much disturbance a scenario's closed loop survives: a sweep of simulations on Dask.

`sweep([Experiment(scenario("wall-top"), controller=Tracking()), Experiment(..., controller=MPC())])`
measures, for each experiment (its controller, its simulator; the sweep adds the disturbances):

- **pushes**, per phase and direction: the largest force on the pelvis, `SweepSettings.push_duration`
  long and starting `push_after` seconds into the phase, that the run survives, by bisection on
  the magnitude between 0 and `push_max` (to `push_max / 2^bisections`). Each push run starts from
  the undisturbed run's state at the phase's start (`Experiment.run(start=...)`) and
  ends `settle` seconds after the push;
- **mass error**: the smallest and largest scale of the simulated robot's masses and inertias
  (`ModelError.mass_scale`) the whole motion survives, by bisection within `mass_range`;
- **noise**: the largest of `noise_levels` (σ_q, with σ_v = 10 σ_q) the whole motion survives.

A run survives (`survived`) when it neither stops nor falls, its CoM stays within
`mujoco_sim.FALL_DISTANCE` of the motion's reference (for the MPC too, not of its re-plan:
`SimulationLog.com_reference`), and, welded (where nothing can slip or fall), no
surface's wrench leaves its cone by more than `WELDED_MARGIN` of the weight.

Every simulation is one Dask task (`run_case` of a `SweepCase`, which holds its `Experiment` as
it is), on a local cluster by default or on the cluster at `scheduler`. Each worker prepares a
motion once (plan, stances, rehearsal: `Experiment.prepare`) and keeps it.
Results are appended to ``DIR/robustness.jsonl`` as they finish, one JSON object per
simulation; a sweep started again with the same settings reads that file first and runs only
what is missing, so an interrupted sweep resumes. The summary goes to ``DIR/robustness.json``
and a bar chart to ``DIR/robustness.png``.
"""

from __future__ import annotations

import dataclasses
import json
import sys
import time
from dataclasses import asdict, dataclass, field
from enum import Enum
from pathlib import Path

import numpy as np

from mcwcm.benchmark import machine
from mcwcm.exceptions import InvalidArgument, MissingDependency

from ..simulation.disturbances import Disturbances, ModelError, Push, Sensing
from .experiment import Experiment, Prepared

#: Welded contacts hold any wrench; a surface whose wrench leaves its cone by more than this share
#: of the weight would have slipped or lifted off (the undisturbed wall top in MuJoCo reaches
#: -0.11 and completes; a quarter of the weight is far past what friction's softness explains).
WELDED_MARGIN = 0.25
#: The directions pushes are swept along (world frame, horizontal: the scenarios' supports carry
#: vertical loads by design).
DIRECTIONS = {"+x": (1.0, 0.0, 0.0), "-x": (-1.0, 0.0, 0.0), "+y": (0.0, 1.0, 0.0), "-y": (0.0, -1.0, 0.0)}
#: Motions a worker keeps prepared (plan, stances, rehearsal): a sweep runs one scenario with a
#: few controllers, and each preparation holds the robot's model and a rehearsal (tens of MB).
PREPARED_KEPT = 4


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


def survived(log, can_slip: bool) -> tuple[bool, str]:
    """(whether the run survived, why not) — see the module docstring; `can_slip`: the simulator's."""
    from ..simulation.mujoco_sim import FALL_DISTANCE

    if log.fell is not None:
        return False, f"fell at {log.fell[0]:.3f} s: {log.fell[1]}"
    if log.stopped is not None:
        return False, f"stopped at {log.stopped[0]:.3f} s: {log.stopped[1]}"
    worst = float(log.tracking_error.max()) if len(log.times) else 0.0
    if worst > FALL_DISTANCE:
        return False, f"the CoM went {worst * 1e3:.0f} mm from its reference"
    if not can_slip and len(log.times):
        margin = float(np.min(log.contact_margin))
        if margin < -WELDED_MARGIN:
            return False, f"a welded surface needed {-margin:.2f} of the weight beyond its cone"
    return True, ""


# ---- one simulation, on a worker ----------------------------------------------------------------

class CaseKind(Enum):
    """What one simulation of the sweep disturbs."""

    NONE = "none"
    PUSH = "push"
    MASS = "mass"
    NOISE = "noise"


@dataclass(frozen=True, eq=False)
class SweepCase:
    """One simulation of the sweep: an experiment with one disturbance, and where it starts and ends.

    Attributes:
        experiment: The `Experiment`, its disturbances those of this case (`disturbed`).
        kind: What is disturbed; value: how much (N for a push, the mass scale, σ_q).
        phase, direction: A push's phase (from 0) and direction (a key of `DIRECTIONS`).
        start: None, or (t, [q], [v]) as lists: the state the run starts from.
        until: Seconds the run ends at (None: the plan's end).
        want_starts: Report the state at each phase's start (the undisturbed run).
    """

    experiment: Experiment
    kind: CaseKind
    value: float
    phase: int | None = None
    direction: str | None = None
    start: tuple | None = None
    until: float | None = None
    want_starts: bool = False

    def fields(self) -> dict:
        """The case as plain data (what its JSON line records, and what keys it)."""
        e = self.experiment
        return {"scenario": e.scenario.source, "simulator": e.simulator.name, "controller": e.controller.name,
                "phase_duration": e.phase_duration, "kind": self.kind.value, "value": self.value,
                **({} if self.phase is None else {"phase": self.phase, "direction": self.direction}),
                **({} if self.kind is not CaseKind.PUSH else {"push_time": e.disturbances.pushes[0].time,
                                                              "push_duration": e.disturbances.pushes[0].duration}),
                **({} if self.until is None else {"until": self.until})}

    def key(self) -> str:
        """What identifies the case in ``robustness.jsonl`` (its fields, sorted)."""
        return json.dumps(self.fields(), sort_keys=True)


def disturbed(experiment: Experiment, kind: CaseKind, value: float, push: tuple | None = None) -> Experiment:
    """The experiment with the case's one disturbance.

    A push (`push` = (time, direction, duration), `value` newtons), a mass scale, or noise σ_q
    (σ_v = 10 σ_q, seeded).
    """
    pushes, model, sensing = (), ModelError(), Sensing()
    if kind is CaseKind.PUSH:
        t, direction, duration = push
        pushes = (Push(t, tuple(value * np.asarray(DIRECTIONS[direction])), duration),)
    elif kind is CaseKind.MASS:
        model = ModelError(mass_scale=value)
    elif kind is CaseKind.NOISE:
        sensing = Sensing(sigma_q=value, sigma_v=10.0 * value, seed=1)
    return dataclasses.replace(experiment, disturbances=Disturbances(pushes, model, sensing))


_PREPARED: dict = {}


def _prepared(experiment: Experiment) -> Prepared:
    """The experiment's motion, prepared once per worker process.

    What `Experiment.prepare` makes depends on the scenario, the robot, the reference, the
    phases' seconds and the knots only.
    """
    e = experiment
    key = (e.scenario.source, e.robot, e.reference, e.phase_duration, e.knots)
    if key not in _PREPARED:
        if len(_PREPARED) >= PREPARED_KEPT:
            _PREPARED.pop(next(iter(_PREPARED)))
        _PREPARED[key] = e.prepare(log=lambda line: None)
    return _PREPARED[key]


def run_case(case: SweepCase) -> dict:
    """One simulation of the sweep; returns its fields with its outcome (runs on a Dask worker, or anywhere)."""
    start = None if case.start is None else (case.start[0], np.array(case.start[1]), np.array(case.start[2]))
    t0 = time.perf_counter()
    result = case.experiment.run(_prepared(case.experiment), start=start, until=case.until)
    log, plan = result.run.log, result.run.plan
    ok, why = survived(log, case.experiment.simulator.can_slip)
    s = log.summary()
    out = case.fields()
    out.update({"survived": ok, "why": why, "tracking_max_mm": 1e3 * s["tracking_error_max_m"],
                "contact_margin_min": s["contact_margin_min"], "qp_failures": s["qp_failures"],
                "softened_ticks": s["softened_ticks"], "simulated_s": s["duration_s"], "wall_s": time.perf_counter() - t0})
    mpc = result.timings.mpc
    if mpc is not None and mpc.replans:
        out["mpc_solve_ms"] = {"median": mpc.median, "p95": mpc.p95}
    if case.want_starts:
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

    def run(self, cases: list[SweepCase]) -> list[dict]:
        """Every case's result, in order: from the file where it is there, else simulated."""
        from distributed import as_completed

        results: dict = {}
        todo = []
        for i, case in enumerate(cases):
            key = case.key()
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


def sweep(experiments: list[Experiment], settings: SweepSettings | None = None, out_dir="robustness",
          scheduler: str | None = None, workers: int = 2, log=None) -> dict:
    """Run the sweep (module docstring) and write its files; returns the summary.

    Args:
        experiments: One per controller swept, all of one scenario and simulator, undisturbed
            (the sweep adds each case's disturbance); their phase duration is `settings`'.
        settings: `SweepSettings` (None: the defaults).
        out_dir: Where ``robustness.jsonl``, ``robustness.json`` and ``robustness.png`` go.
        scheduler: A Dask scheduler's address (None: a local cluster of `workers` processes).
        workers: The local cluster's worker processes, one thread each.
        log: Called with progress lines (None: stderr).

    Raises:
        InvalidArgument: No experiment, experiments of different scenarios or simulators, a
            disturbed one, two of one controller, or an unknown direction.
    """
    try:
        from distributed import Client, LocalCluster
    except ImportError:
        raise MissingDependency("the robustness sweep runs on Dask: pip install 'dask[distributed]'") from None
    settings = settings or SweepSettings()
    _check_sweep(experiments, settings)
    experiments = [dataclasses.replace(e, phase_duration=settings.phase_duration) for e in experiments]
    first = experiments[0]
    name, simulator = first.scenario.name, first.simulator.name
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
        summary = {"scenario": name, "simulator": simulator, "settings": asdict(settings), "machine": machine(),
                   "controllers": {}}
        for e in experiments:
            summary["controllers"][e.controller.name] = _sweep_controller(runner, e, settings)
        summary["wall_s"] = time.perf_counter() - started
        summary["simulations_run"] = runner.ran
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    (out / "robustness.json").write_text(json.dumps(summary, indent=1))
    plot_robustness(summary, out / "robustness.png")
    return summary


def _check_sweep(experiments, settings: SweepSettings) -> None:
    if not experiments:
        raise InvalidArgument("experiments must hold at least one Experiment")
    for i, e in enumerate(experiments):
        if not isinstance(e, Experiment):
            raise InvalidArgument(f"experiments[{i}] must be an Experiment, got {type(e).__name__}")
        if not e.disturbances.none:
            raise InvalidArgument(f"experiments[{i}] is disturbed: the sweep adds its own disturbances")
    if len({(e.scenario.source, e.simulator) for e in experiments}) > 1:
        raise InvalidArgument("experiments must share one scenario and one simulator (one sweep per pair)")
    names = [e.controller.name for e in experiments]
    if len(set(names)) < len(names):
        raise InvalidArgument(f"experiments name a controller twice: {names}")
    for d in settings.directions:
        if d not in DIRECTIONS:
            raise InvalidArgument(f"direction must be one of {list(DIRECTIONS)}, got {d!r}")


def _sweep_controller(runner: _Runner, base: Experiment, s: SweepSettings) -> dict:
    nominal = runner.run([SweepCase(base, CaseKind.NONE, 0.0, want_starts=True)])[0]
    starts = nominal.get("starts") or []
    phases = len(starts)
    bisections = {}
    for k in range(phases):
        if starts[k] is None or (s.phases is not None and k not in s.phases):
            continue
        for d in s.directions:
            bisections[(CaseKind.PUSH, k, d)] = _Bisection(0.0, s.push_max, s.bisections)
    if s.mass_bisections:
        bisections[(CaseKind.MASS, -1)] = _Bisection(0.0, 1.0 - s.mass_range[0], s.mass_bisections)
        bisections[(CaseKind.MASS, 1)] = _Bisection(0.0, s.mass_range[1] - 1.0, s.mass_bisections)
    ends = np.cumsum([base.phase_duration] * phases)
    while True:
        batch, owners = [], []
        for key, b in bisections.items():
            value = b.next_value()
            if value is None:
                continue
            if key[0] is CaseKind.PUSH:
                k = key[1]
                t_push = float(starts[k][0]) + s.push_after
                pushed = disturbed(base, CaseKind.PUSH, value, (t_push, key[2], s.push_duration))
                case = SweepCase(pushed, CaseKind.PUSH, value, k, key[2], tuple(starts[k]),
                                 min(float(ends[-1]), t_push + s.push_duration + s.settle))
            else:
                scale = round(1.0 + key[1] * value, 6)
                case = SweepCase(disturbed(base, CaseKind.MASS, scale), CaseKind.MASS, scale)
            batch.append(case)
            owners.append((key, value))
        if not batch:
            break
        for (key, value), row in zip(owners, runner.run(batch), strict=True):
            bisections[key].record(value, row["survived"])
            bisections[key].results.append(row)
    noise = runner.run([SweepCase(disturbed(base, CaseKind.NOISE, level), CaseKind.NOISE, level) for level in s.noise_levels])
    pushes = []
    for (kind, *rest), b in bisections.items():
        if kind is not CaseKind.PUSH:
            continue
        k, d = rest
        pushes.append({"phase": k, "direction": d, "largest_survived_N": b.low, "first_failed_N": b.failed,
                       "impulse_Ns": b.low * s.push_duration,
                       "why_failed": next((r["why"] for r in b.results if not r["survived"] and r["value"] == b.failed), None)})
    low, high = bisections.get((CaseKind.MASS, -1)), bisections.get((CaseKind.MASS, 1))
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
        what = (f"phase {row['phase']} {row['direction']} {row['value']:.0f} N" if "direction" in row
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
