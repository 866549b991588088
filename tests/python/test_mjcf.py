"""Robots from MJCF: zpm's reading of a file against MuJoCo's own compiled model.

The oracles: MuJoCo's joint-space mass matrix (mj_fullM) of the same file,
whose base rows give the zero-momentum map, M_bb xi_b + M_bq qdot = 0, and
MuJoCo's forward kinematics for the bodies' and welded frames' poses.
"""

import numpy as np
import pytest

import zpm

import mujoco  # a test dependency: make test installs it, and a missing one fails the run

# A UR5-like arm on a 90 kg cube: anchors off the bodies' origins, inertias off their axes, a welded
# camera mount and tool frame, an armature (which must not reach P), and geoms that do and do not collide.
UR5_ON_A_BUS = """
<mujoco model="ur5-like on a bus">
  <compiler angle="radian"/>
  <default><joint armature="0.05" damping="0"/></default>
  <worldbody>
    <body name="bus" pos="0 0 0">
      <freejoint name="float"/>
      <inertial pos="0.01 -0.02 0.03" mass="90" fullinertia="15 14 16 0.3 -0.2 0.1"/>
      <geom name="hull" type="box" size="0.4 0.4 0.4"/>
      <body name="camera mount" pos="0.4 0.2 0.1" quat="0.9 0 0.3 0.1">
        <inertial pos="0 0 0.02" mass="2" diaginertia="0.01 0.02 0.03"/>
      </body>
      <body name="shoulder" pos="0 0 0.45">
        <joint name="shoulder_pan" axis="0 0 1" pos="0 0 -0.05" range="-3 3"/>
        <inertial pos="0 0.02 0.05" mass="3.7" diaginertia="0.010 0.010 0.007"/>
        <geom type="cylinder" size="0.06 0.07"/>
        <body name="upper_arm" pos="0 0.136 0.09" quat="0.707107 0 0.707107 0">
          <joint name="shoulder_lift" axis="0 1 0" range="-3 3"/>
          <inertial pos="0 0 0.21" quat="0.99 0.1 0 0" mass="8.4" diaginertia="0.13 0.13 0.015"/>
          <geom type="capsule" size="0.05 0.2" pos="0 0 0.21"/>
          <body name="forearm" pos="0 -0.12 0.425">
            <joint name="elbow" axis="0 1 0" pos="0 0.01 0" range="-3 3"/>
            <inertial pos="0 0 0.2" mass="2.3" diaginertia="0.03 0.03 0.004"/>
            <geom type="capsule" size="0.04 0.18" pos="0 0 0.2"/>
            <body name="wrist_1" pos="0 0 0.392" quat="0.707107 0 0.707107 0">
              <joint name="wrist_1" axis="0 1 0"/>
              <inertial pos="0 0.1 0" mass="1.2" diaginertia="0.002 0.002 0.002"/>
              <body name="wrist_2" pos="0 0.093 0">
                <joint name="wrist_2" axis="0 0 1"/>
                <inertial pos="0 0 0.1" mass="1.2" diaginertia="0.002 0.002 0.002"/>
                <geom type="sphere" size="0.05" contype="0" conaffinity="0"/>
                <body name="wrist_3" pos="0 0 0.095">
                  <joint name="wrist_3" axis="0 1 0" range="-6 6"/>
                  <inertial pos="0 0.07 0" quat="0.9 0 0 0.3" mass="0.19" diaginertia="0.0002 0.0003 0.0001"/>
                  <body name="tool" pos="0 0.0823 0" quat="0.707107 -0.707107 0 0">
                    <inertial pos="0 0 0.03" mass="0.4" diaginertia="0.001 0.001 0.0005"/>
                    <geom type="box" size="0.02 0.03 0.04" pos="0 0 0.04"/>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
"""


@pytest.fixture
def ur5(tmp_path):
    path = tmp_path / "ur5_on_a_bus.xml"
    path.write_text(UR5_ON_A_BUS)
    return path


def mujoco_state(path, q):
    model = mujoco.MjModel.from_xml_path(str(path))
    data = mujoco.MjData(model)
    data.qpos[:7] = [0, 0, 0, 1, 0, 0, 0]  # the base at the identity: world and base frames agree
    data.qpos[7:] = q
    mujoco.mj_forward(model, data)
    return model, data


def mujoco_map(path, q):
    """P from MuJoCo's mass matrix: zero momentum, M_bb xi_b + M_bq qdot = 0 (the free joint's rows first)."""
    model, data = mujoco_state(path, q)
    mass = np.zeros((model.nv, model.nv))
    mujoco.mj_fullM(model, data, mass)
    return -np.linalg.solve(mass[:6, :6], mass[:6, 6:])


def test_the_zero_momentum_map_is_mujocos(ur5):
    robot = zpm.FreeFloatingRobot.from_mjcf(ur5)
    assert robot.joint_names == ("shoulder_pan", "shoulder_lift", "elbow", "wrist_1", "wrist_2", "wrist_3")
    assert robot.body_names[0] == "bus" and robot.n_bodies == 7
    model, _ = mujoco_state(ur5, np.zeros(6))
    assert robot.masses.sum() == pytest.approx(model.body_mass.sum(), rel=1e-14)
    rng = np.random.default_rng(2)
    for q in rng.uniform(-2.5, 2.5, (6, 6)):
        expected = mujoco_map(ur5, q)
        np.testing.assert_allclose(robot.perturbation_map(q), expected, atol=1e-12 * np.abs(expected).max())
    np.testing.assert_allclose(robot.urdf_joint_limits[[0, 5]], [[-3.0, 3.0], [-6.0, 6.0]])
    np.testing.assert_allclose(robot.urdf_joint_limits[3], [-np.pi, np.pi])  # unlimited in the file


def test_welded_bodies_are_frames_where_mujoco_puts_them(ur5):
    robot = zpm.FreeFloatingRobot.from_mjcf(ur5)
    q = np.array([0.3, -1.1, 1.4, 0.2, -0.7, 2.0])
    model, data = mujoco_state(ur5, q)
    poses = robot.body_poses(q)
    for name in ("tool", "camera mount", "wrist_3", "bus"):
        body, frame = robot.frames[name]
        ours = poses[body] @ frame
        theirs = model.body(name).id
        np.testing.assert_allclose(ours[:3, 3], data.xpos[theirs], atol=1e-12)
        np.testing.assert_allclose(ours[:3, :3], data.xmat[theirs].reshape(3, 3), atol=1e-12)
    # The colliding geoms (the hull, the cylinder, two capsules, the tool's box), not the visual sphere.
    assert sorted(str(s.kind).split(".")[-1].lower() for s in robot.collision_shapes) == \
        ["box", "box", "capsule", "capsule", "cylinder"]


def test_a_hand_goal_can_name_a_welded_frame(ur5):
    robot = zpm.FreeFloatingRobot.from_mjcf(ur5, components=["wx", "wy", "wz"])
    start = np.array([0.3, -1.1, 1.4, 0.2, -0.7, 2.0])
    model, data = mujoco_state(ur5, start)
    tool = model.body("tool").id
    goal = zpm.HandGoal(data.xpos[tool], data.xmat[tool].reshape(3, 3), body="tool")
    task = zpm.planning.goals.task_core(robot, [goal], None, start[None])
    residual, _ = task.evaluate(start)
    assert np.abs(residual).max() < 1e-12  # at the start the tool is where MuJoCo puts it
    rank = zpm.task_rank(robot, start, zpm.HandGoal(data.xpos[tool], body="tool"), starts=start[None])
    assert rank.rows == 3 and rank.singular_values.size == 3  # a 3-D ZPM: six joints, three held rows


@pytest.mark.parametrize("xml, match", [
    ("<mujoco><worldbody><body name='a'><geom size='.1'/></body></worldbody></mujoco>", "no single free joint|0 bodies"),
    ("<mujoco><worldbody><body name='a'><freejoint/><geom size='.1'/><body name='b'>"
     "<joint type='slide'/><geom size='.1'/></body></body></worldbody></mujoco>", "moves by other than one planned hinge"),
    ("<mujoco><worldbody><body name='a'><freejoint/><geom size='.1'/></body>", "could not compile"),
])
def test_files_zpm_cannot_read_are_refused_naming_why(tmp_path, xml, match):
    path = tmp_path / "bad.xml"
    path.write_text(xml)
    with pytest.raises(ValueError, match=match):
        zpm.FreeFloatingRobot.from_mjcf(path)


def test_unknown_names_are_refused(ur5):
    with pytest.raises(ValueError, match="base_body: 'hull' is not a body"):
        zpm.FreeFloatingRobot.from_mjcf(ur5, base_body="hull")
    with pytest.raises(ValueError, match="joints: 'float' is not a hinge joint"):
        zpm.FreeFloatingRobot.from_mjcf(ur5, joints=["float"])
