"""The proxsuite wrapper: its warm-start call sequence survives thousands of ticks, and its
answers carry a status and KKT residuals that are checked, not trusted."""

import subprocess
import sys
import textwrap

import numpy as np

from mcwcm.controllers.solvers import INFINITY, DenseQP, Problem, Solution, active_set_solve, kkt_residuals
from mcwcm.controllers.solvers.active_set import INCONSISTENT, NOT_CONVEX

# A control loop's QP: 38 variables, 24 equalities, 300 inequalities, a box; the data drift a
# little every tick, as a robot's do. The sequence is DenseQP's own (init + solve once, then
# WARM_START_WITH_PREVIOUS_RESULT with update + solve), which docs/solvers.md warns can crash.
LOOP = textwrap.dedent("""
    import numpy as np
    from mcwcm.controllers.solvers.qp_solver import INFINITY, DenseQP
    rng = np.random.default_rng(0)
    n, ne, ni = 38, 24, 300
    L = rng.normal(size=(n, n)); H0 = L @ L.T + n * np.eye(n)
    A0, C0 = rng.normal(size=(ne, n)), rng.normal(size=(ni, n))
    x0 = rng.normal(size=n)
    qp = DenseQP(n, ne, ni, box=True)
    worst, solved = 0.0, 0
    for k in range(TICKS):
        s = 1e-3 * np.sin(0.01 * k)
        H, A, C = H0 * (1 + s), A0 + s, C0 - s
        g = rng.normal(size=n) * 0.01 + np.cos(0.01 * k)
        b = A @ x0
        lower, upper = C @ x0 - 1.0 - s, np.full(ni, INFINITY)
        sol = qp.solve(H, g, A, b, C, lower, upper, np.full(n, -5.0), np.full(n, 5.0))
        solved += sol.solved
        if k % 97 == 0:
            worst = max(worst, max(sol.kkt.values()))
    print(solved, worst)
""")


def test_warm_started_loop_runs_thousands_of_ticks_in_a_subprocess():
    ticks = 5000
    out = subprocess.run([sys.executable, "-c", LOOP.replace("TICKS", str(ticks))], capture_output=True, text=True,
                         timeout=300)
    assert out.returncode == 0, out.stderr[-2000:]  # a segmentation fault would show here, not kill pytest
    solved, worst = out.stdout.split()
    assert int(solved) == ticks
    assert float(worst) < 1e-4


def test_kkt_residuals_of_a_hand_solved_qp():
    # min ½|x|² - x₀ s.t. x₀ + x₁ = 1, x₀ <= 0.25: x = (0.25, 0.75), y = -0.75, z = 0.
    # stationarity x + g + Aᵀy + Cᵀz: (0.25 - 1 - 0.75 + z, 0.75 - 0.75) = 0 -> z = 1.5 > 0 (upper)
    H, g = np.eye(2), np.array([-1.0, 0.0])
    A, b = np.array([[1.0, 1.0]]), np.array([1.0])
    C, lo, up = np.array([[1.0, 0.0]]), np.array([-INFINITY]), np.array([0.25])
    problem = Problem(H, g, A, b, C, lo, up)
    r = kkt_residuals(problem, Solution(np.array([0.25, 0.75]), np.array([-0.75]), np.array([1.5]), None, True, "by hand", 0))
    assert max(r.values()) < 1e-12
    wrong = kkt_residuals(problem, Solution(np.array([0.3, 0.7]), np.array([-0.5]), np.array([1.4]), None, True, "by hand", 0))
    assert wrong["inequality"] > 0.04 and wrong["stationarity"] > 0.0
    sol = DenseQP(2, 1, 1).solve(H, g, A, b, C, lo, up)
    assert sol.solved and sol.status == "PROXQP_SOLVED"
    np.testing.assert_allclose(sol.x, [0.25, 0.75], atol=1e-5)
    assert max(sol.kkt.values()) < 1e-5


def test_an_infeasible_qp_says_so():
    # x₀ = 1 and x₀ <= 0 cannot both hold
    sol = DenseQP(2, 1, 1).solve(np.eye(2), np.zeros(2), np.array([[1.0, 0.0]]), np.array([1.0]),
                                 np.array([[1.0, 0.0]]), np.array([-INFINITY]), np.array([0.0]))
    assert not sol.solved
    assert sol.status in ("PROXQP_PRIMAL_INFEASIBLE", "PROXQP_MAX_ITER_REACHED", "PROXQP_SOLVED_CLOSEST_PRIMAL_FEASIBLE")


def test_a_warm_start_that_stalls_is_solved_again_from_cold():
    """A QP whose last answer had many rows on their bounds, then one whose answer has none: with
    3 iterations allowed the warm start does not get there, the equality-constrained guess does
    (at once: the unconstrained minimum is inside every row)."""
    rng = np.random.default_rng(0)
    n, m = 20, 30
    Q = rng.standard_normal((n, n))
    H, C = Q @ Q.T + np.eye(n), rng.standard_normal((m, n))
    lower, upper = np.full(m, -1.0), np.full(m, 1.0)
    qp = DenseQP(n, 0, m)
    first = qp.solve(H, 100 * rng.standard_normal(n), np.zeros((0, n)), np.zeros(0), C, lower, upper)
    assert first.solved and np.sum(np.isclose(np.abs(C @ first.x), 1.0, atol=1e-6)) >= 5
    qp._qp.settings.max_iter = 3
    g = np.full(n, 1e-3)
    second = qp.solve(H, g, np.zeros((0, n)), np.zeros(0), C, lower, upper)
    assert second.solved and qp.cold_retries == 1
    np.testing.assert_allclose(second.x, np.linalg.solve(H, -g), atol=1e-5)  # proxsuite's EPS_ABS


def test_the_active_set_fallback_meets_the_kkt_conditions_in_proxsuites_signs():
    """`active_set_solve` (quadprog) answers the same QP as proxsuite, multipliers included, fixed box entries too."""
    rng = np.random.default_rng(3)
    for trial in range(20):
        n, ne, ni = 12, 4, 15
        L = rng.normal(size=(n, n))
        H, g = L @ L.T + np.eye(n), rng.normal(size=n)
        A, C = rng.normal(size=(ne, n)), rng.normal(size=(ni, n))
        x0 = rng.normal(size=n)
        b = A @ x0
        lower = C @ x0 - rng.uniform(0.0, 0.5, ni)
        upper = np.where(rng.uniform(size=ni) < 0.5, C @ x0 + rng.uniform(0.0, 0.5, ni), INFINITY)
        l_box, u_box = x0 - rng.uniform(0.0, 0.3, n), x0 + rng.uniform(0.0, 0.3, n)
        if trial % 2:
            l_box[:2] = u_box[:2] = x0[:2]  # fixed entries: equalities for quadprog
        problem = Problem(H, g, A, b, C, lower, upper, l_box, u_box)
        answer = active_set_solve(problem)
        assert answer.solved and answer.status == "ACTIVE_SET_SOLVED" and answer.iterations > 0
        assert max(kkt_residuals(problem, answer).values()) < 1e-8, answer.kkt
        x = answer.x
        reference = DenseQP(n, ne, ni, box=True).solve(H, g, A, b, C, lower, upper, l_box, u_box)
        assert reference.solved
        np.testing.assert_allclose(x, reference.x, atol=1e-5)


def test_the_active_set_fallback_says_so_when_the_constraints_contradict_each_other():
    n = 3
    H, g = np.eye(n), np.zeros(n)
    A, b = np.eye(n)[:1], np.array([2.0])  # x0 = 2, but the box says x0 <= 1
    answer = active_set_solve(Problem(H, g, A, b, l_box=-np.ones(n), u_box=np.ones(n)))
    assert not answer.solved and answer.status == INCONSISTENT and "inconsistent" in answer.message


def test_the_active_set_fallback_says_so_when_the_cost_is_not_strictly_convex():
    n = 2
    answer = active_set_solve(Problem(np.diag([1.0, -1.0]), np.zeros(n), C=np.eye(n), lower=np.zeros(n)))
    assert not answer.solved and answer.status == NOT_CONVEX and "positive definite" in answer.message


def test_a_form_built_once_answers_each_b_as_a_problem_built_anew():
    """The force split's path (`QuadprogForm.solve(b)`) gives the bits `active_set_solve` gives."""
    import dataclasses

    from mcwcm.controllers.solvers import QuadprogForm

    rng = np.random.default_rng(5)
    n, ne = 10, 3
    E = rng.normal(size=(6, n))
    A = rng.normal(size=(ne, n))
    problem = Problem(E.T @ E + 1e-3 * np.eye(n), np.zeros(n), A, np.zeros(ne), l_box=np.zeros(n), u_box=np.full(n, INFINITY))
    form = QuadprogForm.of(problem)
    for _ in range(5):
        b = A @ rng.uniform(0.0, 1.0, n)
        once, anew = form.solve(b), active_set_solve(dataclasses.replace(problem, b=b))
        assert once.solved and anew.solved
        for field in ("x", "y", "z_box"):
            assert getattr(once, field).tobytes() == getattr(anew, field).tobytes()
        assert max(once.kkt.values()) < 1e-8
