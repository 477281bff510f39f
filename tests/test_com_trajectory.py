"""The planner's trajectory (controllers/planning/com_trajectory.py): knots, times and the exact cubic between them."""

from __future__ import annotations

import numpy as np
from conftest import assert_close

from mcwcm.controllers.planning.com_trajectory import KnotGrid, evaluate, knot_times


def test_the_grid_shares_switch_knots_between_phases():
    grid = KnotGrid(knots_per_phase=4, n_phases=3)
    assert grid.n_knots == 13
    assert list(grid.knots_of(1)) == [4, 5, 6, 7, 8] and grid.knots_of(0)[-1] == grid.knots_of(1)[0]
    assert [grid.phase_of_interval(k) for k in (0, 3, 4, 11)] == [0, 0, 1, 2]
    assert [grid.phase_of_knot(k) for k in (0, 4, 8, 12)] == [0, 1, 2, 2]  # the last knot ends phase 2


def test_knot_times_divide_each_phase_evenly():
    times = knot_times(KnotGrid(2, 3), [1.0, 0.5, 2.0])
    assert_close(times, [0, 0.5, 1.0, 1.25, 1.5, 2.5, 3.5])


def _triple_integrator(rng, K):
    """Knot states integrated exactly from random jerks (the planner's equality constraints)."""
    h = rng.uniform(0.05, 0.3, size=K)
    times = np.concatenate([[0.0], np.cumsum(h)])
    jerk = rng.normal(size=(K, 3))
    c, v, a = [rng.normal(size=3)], [rng.normal(size=3)], [rng.normal(size=3)]
    for k in range(K):
        c.append(c[k] + h[k] * v[k] + h[k] ** 2 / 2 * a[k] + h[k] ** 3 / 6 * jerk[k])
        v.append(v[k] + h[k] * a[k] + h[k] ** 2 / 2 * jerk[k])
        a.append(a[k] + h[k] * jerk[k])
    return times, np.array(c), np.array(v), np.array(a), jerk


def test_evaluate_meets_every_knot_and_is_continuous_with_its_derivatives():
    rng = np.random.default_rng(0)
    times, c, v, a, jerk = _triple_integrator(rng, 8)
    for k, t in enumerate(times):
        ck, vk, ak = evaluate(times, c, v, a, jerk, t)
        for got, want in ((ck, c[k]), (vk, v[k]), (ak, a[k])):
            assert_close(got, want, atol=1e-12)
    # the velocity is the derivative of the position between knots (central difference of a cubic: exact to rounding)
    t, eps = 0.5 * (times[3] + times[4]), 1e-6
    cp, cm = evaluate(times, c, v, a, jerk, t + eps)[0], evaluate(times, c, v, a, jerk, t - eps)[0]
    assert_close((cp - cm) / (2 * eps), evaluate(times, c, v, a, jerk, t)[1], atol=1e-6)


def test_evaluate_clips_time_to_the_plan():
    rng = np.random.default_rng(1)
    times, c, v, a, jerk = _triple_integrator(rng, 3)
    assert_close(evaluate(times, c, v, a, jerk, -5.0)[0], c[0])
    assert_close(evaluate(times, c, v, a, jerk, times[-1] + 9.0)[0], c[-1], atol=1e-12)
