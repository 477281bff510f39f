"""The prioritised IK step: level 1 exactly as far as the hard rows allow, level 2 only in its null
space, the box and the inequalities held on both levels, and a softened answer when they clash."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import assert_close

from mcwcm.exceptions import SolverError
from mcwcm.robots.ik_step import prioritised_step

BIG = 1e3  # a box that never binds


def _free(n):
    return np.zeros((0, n)), np.zeros(0), np.full(n, -BIG), np.full(n, BIG)


def test_level_one_is_met_and_level_two_uses_only_what_it_leaves():
    A, e = np.array([[1.0, 0.0, 0.0]]), np.array([1.0])
    B, f = np.eye(3), np.array([5.0, 2.0, 3.0])  # level 2 also wants x0 = 5: it may not have it
    C, d, lo, hi = _free(3)
    x = prioritised_step(A, e, 1e-9, B, f, C, d, lo, hi)
    assert_close(x, [1.0, 2.0, 3.0], atol=1e-5, what="x")


def test_hard_inequality_holds_and_level_one_bends_around_it():
    # level 1 wants x0 = 1 and level 2 wants x1 = 0, but x0 + x1 <= 0.5 is hard
    A, e = np.array([[1.0, 0.0]]), np.array([1.0])
    B, f = np.eye(2), np.zeros(2)
    C, d = np.array([[-1.0, -1.0]]), np.array([-0.5])
    x = prioritised_step(A, e, 1e-9, B, f, C, d, np.full(2, -BIG), np.full(2, BIG))
    assert C @ x >= d - 1e-9
    assert x[0] == pytest.approx(1.0, abs=1e-5)  # level 1 met by moving x1, which level 2 did not want
    assert x[1] == pytest.approx(-0.5, abs=1e-5)


def test_the_box_bounds_both_levels():
    A, e = np.array([[1.0, 1.0]]), np.array([1.0])
    B, f = np.eye(2), np.array([0.0, 5.0])
    C, d = np.zeros((0, 2)), np.zeros(0)
    lo, hi = np.full(2, -0.2), np.full(2, 0.3)
    x = prioritised_step(A, e, 1e-4, B, f, C, d, lo, hi)
    assert np.all(x >= lo - 1e-12) and np.all(x <= hi + 1e-12)
    assert x.sum() == pytest.approx(0.6, abs=1e-6)  # level 1 as far as the box lets it: both at 0.3


def test_a_level_that_is_not_strictly_convex_is_a_solver_error():
    A, e = np.array([[1.0, 1.0]]), np.array([1.0])
    C, d, lo, hi = _free(2)
    with pytest.raises(SolverError, match="damping") as caught:
        prioritised_step(A, e, 1e-12, np.eye(2), np.zeros(2), C, d, lo, hi)
    assert caught.value.solver == "quadprog"


def test_damping_shortens_a_level_one_step():
    A, e = np.array([[1.0]]), np.array([1.0])
    C, d, lo, hi = _free(1)
    x = prioritised_step(A, e, 1.0, np.zeros((0, 1)), np.zeros(0), C, d, lo, hi)
    assert x[0] == pytest.approx(0.5)  # (AᵀA + λ²) x = Aᵀe with λ = 1


def test_inequalities_out_of_reach_of_the_box_become_targets():
    # x0 >= 5 cannot hold with |x| <= 1: the row joins level 1 as a target, the step heads for it,
    # and level 2 (which wants x = 0) may not undo that
    A, e = np.array([[0.0, 1.0]]), np.array([0.5])
    C, d = np.array([[1.0, 0.0]]), np.array([5.0])
    x = prioritised_step(A, e, 1e-6, np.eye(2), np.zeros(2), C, d, np.full(2, -1.0), np.full(2, 1.0))
    assert x[0] == pytest.approx(1.0, abs=1e-6)  # as far toward the row as the box allows
    assert x[1] == pytest.approx(0.5, abs=1e-4)
