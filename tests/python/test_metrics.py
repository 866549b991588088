"""Executing a path: the simulated base and its displacement measures."""

import numpy as np

import zpm
from zpm.planar.metrics import base_motion
from zpm.experiments.protocol import hand_error

from oracle import viscous_p, world_frame_poses


def test_execution_of_a_straight_path():
    model = zpm.ViscousChain()
    a = np.zeros(12)
    a[[3, 9]] = np.pi / 2
    path = np.array([a, a + 0.3, a + 0.6])
    e = base_motion(model, path)
    np.testing.assert_allclose(e.fraction, [0, 0.5, 1])
    # Against the oracle: P by quadrature, the world-frame ODE by DOP853 (body length 1).
    reference = world_frame_poses(lambda t: viscous_p(t, model.base_link, model.link_length, 10.0), path)
    np.testing.assert_allclose(e.base, reference, atol=1e-9)
    np.testing.assert_allclose(e.displacement, np.hypot(*reference[:, :2].T), atol=1e-9)
    assert np.hypot(*reference[-1, :2]) > 1e-3 and e.final_drift[0] > 0
    goal_hands = model.hand_positions(path[-1])
    assert hand_error(model, path[-1], np.zeros(3), goal_hands) == 0.0
    # A base moved by 0.1 along x moves both hands by 0.1.
    assert abs(hand_error(model, path[-1], np.array([0.1, 0.0, 0.0]), goal_hands) - 0.1) < 1e-12
