"""The baseline whole-body QP, TSID-style: q̈ and the contact forces as variables.

Variables x = [q̈; φ], φ Shape (3 n,) the contact forces in units of the robot's weight
(f = m |g| φ, which keeps the columns of one scale).

    minimise   Σ_tasks w |A q̈ - b|² + ε |q̈|² + ε_f |φ|²
    subject to J_s q̈ + J̇_s v = 0                          every surface in contact, strict tasks
               M_b q̈ + h_b = J_c,bᵀ f                       the floating base's Newton-Euler (6 rows)
               a_ij · φ_i >= 0                              each face of each friction pyramid
               -τ_max <= M_j q̈ + h_j - J_c,jᵀ f <= τ_max    with `torque_limits` only
               q̈_min <= q̈_j <= q̈_max                                 elastic when they cannot be met

Same tasks, weights and bounds as `WholeBodyQP`; the pyramids' faces replace the WCM. With
`torque_limits=True` it is the controller that keeps every motor within its URDF effort limit.
"""

from __future__ import annotations

import numpy as np

from mcwcm.robots.configuration import base_rows, joint_rows

from ..solvers.qp_solver import INFINITY
from .acceleration_problem import contact_wrench, cost_and_constraints, fallback_acceleration
from .force_distribution import stacked_pyramid_faces
from .limits import JointLimits
from .limits.elastic_bounds import ElasticQP
from .qp_step import QPStep
from .tasks import TaskSettings
from .torques import ContactPoints, point_jacobians
from .torques import torque_limits as effort_limits

#: ε_f: the forces' weight, in (units of weight)⁻². Small against the tasks, so the motion is the
#: WCM controller's; it picks the least-squares forces among those that make it.
FORCE_REGULARIZATION = 1e-3


class ForceQP:
    """The force-variable controller QP (see the module docstring).

    Args:
        robot: The robot.
        contact_sets: Per phase, its `ContactSet` (each contact knows its `surface`).
        settings: Gains, weights, priorities (as `WholeBodyQP`'s).
        dt: Control period, seconds.
        torque_limits: Add the motors' effort limits as constraints.
    """

    def __init__(self, robot, contact_sets, settings: TaskSettings | None = None, dt: float = 1e-3,
                 torque_limits: bool = False) -> None:
        self.robot, self.contact_sets = robot, list(contact_sets)
        self.settings = settings or TaskSettings()
        self.tasks = self.settings.tasks(robot.mass)
        self.dt, self.torque_limits = dt, torque_limits
        self.weight = robot.weight
        self._points = [ContactPoints(cs) for cs in self.contact_sets]
        self._faces = [stacked_pyramid_faces(cs)[0] for cs in self.contact_sets]
        self._tau_max = effort_limits(robot)
        self.limits = JointLimits(robot)
        self._qp = ElasticQP()

    def solve(self, terms, ref) -> QPStep:
        """This tick's q̈, forces and torques for the measured `terms` (with M and h) and `ref`."""
        import pinocchio as pin

        model, data = self.robot.model, self.robot.data
        M = pin.crba(model, data, terms.q)
        M = np.triu(M) + np.triu(M, 1).T
        h = np.asarray(pin.nonLinearEffects(model, data, terms.q, terms.v))
        Jc = point_jacobians(terms, self._points[ref.phase])  # Shape (3n, nv)
        nv, nf = terms.v.shape[0], Jc.shape[0]
        Hq, gq, Aq, bq, lo, hi = cost_and_constraints(self.tasks, self.settings.regularization, self.limits, terms, ref.contacts,
                                                  ref, self.dt, self.settings.contact_gains)
        H = np.zeros((nv + nf, nv + nf))
        H[:nv, :nv] = Hq
        H[nv:, nv:] = FORCE_REGULARIZATION * np.eye(nf)
        g = np.concatenate([gq, np.zeros(nf)])
        JcT = self.weight * Jc.T  # generalized force per unit of φ
        A = np.vstack([np.hstack([Aq, np.zeros((Aq.shape[0], nf))]), np.hstack([base_rows(M), -base_rows(JcT)])])
        b = np.concatenate([bq, -base_rows(h)])
        faces = self._faces[ref.phase]
        C = [np.hstack([np.zeros((faces.shape[0], nv)), faces])]
        l_in, u_in = [np.zeros(faces.shape[0])], [np.full(faces.shape[0], INFINITY)]
        if self.torque_limits:
            C.append(np.hstack([joint_rows(M), -joint_rows(JcT)]))
            l_in.append(-self._tau_max - joint_rows(h))
            u_in.append(self._tau_max - joint_rows(h))
        C, l_in, u_in = np.vstack(C), np.concatenate(l_in), np.concatenate(u_in)
        lower = np.concatenate([lo, np.full(nf, -INFINITY)])
        upper = np.concatenate([hi, np.full(nf, INFINITY)])
        sol, x, slack = self._qp.solve(ref.phase, H, g, A, b, C, l_in, u_in, lower, upper)
        if not sol.solved:
            qdd = fallback_acceleration(terms, ref.contacts)
            return QPStep(qdd, contact_wrench(terms, qdd, self.robot.mass), None, sol)
        qdd, phi = x[:nv], x[nv:]
        tau = joint_rows(M) @ qdd + joint_rows(h) - joint_rows(JcT) @ phi
        return QPStep(qdd, contact_wrench(terms, qdd, self.robot.mass), self.weight * phi.reshape(-1, 3), sol, tau, slack)

