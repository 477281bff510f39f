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
LAND_START], p2 -> p3 (land, along the target's normal) on [LAND_START, 1]. The orientation turns
from the start's to the target's by the landing's start (R0 Exp(σ log(R0ᵀ R3))), so that it lands square.

A surface that starts *under* its target's face (behind its plane, and nearer its rectangle than
the swinging link's own reach in that plane: a hand hanging below the narrow rail it is to grip)
cannot rise straight: the link would rise into the block. Its path first moves it out of the
face's footprint by that reach, in the face's plane, the shorter way out (the via point p0'), and
rises from there: p0 -> p0' on [0, RISE_END / 2], p0' -> p1 on [RISE_END / 2, RISE_END]. It then
lands next to the top's edge with its forearm along it, and the forearm's clearance rows slow the
last centimetres: its landing starts earlier (`UNDER_LAND_START`) and ends at `UNDER_LAND_END`,
its target held from there to the phase's end, so that the lag has settled when the contact is
made (a hand below a rail 8 cm wide arrived 15 mm short landing on [LAND_START, 1], 6.5 mm so).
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
#: From under its target: the landing starts here, and is on the target by `UNDER_LAND_END`, held
#: to the end: the last 0.15 s of a 3 s phase, about one and a half time constants of the swing
#: task's PD (Kp 100, Kd 20). (Earlier landings for every swing were tried: the wall top's 5 %
#: heavier run in MuJoCo then stopped in its last phase.)
UNDER_LAND_START = 0.8
UNDER_LAND_END = 0.95
#: The phase fractions of the via points, without and with the way out from under the target.
FRACTIONS = (0.0, RISE_END, LAND_START, 1.0)
FRACTIONS_FROM_UNDER = (0.0, 0.5 * RISE_END, RISE_END, UNDER_LAND_START, UNDER_LAND_END)


@dataclass(frozen=True, eq=False)
class SwingPath:
    """One surface's path through a phase (see the module docstring).

    Attributes:
        start_rotation: Shape (3, 3), R0. via: Shape (4, 3): p0 ... p3 (p3 the target), or
            Shape (5, 3) with p0' after p0 when it starts under its target.
        target_rotation: Shape (3, 3), R3. normal: Shape (3,): the target's outward unit normal.
        duration: The phase's seconds.
        fractions: The phase fraction at each via point (`FRACTIONS` or `FRACTIONS_FROM_UNDER`).
    """

    start_rotation: np.ndarray
    via: np.ndarray
    target_rotation: np.ndarray
    normal: np.ndarray
    duration: float
    fractions: tuple = FRACTIONS

    @classmethod
    def between(cls, start, target, normal, duration: float, leaving=None, lift: float = LIFT, face=None,
                reach: float = 0.0) -> SwingPath:
        """The path from `start` to `target`.

        Args:
            start: (rotation (3, 3), position (3,)): where the surface is when its phase begins.
            target: (rotation (3, 3), position (3,)): where the next stance puts it.
            normal: Shape (3,): the target's outward normal.
            duration: Seconds, > 0.
            leaving: Shape (3,) or None: the outward normal of the surface it leaves.
            lift: `LIFT`, metres.
            face: The target's scene surface (`SceneSurface`: its plane and rectangle), or None:
                with it, a start under the face first leaves its footprint (module docstring).
            reach: Metres: how far the swinging link (and what it carries) extends from the
                surface's origin in the face's plane, clearance included.
        """
        (R0, p0), (R3, p3) = start, target
        n = np.asarray(normal, dtype=float) / np.linalg.norm(normal)
        p1 = np.asarray(p0, dtype=float) if leaving is None else p0 + lift * np.asarray(leaving, dtype=float) / np.linalg.norm(leaving)
        out = None if face is None else way_out(face, p1, reach)
        if out is not None:
            p1 = out
        p1 = p1 + n * max(lift - float(n @ (p1 - p3)), 0.0)
        via = [p0, p1, p3 + lift * n, p3] if out is None else [p0, out, p1, p3 + lift * n, p3]
        return cls(np.asarray(R0), np.array(via), np.asarray(R3), n, float(duration),
                   FRACTIONS if out is None else FRACTIONS_FROM_UNDER)

    @property
    def landing_start(self) -> float:
        """The phase fraction at which it starts to land (`LAND_START`, or `UNDER_LAND_START`)."""
        return self.fractions[-2]

    def at(self, s: float) -> FrameReference:
        """The pose at phase fraction s (clipped to [0, 1])."""
        import pinocchio as pin

        f = self.fractions
        s = min(max(s, 0.0), f[-1])
        leg = min(int(np.searchsorted(f, s, side="left")) - 1, len(f) - 2) if s > 0 else 0
        u0, u1 = f[leg], f[leg + 1]
        a, b = self.via[leg], self.via[leg + 1]
        sig, dsig, ddsig = minimum_jerk((s - u0) / (u1 - u0), (u1 - u0) * self.duration)
        w = pin.log3(self.start_rotation.T @ self.target_rotation)
        rs, drs, ddrs = minimum_jerk(s / self.landing_start, self.landing_start * self.duration)
        axis = self.start_rotation @ w  # the turn's axis in the world frame (fixed: a turn about one axis)
        return FrameReference(self.start_rotation @ pin.exp3(rs * w), a + (b - a) * sig,
                              np.concatenate([(b - a) * dsig, axis * drs]), np.concatenate([(b - a) * ddsig, axis * ddrs]))


def way_out(face, point: np.ndarray, reach: float) -> np.ndarray | None:
    """Where `point` leaves the footprint of `face` the shorter way, in the face's plane; None if it is not under it.

    Under: behind the face's plane and within `reach` of its rectangle (tangent and bitangent
    coordinates from its centre). The answer is `reach` outside the rectangle's nearer side, at the
    point's own distance from the plane.
    """
    t, b, n = face.rotation.T
    d = np.asarray(point, dtype=float) - face.center
    if float(n @ d) >= 0.0:
        return None
    half = np.array(face.extent) / 2.0 + reach
    uv = np.array([t @ d, b @ d])
    if np.any(np.abs(uv) >= half):
        return None
    axis = int(np.argmin(half - np.abs(uv)))
    moved = uv.copy()
    moved[axis] = np.copysign(half[axis], uv[axis] if uv[axis] != 0.0 else 1.0)
    return point + (moved[0] - uv[0]) * t + (moved[1] - uv[1]) * b
