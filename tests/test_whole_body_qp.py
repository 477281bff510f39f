"""The whole-body QPs at states the closed loop visited: KKT residuals, the WCM rows, agreement
of the two formulations, the fallback on an infeasible target, and the Pinocchio terms."""

import dataclasses

import numpy as np
import pytest

import mcwcm
from mcwcm.controllers.control.dynamics_terms import dynamics_terms
from mcwcm.controllers.control.force_distribution import ForceDistributor, distribute
from mcwcm.controllers.control.force_qp import ForceQP
from mcwcm.controllers.control.tasks import TaskSettings
from mcwcm.controllers.control.torques import ContactPoints, inverse_dynamics, joint_torques
from mcwcm.controllers.control.whole_body_qp import CERTIFIED, POLISHED, ROW_TOL, WholeBodyQP
from mcwcm.controllers.planning.contact_model import WCMRows
from mcwcm.controllers.solvers import INFINITY, Problem, active_set_solve
from mcwcm.controllers.solvers.equality_elimination import EqualityElimination

pytestmark = pytest.mark.slow  # closed-loop runs and Pinocchio

#: KKT residuals accepted: proxsuite's tolerance is 1e-6 (absolute, on its scaled problem).
KKT_TOL = {"stationarity": 1e-4, "equality": 1e-5, "inequality": 1e-5, "complementarity": 1e-3}


def _ticks(run, every=250):
    """(terms, reference) at every `every`-th logged step of a run, as its controller saw them."""
    ctl, log = run.controller, run.log
    out = []
    for i in range(0, len(log.times), every):
        k = int(log.phase[i])
        ref_obj = ctl.reference
        terms = dynamics_terms(ctl.robot, log.q[i], log.v[i], ref_obj.contacts[k] + ref_obj.swing_surfaces(k))
        ref_obj.start_phase(k, terms.placements)
        out.append((terms, ref_obj.at(float(log.times[i]))))
    return out


@pytest.mark.parametrize("name", ["chimney_run", "wall_top_run"])
def test_qp_answers_pass_kkt_checks_and_keep_every_wcm_row(name, request):
    run = request.getfixturevalue(name)
    ctl = run.controller
    qp = WholeBodyQP(ctl.robot, ctl.wcms, ctl.settings)
    for terms, ref in _ticks(run):
        step = qp.solve(terms, ref)
        assert step.solved, step.status
        for key, tol in KKT_TOL.items():
            assert step.solution.kkt[key] < tol, (key, step.solution.kkt)
        # the full WCM (every row, not only those handed to proxsuite) holds for the wrench
        assert ctl.wcms[ref.phase].at(terms.com).margin(step.wrench) >= -ROW_TOL
        # and the contacts keep still: J q̈ + J̇ v = 0
        for s in ref.contacts:
            np.testing.assert_allclose(terms.jacobians[s] @ step.qdd + terms.drifts[s], 0.0, atol=1e-5)


def _reduced_optimum(problem):
    """The exact optimum of `problem` solved in z, x = x₀ + N z (its equalities eliminated), or None."""
    el = EqualityElimination(*problem.A.shape)
    assert el.eliminate(problem.A, problem.b)
    N, x0 = el.N, el.x0
    bounded = np.flatnonzero(problem.l_box > -INFINITY)
    C = np.vstack([problem.C @ N, N[bounded]])
    shift = np.concatenate([problem.C @ x0, x0[bounded]])
    lower = np.concatenate([problem.lower, problem.l_box[bounded]]) - shift
    upper = np.concatenate([problem.upper, problem.u_box[bounded]])
    upper = np.where(upper >= INFINITY, INFINITY, upper - shift)
    z = active_set_solve(Problem(N.T @ problem.P @ N, N.T @ (problem.P @ x0 + problem.q), C=C, lower=lower, upper=upper))
    return x0 + N @ z.x if z.solved else None


@pytest.mark.parametrize("name", ["chimney_run", "wall_top_run"])
def test_the_reduced_tick_has_the_whole_problems_optimum(name, request):
    """Eliminating the contacts' equalities changes the variables, not the optimum: both solved exactly
    (quadprog) agree to 1e-8; and the controller's answers are that optimum, to 1e-8 where certified
    on their binding rows (most ticks) and to proxsuite's tolerance where not."""
    run = request.getfixturevalue(name)
    ctl = run.controller
    qp = WholeBodyQP(ctl.robot, ctl.wcms, ctl.settings)
    statuses = []
    for terms, ref in _ticks(run, every=50):
        step = qp.solve(terms, ref)
        assert step.solved
        problem = step.solution.problem()
        exact = active_set_solve(problem)
        assert exact.solved
        scale = 1.0 + np.abs(exact.x).max()
        np.testing.assert_allclose(_reduced_optimum(problem), exact.x, atol=1e-8 * scale)
        exactly = step.status in (CERTIFIED, POLISHED)
        np.testing.assert_allclose(step.qdd, exact.x, atol=(1e-8 if exactly else 1e-3) * scale)
        statuses.append(exactly)
    assert np.mean(statuses) > 0.5, statuses


def test_the_force_variable_qp_makes_the_same_motion(wall_top_run):
    ctl = wall_top_run.controller
    wcm_qp = WholeBodyQP(ctl.robot, ctl.wcms, ctl.settings)
    force_qp = ForceQP(ctl.robot, ctl.contact_sets, ctl.settings)
    for terms, ref in _ticks(wall_top_run, every=500):
        a, b = wcm_qp.solve(terms, ref), force_qp.solve(terms, ref)
        assert a.solved and b.solved
        assert max(b.solution.kkt.values()) < 1e-3
        # same tasks, and forces that cost almost nothing: the same q̈ to a small fraction
        assert np.linalg.norm(a.qdd - b.qdd) <= 1e-3 * (1.0 + np.linalg.norm(a.qdd))
        np.testing.assert_allclose(b.forces.sum(axis=0), b.wrench[:3], atol=1e-3 * ctl.robot.mass)


def test_an_infeasible_strict_target_gets_the_fallback_and_its_status(wall_top_run):
    """Falling faster than gravity needs the ground to pull: held strictly, the CoM task has no
    answer under the WCM. The QP says so, and the fallback keeps the contacts still."""
    ctl = wall_top_run.controller
    settings = dataclasses.replace(ctl.settings, strict=("com",))
    qp = WholeBodyQP(ctl.robot, ctl.wcms, settings)
    terms, ref = _ticks(wall_top_run)[0]
    falling = dataclasses.replace(ref, com_acceleration=np.array([0.0, 0.0, -30.0]))
    step = qp.solve(terms, falling)
    assert not step.solved
    assert step.status != "PROXQP_SOLVED"
    assert np.all(np.isfinite(step.qdd))
    for s in ref.contacts:
        np.testing.assert_allclose(terms.jacobians[s] @ step.qdd + terms.drifts[s], 0.0, atol=1e-8)
    # the same QP with the target it can meet is solved again at once
    assert qp.solve(terms, ref).solved


def test_dynamics_terms_agree_with_pinocchio(chimney_run):
    import pinocchio as pin

    robot = chimney_run.controller.robot
    m = robot.model
    rng = np.random.default_rng(3)
    q = robot.q_reference.copy()
    q[7:] += rng.normal(size=m.nq - 7) * 0.05
    v, a = rng.normal(size=m.nv) * 0.3, rng.normal(size=m.nv)
    terms = dynamics_terms(robot, q, v, ["left_hand", "right_sole"])
    d = m.createData()
    pin.computeCentroidalMomentumTimeVariation(m, d, q, v, a)
    np.testing.assert_allclose(terms.centroidal_map @ a + terms.centroidal_drift,
                               np.concatenate([d.dhg.linear, d.dhg.angular]), atol=1e-10)
    np.testing.assert_allclose(terms.com, pin.centerOfMass(m, d, q), atol=1e-12)
    pin.forwardKinematics(m, d, q, v, a)
    pin.updateFramePlacements(m, d)
    for s in ("left_hand", "right_sole"):
        acc = pin.getFrameClassicalAcceleration(m, d, robot.frame_id(s), pin.ReferenceFrame.LOCAL_WORLD_ALIGNED).vector
        np.testing.assert_allclose(terms.jacobians[s] @ a + terms.drifts[s], acc, atol=1e-10)


def test_fast_inverse_dynamics_matches_rnea_with_external_forces(wall_top_run, rng):
    ctl = wall_top_run.controller
    m = ctl.robot.model
    terms, ref = _ticks(wall_top_run)[2]
    q = terms.q.copy()  # joint_torques checks the limits, which the simulation may graze by a milliradian
    q[7:] = np.clip(q[7:], m.lowerPositionLimit[7:], m.upperPositionLimit[7:])
    terms = dynamics_terms(ctl.robot, q, terms.v, ref.contacts)
    cs = ctl.contact_sets[ref.phase]
    forces = rng.normal(size=(len(cs), 3)) * 100
    qdd = rng.normal(size=terms.v.shape[0])
    fast = inverse_dynamics(ctl.robot, terms, qdd, ContactPoints(cs), forces)
    slow = joint_torques(ctl.robot, terms.q, terms.v, qdd, list(cs), forces)
    np.testing.assert_allclose(fast, slow, atol=1e-8)


def test_warm_distribution_equals_a_fresh_one_along_a_drifting_wrench(wall_top_run):
    """The distributor's one-solve path (last answer's active set) must give the QP's answer."""
    ctl = wall_top_run.controller
    for k in (1, 3, 5):
        cs = ctl.contact_sets[k]
        d = ForceDistributor(cs)
        point = ctl.reference.stances[k].com
        base = np.concatenate([-ctl.robot.mass * np.asarray(mcwcm.GRAVITY), np.zeros(3)])
        for i in range(60):
            w = base + np.array([5 * np.sin(0.1 * i), 3 * np.cos(0.07 * i), 10 * np.sin(0.05 * i), 2.0, -1.0, 0.5])
            warm, cold = d.distribute(w, point), distribute(cs, w, point)
            assert warm.status == cold.status == "ok"
            np.testing.assert_allclose(warm.forces, cold.forces, atol=1e-6 * np.abs(w).max())
            assert np.all(warm.alpha >= 0.0)


def test_task_settings_name_a_weight_for_every_task():
    s = TaskSettings()
    assert all(s.weight(t) > 0 for t in ("com", "angular_momentum", "posture", "base", "swing"))


def test_both_qps_satisfy_the_solver_protocol(wall_top_run):
    from mcwcm.controllers.control import WholeBodyQPSolver

    assert isinstance(wall_top_run.controller.qp, WholeBodyQPSolver)
    forces = ForceQP.__new__(ForceQP)  # the protocol is structural: a ForceQP has solve(terms, ref)
    assert isinstance(forces, WholeBodyQPSolver) and not isinstance(object(), WholeBodyQPSolver)


def test_without_torques_the_wcm_tick_skips_forces_and_torques_and_keeps_its_qdd(wall_top_problem):
    from mcwcm.controllers.control.controller import WholeBodyController
    from mcwcm.controllers.control.motion_reference import MotionReference
    from mcwcm.controllers.simulation.simulator import LoopSetup
    from mcwcm.controllers.simulation.welded import simulate

    problem, plan = wall_top_problem
    robot = problem.robot
    stances, sets = [r.stance for r in problem.results], [r.contact_set for r in problem.results]
    full = WholeBodyController(robot, MotionReference(robot, stances, plan), sets)
    cheap = WholeBodyController(robot, MotionReference(robot, stances, plan), sets, WCMRows(torques=False))
    q, v = stances[0].q.copy(), np.zeros(robot.nv)
    v[6:] = 0.1 * np.sin(np.arange(robot.nv - 6))
    a, b = full.tick(0.3, q, v), cheap.tick(0.3, q, v)
    assert a.tau is not None and b.tau is None and b.forces is None and b.distribution == "skipped"
    np.testing.assert_allclose(b.qdd, a.qdd, rtol=1e-12, atol=1e-12)  # the same QP, to rounding
    np.testing.assert_allclose(b.wrench, a.wrench, rtol=1e-12, atol=1e-9)
    assert b.timing["forces"] == b.timing["torques"] == 0.0 and a.timing["forces"] > 0.0
    with pytest.raises(mcwcm.InvalidArgument, match="torques=True"):
        simulate(LoopSetup(robot, cheap, cheap.reference, sets))
