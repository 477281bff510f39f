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
from dataclasses import dataclass
from typing import Protocol, runtime_checkable

from mcwcm.exceptions import InvalidArgument

from .log import SimulationLog
from .loop import LoopSetup, SimulationSpan
from .mujoco_model import FrictionCone

__all__ = ["FRICTION_SCALE_RANGE", "SIMULATORS", "LoopSetup", "MuJoCo", "SimulationSpan", "Simulator", "Welded", "by_name"]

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
