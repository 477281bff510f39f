"""A swinging surface's way to its next contact: off the surface it leaves, over the target, down onto it.

A straight line from where a limb is to where it goes can pass through the scene (a hand's way
from the robot's side to the top of a wall goes through the wall's edge), and the last part of
it decides whether the contact is made at all. The path has four via points, all in the world
frame:

    p0  where the surface starts (the phase's first instant),
    p1  p0 moved `LIFT` along the normal of the surface it leaves (p0 itself if it was free),
        then along the target's normal until it is `LIFT` above the target's plane (not at all
        if it is already that far out),
    p2  the target moved `LIFT` out along its normal: the point it lands from,

and the target p3 itself. Each leg is a straight minimum-jerk segment, at rest at both ends:
p0 -> p1 (leave and rise) on phase fraction [0, RISE_END], p1 -> p2 (across) on [RISE_END,
LAND_START], p2 -> p3 (land, along the target's normal) on [LAND_START, 1]. The orientation turns from
the start's to the target's on [0, LAND_START] (R0 Exp(σ log(R0ᵀ R3))), so that it lands square.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..motion_reference import FrameReference, minimum_jerk

#: How far the path leaves a surface and stays out above the target's plane, metres. With 3 cm
#: the wall top's hands, coming up in front of the wall, met its edge and arrived 40-80 mm short.
LIFT = 0.10
#: Phase fraction by which the surface has left and risen (p1). The first half of the phase:
#: the CoM plan moves the body towards the next stance meanwhile, so the reach across comes late.
RISE_END = 0.5
#: Phase fraction at which it is above its target (p2) and starts to land: 15 % of the phase, 0.45 s
#: for the 0.1 m at 3 s phases.
LAND_START = 0.85


@dataclass(frozen=True, eq=False)
class SwingPath:
    """One surface's path through a phase (see the module docstring).

    Attributes:
        start_rotation: Shape (3, 3), R0. via: Shape (4, 3): p0 ... p3 (p3 the target).
        target_rotation: Shape (3, 3), R3. normal: Shape (3,): the target's outward unit normal.
        duration: The phase's seconds.
    """

    start_rotation: np.ndarray
    via: np.ndarray
    target_rotation: np.ndarray
    normal: np.ndarray
    duration: float

    @classmethod
    def between(cls, start, target, normal, duration: float, leaving=None, lift: float = LIFT) -> SwingPath:
        """The path from `start` to `target`.

        Args:
            start: (rotation (3, 3), position (3,)): where the surface is when its phase begins.
            target: (rotation (3, 3), position (3,)): where the next stance puts it.
            normal: Shape (3,): the target's outward normal.
            duration: Seconds, > 0.
            leaving: Shape (3,) or None: the outward normal of the surface it leaves.
            lift: `LIFT`, metres.
        """
        (R0, p0), (R3, p3) = start, target
        n = np.asarray(normal, dtype=float) / np.linalg.norm(normal)
        p1 = np.asarray(p0, dtype=float) if leaving is None else p0 + lift * np.asarray(leaving, dtype=float) / np.linalg.norm(leaving)
        p1 = p1 + n * max(lift - float(n @ (p1 - p3)), 0.0)
        return cls(np.asarray(R0), np.array([p0, p1, p3 + lift * n, p3]), np.asarray(R3), n, float(duration))

    def at(self, s: float) -> FrameReference:
        """The pose at phase fraction s (clipped to [0, 1])."""
        import pinocchio as pin

        s = min(max(s, 0.0), 1.0)
        leg = 0 if s <= RISE_END else (1 if s <= LAND_START else 2)
        u0, u1 = ((0.0, RISE_END), (RISE_END, LAND_START), (LAND_START, 1.0))[leg]
        a, b = self.via[leg], self.via[leg + 1]
        sig, dsig, ddsig = minimum_jerk((s - u0) / (u1 - u0), (u1 - u0) * self.duration)
        w = pin.log3(self.start_rotation.T @ self.target_rotation)
        rs, drs, ddrs = minimum_jerk(s / LAND_START, LAND_START * self.duration)
        axis = self.start_rotation @ w  # the turn's axis in the world frame (fixed: a turn about one axis)
        return FrameReference(self.start_rotation @ pin.exp3(rs * w), a + (b - a) * sig,
                              np.concatenate([(b - a) * dsig, axis * drs]), np.concatenate([(b - a) * ddsig, axis * ddrs]))
