"""Displacement measures and the regulation at ZPM entry."""

import numpy as np

import zpm
from zpm.metrics import _regulate, execute, hand_error


def test_regulation_restores_the_start_pose_at_entry():
    base = np.array([[0.1, 0.2, 0.3], [0.5, -0.1, 1.0], [0.7, 0.0, 1.4]])
    regulated = _regulate(base, 1)
    np.testing.assert_allclose(regulated[:2], [[0.1, 0.2, 0.3], [0.1, 0.2, 0.3]])
    # The motion after entry, seen from the base, is unchanged.
    def relative(a, b):
        c, s = np.cos(a[2]), np.sin(a[2])
        d = b[:2] - a[:2]
        return np.array([c * d[0] + s * d[1], -s * d[0] + c * d[1], b[2] - a[2]])
    np.testing.assert_allclose(relative(regulated[1], regulated[2]), relative(base[1], base[2]), atol=1e-15)
    np.testing.assert_array_equal(_regulate(base, 0), base)


def test_execution_of_a_straight_path():
    model = zpm.ViscousChain()
    a = np.zeros(12)
    a[[3, 9]] = np.pi / 2
    path = np.array([a, a + 0.3, a + 0.6])
    e = execute(model, path)
    np.testing.assert_allclose(e.fraction, [0, 0.5, 1])
    np.testing.assert_allclose(e.displacement, np.hypot(*(e.base[:, :2] - e.base[0, :2]).T))  # body length 1
    assert e.final_drift[0] > 0
    goal_hands = model.hand_positions(path[-1])
    still = execute(zpm.ViscousChain(), np.array([path[-1], path[-1]]))
    assert hand_error(model, still, goal_hands) == 0.0
