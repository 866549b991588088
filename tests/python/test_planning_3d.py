"""Planning for 3D floating-base robots: the same planner on a 6-row perturbation map."""

from types import SimpleNamespace

import numpy as np
import pytest

import zpm
from zpm.spatial.robots import rod_chain

from pinocchio_oracle import CentroidalMap, attitude_change, world_poses

ATTITUDE = ("wx", "wy", "wz")


def base_frame_centre_of_mass(robot, q) -> np.ndarray:
    poses = robot.body_poses(q)
    points = np.einsum("kij,kj->ki", poses[:, :3, :3], robot.coms) + poses[:, :3, 3]
    return robot.masses @ points / robot.masses.sum()


def free_space_problem(robot, seed: int, spread: float = 0.6) -> SimpleNamespace:
    rng = np.random.default_rng(seed)
    goal = rng.uniform(-1.0, 1.0, robot.n_joints)
    return SimpleNamespace(model=robot, world=zpm.JointLimits(np.tile([-np.pi, np.pi], (robot.n_joints, 1))),
                           goal=goal, starts=goal + rng.uniform(-spread, spread, (5, robot.n_joints)))


@pytest.fixture(scope="module")
def attitude_robot():
    return rod_chain(10, link_length=0.3, base_mass=5.0, components=ATTITUDE)


@pytest.mark.parametrize("seed", [0, 1])
def test_exact_plans_keep_the_bases_attitude(attitude_robot, seed):
    problem = free_space_problem(attitude_robot, seed)
    result = zpm.plan(problem, seed=seed, time_limit=10.0, attempts=1, connection="exact")
    assert result.solved and result.exact and result.zpm_entry == 0
    np.testing.assert_allclose(result.path[0], problem.starts[result.start_index], atol=0)
    np.testing.assert_allclose(result.path[-1], problem.goal, atol=1e-12)
    # The whole path by an independent oracle: Pinocchio's centroidal map for P and DOP853 on the SE(3)
    # kinematics; the plans turn the base by about 1e-9 rad, the bound is 100 times that.
    turned = attitude_change(world_poses(CentroidalMap(attitude_robot), result.path))
    assert turned.max() < 1e-7, turned.max()
    # The base still moves: its position follows the centre of mass, which the arm shifts.
    assert result.base_displacement.shape == (6,)
    assert np.linalg.norm(result.base_displacement[:3]) > 1e-3


def test_hop_plans_turn_the_base(attitude_robot):
    problem = free_space_problem(attitude_robot, 0)
    result = zpm.plan(problem, seed=0, time_limit=10.0, attempts=1, connection="hop")
    assert result.solved and not result.exact and result.zpm_entry > 0
    assert np.linalg.norm(result.base_displacement[3:]) > 1e-3


def test_on_the_full_zpm_the_base_frame_centre_of_mass_stays_put():
    # Zero momentum fixes the world centre of mass; with the base's pose held
    # too, so is the centre of mass in the base frame: a holonomic constraint
    # that the six-row ZPM must keep, though nothing in the planner states it.
    robot = rod_chain(9, link_length=0.3, base_mass=5.0)
    rng = np.random.default_rng(5)
    start = rng.uniform(-1.0, 1.0, 9)
    states, _ = zpm.steer_along_zpm(robot, start, start + rng.uniform(-1.0, 1.0, 9), dt=0.02, max_arc=1.0)
    assert len(states) > 20
    centres = np.array([base_frame_centre_of_mass(robot, q) for q in states])
    assert np.linalg.norm(states[-1] - start) > 0.2
    np.testing.assert_allclose(centres, np.broadcast_to(centres[0], centres.shape), atol=1e-9)
    # Unconstrained motions of the same size move it by a lot more.
    assert np.linalg.norm(base_frame_centre_of_mass(robot, states[-1] + 0.1) - centres[0]) > 1e-3


def test_connections_on_a_3d_robot(attitude_robot):
    rng = np.random.default_rng(2)
    a = rng.uniform(-1.0, 1.0, attitude_robot.n_joints)
    b = a + 0.2 * rng.normal(size=attitude_robot.n_joints) / np.sqrt(attitude_robot.n_joints)
    connection = zpm.connect_on_zpm(attitude_robot, a, b, world=zpm.JointLimits(np.tile([-3.0, 3.0], (10, 1))))
    assert connection.connected, connection.status
    assert np.linalg.norm(connection.path[-1] - b) <= 1e-9
    assert np.linalg.norm(attitude_robot.base_displacement(connection.path, max_step=2e-4)[3:]) < 1e-8


def test_rotation_vector_at_every_angle():
    rng = np.random.default_rng(0)
    for angle in (0.0, 1e-9, 0.3, np.pi - 1e-6, np.pi):
        axis = rng.normal(size=3)
        axis /= np.linalg.norm(axis)
        k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
        rotation = np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * k @ k  # Rodrigues
        vector = zpm.poses.rotation_vector(rotation)
        assert abs(np.linalg.norm(vector) - angle) < 1e-9
        if angle > 0:
            assert abs(abs(vector @ axis) - angle) < 1e-9


@pytest.mark.parametrize("change, name", [
    (lambda p: SimpleNamespace(**{**vars(p), "world": zpm.JointLimits(np.tile([-1.0, 1.0], (3, 1)))}), "scenario.world"),
    (lambda p: SimpleNamespace(**{**vars(p), "model": "panda"}), "scenario.model"),
])
def test_mismatched_parts_are_refused(attitude_robot, change, name):
    with pytest.raises(TypeError, match=name):
        zpm.plan(change(free_space_problem(attitude_robot, 0)), time_limit=1.0)


def test_bad_robot_arguments_are_refused():
    with pytest.raises(ValueError, match="components"):
        rod_chain(4, components=("wx", "psi"))
    with pytest.raises(ValueError, match="n_joints"):
        rod_chain(0)
    with pytest.raises(ValueError, match="joint_limits"):
        zpm.JointLimits(np.array([[1.0, -1.0]]))


def bracket_rank(robot, q, h=1e-5) -> tuple[int, int]:
    """Ranks of the ZPM distribution at q and of it with its first Lie brackets, the fields being
    X_v(q) = Proj_ZPM(q) v for a basis v of the ZPM at q; brackets by central differences."""
    rows = [zpm.SPATIAL_COMPONENTS.index(c) for c in robot.components]
    n = robot.n_joints

    def field(at, v):
        s = robot.perturbation_map(at)[rows]
        return v - s.T @ np.linalg.solve(s @ s.T, s @ v)

    basis = np.linalg.svd(robot.perturbation_map(q)[rows])[2][len(rows):]
    jacobians = [np.column_stack([(field(q + h * e, v) - field(q - h * e, v)) / (2 * h) for e in np.eye(n)])
                 for v in basis]
    fields = [field(q, v) for v in basis]
    brackets = [jacobians[j] @ fields[i] - jacobians[i] @ fields[j]
                for i in range(len(basis)) for j in range(i + 1, len(basis))]
    return np.linalg.matrix_rank(np.column_stack(fields), 1e-8), np.linalg.matrix_rank(
        np.column_stack(fields + brackets), 1e-6)


def test_first_brackets_span_for_the_swimmer_but_not_past_the_centre_of_mass_for_the_free_floater():
    q = np.random.default_rng(0).uniform(-1.0, 1.0, 10)
    swimmer = zpm.spatial.robots.viscous_rod_chain(10, link_length=1 / 11)
    assert bracket_rank(swimmer, q) == (4, 10)
    floating = rod_chain(10, link_length=1 / 11)
    assert bracket_rank(floating, q) == (4, 7)  # three directions lost to the base-frame centre of mass
