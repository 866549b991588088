"""Timed trajectories and their execution in MuJoCo.

The oracles: the trapezoidal profile (the time-optimal motion of a straight
path, derived by hand), the URDF file read by ElementTree, MuJoCo's own URDF
import (its mass matrix against the model zpm builds), and MuJoCo's rigid-body
dynamics against zpm's integration of the executed joint path.
"""

import json
import math
import re
import xml.etree.ElementTree as ElementTree
from pathlib import Path

import numpy as np
import pytest

import zpm
from zpm.spatial.robots import example_robot_urdf
from zpm.execution.timing import Trajectory, time_parametrize

import mujoco  # a test dependency: make test installs it, and a missing one fails the run

PANDA = "panda_description/urdf/panda.urdf"


def curve(k: int = 60, n: int = 4) -> np.ndarray:
    s = np.linspace(0.0, 1.0, k)[:, None]
    return np.sin(np.arange(1, n + 1)[None, :] * 2.0 * s) + 0.3 * s


def test_limits_hold_at_rest_ends_on_the_path():
    path = curve()
    velocity, acceleration = np.array([1.0, 0.8, 1.5, 2.0]), np.array([3.0, 2.0, 4.0, 5.0])
    trajectory = time_parametrize(path, velocity, acceleration, rate=1000.0, tolerance=1e-5)
    dt = 1e-3
    rate = np.diff(trajectory.q, axis=0) / dt
    assert np.all(np.abs(rate) <= velocity * (1 + 1e-3))
    assert np.all(np.abs(np.diff(trajectory.q, 2, axis=0)) / dt**2 <= acceleration * (1 + 1e-2))
    assert np.max(np.abs(rate) / velocity) > 0.95 or np.max(np.abs(np.diff(rate, axis=0)) / dt / acceleration) > 0.95
    np.testing.assert_allclose(trajectory.q[[0, -1]], path[[0, -1]], atol=1e-12)
    np.testing.assert_array_equal(trajectory.qd[[0, -1]], 0.0)
    assert np.abs(trajectory.qd[1]).max() < 0.01 and np.abs(trajectory.qd[-2]).max() < 0.01
    # Every sample within the tolerance of the polyline: distance to the nearest chord.
    a, b = path[:-1], path[1:]
    u = np.clip(np.einsum("kij,ij->ki", trajectory.q[:, None, :] - a, b - a) / np.sum((b - a) ** 2, axis=1), 0, 1)
    distance = np.linalg.norm(trajectory.q[:, None, :] - (a + u[..., None] * (b - a)), axis=2).min(axis=1)
    assert distance.max() < 1.5e-5


def polyline_distance(points: np.ndarray, path: np.ndarray) -> np.ndarray:
    """Each point's distance to the polyline through path's rows (projection onto every segment)."""
    a, d = path[:-1], np.diff(path, axis=0)
    t = np.clip(np.einsum("psn,sn->ps", points[:, None, :] - a[None], d) / np.einsum("sn,sn->s", d, d), 0.0, 1.0)
    return np.linalg.norm(points[:, None, :] - (a[None] + t[..., None] * d[None]), axis=2).min(axis=1)


def test_spline_refinement_converges_where_the_stray_used_to_march():
    # A stretch of a 7-joint exact plan whose timing failed in the execution study: halving only the
    # intervals that strayed passed the stray to their neighbours, one interval per refinement.
    data = json.loads((Path(__file__).parent / "data" / "marching_spline_path.json").read_text())
    path = np.array(data["path"])
    timed = time_parametrize(path, 2.0, 10.0, tolerance=1e-5)
    assert polyline_distance(timed.q, path).max() <= 1.05e-5


def test_spline_refinement_widens_where_the_stray_outlasts_the_narrow_rounds():
    # A stretch of a 10-joint exact plan whose timing failed in the execution study: along its run of
    # slightly curved rows the stray outlasted 64 rounds of halving the straying intervals and their neighbours.
    data = json.loads((Path(__file__).parent / "data" / "ringing_spline_path.json").read_text())
    path = np.array(data["path"])
    timed = time_parametrize(path, 2.0, 10.0, tolerance=1e-5)
    assert polyline_distance(timed.q, path).max() <= 1.05e-5


def test_a_straight_path_takes_the_trapezoidal_time():
    # One joint moving 2 rad at 1 rad/s and 2 rad/s^2: accelerate 0.5 s, cruise 1.5 s, brake 0.5 s.
    path = np.array([[0.0, 0.0], [2.0, 0.2]])
    trajectory = time_parametrize(path, [1.0, 1.0], [2.0, 2.0], rate=1000.0)
    assert trajectory.duration == pytest.approx(2.5, abs=5e-3)
    assert trajectory.qd[1250, 0] == pytest.approx(1.0, rel=1e-3)


def test_exports_round_trip(tmp_path):
    trajectory = time_parametrize(curve(20, 3), 1.0, 2.0, rate=200.0, joint_names=["a", "b", "c"])
    message = trajectory.as_joint_trajectory()
    assert message["joint_names"] == ["a", "b", "c"]
    point = message["points"][7]
    assert set(point) >= {"positions", "velocities", "accelerations", "time_from_start"}
    assert point["time_from_start"] == {"sec": 0, "nanosec": 35_000_000}
    trajectory.to_csv(tmp_path / "t.csv")
    trajectory.to_json(tmp_path / "t.json")
    for loaded in (Trajectory.from_csv(tmp_path / "t.csv"), Trajectory.from_json(tmp_path / "t.json"),
                   Trajectory.from_joint_trajectory(message)):
        assert loaded.joint_names == trajectory.joint_names
        for name in ("t", "q", "qd", "qdd"):
            np.testing.assert_allclose(getattr(loaded, name), getattr(trajectory, name), rtol=0, atol=1e-9)


@pytest.mark.parametrize("velocity, acceleration, argument", [
    (-1.0, 1.0, "velocity_limits"), (np.nan, 1.0, "velocity_limits"), ([1.0, 1.0], 1.0, "velocity_limits"),
    (1.0, 0.0, "acceleration_limits"), (1.0, [1.0, np.inf, 1.0, 1.0], "acceleration_limits")])
def test_bad_limits_raise_naming_the_argument(velocity, acceleration, argument):
    with pytest.raises(ValueError, match=argument):
        time_parametrize(curve(), velocity, acceleration)


def test_bad_paths_and_names_raise():
    with pytest.raises(ValueError, match="path"):
        time_parametrize(np.zeros((0, 3)), 1.0, 1.0)
    with pytest.raises(ValueError, match="path"):
        time_parametrize([[0.0, np.nan]], 1.0, 1.0)
    with pytest.raises(ValueError, match="joint_names"):
        time_parametrize(curve(), 1.0, 1.0, joint_names=["a"])
    with pytest.raises(ValueError, match="rate"):
        time_parametrize(curve(), 1.0, 1.0, rate=-5.0)


def test_urdf_limits_are_the_files():
    urdf = example_robot_urdf(PANDA)
    robot = zpm.FreeFloatingRobot.from_urdf(urdf)
    limits = {j.get("name"): j.find("limit") for j in ElementTree.parse(urdf).getroot().iter("joint")}
    np.testing.assert_array_equal(robot.urdf_velocity_limits,
                                  [float(limits[name].get("velocity")) for name in robot.joint_names])
    np.testing.assert_array_equal(robot.urdf_effort_limits,
                                  [float(limits[name].get("effort")) for name in robot.joint_names])
    trajectory = time_parametrize(np.array([np.zeros(7), np.full(7, 0.5)]), robot, 10.0)
    assert trajectory.joint_names == robot.joint_names
    assert np.abs(trajectory.qd).max(axis=0) == pytest.approx(np.minimum(robot.urdf_velocity_limits, 9.9), rel=0.2)


def test_mujoco_model_has_the_inertia_mujoco_reads_from_the_urdf(rng):
    urdf = example_robot_urdf(PANDA)
    robot = zpm.FreeFloatingRobot.from_urdf(urdf, collision=False)
    text = re.sub(r"<(visual|collision)>.*?</\1>", "", open(urdf).read(), flags=re.S)
    spec = mujoco.MjSpec.from_string(text)
    for equality in list(spec.equalities):
        spec.delete(equality)
    for joint in list(spec.joints):
        if joint.name not in robot.joint_names:
            spec.delete(joint)
    spec.worldbody.first_body().add_freejoint()
    theirs = spec.compile()
    ours = zpm.mujoco_model(robot)
    for _ in range(3):
        q = rng.uniform(-1, 1, 7)
        matrices = []
        for model in (theirs, ours):
            data = mujoco.MjData(model)
            data.qpos[7:] = q
            mujoco.mj_forward(model, data)
            m = np.zeros((model.nv, model.nv))
            mujoco.mj_fullM(model, data, m)
            matrices.append(m)
        np.testing.assert_allclose(matrices[1], matrices[0], rtol=0, atol=1e-9 * np.abs(matrices[0]).max())


def test_planar_chain_in_mujoco_moves_its_base_as_zpm_integrates():
    chain = zpm.FreeFloatingChain(5, base_mass=3.0)
    path = np.array([np.zeros(4), [0.6, -0.4, 0.8, 0.3], [-0.2, 0.5, 0.1, -0.6]])
    trajectory = time_parametrize(path, 1.0, 4.0)
    run = zpm.simulate(chain, trajectory, zpm.PDServo(feedforward=True), settle=0.2)
    final = run.base_pose[-1]
    assert np.linalg.norm(final[:2, 3]) > 1e-3  # the base does move
    zpm_final = zpm.integrate_base(chain, run.q, max_step=1e-3)[-1]
    np.testing.assert_allclose([final[0, 3], final[1, 3], np.arctan2(final[1, 0], final[0, 0])], zpm_final,
                               rtol=0, atol=1e-6)


@pytest.fixture(scope="module")
def satellite_exact():
    scene = zpm.scenarios.satellite_arm()
    result = zpm.plan(scene, seed=1, time_limit=30.0, attempts=2)
    assert result.solved and result.exact
    return scene, result


def test_two_timings_of_an_exact_plan_end_at_the_same_base_pose(satellite_exact):
    scene, result = satellite_exact
    stiff = zpm.PDServo(bandwidth=20.0, feedforward=True)
    fast = time_parametrize(result, scene.model, 5.0)
    slow = time_parametrize(result, 0.5 * scene.model.urdf_velocity_limits, 2.0, joint_names=scene.model.joint_names)
    assert slow.duration > 1.5 * fast.duration
    ends = [zpm.simulate(scene, t, stiff).base_pose[-1] for t in (fast, slow)]
    np.testing.assert_allclose(ends[0], ends[1], rtol=0, atol=1e-6)


def test_tracker_ends_closer_than_the_servos_alone(satellite_exact):
    scene, result = satellite_exact
    trajectory = time_parametrize(result, scene.model, 5.0)
    servo = zpm.PDServo(feedforward=True)
    alone = zpm.simulate(scene, trajectory, servo, settle=1.0)
    tracked = zpm.simulate(scene, trajectory, zpm.Tracker(servo=servo, base_gain=5.0), settle=1.0)
    assert tracked.final_rotation < 0.5 * alone.final_rotation
    assert alone.final_rotation < 1e-5  # the exact plan, executed: far below the RRT plans' 1e-3


def test_scheduled_gains_keep_servos_stable_where_the_arm_folds():
    # Folding the 10-rod arm from straight shrinks the inertia each joint meets: gains fixed at the start
    # shape then exceed what 1 kHz control can damp, and the arm flails; gains scheduled on the inertia track.
    n = 10
    arm = zpm.scenarios.free_floating_arm(n, seed=0)
    curl = np.r_[0.0, np.full(n - 1, 3.0 / (n - 1))]
    trajectory = time_parametrize(np.linspace(np.zeros(n), curl, 20), np.full(n, 2.0), np.full(n, 10.0))
    travel = np.linalg.norm(curl)
    fixed = zpm.simulate(arm, trajectory, zpm.PDServo(bandwidth=30.0), settle=0.5)
    scheduled = zpm.simulate(arm, trajectory, zpm.PDServo(bandwidth=30.0, scheduled=True), settle=0.5)
    assert fixed.tracking_error > travel
    assert scheduled.tracking_error < 0.5 * travel
    with pytest.raises(TypeError, match="scheduled"):
        zpm.PDServo(scheduled=1)


def test_a_hold_until_rest_ends_where_the_base_stops():
    # Fixed-gain servos on a light rod arm leave slow coupled modes: half a second after the trajectory the
    # arm still rings and turns the base. Held until at rest, the run ends where the base then stays.
    n = 7
    arm = zpm.scenarios.free_floating_arm(n, seed=0)
    bend = np.r_[0.0, np.linspace(1.2, -0.6, n - 1)]
    trajectory = time_parametrize(np.linspace(np.zeros(n), bend, 10), np.full(n, 2.0), np.full(n, 10.0))
    rest = 1e-3
    full = zpm.simulate(arm, trajectory, zpm.PDServo(), settle=4.0)
    rested = zpm.simulate(arm, trajectory, zpm.PDServo(), settle=4.0, rest=rest)
    end, half_second, stop = len(trajectory.t) - 1, len(trajectory.t) - 1 + 500, len(rested.t)
    assert np.abs(full.qd[half_second]).max() > 10 * rest
    assert half_second < stop < len(full.t)
    np.testing.assert_array_equal(rested.base_pose, full.base_pose[:stop])  # the same run, cut short,
    np.testing.assert_array_equal(rested.torque, full.torque[:stop])  # its last row's period included
    window = int(zpm.execution.REST_WINDOW * trajectory.rate)
    assert np.abs(rested.qd[-window:]).max() < rest and rested.t[-1] > trajectory.t[end]
    turned_while_ringing = abs(rested.final_rotation - full.rotation[half_second])
    turned_after_rest = np.abs(full.rotation[stop:] - rested.final_rotation).max()
    assert turned_after_rest < 0.1 * turned_while_ringing
    for bad in (0.0, -1.0, math.nan):
        with pytest.raises(ValueError, match="rest"):
            zpm.simulate(arm, trajectory, rest=bad)


def test_simulate_refuses_a_trajectory_for_another_robot():
    chain = zpm.FreeFloatingChain(5)
    trajectory = time_parametrize(np.array([np.zeros(3), np.ones(3)]), 1.0, 1.0)
    with pytest.raises(ValueError, match="trajectory"):
        zpm.simulate(chain, trajectory)
    good = time_parametrize(np.array([np.zeros(4), np.ones(4)]), 1.0, 1.0)
    with pytest.raises(ValueError, match="noise"):
        zpm.simulate(chain, good, noise=-1.0)
    with pytest.raises(ValueError, match="delay"):
        zpm.simulate(chain, good, delay=-1)
    with pytest.raises(ValueError, match="fluid"):
        zpm.simulate(zpm.ViscousChain(5), good)
    with pytest.raises(ValueError, match="fluid"):
        zpm.simulate(chain, good, fluid=zpm.Fluid(1e-3))
    with pytest.raises(ValueError, match="scene_or_robot"):
        zpm.simulate(zpm.CustomChain(5, lambda theta: np.zeros((3, 4))), good)


def test_execution_study_writes_its_report(tmp_path):
    from zpm.experiments import execution_study

    conditions = [execution_study.Condition("pd-10hz"), execution_study.Condition("pd-2hz", bandwidth=2.0)]
    rows = execution_study.run_study(tmp_path, robots=["satellite-arm"], methods=["rrt"], seeds=1,
                                     conditions=conditions, workers=1, command="test")
    assert [r["condition"] for r in rows] == ["pd-10hz", "pd-2hz"]
    # RRT's plan turns the bus; executed by servos, the bus ends as the plan said (a stiffer servo, closer).
    errors = [abs(r["final_rotation"] - r["promised_rotation"]) for r in rows]
    assert rows[0]["promised_rotation"] > 1e-4 and errors[0] < 0.1 * rows[0]["promised_rotation"]
    assert errors[0] < errors[1]
    # Its base swings on the way at least as far as it ends; servos that follow it do not tumble.
    assert rows[0]["promised_max_rotation"] >= rows[0]["promised_rotation"]
    assert not any(execution_study.tumbled(r) for r in rows)
    for name in ("execution.csv", "execution_cells.csv", "execution.json", "execution.md", "execution.png"):
        assert (tmp_path / name).stat().st_size > 0
    # The report drawn again from the CSV alone is the same.
    first = [(tmp_path / name).read_text() for name in ("execution_cells.csv", "execution.md", "execution.json")]
    execution_study.rewrite_report(tmp_path)
    assert [(tmp_path / name).read_text() for name in ("execution_cells.csv", "execution.md", "execution.json")] == first


def test_a_plan_that_cannot_be_timed_is_reported_not_fatal(tmp_path, monkeypatch):
    from zpm.experiments import execution_study
    from zpm.execution import timing

    def refuse(*args, **kwargs):
        raise ValueError("tolerance 1e-05 rad not met after 24 refinements")

    monkeypatch.setattr(timing, "time_parametrize", refuse)
    rows = execution_study.run_study(tmp_path, robots=["satellite-arm"], methods=["rrt"], seeds=1,
                                     conditions=[execution_study.Condition("pd-10hz")], workers=1, command="test")
    assert len(rows) == 1 and rows[0]["solved"] and "24 refinements" in rows[0]["timing_error"]
    report = (tmp_path / "execution.md").read_text()
    assert "Not timed (TOPP-RA's spline tolerance not met): rrt seed 0." in report


def test_the_bandwidth_reaching_1e_3_is_the_lowest_and_says_how_many_runs_diverged_there():
    from zpm.experiments import execution_study

    def cell(condition, rotation, diverged=0, tumbled=0):
        return {"robot": "arm", "method": "zpm-rrt", "condition": condition, "runs": 10 - diverged,
                "diverged": diverged, "tumbled": tumbled, "median_final_rotation": rotation}

    table = [cell("pd-20hz", 5e-3), cell("pd-50hz", 2e-4, diverged=4), cell("pd-30hz", 6e-4, diverged=1, tumbled=2),
             cell("pd-40hz", 2.0, diverged=2)]
    found = execution_study.findings(table)["arm"]
    assert (found["bandwidth_for_1e-3"], found["diverged_at_1e-3"], found["runs_at_1e-3"]) == (30.0, 1, 10)
    assert found["tumbled_at_1e-3"] == 2 and found["unstable_from"] == 30.0
    assert math.isnan(execution_study.findings(table[:1])["arm"]["bandwidth_for_1e-3"])
    assert math.isnan(execution_study.findings(table[:1])["arm"]["unstable_from"])
    # Servos softer than the default that lose the path are not unstable ones.
    assert execution_study.findings([cell("pd-2hz", 0.4, tumbled=3), *table])["arm"]["unstable_from"] == 30.0
    # Scheduled gains are a sweep of their own: their 20 Hz cell does not count for the fixed gains.
    table.append(cell("pd-scheduled-20hz", 5e-4))
    found = execution_study.findings(table)["arm"]
    assert found["bandwidth_for_1e-3"] == 30.0 and found["bandwidth_for_1e-3_scheduled"] == 20.0
    assert math.isnan(execution_study.findings(table[:1])["arm"]["bandwidth_for_1e-3_scheduled"])


def test_a_run_tumbles_when_its_base_turns_far_beyond_the_plans_own_largest_turn():
    from zpm.experiments import execution_study

    def run(method, seed, largest, promised_largest, diverged=False):
        return {"robot": "arm", "method": method, "seed": seed, "solved": True, "condition": "pd-30hz",
                "diverged": diverged, "max_rotation": largest, "promised_max_rotation": promised_largest,
                **{m: 0.1 for m in ("final_rotation", "final_displacement", "max_displacement", "tracking_error",
                                    "final_joint_error", "hold", "promised_rotation", "plan_rotation", "duration")}}

    rows = [run("rrt", 0, 1.9, 1.2),  # swings as far as its plan does: not tumbled
            run("rrt", 1, 2.5, 1.2),
            run("zpm-rrt", 0, 1.2, 1e-9),
            run("zpm-rrt", 1, 0.9, 1e-9),
            run("zpm-rrt", 2, math.nan, 1e-9, diverged=True)]
    counts = {c["method"]: (c["runs"], c["diverged"], c["tumbled"]) for c in execution_study.cells(rows)}
    assert counts == {"rrt": (2, 0, 1), "zpm-rrt": (2, 1, 1)}
