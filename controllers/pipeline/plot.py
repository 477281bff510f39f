"""A plan on one page: CoM position, velocity and acceleration against time, and the margins.

The margin is each knot's smallest WCM row value in units of the robot's weight.
Phase boundaries are marked on every panel. matplotlib is imported here (Agg, no display).
"""

from __future__ import annotations

import numpy as np


def plot_plan(plan, phase_names, path, title: str = "") -> None:
    """Write the plan's figure to `path` (PNG).

    Args:
        plan: A `Plan`.
        phase_names: One name per phase.
        path: Output file.
        title: Figure title.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ..planning.plan import Plan  # noqa: F401  (the type documented above)

    fig, axes = plt.subplots(4, 1, figsize=(9, 10), sharex=True)
    t = plan.times
    dense = np.linspace(t[0], t[-1], 20 * len(t))
    samples = np.array([np.concatenate(plan.sample(s)[:3]) for s in dense])
    labels = ("CoM position [m]", "CoM velocity [m/s]", "CoM acceleration [m/s²]")
    for i, (ax, label) in enumerate(zip(axes[:3], labels, strict=True)):
        for j, axis in enumerate("xyz"):
            ax.plot(dense, samples[:, 3 * i + j], label=axis)
        ax.set_ylabel(label)
        ax.legend(loc="upper right", fontsize=8)
    margins = np.where(np.isfinite(plan.knot_margins), plan.knot_margins, np.nan)
    axes[3].plot(t, margins, "o-", ms=3, color="tab:green")
    axes[3].axhline(0.0, color="k", lw=0.8)
    axes[3].set_ylabel("margin per knot [x weight]")
    if not np.isfinite(plan.knot_margins).any():
        axes[3].text(0.5, 0.5, "every phase allows any wrench: no WCM row applies", transform=axes[3].transAxes, ha="center")
    axes[-1].set_xlabel("time [s]")
    _mark_phases(axes, plan.durations, phase_names)
    stats = plan.stats
    fig.suptitle(f"{title}  ({stats.get('formulation')}: {stats.get('iterations')} IPOPT iterations, "
                 f"{stats.get('solve_s', 0):.2f} s, cost {plan.cost:.4g})", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def _mark_phases(axes, durations, phase_names) -> None:
    """Dashed lines at the phase switches on every panel, the phases' numbers over the first."""
    ends = np.cumsum(durations)
    starts = np.concatenate([[0.0], ends[:-1]])
    for ax in axes:
        for e in ends[:-1]:
            ax.axvline(e, color="0.5", lw=0.8, ls="--")
        ax.grid(alpha=0.3)
    for s, e, name in zip(starts, ends, phase_names, strict=True):
        axes[0].annotate(name.split(":")[0], ((s + e) / 2, 1.02), xycoords=("data", "axes fraction"), ha="center", fontsize=8)


#: The WCM-margin panel's note when no phase has a row: the margin of any wrench is +inf there.
NO_ROWS_NOTE = ("no WCM rows in any phase: the contacts allow any wrench (any CoM acceleration and any moment),\n"
                "so every commanded wrench is inside and its margin is +inf (not drawn)")


def _note_margins(ax, runs) -> None:
    """Say on the WCM-margin panel why it is empty where it is: phases whose WCM has no rows.

    A WCM with no rows (k = 0) is the whole wrench space: the logged margin is +inf, which the
    panel cannot draw. With no row in any phase the panel says so in the middle; otherwise each
    row-less phase is labelled "any wrench" over its span.
    """
    first = runs[0]
    rows = [w.k for w in first.problem.wcms]
    if not any(rows):
        ax.text(0.5, 0.7, NO_ROWS_NOTE, transform=ax.transAxes, ha="center", va="center", fontsize=8,
                bbox={"facecolor": "white", "edgecolor": "0.7"})
        return
    ends = np.cumsum(first.plan.durations)
    starts = ends - np.asarray(first.plan.durations)
    for s, e, k in zip(starts, ends, rows, strict=True):
        if k == 0:
            ax.text((s + e) / 2, 0.5, "any wrench:\nno WCM rows", transform=ax.get_xaxis_transform(), ha="center",
                    va="center", fontsize=8, color="0.3")


def plot_runs(runs, path, title: str = "") -> None:
    """Closed-loop runs of one scenario on one page: CoM tracking, margins, torque ratios, slip.

    The slip panel is drawn when a run has slip (MuJoCo; a welded contact cannot slip). The time
    axis spans the whole plan; the WCM-margin panel says where no WCM row applies (`_note_margins`).

    Args:
        runs: `closed_loop.ClosedLoopRun` objects of the same plan (each drawn in its colour).
        path: Output file (PNG).
        title: Figure title.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    slipping = [run for run in runs if len(run.log.slip)]
    fig, axes = plt.subplots(5 if slipping else 4, 1, figsize=(9, 12 if slipping else 10), sharex=True)
    for run in slipping:
        axes[4].plot(run.log.times, 1e3 * run.log.slip, label=run.label)
    if slipping:
        axes[4].set_ylabel("largest contact slip [mm]")
    for run in runs:
        log = run.log
        t = log.times
        axes[0].plot(t, 1e3 * log.tracking_error, label=run.label)
        axes[1].plot(t, np.where(np.isfinite(log.wcm_margin), log.wcm_margin, np.nan), label=run.label)
        axes[2].plot(t, np.where(np.isfinite(log.contact_margin), log.contact_margin, np.nan), label=run.label)
        axes[3].semilogy(t, log.torque_ratio, label=run.label)
    axes[0].set_ylabel("CoM tracking error [mm]")
    axes[1].set_ylabel("commanded wrench:\nWCM margin [x weight]")
    axes[2].set_ylabel("simulated contacts:\nworst cone margin [x weight]")
    axes[3].set_ylabel("max |τ| / τ_max")
    axes[3].axhline(1.0, color="k", lw=0.8)
    for ax in axes[1:3]:
        ax.axhline(0.0, color="k", lw=0.8)
    axes[-1].set_xlabel("time [s]")
    axes[0].legend(loc="upper right", fontsize=8)
    first = runs[0]
    _mark_phases(axes, first.plan.durations, first.log.phase_names)
    _note_margins(axes[1], runs)
    axes[-1].set_xlim(0.0, float(np.sum(first.plan.durations)))  # the whole plan, where a run stopped early too
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
