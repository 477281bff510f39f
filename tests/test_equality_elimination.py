"""The equalities eliminated (`EqualityElimination`) and multipliers read on demand (`DeferredSolution`):
against their definitions, the equality QP's KKT system and quadprog."""

import numpy as np
import pytest

from mcwcm.controllers.solvers import Problem, active_set_solve, kkt_residuals
from mcwcm.controllers.solvers.equality_elimination import EqualityElimination
from mcwcm.controllers.solvers.problem import DeferredSolution


def _kkt(H, g, A, b):
    """[x; y] of min ½ xᵀ H x + gᵀ x, A x = b, from its KKT system (H x + g + Aᵀ y = 0)."""
    e = A.shape[0]
    K = np.block([[H, A.T], [A, np.zeros((e, e))]])
    return np.linalg.solve(K, np.concatenate([-g, b]))


def _equality_qp(rng, n, e):
    M = rng.normal(size=(n, n))
    H = M @ M.T + 0.1 * np.eye(n)
    return H, rng.normal(size=n), rng.normal(size=(e, n)), rng.normal(size=e)


@pytest.mark.parametrize(("n", "e"), [(38, 24), (38, 18), (35, 24), (10, 1), (6, 5)])
def test_the_particular_answer_meets_the_equalities_and_the_basis_spans_what_they_leave(n, e):
    rng = np.random.default_rng(n + e)
    for _ in range(20):
        A, b = rng.normal(size=(e, n)), rng.normal(size=e)
        el = EqualityElimination(e, n)
        assert el.eliminate(A, b)
        N, x0 = el.N, el.x0
        assert N.shape == (n, n - e)
        np.testing.assert_allclose(A @ x0, b, atol=1e-10)
        np.testing.assert_allclose(A @ N, 0.0, atol=1e-10)
        np.testing.assert_allclose(N.T @ N, np.eye(n - e), atol=1e-12)  # orthonormal
        np.testing.assert_allclose(N.T @ x0, 0.0, atol=1e-10)  # x₀ is the answer nearest the origin
        np.testing.assert_allclose(x0, np.linalg.lstsq(A, b, rcond=None)[0], atol=1e-10)
        np.testing.assert_array_equal(el.basis, np.column_stack([N, x0]))


def test_dependent_equalities_are_refused_not_eliminated():
    rng = np.random.default_rng(2)
    A = rng.normal(size=(6, 12))
    for dependent in (np.vstack([A, A[2]]), np.vstack([A, A[0] + A[3]]), np.vstack([A, A[1] * (1 + 1e-15)])):
        assert not EqualityElimination(7, 12).eliminate(dependent, rng.normal(size=7))
    nan = A.copy()
    nan[0, 0] = np.nan
    assert not EqualityElimination(6, 12).eliminate(nan, np.zeros(6))


def test_no_equality_leaves_everything_free():
    el = EqualityElimination(0, 5)
    assert el.eliminate(np.zeros((0, 5)), np.zeros(0))
    np.testing.assert_array_equal(el.N, np.eye(5))
    np.testing.assert_array_equal(el.x0, np.zeros(5))
    with pytest.raises(ValueError, match="n_eq < n"):
        EqualityElimination(5, 5)


def test_the_reduced_optimum_and_its_multipliers_are_the_equality_qps():
    """min ½ xᵀ H x + gᵀ x, A x = b: in z, then back; against the KKT solve and quadprog."""
    rng = np.random.default_rng(3)
    for n, e in ((38, 24), (20, 6), (9, 4)):
        H, g, A, b = _equality_qp(rng, n, e)
        el = EqualityElimination(e, n)
        assert el.eliminate(A, b)
        N, x0 = el.N, el.x0
        z = np.linalg.solve(N.T @ H @ N, -N.T @ (H @ x0 + g))
        x = x0 + N @ z
        y = el.multipliers_map()(H @ x + g)
        np.testing.assert_allclose(H @ x + g + A.T @ y, 0.0, atol=1e-9)  # stationarity, proxsuite's sign
        s = _kkt(H, g, A, b)
        np.testing.assert_allclose(s[:n], x, atol=1e-9)
        np.testing.assert_allclose(s[n:], y, atol=1e-8)
        exact = active_set_solve(Problem(H, g, A, b))
        np.testing.assert_allclose(exact.x, x, atol=1e-9)


def test_a_deferred_solution_computes_its_multipliers_once_when_first_read():
    rng = np.random.default_rng(5)
    H, g, A, b = _equality_qp(rng, 8, 3)
    s = _kkt(H, g, A, b)
    calls = []

    def multipliers():
        calls.append(1)
        return s[8:], np.zeros(0), None

    sol = DeferredSolution(s[:8], True, "BY_KKT", 0, lambda: Problem(H, g, A, b), multipliers)
    assert sol.solved and sol.status == "BY_KKT" and calls == []
    assert max(sol.kkt.values()) < 1e-9 and calls == [1]
    np.testing.assert_array_equal(sol.y, s[8:])
    assert sol.z_box is None and calls == [1]
    assert max(kkt_residuals(Problem(H, g, A, b), sol).values()) < 1e-9
    with pytest.raises(AttributeError):
        _ = sol.not_a_field


def test_the_warm_up_calls_every_routine_of_a_tick_and_gets_their_answers():
    from mcwcm.controllers.solvers.warm_up import warm_up

    errors = warm_up()
    assert set(errors) == {"qr", "proxsuite"}
    assert errors["qr"] < 1e-12
    assert errors["proxsuite"] < 1e-5  # proxsuite's tolerance, 1e-6 on its scaled problem
    assert warm_up() is errors  # once per process
