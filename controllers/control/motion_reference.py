"""What the whole-body controller tracks at time t: the planned CoM, posture, base and swing limbs.

Phase k runs from T_k to T_{k+1} with the contacts of stance k. During it
- the CoM follows the plan (c, ċ, c̈; L̇ as planned);
- the joints and the base orientation move from stance k to stance k + 1 on a minimum-jerk
  profile σ(s), s = (t - T_k) / duration (the last phase holds its own stance);
- every surface that is free in phase k and in contact in phase k + 1 swings from where it is at
  T_k (measured, `start_phase`) to where stance k + 1 puts it: position
  p0 + (p1 - p0) σ(s) + SWING_HEIGHT β(s) n, with β(s) = 64 s³ (1 - s)³ (a bump with zero
  velocity and acceleration at both ends) and n the mean of the normals it leaves and meets;
  orientation R0 Exp(σ(s) log(R0ᵀ R1)). It arrives at T_{k+1} at rest.
A free surface with no contact ahead is left to the posture task.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from mcwcm.exceptions import McwcmError
from mcwcm.robots.configuration import joint_positions

from ..compiled import FLOAT, MATRIX, VECTOR, kernel
from .dynamics_terms import quaternion_rotation
from .rotations import exp3

#: Peak lift of a swing along the normals it leaves and meets, metres: clears the wall-top edge
#: and the incline's lip with a margin for tracking error.
SWING_HEIGHT = 0.05


@dataclass(frozen=True)
class FrameReference:
    """A frame's reference: rotation, position, velocity and acceleration.

    Attributes:
        rotation: Shape (3, 3). position: Shape (3,), world frame.
        velocity, acceleration: Shape (6,) each, [linear; angular], world axes.
    """

    rotation: np.ndarray
    position: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray


@dataclass(frozen=True)
class Reference:
    """The controller's targets at one instant.

    Attributes:
        phase: Index of the running phase.
        com, com_velocity, com_acceleration: Shape (3,) each, world frame.
        angular_momentum_rate: Shape (3,), N m.
        posture, posture_velocity, posture_acceleration: Shape (nv - 6,): joint targets.
        base: The free-flyer's orientation target (its position is left to the CoM task).
        swings: Surface name -> `FrameReference`, for the limbs on their way to a contact.
        contacts: The surfaces in contact.
        anchors: Surface in contact -> (rotation (3, 3), position (3,)), world frame: where it
            was when the phase began (what the contact feedback holds it to).
    """

    phase: int
    com: np.ndarray
    com_velocity: np.ndarray
    com_acceleration: np.ndarray
    angular_momentum_rate: np.ndarray
    posture: np.ndarray
    posture_velocity: np.ndarray
    posture_acceleration: np.ndarray
    base: FrameReference
    swings: dict
    contacts: tuple
    anchors: dict = field(default_factory=dict)


def minimum_jerk(s: float, duration: float) -> tuple[float, float, float]:
    """σ, dσ/dt, d²σ/dt² of 10 s³ - 15 s⁴ + 6 s⁵, s clipped to [0, 1], over `duration` seconds."""
    return _minimum_jerk(float(s), float(duration))


@kernel(FLOAT, FLOAT)
def _minimum_jerk(s, duration):
    """`minimum_jerk` (compiled: the ticks' `_phase_targets` calls it too)."""
    s = min(max(s, 0.0), 1.0)
    return (s**3 * (10 - 15 * s + 6 * s**2), 30 * s**2 * (1 - s) ** 2 / duration,
            60 * s * (1 - s) * (1 - 2 * s) / duration**2)


@kernel(FLOAT, FLOAT)
def _bump(s, duration):
    """β = 64 s³ (1 - s)³ and its time derivatives."""
    s = min(max(s, 0.0), 1.0)
    return (64 * s**3 * (1 - s) ** 3, 192 * s**2 * (1 - s) ** 2 * (1 - 2 * s) / duration,
            192 * s * (1 - s) * (2 - 10 * s + 10 * s**2) / duration**2)


@kernel(FLOAT, FLOAT, VECTOR, VECTOR, MATRIX, VECTOR, VECTOR)
def _phase_targets(s, duration, q0, dq, B0, w, axis):
    """What a tick's targets share, at s (the phase's share gone) of a phase `duration` seconds long.

    Returns (profile Shape (6,): σ, σ', σ'' of `minimum_jerk` and β, β', β'' of `_bump`;
    posture Shape (3, nq - 7): q0 + σ dq, σ' dq, σ'' dq; the base's rotation B0 Exp(σ w), Shape
    (3, 3), and its velocity and acceleration, Shape (6,) each, [0; axis σ'] and [0; axis σ'']
    (axis = B0 w, world axes)).
    """
    profile = np.empty(6)
    profile[0], profile[1], profile[2] = _minimum_jerk(s, duration)
    profile[3], profile[4], profile[5] = _bump(s, duration)
    posture = np.empty((3, dq.shape[0]))
    for j in range(dq.shape[0]):
        posture[0, j] = profile[0] * dq[j] + q0[j]
        posture[1, j] = profile[1] * dq[j]
        posture[2, j] = profile[2] * dq[j]
    velocity, acceleration = np.zeros(6), np.zeros(6)
    for i in range(3):
        velocity[3 + i], acceleration[3 + i] = axis[i] * profile[1], axis[i] * profile[2]
    return profile, posture, B0 @ exp3(profile[0] * w), velocity, acceleration


class MotionReference:
    """The references along a plan.

    Args:
        robot: The robot.
        stances: Per phase, the stance (its `q` and `targets`).
        plan: The CoM `Plan` through the same phases.
    """

    def __init__(self, robot, stances, plan) -> None:
        import pinocchio as pin

        self._pin = pin
        self.robot, self.plan = robot, plan
        self.stances = list(stances)
        self.contacts = [tuple(t.surface.name for t in s.targets) for s in self.stances]
        self.normals = [{t.surface.name: np.array(t.normal) for t in s.targets} for s in self.stances]
        self.starts = np.concatenate([[0.0], plan.phase_ends])
        self._swings: dict = {}
        self._phase = -1
        self._tick_frames: dict = {}

    @property
    def duration(self) -> float:
        """Seconds, the whole motion."""
        return float(self.starts[-1])

    def phase_at(self, t: float) -> int:
        """The phase running at t."""
        return self.plan.phase_at(t)

    def swing_surfaces(self, k: int) -> tuple:
        """The surfaces that swing in phase k: free in it and in contact in phase k + 1."""
        if k + 1 >= len(self.stances):
            return ()
        return tuple(s for s in self.contacts[k + 1] if s not in self.contacts[k])

    def tick_frames(self, k: int) -> tuple:
        """The frames a tick of phase k reads, made once per phase.

        Its contacts first (`DynamicsTerms.rows_of` then gives their rows as views), then the
        surfaces that swing in it.
        """
        found = self._tick_frames.get(k)
        if found is None:
            found = self._tick_frames[k] = self.contacts[k] + self.swing_surfaces(k)
        return found

    def start_phase(self, k: int, placements: dict) -> None:
        """Latch where each contact is and each swinging surface starts: `placements[name]` = (rotation, position)."""
        self._phase = k
        # a contact not given has no anchor: its feedback is on velocity only
        self._anchors = {s: (placements[s][0].copy(), placements[s][1].copy()) for s in self.contacts[k] if s in placements}
        self._swings = {}
        for name in self.swing_surfaces(k):
            R1, p1 = self.robot.frame_placement(self.stances[k + 1].q, name)
            R0, p0 = placements[name]
            n = self.normals[k + 1][name] + (self.normals[k - 1].get(name, 0.0) if k > 0 else 0.0)
            if np.linalg.norm(n) < 1e-6:  # leaves one face for the opposite one: lift off the first
                n = self.normals[k - 1][name]
            w = self._pin.log3(R0.T @ R1)
            self._swings[name] = (R0, p0, p1 - p0, SWING_HEIGHT * n / np.linalg.norm(n), w, R0 @ w)
        nxt = min(k + 1, len(self.stances) - 1)
        q0 = joint_positions(self.stances[k].q)
        self._timing = (float(self.starts[k]), float(self.plan.durations[k]), q0, joint_positions(self.stances[nxt].q) - q0)
        B0, B1 = base_rotation(self.stances[k].q), base_rotation(self.stances[nxt].q)
        w = self._pin.log3(B0.T @ B1)
        self._base = (B0, w, B0 @ w)

    def started_phase(self, t: float) -> int:
        """The phase at t, which `start_phase` must have latched."""
        k = self.phase_at(t)
        if k != self._phase:
            raise McwcmError(f"phase {k} runs at t = {t:g} s, but start_phase({k}, ...) was not called")
        return k

    def com_state(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The CoM reference (c, ċ, c̈) at any t, Shape (3,) each: the plan's (what an MPC tracks)."""
        return self.plan.sample(t)[:3]

    def at(self, t: float) -> Reference:
        """The references at t (call `start_phase` when a phase begins)."""
        k = self.started_phase(t)
        c, cd, cdd, ld = self.plan.sample(t)
        start, T, q0, dq = self._timing
        s = (t - start) / T
        profile, posture, base_R, base_velocity, base_acceleration = _phase_targets(s, T, q0, dq, *self._base)
        base = FrameReference(base_R, np.zeros(3), base_velocity, base_acceleration)
        swings = {}
        sig, dsig, ddsig, beta, dbeta, ddbeta = profile.tolist()
        for name, (R0, p0, dp, lift, w, axis) in self._swings.items():
            velocity, acceleration = np.empty(6), np.empty(6)
            velocity[:3], velocity[3:] = dp * dsig + dbeta * lift, axis * dsig
            acceleration[:3], acceleration[3:] = dp * ddsig + ddbeta * lift, axis * ddsig
            swings[name] = FrameReference(R0 @ exp3(sig * w), p0 + dp * sig + beta * lift, velocity, acceleration)
        return Reference(k, c, cd, cdd, ld, posture[0], posture[1], posture[2], base, swings, self.contacts[k], self._anchors)


def base_rotation(q: np.ndarray) -> np.ndarray:
    """The free-flyer's rotation, Shape (3, 3), from q (Pinocchio's quaternion x y z w at q[3:7])."""
    return quaternion_rotation(np.ascontiguousarray(q[3:7], dtype=np.float64))
