"""The whole-body controller's CoM reference from a receding-horizon planner (MPC) instead of a fixed plan.

Every `HorizonSettings.replan_every` seconds the MPC (`planning.receding_horizon`) re-plans the
CoM from the measured CoM and velocity; between re-plans the controller tracks the last answer.
Everything else the reference gives (posture, base, swings, contacts, L̇) is the tracked
reference's. The re-plan's CoM replaces only c, ċ and c̈: the CoM task's feedback then acts on
the small error since the last re-plan, and the MPC's feedforward on the disturbance itself.

A re-plan that fails (its QP's status, or rows still violated after its rounds) is counted and
not used: the controller keeps the last good answer while it covers t, else the tracked
reference's own CoM.
"""

from __future__ import annotations

import dataclasses
import time

import numpy as np


class MPCFeed:
    """Re-plans on schedule and puts the answer into the tick's `Reference`.

    Args:
        planner: A `RecedingHorizonPlanner` over the tracked reference's CoM.

    Attributes:
        solve_s: Seconds of every re-plan. failures: Re-plans not used (with their status).
    """

    def __init__(self, planner) -> None:
        self.planner = planner
        self.every = planner.settings.replan_every
        self.solve_s: list[float] = []
        self.failures: list[tuple[float, str]] = []
        self._plan = None
        self._next = -np.inf

    def __call__(self, t: float, terms, ref):
        """The `Reference` with this tick's CoM from the MPC (re-planning first when due)."""
        if t >= self._next - 1e-9:
            self._next = t + self.every
            t0 = time.perf_counter()
            plan = self.planner.solve(t, terms.com, terms.com_velocity)
            self.solve_s.append(time.perf_counter() - t0)
            if plan.solved:
                self._plan = plan
            else:
                self.failures.append((t, plan.status))
        plan = self._plan
        if plan is None or t > plan.times[-1]:
            return ref
        c, v, a = plan.sample(t)
        return dataclasses.replace(ref, com=c, com_velocity=v, com_acceleration=a)
