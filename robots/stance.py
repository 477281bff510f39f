"""Stances: a configuration q that puts chosen robot surfaces on scene surfaces, found by IK.

Each step is two prioritised least-squares levels under hard constraints (`ik_step`). Level 1:
every contact surface's frame on its target (position, and orientation up to the turns the
placement leaves free). Level 2, in the null space of level 1: the CoM over a wanted point
(optional) and a pull towards a reference posture. Hard, on both levels: joint limits, a bounded
step, and every robot mesh vertex near the scene kept out of its blocks (`CLEARANCE`). The answer
is accepted only if the contacts are met to `stance_problem.POSITION_TOL` and `ORIENTATION_TOL` and nothing
penetrates more than `PENETRATION_TOL`; otherwise `UnreachableStance` reports the best residuals
found.

A CoM target is a goal, not a hint: once the contacts are met, a stance whose CoM is farther than
`COM_TOL` from its target is carried on by `com_approach.approach` (the CoM distance in the merit), and
if that cannot bring it within `COM_TOL` either, `UnreachableComTarget` names the target and the
closest CoM found. No stance comes back with its target silently missed.
"""

from __future__ import annotations

import contextlib
import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from mcwcm.contact_set import ContactSet
from mcwcm.contacts import Contact
from mcwcm.exceptions import UnreachableComTarget, UnreachableStance

from .com_approach import NEAREST_ITERATIONS, approach
from .placement import Placement, Target
from .robot import Robot
from .scene import Scene
from .stance_problem import LIMIT_MARGIN, MAX_STEP, MIN_STEP, PENETRATION_TOL, Iterate, StanceProblem, met

#: Below this merit every step is accepted: the contacts are met to a tenth of POSITION_TOL, and
#: what is left to do is level 2's.
MERIT_FLOOR = 1e-7
#: How far a stance's CoM may be from its `com_target`, metres (over the target's coordinates):
#: a few millimetres, what the controller tracks the CoM to, and a hundredth of a sole's width.
#: A target the contacts leave in reach is met to micrometres (`nearest_stance`), so this only
#: decides when a target counts as out of reach.
COM_TOL = 3e-3


@dataclass(frozen=True, eq=False)
class Stance:
    """A configuration of the robot on its contacts.

    Attributes:
        robot: The robot.
        q: Shape (nq,): the configuration.
        targets: The resolved placements, in the order given.
        position_residual: Largest contact position error, metres.
        rotation_residual: Largest contact orientation error (ignoring free turns), radians.
        penetration: Deepest penetration of the robot into the scene, metres (<= 0: none).
        iterations: IK iterations used.
    """

    robot: Robot
    q: np.ndarray
    targets: tuple[Target, ...]
    position_residual: float
    rotation_residual: float
    penetration: float
    iterations: int

    @property
    def com(self) -> np.ndarray:
        """The CoM at q, Shape (3,), world frame (Pinocchio)."""
        return self.robot.com(self.q)

    def contacts(self, sides: int = 4, mu: float | None = None) -> list[Contact]:
        """Point contacts at the surface corners where Pinocchio puts them for q.

        Normals are the scene surfaces' (see `Robot.contacts`); `mu` overrides every placement's μ.
        """
        request = {t.surface.name: (t.normal, t.mu if mu is None else mu) for t in self.targets}
        return self.robot.contacts(self.q, request, sides)

    def contact_set(self, sides: int = 4, mu: float | None = None) -> ContactSet:
        """`contacts` as a `mcwcm.ContactSet`."""
        return ContactSet(self.contacts(sides, mu))

    def as_met(self, placements) -> list[Placement]:
        """The placements with each heading fixed as this stance met it (a surface that stays put)."""
        out = []
        for p in placements:
            R, _ = self.robot.frame_placement(self.q, p.surface)
            out.append(dataclasses.replace(p, heading=tuple(R[:, 0])))
        return out


def solve_stance(
    robot: Robot,
    scene: Scene,
    placements: list[Placement],
    q_start=None,
    com_target=None,
    q_posture=None,
    max_iterations: int = 300,
    limit_margin: float = LIMIT_MARGIN,
    com_tolerance: float = COM_TOL,
) -> Stance:
    """Find q with the given surfaces on their placements, within joint limits, off the scene.

    Args:
        robot: The robot.
        scene: The scene the placements refer to (its blocks are kept clear of the robot).
        placements: At least one; each robot surface at most once.
        q_start: Shape (nq,): where the iterations start (default: the robot's reference).
        com_target: Shape (2,), (3,) or None: a wanted CoM position in the world x-y plane, or in
            space (level 2), met to `com_tolerance`.
        q_posture: Shape (nq,): the posture pulled towards on level 2 (default: q_start).
        max_iterations: Iteration budget.
        limit_margin: How far inside its limits each joint is kept, radians.
        com_tolerance: How far from `com_target` the CoM may end, metres (`COM_TOL`; ``math.inf``:
            the target only pulls, as a planner closing contacts where a CoM already is).

    Raises:
        UnknownName: A robot or scene surface does not exist.
        InvalidContact: A placement is malformed or off its scene surface.
        InvalidArgument: A malformed `com_target`.
        InvalidConfiguration: `q_start` or `q_posture` is not a configuration of the robot.
        UnreachableStance: No configuration meeting the tolerances was found.
        UnreachableComTarget: The contacts were met, but no stance found has its CoM within
            `com_tolerance` of `com_target` (a subclass of UnreachableStance).

    A `limit_margin` above `LIMIT_MARGIN` is a wish: when no stance keeps it, the IK runs again
    with `LIMIT_MARGIN`.
    """
    def attempt(margin: float) -> Stance:
        stance = _solve(robot, scene, placements, q_start, com_target, q_posture, max_iterations, margin)
        posture = (robot.q_reference if q_start is None else q_start) if q_posture is None else q_posture
        return _on_target(stance, scene, placements, com_target, posture, margin, com_tolerance)

    try:
        return attempt(limit_margin)
    except UnreachableStance:
        if limit_margin <= LIMIT_MARGIN:
            raise
        return attempt(LIMIT_MARGIN)


def com_error(stance: Stance, com_target) -> float:
    """|CoM - com_target| over the target's coordinates (x-y, or x-y-z), metres."""
    target = np.asarray(com_target, dtype=float).reshape(-1)
    return float(np.linalg.norm(stance.com[: len(target)] - target))


def _on_target(stance: Stance, scene: Scene, placements, com_target, q_posture, limit_margin: float,
               com_tolerance: float) -> Stance:
    """`stance` if its CoM is within `com_tolerance` of `com_target`; else the nearest stance, or the error."""
    if com_target is None or com_error(stance, com_target) <= com_tolerance:
        return stance
    candidates = [stance]
    with contextlib.suppress(UnreachableStance):  # the descent stalled, and its contacts could not be closed
        candidates.append(approached(stance.robot, scene, placements, np.asarray(com_target, dtype=float).reshape(-1),
                                     stance.q, q_posture, NEAREST_ITERATIONS, limit_margin))
    best = min(candidates, key=lambda s: com_error(s, com_target))
    distance = com_error(best, com_target)
    if distance <= com_tolerance:
        return best
    target = np.asarray(com_target, dtype=float).reshape(-1)
    points = np.array([c.position for c in best.contacts()])
    span = ", ".join(f"{axis} {lo:.3f} to {hi:.3f}" for axis, lo, hi in zip("xyz", points.min(axis=0), points.max(axis=0), strict=True))
    raise UnreachableComTarget(
        f"com_target {_vector(target)} is out of reach: the closest CoM found is {_vector(best.com[: len(target)])}, "
        f"{distance * 1e3:.0f} mm away (tolerance {com_tolerance * 1e3:g} mm); it must lie within the legs' and arms' "
        f"reach over the contacts {[p.surface for p in placements]}, whose corners span {span} m",
        target=target, closest=best.com, distance=distance, q=best.q,
    )


def approached(robot: Robot, scene: Scene, placements, target: np.ndarray, q_start, q_posture, max_iterations: int,
               limit_margin: float) -> Stance:
    """The stance `com_approach.approach` reaches from `q_start` towards `target` (Shape (2,) or (3,)).

    Where the descent stalled with the contacts open, they are closed where its CoM got to
    (`solve_stance` with that CoM as a target that only pulls).

    Raises:
        UnreachableStance: The contacts could not be closed.
    """
    problem, state = stance_problem(robot, scene, placements, q_start, q_posture, target, limit_margin)
    state, iteration = approach(problem, state, target, max_iterations)
    if met(state):
        return _stance(problem, state, iteration)
    return solve_stance(robot, scene, placements, q_start=state.q, com_target=robot.com(state.q), q_posture=problem.q_posture,
                        max_iterations=max_iterations, limit_margin=limit_margin, com_tolerance=math.inf)


def _vector(v) -> str:
    return "(" + ", ".join(f"{x:.3f}" for x in v) + ")"


def _solve(robot, scene, placements, q_start, com_target, q_posture, max_iterations: int, limit_margin: float) -> Stance:
    """`solve_stance` with one limit margin."""
    problem, state = stance_problem(robot, scene, placements, q_start, q_posture, com_target, limit_margin)
    best, radius = state, MAX_STEP
    for iteration in range(max_iterations + 1):
        if met(state):
            return _stance(problem, state, iteration)
        if iteration == max_iterations or radius < MIN_STEP:
            break
        trial = problem.trial(state, radius)
        if _accepted(trial, state):
            state = trial
            radius = min(MAX_STEP, 2.0 * radius)
            if state.closer_than(best):
                best = state
        else:  # a trust region: a step that makes things worse is retried shorter
            radius /= 4.0
    raise _unreachable(problem, best, placements, max_iterations)


def stance_problem(robot: Robot, scene: Scene, placements: list[Placement], q_start=None, q_posture=None,
                   com_target=None, limit_margin: float = LIMIT_MARGIN) -> tuple[StanceProblem, Iterate]:
    """The IK problem of `solve_stance`'s arguments (the same defaults) and its first iterate."""
    q = robot.configuration(robot.q_reference if q_start is None else q_start).copy()
    q_post = q.copy() if q_posture is None else robot.configuration(q_posture)
    problem = StanceProblem(robot, scene, placements, q_post, com_target, limit_margin)
    return problem, problem.measure(problem.within_limits(q))


def _accepted(trial: Iterate, state: Iterate) -> bool:
    """Whether a step is taken: it lowers the merit, or the merit is below the floor."""
    return trial.merit <= state.merit or trial.merit < MERIT_FLOOR


def _stance(problem: StanceProblem, s: Iterate, iteration: int) -> Stance:
    return Stance(problem.robot, s.q, problem.targets, s.position_residual, s.rotation_residual, s.penetration, iteration)


def _unreachable(problem: StanceProblem, best: Iterate, placements, max_iterations: int) -> UnreachableStance:
    """The error for a stance not found, with the best residuals and its q."""
    names = [p.surface for p in placements]
    pos_res, rot_res, penetration = best.position_residual, best.rotation_residual, max(best.penetration, 0.0)
    c = best.clearance
    where = ""
    if penetration >= PENETRATION_TOL:
        where = f" ({penetration_site(problem.robot, problem.scene, c.points, c.owner, c.depth)})"
    return UnreachableStance(
        f"no stance puts {names} on {[p.on for p in placements]} in scene {problem.scene.name!r}: after {max_iterations} "
        f"iterations the best has contact errors {pos_res * 1e3:.3g} mm / {rot_res * 1e3:.3g} mrad and penetration "
        f"{penetration * 1e3:.3g} mm{where}",
        position_residual=pos_res, rotation_residual=rot_res, penetration=penetration, q=best.q,
    )


def penetration_site(robot: Robot, scene: Scene, points: np.ndarray, owner: np.ndarray, excess: np.ndarray) -> str:
    """Where the worst of `points` is: ``"<joint>'s link, 12.3 mm into block 'rail' at (x, y, z)"``.

    Args:
        robot: The robot (its joints' names).
        scene: The scene (its blocks' names).
        points: Shape (p, 3), world frame: mesh vertices.
        owner: Shape (p,): the joint of each.
        excess: Shape (p,), metres: how far each is past what it may (its depth, or its depth
            beyond its allowance); the largest is named.
    """
    k = int(np.argmax(excess))
    block = scene.block_at(points[k])
    inside = f"into block {block!r}" if block is not None else "deeper than allowed"
    return f"{robot.model.names[int(owner[k])]}'s link, {excess[k] * 1e3:.1f} mm {inside} at {_vector(points[k])}"
