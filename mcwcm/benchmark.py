"""The WCM benchmark: timings with baselines measured in the same run (``mcwcm bench``).

Columns, per size (contacts n x pyramid sides m, seeded random configurations with normals spread
around vertical, so that the paper's second case applies):

* ``lp``: the exact first-case decision of `ContactSet.force_cone` (fresh set each run), and
  ``lp_linprog``: the paper's LP (eq. 5) through scipy's linprog/HiGHS, the baseline.
* ``wcm`` and ``cdd``, the comparison: both start from the same input, the configuration's
  prebuilt `Contact` objects (what a caller holds, and what cdd's generators are made from), and
  each run builds a fresh `ContactSet` (a set remembers its force cone and its WCMs, so reusing one
  would time a dictionary look-up). ``wcm`` is ``ContactSet(contacts).wcm(point)``: the set, the
  force cone (the first case, which cdd does not decide), the rows, their check against every
  generator and the shift to the point. ``cdd`` is ``ContactSet(contacts).wrench_generators(point)``
  and pycddlib (double description, span to face, the paper's comparison) on them, to its rows as
  an array. A `Contact` keeps only its own rotated pyramid, computed when it is made, so neither
  side finds anything of the previous run. ``cdd_over_wcm`` is the ratio of medians.
* ``contacts``: building the contacts from arrays (positions, normals, mu, sides) with
  `point_contact`, every input check included; ``wcm_from_arrays``: those arrays to W, the contacts
  built and checked, then as ``wcm`` (``contacts_over_wcm`` is the contacts' share of it);
  ``cdd_over_wcm_from_arrays`` is (contacts + cdd) / wcm_from_arrays, medians: cdd's generators
  need the contacts' frames too. `pyramid_generators_local` caches a pyramid per (mu, sides), so
  after the warm-up these builds find their pyramids in the cache, as a caller whose contacts
  share friction and sides does.
* ``shift``: one `WCM.shift`; ``contains``: one `WCM.contains`.
* ``rows`` and ``cdd_rows``: the H-representation sizes.
* ``shift_bare`` and ``contains_bare``: the bare products a shift and a query compute, W T (T
  built beforehand, by ``W.dot(T)``, the cheapest call numpy has for it and the one `WCM.shift`
  makes) and W @ w, on the same W in the same run; ``shift_over_bare`` and ``contains_over_bare``
  are the ratios of medians.
* ``shift_floor``: the bare arithmetic of a shift that keeps unit rows, timed the same way: the
  product, the row norms (``einsum``), their square roots and the division (`_unit_rows_of`);
  ``floor_over_bare`` is its ratio to ``shift_bare``: where a shift with this arithmetic ends, with no
  overhead at all.

``sizes`` holds the project's own configurations at every size; ``families`` holds random contact
sets of the kinds users have (`FAMILIES`: normals anywhere in a hemisphere or in any direction,
friction and sides drawn per contact, contacts clustered on surfaces, positions spread wide), each
at FAMILY_SIZES, with the same columns.

Times are medians (and the 10th-90th percentile spread) over repetitions after a warm-up, in
milliseconds (microseconds for shift and contains).
"""

from __future__ import annotations

import json
import os
import platform
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass

import numpy as np

from . import point_contact
from .contact_set import ContactSet
from .exceptions import MissingDependency
from .force_cone import classify_force_cone
from .linalg import rotation_from_z
from .lp import paper_lp
from .wcm import WCM, moment_transfer

SIZES = [(n, m) for n in (4, 8, 12, 16, 24, 32) for m in (4, 8)]
QUICK_SIZES = [(4, 4), (12, 4), (32, 8)]
SHIFT_ROWS = (16, 64, 128, 256, 500)
#: The sizes every random family is reported at (contacts, sides; the mixed-sides family draws its
#: sides per contact and keeps only the number of contacts).
FAMILY_SIZES = [(12, 4), (32, 8)]
QUICK_FAMILY_SIZES = [(12, 4)]
#: Friction coefficients of the random families: from polished metal on metal to rubber on rough
#: ground.
FAMILY_MU = (0.2, 1.2)
#: The mixed-sides family's pyramid sides per contact (inclusive).
FAMILY_SIDES = (3, 8)
#: The humanoid-sized box (metres, about the CoM at the origin) contacts are placed in.
HUMANOID_BOX = ([-0.5, -0.5, -1.0], [0.5, 0.5, 0.6])
#: A redrawn contact that keeps failing this many times restarts the configuration.
_REDRAWS = 200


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


def _hemisphere_normal(rng: np.random.Generator, axis: np.ndarray | None = None) -> np.ndarray:
    """A unit vector uniform (by solid angle) on the hemisphere about `axis` (default +z)."""
    v = rng.normal(size=3)
    v /= np.linalg.norm(v)
    up = np.array([0.0, 0.0, 1.0]) if axis is None else axis
    return v if v @ up >= 0.0 else v - 2.0 * (v @ up) * up


def _sphere_normal(rng: np.random.Generator) -> np.ndarray:
    v = rng.normal(size=3)
    return v / np.linalg.norm(v)


def _mu(rng: np.random.Generator) -> float:
    return float(rng.uniform(*FAMILY_MU))


def _kept_in_second_case(rng: np.random.Generator, n: int, draw_group: Callable[[np.random.Generator, int], list]) -> list:
    """N contacts kept in the paper's second case, drawn a group at a time.

    `draw_group(rng, missing)` gives a few contacts (one, or a surface's corners); a group is
    redrawn until the contacts so far leave some force direction infeasible (the second case,
    where the WCM has rows). A group that fails _REDRAWS times restarts the configuration.
    """
    while True:
        contacts: list = []
        failures = 0
        while len(contacts) < n and failures < _REDRAWS:
            group = draw_group(rng, n - len(contacts))
            if ContactSet(contacts + group).allows_arbitrary_com_acceleration():
                failures += 1
            else:
                contacts += group
        if len(contacts) == n:
            return contacts


def hemisphere_configuration(rng: np.random.Generator, n: int, m: int) -> list:
    """Normals uniform on the upper hemisphere, mu uniform in FAMILY_MU, positions in HUMANOID_BOX."""
    return _kept_in_second_case(rng, n, lambda r, _: [point_contact(r.uniform(*HUMANOID_BOX), _hemisphere_normal(r), _mu(r), m)])


def sphere_configuration(rng: np.random.Generator, n: int, m: int) -> list:
    """Normals in any direction (uniform on the sphere), mu uniform in FAMILY_MU, positions in HUMANOID_BOX."""
    return _kept_in_second_case(rng, n, lambda r, _: [point_contact(r.uniform(*HUMANOID_BOX), _sphere_normal(r), _mu(r), m)])


def mixed_sides_configuration(rng: np.random.Generator, n: int, m: int) -> list:
    """As `hemisphere_configuration`, with each contact's sides uniform in FAMILY_SIDES (m is ignored)."""
    lo, hi = FAMILY_SIDES
    return _kept_in_second_case(rng, n, lambda r, _: [point_contact(r.uniform(*HUMANOID_BOX), _hemisphere_normal(r), _mu(r),
                                                                    int(r.integers(lo, hi + 1)))])


def clustered_configuration(rng: np.random.Generator, n: int, m: int) -> list:
    """Contacts clustered on surfaces, four exactly coplanar corners each (feet, hands).

    Each surface (5-25 cm by 5-15 cm, centre in HUMANOID_BOX) has one normal from the upper
    hemisphere and one mu; a remainder of fewer than four contacts is a smaller polygon. Coplanar
    corners sharing a frame make the 5-D hull degenerate: many generators on one facet.
    """
    def surface(r: np.random.Generator, missing: int) -> list:
        R = rotation_from_z(_hemisphere_normal(r))
        corners = min(4, missing)
        a, b = r.uniform(0.025, 0.125), r.uniform(0.025, 0.075)
        V = [(a, b), (-a, b), (-a, -b), (a, -b)] if corners == 4 else [(a, 0.0), (-a, b), (-a, -b)][:corners]
        centre = r.uniform(*HUMANOID_BOX)
        mu = _mu(r)
        return [point_contact(centre + R[:, :2] @ np.array(v), R[:, 2], mu, m) for v in V]
    return _kept_in_second_case(rng, n, surface)


def spread_configuration(rng: np.random.Generator, n: int, m: int) -> list:
    """Positions spread over a 4 m cube about the CoM (a robot on a large structure).

    Normals within 60 degrees of vertical, mu uniform in FAMILY_MU.
    """
    def contact(r: np.random.Generator, _: int) -> list:
        normal = _hemisphere_normal(r)
        while normal[2] < 0.5:
            normal = _hemisphere_normal(r)
        return [point_contact(r.uniform(-2.0, 2.0, 3), normal, _mu(r), m)]
    return _kept_in_second_case(rng, n, contact)


@dataclass(frozen=True)
class Family:
    """A named kind of random contact set: `draw(rng, contacts, sides)` gives one configuration."""

    name: str
    description: str
    draw: Callable[[np.random.Generator, int, int], list]
    mixed_sides: bool = False


#: The random families reported beside the project's configurations (`random_configuration`).
FAMILIES = (
    Family("hemisphere", "normals uniform on the upper hemisphere, mu 0.2-1.2", hemisphere_configuration),
    Family("sphere", "normals in any direction, mu 0.2-1.2", sphere_configuration),
    Family("mixed-sides", "as hemisphere, 3-8 pyramid sides per contact", mixed_sides_configuration, mixed_sides=True),
    Family("clustered", "4 coplanar corners per surface (feet, hands), one normal and mu per surface", clustered_configuration),
    Family("spread", "positions over a 4 m cube, normals within 60 deg of vertical, mu 0.2-1.2", spread_configuration),
)


def cdd_span_to_face(G: np.ndarray):
    """Cdd's H-representation of cone(G) (pycddlib-standalone); returns the number of rows."""
    try:
        import cdd
    except ImportError:
        raise MissingDependency("the benchmark needs pycddlib-standalone: pip install -e '.[dev]'") from None
    mat = cdd.matrix_from_array(np.hstack([np.zeros((G.shape[1], 1)), G.T]), rep_type=cdd.RepType.GENERATOR)
    return len(cdd.copy_inequalities(cdd.polyhedron_from_matrix(mat)).array)


_MICRO = ("shift", "contains", "shift_bare", "shift_floor", "contains_bare")  # columns in microseconds


def bench_size(n: int, m: int, configs: int, runs: int, seed: int, draw: Callable = random_configuration) -> dict:
    """Time every column on `configs` seeded configurations of one size, drawn by `draw(rng, n, m)`."""
    rng = np.random.default_rng(seed)
    series: dict[str, list[float]] = {k: [] for k in ("lp", "lp_linprog", "contacts", "wcm", "wcm_from_arrays", "cdd", *_MICRO)}
    rows, cdd_rows, generators = [], [], []
    for _ in range(configs):
        contacts = draw(rng, n, m)
        timings, k, k_cdd = _bench_configuration(contacts, rng, runs)
        for key, durations in timings.items():
            series[key] += durations
        rows.append(k)
        cdd_rows.append(k_cdd)
        generators.append(sum(c.sides for c in contacts))
    ms, us = 1e-3, 1e-6
    stats = {k: Stat.of(v, us if k in _MICRO else ms) for k, v in series.items()}
    return {
        "contacts": n,
        "sides": m,
        "generators": n * m,
        "configurations": configs,
        **{f"{k}_{'us' if k in _MICRO else 'ms'}": asdict(s) for k, s in stats.items()},
        "cdd_over_wcm": stats["cdd"].median / stats["wcm"].median,
        "cdd_over_wcm_from_arrays": (stats["contacts"].median + stats["cdd"].median) / stats["wcm_from_arrays"].median,
        "contacts_over_wcm": stats["contacts"].median / stats["wcm_from_arrays"].median,
        "linprog_over_lp": stats["lp_linprog"].median / stats["lp"].median,
        "shift_over_bare": stats["shift"].median / stats["shift_bare"].median,
        "floor_over_bare": stats["shift_floor"].median / stats["shift_bare"].median,
        "contains_over_bare": stats["contains"].median / stats["contains_bare"].median,
        "rows": rows,
        "cdd_rows": cdd_rows,
        "generators_each": generators,
    }


def bench_family(family: Family, sizes: list[tuple[int, int]], configs: int, runs: int, seed: int) -> dict:
    """Every column on one random family at each size (`bench_size` with the family's draw)."""
    out = []
    for n, m in sizes:
        r = bench_size(n, m, configs, runs, seed + 100 * n + m, family.draw)
        if family.mixed_sides:
            r["sides"] = None
            r["generators"] = int(np.median(r["generators_each"]))
        out.append(r)
    return {"family": family.name, "description": family.description, "sizes": out}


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
    W, T = wcm.W, moment_transfer(*delta.tolist())
    cdd_run = lambda: cdd_span_to_face(ContactSet(contacts).wrench_generators(point))  # noqa: E731
    one_cdd = time_call(cdd_run, 1, warmup=1)[0]
    timings = {
        "lp": time_call(lambda: classify_force_cone(U, normals), runs),
        "lp_linprog": time_call(lambda: paper_lp(U), max(5, runs // 4)),
        "contacts": time_call(build, runs),
        "wcm": time_call(lambda: ContactSet(contacts).wcm(point), runs),
        "wcm_from_arrays": time_call(lambda: ContactSet(build()).wcm(point), runs),
        "shift": time_call(lambda: wcm.shift(delta), 10 * runs),
        "shift_bare": time_call(lambda: W.dot(T), 10 * runs),
        "shift_floor": time_call(lambda: _unit_rows_of(W, T), 10 * runs),
        "contains": time_call(lambda: wcm.contains(wrench), 10 * runs),
        "contains_bare": time_call(lambda: W @ wrench, 10 * runs),
        "cdd": time_call(cdd_run, 20 if one_cdd < 0.02 else 3, warmup=0),
    }
    return timings, wcm.k, cdd_run()


def _unit_rows_of(W: np.ndarray, T: np.ndarray) -> np.ndarray:
    """W T with its rows scaled to unit length, as `WCM.shift` computes it, with nothing else."""
    shifted = W.dot(T)
    norms = np.einsum("ij,ij->i", shifted, shifted)
    np.sqrt(norms, out=norms)
    shifted /= norms[:, None]
    return shifted


def _shift_row(k: int, rng: np.random.Generator, runs: int) -> dict:
    """Shift and contains timings on a WCM of k random unit rows (the shift ignores content)."""
    W = rng.normal(size=(k, 6))
    wcm = WCM(W / np.linalg.norm(W, axis=1, keepdims=True), np.zeros(3))
    delta = rng.normal(scale=0.05, size=3)
    wrench = rng.normal(size=6)
    W, T = wcm.W, moment_transfer(*delta.tolist())
    stats = {key: Stat.of(time_call(step, runs), 1e-6) for key, step in (
        ("shift", lambda: wcm.shift(delta)), ("shift_bare", lambda: W.dot(T)), ("shift_floor", lambda: _unit_rows_of(W, T)),
        ("contains", lambda: wcm.contains(wrench)), ("contains_bare", lambda: W @ wrench))}
    return {
        "rows": k,
        **{f"{key}_us": asdict(s) for key, s in stats.items()},
        "shift_over_bare": stats["shift"].median / stats["shift_bare"].median,
        "floor_over_bare": stats["shift_floor"].median / stats["shift_bare"].median,
        "contains_over_bare": stats["contains"].median / stats["contains_bare"].median,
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
    families = []
    for i, family in enumerate(FAMILIES):
        progress(f"  family {family.name} ...")
        families.append(bench_family(family, QUICK_FAMILY_SIZES if quick else FAMILY_SIZES, configs, runs, seed + 7919 * (i + 1)))
    return {
        "machine": machine(),
        "seed": seed,
        "quick": quick,
        "sizes": results,
        "families": families,
        "shift_by_rows": bench_shift_rows(200 if quick else 2000, seed),
        "first_case": bench_first_case(20 if quick else 200, seed),
    }


def table(result: dict) -> str:
    """The benchmark as a Markdown table (medians)."""
    head = ("| contacts x sides | LP ours [ms] | LP linprog [ms] | WCM [ms] | from arrays [ms] | of which contacts "
            "| shift [us] | contains [us] | cdd [ms] | cdd / WCM | rows (ours / cdd) |")
    lines = [head, "|" + "---|" * 11]
    for r in result["sizes"]:
        lines.append(
            f"| {r['contacts']} x {r['sides']} | {r['lp_ms']['median']:.3f} | {r['lp_linprog_ms']['median']:.2f} "
            f"| {r['wcm_ms']['median']:.3f} | {r['wcm_from_arrays_ms']['median']:.3f} | {r['contacts_over_wcm']:.0%} "
            f"| {r['shift_us']['median']:.1f} "
            f"| {r['contains_us']['median']:.1f} "
            f"| {r['cdd_ms']['median']:.1f} | {r['cdd_over_wcm']:.1f}x | {_row_counts(r)} |"
        )
    lines.append("")
    lines += family_table(result)
    lines.append("")
    lines.append("| chimney stance (first case) | LP ours [ms] | LP linprog [ms] | linprog / ours | paper's LP [ms] |")
    lines.append("|---|---|---|---|---|")
    paper = {4: 0.2, 8: 0.35, 12: 0.55}
    for r in result["first_case"]:
        lines.append(f"| {r['contacts']} contacts, {r['generators']} generators | {r['lp_ms']['median']:.3f} "
                     f"| {r['lp_linprog_ms']['median']:.2f} | {r['linprog_over_lp']:.0f}x | {paper[r['contacts']]} |")
    lines.append("")
    lines.append("| rows | shift [us] | W T [us] | shift / W T | unit-row floor / W T | contains [us] | W @ w [us] "
                 "| contains / W @ w |")
    lines.append("|---|---|---|---|---|---|---|---|")
    for r in result["shift_by_rows"]:
        lines.append(f"| {r['rows']} | {r['shift_us']['median']:.1f} | {r['shift_bare_us']['median']:.1f} "
                     f"| {r['shift_over_bare']:.1f}x | {r['floor_over_bare']:.1f}x | {r['contains_us']['median']:.1f} "
                     f"| {r['contains_bare_us']['median']:.1f} "
                     f"| {r['contains_over_bare']:.1f}x |")
    return "\n".join(lines)


def _row_counts(r: dict) -> str:
    """A size's row counts per configuration, ours then cdd's: "a/b/c / d/e/f"."""
    return "/".join(map(str, r["rows"])) + " / " + "/".join(map(str, r["cdd_rows"]))


def family_table(result: dict) -> list[str]:
    """The random families as Markdown table lines (medians), one line per family and size."""
    lines = ["| family | contacts x sides | WCM [ms] | from arrays [ms] | cdd [ms] | cdd / WCM | shift [us] | shift / W T "
             "| unit-row floor / W T | contains [us] | contains / W @ w | rows (ours / cdd) |", "|" + "---|" * 12]
    for fam in result["families"]:
        for r in fam["sizes"]:
            sides = r["sides"] if r["sides"] is not None else "{}-{}".format(*FAMILY_SIDES)
            lines.append(
                f"| {fam['family']} | {r['contacts']} x {sides} | {r['wcm_ms']['median']:.3f} "
                f"| {r['wcm_from_arrays_ms']['median']:.3f} | {r['cdd_ms']['median']:.1f} "
                f"| {r['cdd_over_wcm']:.1f}x | {r['shift_us']['median']:.1f} | {r['shift_over_bare']:.1f}x "
                f"| {r['floor_over_bare']:.1f}x "
                f"| {r['contains_us']['median']:.1f} | {r['contains_over_bare']:.1f}x | {_row_counts(r)} |"
            )
    return lines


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
