"""The simulation's bookkeeping: a surface's own cone judges its simulated wrench, and the log
turns steps into the per-phase table (tracking, margins, torques, failures) the README prints.

The ticks are synthetic (a stand-in command), so every figure of the summary is known in advance.
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

import mcwcm
from mcwcm.controllers.simulation.log import DT, SimulationLog
from mcwcm.controllers.simulation.surface_cones import cone_margins, surface_cones, worst_margin

WEIGHT = 900.0


def _command(phase, com, com_reference, solved=True, distribution="ok", tau=(10.0, -20.0), softened=0.0, replan=None):
    """`replan`: the CoM an MPC re-planned (what the QP tracks); `com_reference` stays the motion's."""
    motion = SimpleNamespace(com=np.asarray(com_reference, float))
    tracked = motion if replan is None else SimpleNamespace(com=np.asarray(replan, float))
    return SimpleNamespace(qdd=np.zeros(8), phase=phase, terms=SimpleNamespace(com=np.asarray(com, float)),
                           reference=tracked, plan_reference=motion, solved=solved, status="PROXQP_SOLVED" if solved else "FAILED",
                           distribution=distribution, timing={"terms": 1e-4, "qp": 2e-4, "forces": 0.0, "torques": 5e-5},
                           tau=np.asarray(tau), softened=softened)


def _two_surfaces():
    left = mcwcm.rectangle([0.0, 0.1, 0.0], np.eye(3), 0.2, 0.1, mu=0.5, name="left")
    right = mcwcm.rectangle([0.0, -0.1, 0.0], np.eye(3), 0.2, 0.1, mu=0.5, name="right")
    return mcwcm.ContactSet(left + right)


def test_each_surface_is_judged_by_its_own_cone():
    origins = {"left": np.array([0.0, 0.1, 0.0]), "right": np.array([0.0, -0.1, 0.0])}
    cones = surface_cones(_two_surfaces(), origins)
    push = np.array([0.0, 0.0, 450.0, 0.0, 0.0, 0.0])  # half the weight, straight down on its centre
    slide = np.array([300.0, 0.0, 450.0, 0.0, 0.0, 0.0])  # tangential 2/3 of normal, μ = 0.5
    margins = cone_margins(cones, {"left": push, "right": slide}, WEIGHT)
    assert margins["left"] > 0 > margins["right"]
    assert worst_margin(margins) == margins["right"]
    assert worst_margin({}) == np.inf  # no contact: nothing to violate
    # the same wrench, judged by the cone of the LP at the surface's own corners
    left = mcwcm.ContactSet([c for c in _two_surfaces() if c.surface == "left"])
    right = mcwcm.ContactSet([c for c in _two_surfaces() if c.surface == "right"])
    assert mcwcm.wrench_feasible_lp(left, push, origins["left"])
    assert not mcwcm.wrench_feasible_lp(right, slide, origins["right"])


def test_summary_of_two_phases():
    log = SimulationLog(phase_names=["stand", "step"], joint_names=["hip", "knee"])
    limits = np.array([100.0, 100.0])
    refs = [([0, 0, 0.9], [0, 0, 0.9]), ([0, 0, 0.91], [0, 0, 0.9]), ([0.02, 0, 0.9], [0, 0, 0.9])]
    for i, (com, ref) in enumerate(refs):
        phase = 0 if i < 2 else 1
        cmd = _command(phase, com, ref, solved=i != 2, tau=(10.0 * (i + 1), -25.0), softened=3.0 if i == 1 else 0.0)
        margins = {"left": 0.1, "right": -0.002 if i == 1 else 0.05}
        log.record(i * DT, np.zeros(9), np.zeros(8), cmd, 1e-3, margins, 0.2, np.abs(cmd.tau) / limits, 1e-3)
    log.arrays()
    s = log.summary()
    assert s["steps"] == 3 and s["duration_s"] == pytest.approx(3 * DT)
    assert s["tracking_error_max_m"] == pytest.approx(0.02)
    assert s["violations"] == 1 and log.violations == [(DT, "right", -0.002)]
    assert s["qp_failures"] == 1 and s["contact_margin_min"] == pytest.approx(-0.002)
    assert s["softened_ticks"] == 1 and log.softened.tolist() == [0.0, 3.0, 0.0]
    stand, step = s["phases"]
    assert (stand["name"], stand["steps"], step["steps"]) == ("stand", 2, 1)
    assert stand["tracking_error_max_m"] == pytest.approx(0.01)
    assert stand["tracking_error_rms_m"] == pytest.approx(np.sqrt(0.01**2 / 2))
    assert (stand["torque_ratio_max"], stand["torque_joint"]) == (pytest.approx(0.25), "knee")  # 25 of 100 N m
    assert (step["torque_ratio_max"], step["torque_joint"]) == (pytest.approx(0.3), "hip")
    assert (stand["qp_failures"], step["qp_failures"]) == (0, 1)
    assert log.tick_parts.shape == (3, 4)


def test_with_an_mpc_the_error_is_against_the_motion_not_the_replan():
    """A re-plan starts from the measured CoM: measured against it, a CoM pushed 12 cm away looks on track."""
    log = SimulationLog(phase_names=["stand"], joint_names=["hip", "knee"])
    cmd = _command(0, [0.12, 0, 0.9], [0, 0, 0.9], replan=[0.119, 0, 0.9])
    log.record(0.0, np.zeros(9), np.zeros(8), cmd, 1e-3, {"left": 0.1}, 0.2, np.zeros(2), 1e-3)
    log.arrays()
    assert log.tracking_error[0] == pytest.approx(0.12)
    assert np.allclose(log.com_command[0], [0.119, 0, 0.9]) and np.allclose(log.com_reference[0], [0, 0, 0.9])
    assert log.summary()["tracking_error_max_m"] == pytest.approx(0.12)
