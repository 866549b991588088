"""Goals in the workspace: hands at world positions and poses, reached on the ZPM.

The oracles: the planar chain's kinematics by cumulative angle sums and its
base by DOP853 on the quadrature P (oracle.py); Pinocchio's frame
placements, centre of mass and centroidal map for 3D robots, with the base
by DOP853 on SE(3) (pinocchio_oracle.py).
"""

import dataclasses

import numpy as np
import pinocchio as pin
import pytest

import zpm
from zpm import _core, scenarios

from oracle import joint_points, path_collision_free, viscous_p, world_frame_poses
from pinocchio_oracle import CentroidalMap, attitude_change, world_poses


def planar_hands_in_world(scene, path):
    """Both hands at the path's end, the base integrated by the oracle along the whole path."""
    model = scene.model
    base = world_frame_poses(lambda q: viscous_p(q, model.base_link, model.link_length, model.drag_ratio), path,
                             start=scene.base_pose, rtol=1e-12)[-1]
    _, ends, _ = joint_points(path[-1], model.base_link, model.link_length)
    c, s = np.cos(base[2]), np.sin(base[2])
    turn = np.array([[c, -s], [s, c]])
    return np.array([base[:2] + turn @ ends[0], base[:2] + turn @ ends[-1]]), base


@pytest.mark.parametrize("n_obstacles", [1, 3])
def test_exact_plans_to_the_papers_hand_goals_end_on_the_targets(n_obstacles):
    scene = scenarios.emplacement(n_obstacles)
    for seed in range(2):
        result = zpm.plan(scene, goal=scene.hand_goal, seed=seed, attempts=1)
        assert result.solved and result.exact, result.message
        hands, base = planar_hands_in_world(scene, result.path)
        error = np.linalg.norm(hands - scene.targets, axis=1) / scene.model.length_scale
        assert error.max() < 1e-9, error  # the final landing in the frame the base reached
        assert np.abs(base - scene.base_pose).max() < 1e-7
        np.testing.assert_allclose(result.goal_error.position, np.linalg.norm(hands - scene.targets, axis=1),
                                   atol=1e-10)
        assert path_collision_free(scene.model, scene.obstacles, scene.link_radius, scene.joint_limits, result.path)
        # The plan ends where it landed on the region, not on the scene's stipulated goal shape.
        assert np.abs(result.path[-1] - scene.goal).max() > 1e-3


def test_goal_shapes_satisfy_the_task_by_the_chains_own_kinematics():
    scene = scenarios.random_scene(9, 4, 2)
    task = zpm.planning.goals.task_core(scene.model, scene.hand_goal, scene.world)
    rng = np.random.default_rng(1)
    found = 0
    for _ in range(40):
        shape = _core.solve_task(task, scene.world._core, rng.uniform(-2.0, 2.0, scene.model.n_joints))
        if shape is None:
            continue
        found += 1
        _, ends, _ = joint_points(shape, scene.model.base_link, scene.model.link_length)
        np.testing.assert_allclose([ends[0], ends[-1]], scene.targets, atol=1e-9)
        assert scene.world.is_valid(shape)
    assert found >= 3


def pinocchio_frame(robot, q, body):
    """World position of ``body``'s frame by Pinocchio, the base where zero momentum puts it when only the
    attitude is held, for a start at the identity."""
    oracle = CentroidalMap(robot)
    configuration = np.concatenate([[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0], q])
    pin.forwardKinematics(oracle.model, oracle.data, configuration)
    return oracle.data.oMi[body + 1].translation.copy(), pin.centerOfMass(oracle.model, oracle.data, configuration)


def one_start(scene):
    """The scene from its first start alone: a base that translates takes the goal's world frame from the start's
    centre of mass, which the arm's random starts do not share."""
    return dataclasses.replace(scene, starts=scene.starts[:1])


def test_a_free_floating_arm_puts_its_hand_on_points_with_its_attitude_kept():
    scene = one_start(scenarios.free_floating_arm(7))
    robot = scene.model
    assert set(robot.components) == {"wx", "wy", "wz"}  # the virtual manipulator's case
    rng = np.random.default_rng(5)
    body = robot.n_bodies - 1
    solved = 0
    for _ in range(3):
        shape = np.clip(scene.goal + rng.uniform(-0.5, 0.5, robot.n_joints), -2.0, 2.0)
        hand, com = pinocchio_frame(robot, shape, body)
        _, start_com = pinocchio_frame(robot, scene.starts[0], body)
        target = hand - com + start_com
        result = zpm.plan(scene, goal=zpm.HandGoal(target), seed=solved, attempts=1, time_limit=10.0)
        assert result.solved and result.exact, result.message
        solved += 1
        oracle = CentroidalMap(robot)
        poses = world_poses(oracle, result.path)
        assert attitude_change(poses).max() < 1e-7  # the protocol's bound on exact plans
        end_hand, _ = pinocchio_frame(robot, result.path[-1], body)
        reached = poses[-1][:3, :3] @ end_hand + poses[-1][:3, 3]
        assert np.linalg.norm(reached - target) < 1e-8
        assert result.goal_error.position[0] == pytest.approx(np.linalg.norm(reached - target), abs=1e-9)


def test_a_pose_the_zpm_cannot_reach_locally_is_reached_through_a_connection():
    # A 7-joint arm holding its attitude has a 4-D ZPM: a pose's six rows are beyond J N's rank, so landing
    # stalls and the plan joins the sampled goal shape by an exact connection.
    scene = one_start(scenarios.free_floating_arm(7))
    robot = scene.model
    poses = robot.body_poses(scene.goal)
    shift = robot.centre_of_mass(scene.starts[0]) - robot.centre_of_mass(scene.goal)
    goal = zpm.HandGoal(poses[-1][:3, 3] + shift, poses[-1][:3, :3], tolerance=1e-8, orientation_tolerance=1e-8)
    rank = zpm.task_rank(robot, scene.goal, goal, starts=scene.starts)
    assert rank.rows == 6 and rank.rank <= 4 and not rank.reached_locally
    result = zpm.plan(scene, goal=goal, seed=0, attempts=1, time_limit=20.0)
    assert result.solved and result.exact, result.message
    assert result.goal_error.reached, result.goal_error
    oracle = CentroidalMap(robot)
    assert attitude_change(world_poses(oracle, result.path)).max() < 1e-7  # the protocol's bound on exact plans


def test_task_rank_tells_where_the_region_is_reached_without_loops():
    thirteen = scenarios.emplacement(1)
    here = zpm.task_rank(thirteen.model, thirteen.goal, thirteen.hand_goal, world=thirteen.world)
    assert here.rows == 4 and here.reached_locally and here.conditioning > 0.0
    # Seven links: a 3-D ZPM against four hand rows.
    seven = scenarios.random_scene(7, 4, 0)
    there = zpm.task_rank(seven.model, seven.goal, seven.hand_goal, world=seven.world)
    assert there.rows == 4 and there.rank == 3 and not there.reached_locally and there.conditioning == 0.0
    # The singular values are those of J N, checked against the task's Jacobian and the ZPM basis.
    task = zpm.planning.goals.task_core(thirteen.model, thirteen.hand_goal, thirteen.world)
    _, jacobian = task.evaluate(thirteen.goal)
    basis = thirteen.model.zpm_basis(thirteen.goal)
    np.testing.assert_allclose(here.singular_values, np.linalg.svd(jacobian @ basis, compute_uv=False), rtol=1e-10)


@pytest.mark.parametrize("planner, params", [("zpm-rrt", {"connection": "hop"}), ("rrt", {}), ("zpm-rrt*", {})])
def test_every_planner_takes_hand_goals(planner, params):
    scene = scenarios.emplacement(1)
    result = zpm.plan(scene, goal=scene.hand_goal, planner=planner, seed=0, attempts=1, time_limit=2.0, **params)
    assert result.solved, result.message
    # The path ends on a shape whose hands are on the targets with the base still (the region's root) ...
    _, ends, _ = joint_points(result.path[-1], scene.model.base_link, scene.model.link_length)
    np.testing.assert_allclose([ends[0], ends[-1]], scene.targets, atol=1e-8)
    # ... and goal_error is measured with the base where the path took it, by the same protocol for all.
    hands, _ = planar_hands_in_world(scene, result.path)
    np.testing.assert_allclose(result.goal_error.position, np.linalg.norm(hands - scene.targets, axis=1), atol=1e-9)


@pytest.mark.parametrize("make, match", [
    (lambda: zpm.HandGoal([np.nan, 0.0]), "position must be finite"),
    (lambda: zpm.HandGoal([0.0, 0.0, 0.0, 0.0]), "position must have 2"),
    (lambda: zpm.HandGoal([0.1, 0.0, 0.0], np.diag([1.0, 1.0, 2.0])), "orientation must be a rotation"),
    (lambda: zpm.HandGoal([0.1, 0.0, 0.0], np.eye(2)), "orientation must have shape"),
    (lambda: zpm.HandGoal([0.1, 0.0], tolerance=0.0), "tolerance must be positive"),
    (lambda: zpm.HandGoal([0.1, 0.0], orientation_tolerance=2.0), "orientation_tolerance must be below 1"),
    (lambda: zpm.HandGoal([0.1, 0.0], body=3), "body must be a body name"),
])
def test_bad_hand_goals_raise_naming_the_argument(make, match):
    with pytest.raises(ValueError, match=match):
        make()


@pytest.mark.parametrize("goal, match", [
    (zpm.HandGoal([0.1, 0.0], body="middle"), r"goal\[0\].body must be one of"),
    (zpm.HandGoal([0.1, 0.0, 0.0]), r"goal\[0\].position must have 2 entries"),
    (zpm.HandGoal([5.0, 0.0]), "beyond what the right hand can stretch to"),
    ("left", "goal must be a zpm.HandGoal"),
    ([], "goal must be a zpm.HandGoal"),
])
def test_goals_a_planar_chain_cannot_have_are_refused(goal, match):
    with pytest.raises(ValueError, match=match):
        zpm.plan(scenarios.emplacement(1), goal=goal)


def test_goals_a_3d_robot_cannot_have_are_refused():
    scene = scenarios.free_floating_arm(7)
    with pytest.raises(ValueError, match="scenario.starts: their centres of mass differ"):
        zpm.plan(scene, goal=zpm.HandGoal([0.1, 0.0, 0.0]))
    scene = one_start(scene)
    with pytest.raises(ValueError, match=r"goal\[0\].body must be one of the robot's bodies or frames"):
        zpm.plan(scene, goal=zpm.HandGoal([0.1, 0.0, 0.0], body="gripper"))
    with pytest.raises(ValueError, match="beyond what the robot can stretch to"):
        zpm.plan(scene, goal=zpm.HandGoal([100.0, 0.0, 0.0]))
    # A swimmer holding only its attitude moves its base by drag: no world frame to state a goal in.
    swimmer = zpm.scenarios.swimmer_3d(8)
    with pytest.raises(ValueError, match="goal: a hand goal needs the base held in place"):
        zpm.plan(zpm.spatial.scenarios.SpatialScenario("s", zpm.spatial.robots.viscous_rod_chain(7, 0.125,
                 components=["wx", "wy", "wz"]), swimmer.world, swimmer.goal, swimmer.starts),
                 goal=zpm.HandGoal([0.5, 0.0, 0.0]))


def test_a_goal_on_an_obstacle_ends_unsolved_at_once():
    scene = scenarios.emplacement(1)
    x, y, _ = scene.obstacles[0]
    begin_goal = zpm.HandGoal([x, y], body="right")
    result = zpm.plan(scene, goal=(scene.hand_goal[0], begin_goal), seed=0, attempts=1, time_limit=1.0)
    assert not result.solved and "No valid shape" in result.message, result.message


def test_reaction_null_space_steering_lands_in_free_space_and_says_why_it_fails_among_obstacles():
    free = scenarios.obstacle_free()
    landed = zpm.plan(free, goal=free.hand_goal, planner="rns")
    assert landed.solved and landed.exact and landed.planner == "rns", landed.message
    hands, base = planar_hands_in_world(free, landed.path)
    assert np.linalg.norm(hands - free.targets, axis=1).max() < 1e-8
    assert np.abs(base - free.base_pose).max() < 1e-7
    # Among three obstacles every start's steering runs into one, or stalls: the message counts how.
    cluttered = scenarios.emplacement(3)
    failed = zpm.plan(cluttered, goal=cluttered.hand_goal, planner="rns")
    assert not failed.solved and "collision" in failed.message, failed.message
    with pytest.raises(ValueError, match="goal: planner 'rns' steers onto hand goals"):
        zpm.plan(free, planner="rns")
    with pytest.raises(ValueError, match="goal_bias: planner 'rns' takes only dt and max_extension"):
        zpm.plan(free, goal=free.hand_goal, planner="rns", goal_bias=0.3)
    with pytest.raises(ValueError, match="dt"):
        zpm.plan(free, goal=free.hand_goal, planner="rns", dt=5.0)


def test_a_chain_in_joint_limits_alone_takes_hand_goals_with_its_base_at_the_origin():
    import types

    model = zpm.ViscousChain(9)
    world = zpm.JointLimits(np.tile([-2.0, 2.0], (8, 1)))
    start = np.full(8, 0.2)
    _, ends, _ = joint_points(np.full(8, 0.35), model.base_link, model.link_length)
    scene = types.SimpleNamespace(model=model, world=world, starts=start[None], goal=None)
    result = zpm.plan(scene, goal=zpm.HandGoal(ends[-1], body="right"), seed=0, attempts=1)
    assert result.solved and result.exact, result.message
    base = world_frame_poses(lambda q: viscous_p(q, model.base_link, model.link_length, model.drag_ratio),
                             result.path)[-1]
    _, reached, _ = joint_points(result.path[-1], model.base_link, model.link_length)
    c, s = np.cos(base[2]), np.sin(base[2])
    assert np.linalg.norm(base[:2] + np.array([[c, -s], [s, c]]) @ reached[-1] - ends[-1]) < 1e-8


def test_an_executed_hand_goal_plan_reports_where_the_hand_ended():
    # Timed by TOPP-RA and executed by computed-torque servos in MuJoCo: the hand where MuJoCo left the joints
    # and the base, measured by goal_error with the execution's base motion instead of an integration.
    scene = one_start(scenarios.free_floating_arm(7))
    robot, start = scene.model, scene.starts[0]
    # A goal reachable on the ZPM by construction: where a short horizontal walk from the start takes the hand.
    walk, _ = zpm.steer_along_zpm(robot, start, start + np.random.default_rng(3).uniform(-0.5, 0.5, 7), max_arc=1.0)
    end = walk[-1]
    goal = zpm.HandGoal(robot.body_poses(end)[-1][:3, 3] - robot.centre_of_mass(end) + robot.centre_of_mass(start))
    result = zpm.plan(scene, goal=goal, seed=0, attempts=1, time_limit=20.0)
    assert result.solved and result.exact, result.message
    trajectory = zpm.time_parametrize(result, 1.0, 2.0, rate=1000.0)
    run = zpm.simulate(scene, trajectory, zpm.PDServo(bandwidth=20.0, feedforward=True), settle=0.5)
    executed = zpm.goal_error(robot, goal, run.q, scene.world, base_motion=run.base_pose[-1])
    assert executed.position[0] < 1e-4, executed
    # The execution's base is MuJoCo's: its motion is not the integration's, which would put the hand elsewhere
    # if the executed joints had strayed from the path.
    planned = zpm.goal_error(robot, goal, result.path, scene.world)
    assert planned.position[0] < 1e-7 and executed.position[0] > planned.position[0]
    with pytest.raises(ValueError, match="base_motion must have shape"):
        zpm.goal_error(robot, goal, run.q, scene.world, base_motion=np.eye(3))


def test_hand_goal_at_puts_the_planar_hands_where_the_chains_own_kinematics_does():
    scene = scenarios.emplacement(2)
    rng = np.random.default_rng(4)
    for _ in range(3):
        theta = rng.uniform(-1.0, 1.0, scene.model.n_joints)
        _, ends, _ = joint_points(theta, scene.model.base_link, scene.model.link_length)
        c, s = np.cos(scene.base_pose[2]), np.sin(scene.base_pose[2])
        for body, end in (("left", ends[0]), ("right", ends[-1])):
            goal = zpm.hand_goal_at(scene.model, theta, body, world=scene.world, with_orientation=True)
            np.testing.assert_allclose(goal.position, scene.base_pose[:2] + np.array([[c, -s], [s, c]]) @ end,
                                       atol=1e-12)
            assert goal.body == body and goal.orientation.shape == (3, 3)
    # The paper's stipulated shape puts the hands on its targets.
    hands = [zpm.hand_goal_at(scene.model, scene.goal, body, world=scene.world).position for body in ("left", "right")]
    np.testing.assert_allclose(hands, scene.targets, atol=1e-6)


def test_hand_goal_at_a_zero_momentum_arm_is_the_virtual_manipulators_by_pinocchio():
    scene = scenarios.free_floating_arm(7, n_starts=1)
    robot, start = scene.model, scene.starts[0]
    oracle = CentroidalMap(robot)
    q = scene.goal + 0.3
    goal = zpm.hand_goal_at(robot, q, with_orientation=True, world=scene.world, starts=scene.starts)

    def placement_and_centre(shape):
        configuration = np.concatenate([[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0], shape])
        pin.forwardKinematics(oracle.model, oracle.data, configuration)
        centre = pin.centerOfMass(oracle.model, oracle.data, configuration)
        return pin.SE3(oracle.data.oMi[robot.n_joints + 1]), np.array(centre)  # the last body, on the last joint

    hand, centre = placement_and_centre(q)
    _, start_centre = placement_and_centre(start)
    np.testing.assert_allclose(goal.position, hand.translation - centre + start_centre, atol=1e-12)
    np.testing.assert_allclose(goal.orientation, hand.rotation, atol=1e-12)
    with pytest.raises(ValueError, match="body"):
        zpm.hand_goal_at(robot, q, "no such body", starts=scene.starts)
    with pytest.raises(ValueError, match="theta"):
        zpm.hand_goal_at(robot, q[:-1], starts=scene.starts)
