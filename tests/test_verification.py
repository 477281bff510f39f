"""The plan check: every knot (a switch knot once per phase) and the points between them put to
the LP with the phase's contacts, independent of any W."""

from __future__ import annotations

import numpy as np
import pytest

import mcwcm
from mcwcm.controllers.planning.plan import Plan
from mcwcm.controllers.planning.verification import PlanCheck, verify_plan
from mcwcm.phases import ContactPhase
from mcwcm.tolerances import LP_FEASIBILITY_TOL

MASS = 90.0
UP = np.eye(3)


def _feet(x):
    """Two 0.2 x 0.1 m soles centred on (x, ±0.1, 0), μ = 0.7."""
    return mcwcm.ContactSet(mcwcm.rectangle([x, 0.1, 0.0], UP, 0.2, 0.1, mu=0.7)
                            + mcwcm.rectangle([x, -0.1, 0.0], UP, 0.2, 0.1, mu=0.7))


def _still_plan(com, durations=(1.0, 1.0), knots_per_phase=2):
    """The CoM held at `com` through the phases (every derivative zero)."""
    n = knots_per_phase * len(durations)
    times = np.concatenate([[0.0], np.cumsum(np.repeat(np.asarray(durations) / knots_per_phase, knots_per_phase))])
    zeros = np.zeros((n + 1, 3))
    phase_of_knot = np.minimum(np.arange(n + 1) // knots_per_phase, len(durations) - 1)
    return Plan(times, np.tile(com, (n + 1, 1)), zeros, zeros, np.zeros((n, 3)), zeros, np.asarray(durations),
                phase_of_knot, 0.0, np.zeros(len(durations)))


def test_a_com_held_over_the_feet_passes_everywhere():
    phases = [ContactPhase(1.0, _feet(0.0), "both"), ContactPhase(1.0, _feet(0.05), "shifted")]
    check = verify_plan(_still_plan([0.0, 0.0, 0.9]), phases, MASS, between=3)
    # 5 knots, the switch knot again for the phase it ends, and 3 points inside each of 4 intervals
    assert (check.points, check.knots_checked) == (18, 6)
    assert check.passed and check.failures == []
    assert check.worst_residual <= LP_FEASIBILITY_TOL
    assert check.to_json() == {"points": 18, "knots": 6, "failures": 0, "worst_residual": check.worst_residual,
                               "passed": True}


def test_a_phase_whose_support_the_com_is_not_over_fails_at_each_of_its_points():
    # in the second phase the feet are 0.5 m ahead: a CoM at rest at x = 0 would fall back
    phases = [ContactPhase(1.0, _feet(0.0), "both"), ContactPhase(1.0, _feet(0.5), "ahead")]
    check = verify_plan(_still_plan([0.0, 0.0, 0.9]), phases, MASS, between=3)
    assert isinstance(check, PlanCheck) and not check.passed
    # the second phase's points: its 3 knots (the switch knot included) and 2 intervals x 3
    assert len(check.failures) == 9
    assert {p for _, p, _ in check.failures} == {1}
    assert min(t for t, _, _ in check.failures) == pytest.approx(1.0)
    assert check.worst_residual > 100 * LP_FEASIBILITY_TOL


def test_an_acceleration_beyond_friction_fails_between_and_at_knots():
    phases = [ContactPhase(2.0, _feet(0.0), "both")]
    plan = _still_plan([0.0, 0.0, 0.9], durations=(2.0,))
    # 1 g forward with μ = 0.7: no force in the pyramids gives it
    plan = Plan(plan.times, plan.com, plan.com_velocity, np.tile([9.81, 0.0, 0.0], (3, 1)), plan.jerk,
                plan.angular_momentum_rate, plan.durations, plan.phase_of_knot, 0.0, plan.margins)
    check = verify_plan(plan, phases, MASS, between=4)
    assert check.points == 3 + 2 * 4 and len(check.failures) == check.points
