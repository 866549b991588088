"""ZPM-RRT* through zpm.plan: an exact path checked by an independent integrator, its cost history, bad input."""

import numpy as np
import pytest

import zpm
import oracle
from zpm.scenarios import emplacement


@pytest.fixture(scope="module")
def scene1():
    return emplacement(1)


@pytest.fixture(scope="module")
def star(scene1):
    # Anytime: it plans for the whole limit. Seed 8 first solves emplacement-1 in about 0.3 s (Release).
    return zpm.plan(scene1, planner="zpm-rrt*", seed=8, time_limit=3.0, attempts=1)


def test_plans_an_exact_path_whose_base_does_not_move(scene1, star):
    assert star.solved, star.message
    assert star.exact and star.zpm_entry == 0
    np.testing.assert_array_equal(star.path[0], scene1.starts[star.start_index])
    np.testing.assert_array_equal(star.path[-1], scene1.goal)
    # The oracle's resistive-force P and scipy's DOP853, not zpm's map or integrator.
    model = scene1.model
    poses = oracle.world_frame_poses(lambda t: oracle.viscous_p(t, model.base_link, model.link_length, model.drag_ratio),
                                     star.path, rtol=1e-11)
    assert np.abs(poses).max() < 1e-7


def test_cost_history_falls_and_ends_at_the_returned_arc(star):
    history = star.cost_history
    assert history.ndim == 2 and history.shape[1] == 2 and len(history) >= 1
    assert np.all(np.diff(history[:, 0]) >= 0) and np.all(np.diff(history[:, 1]) < 0)
    assert 0 < history[-1, 0] <= star.planning_time
    arc = np.linalg.norm(np.diff(star.path, axis=0), axis=1).sum()
    assert history[-1, 1] == pytest.approx(arc, rel=1e-9)
    assert star.params["rewire_attempts"] == zpm.planner_parameters("zpm-rrt*")["rewire_attempts"].default


def test_other_planners_have_no_cost_history(scene1):
    hop = zpm.plan(scene1, connection="hop", seed=1, time_limit=5.0)
    assert hop.solved and hop.cost_history.shape == (0, 2)


@pytest.mark.parametrize("params, name", [
    ({"connection": "hop"}, "connection"),  # every edge of ZPM-RRT* is exact
    ({"alpha": 0.4}, "alpha"),
    ({"smoothing_passes": 11}, "smoothing_passes"),
    ({"rewire_factor": 0.0}, "rewire_factor"),
    ({"rewire_attempts": -1}, "rewire_attempts"),
    ({"rewire_attempts": 2.5}, "rewire_attempts"),
    ({"optimization_iterations": -1}, "optimization_iterations"),
    ({"optimization_iterations": 10001}, "optimization_iterations"),
])
def test_bad_parameters_are_named(scene1, params, name):
    with pytest.raises(ValueError, match=name):
        zpm.plan(scene1, planner="zpm-rrt*", time_limit=0.1, **params)
