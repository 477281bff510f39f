"""quadprog's exact dual active set (Goldfarb-Idnani) on a `Problem`: the one module that calls quadprog.

Its users: the IK step (`mcwcm.robots.ik_step`), the force split
(`mcwcm.controllers.control.force_distribution`), the rehearsal's and the receding horizon's
QPs, the elastic joint box, and `DenseQP` when proxsuite stops at its iteration cap. quadprog
takes inequalities C x >= d only, the first `meq` of them held as equalities; `QuadprogForm`
writes a `Problem` that way (once, for a force split that changes only b) and reads the
multipliers back in proxsuite's signs, and `active_set_solve` is the two in one call.

A failure is a `Solution` with `solved` False and the status saying which: constraints
quadprog calls inconsistent (infeasible), a cost that is not strictly convex, or an answer that
is not finite (quadprog may give NaN on a degenerate problem), with quadprog's own message.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from .problem import INFINITY, Problem, Solution

#: An answer quadprog reports as optimal, and finite.
SOLVED = "ACTIVE_SET_SOLVED"
#: quadprog's "constraints are inconsistent, no solution": the problem is infeasible.
INCONSISTENT = "ACTIVE_SET_INCONSISTENT"
#: quadprog's "matrix G is not positive definite": P is not strictly convex.
NOT_CONVEX = "ACTIVE_SET_NOT_CONVEX"
#: quadprog answered, but not with finite numbers (degenerate problems).
NOT_FINITE = "ACTIVE_SET_NOT_FINITE"
#: Bounds closer than this (in their own units) are one equality: quadprog calls two opposite
#: inequalities on the same row inconsistent.
EQUAL_BOUNDS_TOL = 1e-12


def active_set_solve(problem: Problem) -> Solution:
    """The QP by quadprog's exact dual active set, multipliers in proxsuite's signs (see `QuadprogForm`).

    For the ticks proxsuite leaves at MAX_ITER on a problem that has an answer (its ADMM stalls on
    ill-conditioned ones), and for every QP solved cold and exactly.
    """
    return QuadprogForm.of(problem).solve()


@dataclass(frozen=True, eq=False)
class QuadprogForm:
    """A `Problem` written as quadprog takes it, built once for problems that differ only in b.

    Rows with an absent bound (±INFINITY) are left out; a box entry or row with equal bounds
    becomes an equality. quadprog gets, in this order: the equalities A x = b, the rows with equal
    bounds, the fixed box entries, then C's lower bounds, C's upper bounds, the box's lower bounds
    and the box's upper bounds. P is symmetrised (½ (P + Pᵀ), which leaves a symmetric P as it is).

    Attributes:
        problem: The problem.
        G: Shape (n, n): ½ (P + Pᵀ).
        rows: Shape (m, n): every constraint as rows x >= rhs, the first `meq` held as equalities.
        rhs: Shape (m,): their right-hand side; its first n_eq entries are b.
        meq: Equalities among the rows.
        tight: Shape (n_in,) bool: the rows of C with equal bounds.
        fixed: Shape (n,) bool: the box entries with equal bounds.
        one_sided: (block, row indices, sign) per group of one-sided rows, in their order: block 0
            is C, 1 the box; sign turns quadprog's multiplier into proxsuite's.
    """

    problem: Problem
    G: np.ndarray
    rows: np.ndarray
    rhs: np.ndarray
    meq: int
    tight: np.ndarray
    fixed: np.ndarray
    one_sided: tuple

    @classmethod
    def of(cls, problem: Problem) -> QuadprogForm:
        """The form of `problem` (see the class docstring)."""
        p = problem
        C, lower, upper, l_box, u_box = p.C, p.lower, p.upper, p.l_box, p.u_box
        n = p.P.shape[0]
        fixed = np.zeros(n, dtype=bool) if l_box is None else (u_box - l_box) < EQUAL_BOUNDS_TOL
        tight = np.abs(upper - lower) < EQUAL_BOUNDS_TOL  # a row with equal bounds: an equality, for the same reason
        eye = np.eye(n)
        rows = [p.A, C[tight], eye[fixed]]
        rhs = [p.b, lower[tight], l_box[fixed] if l_box is not None else np.zeros(0)]
        one_sided = []
        blocks = [(C, lower, upper, (np.abs(lower) < INFINITY) & ~tight, (np.abs(upper) < INFINITY) & ~tight, 0)]
        if l_box is not None:
            blocks.append((eye, l_box, u_box, (np.abs(l_box) < INFINITY) & ~fixed, (np.abs(u_box) < INFINITY) & ~fixed, 1))
        for M, lo, up, has_lo, has_up, block in blocks:
            rows += [M[has_lo], -M[has_up]]  # M_i x >= lo_i and -M_i x >= -up_i
            rhs += [lo[has_lo], -up[has_up]]
            one_sided += [(block, np.flatnonzero(has_lo), -1.0), (block, np.flatnonzero(has_up), 1.0)]
        meq = p.A.shape[0] + int(tight.sum()) + int(fixed.sum())
        return cls(p, 0.5 * (p.P + p.P.T), np.vstack(rows), np.concatenate(rhs), meq, tight, fixed, tuple(one_sided))

    def solve(self, b: np.ndarray | None = None) -> Solution:
        """Solve, with `b` (Shape (n_eq,)) in place of the problem's b when given."""
        p, n_eq = self.problem, self.problem.A.shape[0]
        rhs = self.rhs if b is None else np.concatenate([b, self.rhs[n_eq:]])
        solved = p if b is None else lambda: replace(self.problem, b=b)  # built only when its KKT residuals are read
        x, lam, iterations, status, message = _quadprog(self.G, -p.q, self.rows, rhs, self.meq)
        n, n_in, boxed = p.P.shape[0], p.C.shape[0], p.l_box is not None
        if status != SOLVED:
            return Solution(x, np.zeros(n_eq), np.zeros(n_in), np.zeros(n) if boxed else None, False, status, iterations,
                            solved, message)
        y = -lam[:n_eq]
        z_in, z_box = np.zeros(n_in), (np.zeros(n) if boxed else None)
        n_tight = int(self.tight.sum())
        z_in[self.tight] = -lam[n_eq:n_eq + n_tight]
        if z_box is not None:
            z_box[self.fixed] = -lam[n_eq + n_tight:self.meq]
        start = self.meq
        for block, index, sign in self.one_sided:
            target = z_in if block == 0 else z_box
            target[index] += sign * lam[start:start + index.size]
            start += index.size
        return Solution(x, y, z_in, z_box, True, SOLVED, iterations, solved)


def _quadprog(G: np.ndarray, a: np.ndarray, rows: np.ndarray, rhs: np.ndarray, meq: int) -> tuple:
    """The call of quadprog: argmin ½ xᵀ G x - aᵀ x s.t. rows x >= rhs, the first `meq` rows held as equalities.

    Args:
        G: Shape (n, n), symmetric positive definite (quadprog reads its upper triangle).
        a: Shape (n,).
        rows: Shape (m, n).
        rhs: Shape (m,).
        meq: How many of the first rows are equalities.

    Returns:
        (x Shape (n,), multipliers Shape (m,) (>= 0 on the inequalities), iterations, status,
        message): status `SOLVED`, or `INCONSISTENT`, `NOT_CONVEX` (x NaN, no multipliers) or
        `NOT_FINITE` (quadprog's x as it gave it), with quadprog's message.
    """
    import quadprog

    n = G.shape[0]
    try:
        x, _, _, iterations, lam, _ = quadprog.solve_qp(G, a, rows.T, rhs, meq)
    except ValueError as exc:
        status = INCONSISTENT if "inconsistent" in str(exc) else NOT_CONVEX
        return np.full(n, np.nan), np.zeros(rows.shape[0]), 0, status, str(exc)
    if not np.all(np.isfinite(x)):
        return x, lam, int(iterations[0]), NOT_FINITE, "quadprog's answer is not finite"
    return x, lam, int(iterations[0]), SOLVED, ""
