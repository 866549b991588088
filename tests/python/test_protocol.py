"""The one measurement protocol: success needs the goal shape within tolerance and a free path, and every
column of a results file agrees with a recomputation from its saved paths by methods zpm does not use."""

import json

import numpy as np
import pytest

import zpm
from zpm.experiments.protocol import SHAPE_TOLERANCE, measure
from zpm.experiments.results import load_paths, path_key

import oracle


def oracle_hands(model, theta, pose):
    """Both hands in the world frame of a base at ``pose``, from the oracle's joint points."""
    _, ends, _ = oracle.joint_points(theta, model.base_link, model.link_length)
    c, s = np.cos(pose[2]), np.sin(pose[2])
    hands = ends[[0, -1]]
    return np.column_stack([pose[0] + c * hands[:, 0] - s * hands[:, 1], pose[1] + s * hands[:, 0] + c * hands[:, 1]])


def sampled_free(scene, path):
    return oracle.path_collision_free(scene.model, scene.obstacles, scene.link_radius, scene.joint_limits, path,
                                      substeps=2)


def saved_trials(out, name):
    data = json.loads((out / f"{name}.json").read_text())
    paths = load_paths(out, name)
    for row in data["trials"]:
        key = path_key(row["method"], row.get("obstacles"), row["seed"])
        yield row, paths.get(key)


def scene_of(row):
    return zpm.scenarios.emplacement(row["obstacles"]) if "obstacles" in row else zpm.scenarios.obstacle_free()


def test_success_needs_the_goal_shape_within_tolerance_and_a_free_path():
    scene = zpm.scenarios.small()
    start = scene.starts[0]
    for miss, expected in ((0.5 * SHAPE_TOLERANCE, True), (2.0 * SHAPE_TOLERANCE, False)):
        end = scene.goal + miss
        path = np.linspace(start, end, 20)
        assert sampled_free(scene, path)
        row, _ = measure(scene, path, 0.1)
        assert row["shape_error"] == pytest.approx(miss)
        assert row["success"] is expected
    # The goal reached exactly, through an obstacle.
    blocked = zpm.scenarios.emplacement(3)
    path = np.linspace(blocked.starts[0], blocked.goal, 30)
    assert not sampled_free(blocked, path)
    row, _ = measure(blocked, path, 0.1)
    assert row["shape_error"] == 0.0 and not row["success"]
    # Nothing is a success that the method did not return.
    assert not measure(scene, np.linspace(start, scene.goal, 5), 0.1, claimed=False)[0]["success"]


@pytest.mark.parametrize("name", ["emplacement", "tvlqr"])
def test_no_trial_is_a_success_beyond_the_tolerance_or_through_an_obstacle(smoke_results, name):
    checked = 0
    for row, path in saved_trials(smoke_results, name):
        scene = scene_of(row)
        if path is None:
            assert not row["success"]
            continue
        shape_error = np.abs(path[-1] - scene.goal).max()
        free = sampled_free(scene, path)
        assert row["success"] == (row["claimed"] and shape_error <= SHAPE_TOLERANCE and free), row["method"]
        checked += 1
    assert checked >= 4


@pytest.mark.parametrize("name", ["emplacement", "tvlqr"])
def test_columns_agree_with_an_independent_recomputation_from_the_saved_paths(smoke_results, name):
    # One trial per method: the ODE solver is slow. The TVLQR case leaves out the exact-mode rows, which the
    # emplacement case checks: with them it took 77 s in a loaded run.
    expected = {"zpm-rrt", "zpm-rrt-hop", "rrt"} if name == "emplacement" else {"zpm-rrt-hop", "tvlqr"}
    checked = set()
    for row, path in saved_trials(smoke_results, name):
        if path is None or row["method"] in checked or row["method"] not in expected:
            continue
        scene = scene_of(row)
        model = scene.model
        poses = oracle.world_frame_poses(lambda t: oracle.viscous_p(t, model.base_link, model.link_length, 10.0), path,
                                         rtol=1e-9)
        distance = np.hypot(poses[:, 0], poses[:, 1])  # body length 1, base starting at the origin
        np.testing.assert_allclose(row["final_displacement"], distance[-1], atol=1e-7)
        np.testing.assert_allclose(row["final_rotation"], abs(poses[-1, 2]), atol=1e-7)
        np.testing.assert_allclose(row["max_displacement"], distance.max(), atol=1e-7)
        np.testing.assert_allclose(row["max_rotation"], np.abs(poses[:, 2]).max(), atol=1e-7)
        unregulated = np.linalg.norm(oracle_hands(model, path[-1], poses[-1]) - scene.targets, axis=1).max()
        regulated = np.linalg.norm(oracle_hands(model, path[-1], np.zeros(3)) - scene.targets, axis=1).max()
        np.testing.assert_allclose(row["hand_error"], unregulated, atol=1e-7)
        np.testing.assert_allclose(row["hand_error_regulated"], regulated, atol=1e-7)
        np.testing.assert_allclose(row["shape_error"], np.abs(path[-1] - scene.goal).max(), atol=1e-12)
        checked.add(row["method"])
    assert checked == expected
