"""Integral action on the CoM and posture tasks: what a model error leaves, the integral takes away.

A controller whose model is off (the simulated robot 10 % heavier or lighter) computes its
feedforward torques for the wrong masses, and a PD task settles where its feedback makes up the
difference: Kp e = Δ. On the wall top in MuJoCo with the mass × 0.9 that left the CoM 5 mm and
the joints centiradians off, the hands landed elsewhere than the stance put them and the run fell
at their arrival. With the integral the same run completes (the table in docs/talos.md).

Each tick, with e_c = c* - c (m) and e_q = q* - q (rad), this adds Ki ∫e to the task's
acceleration target:

    c̈* += Ki_c ∫ e_c dt        q̈*_j += Ki_q ∫ e_q,j dt

each integral clipped to ±`TaskSettings.integral_limit`. Anti-windup has a second part: an error
beyond `TaskSettings.integral_band` (3 cm on the CoM, 0.3 rad on a joint) is not integrated. The
integral is there for what a model error leaves, 5 mm at mass × 0.9; a push leaves 50-60 mm for
a second. Integrated, a 500 N push for 0.1 s on the wall top's first phase (welded) wound the CoM
integral up to its clip, 10 m s⁻² of extra acceleration, and the CoM swung through its reference
to 117 mm on the other side; with the band it stays within 59 mm. A narrower band, 2 cm, froze
the integral during the hands' swings on the wall top at mass × 1.125 in MuJoCo, and that run
diverged. With the tasks' PD (Kp, Kd) the loop s³ + Kd s² + Kp s + Ki is stable iff Kd Kp > Ki
(Routh–Hurwitz); `IntegralAction` refuses gains that break it.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from mcwcm.exceptions import InvalidArgument
from mcwcm.robots.configuration import joint_positions


class IntegralAction:
    """The integrals of one controller (see the module docstring).

    Args:
        settings: `TaskSettings` (`integral_gains`, `integral_limit`, the tasks' PD gains).
        dt: Control period, seconds.

    Raises:
        InvalidArgument: A gain that makes its task's loop unstable (Ki >= Kd Kp).
    """

    def __init__(self, settings, dt: float) -> None:
        self.ki_com, self.ki_posture = settings.integral_gains
        for name, ki, (kp, kd) in (("com", self.ki_com, settings.com_gains), ("posture", self.ki_posture, settings.posture_gains)):
            if ki >= kp * kd:
                raise InvalidArgument(f"TaskSettings.integral_gains: the {name} integral {ki:g} must be below Kd Kp = "
                                      f"{kd * kp:g} s⁻³ (Routh-Hurwitz), or the loop is unstable")
        self.limit, self.dt = settings.integral_limit, dt
        self.band_com, self.band_posture = settings.integral_band
        self.com = np.zeros(3)
        self.posture: np.ndarray | None = None

    def __call__(self, terms, ref, target=None):
        """The `Reference` with this tick's integral terms added to its CoM and posture accelerations.

        `target`: the `Reference` whose errors are integrated (None: `ref`). An MPC re-plans from
        the measured CoM, so its own CoM is never far from the robot's and a model error's bias
        would never build up in its error: the controller passes the tracked reference instead.
        """
        target = ref if target is None else target
        e_c = target.com - terms.com
        if np.linalg.norm(e_c) < self.band_com:
            self.com = np.clip(self.com + self.dt * e_c, -self.limit, self.limit)
        e_q = target.posture - joint_positions(terms.q)
        e_q = np.where(np.abs(e_q) < self.band_posture, e_q, 0.0)
        self.posture = np.clip((0.0 if self.posture is None else self.posture) + self.dt * e_q, -self.limit, self.limit)
        return dataclasses.replace(ref, com_acceleration=ref.com_acceleration + self.ki_com * self.com,
                                   posture_acceleration=ref.posture_acceleration + self.ki_posture * self.posture)
