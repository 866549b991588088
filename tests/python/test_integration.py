"""Base reconstruction against an independent ODE solver, its order and geometric phase."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import zpm
from oracle import world_frame_poses


def u_shape(n_links=13, left=3, right=9):
    theta = np.zeros(n_links - 1)
    theta[left] = theta[right] = np.pi / 2
    return theta


def test_matches_a_world_frame_ode_solver():
    model = zpm.ViscousChain(13)
    a, b = u_shape(), 0.4 * np.sin(np.arange(12.0))
    start = np.array([0.3, -0.2, 0.5])
    poses = zpm.integrate_base(model, [a, b], base_pose=start, max_step=1e-3)

    def rhs(t, state):
        theta = a + t * (b - a)
        xi = model.perturbation_map(theta) @ (b - a)
        c, s = np.cos(state[2]), np.sin(state[2])
        return [c * xi[0] - s * xi[1], s * xi[0] + c * xi[1], xi[2]]

    solution = solve_ivp(rhs, (0, 1), start, method="DOP853", rtol=1e-12, atol=1e-13)
    np.testing.assert_allclose(poses[0], start)
    np.testing.assert_allclose(poses[-1], solution.y[:, -1], atol=1e-10)


def test_convergence_is_fourth_order():
    # Converging to the independent solver's answer: a self-convergence test would also pass for an
    # integrator converging, at fourth order, to a wrong pose.
    model = zpm.ViscousChain(13)
    path = np.array([u_shape(), 0.3 * np.ones(12), -0.5 * np.cos(np.arange(12.0))])
    reference = world_frame_poses(model.perturbation_map, path, rtol=1e-13)[-1]
    steps = [0.8, 0.4, 0.2]
    errors = [np.linalg.norm(zpm.integrate_base(model, path, max_step=h)[-1] - reference) for h in steps]
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert np.all(orders > 3.5), (errors, orders)


def test_out_and_back_returns_the_base():
    model = zpm.ViscousChain(13)
    a, b = u_shape(), 0.7 * np.sin(np.arange(12.0))
    poses = zpm.integrate_base(model, [a, b, a], max_step=0.05)
    assert np.linalg.norm(poses[1]) > 1e-2  # it did move on the way
    np.testing.assert_allclose(poses[-1], 0.0, atol=1e-12)


def test_closed_loop_on_three_link_swimmer_makes_net_motion():
    # Purcell's swimmer: a loop in the 2-d shape space encloses curvature of the
    # connection, so the base is displaced; running it backwards undoes the first
    # order of that displacement.
    model = zpm.ViscousChain(3, base_link=1)
    square = 0.6 * np.array([[1, 1], [-1, 1], [-1, -1], [1, -1], [1, 1]], dtype=float)
    forward = zpm.integrate_base(model, square, max_step=0.01)[-1]
    backward = zpm.integrate_base(model, square[::-1], max_step=0.01)[-1]
    assert abs(forward[0]) > 1e-3
    assert abs(forward[0] + backward[0]) < 0.05 * abs(forward[0])


def test_default_step_is_stated_and_used():
    model = zpm.ViscousChain(5)
    path = [np.zeros(4), np.ones(4)]
    np.testing.assert_array_equal(
        zpm.integrate_base(model, path), zpm.integrate_base(model, path, max_step=zpm.DEFAULT_MAX_STEP)
    )


def test_the_core_refuses_paths_too_long_for_the_substep_planar_and_spatial():
    # 1e8 substeps would integrate for hours: refused before integrating, for both kinds of robot.
    chain = zpm.ViscousChain(5)
    far = np.array([np.zeros(4), np.full(4, 1e3)])
    with pytest.raises(ValueError, match="too long for max_step"):
        zpm.integrate_base(chain, far, max_step=1e-5)
    arm = zpm.spatial.robots.rod_chain(4)
    with pytest.raises(ValueError, match="too long for max_step"):
        zpm.integrate_base(arm, far, max_step=1e-5)
