"""What an experiment did: `ExperimentResult`, per phase and overall, typed; `to_json()` at the edges.

A user reads `completed`, `fell`, `stopped` and, per phase (`PhaseOutcome`), the tracking error
against the tracked reference, how far the CoM went from the plan, the worst contact margin, the
slip (MuJoCo), the QP failures and the largest torque ratio. What the run cost is apart, in
`RunTimings`. The simulated run itself (`ClosedLoopRun`: the log, the controller, the plan) stays
on the result as `run` for plots and pages; `to_json()` leaves it out.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field

import numpy as np

from ..simulation.log import ARRIVAL_TOL


@dataclass(frozen=True)
class PhaseOutcome:
    """One phase of a run.

    Attributes:
        name: The phase's name.
        tracking_max_mm, tracking_rms_mm: |CoM - the tracked reference's CoM|, largest and RMS, mm.
        plan_deviation_max_mm: Largest |CoM - the plan's CoM|, mm.
        contact_margin_min: Worst cone margin of the simulated contact wrenches, in units of the
            weight (None: no contact logged).
        slip_max_mm: Largest tangential drift of a contact surface in contact, mm (None: welded).
        graze_max: Largest push of another link on the scene, units of the weight (None: welded).
        qp_failures: Ticks whose QP failed.
        torque_ratio_max: Largest |τ_i| / τ_i,max, and torque_joint: the joint it was at.
    """

    name: str
    tracking_max_mm: float
    tracking_rms_mm: float
    plan_deviation_max_mm: float
    contact_margin_min: float | None
    slip_max_mm: float | None
    graze_max: float | None
    qp_failures: int
    torque_ratio_max: float
    torque_joint: str


@dataclass(frozen=True)
class MPCTimings:
    """The MPC's re-plans: median and 95th percentile solve time (ms), how many, how many failed."""

    median: float
    p95: float
    replans: int
    failed: int


@dataclass(frozen=True)
class RunTimings:
    """What a run cost on this machine (measured, not results).

    Attributes:
        wall_s: Seconds the simulation took.
        tick_ms_median: The control tick's median, ms.
        real_time_factor: Simulated over wall seconds (None: nothing was simulated in no time).
        mpc: The MPC's solve times (None without an MPC).
    """

    wall_s: float
    tick_ms_median: float
    real_time_factor: float | None
    mpc: MPCTimings | None = None


@dataclass(frozen=True, eq=False)
class ExperimentResult:
    """What one experiment did (see the module docstring).

    Attributes:
        experiment: The `Experiment` run.
        completed: The run reached the plan's end (or `until`) without being stopped.
        fell: MuJoCo saw a fall (a link leaning on the scene, or the CoM 10 cm off the motion).
        stopped: None, or why and when the run was stopped.
        phases: Per phase run, its `PhaseOutcome`.
        planned_s, simulated_s: The plan's seconds and those simulated.
        phase_durations_s: Each phase's planned seconds.
        qp_failures: Failed ticks in all.
        violations: Steps whose surface wrench left its cone by more than the log's tolerance.
        softened_ticks: Ticks whose QP answer left a joint's bound on q̈ (`QPStep.softened`).
        rehearsal: None, or the rehearsal's CoM deviation, arrivals and softened ticks.
        timings: `RunTimings`.
        run: The `ClosedLoopRun` (log, controller, plan), for plots and pages.
        began: None, or where the run first left what its contacts allow (`SimulationLog.onset`:
            ``{"time", "phase", "phase_name", "reason"}``); a stopped run's `stopped` names it too.
        arrivals: Each contact the run made: ``{"time", "surface", "position_error_mm"}``, how far
            the surface was from where its stance puts it when the contact was taken.
    """

    experiment: object
    completed: bool
    fell: bool
    stopped: str | None
    phases: tuple[PhaseOutcome, ...]
    planned_s: float
    simulated_s: float
    phase_durations_s: tuple[float, ...]
    qp_failures: int
    violations: int
    softened_ticks: int
    rehearsal: dict | None
    timings: RunTimings
    run: object = field(default=None, repr=False)
    began: dict | None = None
    arrivals: tuple = ()

    @property
    def landed(self) -> bool:
        """Every contact was made within `ARRIVAL_TOL` of its target."""
        return all(a["position_error_mm"] <= 1e3 * ARRIVAL_TOL for a in self.arrivals)

    @property
    def mass_kg(self) -> float | None:
        """The robot's mass as the controller models it, kg; None without the run.

        The simulated robot's is this times the disturbances' mass scale.
        """
        return None if self.run is None else self.run.problem.robot.mass

    @classmethod
    def of(cls, experiment, run) -> ExperimentResult:
        """The result of `experiment`'s `ClosedLoopRun`."""
        log, plan = run.log, run.plan
        s = log.summary()
        deviation = _plan_deviation(log, plan)
        phases = tuple(PhaseOutcome(p["name"], 1e3 * p["tracking_error_max_m"], 1e3 * p["tracking_error_rms_m"], deviation[k],
                                    p["contact_margin_min"], None if p["slip_max_m"] is None else 1e3 * p["slip_max_m"],
                                    p["graze_max"], p["qp_failures"], p["torque_ratio_max"], p["torque_joint"])
                       for k, p in enumerate(s["phases"]))
        stopped = s["stopped"]
        mpc = getattr(run.controller, "mpc", None)
        mpc_timings = None
        if mpc is not None:
            solve = np.asarray(mpc.solve_s) * 1e3
            mpc_timings = MPCTimings(float(np.median(solve)), float(np.percentile(solve, 95)), len(solve), len(mpc.failures))
        rtf = s["duration_s"] / run.wall_s if run.wall_s > 0 else None
        onset = s["onset"]
        why = None
        if stopped is not None:
            why = f"at {stopped['time']:.3f} s: {stopped['reason']}"
            if onset is not None:
                why = (f"it began in phase {onset['phase_name']!r} at {onset['time']:.3f} s: {onset['reason']}; "
                       f"then {why}")
        return cls(experiment, stopped is None, s["fell"] is not None, why, phases,
                   float(plan.durations.sum()), s["duration_s"], tuple(plan.durations.tolist()), s["qp_failures"],
                   s["violations"], s["softened_ticks"], _rehearsal_summary(run.rehearsal),
                   RunTimings(run.wall_s, s["tick_ms_median"], rtf, mpc_timings), run, onset,
                   tuple({"time": a["time"], "surface": a["surface"], "position_error_mm": 1e3 * a["position_error"]}
                         for a in s["arrivals"]))

    @property
    def tracking_max_mm(self) -> float:
        """The largest tracking error of any phase, mm."""
        return max((p.tracking_max_mm for p in self.phases), default=0.0)

    @property
    def slip_max_mm(self) -> float | None:
        """The largest slip of any phase, mm (None: welded)."""
        slips = [p.slip_max_mm for p in self.phases if p.slip_max_mm is not None]
        return max(slips) if slips else None

    def to_json(self) -> dict:
        """Plain JSON data: the fields `mcwcm run --json` writes (DESIGN's names), and the experiment."""
        e = self.experiment
        out = {"scenario": e.scenario.name, "robot": {"name": e.robot, "mass_kg": self.mass_kg},
               "simulator": e.simulator.name, "controller": e.controller.name,
               "reference": e.reference.value, "motor_limits": e.simulator.motor_limits,
               "cone": getattr(getattr(e.simulator, "cone", None), "value", None),
               "completed": self.completed, "fell": self.fell, "stopped": self.stopped, "began": self.began,
               "arrivals": list(self.arrivals), "landed": self.landed, "arrival_tolerance_mm": 1e3 * ARRIVAL_TOL,
               "phases": [asdict(p) for p in self.phases], "phase_durations_s": list(self.phase_durations_s),
               "planned_s": self.planned_s, "simulated_s": self.simulated_s, "wall_s": self.timings.wall_s,
               "real_time_factor": self.timings.real_time_factor, "tick_ms_median": self.timings.tick_ms_median,
               "qp_failures": self.qp_failures, "violations": self.violations, "rehearsal": self.rehearsal,
               "softened_ticks": self.softened_ticks, "disturbances": _disturbances(e.disturbances),
               "experiment": e.to_json()}
        if self.timings.mpc is not None:
            out["mpc_formulation"] = e.controller.horizon_model.name
            out["mpc_solve_ms"] = asdict(self.timings.mpc)
        return out


def _disturbances(d) -> dict:
    from ..simulation.disturbances import disturbances_json

    return disturbances_json(d)


def _plan_deviation(log, plan) -> list[float]:
    """Per phase run, the largest |c - c_plan| of the simulated CoM, mm."""
    out = []
    for k in range(len(log.phase_names)):
        sel = np.flatnonzero(log.phase == k)
        if sel.size:
            out.append(1e3 * max(float(np.linalg.norm(log.com[i] - plan.sample(float(log.times[i]))[0])) for i in sel))
    return out


def _rehearsal_summary(rehearsal) -> dict | None:
    if rehearsal is None:
        return None
    return {"com_deviation_mm": [1e3 * d for d in rehearsal.com_deviation_m],
            "arrivals": [{"phase": a["phase"], "surface": a["surface"], "position_error_mm": 1e3 * a["position_error_m"],
                          "rotation_error_rad": a["rotation_error_rad"]} for a in rehearsal.arrivals],
            "softened_ticks": rehearsal.softened, "contacts_softened_ticks": rehearsal.contacts_softened}
