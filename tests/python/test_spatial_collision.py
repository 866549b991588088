"""3D collision geometry from URDF against Pinocchio's own (its URDF parser, coal's qhull and GJK).

zpm reads the collision elements with urdfdom, the meshes with its own STL
reader, and checks them with FCL on their convex hulls; Pinocchio builds the
same robot's geometry independently. On the Panda the verdicts agree
everywhere, with hulls on both sides, and no contact Pinocchio finds on the
triangle meshes themselves escapes zpm (a hull holds its mesh).
"""

import xml.etree.ElementTree as ElementTree

import numpy as np
import pytest

import zpm
from zpm.spatial import shapes
from zpm.spatial.robots import FreeFloatingRobot, example_robot_urdf

import pinocchio as pin  # the oracle: make test installs it, and a missing one fails the run

PANDA = "panda_description/urdf/panda.urdf"


def panda_path():
    return example_robot_urdf(PANDA)


def pinocchio_geometry(path, hulls: bool):
    """Pinocchio's model and collision model of the URDF, fingers locked, with zpm's pair rule."""
    share = path.parents[4]  # .../share/example-robot-data/robots/<robot>/urdf/<file>: package:// resolves in share
    model, geometry, _ = pin.buildModelsFromUrdf(str(path), [str(share)], pin.JointModelFreeFlyer())
    locked = [model.getJointId(name) for name in model.names if "finger" in name]
    model, geometry = pin.buildReducedModel(model, geometry, locked, pin.neutral(model))
    if hulls:
        for item in geometry.geometryObjects:
            if "BVH" in type(item.geometry).__name__:
                item.geometry.buildConvexRepresentation(False)
                item.geometry = item.geometry.convex
    for a in range(geometry.ngeoms):
        for b in range(a + 1, geometry.ngeoms):
            ja, jb = geometry.geometryObjects[a].parentJoint, geometry.geometryObjects[b].parentJoint
            if ja != jb and model.parents[ja] != jb and model.parents[jb] != ja:
                geometry.addCollisionPair(pin.CollisionPair(a, b))
    return model, geometry


@pytest.fixture(scope="module")
def panda():
    path = panda_path()
    robot = FreeFloatingRobot.from_urdf(path)
    return path, robot, zpm.SpatialCollisionWorld(robot)


def random_shapes(robot, count, seed=0):
    limits = robot.urdf_joint_limits
    return np.random.default_rng(seed).uniform(limits[:, 0], limits[:, 1], (count, robot.n_joints))


def test_every_collision_element_of_the_urdf_is_read(panda):
    path, robot, world = panda
    elements = ElementTree.parse(path).getroot().findall("./link/collision/geometry/*")
    assert sorted(e.tag for e in elements) == sorted({"mesh": "mesh", "box": "box"}[s.kind] for s in robot.collision_shapes)
    assert len(world.self_pairs) > 0
    assert FreeFloatingRobot.from_urdf(path, collision=False).collision_shapes == ()


def test_self_collision_agrees_with_pinocchio_on_convex_hulls(panda):
    path, robot, world = panda
    model, geometry = pinocchio_geometry(path, hulls=True)
    assert len(geometry.collisionPairs) == len(world.self_pairs)
    data, geometry_data = model.createData(), pin.GeometryData(geometry)
    colliding = 0
    for q in random_shapes(robot, 300):
        full = np.concatenate([[0, 0, 0, 0, 0, 0, 1], q])
        theirs = pin.computeCollisions(model, data, geometry, geometry_data, full, False)
        assert world.is_valid(q) == (not theirs), q
        colliding += theirs
        if not theirs:
            pin.computeDistances(model, data, geometry, geometry_data, full)
            least = min(r.min_distance for r in geometry_data.distanceResults)
            assert world.clearance(q) == pytest.approx(least, abs=1e-6)
    assert 10 < colliding < 290  # both verdicts are exercised


def test_no_contact_on_the_meshes_escapes_the_hulls(panda):
    path, robot, world = panda
    model, geometry = pinocchio_geometry(path, hulls=False)
    data, geometry_data = model.createData(), pin.GeometryData(geometry)
    for q in random_shapes(robot, 200, seed=1):
        if pin.computeCollisions(model, data, geometry, geometry_data, np.concatenate([[0, 0, 0, 0, 0, 0, 1], q]), True):
            assert not world.is_valid(q), q


def test_obstacles_in_the_world_frame_and_a_moved_base(panda):
    path, robot, _ = panda
    q = np.zeros(7)
    q[3], q[5] = -1.5, 1.5
    hand = robot.body_poses(q)[7][:3, 3]
    assert zpm.SpatialCollisionWorld(robot, [shapes.sphere(0.05, hand)]).is_valid(q) is False
    # The same obstacle with the base moved 1 m along y is out of reach of link 7.
    moved = np.eye(4)
    moved[1, 3] = 1.0
    far = zpm.SpatialCollisionWorld(robot, [shapes.sphere(0.05, hand)], base_pose=moved)
    assert far.is_valid(q)
    assert far.clearance(q) == pytest.approx(zpm.SpatialCollisionWorld(robot, [shapes.sphere(0.05, hand + [0, -1, 0])]).clearance(q))


def test_a_stl_file_is_read_and_bad_shapes_are_named(tmp_path):
    stl = tmp_path / "cube.stl"
    corners = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], float)
    faces = [(0, 1, 3), (0, 3, 2), (4, 6, 7), (4, 7, 5), (0, 4, 5), (0, 5, 1), (2, 3, 7), (2, 7, 6), (0, 2, 6),
             (0, 6, 4), (1, 5, 7), (1, 7, 3)]
    stl.write_text("solid cube\n" + "".join("facet normal 0 0 0\nouter loop\n" + "".join(
        f"vertex {corners[k][0]} {corners[k][1]} {corners[k][2]}\n" for k in f) + "endloop\nendfacet\n" for f in faces)
        + "endsolid cube\n")
    cube = shapes.load_stl(stl, scale=2.0)
    assert cube.kind == "mesh" and len(cube.vertices) == 8 and len(cube.triangles) == 12
    assert np.abs(cube.vertices).max() == 2.0
    with pytest.raises(ValueError, match="path"):
        shapes.load_stl(tmp_path / "missing.stl")
    with pytest.raises(ValueError, match="radius"):
        shapes.sphere(-1.0)
    with pytest.raises(ValueError, match="pose"):
        shapes.box([1, 1, 1], np.ones((3, 3)))
    with pytest.raises(TypeError, match="triangles"):
        shapes.mesh(corners, np.ones((12, 3)))


def test_bad_scene_arguments_are_named(panda):
    path, robot, _ = panda
    with pytest.raises(TypeError, match=r"obstacles\[0\]"):
        zpm.SpatialCollisionWorld(robot, [1.0])
    with pytest.raises(TypeError, match="robot"):
        zpm.SpatialCollisionWorld("panda")
    with pytest.raises(ValueError, match="joint_limits"):
        zpm.SpatialCollisionWorld(zpm.spatial.robots.rod_chain(3))
    with pytest.raises(ValueError, match="joint_limits"):
        zpm.SpatialCollisionWorld(robot, joint_limits=np.zeros((6, 2)))
    with pytest.raises(ValueError, match="mesh"):
        FreeFloatingRobot.from_urdf(_urdf_with_missing_mesh())
    with pytest.raises(TypeError, match=r"shapes\[0\]"):
        robot.with_base_body(10.0, np.zeros(3), np.eye(3), ["box"])
    with pytest.raises(ValueError, match="mass"):
        robot.with_base_body(-1.0, np.zeros(3), np.eye(3))


def _urdf_with_missing_mesh():
    import tempfile

    text = ('<robot name="r"><link name="a"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" '
            'ixz="0" iyz="0"/></inertial><collision><geometry><mesh filename="package://nowhere/x.stl"/></geometry>'
            '</collision></link></robot>')
    handle = tempfile.NamedTemporaryFile("w", suffix=".urdf", delete=False)
    handle.write(text)
    handle.close()
    return handle.name
