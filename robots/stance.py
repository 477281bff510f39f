"""Stances: a configuration q that puts chosen robot surfaces on scene surfaces, found by IK.

Each step is two prioritised least-squares levels under hard constraints (`ik_step`). Level 1:
every contact surface's frame on its target (position, and orientation up to the turns the
placement leaves free). Level 2, in the null space of level 1: the CoM over a wanted point
(optional) and a pull towards a reference posture. Hard, on both levels: joint limits, a bounded
step, and every robot mesh vertex near the scene kept out of its blocks (`CLEARANCE`). The answer
is accepted only if the contacts are met to `POSITION_TOL` and `ORIENTATION_TOL` and nothing
penetrates more than `PENETRATION_TOL`; otherwise `UnreachableStance` reports the best residuals
found.
"""

from __future__ import annotations

import dataclasses
import weakref
from dataclasses import dataclass

import numpy as np

from mcwcm.contact_set import ContactSet
from mcwcm.contacts import Contact
from mcwcm.exceptions import InvalidContact, UnreachableStance

from .ik_step import prioritised_step
from .placement import Placement, Target, resolve
from .robot import Robot
from .scene import Scene

#: Contact position error accepted, metres: a thousandth of the 1 mm a stance may be off. (The
#: contact normals are the scene's, exactly, whatever this residual.)
POSITION_TOL = 1e-6
#: Contact orientation error accepted, radians (see POSITION_TOL).
ORIENTATION_TOL = 1e-6
#: Deepest accepted penetration of a robot mesh vertex into a scene block, metres: the soles'
#: meshes are flat to about 1e-5 m, and 1 mm is below what a physical contact deforms.
PENETRATION_TOL = 1e-3
#: Links carried by a contact link (a gripper's fingers) and its `NEIGHBOUR_LINKS` may dip this far
#: into the scene, metres: they sit next to the contact patch, and a clearance would fight it.
PUSH_DEPTH = 5e-4
#: How many links before a contact link count as next to it (Talos's wrist and forearm: with the
#: palm flat on a wall the forearm mesh comes within 0.5 mm of it).
NEIGHBOUR_LINKS = 2
#: Every other link keeps this far out of the blocks, metres. Small: an arm lying along the wall
#: its hand presses on sits a few millimetres from it.
CLEARANCE = 1e-3
#: Vertices closer than this to a block (metres, beyond their limit) get a clearance row in a step.
CLEARANCE_BAND = 1e-2
#: The largest change of any coordinate in one step (metres for the base, radians): the initial
#: and largest trust radius. A step that raises the merit is retried with a quarter of the radius;
#: the search stops when the radius falls below MIN_STEP.
MAX_STEP = 0.3
MIN_STEP = 1e-9
#: Merit of an iterate: contact error norm + this times the worst clearance violation (metres).
VIOLATION_WEIGHT = 10.0
#: Clearance violations up to this (metres) are tolerated, in the merit and in the QP's rows alike:
#: the rows are first order, so a vertex held on its limit overshoots it by second-order amounts,
#: and a zero tolerance would make the last short steps infeasible. Far below PENETRATION_TOL -
#: PUSH_DEPTH.
VIOLATION_SLACK = 1e-4
#: With `min_iterations`, below this merit every step is accepted until then (metres + radians).
SETTLE_MERIT = 1e-3
#: Below this merit every step is accepted: the contacts are met to a tenth of POSITION_TOL, and
#: what is left to do is level 2's.
MERIT_FLOOR = 1e-7
#: Weight of the posture pull on level 2 relative to the CoM task (metres vs radians).
POSTURE_WEIGHT = 0.05
#: Below this contact residual (metres + radians) the posture pull fades out linearly.
FADE_RESIDUAL = 1e-3
#: Joint limits are kept with this margin, radians, so that a stance is strictly inside them.
LIMIT_MARGIN = 1e-4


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


class _Vertices:
    """Every collision-mesh vertex of the robot, kept in its joint's frame."""

    def __init__(self, robot: Robot) -> None:
        geometry = robot.collision_model
        joints, points = [], []
        for obj in geometry.geometryObjects:
            try:
                V = np.asarray(obj.geometry.vertices())
            except AttributeError:  # primitives (the wrists' cylinders, the camera's box)
                V = _primitive_corners(obj.geometry)
            if V is None or len(V) == 0:
                continue
            M = obj.placement  # relative to the parent joint
            joints.append(obj.parentJoint)
            points.append(V @ M.rotation.T + M.translation)
        self.joints = joints
        self.points = points

    def world(self, data) -> tuple[np.ndarray, np.ndarray]:
        """All vertices in the world frame, Shape (p, 3), and the joint of each, Shape (p,)."""
        out = [P @ data.oMi[j].rotation.T + data.oMi[j].translation for j, P in zip(self.joints, self.points, strict=True)]
        owner = np.concatenate([np.full(len(P), j) for j, P in zip(self.joints, self.points, strict=True)])
        return np.concatenate(out), owner


def _primitive_corners(geometry) -> np.ndarray | None:
    """Corners of the bounding box of a primitive shape, or None if it has no box."""
    if hasattr(geometry, "halfSide"):  # a box
        h = np.asarray(geometry.halfSide)
        return np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * h
    if hasattr(geometry, "radius") and hasattr(geometry, "halfLength"):
        r, h = geometry.radius, geometry.halfLength
        return np.array([[sx * r, sy * r, sz * h] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
    return None


# per robot object, dropped with it (an id()-keyed dict would hand a new robot a dead one's vertices)
_VERTEX_CACHE: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def _vertices(robot: Robot) -> _Vertices:
    if robot not in _VERTEX_CACHE:
        _VERTEX_CACHE[robot] = _Vertices(robot)
    return _VERTEX_CACHE[robot]


def _unit(v: np.ndarray, fallback: np.ndarray) -> np.ndarray:
    n = np.linalg.norm(v)
    return v / n if n > 1e-9 else fallback


def _nearest_target(t: Target, R: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The target orientation nearest to the current one R that the free turn allows, and its axes.

    Aiming at the nearest target keeps the error small (no log3 near a half turn) and its
    projection off the free axis exact.
    """
    if len(t.free_axes) == 0:
        return t.rotation, t.free_axes
    # the only free turn is about the normal: keep the target normal, take the current heading
    x_t, z = t.rotation[:, 0], t.rotation[:, 2]
    x = _unit(R[:, 0] - (R[:, 0] @ z) * z, x_t)
    return np.column_stack([x, np.cross(z, x), z]), t.free_axes


def _complement(axes: np.ndarray) -> np.ndarray:
    """Orthonormal rows spanning the directions orthogonal to `axes` (Shape (f, 3)). Shape (3-f, 3)."""
    if len(axes) == 0:
        return np.eye(3)
    _, _, Vt = np.linalg.svd(axes)
    return Vt[len(axes):]


def solve_stance(
    robot: Robot,
    scene: Scene,
    placements: list[Placement],
    q_start=None,
    com_target=None,
    q_posture=None,
    max_iterations: int = 300,
    min_iterations: int = 0,
) -> Stance:
    """Find q with the given surfaces on their placements, within joint limits, off the scene.

    Args:
        robot: The robot.
        scene: The scene the placements refer to (its blocks are kept clear of the robot).
        placements: At least one; each robot surface at most once.
        q_start: Shape (nq,): where the iterations start (default: the robot's reference).
        com_target: Shape (2,), (3,) or None: a wanted CoM position in the world x-y plane, or in
            space (level 2).
        q_posture: Shape (nq,): the posture pulled towards on level 2 (default: q_start).
        max_iterations: Iteration budget.
        min_iterations: Keep iterating at least this long even once the contacts are met, for the
            level-2 tasks (a CoM pulled as far as the contacts allow).

    Raises:
        UnknownName: A robot or scene surface does not exist.
        InvalidContact: A placement is malformed or off its scene surface.
        UnreachableStance: No configuration meeting the tolerances was found.
    """
    import pinocchio as pin

    if not placements:
        raise InvalidContact("placements must name at least one surface, got none")
    names = [p.surface for p in placements]
    if len(set(names)) != len(names):
        raise InvalidContact(f"placements must use each robot surface once, got {names}")
    targets = tuple(resolve(p, robot.surface(p.surface), scene) for p in placements)
    model, data = robot.model, robot.data
    q = robot.configuration(robot.q_reference if q_start is None else q_start).copy()
    q_post = q.copy() if q_posture is None else robot.configuration(q_posture)
    com_xy = None if com_target is None else np.asarray(com_target, dtype=float).reshape(-1)
    if com_xy is not None and len(com_xy) not in (2, 3):
        raise InvalidContact(f"com_target must have 2 or 3 coordinates, got {len(com_xy)}")
    frames = [robot.frame_id(t.surface.name) for t in targets]
    # the joints that carry a contact surface (their pose is the contact task's); the ones they
    # carry (a gripper's fingers) and the NEIGHBOUR_LINKS before them (wrist, forearm) may touch
    contact_carriers = sorted({int(model.frames[f].parentJoint) for f in frames})
    contact_joints = sorted({int(j) for c in contact_carriers for j in model.subtrees[c]} | _ancestors(model, contact_carriers))
    vertices = _vertices(robot)
    lower = model.lowerPositionLimit[7:] + LIMIT_MARGIN
    upper = model.upperPositionLimit[7:] - LIMIT_MARGIN
    q[7:] = np.clip(q[7:], lower, upper)

    def measure(q):
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        rows, errors, pos_res, rot_res = _contact_rows(pin, model, data, frames, targets)
        points, owner = vertices.world(data)
        depth, out = scene.depth(points)
        limit = np.where(np.isin(owner, contact_joints), PUSH_DEPTH, -CLEARANCE)
        checked = ~np.isin(owner, contact_carriers)
        violation = max(0.0, float(np.max(depth[checked] - limit[checked], initial=-np.inf)) - VIOLATION_SLACK)
        e = np.concatenate(errors)
        return _State(q, np.vstack(rows), e, pos_res, rot_res, float(depth.max()), points, owner, depth, out, limit,
                      checked, float(np.linalg.norm(e)) + VIOLATION_WEIGHT * violation)

    state = measure(q)
    best = state
    radius = MAX_STEP
    for iteration in range(max_iterations + 1):
        s = state
        met = s.pos_res < POSITION_TOL and s.rot_res < ORIENTATION_TOL and s.penetration < PENETRATION_TOL
        if met and (iteration >= min_iterations or radius < MIN_STEP):
            return Stance(robot, s.q, targets, s.pos_res, s.rot_res, s.penetration, iteration)
        if iteration == max_iterations or radius < MIN_STEP:
            if met:
                return Stance(robot, s.q, targets, s.pos_res, s.rot_res, s.penetration, iteration)
            break
        C, d = _clearance_rows(pin, model, data, s)
        # the pull fades near the answer, so that the last steps are plain Gauss-Newton on level 1
        w = POSTURE_WEIGHT * min(1.0, (s.pos_res + s.rot_res) / FADE_RESIDUAL)
        secondary_J = [w * np.eye(model.nv)]
        secondary_e = [w * pin.difference(model, s.q, q_post)]
        # with min_iterations the CoM is served until then, and then held only weakly, so that the
        # contacts close where the CoM got to (an unreachable target then yields the nearest stance)
        if com_xy is not None and (min_iterations == 0 or iteration < min_iterations):
            Jc = pin.jacobianCenterOfMass(model, data, s.q, False)
            secondary_J.insert(0, Jc[: len(com_xy)])
            secondary_e.insert(0, com_xy - data.com[0][: len(com_xy)])
        # Levenberg-Marquardt-style damping: large far from the answer, vanishing near it
        damping = 1e-5 + 1e-2 * min(float(np.linalg.norm(s.e)), 1.0)
        step_lower = np.full(model.nv, -radius)
        step_upper = np.full(model.nv, radius)
        step_lower[6:] = np.maximum(step_lower[6:], lower - s.q[7:])
        step_upper[6:] = np.minimum(step_upper[6:], upper - s.q[7:])
        dq = prioritised_step(s.J, s.e, damping, np.vstack(secondary_J), np.concatenate(secondary_e), C, d, step_lower, step_upper)
        q_new = pin.integrate(model, s.q, dq)
        q_new[7:] = np.clip(q_new[7:], lower, upper)
        trial = measure(q_new)
        # a trust region: a step that makes things worse is retried shorter
        # while level 2 is still being served (min_iterations), its steps may open the contacts by
        # up to SETTLE_MERIT; the steps after it close them again
        floor = SETTLE_MERIT if iteration < min_iterations else MERIT_FLOOR
        if trial.merit <= s.merit or trial.merit < floor:
            state = trial
            radius = min(MAX_STEP, 2.0 * radius)
            if (state.pos_res + state.rot_res, state.penetration) < (best.pos_res + best.rot_res, best.penetration):
                best = state
        else:
            radius /= 4.0

    q_best, pos_res, rot_res, penetration = best.q, best.pos_res, best.rot_res, best.penetration
    raise UnreachableStance(
        f"no stance puts {names} on {[p.on for p in placements]} in scene {scene.name!r}: after {max_iterations} iterations the best "
        f"has contact errors {pos_res * 1e3:.3g} mm / {rot_res * 1e3:.3g} mrad and penetration {max(penetration, 0.0) * 1e3:.3g} mm",
        position_residual=pos_res, rotation_residual=rot_res, penetration=max(penetration, 0.0), q=q_best,
    )


def _ancestors(model, joints) -> set[int]:
    """The `NEIGHBOUR_LINKS` joints before each of `joints` (not the free flyer or the universe)."""
    found = set()
    for j in joints:
        for _ in range(NEIGHBOUR_LINKS):
            j = int(model.parents[j])
            if j <= 1:
                break
            found.add(j)
    return found


@dataclass(frozen=True, eq=False)
class _State:
    """One IK iterate and what the next step needs of it (world frame throughout)."""

    q: np.ndarray
    J: np.ndarray  # Shape (k, nv): contact task rows
    e: np.ndarray  # Shape (k,): contact errors
    pos_res: float
    rot_res: float
    penetration: float  # deepest vertex of the whole robot, metres
    points: np.ndarray  # Shape (p, 3): mesh vertices
    owner: np.ndarray  # Shape (p,): joint of each vertex
    depth: np.ndarray  # Shape (p,): depth in the scene
    out: np.ndarray  # Shape (p, 3): way out of the scene
    limit: np.ndarray  # Shape (p,): deepest allowed
    checked: np.ndarray  # Shape (p,): vertices with a clearance (not on a contact link itself)
    merit: float  # contact error norm + VIOLATION_WEIGHT * clearance violation


def _contact_rows(pin, model, data, frames, targets):
    """Each contact's task rows and errors (Jacobians computed), and the largest errors."""
    rows, errors = [], []
    pos_res = rot_res = 0.0
    for fid, t in zip(frames, targets, strict=True):
        M = data.oMf[fid]
        J = pin.getFrameJacobian(model, data, fid, pin.LOCAL_WORLD_ALIGNED)
        R_target, free_axes = _nearest_target(t, M.rotation)
        P = _complement(free_axes)
        e_p = t.position - M.translation
        e_r = P @ pin.log3(R_target @ M.rotation.T)
        rows += [J[:3], P @ J[3:]]
        errors += [e_p, e_r]
        pos_res = max(pos_res, float(np.linalg.norm(e_p)))
        rot_res = max(rot_res, float(np.linalg.norm(e_r)))
    return rows, errors, pos_res, rot_res


def _clearance_rows(pin, model, data, s: _State):
    """Hard rows C dq >= d keeping the vertices near the scene out of it, to first order.

    A vertex's depth after the step is depth - out . (J_lin dq + w x r), and out . (w x r) =
    (r x out) . w. Vertices of the contact links themselves get no row: their pose is set by the
    contact task. Links they carry may reach `PUSH_DEPTH` deep, all others stay `CLEARANCE` out.

    Returns:
        C: Shape (m, nv). d: Shape (m,).
    """
    near = np.flatnonzero((s.depth > s.limit - CLEARANCE_BAND) & s.checked)
    rows, bounds = [np.zeros((0, model.nv))], [np.zeros(0)]
    for j in np.unique(s.owner[near]):
        mine = near[s.owner[near] == j]
        Jj = pin.getJointJacobian(model, data, int(j), pin.LOCAL_WORLD_ALIGNED)
        r = s.points[mine] - data.oMi[int(j)].translation
        out = s.out[mine]
        rows.append(out @ Jj[:3] + np.cross(r, out) @ Jj[3:])
        bounds.append(s.depth[mine] - s.limit[mine] - VIOLATION_SLACK)
    return np.vstack(rows), np.concatenate(bounds)
