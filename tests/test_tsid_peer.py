"""TSID itself as the peer controller: the same q̈ as the WCM controller where no inequality binds,
its forces balance the robot in the project's model, and it runs a scenario in closed loop.

TSID runs in its own environment (it needs Pinocchio 3.4); without it these tests skip, saying
how to make it. CI makes it (`python controllers/peers/tsid_environment.py`)."""

from __future__ import annotations

import numpy as np
import pytest

import mcwcm
from mcwcm.controllers.control.controller import FRICTION_SAFETY, WholeBodyController
from mcwcm.controllers.control.motion_reference import MotionReference
from mcwcm.controllers.peers import TSIDController, tsid_python
from mcwcm.controllers.planning.contact_model import WCMRows

pytestmark = pytest.mark.slow  # Pinocchio, a TSID server process

needs_tsid = pytest.mark.skipif(tsid_python() is None, reason="TSID's environment is missing: "
                                "`python controllers/peers/tsid_environment.py` makes .venv-tsid (or set MCWCM_TSID_PYTHON)")


def _controllers(problem, plan):
    robot = problem.robot
    stances, sets = [r.stance for r in problem.results], [r.contact_set for r in problem.results]
    ours = WholeBodyController(robot, MotionReference(robot, stances, plan), sets, WCMRows())
    return ours, TSIDController(robot, MotionReference(robot, stances, plan), sets)


def _moving_first_stance(problem):
    """(q, v): the wall top's first stance with its joints moving (so that q̈ is not zero)."""
    robot = problem.robot
    q, v = problem.results[0].stance.q.copy(), np.zeros(robot.nv)
    v[6:] = 0.1 * np.sin(np.arange(robot.nv - 6))
    return q, v


@needs_tsid
@pytest.mark.parametrize("case", ["wall_top_problem", "g1_step_problem"])
def test_tsid_and_the_wcm_controller_make_the_same_qdd_on_a_static_stance(case, request):
    """Talos's wall top and G1's step-up, both feet, at the first stance with the joints moving (so
    that q̈ is not zero): no inequality binds, and the two QPs differ only in their
    regularisation (ε |q̈|² here, the contact wrenches' there). Measured on Talos: 3.5e-4 rad/s²
    apart at |q̈| 4.4 (8e-5 relative)."""
    problem, plan = request.getfixturevalue(case)
    ours, peer = _controllers(problem, plan)
    try:
        robot = problem.robot
        q, v = _moving_first_stance(problem)
        a, b = ours.tick(0.0, q, v), peer.tick(0.0, q, v)
        assert a.solved and b.solved and b.step.status == "HQP_STATUS_OPTIMAL"
        scale = np.abs(a.qdd).max()
        assert scale > 1.0  # a real motion to agree on
        assert np.abs(a.qdd - b.qdd).max() <= 1e-3 * scale
        np.testing.assert_allclose(b.wrench, a.wrench, atol=1e-3 * robot.weight)
        # TSID's forces (read back into the world frame) balance the base in the project's model,
        # and its torques are the joints' rows of the same dynamics
        import pinocchio as pin

        from mcwcm.controllers.control.torques import ContactPoints, point_jacobians

        M = pin.crba(robot.model, robot.data, q)
        M = np.triu(M) + np.triu(M, 1).T
        h = pin.nonLinearEffects(robot.model, robot.data, q, v)
        J = point_jacobians(b.terms, ContactPoints(ours.contact_sets[0]))
        residual = M @ b.qdd + h - J.T @ b.forces.reshape(-1)
        assert np.abs(residual[:6]).max() < 1e-6 * robot.weight
        assert np.abs(residual[6:] - b.tau).max() < 1e-6 * robot.weight
        normals = np.array([c.normal for c in ours.contact_sets[0].contacts])
        assert np.all(np.einsum("ij,ij->i", b.forces, normals) >= -1e-9)
    finally:
        peer.close()


@needs_tsid
def test_a_tick_tsid_fails_brakes_with_our_fallback_not_tsids_numbers(wall_top_problem):
    """A failed HQP (here its answer replaced by one with status 1 and NaN everywhere): the command
    is the braking fallback, with finite torques that balance it by inverse dynamics."""
    from mcwcm.controllers.control.acceleration_problem import fallback_acceleration

    problem, plan = wall_top_problem
    _, peer = _controllers(problem, plan)
    try:
        q, v = _moving_first_stance(problem)
        good = peer.tick(0.0, q, v)
        call = peer._call

        def failing(message):
            answer = call(message)
            bad = {name: np.full_like(f, np.nan) for name, f in answer["forces"].items()}
            return {**answer, "status": 1, "qdd": np.full_like(answer["qdd"], np.nan), "tau": np.full_like(answer["tau"], np.nan),
                    "forces": bad}

        peer._call = failing
        cmd = peer.tick(0.0, q, v)
        assert not cmd.solved and cmd.step.status == "HQP_STATUS_1"
        np.testing.assert_allclose(cmd.qdd, fallback_acceleration(cmd.terms, cmd.reference.contacts))
        assert np.isfinite(cmd.tau).all() and np.isfinite(cmd.forces).all() and cmd.distribution in ("ok", "nearest")
        assert not np.allclose(cmd.tau, good.tau)
    finally:
        peer._call = call
        peer.close()


@needs_tsid
def test_tsid_contacts_are_the_projects_pyramids_on_four_points(chimney_problem):
    """The chimney's feet edges (2 corners) become 4 points, each corner twice; μ' = 0.9 μ / √2,
    the tangential bound that makes TSID's square pyramid the project's 4-sided one."""
    problem, plan = chimney_problem
    _, peer = _controllers(problem, plan)
    try:
        _, phases, _ = peer._setup(peer.reference)
        first = phases[0]["contacts"]
        sets = problem.results[0].contact_set
        assert len(first) == 2  # two feet edges
        for c in first:
            points = np.asarray(c["points"]).T
            assert points.shape == (4, 3)
            np.testing.assert_allclose(points[:2], points[2:])
            np.testing.assert_allclose(points[:, 2], 0.0, atol=1e-9)  # on the frame's plane, z the normal
            assert c["mu"] == pytest.approx(FRICTION_SAFETY * sets.contacts[0].mu / np.sqrt(2.0))
    finally:
        peer.close()


@needs_tsid
def test_tsid_runs_the_chimney_in_closed_loop(chimney_problem, chimney_run):
    """The whole chimney motion under TSID: no failed tick, the contacts' wrenches in their cones
    (to 1e-3 of the weight) and tracking as good as the WCM controller's to within 10 % at worst."""
    from mcwcm.controllers.pipeline.closed_loop import run_closed_loop
    from mcwcm.controllers.pipeline.controller_spec import TSIDPeer

    problem, plan = chimney_problem
    run = run_closed_loop(problem, plan, TSIDPeer())  # TSID itself
    s, w = run.log.summary(), chimney_run.log.summary()
    assert s["stopped"] is None and s["qp_failures"] == 0 and s["steps"] == w["steps"]
    assert s["contact_margin_min"] > -1e-3
    assert s["tracking_error_max_m"] <= 1.1 * w["tracking_error_max_m"]
    parts = np.asarray(run.log.tick_parts)  # TSID's own: problem data, solve, read-out; τ comes with the solve
    assert np.all(parts[:, :3] > 0) and np.all(parts[:, 3] == 0)


def test_without_tsid_the_peer_says_how_to_get_it(monkeypatch, wall_top_problem):
    monkeypatch.setenv("MCWCM_TSID_PYTHON", "/nonexistent/python")
    assert tsid_python() is None
    problem, plan = wall_top_problem
    robot = problem.robot
    with pytest.raises(mcwcm.MissingDependency, match=r"tsid_environment\.py"):
        TSIDController(robot, MotionReference(robot, [r.stance for r in problem.results], plan),
                       [r.contact_set for r in problem.results])


def test_a_robot_without_a_urdf_cannot_be_given_to_tsid(wall_top_problem):
    import copy

    problem, plan = wall_top_problem
    robot = copy.copy(problem.robot)
    robot.urdf = None
    with pytest.raises(mcwcm.InvalidArgument, match=r"Robot\.urdf"):
        TSIDController(robot, MotionReference(robot, [r.stance for r in problem.results], plan),
                       [r.contact_set for r in problem.results])
    assert problem.robot.urdf.endswith("talos_reduced.urdf")
