"""The whole-body controller's tasks as linear rows in q̈, and the joint limits as bounds on q̈.

A task is A q̈ = b with a weight: the cost is Σ weight |A q̈ - b|². Each b is a reference
acceleration plus PD feedback on the measured state (`TaskSettings` holds the gains):
- ``com``: (1/m)(A_g,lin q̈ + Ȧ_g,lin v) = c̈* + Kp (c* - c) + Kd (ċ* - ċ), m s⁻²;
- ``angular_momentum``: (1/m)(A_g,ang q̈ + Ȧ_g,ang v) = (L̇* - K L)/m (damping), m² s⁻²;
- ``posture``: q̈_j = q̈*_j + Kp (q*_j - q_j) + Kd (q̇*_j - q̇_j), rad s⁻²;
- ``base``: the base's angular acceleration, world axes, toward its orientation target, rad s⁻²;
- ``swing``: a swinging surface's linear and angular acceleration toward its trajectory.
A task named in `TaskSettings.strict` becomes an equality constraint instead (first priority).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .motion_reference import FrameReference, Reference

TASKS = ("com", "angular_momentum", "posture", "base", "swing")
#: Joint accelerations are not in the URDF; this bound (rad s⁻²) is well above what the plans ask
#: of any joint and keeps a bad tick from commanding a jump.
ACCELERATION_LIMIT = 60.0
#: A joint brakes to its position limit within this horizon, seconds.
POSITION_LIMIT_HORIZON = 0.05
#: ... and to its velocity limit within this one.
VELOCITY_LIMIT_HORIZON = 0.01


@dataclass(frozen=True)
class TaskSettings:
    """Gains (Kp s⁻², Kd s⁻¹), weights and priorities of the tasks.

    Attributes:
        com_gains, posture_gains, base_gains, swing_gains: (Kp, Kd).
        angular_momentum_gain: K, s⁻¹.
        weights: Task name -> weight (per unit of its squared residual).
        regularization: Weight of |q̈|² (and, in the force-variable controller, of the forces
            in units of the robot's weight): keeps the QP strictly convex.
        strict: Names of tasks held exactly, as equality constraints.
    """

    com_gains: tuple[float, float] = (100.0, 20.0)
    angular_momentum_gain: float = 10.0
    posture_gains: tuple[float, float] = (25.0, 10.0)
    base_gains: tuple[float, float] = (100.0, 20.0)
    swing_gains: tuple[float, float] = (400.0, 40.0)
    weights: tuple = (("com", 100.0), ("angular_momentum", 1.0), ("posture", 0.01), ("base", 1.0), ("swing", 10.0))
    regularization: float = 1e-6
    strict: tuple = ()

    def weight(self, task: str) -> float:
        """The weight of a task."""
        return dict(self.weights)[task]


@dataclass(frozen=True, eq=False)
class Task:
    """One task's rows, A q̈[cols] = b (the other columns of q̈ do not enter).

    Attributes:
        name: One of `TASKS`.
        cols: The slice of q̈ it acts on.
        A: Shape (r, len(cols)), or None for the identity.
        b: Shape (r,).
    """

    name: str
    cols: slice
    A: np.ndarray | None
    b: np.ndarray

    def matrix(self, nv: int) -> np.ndarray:
        """A on all of q̈, Shape (r, nv)."""
        out = np.zeros((self.b.shape[0], nv))
        out[:, self.cols] = np.eye(self.b.shape[0]) if self.A is None else self.A
        return out


def task_rows(terms, ref: Reference, mass: float, s: TaskSettings) -> list[Task]:
    """Every task's rows for this tick."""
    nv = terms.v.shape[0]
    every = slice(0, nv)
    Ag, drift = terms.centroidal_map, terms.centroidal_drift
    kp, kd = s.com_gains
    com_b = ref.com_acceleration + kp * (ref.com - terms.com) + kd * (ref.com_velocity - terms.com_velocity)
    rows = [Task("com", every, Ag[:3] / mass, com_b - drift[:3] / mass),
            Task("angular_momentum", every, Ag[3:] / mass,
                 (ref.angular_momentum_rate - s.angular_momentum_gain * terms.momentum[3:] - drift[3:]) / mass)]
    kp, kd = s.posture_gains
    q, v = terms.q[7:], terms.v[6:]
    rows.append(Task("posture", slice(6, nv), None,
                     ref.posture_acceleration + kp * (ref.posture - q) + kd * (ref.posture_velocity - v)))
    # the base's world angular acceleration is R q̈[3:6] (ω = R v[3:6], and Ṙ v[3:6] = R (ω_b x ω_b) = 0)
    R = terms.base_rotation
    rows.append(Task("base", slice(3, 6), R, _orientation_feedback(ref.base, R, R @ terms.base_angular_velocity, s.base_gains)))
    for name, fr in ref.swings.items():
        Rf, pf = terms.placements[name]
        J, a0 = terms.jacobians[name], terms.drifts[name]
        vel = J @ terms.v
        kp, kd = s.swing_gains
        lin = fr.acceleration[:3] + kp * (fr.position - pf) + kd * (fr.velocity[:3] - vel[:3])
        ang = _orientation_feedback(fr, Rf, vel[3:], s.swing_gains)
        rows.append(Task("swing", every, J, np.concatenate([lin, ang]) - a0))
    return rows


def _orientation_feedback(fr: FrameReference, R: np.ndarray, omega: np.ndarray, gains) -> np.ndarray:
    import pinocchio as pin

    kp, kd = gains
    return fr.acceleration[3:] + kp * (R @ pin.log3(R.T @ fr.rotation)) + kd * (fr.velocity[3:] - omega)


class JointLimits:
    """The robot's joint limits, read from the model once: position (rad), velocity (rad/s).

    Args:
        robot: The robot (its first 7 q and 6 v coordinates are the free-flyer).
    """

    def __init__(self, robot) -> None:
        m = robot.model
        self.lower, self.upper = np.array(m.lowerPositionLimit[7:]), np.array(m.upperPositionLimit[7:])
        self.velocity = np.array(m.velocityLimit[6:])
        self.acceleration = np.full(self.velocity.shape, ACCELERATION_LIMIT)

    def acceleration_bounds(self, q: np.ndarray, v: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper bounds on the joints' q̈, Shape (nv - 6,) each, rad s⁻².

        The tightest of: reaching the position limit at rest within POSITION_LIMIT_HORIZON, the
        velocity limit within max(dt, VELOCITY_LIMIT_HORIZON), and ±ACCELERATION_LIMIT. Where a
        joint is already beyond what its bounds allow (lower > upper), the lower bound is lowered
        to the upper: braking wins, and the QP stays feasible.
        """
        T, Tv = POSITION_LIMIT_HORIZON, max(dt, VELOCITY_LIMIT_HORIZON)
        qj, vj = q[7:], v[6:]
        upper = np.minimum(np.minimum(2 * (self.upper - qj - vj * T) / T**2, (self.velocity - vj) / Tv), self.acceleration)
        lower = np.maximum(np.maximum(2 * (self.lower - qj - vj * T) / T**2, (-self.velocity - vj) / Tv), -self.acceleration)
        return np.minimum(lower, upper), upper
