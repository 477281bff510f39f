"""Every knot of both scenarios' plans within reach: IK checks each knot, and misses cut their
phase until IK meets every knot to 1 mm (controllers/pipeline/scenario_plan.reachable_plan)."""

from __future__ import annotations

import numpy as np
import pytest

from mcwcm.controllers import PlannerOptions, verify_plan
from mcwcm.controllers.pipeline.scenario_plan import REACH_TOL, plan_report, planning_problem, reachable_plan
from mcwcm.robots.scenarios import scenario

pytestmark = pytest.mark.slow  # Pinocchio IK at every knot, IPOPT


@pytest.mark.parametrize("name", ["wall-top", "chimney"])
def test_every_knot_is_within_a_millimetre_of_a_stance_ik_finds(name):
    problem = planning_problem(scenario(name))
    planner = problem.planner(PlannerOptions(knots_per_phase=20))  # what `mcwcm plan` plans with
    reached = reachable_plan(problem, planner)
    plan = reached.plan
    assert len(reached.checks) == len(plan.times) == 20 * len(problem.phases) + 1
    assert all(e is not None and e <= REACH_TOL for e in reached.errors), reached.errors
    assert [c.knot for c in reached.checks] == list(range(len(plan.times)))
    assert verify_plan(plan, problem.phases, problem.mass).passed  # the cuts cost no wrench feasibility
    for p, cuts in enumerate(reached.cuts):  # every cut holds at every knot of its phase
        knots = list(planner.grid.knots_of(p))
        assert np.all(plan.com[knots] @ cuts[:, :3].T - cuts[:, 3] <= 1e-7)
    # each reached stance is one: its CoM is where the check says, off the plan by the error
    for c in reached.checks[:: 10]:
        assert abs(np.linalg.norm(problem.robot.com(c.q) - plan.com[c.knot]) - c.error_m) < 1e-12
    r = plan_report(problem, plan, verify_plan(plan, problem.phases, problem.mass), reached)["reach"]
    assert r["knots_within"] == r["knots"] == len(plan.times) and r["plans"] == reached.rounds
    assert r["cuts_per_phase"] == [len(c) for c in reached.cuts]
