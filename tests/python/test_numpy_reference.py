"""The compiled core agrees with the pure-numpy reference (zpm.numpy_reference) to 1e-10."""

import numpy as np
import pytest

import zpm
from zpm import numpy_reference as reference


@pytest.mark.parametrize("n_links", [5, 13, 25, 51])
def test_perturbation_map_and_step_agree(rng, n_links):
    model = zpm.ViscousChain(n_links)
    for theta in rng.uniform(-1.0, 1.0, size=(5, n_links - 1)) * 13 / n_links:
        expected = reference.perturbation_map(theta, model.base_link, model.link_length)
        np.testing.assert_allclose(model.perturbation_map(theta), expected, atol=1e-10, rtol=0)
        target = theta + rng.normal(size=theta.size)
        step = reference.zpm_step(theta, target, model.base_link, model.link_length, 0.01) - theta
        projected = model.project_onto_zpm(theta, target - theta)
        np.testing.assert_allclose(0.01 * projected / np.linalg.norm(projected), step, atol=1e-10, rtol=0)
