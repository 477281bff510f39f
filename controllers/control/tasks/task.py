"""What every task shares: its rows in q̈ (`TaskRows`) and the `Task` Protocol the QPs read."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np


@dataclass(frozen=True, eq=False)
class TaskRows:
    """One block of a task's rows, A q̈[cols] = b (the other columns of q̈ do not enter).

    Attributes:
        cols: The slice of q̈ it acts on.
        A: Shape (r, len(cols)), or None for the identity.
        b: Shape (r,), in the task's units (m s⁻², rad s⁻², ...).
    """

    cols: slice
    A: np.ndarray | None
    b: np.ndarray

    def matrix(self, nv: int) -> np.ndarray:
        """A on all of q̈, Shape (r, nv)."""
        out = np.zeros((self.b.shape[0], nv))
        out[:, self.cols] = np.eye(self.b.shape[0]) if self.A is None else self.A
        return out


@runtime_checkable
class Task(Protocol):
    """A task of the whole-body QP.

    Attributes:
        name: Its name, as `TaskSettings` knows it (``com``, ``posture``, ...).
        weight: Its weight per unit of its squared residual (ignored when strict).
        strict: Held exactly, as an equality constraint of first priority.
    """

    name: str
    weight: float
    strict: bool

    def rows(self, terms, ref) -> tuple[TaskRows, ...]:
        """Its rows at the measured `terms` (`DynamicsTerms`) for the `Reference` (none: not active)."""
        ...
