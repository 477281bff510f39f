"""A QP as a value, its solution as another, and the KKT residuals of the one at the other.

    minimise ½ xᵀ P x + qᵀ x   subject to   A x = b,   lower <= C x <= upper,   l_box <= x <= u_box

in the manner of qpsolvers' `Problem` and `Solution`, with proxsuite's two-sided rows and its
signs for the multipliers. Both solvers of this layer read a `Problem` (`active_set`, quadprog) or
its arrays (`qp_solver.DenseQP`, proxsuite), and both answer a `Solution`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

#: The "no bound" stand-in on a row or a box entry (proxsuite's convention, kept by quadprog's
#: conversion, which leaves such bounds out).
INFINITY = 1e20


@dataclass(frozen=True, eq=False)
class Problem:
    """One QP's data (see the module docstring); None for a part it does not have.

    Attributes:
        P: Shape (n, n): the cost's Hessian, symmetric positive (semi)definite.
        q: Shape (n,): the cost's linear term.
        A: Shape (n_eq, n): equality rows (None: none).
        b: Shape (n_eq,): their right-hand side.
        C: Shape (n_in, n): inequality rows (None: none).
        lower: Shape (n_in,): their lower bounds (None: -INFINITY, none).
        upper: Shape (n_in,): their upper bounds (None: INFINITY, none).
        l_box: Shape (n,) or None: lower bounds on x itself.
        u_box: Shape (n,) or None: upper bounds on x itself (given with `l_box`).
    """

    P: np.ndarray
    q: np.ndarray
    A: np.ndarray | None = None
    b: np.ndarray | None = None
    C: np.ndarray | None = None
    lower: np.ndarray | None = None
    upper: np.ndarray | None = None
    l_box: np.ndarray | None = None
    u_box: np.ndarray | None = None

    def __post_init__(self) -> None:
        n = self.P.shape[0]
        if self.A is None:
            object.__setattr__(self, "A", np.zeros((0, n)))
        if self.b is None:
            object.__setattr__(self, "b", np.zeros(0))
        if self.C is None:
            object.__setattr__(self, "C", np.zeros((0, n)))
        m = self.C.shape[0]
        if self.lower is None:
            object.__setattr__(self, "lower", np.zeros(0) if m == 0 else np.full(m, -INFINITY))
        if self.upper is None:
            object.__setattr__(self, "upper", np.zeros(0) if m == 0 else np.full(m, INFINITY))


@dataclass(frozen=True, eq=False)
class Solution:
    """One solve.

    Attributes:
        x: Shape (n,): the primal answer (not to be used unless `solved`).
        y: Shape (n_eq,): multipliers of A x = b.
        z: Shape (n_in,): multipliers of l <= C x <= u (positive on an active upper bound).
        z_box: Shape (n,) or None: multipliers of the box.
        solved: True when the solver reports an optimum.
        status: The solver's status name (e.g. ``"PROXQP_SOLVED"``, ``"ACTIVE_SET_SOLVED"``,
            ``"ACTIVE_SET_INCONSISTENT"``).
        iterations: The solver's iteration count.
        problem: The `Problem` it solved, or a function returning it (built only when `kkt` is read).
        message: The solver's own words when it failed (quadprog's `ValueError`), else empty.
    """

    x: np.ndarray
    y: np.ndarray
    z: np.ndarray
    z_box: np.ndarray | None
    solved: bool
    status: str
    iterations: int
    problem: Problem | Callable[[], Problem] | None = field(repr=False, default=None)
    message: str = ""

    @cached_property
    def kkt(self) -> dict:
        """The KKT residuals, computed when first read (not in the tick).

        ``{"stationarity", "equality", "inequality", "complementarity"}``, each the largest
        absolute residual (see `kkt_residuals`).
        """
        return kkt_residuals(self.problem() if callable(self.problem) else self.problem, self)


class DeferredSolution(Solution):
    """A `Solution` whose multipliers (y, z, z_box) are computed when first read.

    A control tick reads only x and the status; the multipliers of the problem it states (not of
    the smaller one it solved, `equality_elimination`) cost a few products more, paid only by a
    caller who asks for them (`kkt`, say).

    Args:
        x, solved, status, iterations, problem: As `Solution`'s.
        multipliers: Returns (y, z, z_box), as `Solution` holds them.
    """

    def __init__(self, x: np.ndarray, solved: bool, status: str, iterations: int,
                 problem: Problem | Callable[[], Problem] | None, multipliers: Callable[[], tuple]) -> None:
        for name, value in (("x", x), ("solved", solved), ("status", status), ("iterations", iterations),
                            ("problem", problem), ("message", ""), ("_multipliers", multipliers)):
            object.__setattr__(self, name, value)

    def __getattr__(self, name: str):
        """y, z and z_box, computed on the first read of any of them (the fields are unset until then)."""
        if name not in ("y", "z", "z_box"):
            raise AttributeError(name)
        for field_name, value in zip(("y", "z", "z_box"), self._multipliers(), strict=True):
            object.__setattr__(self, field_name, value)
        return self.__dict__[name]


#: The name the controllers have used for a solve.
QPSolution = Solution


def kkt_residuals(problem: Problem, solution: Solution) -> dict:
    """The largest residual of each KKT condition of `problem` at `solution`, in proxsuite's signs.

    Stationarity: P x + q + Aᵀ y + Cᵀ z (+ z_box) = 0. Feasibility: A x = b and l <= C x <= u
    (and the box). Complementarity: a multiplier is zero unless its row is on the bound its sign
    says (positive: upper, negative: lower); measured as |z| times the distance to that bound,
    or |z| itself when that bound is ±INFINITY (absent).
    """
    p, x, z = problem, solution.x, solution.z
    C, lower, upper = p.C, p.lower, p.upper
    station = p.P @ x + p.q + p.A.T @ solution.y + C.T @ z
    violations = [np.abs(p.A @ x - p.b)]
    comp = [_complementarity(C @ x, lower, upper, z)]
    if solution.z_box is not None:
        station = station + solution.z_box
        violations.append(np.maximum(np.maximum(p.l_box - x, x - p.u_box), 0.0))
        comp.append(_complementarity(x, p.l_box, p.u_box, solution.z_box))
    if C.shape[0]:
        violations.append(np.maximum(np.maximum(lower - C @ x, C @ x - upper), 0.0))
    return {"stationarity": _max(station), "equality": _max(violations[0]),
            "inequality": max((_max(v) for v in violations[1:]), default=0.0), "complementarity": max(map(_max, comp))}


def _complementarity(value: np.ndarray, lower: np.ndarray, upper: np.ndarray, z: np.ndarray) -> np.ndarray:
    if not value.size:
        return value
    bound = np.where(z > 0, upper, lower)
    gap = np.abs(np.where(z > 0, upper - value, value - lower))
    # a multiplier pushing on a bound that is not there (±INFINITY) must itself vanish
    return np.where(np.abs(bound) >= INFINITY, np.abs(z), np.abs(z) * gap)


def _max(v: np.ndarray) -> float:
    return float(np.max(np.abs(v))) if v.size else 0.0
