"""The simulators as values: what a closed loop runs in, and the one Protocol both share.

A simulator is chosen by a value, never by a name: `Welded()` (Pinocchio's constrained dynamics,
every contact held rigidly: nothing slips) or `MuJoCo()` (MuJoCo's own soft contacts and friction:
a foot can slip, the robot can fall), each with its own settings, so an option one simulator does
not have cannot be given to it. Both run a `LoopSetup` (the robot, the controller and what it
tracks) over a `SimulationSpan` (how long, from where, under which disturbances) and return a
`SimulationLog`. Strings name them only in files and on the command line (`by_name`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Protocol, runtime_checkable

from mcwcm.exceptions import InvalidArgument

from .disturbances import NO_DISTURBANCES, Disturbances
from .log import SimulationLog
from .mujoco_model import FrictionCone

#: Consecutive failed QP ticks after which a run stops (0.3 s at 1 kHz). A failed tick brakes and
#: keeps its contacts, so the run goes on while the next tick may recover. A push the controller
#: does not know about can keep its QP infeasible for as long as it acts: with 1250 N for 0.1 s in
#: the wall top's second phase (welded) the QP failed 127 ticks in a row, from 21 ms into the push
#: to 48 ms after it, and then tracked again; the 0.1 s this was once stopped that run. Three
#: times the sweep's push leaves the recovery room and still ends a controller that has given up.
MAX_FAILED_TICKS = 300


@dataclass(frozen=True, eq=False)
class LoopSetup:
    """What a closed loop simulates: the robot, its controller, and the motion it follows.

    Attributes:
        robot: The `Robot` (the controller's model; a model error is the span's).
        controller: Anything with ``tick(t, q, v) -> Command`` and ``torques`` true
            (`WholeBodyController`, `TSIDController`).
        reference: The `MotionReference` (its stances, plan and contact surfaces per phase).
        contact_sets: Per phase, the `ContactSet` of its contacts (true μ).
        scene: The `Scene` the robot stands in (MuJoCo builds its blocks; welded ignores it).
        wcms: Per phase, its WCM, for the logged margin of the commanded wrench (None: not logged).
        phase_names: Per phase, its name (None: its index).
    """

    robot: object
    controller: object
    reference: object
    contact_sets: list
    scene: object = None
    wcms: list | None = None
    phase_names: list | None = None


@dataclass(frozen=True, eq=False)
class SimulationSpan:
    """How long a run lasts, where it starts, and what disturbs it.

    Attributes:
        duration: Seconds from t = 0 to the end (None: the whole plan).
        start: None (the first stance at rest, t = 0), or (t, q, v) in Pinocchio's coordinates: the
            run starts from this state at this time (a sweep restarts a logged run at a phase's
            start; the controller enters that phase there, as it would have).
        disturbances: What the simulated world does that the controller does not know.
        max_failed_ticks: The run stops after this many consecutive failed QP ticks.
    """

    duration: float | None = None
    start: tuple | None = None
    disturbances: Disturbances = field(default_factory=lambda: NO_DISTURBANCES)
    max_failed_ticks: int = MAX_FAILED_TICKS

    def __post_init__(self) -> None:
        if self.duration is not None and not (isinstance(self.duration, (int, float)) and self.duration > 0):
            raise InvalidArgument(f"duration must be None or seconds > 0, got {self.duration!r}")
        if not isinstance(self.disturbances, Disturbances):
            raise InvalidArgument(f"disturbances must be a Disturbances, got {type(self.disturbances).__name__}")
        if not (isinstance(self.max_failed_ticks, int) and self.max_failed_ticks >= 1):
            raise InvalidArgument(f"max_failed_ticks must be a whole number >= 1, got {self.max_failed_ticks!r}")


@runtime_checkable
class Simulator(Protocol):
    """What every simulator offers: a name for reports, whether its motors saturate, and a run."""

    @property
    def name(self) -> str:
        """How reports and files name it (``"pinocchio"``, ``"mujoco"``)."""
        ...

    @property
    def can_slip(self) -> bool:
        """Whether contacts can slip or lift off in it (False: held rigidly, welded)."""
        ...

    motor_limits: bool

    def simulate(self, loop: LoopSetup, span: SimulationSpan, progress=None) -> SimulationLog:
        """Run `loop` over `span`; `progress` is called with the fraction done (None: silent)."""
        ...


@dataclass(frozen=True)
class Welded:
    """Pinocchio's constrained forward dynamics at 1 kHz, each contact a rigid weld (`welded.simulate`).

    Attributes:
        motor_limits: The simulated motors saturate at the URDF's effort limits (the controller
            is not told).
    """

    motor_limits: bool = False

    def __post_init__(self) -> None:
        _flag(self.motor_limits, "motor_limits")

    @property
    def name(self) -> str:
        """``"pinocchio"``."""
        return "pinocchio"

    @property
    def can_slip(self) -> bool:
        """False: welded contacts hold any wrench (its cone is checked, not enforced)."""
        return False

    def simulate(self, loop: LoopSetup, span: SimulationSpan, progress=None) -> SimulationLog:
        """The welded run (`welded.simulate`)."""
        from .welded import simulate

        return simulate(loop, span, progress, self.motor_limits)


#: `MuJoCo.friction_scale` bounds: below a hundredth nothing can stand, above 100 friction is
#: a weld by another name; both are typing mistakes more than experiments.
FRICTION_SCALE_RANGE = (0.01, 100.0)


@dataclass(frozen=True)
class MuJoCo:
    """MuJoCo's own soft contacts and Coulomb friction (`mujoco_sim.simulate_mujoco`).

    Attributes:
        cone: MuJoCo's friction cone (`FrictionCone`; elliptic, the exact Coulomb cone, by default).
        friction_scale: The scene's μ in MuJoCo times this (the controller keeps the true μ).
        motor_limits: The simulated motors saturate at the URDF's effort limits.
    """

    cone: FrictionCone = FrictionCone.ELLIPTIC
    friction_scale: float = 1.0
    motor_limits: bool = False

    def __post_init__(self) -> None:
        if not isinstance(self.cone, FrictionCone):
            raise InvalidArgument(f"cone must be a FrictionCone ({', '.join(c.value for c in FrictionCone)}), got {self.cone!r}")
        low, high = FRICTION_SCALE_RANGE
        x = self.friction_scale
        if isinstance(x, bool) or not isinstance(x, (int, float)) or not math.isfinite(x) or not low <= x <= high:
            raise InvalidArgument(f"friction_scale must be a number from {low:g} to {high:g}, got {x!r}")
        _flag(self.motor_limits, "motor_limits")

    @property
    def name(self) -> str:
        """``"mujoco"``."""
        return "mujoco"

    @property
    def can_slip(self) -> bool:
        """True: MuJoCo's contacts slip, lift off and let the robot fall."""
        return True

    def simulate(self, loop: LoopSetup, span: SimulationSpan, progress=None) -> SimulationLog:
        """The MuJoCo run (`mujoco_sim.simulate_mujoco`)."""
        from .mujoco_sim import simulate_mujoco

        return simulate_mujoco(loop, span, progress, self)


#: The simulators by the name files and the command line use.
SIMULATORS = {"pinocchio": Welded, "mujoco": MuJoCo}


def by_name(name: str, **settings) -> Welded | MuJoCo:
    """The simulator a file or the command line names (``"pinocchio"`` or ``"mujoco"``), with its settings.

    Raises:
        InvalidArgument: An unknown name, or a setting that simulator does not have.
    """
    kind = SIMULATORS.get(name)
    if kind is None:
        raise InvalidArgument(f"simulator must be one of {list(SIMULATORS)}, got {name!r}")
    allowed = set(kind.__dataclass_fields__)
    extra = sorted(set(settings) - allowed)
    if extra:
        raise InvalidArgument(f"simulator {name!r} has no setting {extra[0]!r} (its settings: {', '.join(sorted(allowed))})")
    return kind(**settings)


def _flag(value: object, what: str) -> None:
    if not isinstance(value, bool):
        raise InvalidArgument(f"{what} must be true or false, got {value!r}")
