"""3D floating-base robots: URDF input, and P(q) against Pinocchio and against the planar chain."""

import numpy as np
import pytest

import zpm
from zpm.spatial.robots import FreeFloatingRobot, example_robot_urdf

import pinocchio as pin  # an oracle: make test installs it, and a missing one fails the run


def robot_urdf(relative: str) -> str:
    return str(example_robot_urdf(relative))


PANDA = "panda_description/urdf/panda.urdf"


def pinocchio_map(urdf: str, joint_names, q) -> np.ndarray:
    """P from Pinocchio's centroidal momentum matrix: A_g v = 0 with v = (xi_b, q_dot), solved for xi_b."""
    model = pin.buildModelFromUrdf(urdf, pin.JointModelFreeFlyer())
    locked = [model.getJointId(name) for name in model.names[2:] if name not in joint_names]
    model = pin.buildReducedModel(model, locked, pin.neutral(model))
    data = model.createData()
    configuration = pin.neutral(model)
    for name, angle in zip(joint_names, q):
        joint = model.joints[model.getJointId(name)]
        if joint.nq == 2:  # continuous joints are (cos, sin) in Pinocchio
            configuration[joint.idx_q : joint.idx_q + 2] = np.cos(angle), np.sin(angle)
        else:
            configuration[joint.idx_q] = angle
    a_g = pin.computeCentroidalMap(model, data, configuration)
    columns = [model.joints[model.getJointId(name)].idx_v for name in joint_names]
    return -np.linalg.solve(a_g[:, :6], a_g[:, columns])


@pytest.mark.parametrize("robot, joints", [(PANDA, 7), ("ur_description/urdf/ur5_robot.urdf", 6)])
def test_perturbation_map_agrees_with_pinocchios_centroidal_map(robot, joints):
    urdf = robot_urdf(robot)
    ours = FreeFloatingRobot.from_urdf(urdf)
    assert ours.n_joints == joints
    rng = np.random.default_rng(3)
    for _ in range(10):
        q = rng.uniform(-2.0, 2.0, ours.n_joints)
        expected = pinocchio_map(urdf, ours.joint_names, q)
        got = ours.perturbation_map(q)
        assert got.shape == (6, ours.n_joints)
        np.testing.assert_allclose(got, expected, rtol=0, atol=1e-9 * max(1.0, np.abs(expected).max()))


def test_a_chain_in_a_plane_reproduces_the_planar_free_floating_map():
    planar = zpm.FreeFloatingChain(7, link_mass=0.7, base_mass=2.0, base_inertia=0.05)
    n, b, l = planar.n_joints, planar.base_link, planar.link_length
    m = planar.link_mass

    def rod(mass, izz, com):  # a thin rod along x
        return mass, com, np.diag([0.0, izz, izz])

    # Joints right of the base turn their distal side by +theta about z, those left of it by -theta;
    # the tree lists the right branch outwards, then the left one, and the columns are put back after.
    order = list(range(b, n)) + list(range(b - 1, -1, -1))
    parents, placements, axes = [], [], []
    masses, coms, inertias = [planar.base_mass], [np.zeros(3)], [np.diag([0.0, 0.0, planar.base_inertia])]
    for k, j in enumerate(order):
        right = j >= b
        first = j in (b, b - 1)
        parents.append(0 if first else k)  # body k + 1 carries joint order[k]; its outward neighbour comes next
        placement = np.eye(4)
        placement[0, 3] = (0.5 * l if first else l) * (1 if right else -1)
        placements.append(placement)
        axes.append([0.0, 0.0, 1.0 if right else -1.0])
        mass, com, inertia = rod(m, m * l**2 / 12, np.array([0.5 * l if right else -0.5 * l, 0.0, 0.0]))
        masses.append(mass)
        coms.append(com)
        inertias.append(inertia)
    robot = FreeFloatingRobot(np.array(parents), placements, axes, masses, coms, inertias)
    rng = np.random.default_rng(5)
    for _ in range(5):
        theta = rng.uniform(-1.5, 1.5, n)
        spatial = robot.perturbation_map(theta[order])
        back = np.empty_like(spatial)
        back[:, order] = spatial
        np.testing.assert_allclose(back[[0, 1, 5]], planar.perturbation_map(theta), atol=1e-12)
        np.testing.assert_allclose(back[[2, 3, 4]], 0.0, atol=1e-12)
    # Integrated along a path, the base moves as zpm's planar integrator says.
    path = np.cumsum(rng.uniform(-0.2, 0.2, (12, n)), axis=0)
    planar_poses = zpm.integrate_base(planar, path, max_step=1e-2)
    spatial_poses = zpm.integrate_base(robot, path[:, order], max_step=1e-2)
    np.testing.assert_allclose(spatial_poses[:, :2, 3], planar_poses[:, :2], atol=1e-12)
    np.testing.assert_allclose(np.arctan2(spatial_poses[:, 1, 0], spatial_poses[:, 0, 0]),
                               np.angle(np.exp(1j * planar_poses[:, 2])), atol=1e-12)
    np.testing.assert_allclose(spatial_poses[:, 2, 3], 0.0, atol=1e-15)


def world_centre_of_mass(robot, q, base_pose) -> np.ndarray:
    poses = base_pose @ robot.body_poses(q)
    points = np.einsum("kij,kj->ki", poses[:, :3, :3], robot.coms) + poses[:, :3, 3]
    return robot.masses @ points / robot.masses.sum()


def test_base_integration_keeps_the_centre_of_mass_still_and_converges_at_fourth_order():
    # Zero momentum means the centre of mass cannot move: an invariant the
    # integrator does not know of, checked at every row of a winding path.
    robot = FreeFloatingRobot.from_urdf(robot_urdf(PANDA))
    rng = np.random.default_rng(11)
    path = np.cumsum(rng.uniform(-0.15, 0.15, (25, robot.n_joints)), axis=0)
    start = np.eye(4)
    start[:3, 3] = [0.4, -0.2, 1.0]
    poses = zpm.integrate_base(robot, path, base_pose=start, max_step=1e-3)
    assert np.linalg.norm(poses[-1, :3, 3] - start[:3, 3]) > 1e-3  # the base does move
    origin = world_centre_of_mass(robot, path[0], start)
    for q, pose in zip(path, poses):
        np.testing.assert_allclose(world_centre_of_mass(robot, q, pose), origin, atol=1e-10)
    reference = poses[-1]
    errors = [np.abs(zpm.integrate_base(robot, path, start, max_step=h)[-1] - reference).max() for h in (0.08, 0.04, 0.02)]
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert np.all((orders > 3.5) & (orders < 4.6)), orders


def test_urdf_input_refuses_what_it_cannot_model(tmp_path):
    urdf = robot_urdf(PANDA)
    with pytest.raises(ValueError, match="path"):
        FreeFloatingRobot.from_urdf(tmp_path / "missing.urdf")
    with pytest.raises(ValueError, match="base_link: no link 'panda_link9'"):
        FreeFloatingRobot.from_urdf(urdf, base_link="panda_link9")
    with pytest.raises(ValueError, match="no joint 'elbow'"):
        FreeFloatingRobot.from_urdf(urdf, joints=["elbow"])
    with pytest.raises(ValueError, match="not a revolute"):
        FreeFloatingRobot.from_urdf(urdf, joints=["panda_finger_joint1"])
    some = FreeFloatingRobot.from_urdf(urdf, joints=["panda_joint2", "panda_joint4"])
    assert some.joint_names == ("panda_joint2", "panda_joint4")
    q = np.array([0.3, -1.2])
    np.testing.assert_allclose(some.perturbation_map(q), pinocchio_map(urdf, some.joint_names, q), atol=1e-9)
    with pytest.raises(ValueError, match=r"q must have shape \(2,\)"):
        some.perturbation_map(np.zeros(3))
    with pytest.raises(AttributeError):
        some.n_joints = 3


def test_a_viscous_rod_chain_in_a_plane_reproduces_the_planar_swimmer():
    # The planar swimmer's base frame sits at its base link's centre, the 3D
    # chain's at the base rod's end: the twists differ by that offset,
    # v_centre = v_end + omega x (l/2, 0, 0).
    n_links, length, ratio = 6, 0.25, 2.0
    planar = zpm.ViscousChain(n_links, base_link=0, link_length=length, drag_ratio=ratio)
    spatial = zpm.spatial.robots.viscous_rod_chain(n_links - 1, link_length=length, drag_ratio=ratio, planar=True)
    rng = np.random.default_rng(8)
    for _ in range(5):
        theta = rng.uniform(-1.5, 1.5, n_links - 1)
        p = spatial.perturbation_map(theta)
        at_centre = np.array([p[0], p[1] + 0.5 * length * p[5], p[5]])
        np.testing.assert_allclose(at_centre, planar.perturbation_map(theta), atol=1e-12)
        np.testing.assert_allclose(p[[2, 3, 4]], 0.0, atol=1e-12)


def _inverse_adjoint(g: np.ndarray) -> np.ndarray:
    """Ad of g^-1 for twists (v, omega): [[R^T, -R^T hat(p)], [0, R^T]]."""
    r, p = g[:3, :3], g[:3, 3]
    hat = np.array([[0, -p[2], p[1]], [p[2], 0, -p[0]], [-p[1], p[0], 0]])
    return np.block([[r.T, -r.T @ hat], [np.zeros((3, 3)), r.T]])


@pytest.mark.parametrize("base", ["panda_link3", "panda_link7"])
def test_a_robot_rooted_at_an_inner_link_moves_as_the_same_robot(base):
    # Re-rooted at link k, P gives link k's body twist; the root-based model
    # gives link 0's, from which link k's follows by the kinematics alone:
    # xi_k = Ad(g_0k^-1) xi_0 + (g_0k^-1 g_0k_dot), the pose by finite differences.
    urdf = robot_urdf(PANDA)
    rooted = FreeFloatingRobot.from_urdf(urdf, collision=False)
    inner = FreeFloatingRobot.from_urdf(urdf, base_link=base, collision=False)
    assert inner.body_names[0] == base and sorted(inner.joint_names) == sorted(rooted.joint_names)
    assert inner.masses.sum() == pytest.approx(rooted.masses.sum())
    order = [rooted.joint_names.index(name) for name in inner.joint_names]
    body = rooted.body_names.index(base)
    rng = np.random.default_rng(3)
    for _ in range(5):
        q, q_dot = rng.uniform(-1.0, 1.0, 7), rng.uniform(-1.0, 1.0, 7)
        h = 1e-6
        g = rooted.body_poses(q)[body]
        g_dot = (rooted.body_poses(q + h * q_dot)[body] - rooted.body_poses(q - h * q_dot)[body]) / (2 * h)
        relative = np.linalg.inv(g) @ g_dot
        own = np.concatenate([relative[:3, 3], [relative[2, 1], relative[0, 2], relative[1, 0]]])
        expected = _inverse_adjoint(g) @ (rooted.perturbation_map(q) @ q_dot) + own
        np.testing.assert_allclose(inner.perturbation_map(q[order]) @ q_dot[order], expected, atol=1e-8)


def test_collision_geometry_follows_the_rerooted_bodies():
    # Self-collision does not depend on which link floats: same verdicts and clearances.
    urdf = robot_urdf(PANDA)
    rooted, inner = FreeFloatingRobot.from_urdf(urdf), FreeFloatingRobot.from_urdf(urdf, base_link="panda_link4")
    order = [rooted.joint_names.index(name) for name in inner.joint_names]
    first, second = zpm.SpatialCollisionWorld(rooted), zpm.SpatialCollisionWorld(inner)
    limits = rooted.urdf_joint_limits
    np.testing.assert_array_equal(inner.urdf_joint_limits, limits[order])
    verdicts = []
    for q in np.random.default_rng(4).uniform(limits[:, 0], limits[:, 1], (100, 7)):
        verdicts.append(first.is_valid(q))
        assert second.is_valid(q[order]) == verdicts[-1]
        if verdicts[-1]:
            assert second.clearance(q[order]) == pytest.approx(first.clearance(q), abs=1e-9)
    assert 0 < sum(verdicts) < 100


@pytest.mark.parametrize("robot", [PANDA, "ur_description/urdf/ur5_robot.urdf"])
def test_body_frames_agree_with_pinocchios_frame_placements(robot):
    """Forward kinematics: each body's pose in the base frame is Pinocchio's placement of the link of that name."""
    urdf = robot_urdf(robot)
    ours = FreeFloatingRobot.from_urdf(urdf)
    model = pin.buildModelFromUrdf(urdf, pin.JointModelFreeFlyer())
    data = model.createData()
    rng = np.random.default_rng(11)
    for _ in range(10):
        q = rng.uniform(-2.5, 2.5, ours.n_joints)
        configuration = pin.neutral(model)
        for name, angle in zip(ours.joint_names, q):
            joint = model.joints[model.getJointId(name)]
            if joint.nq == 2:
                configuration[joint.idx_q : joint.idx_q + 2] = np.cos(angle), np.sin(angle)
            else:
                configuration[joint.idx_q] = angle
        pin.framesForwardKinematics(model, data, configuration)
        poses = ours.body_poses(q)
        for body, name in enumerate(ours.body_names):
            expected = data.oMf[model.getFrameId(name, pin.FrameType.BODY)].homogeneous
            np.testing.assert_allclose(poses[body], expected, rtol=0, atol=1e-12, err_msg=name)


def test_the_satellites_exact_plan_leaves_the_base_still_by_pinocchios_map():
    """The whole exact plan of the satellite arm (Panda and bus) by Pinocchio's centroidal map and DOP853: the
    plan turns the bus by about 5e-11 rad and moves it by about 6e-12 m; the bounds are 100 times those."""
    from pinocchio_oracle import CentroidalMap, attitude_change, world_poses

    scene = zpm.scenarios.satellite_arm()
    result = zpm.plan(scene, seed=0, time_limit=60.0, attempts=1)
    assert result.solved and result.exact
    poses = world_poses(CentroidalMap(scene.model), result.path)
    assert attitude_change(poses).max() < 5e-9
    assert np.abs(poses[-1][:3, 3]).max() < 1e-9
