"""ZPM-RRT and the RRT baseline: validity by independent checks, drift, reproducibility, bad input."""


from pathlib import Path

import numpy as np
import pytest

import zpm
import oracle
from zpm.experiments.paper import METHODS
from zpm.scenarios import Scenario, emplacement

DRIFT_BOUND = 1e-4  # body lengths and rad, the bound on the ZPM part
EXACT_DRIFT_BOUND = 1e-7  # body lengths and rad along exact plans, which achieve about 2e-9


@pytest.fixture(scope="module")
def scene3():
    return emplacement(3)


@pytest.fixture(scope="module")
def plans(scene3):
    return {
        method: [zpm.plan(scene3, seed=seed, time_limit=10.0, **kwargs) for seed in range(3)]
        for method, kwargs in METHODS.items()
    }


def densely_collision_free(scene, path):
    return oracle.path_collision_free(scene.model, scene.obstacles, scene.link_radius, scene.joint_limits, path)


@pytest.mark.parametrize("method", METHODS)
def test_paths_join_a_start_to_the_goal_without_collision(scene3, plans, method):
    for result in plans[method]:
        assert result.solved, result.message
        np.testing.assert_array_equal(result.path[0], scene3.starts[result.start_index])
        np.testing.assert_array_equal(result.path[-1], scene3.goal)
        assert np.linalg.norm(np.diff(result.path, axis=0), axis=1).max() <= zpm.planning.DEFAULT_DT + 1e-12
    # The pure-Python oracle takes about 20 s per path: one per method (test_protocol checks more).
    assert densely_collision_free(scene3, plans[method][0].path)


def test_zpm_part_does_not_move_the_base(scene3, plans):
    for result in plans["zpm-rrt-hop"]:
        assert result.zpm_entry >= 1 and not result.exact  # the start shapes are off the goal's ZPM
        poses = zpm.integrate_base(scene3.model, result.path[result.zpm_entry :], max_step=1e-3)
        drift = poses - poses[0]
        assert np.abs(drift[:, :2]).max() < DRIFT_BOUND and np.abs(drift[:, 2]).max() < DRIFT_BOUND
    # Exact mode: the whole path, from the start shape on, lies on the ZPM. Checked by the oracle's P
    # (resistive-force quadrature) and scipy's DOP853 on the world-frame ODE, not by zpm's map or integrator;
    # the plans achieve about 2e-9, the bound is 50 times that.
    model = scene3.model
    p_of = lambda theta: oracle.viscous_p(theta, model.base_link, model.link_length, model.drag_ratio)
    for result in plans["zpm-rrt"]:
        assert result.zpm_entry == 0 and result.exact
        poses = oracle.world_frame_poses(p_of, result.path, rtol=1e-11)
        assert np.abs(poses).max() < EXACT_DRIFT_BOUND
        np.testing.assert_allclose(result.base_displacement, poses[-1], atol=1e-10)
    # RRT, knowing nothing of the ZPM, moves the base on the same stretch.
    rrt = plans["rrt"][0]
    poses = zpm.integrate_base(scene3.model, rrt.path, max_step=1e-3)
    assert rrt.zpm_entry == 0 and np.abs(poses[-1] - poses[len(poses) // 2]).max() > 100 * DRIFT_BOUND


def test_steering_drift_falls_at_fourth_order():
    model = zpm.ViscousChain()
    start = np.zeros(12)
    start[[3, 9]] = np.pi / 2
    target = start + np.sin(np.arange(12.0))
    drifts = []
    for dt in (0.2, 0.1, 0.05):
        states, stop = zpm.steer_along_zpm(model, start, target, dt=dt, max_arc=1.2)
        assert stop == "arc limit"
        assert 1.2 - 1e-9 <= np.linalg.norm(np.diff(states, axis=0), axis=1).sum() <= 1.2 + dt
        pose = zpm.integrate_base(model, states, max_step=1e-3)[-1]
        drifts.append(np.linalg.norm(pose))
    orders = np.log2(np.array(drifts[:-1]) / np.array(drifts[1:]))
    assert np.all(orders > 3.5), (drifts, orders)


def test_same_seed_same_path(scene3, plans):
    again = zpm.plan(scene3, seed=1, time_limit=10.0)
    np.testing.assert_array_equal(again.path, plans["zpm-rrt"][1].path)
    other = plans["zpm-rrt"][2]
    assert other.path.shape != again.path.shape or not np.array_equal(other.path, again.path)


def test_smoothing_shortens_where_the_zpm_admits_shortcuts():
    # With a constant perturbation map the ZPM is a fixed linear subspace: the
    # straight line between two points of the same leaf stays on it, so ZPM
    # steering can shortcut the RRT's detours exactly. The start is put on the
    # goal's leaf so that the whole plan can lie on the ZPM.
    rng = np.random.default_rng(4)
    n = 6
    goal = rng.uniform(-0.5, 0.5, n)
    start = goal + np.array([1.2, -0.8, 0.6, 0.9, -0.7, 0.5])
    rows = rng.normal(size=(3, n))
    rows -= np.outer(rows @ (start - goal), start - goal) / np.dot(start - goal, start - goal)
    model = zpm.CustomChain(7, lambda theta: rows)
    scene = Scenario(
        name="flat",
        model=model,
        goal=goal,
        starts=start[None, :],
        targets=np.zeros((2, 2)),
        obstacles=np.zeros((0, 3)),
        link_radius=0.0,
        joint_limits=np.tile([-3.0, 3.0], (n, 1)),
    )
    lengths = {}
    for passes in (0, 3):
        result = zpm.plan(scene, seed=3, time_limit=10.0, smoothing_passes=passes, alpha=0.05, goal_bias=0.1)
        assert result.solved
        zpm_part = result.path[result.zpm_entry :]
        lengths[passes] = np.linalg.norm(np.diff(zpm_part, axis=0), axis=1).sum()
        np.testing.assert_allclose(zpm_part @ rows.T - goal @ rows.T, 0.0, atol=1e-9)  # still on the leaf
    assert lengths[3] < 0.9 * lengths[0], lengths


def test_failure_is_reported_not_raised(scene3):
    result = zpm.plan(scene3, seed=0, time_limit=0.05, attempts=2, connection="hop", alpha=0.01)
    assert not result.solved and result.attempts == 2
    assert result.path.shape == (0, 12) and result.start_index == -1
    assert "no start shape reached" in result.message


def test_defaults_and_ranges_come_from_the_planner_itself(scene3, plans):
    declared = zpm.planner_parameters("zpm-rrt")
    # A plan with no parameters given reports the declared defaults as used, but for the join reaches the planner
    # derives from the scene (test_join_reach_follows_the_scene_unless_given).
    derived = {"connect_radius", "connect_gap"}
    assert {name: p.default for name, p in declared.items() if name not in derived} == {
        name: value for name, value in plans["zpm-rrt"][0].params.items() if name in declared and name not in derived}
    assert set(declared) >= {"goal_bias", "connection", "connect_radius", "dt"}
    assert set(zpm.planner_parameters("rrt")) == {"range", "goal_bias", "intermediate_states"}
    for planner in zpm.PLANNERS:
        for p in zpm.planner_parameters(planner).values():
            assert f"``{p.name}`` = {p.default} (range {p.range})" in zpm.plan.__doc__
    assert zpm.planning.DEFAULT_DT == float(declared["dt"].default)
    # Every RRT parameter is accepted at a value within its range.
    result = zpm.plan(scene3, planner="rrt", seed=0, time_limit=5.0, range=0.5, goal_bias=0.1, intermediate_states=True)
    assert result.solved and result.params["intermediate_states"] == "1"


def test_join_reach_follows_the_scene_unless_given(plans):
    derived = ("connect_radius", "connect_gap")
    assert all(float(zpm.planner_parameters()[name].default) == 0.0 for name in derived)
    amid_obstacles = plans["zpm-rrt"][0].params
    arm = zpm.scenarios.free_floating_arm(7, seed=0, spread=0.5)  # joint limits alone: no join can collide
    wide = zpm.plan(arm, seed=0, time_limit=10.0, attempts=1)
    assert wide.solved
    assert all(float(wide.params[name]) > float(amid_obstacles[name]) > 0.0 for name in derived)
    # The planning guide states both reaches; it goes stale with them.
    guide = " ".join((Path(__file__).parents[2] / "docs/guide/planning.md").read_text().split())
    for params, where in ((amid_obstacles, "amid obstacles"), (wide.params, "where the valid shapes are convex")):
        stated = f"{float(params['connect_radius']):.1f} rad and {float(params['connect_gap']):g} {where}"
        assert stated in guide, stated
    # The reaches reported are the reaches used: given explicitly, they plan the same path; other values are kept.
    again = zpm.plan(arm, seed=0, time_limit=10.0, attempts=1, **{name: float(wide.params[name]) for name in derived})
    np.testing.assert_array_equal(again.path, wide.path)
    narrow = zpm.plan(arm, seed=0, time_limit=0.05, attempts=1, connect_radius=0.3, connect_gap=0.05)
    assert (float(narrow.params["connect_radius"]), float(narrow.params["connect_gap"])) == (0.3, 0.05)


def test_result_records_parameters(scene3, plans):
    result = plans["zpm-rrt"][0]
    assert {"dt", "vertex_spacing", "goal_bias", "alpha", "connection", "connect_radius",
            "connect_gap", "bridge_radius", "smoothing_passes"} <= set(result.params)
    assert float(result.params["alpha"]) == 0.5 and result.params["connection"] == "exact"
    assert result.planning_time > 0 and result.tree_size > 1 and result.attempts >= 1


@pytest.mark.parametrize(
    "change, kwargs, name",
    [
        (dict(goal=np.full(12, 2.5)), {}, "goal"),
        (dict(goal=np.zeros(11)), {}, "goal"),
        (dict(goal=np.full(12, np.nan)), {}, "goal"),
        (dict(starts=np.zeros((0, 12))), {}, "starts"),
        (dict(starts=np.zeros((3, 11))), {}, "starts"),
        ({}, dict(planner="prm"), "planner"),
        ({}, dict(time_limit=0.0), "time_limit"),
        ({}, dict(time_limit=float("nan")), "time_limit"),
        ({}, dict(attempts=0), "attempts"),
        ({}, dict(seed=-1), "seed"),
        ({}, dict(step=0.1), "step"),
        ({}, dict(dt=-0.1), "dt"),
        ({}, dict(goal_bias=1.5), "goal_bias"),
        ({}, dict(start_bias=0.5), "start_bias"),
        ({}, dict(smoothing_passes=1.5), "smoothing_passes"),
        ({}, dict(connection="straight"), "connection"),
        ({}, dict(alpha=[0.5]), "alpha"),
    ],
)
def test_bad_input_raises_before_planning(scene3, change, kwargs, name):
    with pytest.raises((ValueError, TypeError), match=name):
        zpm.plan(scene3.replace(**change), **kwargs)


def test_goal_in_collision_and_all_colliding_starts(scene3):
    blocked_goal = scene3.replace(obstacles=np.vstack([scene3.obstacles, [[0.0, 0.3, 0.05]]]))
    assert not blocked_goal.world.is_valid(scene3.goal)
    with pytest.raises(ValueError, match="goal"):
        zpm.plan(blocked_goal)
    folded = np.zeros((2, 12))
    folded[:, 5] = folded[:, 6] = 1.99  # links fold onto each other
    with pytest.raises(ValueError, match="starts"):
        zpm.plan(scene3.replace(starts=folded))


def test_every_declared_parameter_says_what_it_means():
    # The core owns each parameter's default, range and meaning; one declared without a meaning fails here.
    for planner in zpm.PLANNERS:
        declared = zpm.planner_parameters(planner)
        assert declared and all(p.description.strip() for p in declared.values()), planner
    assert "connect_gap" in zpm.plan.__doc__ and zpm.planner_parameters()["connect_gap"].description in zpm.plan.__doc__
