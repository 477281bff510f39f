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


def torque_limits(robot) -> np.ndarray:
    """Shape (nv - 6,): each actuated joint's effort limit from the URDF, N m (or N)."""
    return np.asarray(robot.model.effortLimit[6:], dtype=float)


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
        surface = c.name.split("[")[0]
        if not surface:
            raise InvalidContact(f"contact {c.name!r} does not name a robot surface")
        joint = model.frames[robot.frame_id(surface)].parentJoint
        M = data.oMi[joint]
        f_local = M.rotation.T @ f
        r_local = M.rotation.T @ (c.position - M.translation)
        fext[joint] += pin.Force(f_local, np.cross(r_local, f_local))
    return np.array(pin.rnea(model, data, q, np.asarray(v, float), np.asarray(a, float), fext))


def torque_ratios(robot, tau: np.ndarray) -> np.ndarray:
    """Shape (nv - 6,): |τ_i| / τ_i,max for the actuated joints."""
    return np.abs(tau[6:]) / torque_limits(robot)
