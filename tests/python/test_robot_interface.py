"""One robot interface: every kind of robot answers the same questions, and callers never ask for its type.

The oracles: an orthonormal basis's own algebra, the base frame's definition
(the base body sits at the identity of its own frame), the planar swimmer
integrated on SE(2) against the same swimmer built as a 3D tree and
integrated on SE(3), and the package's source for the type checks left.
"""

import ast
import pathlib

import numpy as np
import pytest

import zpm
from zpm.spatial.robots import example_robot_urdf, rod_chain, viscous_rod_chain
from zpm.execution.timing import time_parametrize

PACKAGE = pathlib.Path(__file__).resolve().parents[2] / "python" / "zpm"


def _custom_map(theta: np.ndarray) -> np.ndarray:
    return np.vstack([np.cos(theta), np.sin(theta), 1.0 + 0.1 * theta])


ROBOTS = {
    "viscous chain": (lambda: zpm.ViscousChain(7), zpm.Connection.VISCOUS),
    "free-floating chain": (lambda: zpm.FreeFloatingChain(5, base_mass=4.0), zpm.Connection.ZERO_MOMENTUM),
    "custom chain": (lambda: zpm.CustomChain(5, _custom_map), zpm.Connection.CUSTOM),
    "rod chain": (lambda: rod_chain(8, link_length=0.3), zpm.Connection.ZERO_MOMENTUM),
    "3D swimmer": (lambda: viscous_rod_chain(8, link_length=0.2), zpm.Connection.VISCOUS),
    "Panda": (lambda: zpm.FreeFloatingRobot.from_urdf(example_robot_urdf("panda_description/urdf/panda.urdf"),
                                                      collision=False), zpm.Connection.ZERO_MOMENTUM),
}


@pytest.mark.parametrize("name", ROBOTS)
def test_every_robot_answers_the_same_questions(name):
    build, connection = ROBOTS[name]
    robot = build()
    assert isinstance(robot, zpm.Robot)
    assert robot.connection is connection
    n = robot.n_joints
    assert len(robot.joint_names) == n and len(set(robot.joint_names)) == n
    assert len(robot.base_components) == (6 if robot.spatial else 3)
    assert set(robot.components) <= set(robot.base_components)
    assert robot.length_scale > 0.0
    rng = np.random.default_rng(4)
    shapes = rng.uniform(-1.0, 1.0, (3, n))

    batch = robot.perturbation_map(shapes)
    for q, p in zip(shapes, batch):
        np.testing.assert_array_equal(robot.perturbation_map(q), p)
        held = p[robot.held_rows]
        assert [robot.base_components[i] for i in robot.held_rows] == list(robot.components)
        basis = robot.zpm_basis(q)
        np.testing.assert_allclose(basis.T @ basis, np.eye(basis.shape[1]), atol=1e-12)
        np.testing.assert_allclose(held @ basis, 0.0, atol=1e-10 * np.abs(held).max())
        delta = rng.normal(size=n)
        np.testing.assert_allclose(robot.project_onto_zpm(q, delta), basis @ (basis.T @ delta), atol=1e-10)
        assert not robot.isolated_on_zpm(q)

        poses = robot.body_poses(q)
        assert poses.ndim == 3 and poses.shape[1:] == (4, 4)
        np.testing.assert_allclose(poses[robot.base_body], np.eye(4), atol=1e-12)  # the base frame's definition
        np.testing.assert_allclose(poses[:, :3, :3] @ poses[:, :3, :3].transpose(0, 2, 1), np.tile(np.eye(3), (len(poses), 1, 1)),
                                   atol=1e-12)

    base = robot.integrate_base(shapes)
    assert base.shape == ((3, 4, 4) if robot.spatial else (3, 3))
    assert robot.base_displacement(shapes).shape == (len(robot.base_components),)
    np.testing.assert_array_equal(zpm.integrate_base(robot, shapes), base)


def test_the_planar_swimmer_moves_as_its_twin_built_in_3d():
    # The planar chain's base frame is at its base link's centre, the 3D tree's at the base rod's near end:
    # g_centre(t) = g_end(t) T with T = (l/2, 0, 0), so the displacements in the start frames are conjugate by T.
    # SE(2) integration of the planar P against SE(3) integration of the tree's P: no code in common but the core's
    # Magnus step.
    n_links, length, ratio = 6, 0.25, 2.0
    planar = zpm.ViscousChain(n_links, base_link=0, link_length=length, drag_ratio=ratio)
    spatial = viscous_rod_chain(n_links - 1, link_length=length, drag_ratio=ratio, planar=True)
    assert planar.connection is spatial.connection is zpm.Connection.VISCOUS
    rng = np.random.default_rng(11)
    path = np.cumsum(rng.normal(scale=0.15, size=(40, n_links - 1)), axis=0)
    offset = np.eye(4)
    offset[0, 3] = 0.5 * length
    end = np.linalg.inv(offset) @ spatial.integrate_base(path, max_step=1e-3)[-1] @ offset
    moved = planar.base_displacement(path)
    np.testing.assert_allclose(moved[:2] * planar.length_scale, end[:2, 3], atol=1e-11)
    assert moved[2] == pytest.approx(np.arctan2(end[1, 0], end[0, 0]), abs=1e-11)
    np.testing.assert_allclose(end[2, :3], [0.0, 0.0, 1.0], atol=1e-12)  # it stayed in its plane
    assert np.abs(moved).max() > 1e-2  # the path moves the base: the comparison is not of zeros


def test_a_3d_swimmer_is_refused_by_the_simulation_never_run_without_its_drag():
    scene = zpm.scenarios.swimmer_3d(8)
    path = np.vstack([scene.starts[0], scene.goal])
    trajectory = time_parametrize(path, 1.0, 2.0, rate=200.0)
    with pytest.raises(ValueError, match="scene_or_robot: a 3D swimmer"):
        zpm.simulate(scene, trajectory, zpm.PDServo(feedforward=True))
    with pytest.raises(ValueError, match="scene_or_robot: a 3D swimmer"):
        zpm.simulate(scene.model, trajectory)
    with pytest.raises(ValueError, match="robot: a 3D swimmer"):
        zpm.mujoco_model(scene.model)
    with pytest.raises(ValueError, match="scene_or_robot must be"):
        zpm.simulate(zpm.CustomChain(4, _custom_map), time_parametrize(np.zeros((2, 3)) + [[0.0], [0.1]], 1.0, 2.0))
    with pytest.raises(ValueError, match="with_base_body: the robot is a swimmer"):
        scene.model.with_base_body(1.0, np.zeros(3), np.eye(3))


ROBOT_TYPES = {"ChainModel", "ViscousChain", "FreeFloatingChain", "CustomChain", "FreeFloatingRobot", "Robot"}


def test_callers_use_the_interface_not_the_robots_types():
    # At most three checks of a robot's type are left, in the constructors' dispatch: a planar world takes a
    # chain, a spatial world a tree, and as_robot tells a robot from anything else.
    checks = []
    for source in PACKAGE.rglob("*.py"):
        for node in ast.walk(ast.parse(source.read_text())):
            if isinstance(node, ast.Call) and getattr(node.func, "id", None) == "isinstance" and len(node.args) == 2:
                names = {n.id for n in ast.walk(node.args[1]) if isinstance(n, ast.Name)}
                if names & ROBOT_TYPES:
                    checks.append(f"{source.relative_to(PACKAGE)}:{node.lineno}")
    assert len(checks) <= 3, checks


def test_every_rank_tolerance_takes_the_cores_one_range():
    low, high = zpm._core.RANK_TOLERANCE_RANGE
    assert zpm._core.ConnectorSettings.RANGES["rank_tolerance"] == (low, high)
    assert zpm._core.SteeringSettings.RANGES["rank_tolerance"] == (low, high)
    for robot in (zpm.ViscousChain(5), zpm.scenarios.free_floating_arm(4).model):
        theta = np.full(robot.n_joints, 0.3)
        robot.zpm_basis(theta, rank_tolerance=high)
        for bad in (0.7, 0.0, low / 10):
            with pytest.raises(ValueError, match="rank_tolerance"):
                robot.zpm_basis(theta, rank_tolerance=bad)
            with pytest.raises(ValueError, match="rank_tolerance"):
                robot.project_onto_zpm(theta, np.ones(robot.n_joints), rank_tolerance=bad)


def test_the_planners_connector_profile_is_named_in_the_core():
    joins, defaults = zpm._core.ConnectorSettings.planner_joins(), zpm._core.ConnectorSettings()
    assert (joins.guesses, joins.steps, joins.check_iteration, joins.bracket_guess) == (1, 16, 4, False)
    assert (joins.modes, joins.tolerance, joins.max_arc) == (defaults.modes, defaults.tolerance, defaults.max_arc)
    joins.check()
