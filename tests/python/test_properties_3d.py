"""Property-based tests (hypothesis) over the exact connector, 3D maps and 3D collision worlds.

Random rod trees (branching, random axes, placements, masses and inertias) against Pinocchio's centroidal
map and its derivatives; the connector on random planar and 3D models, whose curves must join their ends and leave the base
still; random spatial collision scenes, whose motion certificates must hold at dense samples. The default
profile keeps CI short; ``--hypothesis-profile=long`` runs thousands (docs/reliability.md).
"""

import tempfile
from pathlib import Path

import numpy as np
from hypothesis import assume, event, given
from hypothesis import strategies as st

import zpm
from zpm.spatial import shapes
from zpm.spatial.robots import FreeFloatingRobot, rod_chain

from pinocchio_oracle import CentroidalMap

unit = st.floats(-1.0, 1.0)


@st.composite
def rod_trees(draw, max_joints: int = 8):
    n = draw(st.integers(1, max_joints))
    parents = [draw(st.integers(0, j)) for j in range(n)]  # body j + 1 hangs from an earlier body
    placements = np.tile(np.eye(4), (n, 1, 1))
    axes = np.zeros((n, 3))
    for j in range(n):
        placements[j, :3, 3] = [draw(st.floats(-0.5, 0.5)) for _ in range(3)]
        angle, axis = draw(st.floats(-np.pi, np.pi)), np.array([draw(unit) for _ in range(3)])
        assume(np.linalg.norm(axis) > 0.1)
        axis /= np.linalg.norm(axis)
        k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
        placements[j, :3, :3] = np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * k @ k
        joint_axis = np.array([draw(unit) for _ in range(3)])
        assume(np.linalg.norm(joint_axis) > 0.1)
        axes[j] = joint_axis / np.linalg.norm(joint_axis)
    masses = np.array([draw(st.floats(0.1, 10.0)) for _ in range(n + 1)])
    coms = np.array([[draw(st.floats(-0.3, 0.3)) for _ in range(3)] for _ in range(n + 1)])
    inertias = np.array([np.diag([draw(st.floats(1e-3, 1.0)) for _ in range(3)]) for _ in range(n + 1)])
    return FreeFloatingRobot(np.array(parents), placements, axes, masses, coms, inertias)


@given(rod_trees(), st.data())
def test_spatial_maps_agree_with_pinocchios_centroidal_map(robot, data):
    q = np.array(data.draw(st.lists(st.floats(-np.pi, np.pi), min_size=robot.n_joints, max_size=robot.n_joints)))
    ours, theirs = robot.perturbation_map(q), CentroidalMap(robot)(q)
    assert np.all(np.isfinite(ours))
    np.testing.assert_allclose(ours, theirs, rtol=0, atol=1e-9 * max(1.0, np.abs(theirs).max()))


@given(rod_trees(max_joints=6), st.data())
def test_spatial_map_derivatives_agree_with_pinocchios_centroidal_derivatives(robot, data):
    q = np.array(data.draw(st.lists(st.floats(-np.pi, np.pi), min_size=robot.n_joints, max_size=robot.n_joints)))
    ours, theirs = robot.perturbation_map_derivative(q), CentroidalMap(robot).derivative(q)
    assert ours.shape == (robot.n_joints, 6, robot.n_joints)
    np.testing.assert_allclose(ours, theirs, rtol=0, atol=1e-9 * max(1.0, np.abs(theirs).max()))


@st.composite
def connection_problems(draw):
    if draw(st.booleans()):
        n_links = draw(st.integers(5, 13))
        model = zpm.ViscousChain(n_links, drag_ratio=draw(st.floats(2.0, 20.0)))
    else:
        model = rod_chain(draw(st.integers(4, 9)), link_length=0.3, base_mass=draw(st.floats(1.0, 20.0)),
                          components=("wx", "wy", "wz"))
    n = model.n_joints
    a = np.array(draw(st.lists(st.floats(-1.2, 1.2), min_size=n, max_size=n)))
    direction = np.array(draw(st.lists(unit, min_size=n, max_size=n)))
    assume(np.linalg.norm(direction) > 0.1)
    b = a + draw(st.floats(0.02, 0.4)) * direction / np.linalg.norm(direction)
    return model, a, b


def _drift(model, path) -> float:
    if isinstance(model, FreeFloatingRobot):
        poses = zpm.integrate_base(model, path, max_step=1e-3)
        return max(np.linalg.norm(zpm.poses.rotation_vector(g[:3, :3])) for g in poses)
    poses = zpm.integrate_base(model, path, max_step=1e-3)
    return float(np.abs(poses).max())


@given(connection_problems())
def test_connector_curves_join_their_ends_and_leave_the_base_still(problem):
    model, a, b = problem
    result = zpm.connect_on_zpm(model, a, b)
    assert result.status in ("connected", "invalid", "too long", "not converged", "step failed")
    event(result.status)
    if result.connected:
        np.testing.assert_array_equal(result.path[0], a)
        assert np.linalg.norm(result.path[-1] - b) <= 1e-10
        assert result.arc_length >= np.linalg.norm(b - a) - 1e-12
        assert _drift(model, result.path) < 1e-8 * max(1.0, result.arc_length)


ROD_URDFS = {}


def rod_urdf(n: int) -> str:
    """A URDF of n + 1 rods of 0.3 m with cylinder collision geometry, joints alternating about z and y."""
    if n not in ROD_URDFS:
        links = "".join(
            f'<link name="rod{i}"><inertial><origin xyz="0.15 0 0"/><mass value="1"/>'
            f'<inertia ixx="1e-4" iyy="0.008" izz="0.008" ixy="0" ixz="0" iyz="0"/></inertial>'
            f'<collision><origin xyz="0.15 0 0" rpy="0 1.5707963267948966 0"/>'
            f'<geometry><cylinder radius="0.02" length="0.24"/></geometry></collision></link>' for i in range(n + 1))
        joints = "".join(
            f'<joint name="j{j}" type="revolute"><parent link="rod{j}"/><child link="rod{j + 1}"/>'
            f'<origin xyz="0.3 0 0"/><axis xyz="{"0 0 1" if j % 2 == 0 else "0 1 0"}"/>'
            f'<limit lower="-2.5" upper="2.5" effort="1" velocity="1"/></joint>' for j in range(n))
        path = Path(tempfile.mkdtemp(prefix="zpm-rods-")) / f"rods{n}.urdf"
        path.write_text(f'<robot name="rods">{links}{joints}</robot>')
        ROD_URDFS[n] = str(path)
    return ROD_URDFS[n]


@st.composite
def spatial_scenes(draw):
    robot = FreeFloatingRobot.from_urdf(rod_urdf(draw(st.integers(2, 5))))
    obstacles = []
    for _ in range(draw(st.integers(1, 3))):
        where = [draw(st.floats(-0.8, 0.8)) for _ in range(3)]
        if draw(st.booleans()):
            obstacles.append(shapes.sphere(draw(st.floats(0.02, 0.2)), where))
        else:
            obstacles.append(shapes.box([draw(st.floats(0.02, 0.3)) for _ in range(3)], where))
    return zpm.SpatialCollisionWorld(robot, obstacles)


@given(spatial_scenes(), st.data())
def test_spatial_motion_certificates_hold_at_dense_samples(world, data):
    n = world.n_joints
    a = np.array(data.draw(st.lists(st.floats(-2.0, 2.0), min_size=n, max_size=n)))
    b = a + np.array(data.draw(st.lists(st.floats(-0.6, 0.6), min_size=n, max_size=n)))
    assert world.is_valid(a) == (world.clearance(a) > 0.0) or abs(world.clearance(a)) < 1e-9
    certified = world.is_motion_valid(a, b)
    event(f"motion certified: {certified}")
    if certified:
        assert all(world.is_valid(a + f * (b - a)) for f in np.linspace(0.0, 1.0, 65))
