"""Disturbances as data: each kind does to the simulation what it says, and none does nothing."""

import numpy as np
import pytest
from conftest import assert_close

from mcwcm.controllers.simulation.disturbances import (
    Disturbances,
    ModelError,
    Push,
    Sensing,
    StateFeed,
    perturbed_robot,
    push_generalised_force,
)
from mcwcm.exceptions import InvalidArgument


@pytest.mark.parametrize("make, field", [
    (lambda: Push(0.1, (1.0, 2.0), 0.1), "push.force"),
    (lambda: Push(0.1, (1.0, 2.0, float("nan")), 0.1), "push.force"),
    (lambda: Push(-1.0, (1.0, 0.0, 0.0), 0.1), "push.time"),
    (lambda: Push(0.1, (1.0, 0.0, 0.0), 0.0), "push.duration"),
    (lambda: ModelError(mass_scale=0.0), "mass_scale"),
    (lambda: ModelError(inertia_scale=-1.0), "inertia_scale"),
    (lambda: ModelError(com_offset=(0.0, 0.0)), "com_offset"),
    (lambda: Sensing(sigma_q=-1e-3), "sigma_q"),
    (lambda: Sensing(delay=float("inf")), "delay"),
    (lambda: Disturbances(pushes=((0.1, 1.0, 0.0, 0.0, 0.1),)), "pushes"),
])
def test_bad_disturbances_name_their_field(make, field):
    with pytest.raises(InvalidArgument, match=field):
        make()


def test_a_push_acts_only_in_its_window():
    p = Push(0.5, (0.0, 100.0, 0.0), 0.1)
    assert [p.active(t) for t in (0.499, 0.5, 0.55, 0.599, 0.6)] == [False, True, True, True, False]
    assert p.impulse == pytest.approx(10.0)
    assert Disturbances().none and not Disturbances(pushes=(p,)).none
    assert Disturbances(pushes=(p,)).active_pushes(0.52) == [p]


# ---- the simulated robot and the state the controller sees --------------------------------------

@pytest.fixture(scope="module")
def talos():
    from mcwcm.robots.talos import load_talos

    return load_talos()


@pytest.mark.slow
def test_the_simulated_robot_is_heavier_and_its_com_moved_the_controllers_is_not(talos):
    import pinocchio as pin

    q = talos.q_reference
    nominal_mass, nominal_com = talos.mass, talos.com(q)
    sim = perturbed_robot(talos, ModelError(mass_scale=1.05, com_offset=(0.02, -0.01, 0.0)))
    assert sim.mass == pytest.approx(1.05 * nominal_mass, rel=1e-12)
    assert sim.weight == pytest.approx(1.05 * talos.weight, rel=1e-12)
    # the base of q_reference is not turned: the root frame's offset is the world's
    assert_close(np.array(pin.centerOfMass(sim.model, sim.data, q)), nominal_com + np.array([0.02, -0.01, 0.0]), atol=1e-12,
                 what="the simulated CoM")
    assert talos.mass == nominal_mass and np.array_equal(talos.com(q), nominal_com)
    assert perturbed_robot(talos, ModelError()) is talos
    # inertia: every link's rotational inertia times mass_scale * inertia_scale
    scaled = perturbed_robot(talos, ModelError(mass_scale=1.1, inertia_scale=2.0))
    j = talos.model.getJointId("arm_left_4_joint")
    assert_close(scaled.model.inertias[j].inertia, 2.2 * talos.model.inertias[j].inertia, atol=1e-15, what="inertia")


@pytest.mark.slow
def test_mujoco_bodies_scale_as_the_welded_robot(wall_top_problem):
    mujoco = pytest.importorskip("mujoco")
    from mcwcm.controllers.simulation.disturbances import perturb_mujoco
    from mcwcm.controllers.simulation.mujoco_model import build_model

    problem, _ = wall_top_problem
    talos = problem.robot
    built = build_model(talos, problem.scene)
    m = built.model
    before = float(m.body_mass.sum())
    perturb_mujoco(m, ModelError(mass_scale=0.9, com_offset=(0.0, 0.0, 0.03)))
    assert float(m.body_mass.sum()) == pytest.approx(0.9 * before, rel=1e-12)
    d = built.data()
    q0 = talos.q_reference
    built.state_map.to_mujoco(q0, np.zeros(talos.nv), d.qpos, d.qvel)
    mujoco.mj_forward(m, d)
    assert_close(np.array(d.subtree_com[1]), talos.com(q0) + np.array([0.0, 0.0, 0.03]), atol=1e-6, what="MuJoCo's CoM")


@pytest.mark.slow
def test_a_push_is_the_transpose_jacobian_times_its_force(talos, rng):
    """Virtual work: (Jᵀ F) · v is the push's power F · ṗ for any velocity."""
    import pinocchio as pin

    data = talos.model.createData()
    q = talos.q_reference
    push = Push(0.0, (30.0, -70.0, 12.0), 0.1, body="arm_left_4_link")
    generalised = push_generalised_force(talos, data, q, push)
    fid = talos.frame_id("arm_left_4_link")
    for _ in range(5):
        v = rng.normal(size=talos.nv)
        pin.forwardKinematics(talos.model, data, q, v)
        velocity = pin.getFrameVelocity(talos.model, data, fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED).linear
        assert generalised @ v == pytest.approx(np.asarray(push.force) @ velocity, rel=1e-10, abs=1e-10)


@pytest.mark.slow
def test_the_state_feed_delays_and_noises_as_told(talos):
    nv = talos.nv
    q0 = talos.q_reference
    exact = StateFeed(talos.model, Sensing(), 1e-3)
    v = np.ones(nv)
    assert exact(q0, v)[0] is q0 and exact.exact
    delayed = StateFeed(talos.model, Sensing(delay=0.003), 1e-3)
    seen = [delayed(q0, np.full(nv, float(i)))[1][0] for i in range(6)]
    assert seen == [0.0, 0.0, 0.0, 0.0, 1.0, 2.0]  # three steps late; the first state until then
    with pytest.raises(InvalidArgument, match="delay"):
        Sensing(delay=0.0025)
    with pytest.raises(InvalidArgument, match="delay"):
        StateFeed(talos.model, Sensing(delay=0.003), 2e-3)
    noisy = StateFeed(talos.model, Sensing(sigma_q=1e-3, sigma_v=1e-2, seed=3), 1e-3)
    samples = np.array([noisy(q0, np.zeros(nv))[1] for _ in range(400)])
    assert np.std(samples) == pytest.approx(1e-2, rel=0.05)
    again = StateFeed(talos.model, Sensing(sigma_q=1e-3, sigma_v=1e-2, seed=3), 1e-3)
    assert np.array_equal(again(q0, np.zeros(nv))[1], samples[0])  # seeded
    q_seen = np.array([noisy(q0, np.zeros(nv))[0] for _ in range(400)])
    inside = (q_seen[:, 7:] >= talos.model.lowerPositionLimit[7:]) & (q_seen[:, 7:] <= talos.model.upperPositionLimit[7:])
    assert inside.all()
    moved = q_seen[:, 7:] - q0[7:]
    free = (q0[7:] - talos.model.lowerPositionLimit[7:] > 0.01) & (talos.model.upperPositionLimit[7:] - q0[7:] > 0.01)
    assert np.std(moved[:, free]) == pytest.approx(1e-3, rel=0.05)


# ---- whole runs: each kind changes what it says, a zero one nothing ------------------------------

def _hold(problem, seconds, disturbances, simulator="pinocchio", stance=0):
    """A stance of the wall top held for `seconds` under `disturbances` (None: a span without any) in either simulator."""
    from mcwcm.controllers.control.controller import WholeBodyController
    from mcwcm.controllers.control.motion_reference import MotionReference
    from mcwcm.controllers.planning.plan import Plan
    from mcwcm.controllers.simulation.mujoco_sim import simulate_mujoco
    from mcwcm.controllers.simulation.simulator import LoopSetup, MuJoCo, SimulationSpan
    from mcwcm.controllers.simulation.welded import simulate

    robot, first = problem.robot, problem.results[stance]
    plan = Plan.holding(first.stance.com, seconds)
    reference = MotionReference(robot, [first.stance], plan)
    controller = WholeBodyController(robot, reference, [first.contact_set])
    loop = LoopSetup(robot, controller, reference, [first.contact_set], problem.scene)
    span = SimulationSpan() if disturbances is None else SimulationSpan(disturbances=disturbances)
    if simulator == "mujoco":
        return simulate_mujoco(loop, span, None, MuJoCo())
    return simulate(loop, span)


def _same_logs(a, b):
    for name in ("q", "v", "qdd", "com", "contact_margin", "slip"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name


@pytest.mark.slow
@pytest.mark.parametrize("simulator", ["pinocchio", "mujoco"])
def test_no_disturbance_changes_nothing(wall_top_problem, simulator):
    problem, _ = wall_top_problem
    _same_logs(_hold(problem, 0.2, None, simulator), _hold(problem, 0.2, Disturbances(), simulator))
    # a push of zero force, a model error of one: the same run too
    zero = Disturbances(pushes=(Push(0.05, (0.0, 0.0, 0.0), 0.05),), model=ModelError(mass_scale=1.0))
    _same_logs(_hold(problem, 0.2, None, simulator), _hold(problem, 0.2, zero, simulator))


@pytest.mark.slow
@pytest.mark.parametrize("simulator", ["pinocchio", "mujoco"])
def test_a_push_moves_the_com_its_way_and_only_from_its_start(wall_top_problem, simulator):
    problem, _ = wall_top_problem
    calm = _hold(problem, 0.3, None, simulator)
    push = Push(0.1, (0.0, 150.0, 0.0), 0.1)
    pushed = _hold(problem, 0.3, Disturbances(pushes=(push,)), simulator)
    before = np.flatnonzero(calm.times <= 0.1)  # the step at 0.1 s logs the state before the push acts
    assert np.array_equal(calm.com[before], pushed.com[before])
    moved = pushed.com - calm.com
    assert moved[np.flatnonzero(calm.times > 0.15), 1].min() > 1e-4  # along +y, m
    assert np.abs(moved[:, 1]).max() > 5 * np.abs(moved[:, 0]).max()


@pytest.mark.slow
def test_a_heavier_simulated_robot_loads_the_contacts_with_its_own_weight(wall_top_problem):
    """Welded, standing: the contacts carry the simulated weight (1.05 ×), while the controller
    plans with the nominal one (its commanded wrench is the nominal weight)."""
    problem, _ = wall_top_problem
    log = _hold(problem, 0.1, Disturbances(model=ModelError(mass_scale=1.05)))
    weight = problem.robot.weight
    _, _, forces = log.frames[-1]
    total = sum(f for _, f in forces.values())
    assert total[2] == pytest.approx(1.05 * weight, rel=0.01)


@pytest.mark.slow
def test_noise_reaches_the_controller_and_not_the_log(wall_top_problem):
    problem, _ = wall_top_problem
    calm = _hold(problem, 0.05, None)
    noisy = _hold(problem, 0.05, Disturbances(sensing=Sensing(sigma_q=1e-3, sigma_v=1e-2)))
    assert np.array_equal(calm.q[0], noisy.q[0])  # the same true start
    assert not np.allclose(calm.qdd[0], noisy.qdd[0])  # the controller saw something else
    import pinocchio as pin

    robot = problem.robot
    true_com = np.array(pin.centerOfMass(robot.model, robot.model.createData(), noisy.q[-1]))
    assert_close(noisy.com[-1], true_com, atol=1e-12, what="the logged CoM is the true one")
