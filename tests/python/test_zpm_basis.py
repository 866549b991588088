"""The zero-perturbation manifold: null space, projector, rank, components."""

import numpy as np
import pytest

import zpm


@pytest.mark.parametrize(
    "model", [zpm.ViscousChain(13), zpm.ViscousChain(5, drag_ratio=2.0), zpm.FreeFloatingChain(25, base_link=3)]
)
def test_basis_is_an_orthonormal_null_space(rng, model):
    for theta in rng.uniform(-1.5, 1.5, size=(10, model.n_joints)):
        p = model.perturbation_map(theta)
        basis = model.zpm_basis(theta)
        assert basis.shape == (model.n_joints, model.n_joints - 3)
        assert model.zpm_rank(theta) == 3
        np.testing.assert_allclose(p @ basis, 0.0, atol=1e-12)
        np.testing.assert_allclose(basis.T @ basis, np.eye(basis.shape[1]), atol=1e-12)


def test_projector_agrees_with_svd_basis(rng):
    model = zpm.ViscousChain(13)
    for theta in rng.uniform(-1.5, 1.5, size=(20, 12)):
        delta = rng.normal(size=12)
        basis = model.zpm_basis(theta)
        np.testing.assert_allclose(model.project_onto_zpm(theta, delta), basis @ (basis.T @ delta), atol=1e-11)


def test_small_chains_have_an_empty_zpm(rng):
    for n_links in (2, 3, 4):
        model = zpm.ViscousChain(n_links)
        theta = rng.uniform(0.3, 1.0, model.n_joints)
        assert model.zpm_basis(theta).shape == (model.n_joints, 0)
        np.testing.assert_allclose(model.project_onto_zpm(theta, np.ones(model.n_joints)), 0.0, atol=1e-12)


def test_straight_chain_loses_rank_and_the_basis_says_so():
    # At the straight shape no joint motion pushes the base along its axis: the
    # x row of P vanishes, the rank drops to 2 and the ZPM grows by one.
    model = zpm.ViscousChain(13)
    theta = np.zeros(12)
    np.testing.assert_allclose(model.perturbation_map(theta)[0], 0.0, atol=1e-15)
    assert model.zpm_rank(theta) == 2
    basis = model.zpm_basis(theta)
    assert basis.shape == (12, 10)
    np.testing.assert_allclose(model.perturbation_map(theta) @ basis, 0.0, atol=1e-12)
    delta = np.linspace(-1, 1, 12)
    projected = model.project_onto_zpm(theta, delta)
    assert np.all(np.isfinite(projected))
    np.testing.assert_allclose(projected, basis @ (basis.T @ delta), atol=1e-12)


def test_near_singular_shapes_give_finite_consistent_projections():
    model = zpm.ViscousChain(13)
    direction = np.linspace(-1, 1, 12)
    for scale in [1e-2, 1e-4, 1e-6, 1e-8, 1e-10]:
        theta = scale * direction
        basis = model.zpm_basis(theta)
        assert np.all(np.isfinite(basis))
        np.testing.assert_allclose(model.perturbation_map(theta) @ basis, 0.0, atol=1e-9)
        delta = np.cos(np.arange(12.0))
        projected = model.project_onto_zpm(theta, delta)
        np.testing.assert_allclose(projected, basis @ (basis.T @ delta), atol=1e-8)


def test_orientation_only_components(rng):
    model = zpm.FreeFloatingChain(7, components=("psi",))
    assert model.components == ("psi",)
    theta = rng.uniform(-1, 1, 6)
    basis = model.zpm_basis(theta)
    assert basis.shape == (6, 5)
    np.testing.assert_allclose(model.perturbation_map(theta)[2] @ basis, 0.0, atol=1e-12)
    assert np.abs(model.perturbation_map(theta)[:2] @ basis).max() > 1e-4  # translation is free to move
    xy = zpm.FreeFloatingChain(7, components=["y", "x"])
    assert xy.components == ("x", "y") and xy.zpm_basis(theta).shape == (6, 4)


def test_isolated_points_of_the_zpm_are_told_apart_and_refused_by_exact_planning():
    # Folded at both ends of its base link (link 6), the swimmer is singular and
    # no zero-perturbation motion leaves it (tests/cpp/test_zpm_singularity.cpp
    # shows why by integrating the base); motions do leave the straight shape.
    scene = zpm.scenarios.obstacle_free()
    model = scene.model
    folded = np.zeros(12)
    folded[[5, 6]] = np.pi / 2
    assert model.zpm_rank(folded) == 2 and model.isolated_on_zpm(folded)
    assert model.zpm_rank(np.zeros(12)) == 2 and not model.isolated_on_zpm(np.zeros(12))
    assert not model.isolated_on_zpm(scene.goal)
    with pytest.raises(ValueError, match="theta"):
        model.isolated_on_zpm(np.zeros(11))
    result = zpm.plan(scene.replace(starts=folded[None]), connection="exact", time_limit=30.0, attempts=3)
    assert not result.solved and result.attempts == 1  # a refusal is not retried
    assert result.message.startswith("refused") and "reachable on the ZPM" in result.message
