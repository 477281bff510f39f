"""Disturbances of a closed-loop run, as data: pushes, model errors, sensor noise, a measurement delay.

A `Disturbances` value says what the simulated world does differently from what the controller
believes; both simulators take one (`simulate(..., disturbances=...)`,
`simulate_mujoco(..., disturbances=...)`) and nothing else changes:

- **pushes** (`Push`): a force on a link, world frame, at the link frame's origin, for a while.
  The welded simulator adds Jᵀ F to the generalised forces (J the point's linear Jacobian); MuJoCo
  gets the same force at the same point (`mj_applyFT` into `qfrc_applied`).
- **model error** (`ModelError`): the *simulated* robot's masses, inertias and CoM differ from
  the controller's model. The controller keeps the nominal `Robot`; the simulator uses
  `perturbed_robot` (welded) or scales MuJoCo's bodies the same way (`perturb_mujoco`).
- **sensor noise** and a **delay** (`Sensing`): the controller sees the state of `delay` seconds
  ago, with Gaussian noise on every coordinate of the tangent space (q ⊕ n_q, v + n_v), seeded.

`Disturbances()` is no disturbance at all: both simulators then run exactly as without one.
"""

from __future__ import annotations

import copy
from collections import deque
from dataclasses import dataclass, field

import numpy as np

from mcwcm.exceptions import InvalidArgument
from mcwcm.robots.configuration import joint_position_limits, joint_positions, set_joint_positions
from mcwcm.validation import positive_number, real_array, tolerance

from .log import DT

#: A delay within this many control periods of a whole number counts as that number (seconds
#: given as decimals are not exact multiples of 1 ms in binary).
DELAY_TOL = 1e-6


@dataclass(frozen=True)
class Push:
    """A constant force on a link for a while.

    Attributes:
        time: When it starts, seconds.
        force: Shape (3,), newtons, world frame, acting at the link frame's origin.
        duration: Seconds (> 0).
        body: The link (a URDF link name: a Pinocchio BODY frame, a MuJoCo body); None: the
            robot's root link, its pelvis (`Robot.root_link`).
    """

    time: float
    force: tuple
    duration: float
    body: str | None = None

    def __post_init__(self) -> None:
        tolerance(self.time, "push.time", InvalidArgument)
        object.__setattr__(self, "force", tuple(float(x) for x in real_array(self.force, (3,), "push.force", InvalidArgument)))
        positive_number(self.duration, "push.duration", InvalidArgument)
        if self.body is not None and (not isinstance(self.body, str) or not self.body):
            raise InvalidArgument(f"push.body must be a link name, got {self.body!r}")

    def active(self, t: float) -> bool:
        """Whether the push acts during the step that starts at t (seconds)."""
        return self.time <= t < self.time + self.duration

    @property
    def impulse(self) -> float:
        """|F| × duration, N s."""
        return float(np.linalg.norm(self.force)) * self.duration


@dataclass(frozen=True)
class ModelError:
    """How the simulated robot differs from the controller's model.

    Attributes:
        mass_scale: Every link's mass × this (> 0); the links' CoMs stay, so the robot's does.
        inertia_scale: Every link's rotational inertia about its CoM × this, on top of the mass
            scale (> 0; 1: the inertia scales with the mass, as for a uniformly denser body).
        com_offset: Shape (3,), metres, the root link's frame: the whole robot's CoM moves by
            this, by moving the root link's own CoM by com_offset × M / m_root.
    """

    mass_scale: float = 1.0
    inertia_scale: float = 1.0
    com_offset: tuple = (0.0, 0.0, 0.0)

    def __post_init__(self) -> None:
        positive_number(self.mass_scale, "mass_scale", InvalidArgument)
        positive_number(self.inertia_scale, "inertia_scale", InvalidArgument)
        object.__setattr__(self, "com_offset", tuple(float(x) for x in real_array(self.com_offset, (3,), "com_offset", InvalidArgument)))

    @property
    def none(self) -> bool:
        """The simulated robot is the controller's."""
        return self.mass_scale == 1.0 and self.inertia_scale == 1.0 and not any(self.com_offset)


@dataclass(frozen=True)
class Sensing:
    """What the controller measures: the state `delay` seconds old, with Gaussian noise.

    Attributes:
        sigma_q: Standard deviation of the configuration's noise, per tangent coordinate (rad for
            joints and the base's orientation, m for the base's position).
        sigma_v: ... of the velocity's, rad/s (m/s for the base's linear velocity).
        delay: Seconds; a whole number of control periods (`log.DT`).
        seed: The noise generator's seed.
    """

    sigma_q: float = 0.0
    sigma_v: float = 0.0
    delay: float = 0.0
    seed: int = 0

    def __post_init__(self) -> None:
        tolerance(self.sigma_q, "noise sigma_q", InvalidArgument)
        tolerance(self.sigma_v, "noise sigma_v", InvalidArgument)
        tolerance(self.delay, "delay", InvalidArgument)
        steps = self.delay / DT
        if abs(steps - round(steps)) > DELAY_TOL:
            raise InvalidArgument(f"delay must be a whole number of control periods ({DT} s), got {self.delay} s")

    @property
    def exact(self) -> bool:
        """The controller sees the true state."""
        return self.sigma_q == 0.0 and self.sigma_v == 0.0 and self.delay == 0.0


@dataclass(frozen=True)
class Disturbances:
    """Everything a run's world does that the controller does not know (see the module docstring)."""

    pushes: tuple = ()
    model: ModelError = field(default_factory=ModelError)
    sensing: Sensing = field(default_factory=Sensing)

    def __post_init__(self) -> None:
        pushes = tuple(self.pushes)
        if not all(isinstance(p, Push) for p in pushes):
            raise InvalidArgument("Disturbances.pushes must hold Push values")
        object.__setattr__(self, "pushes", pushes)

    @property
    def none(self) -> bool:
        """Nothing is disturbed."""
        return not self.pushes and self.model.none and self.sensing.exact

    def active_pushes(self, t: float) -> list[Push]:
        """The pushes acting in the step starting at t."""
        return [p for p in self.pushes if p.active(t)]


NO_DISTURBANCES = Disturbances()


def disturbances_json(d: Disturbances) -> dict:
    """A `Disturbances` as plain data (a run's report names what it was run under)."""
    return {"pushes": [{"time": p.time, "force": list(p.force), "duration": p.duration, "body": p.body} for p in d.pushes],
            "mass_scale": d.model.mass_scale, "inertia_scale": d.model.inertia_scale, "com_offset": list(d.model.com_offset),
            "sigma_q": d.sensing.sigma_q, "sigma_v": d.sensing.sigma_v, "delay": d.sensing.delay}


def perturbed_robot(robot, error: ModelError):
    """The simulated robot: a copy of `robot` with its own Pinocchio model, changed by `error`.

    Frames, surfaces and names are the controller's (the same indices); only the inertias differ.
    The controller's robot is not touched. With no error, `robot` itself.
    """
    import pinocchio as pin

    if error.none:
        return robot
    sim = copy.copy(robot)
    model = pin.Model(robot.model)
    s, r = error.mass_scale, error.inertia_scale
    for j in range(1, model.njoints):
        inertia = model.inertias[j]
        model.inertias[j] = pin.Inertia(inertia.mass * s, inertia.lever.copy(), inertia.inertia * (s * r))
    if any(error.com_offset):
        root = model.inertias[1]
        total = sum(model.inertias[j].mass for j in range(1, model.njoints))
        lever = root.lever + np.asarray(error.com_offset) * total / root.mass
        inertia = root.inertia  # about the root's CoM: unchanged, the mass is only moved
        model.inertias[1] = pin.Inertia(root.mass, lever, inertia)
    sim.model = model
    sim.data = model.createData()
    sim.mass = float(pin.computeTotalMass(model))
    sim.weight = sim.mass * robot.weight / robot.mass
    sim._frame_ids = dict(robot._frame_ids)
    return sim


def perturb_mujoco(model, error: ModelError, root_body: int = 1) -> None:
    """Scale a compiled `mujoco.MjModel`'s bodies in place as `error` says (as `perturbed_robot`).

    `root_body`: the id of the robot's root body (the first under the world). MuJoCo's constants
    derived from the masses (subtree masses, the solver's inverse weights) are recomputed
    (`mj_setConst`): without that the subtree CoM divides by the old masses.
    """
    import mujoco

    if error.none:
        return
    s, r = error.mass_scale, error.inertia_scale
    model.body_mass[1:] *= s
    model.body_inertia[1:] *= s * r
    if any(error.com_offset):
        total = float(model.body_mass[1:].sum())
        model.body_ipos[root_body] += np.asarray(error.com_offset) * total / model.body_mass[root_body]
    mujoco.mj_setConst(model, mujoco.MjData(model))


def push_link(robot, push: Push) -> str:
    """The link `push` acts on: the one it names, or the robot's root link."""
    return robot.root_link if push.body is None else push.body


def push_generalised_force(robot, data, q: np.ndarray, push: Push) -> np.ndarray:
    """Jᵀ F, Shape (nv,): the push's force at its link's origin as generalised forces.

    `data` is a Pinocchio Data of `robot.model`; J is the point's linear Jacobian, world axes.
    """
    import pinocchio as pin

    fid = robot.frame_id(push_link(robot, push))
    J = pin.computeFrameJacobian(robot.model, data, q, fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
    return J[:3].T @ np.asarray(push.force)


class StateFeed:
    """What the controller measures each step (`Sensing`): a delay line and seeded noise.

    Args:
        model: The Pinocchio model (for q ⊕ n_q).
        sensing: The `Sensing`.
        dt: The control period, seconds.

    Raises:
        InvalidArgument: The delay is not a whole number of control periods.
    """

    def __init__(self, model, sensing: Sensing, dt: float) -> None:
        steps = sensing.delay / dt
        if abs(steps - round(steps)) > DELAY_TOL:
            raise InvalidArgument(f"delay must be a whole number of control periods ({dt} s), got {sensing.delay} s")
        self.model, self.sensing, self.steps = model, sensing, round(steps)
        import pinocchio as pin

        self._integrate = pin.integrate  # looked up once, not every tick
        self._rng = np.random.default_rng(sensing.seed)
        self._line: deque = deque(maxlen=self.steps + 1)

    @property
    def exact(self) -> bool:
        """The controller sees the true state."""
        return self.sensing.exact

    def __call__(self, q: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The measured (q, v) for this step's true state (the oldest kept, noised)."""
        if self.sensing.exact:
            return q, v
        self._line.append((q.copy(), v.copy()))
        q_seen, v_seen = self._line[0]
        sq, sv = self.sensing.sigma_q, self.sensing.sigma_v
        if sq:
            q_seen = self._integrate(self.model, q_seen, self._rng.normal(0.0, sq, self.model.nv))
            # the joint angles stay within their limits: the encoders do not read beyond them
            set_joint_positions(q_seen, np.clip(joint_positions(q_seen), *joint_position_limits(self.model)))
        if sv:
            v_seen = v_seen + self._rng.normal(0.0, sv, self.model.nv)
        return q_seen, v_seen
