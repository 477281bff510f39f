"""The rehearsal (`controllers.control.rehearsal`): swing paths, knot postures, scene rows, the rehearsed motion.

The swing paths and the scene rows are checked against their own definitions (finite
differences); the rehearsal of the wall top (3 s phases) against what it promises: the joint
limits and acceleration bound kept, every contact held, no link nearer a block than it may be,
every swing landed, and a reference that is the rehearsed motion itself.
"""

from __future__ import annotations

import numpy as np
import pytest

pin = pytest.importorskip("pinocchio")

from mcwcm.controllers.control.motion_reference import MotionReference  # noqa: E402
from mcwcm.controllers.control.rehearsal import (  # noqa: E402
    KnotPostures,
    RehearsedReference,
    SceneClearance,
    SwingPath,
    knot_stances,
    rehearse,
)
from mcwcm.controllers.control.rehearsal.knot_postures import BLEND_START  # noqa: E402
from mcwcm.controllers.control.rehearsal.scene_clearance import NEIGHBOUR_DEPTH  # noqa: E402
from mcwcm.controllers.control.rehearsal.swing_path import (  # noqa: E402
    LAND_START,
    LIFT,
    RISE_END,
    UNDER_LAND_END,
    UNDER_LAND_START,
    way_out,
)
from mcwcm.robots.scenarios import scenario  # noqa: E402

RNG = np.random.default_rng(7)


def _rotation(rng) -> np.ndarray:
    return pin.exp3(rng.normal(size=3))


def _path(rng, leaving=True) -> SwingPath:
    normal = rng.normal(size=3)
    start = (_rotation(rng), rng.normal(size=3))
    target = (_rotation(rng), rng.normal(size=3))
    return SwingPath.between(start, target, normal, 2.0 + rng.uniform(), rng.normal(size=3) if leaving else None)


@pytest.mark.parametrize("seed", range(20))
def test_a_swing_path_starts_and_lands_at_rest_through_its_via_points(seed):
    rng = np.random.default_rng(seed)
    path = _path(rng, leaving=seed % 2 == 0)
    p0, p1, p2, p3 = path.via
    for s, point in ((0.0, p0), (RISE_END, p1), (LAND_START, p2), (1.0, p3)):
        pose = path.at(s)
        np.testing.assert_allclose(pose.position, point, atol=1e-12)
        np.testing.assert_allclose(pose.velocity[:3], 0.0, atol=1e-12)  # at rest at every via point
    np.testing.assert_allclose(path.at(0.0).rotation, path.start_rotation, atol=1e-12)
    np.testing.assert_allclose(path.at(LAND_START).rotation, path.target_rotation, atol=1e-9)
    np.testing.assert_allclose(path.at(1.0).velocity, 0.0, atol=1e-12)
    n = path.normal
    assert n @ (p1 - p3) >= LIFT - 1e-12  # it crosses over at least LIFT above the target's plane
    np.testing.assert_allclose(p2, p3 + LIFT * n, atol=1e-12)
    for s in np.linspace(LAND_START, 1.0, 7):  # and lands straight along the target's normal
        offset = path.at(s).position - p3
        np.testing.assert_allclose(offset - (offset @ n) * n, 0.0, atol=1e-12)


@pytest.mark.parametrize("seed", range(10))
def test_a_swing_paths_velocity_and_acceleration_are_its_derivatives(seed):
    rng = np.random.default_rng(100 + seed)
    path = _path(rng)
    h = 1e-6
    for s in rng.uniform(0.02, 0.98, size=8):
        if min(abs(s - RISE_END), abs(s - LAND_START)) < 1e-3:
            continue
        dt = h * path.duration
        before, now, after = path.at(s - h), path.at(s), path.at(s + h)
        np.testing.assert_allclose(now.velocity[:3], (after.position - before.position) / (2 * dt), atol=1e-5)
        np.testing.assert_allclose(now.acceleration[:3], (after.velocity[:3] - before.velocity[:3]) / (2 * dt), atol=1e-4)
        turn = pin.log3(after.rotation @ before.rotation.T) / (2 * dt)
        np.testing.assert_allclose(now.velocity[3:], turn, atol=1e-5)  # world angular velocity


def test_a_path_already_far_out_does_not_rise_and_one_leaving_a_surface_lifts_off_it():
    start, target = (np.eye(3), np.array([0.0, 0.0, 0.5])), (np.eye(3), np.array([0.3, 0.0, 0.0]))
    far = SwingPath.between(start, target, [0.0, 0.0, 1.0], 3.0)
    np.testing.assert_allclose(far.via[1], start[1])  # 0.5 m above the target's plane already
    low = SwingPath.between((np.eye(3), np.array([0.0, 0.0, 0.02])), target, [0.0, 0.0, 1.0], 3.0, leaving=[0.0, 0.0, 1.0])
    np.testing.assert_allclose(low.via[1], [0.0, 0.0, 0.12])  # lifted LIFT off the surface it leaves, and so above LIFT
    side = SwingPath.between((np.eye(3), np.zeros(3)), target, [0.0, 0.0, 1.0], 3.0, leaving=[-1.0, 0.0, 0.0])
    np.testing.assert_allclose(side.via[1], [-LIFT, 0.0, LIFT])  # off the wall it leaves, then up to LIFT above the floor


def _rail():
    """The top of a rail 8 cm wide (y from -0.51 to -0.43), 1 m up, tilted a little about x."""
    from mcwcm.robots.scene import Block, SceneSurface

    c, s = np.cos(0.1), np.sin(0.1)
    block = Block("rail", np.array([0.3, -0.47, 0.97]), np.array([[1, 0, 0], [0, c, -s], [0, s, c]]), np.array([1.6, 0.08, 0.06]))
    return SceneSurface("rail.top", block, "+z", 0.8)


@pytest.mark.parametrize("y", [-0.40, -0.47, -0.53, -0.30, -0.20, -0.75])
def test_a_hand_under_its_target_leaves_the_footprint_before_it_rises(y):
    """A hand hanging below a narrow rail (within `reach` of its top's rectangle, behind its plane)
    moves out in the plane, by the shorter way, to `reach` beyond the rectangle, then rises: no
    point of the leave-and-rise legs is under the top; beyond `reach` the path is the plain one."""
    face, reach = _rail(), 0.16
    t, b, n = face.rotation.T
    start = (np.eye(3), np.array([0.1, y, 0.73]))
    target = (np.eye(3), face.point(-0.15, 0.0))
    path = SwingPath.between(start, target, n, 3.0, face=face, reach=reach)
    d = start[1] - face.center
    under = abs(b @ d) < 0.04 + reach and abs(t @ d) < 0.8 + reach
    assert len(path.via) == (5 if under else 4)
    if not under:
        assert way_out(face, start[1], reach) is None
        return
    out = path.via[1]
    np.testing.assert_allclose(n @ (out - face.center), n @ d, atol=1e-12)  # in the face's plane
    assert abs(abs(b @ (out - face.center)) - (0.04 + reach)) < 1e-12  # the shorter way: across the rail
    assert np.sign(b @ (out - face.center)) == np.sign(b @ d)
    for s in np.linspace(0.5 * RISE_END, RISE_END, 41):  # from there on, never under the top
        e = path.at(s).position - face.center
        assert abs(b @ e) >= 0.04 + reach - 1e-9 or n @ e >= 0.0
    for s, point in ((0.0, path.via[0]), (0.5 * RISE_END, out), (RISE_END, path.via[2]), (UNDER_LAND_START, path.via[3]),
                     (UNDER_LAND_END, path.via[4]), (1.0, path.via[4])):  # on the target early, and held there
        np.testing.assert_allclose(path.at(s).position, point, atol=1e-12)
        np.testing.assert_allclose(path.at(s).velocity[:3], 0.0, atol=1e-12)
    assert n @ (path.via[2] - target[1]) >= LIFT - 1e-12
    assert way_out(face, face.center + 0.01 * n, reach) is None  # above the plane: nothing to leave


@pytest.fixture(scope="module")
def wall_top():
    """The wall top at 3 s phases, its knot stances and its rehearsal."""
    from mcwcm.controllers.pipeline.closed_loop import prepare

    problem, plan = prepare(scenario("wall-top"), duration=3.0)
    stances = [r.stance for r in problem.results]
    knots = knot_stances(problem.robot, problem.scene, [r.phase for r in problem.results], stances, plan)
    postures = KnotPostures(plan, knots)
    return problem, plan, stances, knots, postures, rehearse(problem.robot, problem.scene, stances, plan, postures)


@pytest.mark.slow
def test_the_knot_stances_meet_the_plan_and_the_postures_blend_into_the_next_phase(wall_top):
    problem, plan, _, knots, postures, _ = wall_top
    robot = problem.robot
    assert len(knots) == len(plan.times)
    assert max(k.error_m for k in knots) < 1e-5  # every knot of the wall top is reachable
    for k in knots[::10]:
        np.testing.assert_allclose(robot.com(k.q), plan.com[k.knot], atol=1e-5)
    ends = np.concatenate([[0.0], plan.phase_ends])
    for p in range(len(plan.durations) - 1):
        first_next = next(k.q for k in knots if k.phase == p + 1)
        q, v, _, R, _, _ = postures.at(p, ends[p + 1])
        np.testing.assert_allclose(q, first_next[7:], atol=1e-9)  # the posture the limb lands in
        np.testing.assert_allclose(v, 0.0, atol=1e-9)
        np.testing.assert_allclose(R, pin.Quaternion(first_next[6], *first_next[3:6]).toRotationMatrix(), atol=1e-9)
        own = [k for k in knots if k.phase == p]
        q0, *_ = postures.at(p, ends[p] + BLEND_START * plan.durations[p] * 0.5)  # before the blend: the knots' spline
        t_mid = ends[p] + BLEND_START * plan.durations[p] * 0.5
        nearest = min(own, key=lambda k: abs(plan.times[k.knot] - t_mid))
        assert np.abs(q0 - nearest.q[7:]).max() < 0.1


@pytest.mark.slow
def test_the_rehearsal_keeps_its_limits_contacts_and_clearance_and_lands_every_swing(wall_top):
    problem, plan, stances, _, _, reh = wall_top
    robot, model = problem.robot, problem.robot.model
    assert reh.softened == 0 and reh.contacts_softened == 0
    assert np.all(reh.q[:, 7:] >= model.lowerPositionLimit[7:] - 2e-3)
    assert np.all(reh.q[:, 7:] <= model.upperPositionLimit[7:] + 2e-3)
    # RehearsalSettings.acceleration_limit, except where braking wins (`BrakingLimits`): a joint at
    # its limit and still moving outwards is stopped harder (the wall top: arm_left_1 at 0.59 s, 0.24
    # mrad past its limit at 0.16 rad/s, braked at 31.4 rad/s²)
    a, v, q = reh.a[:, 6:], reh.v[:, 6:], reh.q[:, 7:]
    over = np.abs(a) > 30.0 + 1e-6
    at_limit = np.minimum(q - model.lowerPositionLimit[7:], model.upperPositionLimit[7:] - q) < 2e-3
    assert np.all((a * v < 0) & at_limit | ~over)
    assert np.abs(a).max() <= 30.0 + np.abs(v).max() / 0.005  # no more than it takes to stop within a tick
    assert np.abs(reh.v[:, 6:]).max() <= model.velocityLimit[6:].max()
    assert len(reh.arrivals) == 6 and max(a["position_error_m"] for a in reh.arrivals) < 0.01
    assert max(a["rotation_error_rad"] for a in reh.arrivals) < 0.02
    guide = MotionReference(robot, stances, plan)
    clearance = SceneClearance(robot, problem.scene, 0.01, 0.04, (400.0, 40.0))
    vertices = clearance.vertices
    carriers = {s: int(model.frames[robot.frame_id(s)].parentJoint) for s in robot.surfaces}
    for i in range(0, len(reh.times) - 1, 20):
        t, q = reh.times[i], reh.q[i]
        k = guide.phase_at(t)
        if t - guide.starts[k] > 0.6:  # a contact that just landed is pulled onto its stance's pose first (0.1 s time constant)
            for s in guide.contacts[k]:
                _, p = robot.frame_placement(stances[k].q, s)
                pin.framesForwardKinematics(model, robot.data, q)
                M = robot.data.oMf[robot.frame_id(s)]
                assert np.linalg.norm(M.translation - p) < 1e-3, (t, s)
        pin.forwardKinematics(model, robot.data, q)
        points, owner = vertices.world(robot.data)
        depth, _ = problem.scene.depth_within(points, 0.05)
        near = clearance.neighbour_joints(sorted({carriers[s] for s in guide.contacts[k]}),
                                          sorted({carriers[s] for s in guide.swing_surfaces(k)}))
        free = ~np.isin(owner, sorted(near))
        if t - guide.starts[k] > 0.5:  # a surface left with no contact ahead is a free link, lifted off within 0.5 s
            assert depth[free].max() < -0.005, (t, model.names[int(owner[free][np.argmax(depth[free])])])  # 1 cm, less 5 mm
        # the links carrying a contact have no rows (their pose is the contact's), nor a landing surface's
        landing = (t - guide.starts[k]) / (guide.starts[k + 1] - guide.starts[k]) > LAND_START
        own = np.isin(owner, sorted({carriers[s] for s in guide.contacts[k]}
                                    | ({carriers[s] for s in guide.swing_surfaces(k)} if landing else set())))
        assert depth[~own].max() < NEIGHBOUR_DEPTH + 1e-3, t
        assert depth[own].max(initial=-1.0) < 8e-3, t  # a landing sole tilts into its surface by up to 6 mm


@pytest.mark.slow
def test_the_rehearsed_reference_is_the_rehearsed_motion(wall_top):
    problem, plan, stances, _, _, reh = wall_top
    robot = problem.robot
    ref = RehearsedReference(robot, stances, plan, reh)
    starts = ref.starts
    phase = -1
    for i in range(3, len(reh.times) - 1, 97):
        t = reh.times[i]
        k = ref.phase_at(t)
        if k != phase:
            phase = k
            frames = set(ref.contacts[k]) | set(ref.swing_surfaces(k))
            ref.start_phase(k, {s: robot.frame_placement(stances[k].q, s) for s in frames})
        r = ref.at(t)
        np.testing.assert_allclose(r.posture, reh.q[i][7:], atol=1e-12)
        np.testing.assert_allclose(r.com, pin.centerOfMass(robot.model, robot.data, reh.q[i]), atol=1e-12)
        for s, fr in r.swings.items():
            pin.framesForwardKinematics(robot.model, robot.data, reh.q[i])
            np.testing.assert_allclose(fr.position, robot.data.oMf[robot.frame_id(s)].translation, atol=1e-12)
        if t + 2e-3 < starts[k + 1]:  # within a tick: the references' rates are their derivatives
            h = 1e-4
            a, b = ref.at(t + 0.5 * reh.dt - h), ref.at(t + 0.5 * reh.dt + h)
            mid = ref.at(t + 0.5 * reh.dt)
            np.testing.assert_allclose(mid.posture_velocity, (b.posture - a.posture) / (2 * h), atol=1e-6)
            np.testing.assert_allclose(mid.com_velocity, (b.com - a.com) / (2 * h), atol=1e-6)
            turn = pin.log3(b.base.rotation @ a.base.rotation.T) / (2 * h)
            np.testing.assert_allclose(mid.base.velocity[3:], turn, atol=1e-5)


@pytest.mark.slow
def test_a_scene_row_is_the_second_derivative_of_a_vertexs_clearance(wall_top):
    """C q̈ >= d with d = -u·ẍ₀ - Kp δ - Kd δ̇: δ, δ̇ and C q̈ + u·ẍ₀ against finite differences of δ(t)."""
    problem, plan, stances, _, _, reh = wall_top
    robot, model = problem.robot, problem.robot.model
    clearance = SceneClearance(robot, problem.scene, 0.01, 0.04, (400.0, 40.0))
    guide = MotionReference(robot, stances, plan)
    carriers = {s: int(model.frames[robot.frame_id(s)].parentJoint) for s in robot.surfaces}
    checked = 0
    for i in range(50, len(reh.times) - 1, 150):
        q, v = reh.q[i], reh.v[i]
        k = guide.phase_at(reh.times[i])
        clearance.set_phase(sorted({carriers[s] for s in guide.contacts[k]}), sorted({carriers[s] for s in guide.swing_surfaces(k)}))
        pin.forwardKinematics(model, robot.data, q, v, np.zeros(model.nv))
        pin.computeJointJacobians(model, robot.data)
        rows = clearance.approach(robot.data)
        if not len(rows.delta):
            continue
        a = RNG.normal(size=model.nv)
        h = 1e-4

        dm, d0, dp = (_deltas(problem, clearance, rows, pin.integrate(model, q, v * tau + 0.5 * a * tau**2))
                      for tau in (-h, 0.0, h))
        np.testing.assert_allclose(d0, rows.delta, atol=1e-12)
        np.testing.assert_allclose((dp - dm) / (2 * h), rows.rate, atol=1e-6)
        np.testing.assert_allclose((dp - 2 * d0 + dm) / h**2, rows.C @ a + rows.drift, atol=2e-3, rtol=1e-3)
        checked += len(rows.delta)
    assert checked > 20


def _deltas(problem, clearance, rows, q) -> np.ndarray:
    """δ = limit - depth of the rows' vertices at q."""
    pin.forwardKinematics(problem.robot.model, problem.robot.data, q)
    points, _ = clearance.vertices.world(problem.robot.data)
    depth, _ = problem.scene.depth_within(points[rows.vertex], 0.2)
    return rows.limit - depth


@pytest.mark.slow
def test_building_the_rehearsed_reference_leaves_the_robots_dynamics_terms_exact(wall_top):
    """Pinocchio's Ȧ_g v goes wrong on a Data that last ran centerOfMass(q, v, a): the reference keeps its own."""
    from mcwcm.controllers.control.dynamics_terms import dynamics_terms

    problem, plan, stances, _, _, reh = wall_top
    robot, model = problem.robot, problem.robot.model
    rng = np.random.default_rng(5)
    q = robot.q_reference.copy()
    v, a = rng.normal(size=model.nv) * 0.3, rng.normal(size=model.nv)
    RehearsedReference(robot, stances, plan, reh)
    terms = dynamics_terms(robot, q, v, ["left_hand"])
    data = model.createData()
    pin.computeCentroidalMomentumTimeVariation(model, data, q, v, a)
    np.testing.assert_allclose(terms.centroidal_map @ a + terms.centroidal_drift,
                               np.concatenate([data.dhg.linear, data.dhg.angular]), atol=1e-9)
