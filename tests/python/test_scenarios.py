"""The emplacement scenarios are what their data file says."""

import numpy as np
import pytest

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
