"""Margins in units of the robot's weight, and the threshold below which one is "on the edge".

A WCM's rows are unit 6-vectors, so min(W w) of a wrench w is in newtons (and newton metres);
divided by the weight m |g| it compares across robots and scenes. The *static margin* of a
stance is that value for standing still, w = [-m g; 0] about the stance's CoM; a plan's margin in
a phase is its smallest over the phase's knots (`controllers.planning.com_planner`).

A margin at or below `EDGE_MARGIN` is legal (the LP calls a wrench on the boundary feasible) but a
closed loop cannot live on it: tracking errors of a few millimetres and the contacts' rounding take
the CoM across, and the controller then meets an infeasible wrench. Scenario and plan reports flag
such phases and `mcwcm scenario`, `plan` and `check` exit non-zero on them unless told otherwise.
"""

from __future__ import annotations

import math

import numpy as np

from .wcm import GRAVITY, WCM

#: The least margin, as a fraction of the weight, that a stance or a plan's phase should keep.
#: On two flat feet (Talos, μ 0.8) the static margin falls by about 0.75 × weight per metre the
#: CoM moves towards the toes, so 0.01 is about 1.3 cm of CoM travel before standing still stops
#: being feasible: more than the few millimetres the controllers track the CoM to. The shipped
#: scenarios keep at least 0.027.
EDGE_MARGIN = 0.01


def weight(mass: float, gravity=GRAVITY) -> float:
    """M |g|, newtons."""
    return float(mass) * float(np.linalg.norm(gravity))


def static_margin(wcm: WCM, mass: float, com=None) -> float:
    """min(W [-m g; 0]) / (m |g|) about `com` (default: the WCM's point); +inf when W has no rows.

    Args:
        wcm: The contact set's WCM.
        mass: The robot's mass, kg.
        com: Shape (3,), world frame, metres, or None for `wcm.point`.
    """
    at = wcm if com is None else wcm.at(com)
    return at.margin(WCM.centroidal_wrench(mass, np.zeros(3))) / weight(mass)


def on_edge(margin: float | None) -> bool:
    """True when a margin (fraction of the weight; None or inf: no rows) is below `EDGE_MARGIN`."""
    return bool(margin is not None and math.isfinite(margin) and margin < EDGE_MARGIN)


def json_margin(margin: float) -> float | None:
    """A margin as JSON data: None where no row applies (inf)."""
    return float(margin) if math.isfinite(margin) else None
