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

Given the WCM controller's care for its q̈ part: the contacts' equalities are eliminated
(q̈ = q̈₀ + N z, `solvers.equality_elimination`), so proxsuite solves for [z; φ] with the base's six
Newton-Euler rows as its only equalities (the step's `solution` is that reduced problem's); the QP
in [q̈; φ] above, with elastic bounds, remains for dependent equalities or no hard answer.
"""

from __future__ import annotations

import numpy as np

from mcwcm.robots.configuration import base_rows, joint_rows, joint_slice

from ..solvers.equality_elimination import Eliminations, EqualityElimination
from ..solvers.qp_solver import INFINITY, DenseQP
from ..solvers.warm_up import warm_up
from .acceleration_problem import contact_wrench, cost_and_constraints, fallback_acceleration
from .force_distribution import stacked_pyramid_faces
from .limits import JointLimits
from .limits.elastic_bounds import ElasticQP
from .qp_step import QPStep
from .tasks import TaskSettings
from .tasks.task_cost import TaskCost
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
        self._cost = TaskCost(self.tasks)  # the fixed-shape tasks in one kernel, the rest from their rows
        self.dt, self.torque_limits = dt, torque_limits
        self.weight = robot.weight
        self._points = [ContactPoints(cs) for cs in self.contact_sets]
        self._faces = [stacked_pyramid_faces(cs)[0] for cs in self.contact_sets]
        self._tau_max = effort_limits(robot)
        self.limits = JointLimits(robot)
        self._qp = ElasticQP()
        self._eliminations = Eliminations()
        self._reduced_qps: dict = {}
        warm_up()  # the solvers' first calls in this process, here rather than in the first tick

    def solve(self, terms, ref) -> QPStep:
        """This tick's q̈, forces and torques for the measured `terms` (with M and h) and `ref`."""
        import pinocchio as pin

        model, data = self.robot.model, self.robot.data
        M = pin.crba(model, data, terms.q)
        M = np.triu(M) + np.triu(M, 1).T
        h = np.asarray(pin.nonLinearEffects(model, data, terms.q, terms.v))
        Jc = point_jacobians(terms, self._points[ref.phase])  # Shape (3n, nv)
        nv, nf = terms.v.shape[0], Jc.shape[0]
        Hq, gq, Aq, bq, lo, hi = cost_and_constraints(self._cost, self.settings.regularization, self.limits, terms, ref.contacts,
                                                  ref, self.dt, self.settings.contact_gains)
        JcT = self.weight * Jc.T  # generalized force per unit of φ
        faces = self._faces[ref.phase]
        elimination = self._eliminations(Aq.shape)
        if elimination is not None and elimination.eliminate(Aq, bq):
            step = self._reduced(ref.phase, elimination, Hq, gq, M, h, JcT, faces, lo, hi, terms)
            if step is not None:
                return step
        H = np.zeros((nv + nf, nv + nf))
        H[:nv, :nv] = Hq
        H[nv:, nv:] = FORCE_REGULARIZATION * np.eye(nf)
        g = np.concatenate([gq, np.zeros(nf)])
        A = np.vstack([np.hstack([Aq, np.zeros((Aq.shape[0], nf))]), np.hstack([base_rows(M), -base_rows(JcT)])])
        b = np.concatenate([bq, -base_rows(h)])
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

    def _reduced(self, phase: int, elimination: EqualityElimination, Hq, gq, M, h, JcT, faces, lo, hi, terms) -> QPStep | None:
        """The tick in [z; φ] with q̈ = q̈₀ + N z (the contacts' equalities eliminated, as `WholeBodyQP` does).

        The base's six Newton-Euler rows stay equalities; the faces, the torque limits and the
        joints' bounds are its rows. None when proxsuite finds no answer (the tick then solves
        the QP in q̈ with elastic bounds, as before).
        """
        N, x0 = elimination.N, elimination.x0
        nv, nz, nf = N.shape[0], N.shape[1], JcT.shape[1]
        Hr, gr = elimination.reduced_cost(Hq, gq)
        H = np.zeros((nz + nf, nz + nf))
        H[:nz, :nz] = Hr
        H[nz:, nz:] = FORCE_REGULARIZATION * np.eye(nf)
        g = np.concatenate([gr, np.zeros(nf)])
        MN, Mx0 = M @ N, M @ x0
        A = np.hstack([base_rows(MN), -base_rows(JcT)])
        b = -base_rows(h) - base_rows(Mx0)
        j = joint_slice(nv)
        C = [np.hstack([np.zeros((faces.shape[0], nz)), faces]), np.hstack([N[j], np.zeros((nv - j.start, nf))])]
        l_in = [np.zeros(faces.shape[0]), lo[j] - x0[j]]
        u_in = [np.full(faces.shape[0], INFINITY), hi[j] - x0[j]]
        if self.torque_limits:
            C.append(np.hstack([joint_rows(MN), -joint_rows(JcT)]))
            l_in.append(-self._tau_max - joint_rows(h) - joint_rows(Mx0))
            u_in.append(self._tau_max - joint_rows(h) - joint_rows(Mx0))
        C, l_in, u_in = np.vstack(C), np.concatenate(l_in), np.concatenate(u_in)
        key = (phase, nz, C.shape[0])
        qp = self._reduced_qps.get(key)
        if qp is None:
            qp = self._reduced_qps[key] = DenseQP(nz + nf, 6, C.shape[0])
        sol = qp.solve(H, g, A, b, C, l_in, u_in)
        if not sol.solved:
            return None
        qdd = x0 + N @ sol.x[:nz]
        phi = sol.x[nz:]
        tau = joint_rows(M) @ qdd + joint_rows(h) - joint_rows(JcT) @ phi
        return QPStep(qdd, contact_wrench(terms, qdd, self.robot.mass), self.weight * phi.reshape(-1, 3), sol, tau)
