"""The CoM planner on the paper's scenarios, checked by the LP and against the contact-force baseline."""

import numpy as np
import pytest
from conftest import sample_wrenches

import mcwcm
from mcwcm.controllers import CoMPlanner, ForceVariables, PlannerOptions, verify_plan
from mcwcm.controllers.pipeline.scenario_plan import planning_problem
from mcwcm.controllers.planning.contact_constraints import wcm_rows_numeric
from mcwcm.friction_threshold import with_mu
from mcwcm.robots.scenarios import scenario
from mcwcm.wcm import GRAVITY

pytestmark = pytest.mark.slow  # IPOPT and Pinocchio

OPTIONS = PlannerOptions(knots_per_phase=10)


@pytest.fixture(scope="module")
def wall_top():
    problem = planning_problem(scenario("wall-top"))
    return problem, problem.planner(OPTIONS).solve(log=lambda line: None)


def test_wall_top_plan_passes_the_lp_everywhere(wall_top):
    problem, plan = wall_top
    assert plan.stats["status"] == "Solve_Succeeded"
    check = verify_plan(plan, problem.phases, problem.mass)
    assert check.passed and check.points == 6 * 10 * 11 + 1 + 5 and check.knots_checked == 6 * 10 + 1 + 5
    assert np.all(plan.margins >= -1e-9)
    np.testing.assert_allclose(plan.com[0], problem.start, atol=1e-9)
    np.testing.assert_allclose(plan.com[-1], problem.goal, atol=1e-9)
    np.testing.assert_allclose(plan.com_velocity[[0, -1]], 0.0, atol=1e-9)


def test_contact_force_baseline_finds_the_same_plan(wall_top):
    problem, plan = wall_top
    forces = problem.planner(OPTIONS, contact_model=ForceVariables()).solve(log=lambda line: None)
    assert forces.cost == pytest.approx(plan.cost, rel=1e-3)
    np.testing.assert_allclose(forces.com, plan.com, atol=2e-3)
    assert verify_plan(forces, problem.phases, problem.mass).passed


def test_chimney_plan_passes_the_lp_everywhere():
    problem = planning_problem(scenario("chimney"))
    plan = problem.planner(OPTIONS).solve(log=lambda line: None)
    assert verify_plan(plan, problem.phases, problem.mass).passed
    assert np.all(np.isinf(plan.margins))  # every stance allows any wrench: no row applies


def test_shifted_wcm_equals_the_one_recomputed_at_the_knot(wall_top, rng):
    """The planner's W, shifted by eq. 14 to a knot's CoM, against W recomputed there from the
    contacts: the same margin (smallest unit-row value, to 1e-5) and the same answer (outside a
    1e-6 band) on unit wrenches inside, outside and at facets.
    (Row by row they can differ: sliver facets of contacts coplanar only to 1e-8 move with the
    rounding of a fresh computation; the cone they bound does not.)"""
    problem, plan = wall_top
    planner = problem.planner(OPTIONS)
    checked = 0
    for k in rng.choice(len(plan.times), size=8, replace=False):
        p = plan.phase_of_knot[k]
        c = plan.com[k]
        shifted = planner.wcms[p].shift(c - planner.references[p])
        fresh = problem.phases[p].contact_set.wcm(c)
        G = problem.phases[p].contact_set.wrench_generators(c)
        for _, w in sample_wrenches(rng, G, fresh):
            assert abs(shifted.margin(w) - fresh.margin(w)) < 1e-5, (k, w)  # measured: up to 2.7e-6
            # and the planner's own row formula has the sign of the fresh W's margin
            ours = wcm_rows_numeric(planner.wcms[p].W, planner.references[p], c[:, None], w[:3, None], w[3:, None]).min()
            if abs(fresh.margin(w)) > 1e-6:
                assert (ours >= 0) == (fresh.margin(w) >= 0)
                checked += 1
    assert checked > 50


def test_sample_meets_the_knots_and_warm_start_helps(wall_top):
    problem, plan = wall_top
    for k in (0, 7, 33, len(plan.times) - 1):
        c, _, a, _ = plan.sample(plan.times[k])
        np.testing.assert_allclose(c, plan.com[k], atol=1e-9)
        np.testing.assert_allclose(a, plan.com_acceleration[k], atol=1e-9)
    again = problem.planner(OPTIONS).solve(warm_start=plan, log=lambda line: None)
    assert again.stats["iterations"] < plan.stats["iterations"]
    assert again.cost == pytest.approx(plan.cost, rel=1e-6)


def test_too_little_friction_fails_naming_the_phase(wall_top):
    problem, _ = wall_top
    slippery = list(problem.phases)
    slippery[0] = mcwcm.ContactPhase(1.0, with_mu(problem.phases[0].contact_set, 0.02), problem.phases[0].name)
    planner = CoMPlanner(slippery, problem.mass, problem.start, problem.goal, references=problem.stance_coms,
                         regions=problem.regions, options=OPTIONS)
    with pytest.raises(mcwcm.SolverError, match=r"most violated in phase 0 \('1: right foot inclined") as info:
        planner.solve(log=lambda line: None)
    assert info.value.solver == "ipopt" and "knot" in str(info.value)


def test_bad_planner_input():
    cs = mcwcm.ContactSet(mcwcm.rectangle([0, 0, 0], np.eye(3), 0.2, 0.1, 0.8))
    phases = [mcwcm.ContactPhase(1.0, cs, "stand")]
    with pytest.raises(mcwcm.InvalidArgument, match="contact_model"):
        CoMPlanner(phases, 90.0, [0, 0, 0.9], [0, 0, 0.9], contact_model="forces")
    with pytest.raises(mcwcm.InvalidArgument, match="knots_per_phase"):
        CoMPlanner(phases, 90.0, [0, 0, 0.9], [0, 0, 0.9], options=PlannerOptions(knots_per_phase=1))
    with pytest.raises(mcwcm.InvalidArgument, match="mass"):
        CoMPlanner(phases, -1.0, [0, 0, 0.9], [0, 0, 0.9])


def test_standing_still_is_planned_at_rest():
    cs = mcwcm.ContactSet(mcwcm.rectangle([0, 0, 0], np.eye(3), 0.2, 0.1, 0.8))
    plan = CoMPlanner([mcwcm.ContactPhase(1.0, cs, "stand")], 90.0, [0, 0, 0.9], [0, 0, 0.9]).solve(log=lambda line: None)
    np.testing.assert_allclose(plan.com, [[0, 0, 0.9]] * len(plan.times), atol=1e-7)
    np.testing.assert_allclose(plan.com_acceleration, 0.0, atol=1e-6)
    assert plan.margins[0] > 0 and GRAVITY[2] < 0


def test_switch_stances_exist_and_ik_reaches_the_plan_on_the_feet(wall_top):
    """Every switch of the wall-top sequence has an IK stance with both phases' contacts, and IK
    puts the CoM exactly where the plan does at knots of four phases (`tests/test_reach.py` checks
    every knot)."""
    from mcwcm.controllers.pipeline.scenario_plan import reach_checks

    problem, plan = wall_top
    assert all(s is not None and s.position_residual < 1e-6 for s in problem.switches)
    for region, s in zip(problem.regions[:-1], problem.switches, strict=True):
        assert np.all(region[0] <= s.com) and np.all(s.com <= region[1])
    checks = reach_checks(problem, plan, [3, 15, 35, 58])
    assert [c.phase for c in checks] == [0, 1, 3, 5]
    assert all(c.error_m is not None and c.error_m < 1e-9 for c in checks)


def _own_margins(problem, plan):
    """Per phase: its own rows' smallest value over its own knots, / weight (what robustness raises)."""
    planner = problem.planner(PlannerOptions(knots_per_phase=4))
    out = []
    for p in range(len(problem.phases)):
        knots = list(planner.grid.knots_of(p))
        F = problem.mass * (plan.com_acceleration[knots].T - np.asarray(GRAVITY)[:, None])
        rows = wcm_rows_numeric(planner.wcms[p].W, planner.references[p], plan.com[knots].T, F, plan.angular_momentum_rate[knots].T)
        out.append(rows.min() / planner.weight)
    return np.array(out)


def test_options_free_angular_momentum_robustness_and_durations(wall_top):
    problem, _ = wall_top
    base = problem.planner(PlannerOptions(knots_per_phase=4)).solve(log=lambda line: None)
    free_l = problem.planner(PlannerOptions(knots_per_phase=4, free_angular_momentum=True)).solve(log=lambda line: None)
    assert free_l.cost <= base.cost + 1e-9  # L̇ = 0 is one of its choices
    assert verify_plan(free_l, problem.phases, problem.mass).passed  # L̇ enters the LP check
    w = 1.0
    robust = problem.planner(PlannerOptions(knots_per_phase=4, robustness_weight=w)).solve(log=lambda line: None)
    # Its cost is the jerk's less w Σ_p s_p, and s_p is phase p's own margin at the answer. The
    # base plan minimises the jerk; with its own margins it is a point of the robust problem, so
    # the robust answer must be at least as good by that problem's cost (the problem is not
    # convex: this checks that IPOPT did not stop at a worse point). 1e-6 of a cost of 0.05 is
    # far above IPOPT's tolerance.
    margin_base, margin_robust = _own_margins(problem, base).sum(), _own_margins(problem, robust).sum()
    assert robust.cost + w * margin_robust >= base.cost - 1e-6
    assert robust.cost <= base.cost - w * margin_base + 1e-6
    # ... so the margins cannot fall, and with a weight on them they rise (by how much depends on
    # where the stances ended, which differs between machines: the boxes and the rest at both ends
    # bound them).
    assert margin_robust > margin_base
    assert verify_plan(robust, problem.phases, problem.mass).passed
    timed = problem.planner(PlannerOptions(knots_per_phase=4, duration_bounds=(0.5, 2.0))).solve(log=lambda line: None)
    assert np.all(timed.durations >= 0.5 - 1e-9) and np.all(timed.durations <= 2.0 + 1e-9)
    assert timed.cost <= base.cost + 1e-9 and not np.allclose(timed.durations, 1.0)
    assert verify_plan(timed, problem.phases, problem.mass).passed


def test_a_solve_reports_each_round_once_it_runs_long(wall_top):
    problem, _ = wall_top
    lines = []
    problem.planner(PlannerOptions(knots_per_phase=4)).solve(log=lines.append, progress_after_s=0.0)
    assert lines and all(line.strip().startswith("lazy rows: round") for line in lines)
    quiet = []
    problem.planner(PlannerOptions(knots_per_phase=4)).solve(log=quiet.append, progress_after_s=3600.0)
    assert quiet == []
