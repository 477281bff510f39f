"""What a control tick's QP returns, and the interface both whole-body QPs satisfy.

`WholeBodyQP` (q̈ alone, the WCM on the centroidal momentum rate) and `ForceQP` (q̈ and the
contact forces, TSID-style) are interchangeable in `WholeBodyController`: each is a
`WholeBodyQPSolver`, built for a robot and its phases, solving one tick from the dynamics terms
and the reference.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np

from ..solvers.qp_solver import QPSolution


@dataclass(frozen=True, eq=False)
class QPStep:
    """One tick's QP answer.

    Attributes:
        qdd: Shape (nv,): the joint accelerations chosen (the fallback's when not solved).
        wrench: Shape (6,): the contact wrench they need, [F; M] about the CoM, world frame.
        forces: Shape (n, 3) or None: contact forces, when the QP has them as variables.
        solution: proxsuite's `QPSolution` (status, iterations, multipliers, KKT residuals), of
            the whole problem as the module docstring states it.
        torques: Shape (nv - 6,) or None: joint torques, when the QP computes them.
        softened: 0, or the largest amount (rad s⁻²) by which the answer leaves a joint's bound
            on q̈: the hard problem had no answer and the bounds were made elastic
            (`limits.elastic_bounds`); `solution` is then the elastic problem's.
    """

    qdd: np.ndarray
    wrench: np.ndarray
    forces: np.ndarray | None
    solution: QPSolution
    torques: np.ndarray | None = None
    softened: float = 0.0

    @property
    def solved(self) -> bool:
        """Whether proxsuite solved it (False: `qdd` is the fallback)."""
        return self.solution.solved

    @property
    def status(self) -> str:
        """Proxsuite's status name."""
        return self.solution.status


@runtime_checkable
class WholeBodyQPSolver(Protocol):
    """What the controller asks of a whole-body QP: one tick's answer from the terms and reference.

    `terms` are the robot's dynamics terms at the measured state (`dynamics_terms`), `ref` the
    references along the plan at that time (`motion_reference.Reference`). The answer is always a
    `QPStep`: when the solver fails, `solved` is False and `qdd` is a braking fallback that keeps
    the contacts.
    """

    def solve(self, terms, ref) -> QPStep:
        """One tick: the joint accelerations (and, where the QP has them, forces and torques)."""
        ...
