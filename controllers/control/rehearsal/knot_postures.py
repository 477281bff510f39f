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

import numpy as np

from mcwcm.robots.configuration import joint_positions

from ...planning.reachability import EXACT, KnotReach, knot_reach
from ..motion_reference import base_rotation, minimum_jerk

#: Phase fraction from which a phase's posture blends into the next phase's first knot.
BLEND_START = 0.3


def knot_stances(robot, scene, phases, stances, plan) -> list[KnotReach]:
    """Per knot of `plan`, the nearest stance to its CoM (see the module docstring), as `reach_check` reports them.

    Raises:
        UnreachableStance: No stance meets a knot's contacts from either start.
    """
    from mcwcm.exceptions import UnreachableStance

    out, q_last = [], stances[0].q
    for k in range(len(plan.times)):
        p = int(plan.phase_of_knot[k])
        placements = stances[p].as_met(phases[p].placements)
        first = k == 0 or int(plan.phase_of_knot[k - 1]) != p
        best = None
        # from the last knot (and, at a phase's first knot or where that loses the contacts, the stance)
        for attempt, q0 in enumerate((q_last, stances[p].q)):
            if attempt and not first and best is not None:
                break
            r = knot_reach(robot, scene, placements, plan, k, p, q0, q0, phases[p].joint_margin)
            if r.q is not None and (best is None or r.error_m < best.error_m):
                best = r
            if best is not None and best.error_m < EXACT:
                break
        if best is None:
            raise UnreachableStance(f"no stance meets the contacts of knot {k} (phase {p + 1}) from the knot before it "
                                    "or from the phase's stance")
        q_last = best.q
        out.append(best)
    return out


class KnotPostures:
    """The posture and base-orientation references through the knots (see the module docstring).

    Args:
        plan: The `Plan` the knots are of.
        knots: `knot_stances(...)`.
    """

    def __init__(self, plan, knots: list[KnotReach]) -> None:
        import pinocchio as pin
        from scipy.interpolate import CubicSpline

        self._pin = pin
        self.knots = list(knots)
        starts = np.concatenate([[0.0], plan.phase_ends])
        self._phases = []
        for p in range(len(plan.durations)):
            mine = [kn for kn in knots if kn.phase == p]
            times = plan.times[[kn.knot for kn in mine]]
            keep = np.concatenate([[True], np.diff(times) > 1e-9])  # a knot reported under two phases counts once
            mine = [kn for kn, k in zip(mine, keep, strict=True) if k]
            times = times[keep]
            B0 = base_rotation(mine[0].q)
            joints = CubicSpline(times, np.array([joint_positions(kn.q) for kn in mine]), axis=0, bc_type="clamped")
            base = CubicSpline(times, np.array([pin.log3(B0.T @ base_rotation(kn.q)) for kn in mine]), axis=0, bc_type="clamped")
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
        dq = joint_positions(following) - q
        phi = pin.log3(R.T @ base_rotation(following))
        return (q + b * dq, (1 - b) * v + db * dq, (1 - b) * a - 2 * db * v + ddb * dq,
                R @ pin.exp3(b * phi), (1 - b) * w + db * (R @ phi), (1 - b) * dw + ddb * (R @ phi))
