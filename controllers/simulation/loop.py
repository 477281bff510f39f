"""What a closed loop simulates and over what span: the values both simulators run.

A module of its own below the simulators' runs (`welded`, `mujoco_sim`) and the values that
choose one (`simulator`), so that the imports go one way.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from mcwcm.exceptions import InvalidArgument

from .disturbances import NO_DISTURBANCES, Disturbances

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
