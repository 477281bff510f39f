"""Integral action (`IntegralAction`): Ki ∫e added to the CoM and posture targets, clipped, and
learning only inside its band, so a push's transient does not wind it up.

The terms and the reference are stand-ins holding only what the integral reads, so every expected
value is Ki times a sum computed by hand."""

import dataclasses
from types import SimpleNamespace

import numpy as np
import pytest

from mcwcm.controllers.control.integral_action import IntegralAction
from mcwcm.controllers.control.tasks import TaskSettings
from mcwcm.exceptions import InvalidArgument

DT = 1e-3
KI = 200.0


@dataclasses.dataclass(frozen=True)
class _Reference:
    com: np.ndarray
    posture: np.ndarray
    com_acceleration: np.ndarray
    posture_acceleration: np.ndarray


def _reference(com_error=(0.0, 0.0, 0.0), joint_error=(0.0, 0.0)):
    return _Reference(np.array(com_error), np.array(joint_error), np.zeros(3), np.zeros(2))


TERMS = SimpleNamespace(com=np.zeros(3), q=np.zeros(9))  # the robot at the origin, both joints at 0
SETTINGS = TaskSettings(integral_gains=(KI, KI))


def test_a_small_constant_error_is_integrated_tick_by_tick():
    integral = IntegralAction(SETTINGS, DT)
    ref = _reference((0.005, 0.0, -0.002), (0.01, -0.02))
    for _ in range(100):
        out = integral(TERMS, ref)
    assert np.allclose(out.com_acceleration, KI * 100 * DT * np.array([0.005, 0.0, -0.002]))
    assert np.allclose(out.posture_acceleration, KI * 100 * DT * np.array([0.01, -0.02]))


def test_the_integral_is_clipped_at_its_limit():
    integral = IntegralAction(SETTINGS, DT)
    ref = _reference((0.02, 0.0, 0.0), (0.2, 0.0))
    for _ in range(5000):  # 0.02 m for 5 s would be 0.1 m s; the clip holds it at 0.05
        out = integral(TERMS, ref)
    assert out.com_acceleration[0] == pytest.approx(KI * SETTINGS.integral_limit)
    assert out.posture_acceleration[0] == pytest.approx(KI * SETTINGS.integral_limit)


def test_an_error_beyond_the_band_is_not_integrated():
    band_com, band_joint = SETTINGS.integral_band
    integral = IntegralAction(SETTINGS, DT)
    for _ in range(10):
        integral(TERMS, _reference((0.004, 0.0, 0.0), (0.0, 0.0)))
    for _ in range(500):  # a push's transient: the integral keeps what it had learnt
        out = integral(TERMS, _reference((1.5 * band_com, 0.0, 0.0), (1.5 * band_joint, 0.01)))
    assert out.com_acceleration[0] == pytest.approx(KI * 10 * DT * 0.004)
    assert out.posture_acceleration[0] == 0.0  # that joint beyond its band, the other one inside
    assert out.posture_acceleration[1] == pytest.approx(KI * 500 * DT * 0.01)


def test_the_error_is_taken_against_the_target_and_added_to_the_reference():
    integral = IntegralAction(SETTINGS, DT)
    replan = dataclasses.replace(_reference(), com_acceleration=np.array([1.0, 0.0, 0.0]))
    out = integral(TERMS, replan, _reference((0.01, 0.0, 0.0)))
    assert np.allclose(out.com_acceleration, [1.0 + KI * DT * 0.01, 0.0, 0.0])


@pytest.mark.parametrize(("changes", "named"), [
    ({"integral_gains": (2000.0, 0.0)}, "the com integral 2000 must be below Kd Kp = 2000"),
    ({"integral_gains": (0.0, 250.0)}, "the posture integral 250 must be below Kd Kp = 250"),
])
def test_gains_that_make_the_loop_unstable_are_refused(changes, named):
    with pytest.raises(InvalidArgument, match=named):
        IntegralAction(TaskSettings(**changes), DT)


@pytest.mark.parametrize("band", [(0.0, 0.3), (0.03, -1.0), (0.03,), "wide"])
def test_a_bad_band_names_the_field(band):
    with pytest.raises(InvalidArgument, match="integral_band"):
        TaskSettings(integral_band=band)
