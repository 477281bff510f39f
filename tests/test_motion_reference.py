"""The controller's references along a plan: minimum-jerk posture and base, swings that lift off
along the normals and arrive at rest where the next stance puts them.

A stand-in robot (frame placements from a table) and plan (a CoM at rest) keep this free of
Talos; the checks are the profiles' boundary values and their derivatives against finite
differences of the positions they come with.
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest
from conftest import assert_close

from mcwcm.controllers.control.motion_reference import SWING_HEIGHT, MotionReference, minimum_jerk
from mcwcm.exceptions import McwcmError

NJ = 4  # joints


def _q(joints, yaw=0.0):
    """A free-flyer at the origin turned by `yaw` about z (quaternion x, y, z, w) and its joints."""
    return np.concatenate([np.zeros(3), [0.0, 0.0, np.sin(yaw / 2), np.cos(yaw / 2)], joints])


class _Robot:
    """Frame placements looked up by the stance's joint vector (the stances' own q)."""

    def __init__(self, placements):
        self.placements = placements

    def frame_placement(self, q, name):
        return self.placements[(float(q[7]), name)]


def _target(surface, normal):
    return SimpleNamespace(surface=SimpleNamespace(name=surface), normal=normal)


def _plan(durations):
    ends = np.cumsum(durations)
    return SimpleNamespace(
        durations=np.asarray(durations), phase_ends=ends,
        phase_at=lambda t: int(min(np.searchsorted(ends, t, side="right"), len(ends) - 1)),
        sample=lambda t: (np.zeros(3), np.zeros(3), np.zeros(3), np.zeros(3)))


@pytest.fixture
def motion():
    """Three phases: both feet down; the left foot swings to a step 0.3 m ahead; both down."""
    up = np.array([0.0, 0.0, 1.0])
    stances = [SimpleNamespace(q=_q([0.0, 0, 0, 0]), targets=[_target("left", up), _target("right", up)]),
               SimpleNamespace(q=_q([1.0, 0.2, 0, 0], yaw=0.3), targets=[_target("right", up)]),
               SimpleNamespace(q=_q([2.0, 0.4, 0, 0], yaw=0.3), targets=[_target("left", up), _target("right", up)])]
    placements = {(k, s): (np.eye(3), np.array([0.0, 0.1 if s == "left" else -0.1, 0.0])) for k in (0.0, 1.0) for s in ("left", "right")}
    placements[(2.0, "left")] = (np.eye(3), np.array([0.3, 0.1, 0.0]))
    placements[(2.0, "right")] = placements[(1.0, "right")]
    return MotionReference(_Robot(placements), stances, _plan([1.0, 0.8, 1.0]))


def test_minimum_jerk_starts_and_ends_at_rest():
    assert minimum_jerk(0.0, 2.0) == (0.0, 0.0, 0.0)
    assert minimum_jerk(1.0, 2.0) == (1.0, 0.0, 0.0)
    assert minimum_jerk(1.5, 2.0) == (1.0, 0.0, 0.0)  # clipped past the end
    s, h, T = 0.3, 1e-6, 2.0
    _sig, dsig, ddsig = minimum_jerk(s, T)
    assert dsig == pytest.approx((minimum_jerk(s + h, T)[0] - minimum_jerk(s - h, T)[0]) / (2 * h * T), rel=1e-6)
    assert ddsig == pytest.approx((minimum_jerk(s + h, T)[1] - minimum_jerk(s - h, T)[1]) / (2 * h * T), rel=1e-5)
    assert minimum_jerk(0.5, T)[0] == pytest.approx(0.5)


def test_swing_surfaces_are_free_now_and_in_contact_next(motion):
    assert motion.swing_surfaces(0) == ()
    assert motion.swing_surfaces(1) == ("left",)
    assert motion.swing_surfaces(2) == ()  # the last phase has no next stance
    assert motion.duration == pytest.approx(2.8)


def test_reference_needs_its_phase_started(motion):
    with pytest.raises(McwcmError, match="start_phase"):
        motion.at(0.5)


def test_swing_lifts_off_along_the_normal_and_arrives_at_rest(motion):
    start = (np.eye(3), np.array([0.0, 0.1, 0.0]))
    motion.start_phase(1, {"left": start})
    t0, T = 1.0, 0.8
    first, middle = motion.at(t0).swings["left"], motion.at(t0 + T / 2).swings["left"]
    last = motion.at(t0 + T - 1e-12).swings["left"]
    assert_close(first.position, start[1], what="starts where it is")
    assert_close(first.velocity, np.zeros(6), atol=1e-9, what="starts at rest")
    # halfway: halfway along the step, and lifted by the full bump (β(1/2) = 1) along the normal
    assert_close(middle.position, [0.15, 0.1, SWING_HEIGHT], atol=1e-12, what="the bump's top")
    assert_close(last.position, [0.3, 0.1, 0.0], atol=1e-9, what="arrives at the next stance's foot")
    assert_close(last.velocity, np.zeros(6), atol=1e-8, what="arrives at rest")
    h = 1e-5
    for t in (1.13, 1.4, 1.71):
        ref, before, after = (motion.at(t + d).swings["left"] for d in (0.0, -h, h))
        assert_close(ref.velocity[:3], (after.position - before.position) / (2 * h), atol=1e-6, what=f"velocity at {t}")
        assert_close(ref.acceleration[:3], (after.velocity[:3] - before.velocity[:3]) / (2 * h), atol=1e-4,
                     what=f"acceleration at {t}")


def test_posture_and_base_move_on_the_minimum_jerk_profile(motion):
    motion.start_phase(0, {})
    ref = motion.at(0.5)  # σ(1/2) = 1/2 of the way from stance 0 to stance 1
    assert ref.contacts == ("left", "right") and ref.swings == {}
    assert_close(ref.posture, [0.5, 0.1, 0.0, 0.0], what="halfway posture")
    _sig, dsig, _ = minimum_jerk(0.5, 1.0)
    assert_close(ref.posture_velocity, np.array([1.0, 0.2, 0, 0]) * dsig, what="posture velocity")
    yaw = np.arctan2(ref.base.rotation[1, 0], ref.base.rotation[0, 0])
    assert yaw == pytest.approx(0.15)  # half of 0.3 rad
    assert_close(ref.base.velocity[3:], [0.0, 0.0, 0.3 * dsig], what="yaw rate")
