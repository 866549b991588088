"""Kinematics and perturbation maps against independent derivations."""

import numpy as np
import pytest

import zpm
import oracle

LINK_COUNTS = [3, 5, 13, 25]


def random_shapes(rng, n, count=20, spread=1.2):
    return rng.uniform(-spread, spread, size=(count, n))


def test_golden_reference_values(golden):
    for case in golden["cases"]:
        kw = dict(n_links=case["n_links"], base_link=case["base_link"], link_length=case["link_length"])
        theta = case["theta"]
        viscous2, viscous10 = zpm.ViscousChain(drag_ratio=2.0, **kw), zpm.ViscousChain(**kw)
        floating = zpm.FreeFloatingChain(**kw)
        np.testing.assert_allclose(viscous2.link_poses(theta), case["link_poses"], atol=1e-12)
        np.testing.assert_allclose(viscous2.hand_positions(theta), case["hand_positions"], atol=1e-12)
        np.testing.assert_allclose(viscous2.perturbation_map(theta), case["viscous_P_k2"], atol=1e-9)
        np.testing.assert_allclose(viscous10.perturbation_map(theta), case["viscous_P_k10"], atol=1e-9)
        np.testing.assert_allclose(floating.perturbation_map(theta), case["free_floating_P_m1"], atol=1e-9)


def test_defaults_are_the_papers_swimmer():
    model = zpm.ViscousChain()
    assert (model.n_links, model.n_joints, model.base_link) == (13, 12, 6)
    assert model.link_length == pytest.approx(1 / 13)
    assert model.drag_ratio == 10.0


@pytest.mark.parametrize("n_links", LINK_COUNTS)
@pytest.mark.parametrize("drag_ratio", [2.0, 10.0])
def test_viscous_map_matches_resistive_force_integration(rng, n_links, drag_ratio):
    for base_link in {0, (n_links - 1) // 2, n_links - 1}:
        model = zpm.ViscousChain(n_links, base_link=base_link, drag_ratio=drag_ratio)
        for theta in random_shapes(rng, model.n_joints):
            expected = oracle.viscous_p(theta, base_link, model.link_length, drag_ratio)
            np.testing.assert_allclose(model.perturbation_map(theta), expected, atol=1e-9, rtol=0)


@pytest.mark.parametrize("n_links", LINK_COUNTS)
def test_free_floating_map_matches_point_mass_momentum(rng, n_links):
    for base_link in {0, (n_links - 1) // 2}:
        for masses in [dict(), dict(link_mass=2.5, base_mass=7.0, base_inertia=0.3)]:
            model = zpm.FreeFloatingChain(n_links, base_link=base_link, link_length=0.3, **masses)
            for theta in random_shapes(rng, model.n_joints, count=10):
                expected = oracle.free_floating_p(theta, base_link, 0.3, **masses)
                np.testing.assert_allclose(model.perturbation_map(theta), expected, atol=1e-9, rtol=0)


def test_scaling_all_masses_leaves_p_unchanged(rng):
    theta = rng.uniform(-1, 1, 8)
    light = zpm.FreeFloatingChain(9, link_mass=1.0, base_mass=3.0, base_inertia=0.2)
    heavy = zpm.FreeFloatingChain(9, link_mass=40.0, base_mass=120.0, base_inertia=8.0)
    np.testing.assert_allclose(light.perturbation_map(theta), heavy.perturbation_map(theta), atol=1e-13)
    heavier_base = zpm.FreeFloatingChain(9, link_mass=1.0, base_mass=30.0, base_inertia=2.0)
    assert np.abs(light.perturbation_map(theta) - heavier_base.perturbation_map(theta)).max() > 1e-3


@pytest.mark.parametrize("model", [zpm.ViscousChain(13), zpm.FreeFloatingChain(8, base_link=2)])
def test_mirror_shape_reflects_the_map(rng, model):
    # Reflecting the plane about the base x-axis maps theta to -theta and the base
    # velocity (v_x, v_y, omega) to (v_x, -v_y, -omega): P(-theta) = diag(-1, 1, 1) P(theta).
    for theta in random_shapes(rng, model.n_joints, count=5):
        np.testing.assert_allclose(
            model.perturbation_map(-theta), np.diag([-1.0, 1.0, 1.0]) @ model.perturbation_map(theta), atol=1e-13
        )


@pytest.mark.parametrize("n_links", [4, 13])
def test_derivative_matches_complex_step_of_the_oracle(rng, n_links):
    model = zpm.ViscousChain(n_links)
    for theta in random_shapes(rng, model.n_joints, count=3):
        expected = oracle.complex_step_derivative(
            lambda t: oracle.viscous_p(t, model.base_link, model.link_length, 10.0), theta
        )
        np.testing.assert_allclose(model.perturbation_map_derivative(theta), expected, atol=1e-11, rtol=0)


def test_hand_jacobian_matches_finite_differences(rng):
    model = zpm.ViscousChain(7, base_link=2)
    theta = rng.uniform(-1, 1, model.n_joints)
    h = 1e-6
    columns = []
    for e in np.eye(model.n_joints):
        diff = model.hand_positions(theta + h * e) - model.hand_positions(theta - h * e)
        columns.append(diff.reshape(4) / (2 * h))
    np.testing.assert_allclose(model.hand_jacobian(theta), np.array(columns).T, atol=1e-8)


def test_links_keep_their_length_and_hands_are_ends(rng):
    model = zpm.ViscousChain(6, base_link=4, link_length=0.7)
    theta = rng.uniform(-2, 2, model.n_joints)
    joints, ends, angles = oracle.joint_points(theta, model.base_link, model.link_length)
    poses = model.link_poses(theta)
    np.testing.assert_allclose(poses[:, :2], 0.5 * (ends[:-1] + ends[1:]), atol=1e-13)
    np.testing.assert_allclose(poses[:, 2], angles, atol=1e-13)
    np.testing.assert_allclose(model.hand_positions(theta), ends[[0, -1]], atol=1e-13)
    np.testing.assert_allclose(np.linalg.norm(np.diff(ends, axis=0), axis=1), 0.7, atol=1e-13)


def test_custom_chain_calls_the_users_map(rng):
    reference = zpm.ViscousChain(6, base_link=1)
    calls = []

    def user_map(theta):
        calls.append(theta)
        return reference.perturbation_map(theta)

    custom = zpm.CustomChain(6, user_map, base_link=1)
    theta = rng.uniform(-1, 1, 5)
    np.testing.assert_array_equal(custom.perturbation_map(theta), reference.perturbation_map(theta))
    np.testing.assert_allclose(custom.zpm_basis(theta).T @ reference.zpm_basis(theta) @ reference.zpm_basis(theta).T,
                               custom.zpm_basis(theta).T, atol=1e-10)
    np.testing.assert_allclose(
        zpm.integrate_base(custom, [theta, -theta]), zpm.integrate_base(reference, [theta, -theta]), atol=1e-14
    )
    assert calls and isinstance(calls[0], np.ndarray)


@pytest.mark.parametrize("n_links", [5, 13])
def test_batched_map_matches_resistive_force_integration_per_row(rng, n_links):
    model = zpm.ViscousChain(n_links)
    thetas = random_shapes(rng, model.n_joints, count=7)
    batch = model.perturbation_map(thetas)
    assert batch.shape == (7, 3, model.n_joints)
    for theta, p in zip(thetas, batch):
        np.testing.assert_allclose(p, oracle.viscous_p(theta, model.base_link, model.link_length, 10.0), atol=1e-9)
    assert model.perturbation_map(np.zeros((0, model.n_joints))).shape == (0, 3, model.n_joints)
    with pytest.raises(ValueError, match="theta"):
        model.perturbation_map(np.zeros((3, model.n_joints + 1)))
    with pytest.raises(ValueError, match="theta"):
        model.perturbation_map(np.zeros((2, 2, model.n_joints)))


def test_custom_map_may_evaluate_another_model_inside_its_callback(rng):
    # The core keeps per-thread scratch between calls; a callback that calls
    # into the core again (here a model of another size) must not clobber it.
    inner = zpm.ViscousChain(13)
    custom = zpm.CustomChain(5, lambda theta: inner.perturbation_map(np.resize(theta, 12))[:, :4])
    thetas = random_shapes(rng, 4, count=3)
    expected = [oracle.viscous_p(np.resize(t, 12), inner.base_link, inner.link_length, 10.0)[:, :4] for t in thetas]
    np.testing.assert_allclose(custom.perturbation_map(thetas), expected, atol=1e-9)
    np.testing.assert_allclose(custom.perturbation_map(thetas[0]), expected[0], atol=1e-9)


def test_models_worlds_and_scenarios_are_immutable():
    scene = zpm.scenarios.emplacement(3)
    for obj, name, value in [
        (scene.model, "drag_ratio", 2.0), (scene.model, "components", ("psi",)), (scene.model, "_core", None),
        (scene.world, "obstacles", np.zeros((0, 3))), (scene.world, "link_radius", 0.0),
        (scene, "goal", np.zeros(12)), (scene, "name", "other"), (zpm.FreeFloatingChain(5), "link_mass", 2.0),
    ]:
        with pytest.raises(AttributeError):
            setattr(obj, name, value)
    for array in (scene.goal, scene.starts, scene.targets, scene.obstacles, scene.joint_limits, scene.base_pose):
        with pytest.raises(ValueError):
            array[...] = 0.0
    # The scenario's parts are the core's own, read back: the world checks the scenario's obstacles.
    assert scene.model.drag_ratio == 10.0 and scene.world.model is scene.model
    moved = scene.replace(obstacles=np.zeros((0, 3)))
    assert moved.obstacles.shape == (0, 3) and scene.obstacles.shape == (3, 3)


def test_free_floating_parameters_are_read_back_from_the_core():
    model = zpm.FreeFloatingChain(7, link_mass=2.0, base_mass=5.0, base_inertia=0.3)
    assert (model.link_mass, model.base_mass, model.base_inertia) == (2.0, 5.0, 0.3)
    default = zpm.FreeFloatingChain(7, link_mass=2.0)
    assert default.base_mass == 2.0 and default.base_inertia == pytest.approx(2.0 / 49 / 12)
