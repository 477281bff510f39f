"""The elastic joint box (`ElasticQP`): the hard QP first; when its box and its equalities clash, the
box gives by the least it must, at most `ELASTIC_LIMIT`. Equalities (the contacts) never give.

Two variables, x₁ + x₂ = b, cost |x|²: every expected answer is arithmetic."""

import numpy as np
import pytest

from mcwcm.controllers.control.limits.elastic_bounds import ELASTIC, ELASTIC_LIMIT, ElasticQP

H, G = np.eye(2), np.zeros(2)
EQ = np.array([[1.0, 1.0]])
NO_ROWS = (np.zeros((0, 2)), np.zeros(0), np.zeros(0))


def _solve(b, box):
    lo, hi = np.array(box[0], float), np.array(box[1], float)
    return ElasticQP().solve("k", H, G, EQ, np.array([b]), *NO_ROWS, lo, hi)


def test_a_box_that_can_be_met_is_met_exactly():
    sol, x, softened = _solve(10.0, ([-6, -6], [6, 6]))
    assert sol.solved and sol.status != ELASTIC and softened == 0.0
    assert np.allclose(x, [5.0, 5.0], atol=1e-6)


def test_a_clash_gives_the_box_and_keeps_the_equality():
    sol, x, softened = _solve(10.0, ([-4, -4], [4, 4]))  # 8 at most, 10 asked: each bound gives 1
    assert sol.solved and sol.status == ELASTIC
    assert x.sum() == pytest.approx(10.0, abs=1e-9) and np.allclose(x, [5.0, 5.0], atol=1e-6)
    assert softened == pytest.approx(1.0, abs=1e-6)


def test_past_the_cap_the_tick_fails():
    need = 4.0 + ELASTIC_LIMIT + 1.0  # each bound would have to give more than the cap
    sol, _, softened = _solve(2 * need, ([-4, -4], [4, 4]))
    assert not sol.solved and softened == 0.0
