"""MuJoCo as independent physics: the same robot as Pinocchio's, a stance it holds, a slip it reports."""

import numpy as np
import pytest

import mcwcm
from mcwcm.robots.robots import load_robot, robot_names
from mcwcm.robots.scene import wall_top_scene

mujoco = pytest.importorskip("mujoco", reason="the MuJoCo simulator needs mujoco (pip install mujoco)")

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def wall_top_model(wall_top_problem):
    from mcwcm.controllers.simulation.mujoco_model import build_model

    problem, _ = wall_top_problem
    return problem, build_model(problem.robot, problem.scene)


@pytest.fixture(scope="module", params=robot_names())
def robot_model(request):
    """(robot, its MuJoCo model in the wall-top scene) for every robot."""
    from mcwcm.controllers.simulation.mujoco_model import build_model

    robot = load_robot(request.param)
    return robot, build_model(robot, wall_top_scene())


def _random_q(robot, rng):
    m = robot.model
    q = robot.q_reference.copy()
    q[:3] = rng.normal(size=3) * 0.3
    quat = rng.normal(size=4)
    q[3:7] = quat / np.linalg.norm(quat)
    lo, hi = m.lowerPositionLimit[7:], m.upperPositionLimit[7:]
    q[7:] = lo + rng.random(lo.shape) * (hi - lo)
    return q


def test_the_same_q_and_v_give_the_same_com_frames_velocities_and_contact_points(robot_model, rng):
    """Random states within the joint limits: MuJoCo's CoM, every link's pose and velocity, and
    every surface's contact points agree with Pinocchio's to 1e-6 (m, rad, m/s), on every robot."""
    import pinocchio as pin

    robot, built = robot_model
    m, d = built.model, built.data()
    for _ in range(10):
        q, v = _random_q(robot, rng), rng.normal(size=robot.nv)
        built.state_map.to_mujoco(q, v, d.qpos, d.qvel)
        mujoco.mj_forward(m, d)
        back_q, back_v = built.state_map.from_mujoco(d.qpos, d.qvel)
        np.testing.assert_allclose(back_q, q, atol=1e-12)
        np.testing.assert_allclose(back_v, v, atol=1e-12)
        np.testing.assert_allclose(d.subtree_com[1], robot.com(q), atol=1e-6)
        pin.forwardKinematics(robot.model, robot.data, q, v)
        pin.updateFramePlacements(robot.model, robot.data)
        compared = 0
        for b in range(1, m.nbody):
            name = m.body(b).name
            fid = robot.model.getFrameId(name)
            M = robot.data.oMf[fid]
            np.testing.assert_allclose(d.xpos[b], M.translation, atol=1e-6, err_msg=name)
            np.testing.assert_allclose(d.xmat[b].reshape(3, 3), M.rotation, atol=1e-6, err_msg=name)
            velocity = np.zeros(6)  # MuJoCo: (angular, linear) at the body's frame, world axes
            mujoco.mj_objectVelocity(m, d, mujoco.mjtObj.mjOBJ_XBODY, b, velocity, 0)
            ours = pin.getFrameVelocity(robot.model, robot.data, fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
            np.testing.assert_allclose(velocity[3:], ours.linear, atol=1e-6, err_msg=name)
            np.testing.assert_allclose(velocity[:3], ours.angular, atol=1e-6, err_msg=name)
            compared += 1
        assert compared == m.nbody - 1 == robot.nv - 5  # a body per joint and the base
        for surface, g in built.surface_geoms.items():
            corners, normal = robot.surface_corners(q, surface), robot.frame_placement(q, surface)[0][:, 2]
            np.testing.assert_allclose(_geom_contact_points(m, d, g, robot.surface(surface), normal), corners, atol=1e-6,
                                       err_msg=surface)


def _geom_contact_points(m, d, g, surface, normal):
    """The points of a surface's geom that touch: a box's outer-face corners, or a capsule's outer
    line (its axis moved EDGE_RADIUS along the surface's normal)."""
    from mcwcm.controllers.simulation.mujoco_model import EDGE_RADIUS

    R, p, size = d.geom_xmat[g].reshape(3, 3), d.geom_xpos[g], m.geom_size[g]
    if m.geom_type[g] == mujoco.mjtGeom.mjGEOM_CAPSULE:
        return np.array([p + size[1] * R[:, 2], p - size[1] * R[:, 2]]) + EDGE_RADIUS * normal  # MuJoCo: z from "to" to "from"
    signs = np.sign(surface.corners[:, :2] - surface.corners[:, :2].mean(axis=0))
    local = np.column_stack([signs * size[:2], np.full(len(signs), size[2])])
    return local @ R.T + p


def _hold(problem, seconds, friction_scale=1.0, stance=0):
    """A stance of the wall top (the first by default) held for `seconds` (a plan that keeps the CoM still), in MuJoCo."""
    from mcwcm.controllers.control.controller import WholeBodyController
    from mcwcm.controllers.control.motion_reference import MotionReference
    from mcwcm.controllers.planning.plan import Plan
    from mcwcm.controllers.simulation.mujoco_sim import simulate_mujoco
    from mcwcm.controllers.simulation.simulator import LoopSetup, MuJoCo, SimulationSpan

    robot, first = problem.robot, problem.results[stance]
    plan = Plan.holding(first.stance.com, seconds)
    reference = MotionReference(robot, [first.stance], plan)
    controller = WholeBodyController(robot, reference, [first.contact_set])
    loop = LoopSetup(robot, controller, reference, [first.contact_set], problem.scene)
    return simulate_mujoco(loop, SimulationSpan(duration=seconds), None, MuJoCo(friction_scale=friction_scale))


def test_a_static_stance_holds_in_mujoco(wall_top_problem):
    """Both feet (one on the incline) for 0.5 s, nothing welded: no fall, no failed tick, the feet
    stay put and the CoM where it was, and MuJoCo's contact forces stay inside the true cones."""
    problem, _ = wall_top_problem
    log = _hold(problem, 0.5)
    s = log.summary()
    assert log.stopped is None and log.fell is None and s["steps"] == 500
    assert s["qp_failures"] == 0
    assert log.slip.max() < 0.5e-3  # metres
    assert s["tracking_error_max_m"] < 2e-3
    assert s["contact_margin_min"] > -0.01  # units of the weight
    assert {"left_sole", "right_sole"} <= set(log.slip_surfaces[-1])  # both feet touch at the end


def test_a_stance_on_a_foot_and_both_hands_holds_in_mujoco(wall_top_problem):
    """The wall top's second stance (the inclined foot and both hands on the wall top) for 0.5 s:
    the hands carry their share (it failed within 80 ms while MuJoCo clamped the wrists' torques
    at their effort limits)."""
    problem, _ = wall_top_problem
    log = _hold(problem, 0.5, stance=1)
    s = log.summary()
    assert log.stopped is None and log.fell is None and s["qp_failures"] == 0
    assert log.slip.max() < 3e-3 and s["tracking_error_max_m"] < 2e-3
    assert {"right_sole", "left_hand", "right_hand"} <= set(log.slip_surfaces[-1])


def test_too_little_friction_is_reported_as_slip(wall_top_problem):
    """The same stance on a scene with a fifth of its μ (0.16 against the 0.8 the controller plans
    with): the foot on the incline must slide, and the log says so instead of hiding it."""
    problem, _ = wall_top_problem
    log = _hold(problem, 0.5, friction_scale=0.2)
    assert log.slip.max() > 5e-3 or log.fell is not None
    assert log.slip.max() > 1e-3
    held = _hold(problem, 0.1)
    assert held.slip.max() < 0.2 * log.slip[:100].max() + 1e-4  # the slip is the friction's doing


def test_bad_mujoco_settings_are_clear_errors(wall_top_problem):
    from mcwcm.controllers.simulation.mujoco_model import build_model

    problem, _ = wall_top_problem
    with pytest.raises(mcwcm.InvalidArgument, match="cone must be a FrictionCone"):
        build_model(problem.robot, problem.scene, cone="square")
    with pytest.raises(mcwcm.InvalidArgument, match="friction_scale must be a number > 0"):
        build_model(problem.robot, problem.scene, friction_scale=0.0)


def test_the_links_a_stance_may_touch_with_are_not_a_fall(wall_top_model):
    """The bodies under a surface's body in MuJoCo's tree (the grippers' fingers) and the two above
    it (wrist and forearm, ankle and shin) may touch the scene as the stances do; the thighs, the
    upper arms and the torso may not."""
    from mcwcm.controllers.simulation.mujoco_sim import _carried_bodies, _neighbour_bodies

    problem, built = wall_top_model
    bodies = {built.model.body(b).name for b in range(built.model.nbody)}
    assert _carried_bodies(problem.robot) == {"gripper_left_motor_double_link", "gripper_right_motor_double_link"}
    assert _carried_bodies(problem.robot) | _neighbour_bodies(problem.robot) <= bodies  # MuJoCo's bodies, by name
    assert _neighbour_bodies(problem.robot) == {f"{limb}_{side}_{i}_link" for side in ("left", "right")
                                                   for limb, i in (("arm", 6), ("arm", 5), ("leg", 5), ("leg", 4))}


def test_the_same_dynamics_and_every_torque_reaches_its_joint_unclamped(robot_model, rng):
    """Mass matrix and gravity torques agree with Pinocchio's to rounding, and τ written through
    the state map arrives at each joint as it is: MuJoCo's URDF reader clamps a joint's actuator
    force at its effort limit unless told not to, which once made the "unlimited" motors limited."""
    import pinocchio as pin

    robot, built = robot_model
    m, d = built.model, built.data()
    q = _random_q(robot, rng)
    built.state_map.to_mujoco(q, np.zeros(robot.nv), d.qpos, d.qvel)
    tau = 50.0 * rng.normal(size=robot.nv - 6)  # well above the wrists' 3 N m limits
    built.state_map.controls(tau, d.ctrl)
    mujoco.mj_forward(m, d)
    joints = built.state_map.qvel_index
    np.testing.assert_allclose(d.qfrc_actuator[joints], tau, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(d.qfrc_bias[joints], pin.rnea(robot.model, robot.data, q, np.zeros(robot.nv), np.zeros(robot.nv))[6:],
                               atol=1e-9)
    M = np.zeros((m.nv, m.nv))
    mujoco.mj_fullM(m, d, M)
    ours = pin.crba(robot.model, robot.data, q)
    ours = np.triu(ours) + np.triu(ours, 1).T
    np.testing.assert_allclose(M[np.ix_(joints, joints)], ours[6:, 6:], atol=1e-9)
    from mcwcm.controllers.simulation.mujoco_model import build_model

    limited = build_model(robot, wall_top_scene(), motor_limits=True)
    dl = limited.data()
    limited.state_map.to_mujoco(q, np.zeros(robot.nv), dl.qpos, dl.qvel)
    limited.state_map.controls(tau, dl.ctrl)
    mujoco.mj_forward(limited.model, dl)
    effort = np.asarray(robot.model.effortLimit[6:])
    np.testing.assert_allclose(dl.qfrc_actuator[joints], np.clip(tau, -effort, effort), atol=1e-12)
