"""Lazy rows: the planner's working-set solve ends at the full-row problem's answer, a working set
that misses a needed row is completed by the check, and a re-plan reuses the built NLP."""

from __future__ import annotations

import numpy as np
import pytest

import mcwcm
from mcwcm.controllers import CoMPlanner, PlannerOptions, RowMode, WCMRows, verify_plan
from mcwcm.controllers.planning.working_set import WorkingSet

MASS = 60.0


def _step_sideways(duration=0.6):
    """Two phases on two soles: both feet, then the left one only; the CoM moves over the left."""
    left = mcwcm.rectangle([0.0, 0.1, 0.0], np.eye(3), 0.2, 0.1, mu=0.6, name="left")
    right = mcwcm.rectangle([0.0, -0.1, 0.0], np.eye(3), 0.2, 0.1, mu=0.6, name="right")
    return [mcwcm.ContactPhase(duration, mcwcm.ContactSet(left + right), "both"),
            mcwcm.ContactPhase(duration, mcwcm.ContactSet(left), "left")]


def _planner(rows=RowMode.LAZY, **options):
    return CoMPlanner(_step_sideways(), MASS, [0.0, 0.0, 0.85], [0.0, 0.1, 0.85],
                      options=PlannerOptions(knots_per_phase=6, **options), contact_model=WCMRows(rows=rows))


def test_working_set_adds_the_violated_rows_and_their_neighbours():
    values = [np.array([[0.5, -0.1], [0.01, 0.3], [-0.2, 0.2], [0.4, 0.4]]), None]
    ws = WorkingSet.least_values(values, 1)
    assert ws.rows == [[[2], [0]], []]
    # knot 0: row 2 is in already, none is added; knot 1: row 0 is in, rows below 0 are not new
    assert ws.add_violated(values, 1e-8, 0.05) == 0
    values[0][3, 0] = -0.3  # a row the set missed, with row 1 within 0.05 of its bound
    assert ws.add_violated(values, 1e-8, 0.05) == 1
    assert ws.rows[0][0] == [2, 3, 1]  # old rows keep their slots, the new ones follow
    assert ws.largest() == [3, 0] and ws.size == 4
    rows, active = ws.slot_rows([np.arange(24.0).reshape(4, 6), np.zeros((0, 6))], [4, 0])
    assert rows[0].shape == (2, 4, 6) and active[0].tolist() == [[True, True, True, False], [True, False, False, False]]
    assert rows[0][0, 1].tolist() == list(range(18, 24))  # row 3 in the second slot


@pytest.mark.slow  # IPOPT
def test_a_working_set_missing_a_needed_row_is_completed_by_the_check():
    """One row per knot to start, and the robustness objective (every phase's smallest row as
    large as it can be): the first answer violates rows it was not given, and the rounds add them
    until the plan is the full-row one."""
    lazy = _planner(initial_rows=1, robustness_weight=1.0).solve(log=lambda line: None)
    full = _planner(rows=RowMode.ALL, robustness_weight=1.0).solve(log=lambda line: None)
    assert lazy.stats["rounds"] >= 2 and lazy.stats["rows"] == "lazy"
    assert lazy.stats["rows_used"] < full.stats["rows_used"]
    assert lazy.cost == pytest.approx(full.cost, rel=1e-6)
    assert np.abs(lazy.com - full.com).max() < 1e-4
    # every row of every phase holds at every knot, not only the working set's
    assert np.all(lazy.knot_margins >= -1e-8)
    assert verify_plan(lazy, _step_sideways(), MASS).passed


@pytest.mark.slow  # IPOPT
def test_lazy_and_full_rows_agree_without_robustness():
    lazy, full = _planner().solve(log=lambda line: None), _planner(rows=RowMode.ALL).solve(log=lambda line: None)
    assert lazy.cost == pytest.approx(full.cost, rel=1e-6)
    assert np.abs(lazy.com - full.com).max() < 1e-4
    assert sum(lazy.stats["rows_per_knot"]) == lazy.stats["rows_used"]
    assert lazy.stats["rows_per_knot"][6] == 2 * 4  # the switch knot carries both phases' rows


@pytest.mark.slow  # IPOPT
def test_a_replan_from_a_moved_start_reuses_the_nlp():
    planner = _planner()
    plan = planner.solve(log=lambda line: None)
    built = planner.build_s
    moved = planner.solve(warm_start=plan, start=[0.02, 0.0, 0.85], log=lambda line: None)
    assert planner.build_s == built  # no new NLP
    np.testing.assert_allclose(moved.com[0], [0.02, 0.0, 0.85], atol=1e-9)
    assert moved.stats["iterations"] < plan.stats["iterations"]
    assert verify_plan(moved, _step_sideways(), MASS).passed
    with pytest.raises(mcwcm.InvalidArgument, match="start"):
        planner.solve(start=[0.0, 0.0])


def test_bad_row_options_are_named():
    with pytest.raises(mcwcm.InvalidArgument, match="rows"):
        _planner(rows="some")
    with pytest.raises(mcwcm.InvalidArgument, match="initial_rows"):
        _planner(initial_rows=0)


@pytest.mark.slow  # IPOPT
def test_knot_boxes_bound_the_com_and_empty_ones_are_named():
    planner = _planner()
    K1 = planner.grid.n_knots
    boxes = np.empty((K1, 2, 3))
    boxes[:, 0], boxes[:, 1] = -np.inf, np.inf
    boxes[5, 1, 1] = 0.02  # knot 5's CoM no further than 2 cm to the left
    plan = planner.solve(knot_boxes=boxes, log=lambda line: None)
    assert plan.com[5, 1] <= 0.02 + 1e-8
    free = planner.solve(log=lambda line: None)
    assert free.com[5, 1] > 0.02 + 1e-3  # so the box did bind
    boxes[5, 0, 1] = 0.03
    with pytest.raises(mcwcm.InvalidArgument, match="knot 5's CoM bounds are empty along y"):
        planner.solve(knot_boxes=boxes)
    with pytest.raises(mcwcm.InvalidArgument, match="knot_boxes"):
        planner.solve(knot_boxes=boxes[:3])


@pytest.mark.slow  # IPOPT
@pytest.mark.parametrize("rows", list(RowMode), ids=lambda m: m.value)
def test_cuts_hold_at_every_knot_of_their_phase_and_bad_ones_are_named(rows):
    """A half-space y >= 0.06 m on phase 1 (the left foot only): the free plan crosses into that
    phase at y = 0.05, so the cut binds, holds at each of the phase's knots (the switch knot
    included) and leaves the rest of phase 0 alone."""
    planner = _planner(rows)
    free = planner.solve(log=lambda line: None)
    phase0, phase1 = list(planner.grid.knots_of(0))[:-1], list(planner.grid.knots_of(1))
    assert free.com[phase1, 1].min() < 0.06 - 1e-3  # so the cut has something to bind
    plan = planner.solve(cuts=[None, [[0.0, -1.0, 0.0, -0.06]]], log=lambda line: None)
    assert np.all(plan.com[phase1, 1] >= 0.06 - 1e-8)
    assert plan.com[phase0, 1].min() < 0.06 - 1e-3 and plan.cost > free.cost * (1 + 1e-3)
    assert verify_plan(plan, _step_sideways(), MASS).passed
    for bad, match in (([[[0.0, -1.0, 0.0, -0.06]]], "one entry per phase"), ([None, [[0.0, 2.0, 0.0, 0.04]]], "unit vector"),
                       ([None, [[0.0, 1.0, 0.0]]], r"cuts\[1\]")):
        with pytest.raises(mcwcm.InvalidArgument, match=match):
            planner.solve(cuts=bad)
