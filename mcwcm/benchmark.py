"""The WCM benchmark: timings with baselines measured in the same run (``mcwcm bench``).

Columns, per size (contacts n x pyramid sides m, seeded random configurations with normals spread
around vertical, so that the paper's second case applies):

* ``lp``: the exact first-case decision of `ContactSet.force_cone` (fresh set each run), and
  ``lp_linprog``: the paper's LP (eq. 5) through scipy's linprog/HiGHS, the baseline.
* ``contacts``: building the contacts from arrays (positions, normals, mu, sides) with
  `point_contact`, every input check included.
* ``wcm``: everything from those arrays to W: the contacts built and checked, the set, the force
  cone and the rows (`ContactSet([point_contact(...) ...]).wcm(point)`); ``contacts_over_wcm`` is
  the share of it that building the contacts takes.
* ``shift``: one `WCM.shift`; ``contains``: one `WCM.contains`.
* ``cdd``: pycddlib (double description, span to face) on the same generators, the paper's
  comparison; ``cdd_over_wcm`` is the ratio of medians.
* ``rows`` and ``cdd_rows``: the H-representation sizes.

Times are medians (and the 10th-90th percentile spread) over repetitions after a warm-up, in
milliseconds (microseconds for shift and contains).
"""

from __future__ import annotations

import json
import os
import platform
import time
from dataclasses import asdict, dataclass

import numpy as np

from . import point_contact
from .contact_set import ContactSet
from .exceptions import MissingDependency
from .force_cone import classify_force_cone
from .lp import paper_lp
from .wcm import WCM

SIZES = [(n, m) for n in (4, 8, 12, 16, 24, 32) for m in (4, 8)]
QUICK_SIZES = [(4, 4), (12, 4), (32, 8)]
SHIFT_ROWS = (16, 64, 128, 256, 500)


@dataclass
class Stat:
    """Median and 10th/90th percentiles of a list of durations, in the unit given."""

    median: float
    p10: float
    p90: float
    runs: int

    @classmethod
    def of(cls, seconds: list[float], unit: float) -> Stat:
        """The statistics of durations in seconds, expressed in `unit` seconds."""
        a = np.asarray(seconds) / unit
        return cls(float(np.median(a)), float(np.percentile(a, 10)), float(np.percentile(a, 90)), len(a))


def time_call(step, runs: int, warmup: int = 3) -> list[float]:
    """Wall-clock durations (s) of `runs` calls of `step()`, after `warmup` untimed calls."""
    for _ in range(warmup):
        step()
    out = []
    for _ in range(runs):
        t0 = time.perf_counter()
        step()
        out.append(time.perf_counter() - t0)
    return out


def random_configuration(rng: np.random.Generator, n: int, m: int, mu: float = 0.8) -> list:
    """N contacts with m-sided pyramids, kept in the paper's second case.

    Positions are in a humanoid-sized box about the origin (the CoM), normals spread around vertical
    (a tilt of about 0.3 rad standard deviation).
    """
    while True:
        contacts = []
        for i in range(n):
            normal = np.array([0.0, 0.0, 1.0]) + rng.normal(scale=0.3, size=3) * np.array([1.0, 1.0, 0.0])
            position = rng.uniform([-0.5, -0.5, -1.0], [0.5, 0.5, 0.6])
            contacts.append(point_contact(position, normal, mu, m, name=f"c{i}"))
        if not ContactSet(contacts).allows_arbitrary_com_acceleration():
            return contacts


def cdd_span_to_face(G: np.ndarray):
    """Cdd's H-representation of cone(G) (pycddlib-standalone); returns the number of rows."""
    try:
        import cdd
    except ImportError:
        raise MissingDependency("the benchmark needs pycddlib-standalone: pip install -e '.[dev]'") from None
    mat = cdd.matrix_from_array(np.hstack([np.zeros((G.shape[1], 1)), G.T]), rep_type=cdd.RepType.GENERATOR)
    return len(cdd.copy_inequalities(cdd.polyhedron_from_matrix(mat)).array)


def bench_size(n: int, m: int, configs: int, runs: int, seed: int) -> dict:
    """Time every column on `configs` seeded configurations of one size."""
    rng = np.random.default_rng(seed)
    series: dict[str, list[float]] = {k: [] for k in ("lp", "lp_linprog", "contacts", "wcm", "shift", "contains", "cdd")}
    rows, cdd_rows = [], []
    for _ in range(configs):
        timings, k, k_cdd = _bench_configuration(random_configuration(rng, n, m), rng, runs)
        for key, durations in timings.items():
            series[key] += durations
        rows.append(k)
        cdd_rows.append(k_cdd)
    ms, us = 1e-3, 1e-6
    stats = {k: Stat.of(v, us if k in ("shift", "contains") else ms) for k, v in series.items()}
    return {
        "contacts": n,
        "sides": m,
        "generators": n * m,
        "configurations": configs,
        **{f"{k}_{'us' if k in ('shift', 'contains') else 'ms'}": asdict(s) for k, s in stats.items()},
        "cdd_over_wcm": stats["cdd"].median / stats["wcm"].median,
        "contacts_over_wcm": stats["contacts"].median / stats["wcm"].median,
        "linprog_over_lp": stats["lp_linprog"].median / stats["lp"].median,
        "rows": rows,
        "cdd_rows": cdd_rows,
    }


def _bench_configuration(contacts: list, rng: np.random.Generator, runs: int) -> tuple[dict, int, int]:
    """Every column's durations on one configuration, and the row counts (ours, cdd's)."""
    point = np.zeros(3)
    specs = [(c.position.copy(), c.normal.copy(), c.mu, c.sides) for c in contacts]
    build = lambda: [point_contact(p, n, mu, m) for p, n, mu, m in specs]  # noqa: E731
    cs = ContactSet(contacts)
    U, normals = cs.force_generators(), cs.normals
    wcm = cs.wcm(point)
    delta = rng.normal(scale=0.05, size=3)
    wrench = WCM.centroidal_wrench(90.0, rng.normal(size=3))
    G = cs.wrench_generators(point)
    one_cdd = time_call(lambda: cdd_span_to_face(G), 1, warmup=1)[0]
    timings = {
        "lp": time_call(lambda: classify_force_cone(U, normals), runs),
        "lp_linprog": time_call(lambda: paper_lp(U), max(5, runs // 4)),
        "contacts": time_call(build, runs),
        "wcm": time_call(lambda: ContactSet(build()).wcm(point), runs),
        "shift": time_call(lambda: wcm.shift(delta), 10 * runs),
        "contains": time_call(lambda: wcm.contains(wrench), 10 * runs),
        "cdd": time_call(lambda: cdd_span_to_face(G), 20 if one_cdd < 0.02 else 3, warmup=0),
    }
    return timings, wcm.k, cdd_span_to_face(G)


def _shift_row(k: int, rng: np.random.Generator, runs: int) -> dict:
    """Shift and contains timings on a WCM of k random unit rows (the shift ignores content)."""
    W = rng.normal(size=(k, 6))
    wcm = WCM(W / np.linalg.norm(W, axis=1, keepdims=True), np.zeros(3))
    delta = rng.normal(scale=0.05, size=3)
    wrench = rng.normal(size=6)
    return {
        "rows": k,
        "shift_us": asdict(Stat.of(time_call(lambda: wcm.shift(delta), runs), 1e-6)),
        "contains_us": asdict(Stat.of(time_call(lambda: wcm.contains(wrench), runs), 1e-6)),
    }


def bench_shift_rows(runs: int, seed: int) -> list[dict]:
    """Shift time against the number of rows (W of random unit rows: the shift ignores content)."""
    rng = np.random.default_rng(seed)
    return [_shift_row(k, rng, runs) for k in SHIFT_ROWS]


def chimney_configuration(rng: np.random.Generator, n: int, mu: float = 0.8) -> list:
    """N contacts split over two vertical walls y = +-0.6 (normals into the gap), 4-sided pyramids.

    The paper's climbing scenario, where every CoM acceleration is feasible (its first case).
    """
    contacts = []
    for i in range(n):
        side = 1.0 if i % 2 == 0 else -1.0
        position = [rng.uniform(-0.2, 0.2), side * 0.6, rng.uniform(0.0, 1.6)]
        contacts.append(point_contact(position, [0.0, -side, 0.0], mu, 4, name=f"c{i}"))
    return contacts


def bench_first_case(runs: int, seed: int) -> list[dict]:
    """The first-case decision on chimney stances against the paper's LP through linprog.

    4, 8 and 12 contacts, as the paper's LP timings; here the exact 3-D hull decides.
    """
    rng = np.random.default_rng(seed)
    return [_first_case_row(ContactSet(chimney_configuration(rng, n)), runs) for n in (4, 8, 12)]


def _first_case_row(cs: ContactSet, runs: int) -> dict:
    U, normals = cs.force_generators(), cs.normals
    if not classify_force_cone(U, normals).arbitrary:
        raise RuntimeError("a chimney stance of the benchmark is not in the paper's first case")
    ours = Stat.of(time_call(lambda: classify_force_cone(U, normals), runs), 1e-3)
    linprog = Stat.of(time_call(lambda: paper_lp(U), max(5, runs // 4)), 1e-3)
    return {"contacts": len(cs), "generators": U.shape[1], "lp_ms": asdict(ours), "lp_linprog_ms": asdict(linprog),
            "linprog_over_lp": linprog.median / ours.median}


def machine() -> dict:
    """What the numbers were measured on."""
    import scipy

    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as f:
            cpu = next((line.split(":", 1)[1].strip() for line in f if line.startswith("model name")), cpu)
    except OSError:
        pass
    return {
        "cpu": cpu,
        "cores": os.cpu_count(),
        "python": platform.python_version(),
        "numpy": np.__version__,
        "scipy": scipy.__version__,
        "system": platform.platform(),
    }


def run(quick: bool = False, seed: int = 2026, progress=print) -> dict:
    """The whole benchmark; returns a JSON-ready dict."""
    sizes = QUICK_SIZES if quick else SIZES
    configs, runs = (1, 5) if quick else (3, 20)
    results = []
    for n, m in sizes:
        progress(f"  {n:>2} contacts x {m} sides ...")
        results.append(bench_size(n, m, configs, runs, seed + 100 * n + m))
    return {
        "machine": machine(),
        "seed": seed,
        "quick": quick,
        "sizes": results,
        "shift_by_rows": bench_shift_rows(200 if quick else 2000, seed),
        "first_case": bench_first_case(20 if quick else 200, seed),
    }


def table(result: dict) -> str:
    """The benchmark as a Markdown table (medians)."""
    head = ("| contacts x sides | LP ours [ms] | LP linprog [ms] | contacts to W [ms] | of which contacts | shift [us] "
            "| contains [us] | cdd [ms] | cdd / WCM | rows (ours / cdd) |")
    lines = [head, "|" + "---|" * 10]
    for r in result["sizes"]:
        rows = "/".join(str(x) for x in r["rows"])
        cdd_rows = "/".join(str(x) for x in r["cdd_rows"])
        lines.append(
            f"| {r['contacts']} x {r['sides']} | {r['lp_ms']['median']:.3f} | {r['lp_linprog_ms']['median']:.2f} "
            f"| {r['wcm_ms']['median']:.3f} | {r['contacts_over_wcm']:.0%} | {r['shift_us']['median']:.1f} "
            f"| {r['contains_us']['median']:.1f} "
            f"| {r['cdd_ms']['median']:.1f} | {r['cdd_over_wcm']:.1f}x | {rows} / {cdd_rows} |"
        )
    lines.append("")
    lines.append("| chimney stance (first case) | LP ours [ms] | LP linprog [ms] | linprog / ours | paper's LP [ms] |")
    lines.append("|---|---|---|---|---|")
    paper = {4: 0.2, 8: 0.35, 12: 0.55}
    for r in result["first_case"]:
        lines.append(f"| {r['contacts']} contacts, {r['generators']} generators | {r['lp_ms']['median']:.3f} "
                     f"| {r['lp_linprog_ms']['median']:.2f} | {r['linprog_over_lp']:.0f}x | {paper[r['contacts']]} |")
    lines.append("")
    lines.append("| rows | shift [us] | contains [us] |")
    lines.append("|---|---|---|")
    for r in result["shift_by_rows"]:
        lines.append(f"| {r['rows']} | {r['shift_us']['median']:.1f} | {r['contains_us']['median']:.1f} |")
    return "\n".join(lines)


def plot(result: dict, path: str) -> None:
    """Log-log plot of median time against the number of generators."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        raise MissingDependency("the plot needs matplotlib: pip install -e '.[dev]'") from None
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for m, marker in ((4, "o"), (8, "s")):
        rs = [r for r in result["sizes"] if r["sides"] == m]
        if not rs:
            continue
        N = [r["generators"] for r in rs]
        for key, label, color in (("wcm_ms", "WCM", "C0"), ("cdd_ms", "cdd", "C3"), ("lp_ms", "LP (ours)", "C2"),
                                  ("lp_linprog_ms", "LP (linprog)", "C1")):
            ax.plot(N, [r[key]["median"] for r in rs], marker=marker, color=color, label=f"{label}, {m} sides")
        ax.plot(N, [r["shift_us"]["median"] * 1e-3 for r in rs], marker=marker, color="C4", label=f"shift, {m} sides")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("generators N = contacts x sides")
    ax.set_ylabel("median time [ms]")
    ax.set_title("mcwcm: WCM against double description (cdd)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def run_cli(args) -> int:
    """``mcwcm bench [--json PATH] [--plot PNG] [--quick]``."""
    import sys

    print(f"mcwcm benchmark on {machine()['cpu']} ({os.cpu_count()} cores)", file=sys.stderr)
    result = run(quick=args.quick, progress=lambda s: print(s, file=sys.stderr))
    print(table(result))
    if args.json:
        with open(args.json, "w") as f:
            json.dump(result, f, indent=1)
    if args.plot:
        plot(result, args.plot)
    return 0
