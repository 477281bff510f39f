"""A tick certified on a guess of its binding rows (`ActiveRowsKKT.certify`): the optimum when the guess
is right, None whenever it is not, on random QPs of the whole-body tick's shape against quadprog's exact
active set."""

import numpy as np
import pytest

from mcwcm.controllers.control.active_rows import ActiveRows, ActiveRowsKKT
from mcwcm.controllers.solvers import INFINITY, Problem, active_set_solve

N, E, K = 14, 4, 24  # variables (6 of them unbounded, as the free-flyer), equalities, WCM rows
MARGIN = 1e-3


def _tick(rng, loose: bool):
    """A random tick: cost, equalities, WCM rows on TA x + Td, a box on x[6:], and its exact answer
    (`loose`: rows and bounds far away, so that often none binds)."""
    M = rng.normal(size=(N, N))
    H = M @ M.T + 0.05 * np.eye(N)
    g, A, b = 10 * rng.normal(size=N), rng.normal(size=(E, N)), rng.normal(size=E)
    W = rng.normal(size=(K, 6))
    W /= np.linalg.norm(W, axis=1, keepdims=True)
    inside = rng.normal(size=6)  # a cone with this direction inside it, as a WCM's
    W *= np.sign(W @ inside)[:, None]
    TA, Td = rng.normal(size=(6, N)), rng.normal(size=6) + (100.0 if loose else 1.0) * inside
    lo, hi = np.full(N, -INFINITY), np.full(N, INFINITY)
    scale = 100.0 if loose else 1.0
    lo[6:], hi[6:] = -scale * rng.uniform(0.2, 2.0, N - 6), scale * rng.uniform(0.2, 2.0, N - 6)
    data = (H, g, A, b, W, TA, Td, MARGIN, lo, hi)
    exact = active_set_solve(Problem(H, g, A, b, W @ TA, MARGIN - W @ Td, np.full(K, INFINITY), lo, hi))
    return data, exact


def _binding(exact) -> ActiveRows:
    return ActiveRows(np.flatnonzero(exact.z < 0), np.flatnonzero(exact.z_box < 0), np.flatnonzero(exact.z_box > 0))


def _cases(count=80):
    rng = np.random.default_rng(11)
    out = []
    while len(out) < count:
        data, exact = _tick(rng, loose=len(out) % 4 == 3)
        if exact.solved:
            out.append((data, exact))
    return out


CASES = _cases()


def test_the_right_guess_is_certified_and_is_the_optimum():
    kkt = ActiveRowsKKT(N)
    bound = 0
    for data, exact in CASES:
        rows = _binding(exact)
        bound += rows.wcm.size + rows.lower.size + rows.upper.size
        found = kkt.certify(rows, *data)
        assert found is not None
        np.testing.assert_allclose(found.x, exact.x, atol=1e-8 * (1 + np.abs(exact.x).max()))
        y, z, z_box = found.multipliers(K)
        np.testing.assert_allclose(z, exact.z, atol=1e-6 * (1 + np.abs(exact.z).max()))
        np.testing.assert_allclose(z_box, exact.z_box, atol=1e-6 * (1 + np.abs(exact.z_box).max()))
        np.testing.assert_allclose(y, exact.y, atol=1e-6 * (1 + np.abs(exact.y).max()))
    assert bound > len(CASES)  # the cases bind rows and bounds, not only the equalities


@pytest.mark.parametrize("change", ["drop", "add"])
def test_a_wrong_guess_is_refused(change):
    """Dropping a binding row leaves an answer that breaks it, or whose multipliers are wrong; adding a
    row that does not bind pulls it onto its bound with the wrong sign: either way, not certified."""
    kkt, rng, tried = ActiveRowsKKT(N), np.random.default_rng(12), 0
    for data, exact in CASES:
        rows = _binding(exact)
        W, TA, Td = data[4], data[5], data[6]
        if change == "drop":
            if not rows.wcm.size:
                continue
            wrong = ActiveRows(rows.wcm[1:], rows.lower, rows.upper)
        else:
            slack = W @ (TA @ exact.x + Td) - MARGIN
            free = np.flatnonzero(slack > 1e-6)
            wrong = ActiveRows(np.append(rows.wcm, rng.choice(free)), rows.lower, rows.upper)
        tried += 1
        assert kkt.certify(wrong, *data) is None
    assert tried > 20


def test_an_unconstrained_optimum_that_meets_every_row_is_certified_with_no_rows():
    kkt, seen = ActiveRowsKKT(N), 0
    for data, exact in CASES:
        if _binding(exact).wcm.size or np.any(exact.z_box != 0):
            assert kkt.certify(ActiveRows.none(), *data) is None
        else:
            seen += 1
            np.testing.assert_allclose(kkt.certify(ActiveRows.none(), *data).x, exact.x, atol=1e-8 * (1 + np.abs(exact.x).max()))
    assert seen > 0


def test_a_solver_answers_binding_rows_need_a_multiplier_and_the_bound_it_pushes():
    z = np.array([0.0, -1.5, -1e-7, -2.0, 3.0, 0.0, 1e-8])  # three WCM rows, then four joints
    lower_slack = np.array([0.0, 1e-7, 0.3, 0.0, 1.0, 0.0, 2.0])
    upper_slack = np.array([INFINITY] * 3 + [1.0, 1e-9, 1.0, 0.5])
    rows = ActiveRows.of_solver(np.array([4, 9, 2]), slice(6, 10), z, lower_slack, upper_slack)
    # row 2's multiplier is on but it is 0.3 from its bound; joint 9's pushes an upper bound 0.5 away
    assert rows.wcm.tolist() == [9] and rows.lower.tolist() == [6] and rows.upper.tolist() == [7]


def test_the_second_guess_takes_every_row_near_a_bound_at_the_nearer_one():
    lower_slack = np.array([2e-4, 0.5, 0.0, 5e-4, 1.0])  # two WCM rows, then three joints
    upper_slack = np.array([INFINITY, INFINITY, 0.0, 1.0, 3e-4])  # joint 6 has lo = hi: counted once
    rows = ActiveRows.near(np.array([7, 3]), slice(6, 9), lower_slack, upper_slack)
    assert rows.wcm.tolist() == [7] and rows.lower.tolist() == [6, 7] and rows.upper.tolist() == [8]


def test_dependent_binding_rows_that_ask_two_values_are_refused():
    """A guess whose rows contradict each other (a joint at both its bounds, lo < hi) makes a singular
    system with no answer: the KKT solve's residual shows it, and the guess is refused."""
    kkt = ActiveRowsKKT(N)
    data, exact = CASES[0]
    rows = _binding(exact)
    both = ActiveRows(rows.wcm, np.append(rows.lower, 6), np.append(rows.upper, 6))
    assert kkt.certify(both, *data) is None


def test_the_kernel_is_warmed_on_a_problem_with_a_known_answer_and_takes_any_layout():
    kkt = ActiveRowsKKT(3)
    assert kkt.warm_up_error < 1e-12
    rng = np.random.default_rng(7)
    M = rng.normal(size=(5, 3))
    H, g = M.T @ M + np.eye(3), rng.normal(size=3)
    A = np.asfortranarray(rng.normal(size=(1, 3)))  # column-major, as a transpose is
    W = np.zeros((0, 6))
    found = kkt.certify(ActiveRows.none(), np.asfortranarray(H), g, A, np.zeros(1), W, np.zeros((6, 3)), np.zeros(6), 0.0,
                        np.full(3, -1e3), np.full(3, 1e3))
    K = np.block([[H, A.T], [A, np.zeros((1, 1))]])
    expected = np.linalg.solve(K, np.concatenate([-g, [0.0]]))
    assert found is not None and np.allclose(found.x, expected[:3], rtol=0.0, atol=1e-12)
