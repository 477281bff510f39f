"""The tasks' weighted cost ½ q̈ᵀ H q̈ + gᵀ q̈, the four fixed-shape tasks in one compiled pass.

The cost is Σ_tasks w |A q̈ - b|² + ε |q̈|², written (up to a factor 2) as H = Dᵀ diag(w) D +
diag(δ) and g = -Dᵀ diag(w) d - (δ's right-hand sides): the dense rows on all of q̈ stacked into
one D, d with a weight per row, the identity blocks on H's diagonal.

The CoM, angular momentum, posture and base tasks have the same shapes every tick (the rows of
A_g / m, the identity on the joints, the identity on q̈[3:6]), so `TaskCost` computes their
feedback laws and their share of H and g in one kernel call, from the tick's `DynamicsTerms` and
`Reference` (`_fixed_tasks`: the same arithmetic as their `rows`, so H and g are the generic
sum's to rounding; tests/test_tasks.py holds them to 1e-13). Every other task (the swing task, whose rows come and go
with the phase, and any task of a caller's) is summed from its `rows` (`Task` Protocol): its
dense blocks join D, its identity blocks the diagonal. A strict task's rows are equalities.
"""

from __future__ import annotations

import numpy as np

from mcwcm.robots.configuration import BASE_NV, joint_positions, joint_rows

from ...compiled import ANY_MATRIX, MATRIX, OUT_VECTOR, VECTOR, kernel
from .angular_momentum_task import AngularMomentumTask
from .base_orientation_task import BaseOrientationTask
from .com_task import CoMTask
from .feedback import pd_acceleration, rotation_error
from .posture_task import PostureTask
from .task import Task

#: The rows of A_g: the momentum's linear (3) and angular (3) parts, the CoM and angular momentum tasks' rows.
CENTROIDAL_ROWS = 6
#: The tasks `_fixed_tasks` computes, in the order of its parameters.
FIXED_TASKS = (CoMTask, AngularMomentumTask, PostureTask, BaseOrientationTask)


class TaskCost:
    """The cost of a tuple of tasks (see the module docstring).

    Args:
        tasks: The QP's tasks (`TaskSettings.tasks`, or any `Task`), summed in this order.
        compiled: Compute the fixed-shape tasks (`FIXED_TASKS`, each at most once and not strict)
            in one kernel; False: every task from its `rows` (the reference the kernel is tested
            against).

    Attributes:
        tasks: The tasks.
        rows_tasks: The tasks summed from their `rows` (all of them when nothing is compiled).
    """

    def __init__(self, tasks: tuple[Task, ...], compiled: bool = True) -> None:
        self.tasks = tuple(tasks)
        fixed = [t for t in self.tasks if type(t) in FIXED_TASKS and not t.strict] if compiled else []
        masses = {t.mass for t in fixed if hasattr(t, "mass")}
        if len({type(t) for t in fixed}) != len(fixed) or len(masses) > 1:  # a task twice, or two masses: rows only
            fixed = []
        self.rows_tasks = tuple(t for t in self.tasks if not any(t is f for f in fixed))
        self._parameters = _parameters({type(t): t for t in fixed}) if fixed else None
        self._rows_only = TaskCost(self.tasks, compiled=False) if fixed else None

    def __call__(self, terms, ref, regularization: float):
        """(H Shape (nv, nv), g (nv,), strict rows A (s, nv), b (s,)): the tick's cost and its strict tasks' rows."""
        nv = terms.v.shape[0]
        diagonal = np.full(nv, regularization)
        g = np.zeros(nv)
        dense_A, dense_b, row_weights, partial, strict_A, strict_b = [], [], [], [], [], []
        for task in self.rows_tasks:
            w = task.weight
            for block in task.rows(terms, ref):
                if task.strict:
                    strict_A.append(block.matrix(nv))
                    strict_b.append(block.b)
                elif block.A is None:  # the identity on its columns
                    diagonal[block.cols] += w
                    g[block.cols] -= w * block.b
                elif block.cols.start == 0 and block.cols.stop == nv:
                    dense_A.append(block.A)
                    dense_b.append(block.b)
                    row_weights += [w] * block.b.shape[0]
                else:
                    partial.append((w, block))
        D = np.concatenate(dense_A) if dense_A else np.zeros((0, nv))
        d = np.concatenate(dense_b) if dense_b else np.zeros(0)
        w = np.array(row_weights, dtype=float)
        if self._parameters is not None:
            try:
                H = self._fixed(terms, ref, D, d, w, diagonal, g)
            except TypeError:  # an array the kernel is not typed for (another dtype or layout): every task from its rows
                return self._rows_only(terms, ref, regularization)
        elif D.shape[0]:
            H = normal_equations(D, d, w, diagonal, g)
        else:
            H = np.diag(diagonal)
        for w, block in partial:
            c = block.cols
            H[c, c] += w * (block.A.T @ block.A)
            g[c] -= w * (block.A.T @ block.b)
        return H, g, strict_A, strict_b

    def _fixed(self, terms, ref, D, d, w, diagonal, g) -> np.ndarray:
        """`_fixed_tasks` on this tick (raises TypeError, having changed nothing, for arrays it is not typed for)."""
        return _fixed_tasks(self._parameters, terms.centroidal_map, terms.centroidal_drift, terms.momentum, terms.com,
                            terms.com_velocity, joint_positions(terms.q), terms.v, joint_rows(terms.v), ref.com,
                            ref.com_velocity, ref.com_acceleration, ref.angular_momentum_rate, ref.posture,
                            ref.posture_velocity, ref.posture_acceleration,
                            terms.base_rotation, terms.base_angular_velocity, ref.base.rotation, ref.base.velocity,
                            ref.base.acceleration, D, d, w, diagonal, g)


def _parameters(fixed: dict) -> np.ndarray:
    """The fixed tasks' weights and gains as `_fixed_tasks` reads them (weight 0: the task is absent)."""
    com, momentum = fixed.get(CoMTask), fixed.get(AngularMomentumTask)
    posture, base = fixed.get(PostureTask), fixed.get(BaseOrientationTask)
    mass = next((t.mass for t in (com, momentum) if t is not None), 1.0)
    p = [mass, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
    if com is not None:
        p[1:4] = com.weight, *com.gains
    if momentum is not None:
        p[4:6] = momentum.weight, momentum.gain
    if posture is not None:
        p[6:9] = posture.weight, *posture.gains
    if base is not None:
        p[9:12] = base.weight, *base.gains
    return np.array(p, dtype=float)


@kernel(MATRIX, VECTOR, VECTOR, OUT_VECTOR, OUT_VECTOR)
def normal_equations(D, d, w, diagonal, g):
    """H = Dᵀ diag(w) D + diag(diagonal), Shape (nv, nv); g -= Dᵀ diag(w) d in place (D Shape (r, nv))."""
    WD = np.empty_like(D)
    for i in range(D.shape[0]):
        WD[i] = D[i] * w[i]
    H = D.T @ WD
    for i in range(H.shape[0]):
        H[i, i] += diagonal[i]
    g -= WD.T @ d
    return H


@kernel(VECTOR, MATRIX, VECTOR, VECTOR, VECTOR, VECTOR, VECTOR, VECTOR, VECTOR, VECTOR, VECTOR, VECTOR, VECTOR, VECTOR,
        VECTOR, VECTOR, ANY_MATRIX, VECTOR, ANY_MATRIX, VECTOR, VECTOR, MATRIX, VECTOR, VECTOR, OUT_VECTOR, OUT_VECTOR)
def _fixed_tasks(p, Ag, drift_g, momentum, com, com_velocity, q_joints, v, v_joints, com_ref, com_velocity_ref, com_acceleration_ref,
                 momentum_rate_ref, posture, posture_velocity, posture_acceleration, R, omega_base, R_ref, base_velocity,
                 base_acceleration, D, d, w, diagonal, g):
    """H, with g and the diagonal updated in place, for the fixed-shape tasks plus the dense rows (D, d, w).

    p: `_parameters` (mass kg; then weight and gains of the CoM, angular momentum, posture and
    base tasks). The rows and right-hand sides are each task's `rows`, in `TaskCost`'s order:
    posture and base on the diagonal and in g first, then D = [A_g,lin / m; A_g,ang / m; D] with
    d = [CoM PD - Ȧ_g,lin v / m; (L̇* - K L - Ȧ_g,ang v) / m; d] through `normal_equations`.
    """
    m = p[0]
    nv = v.shape[0]
    w_posture, w_base = p[6], p[9]
    if w_posture != 0.0:  # posture: the identity on the joints, the PD law of each joint
        b = pd_acceleration(posture_acceleration, posture - q_joints, posture_velocity, v_joints, p[7], p[8])
        for j in range(nv - BASE_NV):
            diagonal[BASE_NV + j] += w_posture
            g[BASE_NV + j] -= w_posture * b[j]
    if w_base != 0.0:  # the base: the identity on q̈[3:6], Rᵀ times the world PD law of its turn
        omega = np.empty(3)  # R ω_b, the base's angular velocity in world axes (3 x 3 products written out:
        for i in range(3):  # R may be a view)
            omega[i] = R[i, 0] * omega_base[0] + R[i, 1] * omega_base[1] + R[i, 2] * omega_base[2]
        b = pd_acceleration(base_acceleration[3:], rotation_error(R, R_ref), base_velocity[3:], omega, p[10], p[11])
        for j in range(3):
            diagonal[3 + j] += w_base
            g[3 + j] -= w_base * (R[0, j] * b[0] + R[1, j] * b[1] + R[2, j] * b[2])  # (Rᵀ b)_j
    r, c = D.shape[0], CENTROIDAL_ROWS
    all_D = np.empty((c + r, nv))
    all_d = np.empty(c + r)
    all_w = np.empty(c + r)
    for i in range(c):
        all_D[i] = Ag[i] / m
    com_b = pd_acceleration(com_acceleration_ref, com_ref - com, com_velocity_ref, com_velocity, p[2], p[3])
    for i in range(3):
        all_d[i] = com_b[i] - drift_g[i] / m
        all_d[3 + i] = (momentum_rate_ref[i] - p[5] * momentum[3 + i] - drift_g[3 + i]) / m
        all_w[i], all_w[3 + i] = p[1], p[4]
    all_D[c:] = D
    all_d[c:] = d
    all_w[c:] = w
    return normal_equations(all_D, all_d, all_w, diagonal, g)
