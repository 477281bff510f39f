"""The receding-horizon CoM planner: it re-plans the offline plan exactly when nothing is disturbed,
and what it plans from a disturbed state the contacts can make (checked by the LP)."""

import numpy as np
import pytest
from conftest import assert_close

from mcwcm.controllers.planning.contact_model import ForceVariables, WCMRows
from mcwcm.controllers.planning.receding_horizon import HorizonSettings, _propagation, mpc_for
from mcwcm.exceptions import InvalidArgument
from mcwcm.feasibility import wrench_residual_lp
from mcwcm.wcm import GRAVITY


@pytest.mark.parametrize("kwargs, field", [
    ({"horizon": 0.0}, "horizon"), ({"max_knots": 1}, "max_knots"),
    ({"replan_every": 0.0}, "replan_every"), ({"weights": (1.0, 1.0, 1.0)}, "weights"),
    ({"weights": (1.0, -1.0, 1.0, 1.0)}, "w_v"), ({"solver": "quadprog"}, "solver"), ({"max_rounds": 0}, "max_rounds"),
])
def test_bad_horizon_settings_name_their_field(kwargs, field):
    with pytest.raises(InvalidArgument, match=field):
        HorizonSettings(**kwargs)


def test_the_window_covers_the_horizon_on_the_plans_knots():
    from mcwcm.controllers.planning.receding_horizon import RecedingHorizonPlanner

    grid = np.linspace(0.0, 6.0, 41)  # 0.15 s apart
    mpc = RecedingHorizonPlanner(lambda t: (np.zeros(3),) * 3, grid, lambda t: 0, lambda t: (0,), 90.0, [])
    w = mpc.window(1.0)
    assert w[0] == 1.0 and np.allclose(w[1:], grid[7:15]) and w[-2] < 2.0 <= w[-1]  # 1.05 ... 2.1
    on_knot = mpc.window(1.05)  # a knot at t is t itself
    assert on_knot[1] == pytest.approx(1.2) and len(on_knot) == 8
    late = mpc.window(5.5)  # past the plan's end: its last spacing
    assert late[-1] >= 6.5 - 1e-9 and np.allclose(np.diff(late[1:]), 0.15)


def test_the_propagation_is_constant_jerk_integration(rng):
    """Pc, Pv, Pa reproduce integrating constant jerks from rest (c₀ = ċ₀ = 0) exactly."""
    h = rng.uniform(0.05, 0.2, 6)
    z = rng.normal(size=7)
    Pc, Pv, Pa = _propagation(h)
    c = v = 0.0
    a = z[0]
    for k in range(6):
        j = z[k + 1]
        c, v, a = c + h[k] * v + h[k] ** 2 / 2 * a + h[k] ** 3 / 6 * j, v + h[k] * a + h[k] ** 2 / 2 * j, a + h[k] * j
        assert Pc[k + 1] @ z == pytest.approx(c, rel=1e-12, abs=1e-14)
        assert Pv[k + 1] @ z == pytest.approx(v, rel=1e-12, abs=1e-14)
        assert Pa[k + 1] @ z == pytest.approx(a, rel=1e-12, abs=1e-14)


def _mpc(problem, plan, contact_model, **settings):
    return mpc_for(plan, problem.robot.mass, problem.wcms, [r.contact_set for r in problem.results], contact_model,
                   HorizonSettings(**settings))


@pytest.mark.slow
@pytest.mark.parametrize("contact_model", [WCMRows(), ForceVariables()], ids=lambda m: m.name)
def test_undisturbed_the_first_replan_is_the_offline_plan(wall_top_problem, contact_model):
    """From the plan's own state at t (its start, a phase switch, mid-phase) the re-plan is the plan
    over the whole window, within 0.1 mm and 1 mm/s (the plan holds its rows at its knots to
    IPOPT's tolerance; the window's first knot is between the plan's)."""
    problem, plan = wall_top_problem
    mpc = _mpc(problem, plan, contact_model)
    for t in (0.0, float(plan.phase_ends[0]), 4.37):
        c, v, _, _ = plan.sample(t)
        replan = mpc.solve(t, c, v)
        # the WCM's rows at the plan hold at once; the forces' equalities may need a second
        # round to reach 1e-6 of the weight (proxsuite's own 1e-6 N tolerance; seen on a clean install)
        assert replan.solved and replan.rounds <= (1 if isinstance(contact_model, WCMRows) else 2)
        for k, s in enumerate(replan.times):
            pc, pv, _, _ = plan.sample(s)
            assert np.linalg.norm(replan.com[k] - pc) < 1e-4
            assert np.linalg.norm(replan.com_velocity[k] - pv) < 1e-3


def _disturbed(plan, t, rng):
    c, v, _, _ = plan.sample(t)
    return c + rng.uniform(-0.01, 0.01, 3), v + rng.uniform(-0.1, 0.1, 3)


@pytest.mark.slow
def test_a_disturbed_replan_is_feasible_by_the_lp_at_every_knot(wall_top_problem, rng):
    """Ground truth: at every knot of re-plans from disturbed states, the wrench the CoM motion
    needs, [m (c̈ - g); L̇] about the CoM, is a combination of the phase's generators (the LP)."""
    problem, plan = wall_top_problem
    mpc = _mpc(problem, plan, WCMRows())
    m, weight = problem.robot.mass, problem.robot.weight
    worst, checked = 0.0, 0
    for t in rng.uniform(0.0, float(plan.times[-1]) - 0.5, 12):
        replan = mpc.solve(float(t), *_disturbed(plan, float(t), rng))
        assert replan.solved, replan.status
        for k, s in enumerate(replan.times):
            wrench = np.concatenate([m * (replan.com_acceleration[k] - np.asarray(GRAVITY)), np.zeros(3)])
            for p in ([plan.phase_at(s)] if k == 0 else mpc.switch_phases(s)):
                worst = max(worst, wrench_residual_lp(problem.results[p].contact_set, wrench, replan.com[k]) / weight)
                checked += 1
    assert checked > 80
    assert worst < 1e-6  # units of the weight: the LP's own tolerance


@pytest.mark.slow
def test_the_force_mpc_plans_the_same_motion_as_the_wcm_mpc(wall_top_problem, rng):
    """Both constrain the same cone (the WCM is the force cone's face form): from the same disturbed
    states they find the same optimum."""
    problem, plan = wall_top_problem
    wcm, forces = _mpc(problem, plan, WCMRows()), _mpc(problem, plan, ForceVariables())
    for t in (0.7, 3.9, 10.2):
        state = _disturbed(plan, t, rng)
        a, b = wcm.solve(t, *state), forces.solve(t, *state)
        assert a.solved and b.solved
        assert_close(a.com, b.com, atol=2e-4, what="the two MPCs' CoM")


@pytest.mark.slow
def test_a_replan_pulls_a_pushed_com_back_toward_the_plan(chimney_problem):
    """After a sideways velocity error the window's end is nearer the plan than coasting would be."""
    problem, plan = chimney_problem
    mpc = _mpc(problem, plan, WCMRows())
    c, v, _, _ = plan.sample(1.0)
    replan = mpc.solve(1.0, c, v + np.array([0.0, 0.3, 0.0]))
    end = replan.times[-1]
    coast = c + (end - 1.0) * (v + np.array([0.0, 0.3, 0.0]))
    target = plan.sample(end)[0]
    assert np.linalg.norm(replan.com[-1] - target) < 0.2 * np.linalg.norm(coast - target)
