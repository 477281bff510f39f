"""Running a scenario: stances phase by phase, and each phase's contact set and WCM.

A scenario is a scene and a list of phases; a phase lists the placements that hold in it.
Phases are solved in order, each starting from the previous stance (and, if that fails, from the
robot's reference posture). A placement that carries on
into the next phase (same surface, same spot) keeps the heading it was given in the phase where
it was made, so a hand that stays put does not turn under inverse kinematics.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from mcwcm.contact_set import ContactSet
from mcwcm.exceptions import UnreachableStance
from mcwcm.margins import json_margin, on_edge, static_margin
from mcwcm.wcm import WCM

from .placement import Placement
from .robot import Robot
from .scene import Scene
from .stance import Stance, solve_stance


@dataclass(frozen=True)
class ScenarioPhase:
    """One contact phase of a scenario, as its author describes it: where the robot's surfaces go.

    The robot layer's phase type. Once its stance is solved, the planner's phase is a
    `mcwcm.phases.ContactPhase` (its duration and `ContactSet`, plain data of the core).

    Attributes:
        name: Shown in tables.
        placements: The contacts that hold in it.
        paper: The paper's figures for it (if any).
        posture: Joint angles (radians, by joint name) set before its IK starts: how the limbs
            that leave contact move away (a climber's legs tucked up while it hangs by its hands).
        com_target: Shape (2,) or None: where the IK should put the CoM in the x-y plane (a stance
            on the feet alone must have its CoM over them to stand).
        duration: Seconds the phase lasts in a plan, or None for the planner's default.
        limit_margin: How far inside its limits the stance keeps each joint, radians (None:
            `stance_problem.LIMIT_MARGIN`, strictly inside). More is room for the controller
            (the wall top asks 0.03: docs/robustness.md); a phase whose stance cannot keep it
            gets the least margin instead (`solve_stance`).
    """

    name: str
    placements: tuple[Placement, ...]
    paper: dict = dataclasses.field(default_factory=dict)
    posture: dict = dataclasses.field(default_factory=dict)
    com_target: tuple | None = None
    duration: float | None = None
    limit_margin: float | None = None

    @property
    def joint_margin(self) -> float:
        """`limit_margin`, or the stance solver's default."""
        from .stance_problem import LIMIT_MARGIN

        return LIMIT_MARGIN if self.limit_margin is None else self.limit_margin


@dataclass(frozen=True, eq=False)
class PhaseResult:
    """A phase solved and analysed.

    Attributes:
        phase: The phase.
        stance: Its stance (q, residuals).
        contact_set: Its contacts, where Pinocchio puts them (4-sided pyramids unless told).
        wcm: The WCM about the stance's CoM.

    What its steps cost is measured apart (`timing.phase_timings`).
    """

    phase: ScenarioPhase
    stance: Stance
    contact_set: ContactSet
    wcm: WCM

    @property
    def lp_skipped(self) -> bool:
        """True when the classification needed no LP (all contact normals parallel)."""
        return self.contact_set.force_cone().lp_skipped

    @property
    def static_margin(self) -> float:
        """Standing still's WCM margin at the stance's CoM, a fraction of the weight (`mcwcm.margins`; inf: no rows)."""
        return static_margin(self.wcm, self.stance.robot.mass)

    def to_json(self) -> dict:
        """The phase as plain JSON data (see `mcwcm scenario --json`); ``static_margin`` is None where W has no rows."""
        cs = self.contact_set
        return {
            "name": self.phase.name,
            "contacts": contacts_json(cs),
            "com": self.stance.com.tolist(),
            "mass": self.stance.robot.mass,
            "q": self.stance.q.tolist(),
            "residual": {"position_m": self.stance.position_residual, "rotation_rad": self.stance.rotation_residual,
                         "penetration_m": self.stance.penetration},
            "arbitrary_com_acceleration": cs.allows_arbitrary_com_acceleration(),
            "lp_skipped": self.lp_skipped,
            "rows": self.wcm.k,
            "static_margin": json_margin(self.static_margin),
            "on_edge": on_edge(self.static_margin),
            "W": self.wcm.W.tolist(),
            "paper": self.phase.paper,
        }


def contacts_json(contact_set: ContactSet) -> list[dict]:
    """Each contact as ``{"name", "position", "rotation", "mu", "sides"}`` (world frame, SI units)."""
    return [{"name": c.name, "position": c.position.tolist(), "rotation": c.rotation.tolist(), "mu": c.mu, "sides": c.sides}
            for c in contact_set]


def residual_text(record: dict) -> str:
    """A phase record's IK residual as ``position/rotation`` in mm and mrad, for the report tables."""
    r = record["residual"]
    return f"{1e3 * r['position_m']:.1e}/{1e3 * r['rotation_rad']:.1e}"


def ms_text(x: float | None) -> str:
    """A time in ms for the report tables (``-`` where it was not measured)."""
    return "-" if x is None else f"{x:.3f}"


def analyze_phase(phase: ScenarioPhase, stance: Stance, sides: int = 4, mu: float | None = None) -> PhaseResult:
    """The phase's contact set (m-sided pyramids, μ as the stance's targets give it unless `mu`) and its WCM about the CoM."""
    cs = ContactSet(stance.contacts(sides, mu))
    return PhaseResult(phase, stance, cs, cs.wcm(stance.com))


def solve_phases(robot: Robot, scene: Scene, phases: list[ScenarioPhase], q_start=None, max_iterations: int = 500) -> list[Stance]:
    """The stance of every phase, in order (see the module docstring on carried-over placements)."""
    return list(phase_stances(robot, scene, phases, q_start, max_iterations))


def phase_stances(robot: Robot, scene: Scene, phases: list[ScenarioPhase], q_start=None, max_iterations: int = 500):
    """`solve_phases` one phase at a time: yields each stance as it is solved.

    Raises:
        UnreachableStance: At the first phase with no stance; its message names the phase
            (`UnreachableComTarget` when only its `com_target` is out of reach).
    """
    q = robot.q_reference if q_start is None else q_start
    kept: dict[tuple, Placement] = {}
    for phase in phases:
        placements = [kept.get((p.surface, p.on, tuple(p.at)), p) for p in phase.placements]
        q = robot.with_joints(q, phase.posture) if phase.posture else q
        try:
            stance = solve_stance(robot, scene, placements, q_start=q, com_target=phase.com_target, max_iterations=max_iterations,
                                  limit_margin=phase.joint_margin)
        except UnreachableStance as first:
            if q is robot.q_reference:
                raise _in_phase(first, phase) from None
            try:  # the previous stance can be a poor start (a local minimum): start afresh
                stance = solve_stance(robot, scene, placements, q_start=robot.q_reference, com_target=phase.com_target,
                                      max_iterations=max_iterations, limit_margin=phase.joint_margin)
            except UnreachableStance:
                raise _in_phase(first, phase) from None
        yield stance
        q = stance.q
        kept = {(p.surface, p.on, tuple(p.at)): p for p in stance.as_met(placements)}


def _in_phase(exc: UnreachableStance, phase: ScenarioPhase) -> UnreachableStance:
    """The error with the phase it happened in named first (the same exception, its message prefixed)."""
    exc.args = (f"phase {phase.name!r}: {exc}",)
    return exc
