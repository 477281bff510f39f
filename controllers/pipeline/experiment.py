"""One closed-loop experiment as one frozen, validated value: `Experiment`.

An experiment says everything a run depends on — the scenario (a `Scenario` value, resolved once),
the robot, the controller (`Tracking`, `MPC` or `TSIDPeer`, each with its contact model), the
simulator (`Welded` or `MuJoCo`, each with its settings), the reference (`ReferenceMode`), the
disturbances and the seconds per phase — and nothing else. It is checked when it is built (one
error naming the field), it pickles (a Dask sweep ships it to its workers as it is), and it reads
from and writes to YAML or JSON (`experiment_file`), so a run can be a file::

    from mcwcm.controllers.pipeline import MPC, Experiment, MuJoCo
    from mcwcm.robots.scenarios import scenario

    result = Experiment(scenario("wall-top"), controller=MPC(), simulator=MuJoCo()).run()
    print(result.completed, [p.slip_max_mm for p in result.phases])

`run()` plans the scenario, rehearses it when asked, simulates and returns an `ExperimentResult`;
`prepare()` does the first two once, for callers that run many variants of one motion (a sweep).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from mcwcm.exceptions import InvalidArgument
from mcwcm.robots.robots import robot_names
from mcwcm.robots.scenarios import Scenario

from ..simulation.disturbances import NO_DISTURBANCES, Disturbances
from ..simulation.simulator import MuJoCo, SimulationSpan, Simulator, Welded
from .closed_loop import ReferenceMode
from .controller_spec import MPC, Tracking, TSIDPeer
from .experiment_data import experiment_json
from .experiment_result import ExperimentResult

#: Seconds per phase where the scenario gives none: at 1 s and 2 s the arms cannot carry the
#: hands to their targets within their velocity limits, the rehearsed limbs land centimetres
#: short, and MuJoCo's runs stop at the first contact switch (measured on both scenarios).
PHASE_DURATION = 3.0
#: `Experiment.phase_duration` bounds, seconds: below 0.2 s a phase asks accelerations no motor
#: makes; above 20 s a run of six phases takes minutes of simulation for nothing new.
PHASE_DURATION_RANGE = (0.2, 20.0)
#: Planner knots per phase: 2 is the least that has an interval, and past 100 a plan of six
#: phases takes minutes for a trajectory no smoother than the controller can follow.
KNOTS_RANGE = (2, 100)


@dataclass(frozen=True, eq=False)
class Prepared:
    """What every run of one experiment's motion shares: its planning problem, plan and rehearsal.

    Attributes:
        problem: The `PlanningProblem` (stances, contact sets, WCMs, scene).
        plan: The CoM `Plan`.
        rehearsed: (`RehearsedReference`, `Rehearsal`), or None for the direct reference.
    """

    problem: object
    plan: object
    rehearsed: tuple | None = None


@dataclass(frozen=True)
class Experiment:
    """One closed-loop run, described (see the module docstring).

    Attributes:
        scenario: The `Scenario` (`mcwcm.robots.scenarios.scenario(name_or_file)` makes one).
        robot: The robot's name (`mcwcm.robots.robots.robot_names`); None (the default): the one
            the scenario is for (a scenario file's ``robot:``), set on construction.
        controller: `Tracking()`, `MPC()` or `TSIDPeer()`, with its contact model and settings.
        simulator: `Welded()` or `MuJoCo()`, with its settings.
        reference: `ReferenceMode.REHEARSED` (the motion rehearsed out of the scene first) or
            `ReferenceMode.DIRECT` (the plan with interpolated posture and straight swings).
        disturbances: What the simulated world does that the controller does not know.
        phase_duration: Seconds per phase where the scenario gives none (`PHASE_DURATION_RANGE`).
        knots: The planner's intervals per phase (`KNOTS_RANGE`).
    """

    scenario: Scenario
    robot: str | None = None
    controller: Tracking | MPC | TSIDPeer = field(default_factory=Tracking)
    simulator: Welded | MuJoCo = field(default_factory=Welded)
    reference: ReferenceMode = ReferenceMode.REHEARSED
    disturbances: Disturbances = NO_DISTURBANCES
    phase_duration: float = PHASE_DURATION
    knots: int = 20

    def __post_init__(self) -> None:
        if not isinstance(self.scenario, Scenario):
            raise InvalidArgument(f"experiment.scenario must be a Scenario (mcwcm.robots.scenarios.scenario(name or file)), "
                                  f"got {self.scenario!r}")
        if self.robot is None:
            object.__setattr__(self, "robot", self.scenario.robot)
        if self.robot not in robot_names():
            raise InvalidArgument(f"experiment.robot must be one of {list(robot_names())}, got {self.robot!r}")
        if not isinstance(self.controller, (Tracking, MPC, TSIDPeer)):
            raise InvalidArgument(f"experiment.controller must be Tracking(), MPC() or TSIDPeer(), got {self.controller!r}")
        if not isinstance(self.simulator, Simulator):
            raise InvalidArgument(f"experiment.simulator must be Welded() or MuJoCo(), got {self.simulator!r}")
        if not isinstance(self.reference, ReferenceMode):
            raise InvalidArgument(f"experiment.reference must be a ReferenceMode ({', '.join(r.value for r in ReferenceMode)}), "
                                  f"got {self.reference!r}")
        if not isinstance(self.disturbances, Disturbances):
            raise InvalidArgument(f"experiment.disturbances must be a Disturbances, got {self.disturbances!r}")
        low, high = PHASE_DURATION_RANGE
        d = self.phase_duration
        if isinstance(d, bool) or not isinstance(d, (int, float)) or not math.isfinite(d) or not low <= d <= high:
            raise InvalidArgument(f"experiment.phase_duration must be {low:g} to {high:g} s, got {d!r}")
        low, high = KNOTS_RANGE
        if isinstance(self.knots, bool) or not isinstance(self.knots, int) or not low <= self.knots <= high:
            raise InvalidArgument(f"experiment.knots must be a whole number from {low} to {high}, got {self.knots!r}")

    def prepare(self, log=None, with_visuals: bool = False) -> Prepared:
        """The scenario's stances and plan, and its rehearsal when the reference is rehearsed.

        Args:
            log: Called with progress lines (None: silent).
            with_visuals: Load the robot's visual meshes (for a replay page).
        """
        from .closed_loop import prepare, rehearsed_reference

        problem, plan = prepare(self.scenario, self.knots, log, with_visuals, self.phase_duration, self.robot)
        rehearsed = rehearsed_reference(problem, plan, log) if self.reference is ReferenceMode.REHEARSED else None
        return Prepared(problem, plan, rehearsed)

    def run(self, prepared: Prepared | None = None, start=None, until: float | None = None, progress=None,
            log=None) -> ExperimentResult:
        """Plan (unless `prepared`), simulate, and say what happened.

        Args:
            prepared: This experiment's `prepare()` (None: prepared here).
            start: None (the first stance at rest), or (t, q, v): the run starts from this state.
            until: Simulate up to this time, seconds (None: the whole plan).
            progress: Called with the simulation's fraction done.
            log: Called with progress lines.
        """
        from .closed_loop import run_closed_loop

        prepared = prepared or self.prepare(log)
        run = run_closed_loop(prepared.problem, prepared.plan, self.controller, self.simulator, self.reference,
                              SimulationSpan(until, start, self.disturbances), progress, log, prepared.rehearsed)
        return ExperimentResult.of(self, run)

    def to_json(self) -> dict:
        """The experiment as plain data: what `experiment_file.save_experiment` writes (`experiment_data`)."""
        return experiment_json(self)
