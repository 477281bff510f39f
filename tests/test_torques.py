"""Joint torques from distributed contact forces: the base is balanced, and limits are the URDF's."""

import numpy as np
import pytest

from mcwcm.controllers.control.force_distribution import distribute
from mcwcm.controllers.control.torques import joint_torques, torque_limits, torque_ratios
from mcwcm.robots import load_talos, solve_phases, wall_top
from mcwcm.wcm import GRAVITY

pytestmark = pytest.mark.slow  # Pinocchio (RNEA on Talos)


@pytest.fixture(scope="module")
def stances():
    robot = load_talos()
    return robot, solve_phases(robot, wall_top.scene(), wall_top.phases())


def test_static_stances_balance_the_base_and_report_torque_ratios(stances):
    """Standing still in each Table I stance: the gravity wrench about the CoM, split over the
    contacts, must leave the free-flyer unforced (Pinocchio's RNEA agrees with the WCM)."""
    robot, sts = stances
    weight = robot.mass * np.linalg.norm(GRAVITY)
    zeros = np.zeros(robot.nv)
    for st in sts:
        cs = st.contact_set()
        d = distribute(cs, np.concatenate([-robot.mass * np.asarray(GRAVITY), np.zeros(3)]), st.com)
        assert d.status == "ok"
        tau = joint_torques(robot, st.q, zeros, zeros, list(cs), d.forces)
        assert np.abs(tau[:6]).max() < 1e-6 * weight
        ratios = torque_ratios(robot, tau)
        assert ratios.shape == (robot.nv - 6,) and np.all(np.isfinite(ratios)) and ratios.max() > 0


def test_limits_are_the_urdf_effort_limits(stances):
    robot, _ = stances
    limits = torque_limits(robot)
    assert limits.shape == (32,) and limits[0] == 100.0 and limits[1] == 160.0 and np.all(limits > 0)


def test_unbalanced_forces_show_on_the_base(stances):
    robot, sts = stances
    st = sts[0]
    cs = st.contact_set()
    zeros = np.zeros(robot.nv)
    tau = joint_torques(robot, st.q, zeros, zeros, list(cs), np.zeros((len(cs), 3)))
    # nothing holds the weight: the base must (its force is in the base's own frame, so its norm)
    assert np.linalg.norm(tau[:3]) == pytest.approx(robot.mass * 9.81, rel=1e-9)
