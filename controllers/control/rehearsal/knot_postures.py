"""Whole-body postures along a plan: IK stances at its knots, as one continuous reference per phase.

The posture a whole-body task pulls to decides which of the robot's many configurations carries
the CoM. Interpolating between the phases' stances is not enough: the plan's CoM at a phase's end
can lie 10-15 cm from the next stance's, and the posture then pulls the body one way while the
CoM task pulls it another. Here, at every knot of the plan, IK finds the stance nearest the
knot's CoM with the phase's contacts (`nearest_stance`), starting from the previous knot's answer
so that consecutive knots stay on one branch. A phase's first knot is also tried from the phase's
stance (its new contact can be far from where the last knot had the limb), and the nearer answer
counts.

`KnotPostures.at(k, t)` is a cubic spline through phase k's knots (zero velocity at its ends),
blended from `BLEND_START` of the phase on into the next phase's first knot, the posture the
robot must have when its limb lands: p(t) = (1 - β) spline(t) + β q_next, β a minimum-jerk ramp.
The base orientation is treated the same way, on the rotation's logarithm.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..motion_reference import minimum_jerk

#: Phase fraction from which a phase's posture blends into the next phase's first knot.
BLEND_START = 0.3
#: A knot IK meets to this (metres) is not tried again from the phase's stance.
KNOT_TOL = 1e-6


@dataclass(frozen=True)
class Knot:
    """One knot's stance: its time (s), phase, q Shape (nq,), and how far its CoM is from the plan's (m)."""

    time: float
    phase: int
    q: np.ndarray
    miss_m: float


def knot_stances(robot, scene, phases, stances, plan) -> list[Knot]:
    """Per knot of `plan`, the nearest stance to its CoM (see the module docstring).

    Raises:
        UnreachableStance: No stance meets a knot's contacts from either start.
    """
    from mcwcm.exceptions import UnreachableStance
    from mcwcm.robots.nearest_stance import nearest_stance

    out, q_last = [], stances[0].q
    for k in range(len(plan.times)):
        p = int(plan.phase_of_knot[k])
        placements = stances[p].as_met(phases[p].placements)
        best, failure = None, None
        first = k == 0 or int(plan.phase_of_knot[k - 1]) != p
        for q0 in (q_last, stances[p].q) if first else (q_last,):
            try:
                st = nearest_stance(robot, scene, placements, plan.com[k], q_start=q0, q_posture=q0)
            except UnreachableStance as e:
                failure = e
                continue
            miss = float(np.linalg.norm(st.com - plan.com[k]))
            if best is None or miss < best[0]:
                best = (miss, st.q)
            if miss < KNOT_TOL:
                break
        if best is None and not first:  # the continuation lost the contacts: start again from the stance
            try:
                st = nearest_stance(robot, scene, placements, plan.com[k], q_start=stances[p].q, q_posture=stances[p].q)
                best = (float(np.linalg.norm(st.com - plan.com[k])), st.q)
            except UnreachableStance as e:
                failure = e
        if best is None:
            raise failure
        q_last = best[1]
        out.append(Knot(float(plan.times[k]), p, best[1], best[0]))
    return out


def _rotation(q: np.ndarray) -> np.ndarray:
    import pinocchio as pin

    return pin.Quaternion(q[6], q[3], q[4], q[5]).toRotationMatrix()


class KnotPostures:
    """The posture and base-orientation references through the knots (see the module docstring).

    Args:
        plan: The `Plan` the knots are of.
        knots: `knot_stances(...)`.
    """

    def __init__(self, plan, knots: list[Knot]) -> None:
        import pinocchio as pin
        from scipy.interpolate import CubicSpline

        self._pin = pin
        self.knots = list(knots)
        starts = np.concatenate([[0.0], plan.phase_ends])
        self._phases = []
        for p in range(len(plan.durations)):
            mine = [kn for kn in knots if kn.phase == p]
            times = np.array([kn.time for kn in mine])
            keep = np.concatenate([[True], np.diff(times) > 1e-9])  # a knot reported under two phases counts once
            mine = [kn for kn, k in zip(mine, keep, strict=True) if k]
            times = times[keep]
            B0 = _rotation(mine[0].q)
            joints = CubicSpline(times, np.array([kn.q[7:] for kn in mine]), axis=0, bc_type="clamped")
            base = CubicSpline(times, np.array([pin.log3(B0.T @ _rotation(kn.q)) for kn in mine]), axis=0, bc_type="clamped")
            following = next((kn.q for kn in knots if kn.phase == p + 1), None)
            self._phases.append((joints, B0, base, following, starts[p], starts[p + 1]))

    def at(self, k: int, t: float) -> tuple[np.ndarray, ...]:
        """Phase k's references at t: joints q, q̇, q̈ (Shape (nv - 6,) each), base R (3, 3), ω, ω̇ (world, (3,) each)."""
        pin = self._pin
        joints, B0, base, following, t0, t1 = self._phases[k]
        q, v, a = joints(t), joints(t, 1), joints(t, 2)
        R, w, dw = B0 @ pin.exp3(base(t)), B0 @ base(t, 1), B0 @ base(t, 2)
        if following is None:
            return q, v, a, R, w, dw
        duration = (t1 - t0) * (1.0 - BLEND_START)
        b, db, ddb = minimum_jerk(((t - t0) / (t1 - t0) - BLEND_START) / (1.0 - BLEND_START), duration)
        dq = following[7:] - q
        phi = pin.log3(R.T @ _rotation(following))
        return (q + b * dq, (1 - b) * v + db * dq, (1 - b) * a - 2 * db * v + ddb * dq,
                R @ pin.exp3(b * phi), (1 - b) * w + db * (R @ phi), (1 - b) * dw + ddb * (R @ phi))
