"""One stance's IK problem: its contact task, clearance rows and merit, and one prioritised step.

`StanceProblem` holds what does not change over the iterations (the resolved targets, the
frames, which links may touch the scene, the joint limits, the level-2 targets); `measure`
evaluates an iterate (`Iterate`: contact rows and errors, mesh depths, merit) and `step` computes
the next step from it (`ik_step.prioritised_step`). `solve_stance` runs the trust-region loop.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mcwcm.exceptions import InvalidArgument, InvalidContact
from mcwcm.linalg import cross_rows

from .configuration import joint_position_limits, joint_positions, joint_rows, set_joint_positions
from .ik_step import prioritised_step
from .mesh_vertices import MeshVertices, mesh_vertices
from .placement import Placement, Target, resolve
from .robot import Robot
from .scene import Scene

#: Contact position error accepted, metres: a thousandth of the 1 mm a stance may be off. (The
#: contact normals are the scene's, exactly, whatever this residual.)
POSITION_TOL = 1e-6
#: Contact orientation error accepted, radians (see POSITION_TOL).
ORIENTATION_TOL = 1e-6
#: The largest change of any coordinate in one step (metres for the base, radians): the initial
#: and largest trust radius. A step that raises the merit is retried with a quarter of the radius;
#: the search stops when the radius falls below MIN_STEP.
MAX_STEP = 0.3
MIN_STEP = 1e-9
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
#: Merit of an iterate: contact error norm + this times the worst clearance violation (metres).
VIOLATION_WEIGHT = 10.0
#: Clearance violations up to this (metres) are tolerated, in the merit and in the QP's rows alike:
#: the rows are first order, so a vertex held on its limit overshoots it by second-order amounts,
#: and a zero tolerance would make the last short steps infeasible. Far below PENETRATION_TOL -
#: PUSH_DEPTH.
VIOLATION_SLACK = 1e-4
#: Weight of the posture pull on level 2 relative to the CoM task (metres vs radians).
POSTURE_WEIGHT = 0.05
#: Below this contact residual (metres + radians) the posture pull fades out linearly.
FADE_RESIDUAL = 1e-3
#: Vertex depths are computed exactly down to this far outside the blocks, metres; farther ones
#: are only known to be farther (`Scene.depth_within`). Well beyond CLEARANCE + CLEARANCE_BAND,
#: the deepest a vertex can be and still get no row.
DEPTH_BAND = 0.05
#: Joint limits are kept with this margin, radians, so that a stance is strictly inside them. A
#: phase may ask for more (`ScenarioPhase.limit_margin`): room for the controller.
LIMIT_MARGIN = 1e-4


@dataclass(frozen=True, eq=False)
class Clearance:
    """The robot's mesh vertices against the scene at one iterate (world frame).

    Attributes:
        points: Shape (p, 3): the vertices that may be within `DEPTH_BAND` of the scene
            (`MeshVertices.near`; the others are farther out). owner: Shape (p,): the joint of each.
        depth: Shape (p,): depth in the scene, metres (< 0: outside). out: Shape (p, 3): the way
            out of the scene.
        limit: Shape (p,): the deepest allowed (`PUSH_DEPTH` next to a contact, -`CLEARANCE`
            elsewhere).
        checked: Shape (p,): vertices with a clearance (not on a contact link itself).
    """

    points: np.ndarray
    owner: np.ndarray
    depth: np.ndarray
    out: np.ndarray
    limit: np.ndarray
    checked: np.ndarray

    @property
    def violation(self) -> float:
        """How far the worst checked vertex is beyond its limit, less `VIOLATION_SLACK` (>= 0), metres."""
        worst = float(np.max(self.depth[self.checked] - self.limit[self.checked], initial=-np.inf))
        return max(0.0, worst - VIOLATION_SLACK)


@dataclass(frozen=True, eq=False)
class Iterate:
    """One IK iterate and what the next step needs of it.

    Attributes:
        q: Shape (nq,).
        J: Shape (k, nv): the contact task's rows. e: Shape (k,): its errors.
        position_residual, rotation_residual: The largest contact errors, metres and radians.
        penetration: Deepest vertex of the whole robot in the scene, metres.
        clearance: The mesh against the scene.
        merit: Contact error norm + VIOLATION_WEIGHT × clearance violation.
    """

    q: np.ndarray
    J: np.ndarray
    e: np.ndarray
    position_residual: float
    rotation_residual: float
    penetration: float
    clearance: Clearance
    merit: float

    def met(self, position_tol: float, orientation_tol: float, penetration_tol: float) -> bool:
        """The contacts within the tolerances and nothing deeper than `penetration_tol`."""
        return (self.position_residual < position_tol and self.rotation_residual < orientation_tol
                and self.penetration < penetration_tol)

    def closer_than(self, other: Iterate) -> bool:
        """Smaller contact residuals (then less penetration) than `other`: the best found so far."""
        return ((self.position_residual + self.rotation_residual, self.penetration)
                < (other.position_residual + other.rotation_residual, other.penetration))


class StanceProblem:
    """What one stance's IK needs besides the iterate (see the module docstring).

    Args:
        robot, scene, placements: As `solve_stance`'s.
        q_posture: Shape (nq,): the posture level 2 pulls towards.
        com_target: Shape (2,), (3,) or None: level 2's CoM target.
        limit_margin: How far inside its limits every joint is kept, radians.

    Raises:
        UnknownName: A robot or scene surface does not exist.
        InvalidContact: No placement, or a surface placed twice.
        InvalidArgument: A malformed `com_target`.
    """

    def __init__(self, robot: Robot, scene: Scene, placements: list[Placement], q_posture: np.ndarray, com_target,
                 limit_margin: float = LIMIT_MARGIN) -> None:
        import pinocchio as pin

        if not placements:
            raise InvalidContact("placements must name at least one surface, got none")
        names = [p.surface for p in placements]
        if len(set(names)) != len(names):
            raise InvalidContact(f"placements must use each robot surface once, got {names}")
        self.pin, self.robot, self.scene = pin, robot, scene
        self.targets: tuple[Target, ...] = tuple(resolve(p, robot.surface(p.surface), scene) for p in placements)
        self.com_target = None if com_target is None else np.asarray(com_target, dtype=float).reshape(-1)
        if self.com_target is not None and len(self.com_target) not in (2, 3):
            raise InvalidArgument(f"com_target must have 2 or 3 coordinates, got {len(self.com_target)}")
        self.q_posture = q_posture
        model = robot.model
        self.frames = [robot.frame_id(t.surface.name) for t in self.targets]
        # the joints that carry a contact surface (their pose is the contact task's); the ones they
        # carry (a gripper's fingers) and the NEIGHBOUR_LINKS before them (wrist, forearm) may touch
        self.contact_carriers = sorted({int(model.frames[f].parentJoint) for f in self.frames})
        self.contact_joints = sorted(neighbourhood(model, self.contact_carriers))
        self.vertices: MeshVertices = mesh_vertices(robot)
        owner = self.vertices.owner  # each vertex's limit and whether it is checked never change
        self._limit = np.where(np.isin(owner, self.contact_joints), PUSH_DEPTH, -CLEARANCE)
        self._checked = ~np.isin(owner, self.contact_carriers)
        lower, upper = joint_position_limits(model)
        self.lower = lower + limit_margin
        self.upper = upper - limit_margin

    def within_limits(self, q: np.ndarray) -> np.ndarray:
        """A copy of q with its joints clipped into the limits less the margin."""
        q = q.copy()
        set_joint_positions(q, np.clip(joint_positions(q), self.lower, self.upper))
        return q

    def measure(self, q: np.ndarray) -> Iterate:
        """The contact task and the clearance at q (leaves the robot's data at q)."""
        pin, model, data = self.pin, self.robot.model, self.robot.data
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        rows, errors, pos_res, rot_res = _contact_rows(pin, model, data, self.frames, self.targets)
        found = self.vertices.near(data, self.scene, DEPTH_BAND)
        i = found.index  # every other vertex is DEPTH_BAND or more outside: no row, no violation
        clearance = Clearance(found.points, self.vertices.owner[i], found.depth, found.out, self._limit[i], self._checked[i])
        e = np.concatenate(errors)
        return Iterate(q, np.vstack(rows), e, pos_res, rot_res, float(found.depth.max(initial=-DEPTH_BAND)), clearance,
                       float(np.linalg.norm(e)) + VIOLATION_WEIGHT * clearance.violation)

    def trial(self, s: Iterate, radius: float) -> Iterate:
        """The iterate one `step` from s (clipped into the joint limits), measured."""
        return self.measure(self.within_limits(self.pin.integrate(self.robot.model, s.q, self.step(s, radius))))

    def step(self, s: Iterate, radius: float) -> np.ndarray:
        """The next step dq, Shape (nv,), within `radius` of s and the joint limits.

        Level 1 is the contact task; level 2 the CoM target (if any) and the posture pull, which
        fades near the answer so that the last steps are plain Gauss-Newton.
        """
        pin, model, data = self.pin, self.robot.model, self.robot.data
        C, d = _clearance_rows(pin, model, data, s.clearance)
        w = POSTURE_WEIGHT * min(1.0, (s.position_residual + s.rotation_residual) / FADE_RESIDUAL)
        secondary_J = [w * np.eye(model.nv)]
        secondary_e = [w * pin.difference(model, s.q, self.q_posture)]
        c = self.com_target
        if c is not None:
            Jc = pin.jacobianCenterOfMass(model, data, s.q, False)
            secondary_J.insert(0, Jc[: len(c)])
            secondary_e.insert(0, c - data.com[0][: len(c)])
        # Levenberg-Marquardt-style damping: large far from the answer, vanishing near it
        damping = 1e-5 + 1e-2 * min(float(np.linalg.norm(s.e)), 1.0)
        step_lower = np.full(model.nv, -radius)
        step_upper = np.full(model.nv, radius)
        joint_rows(step_lower)[:] = np.maximum(joint_rows(step_lower), self.lower - joint_positions(s.q))
        joint_rows(step_upper)[:] = np.minimum(joint_rows(step_upper), self.upper - joint_positions(s.q))
        return prioritised_step(s.J, s.e, damping, np.vstack(secondary_J), np.concatenate(secondary_e), C, d,
                                step_lower, step_upper)


def neighbourhood(model, joints) -> set[int]:
    """`joints`, what they carry and the `NEIGHBOUR_LINKS` before them: the links at and next to a contact."""
    return {int(j) for j in joints} | carried_joints(model, joints) | ancestors(model, joints)


def carried_joints(model, joints) -> set[int]:
    """The joints each of `joints` carries in the kinematic tree, itself excluded (a gripper's fingers)."""
    return {int(j) for c in joints for j in model.subtrees[c]} - {int(c) for c in joints}


def ancestors(model, joints) -> set[int]:
    """The `NEIGHBOUR_LINKS` joints before each of `joints` (not the free flyer or the universe)."""
    found = set()
    for j in joints:
        for _ in range(NEIGHBOUR_LINKS):
            j = int(model.parents[j])
            if j <= 1:
                break
            found.add(j)
    return found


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


def _clearance_rows(pin, model, data, s: Clearance):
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
        rows.append(out @ Jj[:3] + cross_rows(r, out) @ Jj[3:])
        bounds.append(s.depth[mine] - s.limit[mine] - VIOLATION_SLACK)
    return np.vstack(rows), np.concatenate(bounds)


def met(s: Iterate) -> bool:
    """The iterate is a stance: contacts within `POSITION_TOL` and `ORIENTATION_TOL`, no deeper than `PENETRATION_TOL`."""
    return s.met(POSITION_TOL, ORIENTATION_TOL, PENETRATION_TOL)
