"""Joint torques from contact forces, by inverse dynamics, and how they compare with the motors.

τ = RNEA(q, v, a, f_ext) with each contact force applied at its contact point on the link that
carries its surface (Pinocchio's external forces, in each joint's local frame). The first six
entries act on the free-flyer: they are zero (to rounding) exactly when the contact forces
produce the centroidal wrench the motion needs, a consistency check between the WCM and
Pinocchio's dynamics. Torque limits are the URDF's effort limits.
"""

from __future__ import annotations

import numpy as np

from mcwcm.exceptions import InvalidContact
from mcwcm.linalg import skew
from mcwcm.robots.configuration import joint_effort_limits, joint_rows

from ..compiled import ANY_MATRIX, MATRIX, VECTOR, cross, kernel


def torque_limits(robot) -> np.ndarray:
    """Shape (nv - 6,): each actuated joint's effort limit from the URDF, N m (or N)."""
    return np.asarray(joint_effort_limits(robot.model), dtype=float)


def joint_torques(robot, q, v, a, contacts, forces) -> np.ndarray:
    """Generalized forces, Shape (nv,): base wrench (6, should vanish) then joint torques.

    Args:
        robot: The `Robot`.
        q: Shape (nq,): the configuration.
        v: Shape (nv,): the velocity.
        a: Shape (nv,): the acceleration.
        contacts: The contacts (named ``surface[i]``, as `Robot.contacts` makes them).
        forces: Shape (n, 3), world frame, newtons: the force at each contact.

    Raises:
        InvalidContact: A contact's name does not name a robot surface.
    """
    import pinocchio as pin

    model, data = robot.model, robot.data
    q = robot.configuration(q)
    pin.forwardKinematics(model, data, q, v, a)
    fext = [pin.Force.Zero() for _ in range(model.njoints)]
    for c, f in zip(contacts, np.asarray(forces, dtype=float), strict=True):
        surface = c.surface
        if not surface:
            raise InvalidContact(f"contact {c.name!r} belongs to no robot surface (its surface is empty)")
        joint = model.frames[robot.frame_id(surface)].parentJoint
        M = data.oMi[joint]
        f_local = M.rotation.T @ f
        r_local = M.rotation.T @ (c.position - M.translation)
        fext[joint] += pin.Force(f_local, np.cross(r_local, f_local))
    return np.array(pin.rnea(model, data, q, np.asarray(v, float), np.asarray(a, float), fext))


def torque_ratios(robot, tau: np.ndarray) -> np.ndarray:
    """Shape (nv - 6,): |τ_i| / τ_i,max for the actuated joints."""
    return np.abs(joint_rows(tau)) / torque_limits(robot)


class ContactPoints:
    """A contact set's points grouped by the robot surface they lie on.

    Contacts are named ``surface[i]``, each surface's consecutive. For `point_jacobians` and
    `inverse_dynamics`.

    Args:
        contact_set: The contacts.

    Attributes:
        groups: (surface, Shape (c, 3) positions) per surface, in the contacts' order.
        surfaces: The surfaces, in that order.
        wrench_map: Shape (6 g, 3 n): stacked forces -> each surface's [Σ f; Σ p x f] (moments
            about the world origin).
    """

    def __init__(self, contact_set) -> None:
        groups: list = []
        for c in contact_set:
            surface = c.surface
            if not surface:
                raise InvalidContact(f"contact {c.name!r} belongs to no robot surface (its surface is empty)")
            if groups and groups[-1][0] == surface:
                groups[-1][1].append(c.position)
            else:
                groups.append((surface, [c.position]))
        self.groups = [(s, np.array(p)) for s, p in groups]
        self.surfaces = tuple(s for s, _ in groups)
        n = sum(p.shape[0] for _, p in self.groups)
        self.wrench_map = np.zeros((6 * len(self.groups), 3 * n))
        i = 0
        for gi, (_, positions) in enumerate(self.groups):
            for p in positions:
                self.wrench_map[6 * gi:6 * gi + 3, 3 * i:3 * i + 3] = np.eye(3)
                self.wrench_map[6 * gi + 3:6 * gi + 6, 3 * i:3 * i + 3] = skew(p)
                i += 1


def point_jacobians(terms, points: ContactPoints) -> np.ndarray:
    """Shape (3 n, nv): each contact point's linear-velocity Jacobian, world axes, stacked.

    A point p on surface s moves with v_s + ω_s x (p - o_s), so its Jacobian is
    J_s,lin - [p - o_s]x J_s,ang, and `point_jacobians(...).T @ forces.ravel()` is the
    generalized force of the contact forces (`terms`: `DynamicsTerms` with every surface's
    Jacobian and placement).
    """
    blocks = []
    for s, positions in points.groups:
        J = terms.jacobians[s]
        r = positions - terms.placements[s][1]
        lin, ang = J[:3], J[3:]
        # row by row, lin - r x ang: [r]x ang = (r1 a2 - r2 a1, r2 a0 - r0 a2, r0 a1 - r1 a0)
        block = np.empty((r.shape[0], 3, J.shape[1]))
        block[:, 0] = lin[0] - (r[:, 1, None] * ang[2] - r[:, 2, None] * ang[1])
        block[:, 1] = lin[1] - (r[:, 2, None] * ang[0] - r[:, 0, None] * ang[2])
        block[:, 2] = lin[2] - (r[:, 0, None] * ang[1] - r[:, 1, None] * ang[0])
        blocks.append(block.reshape(-1, J.shape[1]))
    return np.vstack(blocks)


def inverse_dynamics(robot, terms, qdd: np.ndarray, points: ContactPoints, forces: np.ndarray) -> np.ndarray:
    """Generalized forces, Shape (nv,): RNEA(q, v, q̈) less the contact forces' share.

    The fast form of `joint_torques` for a control tick: each surface's forces (Shape (n, 3),
    world frame, in `points`' order) are summed into one wrench [Σ f; Σ (p - o) x f] about its
    frame's origin o, which the transpose of its Jacobian (`DynamicsTerms.jacobians`, whose
    linear rows are o's velocity) maps to joint space.
    """
    import pinocchio as pin

    tau = np.array(pin.rnea(robot.model, robot.data, terms.q, terms.v, qdd))
    J, _ = terms.rows_of(points.surfaces)
    tau -= _generalized_force(J, points.wrench_map, np.ascontiguousarray(forces, dtype=float).reshape(-1),
                              terms.origins_of(points.surfaces))
    return tau


@kernel(MATRIX, MATRIX, VECTOR, ANY_MATRIX)
def _generalized_force(J, wrench_map, forces, origins):
    """Jᵀ w, Shape (nv,): the contact forces' generalized force.

    forces Shape (3 n,) stacked; `ContactPoints.wrench_map` Shape (6 g, 3 n) sums them into each
    surface's wrench about the world origin, [F; M], which is [F; M - o x F] about the surface's
    origin o (origins Shape (g, 3)); J Shape (6 g, nv) stacks the surfaces' Jacobians.
    """
    w = wrench_map @ forces
    for i in range(origins.shape[0]):
        m0, m1, m2 = cross(origins[i, 0], origins[i, 1], origins[i, 2], w[6 * i], w[6 * i + 1], w[6 * i + 2])
        w[6 * i + 3] -= m0
        w[6 * i + 4] -= m1
        w[6 * i + 5] -= m2
    return J.T @ w
