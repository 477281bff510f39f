"""`mcwcm run`'s table (the controller, the torque ratios) and the control plot's WCM-margin note."""

from types import SimpleNamespace

import numpy as np
import pytest

from mcwcm.controllers.pipeline.plot import NO_ROWS_NOTE, _note_margins
from mcwcm.controllers.pipeline.run_report import controller_text, run_table, torque_line


def _phase(name, ratio, joint):
    return {"name": name, "tracking_max_mm": 1.2, "tracking_rms_mm": 0.8, "plan_deviation_max_mm": 32.9,
            "contact_margin_min": 0.0032, "slip_max_mm": None, "graze_max": None, "qp_failures": 0,
            "torque_ratio_max": ratio, "torque_joint": joint}


def _report(phases, controller=None, motor_limits=False):
    """A report as `ExperimentResult.to_json` gives it (the fields the table reads)."""
    return {"scenario": "platform-rail", "simulator": "pinocchio", "controller": "tracking", "reference": "rehearsed",
            "motor_limits": motor_limits, "completed": True, "fell": False, "stopped": None, "planned_s": 9.0,
            "simulated_s": 9.0, "wall_s": 25.0, "real_time_factor": 0.36, "tick_ms_median": 0.9,
            "phases": phases, "experiment": {"controller": controller or {"kind": "tracking", "contact": "wcm"}}}


def test_the_table_names_the_controller_and_shows_each_phase_s_worst_torque_ratio():
    report = _report([_phase("1: both feet on the ground, right hand on the rail", 0.62, "leg_right_1_joint"),
                      _phase("2: left foot on the platform", 5.62, "arm_right_4_joint")])
    lines = run_table(report).splitlines()
    assert lines[0] == ("platform-rail in pinocchio: tracking controller (wcm contacts), rehearsed reference, "
                        "motors not limited")
    assert "tau/max joint" in lines[1]
    assert lines[3].endswith("   0.62  leg_right_1_joint") and lines[4].endswith("   5.62! arm_right_4_joint")
    assert lines[6] == ("torques: over the motors' limits in phase 2 (worst 5.62 x the limit at arm_right_4_joint in "
                        "phase 2); applied as asked: the simulated motors are not limited (--torque-limits limits them)")


def test_the_torque_line_within_the_limits_and_with_the_motors_limited():
    within = _report([_phase("a", 0.5, "j1"), _phase("b", 0.99, "j2")])
    assert torque_line(within) == "torques: within the motors' limits (worst 0.99 x the limit at j2 in phase 2)"
    limited = _report([_phase("a", 1.5, "j1"), _phase("b", 4.0, "j2")], motor_limits=True)
    assert torque_line(limited) == ("torques: over the motors' limits in phases 1, 2 (worst 4.00 x the limit at j2 in phase 2); "
                                    "clipped to the limits in simulation")
    assert torque_line(_report([])) == "torques: no phase was simulated"


@pytest.mark.parametrize("controller, text", [
    ({"kind": "tracking", "contact": "wcm"}, "tracking controller (wcm contacts)"),
    ({"kind": "tracking", "contact": "forces", "torque_limits": True}, "tracking controller (forces contacts + torque limits)"),
    ({"kind": "mpc", "contact": "wcm", "horizon": "forces", "settings": {}}, "mpc controller (wcm contacts, re-planned with forces)"),
    ({"kind": "tsid"}, "tsid controller"),
])
def test_the_controller_as_the_experiment_says(controller, text):
    assert controller_text(_report([], controller)) == text


def _runs(rows):
    """A run for `_note_margins`: its problem's WCM row counts and its plan's phase durations (1 s each)."""
    problem = SimpleNamespace(wcms=[SimpleNamespace(k=k) for k in rows])
    return [SimpleNamespace(problem=problem, plan=SimpleNamespace(durations=np.ones(len(rows))))]


def test_an_empty_margin_panel_says_that_no_phase_has_a_wcm_row():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots()
    _note_margins(ax, _runs([0, 0, 0]))  # the chimney: parallel walls, every wrench feasible
    assert [t.get_text() for t in ax.texts] == [NO_ROWS_NOTE]
    fig2, ax2 = plt.subplots()
    _note_margins(ax2, _runs([12, 0, 5]))
    assert [(t.get_text(), t.get_position()[0]) for t in ax2.texts] == [("any wrench:\nno WCM rows", 1.5)]
    plt.close(fig)
    plt.close(fig2)
