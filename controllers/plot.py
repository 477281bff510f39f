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

    from .com_planner import Plan  # noqa: F401  (the type documented above)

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
    ends = np.cumsum(plan.durations)
    starts = np.concatenate([[0.0], ends[:-1]])
    margins = np.where(np.isfinite(plan.knot_margins), plan.knot_margins, np.nan)
    axes[3].plot(t, margins, "o-", ms=3, color="tab:green")
    axes[3].axhline(0.0, color="k", lw=0.8)
    axes[3].set_ylabel("margin per knot [x weight]")
    if not np.isfinite(plan.knot_margins).any():
        axes[3].text(0.5, 0.5, "every phase allows any wrench: no WCM row applies", transform=axes[3].transAxes, ha="center")
    axes[3].set_xlabel("time [s]")
    for ax in axes:
        for e in ends[:-1]:
            ax.axvline(e, color="0.5", lw=0.8, ls="--")
        ax.grid(alpha=0.3)
    for s, e, name in zip(starts, ends, phase_names, strict=True):
        axes[0].annotate(name.split(":")[0], ((s + e) / 2, 1.02), xycoords=("data", "axes fraction"), ha="center", fontsize=8)
    stats = plan.stats
    fig.suptitle(f"{title}  ({stats.get('formulation')}: {stats.get('iterations')} IPOPT iterations, "
                 f"{stats.get('solve_s', 0):.2f} s, cost {plan.cost:.4g})", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
