"""The base's final pose against MuJoCo's simulation of the same URDF robot.

MuJoCo parses the URDF itself, puts the root on a free joint and simulates
the full rigid-body dynamics (zero gravity, its RK4) while joint torques
drive the arm along a smooth path. Joint torques are internal, so the
momentum stays zero and the base's pose depends only on the joint path
MuJoCo executed: zpm integrates that recorded path and must land on the pose
MuJoCo reached. Nothing is shared but the URDF file.
"""

import re

import numpy as np
import pytest

import zpm
from zpm.spatial.robots import FreeFloatingRobot, example_robot_urdf

import mujoco  # an oracle: make test installs it, and a missing one fails the run

DURATION = 2.0  # s
TIME_STEP = 2.5e-4  # s; 8,000 RK4 steps: chords of ~1e-4 rad between recorded rows


def robot_urdf(relative: str) -> str:
    return str(example_robot_urdf(relative))


def mujoco_model(urdf: str, planned: tuple[str, ...]):
    """MuJoCo's model of the URDF on a free base: meshes dropped (only inertias matter here), joints
    not planned removed (their bodies then ride rigidly at angle 0, as zpm locks them), no joint limits."""
    text = re.sub(r"<(visual|collision)>.*?</\1>", "", open(urdf).read(), flags=re.S)
    spec = mujoco.MjSpec.from_string(text)
    for equality in list(spec.equalities):  # the Panda's fingers are coupled by one
        spec.delete(equality)
    for joint in list(spec.joints):
        if joint.name not in planned:
            spec.delete(joint)
        else:
            joint.limited = mujoco.mjtLimited.mjLIMITED_FALSE
    spec.worldbody.first_body().add_freejoint()
    spec.option.gravity = [0.0, 0.0, 0.0]
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_RK4
    spec.option.timestep = TIME_STEP
    return spec.compile()


def simulate(model, q0: np.ndarray, q1: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Drives the joints from rest at q0 to q1 along a quintic blend by computed torque (hybrid
    dynamics: joint accelerations set, the free base left to MuJoCo's equations) and returns the joint
    path executed (one row per step) and the base's final world pose (4 x 4)."""
    data = mujoco.MjData(model)
    data.qpos[7:] = q0
    mass = np.zeros((model.nv, model.nv))
    rows = [data.qpos[7:].copy()]
    for _ in range(int(round(DURATION / TIME_STEP))):
        s = data.time / DURATION
        angle = q0 + (q1 - q0) * s**3 * (10 - 15 * s + 6 * s**2)
        rate = (q1 - q0) * 30 * s**2 * (1 - s) ** 2 / DURATION
        acceleration = (q1 - q0) * 60 * s * (1 - s) * (1 - 2 * s) / DURATION**2
        mujoco.mj_forward(model, data)
        mujoco.mj_fullM(model, data, mass)
        bias = data.qfrc_bias - data.qfrc_passive
        joint = acceleration + 100.0 * (angle - data.qpos[7:]) + 20.0 * (rate - data.qvel[6:])
        base = -np.linalg.solve(mass[:6, :6], mass[:6, 6:] @ joint + bias[:6])
        data.qfrc_applied[6:] = mass[6:, :6] @ base + mass[6:, 6:] @ joint + bias[6:]
        mujoco.mj_step(model, data)
        rows.append(data.qpos[7:].copy())
    pose = np.eye(4)
    rotation = np.zeros(9)
    mujoco.mju_quat2Mat(rotation, data.qpos[3:7])
    pose[:3, :3] = rotation.reshape(3, 3)
    pose[:3, 3] = data.qpos[:3]
    return np.array(rows), pose


@pytest.mark.parametrize("robot", ["panda_description/urdf/panda.urdf", "ur_description/urdf/ur5_robot.urdf"])
def test_base_pose_agrees_with_mujocos_simulation(robot):
    urdf = robot_urdf(robot)
    zpm_robot = FreeFloatingRobot.from_urdf(urdf)
    model = mujoco_model(urdf, zpm_robot.joint_names)
    assert tuple(model.joint(i).name for i in range(1, model.njnt)) == zpm_robot.joint_names
    rng = np.random.default_rng(3)
    q0 = rng.uniform(-1.0, 1.0, zpm_robot.n_joints)
    path, mujoco_pose = simulate(model, q0, q0 + rng.uniform(-1.0, 1.0, zpm_robot.n_joints))
    zpm_pose = zpm.integrate_base(zpm_robot, path, np.eye(4), max_step=1e-3)[-1]
    assert np.linalg.norm(mujoco_pose[:3, 3]) > 1e-2  # the base does move and turn
    assert np.arccos((np.trace(mujoco_pose[:3, :3]) - 1) / 2) > 0.1
    np.testing.assert_allclose(zpm_pose, mujoco_pose, rtol=0, atol=1e-6)
