"""Bad input raises ValueError or TypeError naming the argument."""

import numpy as np
import pytest

import zpm


@pytest.mark.parametrize(
    "build, name",
    [
        (lambda: zpm.ViscousChain(1), "n_links"),
        (lambda: zpm.ViscousChain(2.5), "n_links"),
        (lambda: zpm.ViscousChain(5, base_link=5), "base_link"),
        (lambda: zpm.ViscousChain(5, base_link=-1), "base_link"),
        (lambda: zpm.ViscousChain(5, link_length=0.0), "link_length"),
        (lambda: zpm.ViscousChain(5, link_length=-1.0), "link_length"),
        (lambda: zpm.ViscousChain(5, drag_ratio=0.0), "drag_ratio"),
        (lambda: zpm.ViscousChain(5, drag_ratio=float("nan")), "drag_ratio"),
        (lambda: zpm.ViscousChain(5, components=("z",)), "components"),
        (lambda: zpm.ViscousChain(5, components=()), "components"),
        (lambda: zpm.FreeFloatingChain(5, link_mass=-1.0), "link_mass"),
        (lambda: zpm.FreeFloatingChain(5, base_mass=0.0), "base_mass"),
        (lambda: zpm.FreeFloatingChain(5, base_inertia=float("inf")), "base_inertia"),
        (lambda: zpm.CustomChain(5, "not callable"), "perturbation_map"),
    ],
)
def test_bad_model_arguments(build, name):
    with pytest.raises((ValueError, TypeError), match=name):
        build()


@pytest.mark.parametrize("theta", [np.zeros(11), np.zeros(13), np.zeros((12, 1)), [np.nan] * 12, [np.inf] * 12, "abc"])
def test_bad_shapes(theta):
    model = zpm.ViscousChain(13)
    for method in (model.perturbation_map, model.zpm_basis, model.link_poses, model.hand_jacobian):
        with pytest.raises((ValueError, TypeError), match="theta"):
            method(theta)


def test_bad_integration_arguments():
    model = zpm.ViscousChain(5)
    with pytest.raises(ValueError, match="path"):
        zpm.integrate_base(model, np.zeros((3, 5)))
    with pytest.raises(ValueError, match="path"):
        zpm.integrate_base(model, np.zeros((0, 4)))
    with pytest.raises(ValueError, match="max_step"):
        zpm.integrate_base(model, np.zeros((2, 4)), max_step=0.0)
    with pytest.raises(ValueError, match="base_pose"):
        zpm.integrate_base(model, np.zeros((2, 4)), base_pose=(0, 0))
    with pytest.raises(TypeError, match="model"):
        zpm.integrate_base("swimmer", np.zeros((2, 4)))
    robot = zpm.spatial.robots.rod_chain(3)
    with pytest.raises(ValueError, match="base_pose"):
        zpm.integrate_base(robot, np.zeros((2, 3)), base_pose=2.0 * np.eye(4))  # not a rotation
    with pytest.raises(ValueError, match="base_pose"):
        zpm.integrate_base(robot, np.zeros((2, 3)), base_pose=np.eye(3))
    with pytest.raises(ValueError, match="path"):
        zpm.integrate_base(robot, np.full((2, 3), np.nan))


def test_bad_collision_arguments():
    model = zpm.ViscousChain(5)
    limits = np.tile([-2.0, 2.0], (4, 1))
    with pytest.raises(ValueError, match="obstacles"):
        zpm.CollisionWorld(model, [[0, 0, -0.1]], 0.01, limits)
    with pytest.raises(ValueError, match="obstacles"):
        zpm.CollisionWorld(model, [[0, 0]], 0.01, limits)
    with pytest.raises(ValueError, match="link_radius"):
        zpm.CollisionWorld(model, [], -0.01, limits)
    with pytest.raises(ValueError, match="joint_limits"):
        zpm.CollisionWorld(model, [], 0.01, limits[:3])
    with pytest.raises(ValueError, match="joint_limits"):
        zpm.CollisionWorld(model, [], 0.01, limits[:, ::-1])


def test_custom_map_returning_garbage_is_reported():
    bad_shape = zpm.CustomChain(5, lambda theta: np.zeros((2, 4)))
    with pytest.raises(ValueError, match="perturbation_map"):
        bad_shape.perturbation_map(np.zeros(4))
    bad_value = zpm.CustomChain(5, lambda theta: np.full((3, 4), np.nan))
    with pytest.raises(ValueError, match="perturbation_map"):
        bad_value.zpm_basis(np.zeros(4))
    raises = zpm.CustomChain(5, lambda theta: 1 / 0)
    with pytest.raises(ZeroDivisionError):
        zpm.integrate_base(raises, np.zeros((2, 4)))
