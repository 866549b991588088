"""A FreeFloatingRobot answers the planar models' ZPM queries; checked against Pinocchio's P and numpy's SVD."""

import numpy as np
import pytest

import zpm
from pinocchio_oracle import CentroidalMap


@pytest.fixture(scope="module")
def arm():
    # Attitude held (rows wx, wy, wz), as the free-floating scenes hold it.
    return zpm.spatial.robots.rod_chain(7, link_length=0.15, base_mass=5.0, components=("wx", "wy", "wz"))


def test_zpm_basis_spans_the_null_space_of_pinocchios_rows(arm, rng):
    oracle = CentroidalMap(arm)
    for q in rng.uniform(-1.5, 1.5, (5, arm.n_joints)):
        rows = oracle(q)[3:]                       # the attitude rows, by Pinocchio
        basis = arm.zpm_basis(q)
        assert basis.shape == (arm.n_joints, arm.n_joints - 3) and arm.zpm_rank(q) == 3
        np.testing.assert_allclose(basis.T @ basis, np.eye(basis.shape[1]), atol=1e-12)
        assert np.abs(rows @ basis).max() < 1e-9 * np.abs(rows).max()


def test_projection_is_the_orthogonal_one_onto_that_null_space(arm, rng):
    oracle = CentroidalMap(arm)
    q, delta = rng.uniform(-1.5, 1.5, arm.n_joints), rng.standard_normal(arm.n_joints)
    _, s, vt = np.linalg.svd(oracle(q)[3:])       # numpy's null space of Pinocchio's rows
    null = vt[len(s):].T
    np.testing.assert_allclose(arm.project_onto_zpm(q, delta), null @ (null.T @ delta), atol=1e-9)


def test_batched_map_equals_one_shape_at_a_time(arm, rng):
    shapes = rng.uniform(-1.5, 1.5, (4, arm.n_joints))
    batch = arm.perturbation_map(shapes)
    assert batch.shape == (4, 6, arm.n_joints)
    for k, q in enumerate(shapes):
        np.testing.assert_array_equal(batch[k], arm.perturbation_map(q))


def test_a_regular_shape_is_not_isolated_and_bad_shapes_are_refused(arm):
    assert not arm.isolated_on_zpm(np.full(arm.n_joints, 0.4))
    with pytest.raises(ValueError, match="theta"):
        arm.zpm_basis(np.zeros(arm.n_joints + 1))
    with pytest.raises(ValueError, match="q"):
        arm.perturbation_map(np.zeros((2, arm.n_joints + 1)))
    with pytest.raises(ValueError, match="rank_tolerance"):
        arm.project_onto_zpm(np.zeros(arm.n_joints), np.ones(arm.n_joints), rank_tolerance=2.0)
