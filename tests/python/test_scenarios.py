"""The emplacement scenarios are what their data file says."""

import numpy as np
import pytest

import oracle
import zpm
from zpm.scenarios import emplacement, u_shapes


def test_u_shapes_fold_both_arms_towards_plus_y():
    shapes = u_shapes(13, 6)
    assert shapes.shape == (36, 12)
    model = zpm.ViscousChain()
    for theta in shapes:
        assert sorted(np.flatnonzero(theta)) and np.allclose(theta[theta != 0], np.pi / 2)
        left, right = np.flatnonzero(theta)
        assert left < 6 <= right
        hands = model.hand_positions(theta)
        assert np.all(hands[:, 1] > 0.05)  # both hands lifted to +y: a U, not a Z


@pytest.mark.parametrize("k, free, blocked", [(1, 30, 24), (2, 24, 24), (3, 24, 24)])
def test_layouts_block_the_straight_joint_path(k, free, blocked):
    scene = emplacement(k)
    assert scene.obstacles.shape == (k, 3) and scene.starts.shape == (free, 12)
    assert np.all([scene.world.is_valid(s) for s in scene.starts])
    assert scene.world.clearance(scene.goal) > 0.03
    np.testing.assert_allclose(scene.targets, scene.model.hand_positions(scene.goal))
    assert sum(not scene.world.is_motion_valid(s, scene.goal) for s in scene.starts) >= blocked
    if k > 1:
        np.testing.assert_array_equal(scene.obstacles[:-1], emplacement(k - 1).obstacles)


def test_the_papers_swimmer():
    model = emplacement(1).model
    assert (model.n_links, model.base_link, model.drag_ratio) == (13, 6, 10.0)


@pytest.mark.parametrize("bad", [0, 4, "3", 2.0, True])
def test_unknown_layouts(bad):
    with pytest.raises(ValueError, match="n_obstacles"):
        emplacement(bad)


def _link_ends(scene):
    """The oracle's link end points, hands first and last (cumulative angle sums)."""
    return oracle.joint_points(scene.goal, scene.model.base_link, scene.model.link_length)[1]


@pytest.mark.parametrize("n_links, n_obstacles, model", [(7, 0, "viscous"), (13, 4, "viscous"), (25, 6, "free-floating"),
                                                         (51, 2, "viscous")])
def test_random_scenes_are_valid_reproducible_and_reach_their_targets(n_links, n_obstacles, model):
    for seed in range(3):
        scene = zpm.scenarios.random_scene(n_links, n_obstacles, seed, model=model)
        again = zpm.scenarios.random_scene(n_links, n_obstacles, seed, model=model)
        for field in ("goal", "starts", "obstacles", "targets"):
            np.testing.assert_array_equal(getattr(scene, field), getattr(again, field))
        assert isinstance(scene.model, zpm.ViscousChain if model == "viscous" else zpm.FreeFloatingChain)
        assert scene.model.n_links == n_links and scene.obstacles.shape == (n_obstacles, 3)
        # Valid by an independent check: the oracle's sampled collision test, and hands from its joint points.
        def free(shape):  # a path standing still at shape
            return oracle.path_collision_free(scene.model, scene.obstacles, scene.link_radius, scene.joint_limits,
                                              np.vstack([shape, shape]), substeps=0)
        # The oracle is slow (pure Python over link pairs): the goal and three starts; the core checks them all.
        picks = scene.starts[[0, len(scene.starts) // 2, -1]]
        assert free(scene.goal) and all(free(s) for s in picks)
        assert all(scene.world.is_valid(s) for s in scene.starts)
        ends = _link_ends(scene)
        np.testing.assert_allclose(ends[[0, -1]], scene.targets, atol=1e-8)
        if n_obstacles:
            gaps = [oracle.point_segment_distance(c[:2], a, b) - c[2] - scene.link_radius
                    for c in scene.obstacles for a, b in zip(ends[:-1], ends[1:])]
            assert min(gaps) >= 0.03 - 1e-9
    other = zpm.scenarios.random_scene(n_links, n_obstacles, 99, model=model)
    assert not np.array_equal(other.goal, scene.goal)


@pytest.mark.parametrize("kwargs, name", [
    (dict(n_links=4, n_obstacles=0, seed=0), "n_links"),
    (dict(n_links=13.0, n_obstacles=0, seed=0), "n_links"),
    (dict(n_links=13, n_obstacles=-1, seed=0), "n_obstacles"),
    (dict(n_links=13, n_obstacles=2, seed=-3), "seed"),
    (dict(n_links=13, n_obstacles=2, seed=0, model="rigid"), "model"),
    (dict(n_links=13, n_obstacles=2, seed=0, obstacle_radius=(0.09, 0.04)), "obstacle_radius"),
    (dict(n_links=13, n_obstacles=2, seed=0, obstacle_radius=0.05), "obstacle_radius"),
    (dict(n_links=13, n_obstacles=2, seed=0, clearance=0.0), "clearance"),
    (dict(n_links=13, n_obstacles=50, seed=0, obstacle_radius=(0.3, 0.4), max_tries=3), "no valid scene"),
])
def test_random_scene_refuses_bad_arguments(kwargs, name):
    with pytest.raises((ValueError, TypeError), match=name):
        zpm.scenarios.random_scene(**kwargs)
