"""G1's own answers: which of its shipped scenarios' stances its motors can hold.

The torque check of `mcwcm check` (the least max |τ_i|/τ_i,max over force splits that hold each
stance still, an LP) on G1's limits: 88-139 N m hips and knees, 25 N m arms, 5 N m wrists. The
closed loops of these scenarios are in test_new_scenes.py.
"""

from pathlib import Path

import pytest

from mcwcm.controllers.pipeline.scenario_check import TORQUE_RATIO_MAX, static_torque_ratio
from mcwcm.robots.report import solve_scenario
from mcwcm.robots.scenarios import scenario

pytestmark = pytest.mark.slow  # Pinocchio (IK) and an LP per stance

EXAMPLES = Path(__file__).resolve().parent.parent / "examples" / "scenarios"


def _ratios(file: str) -> list[float]:
    robot, _, results = solve_scenario(scenario(str(EXAMPLES / file)))
    assert robot.name == "g1"
    return [static_torque_ratio(r) for r in results]


def test_g1_s_motors_hold_every_stance_of_the_step_up():
    ratios = _ratios("g1_step_up_rail.yaml")
    assert len(ratios) == 6 and max(ratios) < 0.5 * TORQUE_RATIO_MAX, ratios  # measured at most 0.31


def test_g1_s_motors_hold_the_chimney_on_soles_but_not_hanging_by_its_fists():
    ratios = _ratios("g1_chimney.yaml")
    assert ratios[0] < TORQUE_RATIO_MAX and ratios[1] < TORQUE_RATIO_MAX, ratios  # measured 0.53, 0.58
    assert ratios[2] > 10 * TORQUE_RATIO_MAX, ratios  # measured 53.6: the 5 N m wrists
