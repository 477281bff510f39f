"""The ``mcwcm`` command: ``analyze``, ``demo``, ``scenario``, ``plan``, ``check``, ``run``, ``robustness`` and ``bench``.

Bad input prints one line, ``error: <what, naming the field>``, on stderr and exits with status 2;
no traceback. A solver failure exits with status 3. Status 1: `mcwcm run`'s run fell, stopped or made
a contact off its target, `check` found a fault, or a margin of `scenario` or `plan` is on the edge
(`mcwcm.margins`).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import re
import sys
from importlib import resources
from pathlib import Path

from . import limits
from .analysis import Analysis, analyze
from .config import load_configuration
from .exceptions import ConfigError, InvalidArgument, McwcmError, MissingDependency, SolverError, UnknownName
from .margins import EDGE_MARGIN
from .output_paths import writable_file, writable_folder
from .validation import coordinates, one_line

#: A check failed: a run fell or stopped, a margin is on the edge, `mcwcm check` found a fault.
EXIT_FAILED = 1
EXIT_BAD_INPUT = 2
EXIT_SOLVER = 3

#: Knots per phase the planner accepts: 2 is the least that has an interval, and past 100 a plan
#: of six phases takes minutes for a trajectory no smoother than the controller can follow.
MAX_KNOTS = 100

#: The output files each command writes, by the attribute argparse gives their flag, checked
#: before the work starts (`mcwcm.output_paths`).
_OUTPUT_FILES = {"scenario": ("html",), "plan": ("plot",), "bench": ("json", "plot"), "run": ("json", "save_experiment")}


class _Parser(argparse.ArgumentParser):
    """argparse, but a usage mistake is one line on stderr and status 2.

    Negative numbers in any spelling (``--com -1e-3 0 0.9``), and lists of numbers that start with
    one (``--push -1,0,50,0,0.1``), are values, not options: argparse's own pattern only knows
    ``-1`` and ``-.5``.
    """

    def __init__(self, *args, **kwargs) -> None:
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = _NEGATIVE_NUMBER

    def error(self, message: str) -> None:
        sys.stderr.write(f"error: {one_line(message)} (see '{self.prog} --help')\n")
        sys.exit(EXIT_BAD_INPUT)


_NEGATIVE_NUMBER = re.compile(r"^-(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?(?:,[^,\s]*)*$|^-(?:inf|nan)(?:,[^,\s]*)*$", re.IGNORECASE)


def _finite(text: str) -> float:
    try:
        x = float(text)
    except ValueError:
        x = math.nan
    if not math.isfinite(x):
        raise argparse.ArgumentTypeError(f"must be a finite number, got {one_line(repr(text), 60)}")
    return x


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``mcwcm``."""
    from .robots.scenarios import registry  # the scenarios' names and summaries (no robot is loaded)

    scenarios = registry()
    parser = _Parser(prog="mcwcm", description="Wrench constraint matrices for multi-contact motion.")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    a = sub.add_parser("analyze", help="classify a contact configuration and print its WCM", epilog=_limits_text(),
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    a.add_argument("file", help="configuration file (YAML or JSON)")
    a.add_argument("--com", nargs=3, type=_finite, metavar=("X", "Y", "Z"), help="point for the WCM (overrides the file's com)")
    a.add_argument("--json", action="store_true", help="print one JSON object instead of text")
    d = sub.add_parser("demo", help="analyze every example configuration and print one table")
    d.add_argument("--json", action="store_true", help="print one JSON object instead of the tables")
    d.add_argument("--replay", "--out", metavar="DIR", default="replay",
                   help="output folder for the replay pages and plots (default: ./replay)")
    d.add_argument("--scenario", default="all", metavar="NAME|FILE",
                   help="which scenario to run end to end: a name, a scenario file (.yaml), or all (default)")
    d.add_argument("--no-scenarios", action="store_true", help="only the example configurations, no robot scenario")
    s = sub.add_parser("scenario", help="solve a scenario's stances (the paper's two on Talos, or a file's) and print its table")
    s.add_argument("name", metavar="NAME|FILE", help="; ".join(f"{n}: {s.summary}" for n, s in scenarios.items())
                   + "; or a scenario file (.yaml)")
    s.add_argument("--json", action="store_true", help="print one JSON object instead of the table")
    s.add_argument("--html", metavar="PATH", help="also write a self-contained replay page (meshcat)")
    s.add_argument("--no-spacing-search", action="store_true", help="chimney: skip the bisection on wall spacing (about 10 s)")
    s.add_argument("--allow-edge", action="store_true",
                   help=f"exit 0 even when a stance's static margin is below {EDGE_MARGIN:g} x weight (on the edge of its support)")
    pl = sub.add_parser("plan", help="plan the CoM through one of the paper's scenarios (CasADi + IPOPT)")
    pl.add_argument("name", metavar="NAME|FILE", help=f"the scenario: one of {', '.join(scenarios)}, or a scenario file (.yaml)")
    pl.add_argument("--json", action="store_true", help="print one JSON object instead of the summary")
    pl.add_argument("--plot", metavar="PNG", help="write the CoM trajectory and margins as a figure")
    pl.add_argument("--knots", type=int, default=20, metavar="N", help=f"intervals per phase (default 20, 2 to {MAX_KNOTS})")
    pl.add_argument("--no-reach", action="store_true",
                    help="skip checking every knot by IK for its reach error (about 0.45 s per knot on Talos)")
    pl.add_argument("--phase-duration", type=_finite, metavar="S", default=1.0,
                    help="seconds per contact phase where the scenario gives none (default 1; mcwcm run and check use 3)")
    pl.add_argument("--allow-edge", action="store_true",
                    help=f"exit 0 even when a phase's smallest plan margin is below {EDGE_MARGIN:g} x weight")
    ro = sub.add_parser("robots", help="the robots scenarios can name (robot: NAME): joints, mass, height, contact surfaces")
    ro.add_argument("--json", action="store_true", help="print one JSON object instead of the table")
    c = sub.add_parser("check", help="every cheap check of a scenario, phase by phase, without simulating it")
    c.add_argument("name", metavar="NAME|FILE", help=f"the scenario: one of {', '.join(scenarios)}, or a scenario file (.yaml)")
    c.add_argument("--json", action="store_true", help="print one JSON object instead of the table")
    c.add_argument("--phase-duration", type=_finite, metavar="S", default=3.0,
                   help="seconds per contact phase where the scenario gives none, as mcwcm run's (default 3)")
    c.add_argument("--knots", type=int, default=20, metavar="N", help=f"plan intervals per phase (default 20, 2 to {MAX_KNOTS})")
    c.add_argument("--torque-limits", action="store_true",
                   help="a stance no force split can hold within the motors' limits fails (default: a warning), "
                        "as for mcwcm run --torque-limits")
    r = sub.add_parser("run", help="one closed-loop run of a scenario: plan, then the WCM controller in a simulator")
    r.add_argument("name", metavar="NAME|FILE", nargs="?",
                   help=f"the scenario: one of {', '.join(scenarios)}, or a scenario file (.yaml); or give --experiment")
    r.add_argument("--experiment", metavar="FILE",
                   help="run the experiment a YAML or JSON file describes (scenario, controller, simulator, disturbances, ...) "
                        "instead of the flags below")
    r.add_argument("--save-experiment", metavar="FILE", help="also write the experiment run as a YAML or JSON file")
    r.add_argument("--simulator", choices=("pinocchio", "mujoco"), default="pinocchio",
                   help="pinocchio: contacts welded (nothing slips); mujoco: MuJoCo's own contact and friction (default pinocchio)")
    r.add_argument("--controller", choices=("tracking", "mpc"), default="tracking",
                   help="tracking: follow the offline plan; mpc: re-plan the CoM every 40 ms over the next second (default tracking)")
    r.add_argument("--mpc-formulation", choices=("wcm", "forces"), default="wcm",
                   help="the MPC's contact constraints: the WCM (lazy rows) or contact forces, the baseline (default wcm)")
    r.add_argument("--mass-scale", type=_finite, metavar="S", default=1.0,
                   help="the simulated robot's masses and inertias times S; the controller keeps the nominal model (default 1)")
    r.add_argument("--push", action="append", default=[], metavar="T,FX,FY,FZ,DURATION",
                   help="a push on the pelvis: start T (s), force (N, world frame), DURATION (s); repeatable")
    r.add_argument("--noise", metavar="SIGMA_Q,SIGMA_V", help="Gaussian noise on the measured q (rad, m) and v (rad/s, m/s)")
    r.add_argument("--delay", type=_finite, metavar="S", default=0.0,
                   help="the controller sees the state S seconds late (a whole number of milliseconds; default 0)")
    r.add_argument("--torque-limits", action="store_true", help="the simulated motors saturate at the URDF's effort limits")
    r.add_argument("--cone", choices=("elliptic", "pyramidal"), default="elliptic", help="MuJoCo's friction cone (default elliptic)")
    r.add_argument("--phase-duration", type=_finite, metavar="S", default=3.0,
                   help="seconds per contact phase where the scenario gives none (default 3; 0.2 to 20)")
    r.add_argument("--reference", choices=("rehearsed", "direct"), default="rehearsed",
                   help="rehearsed: the motion rehearsed out of the scene first; direct: the plan with interpolated "
                        "posture and straight swings (default rehearsed)")
    r.add_argument("--json", metavar="PATH", help="write the run's report as JSON")
    r.add_argument("--out", metavar="DIR", help="write the control plot and the replay page here")
    rb = sub.add_parser("robustness", help="sweep pushes, mass errors and noise over a scenario's closed loop, on Dask")
    rb.add_argument("name", metavar="NAME|FILE", help=f"the scenario: one of {', '.join(scenarios)}, or a scenario file (.yaml)")
    rb.add_argument("--controller", choices=("tracking", "mpc", "both"), default="both",
                    help="the fixed-plan tracker, the MPC, or both (default both)")
    rb.add_argument("--simulator", choices=("pinocchio", "mujoco"), default="pinocchio", help="(default pinocchio)")
    rb.add_argument("--scheduler", metavar="ADDRESS", help="a running Dask scheduler (default: a local cluster)")
    rb.add_argument("--workers", type=int, default=2, metavar="N", help="the local cluster's worker processes (default 2)")
    rb.add_argument("--out", metavar="DIR", default="robustness",
                    help="robustness.jsonl (resumable), robustness.json and robustness.png go here (default ./robustness)")
    rb.add_argument("--quick", action="store_true", help="two directions, three halvings of the push, a coarser mass range")
    b = sub.add_parser("bench", help="time the WCM against the LP and double description (cdd)")
    b.add_argument("--json", metavar="PATH", help="write the results as JSON")
    b.add_argument("--plot", metavar="PNG", help="write a log-log plot of time against generators")
    b.add_argument("--quick", action="store_true", help="fewer repetitions and sizes (a smoke run)")
    return parser


def _limits_text() -> str:
    rows = limits.describe()
    width = max(len(what) for what, _ in rows)
    return "input limits (see mcwcm.limits for the reasons):\n" + "\n".join(f"  {what:<{width}}  {rng}" for what, rng in rows)


def _check_outputs(args) -> None:
    """Every output path of the command, checked before any work (one line naming the flag)."""
    for attr in _OUTPUT_FILES.get(args.command, ()):
        if getattr(args, attr, None):
            writable_file(getattr(args, attr), f"--{attr.replace('_', '-')}")
    if args.command == "demo":
        writable_folder(args.replay, "--out")
    if args.command == "run" and args.out:
        writable_folder(args.out, "--out")


def main(argv: list[str] | None = None) -> int:
    """Run ``mcwcm`` with the given arguments; returns the exit status (0, 2 bad input, 3 solver)."""
    args = build_parser().parse_args(argv)
    try:
        _check_outputs(args)
        if args.command == "analyze":
            return _analyze(args)
        if args.command == "demo":
            return _demo(args)
        if args.command == "scenario":
            return _scenario(args)
        if args.command == "plan":
            return _plan(args)
        if args.command == "run":
            return _run(args)
        if args.command == "check":
            return _check(args)
        if args.command == "robots":
            return _robots(args)
        if args.command == "robustness":
            return _robustness(args)
        from .benchmark import run_cli

        return run_cli(args)
    except (ConfigError, InvalidArgument, MissingDependency, UnknownName) as exc:
        sys.stderr.write(f"error: {one_line(exc)}\n")
        return EXIT_BAD_INPUT
    except SolverError as exc:
        sys.stderr.write(f"error: {one_line(exc)} (solver {exc.solver}, status {one_line(repr(exc.status), 80)})\n")
        return EXIT_SOLVER
    except McwcmError as exc:
        sys.stderr.write(f"error: {one_line(exc)}\n")
        return EXIT_SOLVER


def _analyze(args) -> int:
    config = load_configuration(args.file)
    com = None if args.com is None else coordinates(args.com, "--com", ConfigError, limits.MAX_COORDINATE)
    result = analyze(config, com)
    if args.json:
        print(json.dumps({"file": args.file, **result.to_json()}))
    else:
        print(describe(result, args.file))
    return 0


def _scenario(args) -> int:
    from .robots.report import replay, run_scenario, table
    from .robots.scenarios import scenario

    report = run_scenario(scenario(args.name), spacing_search=not args.no_spacing_search, with_visuals=bool(args.html))
    if args.html:
        size = replay(report, args.html)
        sys.stderr.write(f"replay page: {args.html} ({size / 1e6:.1f} MB)\n")
    print(json.dumps(report.to_json()) if args.json else table(report))
    return _edge_status(report.phases, "static_margin", "stance", args.allow_edge)


def _plan(args) -> int:
    from .controllers.pipeline.scenario_plan import plan_summary, run_plan
    from .robots.scenarios import scenario

    if not 2 <= args.knots <= MAX_KNOTS:
        raise ConfigError(f"--knots must be 2 to {MAX_KNOTS}, got {args.knots}")
    duration = _phase_duration(args.phase_duration)
    report = run_plan(scenario(args.name), args.knots, plot=args.plot, reach=not args.no_reach,
                      log=lambda line: sys.stderr.write(line + "\n"), duration=duration)
    print(json.dumps(report) if args.json else plan_summary(report))
    return _edge_status(report["phases"], "margin", "plan", args.allow_edge)


def _edge_status(phases: list[dict], field: str, what: str, allowed: bool) -> int:
    """0, or EXIT_FAILED with one line naming the first phase whose margin is below EDGE_MARGIN."""
    from .robots.report import edge_phases

    edge = edge_phases(phases, field)
    if not edge or allowed:
        return 0
    p = edge[0]
    sys.stderr.write(f"error: phase {p['name']!r}: the {what}'s margin {p[field]:.3g} x weight is below {EDGE_MARGIN:g} "
                     f"(on the edge of what its contacts support; see mcwcm.margins); --allow-edge accepts it\n")
    return EXIT_FAILED


def _check(args) -> int:
    from .controllers.pipeline.scenario_check import check_scenario
    from .robots.scenarios import scenario

    if not 2 <= args.knots <= MAX_KNOTS:
        raise ConfigError(f"--knots must be 2 to {MAX_KNOTS}, got {args.knots}")
    result = check_scenario(scenario(args.name), phase_duration=_phase_duration(args.phase_duration), knots=args.knots,
                            torque_limits=args.torque_limits, log=lambda line: sys.stderr.write(line + "\n"))
    print(json.dumps(result.to_json()) if args.json else result.table())
    return 0 if result.passed else EXIT_FAILED


def _robots(args) -> int:
    from .robots.robots import robot_names, robot_summary

    robots = [robot_summary(name) for name in robot_names()]
    if args.json:
        print(json.dumps({"robots": robots}))
        return 0
    print(f"{'robot':<8} {'joints':>6} {'mass kg':>8} {'height m':>9}  surfaces (x by y, metres; an edge is x by 0)")
    for r in robots:
        sizes = ", ".join(f"{name} {x:.3f}x{y:.3f}" for name, (x, y) in r["surface_sizes_m"].items())
        print(f"{r['name']:<8} {r['dof']:>6} {r['mass_kg']:>8.2f} {r['height_m']:>9.3f}  {sizes}")
        print(f"{'':<8} {r['summary']}")
    return 0


def _phase_duration(seconds: float) -> float:
    """--phase-duration checked against an experiment's `PHASE_DURATION_RANGE`."""
    from .controllers.pipeline.experiment import PHASE_DURATION_RANGE
    from .validation import bounded_number

    return bounded_number(seconds, "--phase-duration", ConfigError, *PHASE_DURATION_RANGE, " (seconds)")


def _run(args) -> int:
    from .controllers.pipeline.run_report import run_table, write_files

    experiment = _experiment(args)
    if args.save_experiment:
        from .controllers.pipeline.experiment_file import save_experiment

        save_experiment(experiment, args.save_experiment)
    log = lambda line: sys.stderr.write(line + "\n")  # noqa: E731
    prepared = experiment.prepare(log=log, with_visuals=args.out is not None)
    log(f"closed loop in {experiment.simulator.name}: {experiment.scenario.name}, {prepared.plan.durations.sum():.1f} s")
    result = experiment.run(prepared, log=log)
    report = result.to_json()
    if args.out is not None:
        report["files"] = write_files(result, args.out)
        log(f"files: {', '.join(report['files'].values())}")
    if args.json:
        Path(args.json).write_text(json.dumps(report, indent=1))
    print(run_table(report))
    return 0 if result.completed and not result.fell and result.landed else EXIT_FAILED


#: `mcwcm run`'s flags that only apply when the experiment comes from them, not from a file.
_RUN_FLAGS = {"simulator": "pinocchio", "controller": "tracking", "mpc_formulation": "wcm", "mass_scale": 1.0, "push": [],
              "noise": None, "delay": 0.0, "torque_limits": False, "cone": "elliptic", "phase_duration": 3.0,
              "reference": "rehearsed"}


def _experiment(args):
    """`mcwcm run`'s experiment: read from --experiment FILE, or built from the scenario and the flags."""
    from .controllers.pipeline import Experiment, ReferenceMode
    from .controllers.pipeline.controller_spec import by_name as controller_named
    from .controllers.simulation.mujoco_model import FrictionCone
    from .controllers.simulation.simulator import by_name as simulator_named
    from .robots.scenarios import scenario

    if args.experiment is not None:
        from .controllers.pipeline.experiment_file import load_experiment

        if args.name is not None:
            raise ConfigError("give a scenario or --experiment FILE, not both")
        changed = [f"--{k.replace('_', '-')}" for k, default in _RUN_FLAGS.items() if getattr(args, k) != default]
        if changed:
            raise ConfigError(f"{changed[0]} does not apply with --experiment: the file says the whole experiment")
        return load_experiment(args.experiment)
    if args.name is None:
        raise ConfigError("mcwcm run needs a scenario (NAME or FILE.yaml) or --experiment FILE")
    if args.cone != "elliptic" and args.simulator != "mujoco":
        raise ConfigError("--cone is MuJoCo's: use --simulator mujoco")
    if args.mpc_formulation != "wcm" and args.controller != "mpc":
        raise ConfigError("--mpc-formulation is the MPC's: use --controller mpc")
    settings = {"motor_limits": args.torque_limits}
    if args.simulator == "mujoco":
        settings["cone"] = FrictionCone(args.cone)
    try:
        horizon = args.mpc_formulation if args.controller == "mpc" else None
        return Experiment(scenario(args.name), controller=controller_named(args.controller, horizon=horizon),
                          simulator=simulator_named(args.simulator, **settings), reference=ReferenceMode(args.reference),
                          disturbances=_disturbances(args), phase_duration=args.phase_duration)
    except InvalidArgument as exc:
        raise ConfigError(f"{exc}".replace("experiment.phase_duration", "--phase-duration")) from None


def _robustness(args) -> int:
    from .controllers.pipeline import MPC, Experiment, Tracking
    from .controllers.pipeline.robustness import SweepSettings, robustness_table, sweep
    from .controllers.simulation.simulator import by_name as simulator_named
    from .robots.scenarios import scenario

    chosen = scenario(args.name)  # a bad name or file is refused before a cluster starts
    if not 1 <= args.workers <= 64:
        raise ConfigError(f"--workers must be 1 to 64, got {args.workers}")
    writable_folder(args.out, "--out")
    settings = SweepSettings.quick() if args.quick else SweepSettings()
    controllers = {"tracking": (Tracking(),), "mpc": (MPC(),), "both": (Tracking(), MPC())}[args.controller]
    experiments = [Experiment(chosen, controller=c, simulator=simulator_named(args.simulator), phase_duration=settings.phase_duration)
                   for c in controllers]
    summary = sweep(experiments, settings, args.out, args.scheduler, args.workers)
    print(robustness_table(summary))
    print(f"results: {Path(args.out) / 'robustness.json'} (each simulation in robustness.jsonl), plot robustness.png")
    return 0


def _numbers(text: str, count: int, flag: str, names: str) -> list[float]:
    """`count` finite numbers separated by commas, or ConfigError naming the flag and its fields."""
    parts = text.split(",")
    try:
        values = [float(p) for p in parts]
    except ValueError:
        values = []
    if len(values) != count or not all(math.isfinite(x) for x in values):
        raise ConfigError(f"{flag} takes {names} ({count} finite numbers separated by commas), got {one_line(repr(text), 60)}")
    return values


def _disturbances(args):
    """`mcwcm run`'s disturbance flags as a `Disturbances` (checked: a bad field is a ConfigError)."""
    from .controllers.simulation.disturbances import Disturbances, ModelError, Push, Sensing

    try:
        pushes = []
        for text in args.push:
            t, fx, fy, fz, duration = _numbers(text, 5, "--push", "T,FX,FY,FZ,DURATION")
            pushes.append(Push(t, (fx, fy, fz), duration))
        sigma_q, sigma_v = _numbers(args.noise, 2, "--noise", "SIGMA_Q,SIGMA_V") if args.noise else (0.0, 0.0)
        return Disturbances(tuple(pushes), ModelError(mass_scale=args.mass_scale), Sensing(sigma_q, sigma_v, args.delay))
    except InvalidArgument as exc:
        raise ConfigError(f"{exc}".replace("push.", "--push ").replace("mass_scale", "--mass-scale")
                          .replace("noise ", "--noise ").replace("delay", "--delay")) from None


def _demo_motions(names, replay_dir: str, log) -> list[dict]:
    """Each scenario planned, controlled in closed loop, replayed and plotted into replay_dir."""
    from .controllers.pipeline.motion_demo import motion_demo
    from .controllers.simulation.welded import print_progress

    return [motion_demo(chosen, replay_dir, log=log, progress=print_progress(f"simulating {chosen.name}")) for chosen in names]


def _demo_scenarios(names, replay_dir: str, log) -> list[tuple]:
    """The scenarios' stances, each with its replay page written to replay_dir: (report, page) pairs."""
    from .robots.report import replay, run_scenario

    Path(replay_dir).mkdir(parents=True, exist_ok=True)
    out = []
    for chosen in names:
        report = run_scenario(chosen, with_visuals=True)
        page = Path(replay_dir) / f"{report.scenario.name}.html"
        size = replay(report, page)
        log(f"replay page: {page} ({size / 1e6:.1f} MB)")
        out.append((report, page))
    return out


def describe(result: Analysis, name: str) -> str:
    """The human-readable report of one analysis."""
    w, fc = result.wcm, result.wcm.force_cone
    lines = [f"configuration: {name}", f"contacts: {len(result.contact_set)} ({result.contact_set.n_generators} generators)"]
    if fc.arbitrary:
        lines.append(f"arbitrary CoM acceleration: yes (force generators positively span R^3, depth {-fc.margin:.3g})")
    else:
        how = "all normals parallel, LP skipped" if fc.lp_skipped else f"decided by {fc.method}"
        v = "none (the dual cone has no interior)" if fc.v is None else "[" + " ".join(f"{x:.4f}" for x in fc.v) + "]"
        lines.append(f"arbitrary CoM acceleration: no ({how}; v = {v})")
    shape = "full-dimensional" if w.n_equalities == 0 else f"{w.dimension}-dimensional ({w.n_equalities} equality pairs)"
    if w.k == 0:
        lines.append(f"WCM about {_vec(w.point)}: no rows, every contact wrench is feasible")
    else:
        lines.append(f"WCM about {_vec(w.point)}: {w.k} rows, cone {shape}, lineality {w.lineality}")
    if result.mass is not None:
        m = result.static_margin
        lines.append(f"standing still ({result.mass:g} kg): {'feasible' if m >= 0 else 'infeasible'}, margin {m:.4g} N")
    t = result.timing_ms
    lines.append(f"timing: force cone {t['force_cone']:.3f} ms, WCM {t['wcm']:.3f} ms, shift {1e3 * t['shift']:.1f} us")
    return "\n".join(lines)


def _vec(v) -> str:
    return "[" + " ".join(f"{x:.3f}" for x in v) + "]"


def example_configurations() -> list[Path]:
    """The configurations shipped in examples/configs (installed as package data mcwcm.configs)."""
    root = resources.files("mcwcm.configs")
    return sorted(Path(str(p)) for p in root.iterdir() if p.name.endswith((".yaml", ".yml", ".json")))


def _demo(args) -> int:
    rows = []
    for path in example_configurations():
        result = analyze(load_configuration(path))
        rows.append((path.name, result))
    log = lambda line: sys.stderr.write(line + "\n")  # noqa: E731
    from .robots.scenarios import registry, scenario

    chosen = [] if args.no_scenarios else (list(registry().values()) if args.scenario == "all" else [scenario(args.scenario)])
    names = chosen  # each resolved once, before any work: a bad name or file is refused here
    reports = _demo_scenarios(names, args.replay, log)
    motions = _demo_motions(names, args.replay, log)
    if args.json:
        print(json.dumps({"configurations": [{"file": n, **r.to_json()} for n, r in rows],
                          "scenarios": [{**report.to_json(), "replay_page": str(page)} for report, page in reports],
                          "motions": motions}))
        return 0
    header = (f"{'configuration':<28} {'contacts':>8} {'gens':>5} {'arbitrary':>9} {'rows':>5} {'dim':>3} "
              f"{'stand':>6} {'WCM ms':>7} {'shift us':>8}")
    print(header)
    print("-" * len(header))
    for name, r in rows:
        m = r.static_margin
        stand = "-" if m is None else ("yes" if m >= 0 else "no")
        print(
            f"{name:<28} {len(r.contact_set):>8} {r.contact_set.n_generators:>5} "
            f"{'yes' if r.wcm.arbitrary_com_acceleration else 'no':>9} {r.wcm.k:>5} {r.wcm.dimension:>3} {stand:>6} "
            f"{r.timing_ms['wcm']:>7.3f} {1e3 * r.timing_ms['shift']:>8.1f}"
        )
    if reports:
        from .robots.report import table

        for report, page in reports:
            print()
            print(table(report))
            print(f"replay page: {page}")
    for name, motion in zip((c.name for c in names), motions, strict=True):
        from .controllers.pipeline.motion_demo import motion_table
        from .controllers.pipeline.scenario_plan import plan_summary

        print()
        print(plan_summary(motion["plan"]))
        print()
        print(f"whole-body control of {name} in closed loop (WCM controller, pinocchio constraint dynamics):")
        print(motion_table(motion))
        for label, path in motion["files"].items():
            print(f"{label.replace('_', ' ')}: {path}")
    return 0


def main_entry() -> None:
    """The console script: run `main` and exit with its status.

    A reader that closes the pipe early (``mcwcm analyze f.yaml --json | head``) ends the command
    quietly with status 141, as a shell tool would, instead of a traceback.
    """
    try:
        status = main()
        sys.stdout.flush()
    except BrokenPipeError:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        sys.exit(141)
    sys.exit(status)


if __name__ == "__main__":  # pragma: no cover
    main_entry()
