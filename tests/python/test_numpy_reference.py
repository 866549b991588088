"""The pure-numpy baseline the benchmark times the core against (zpm.experiments.paper.numpy_reference) computes the same
quantities: P against the oracle's resistive-force quadrature, and its ZPM step along the oracle P's null space.

It is the core's algorithm ported to numpy, so it is checked, not used as a reference: the core itself is
checked against the oracle in test_models.py.
"""

import numpy as np
import pytest

import oracle
from zpm.experiments import numpy_reference as baseline


@pytest.mark.parametrize("n_links", [5, 13, 25, 51])
def test_perturbation_map_and_step_match_the_oracle(rng, n_links):
    base, length = (n_links - 1) // 2, 1.0 / n_links
    for theta in rng.uniform(-1.0, 1.0, size=(5, n_links - 1)) * 13 / n_links:
        expected = oracle.viscous_p(theta, base, length, 10.0)
        np.testing.assert_allclose(baseline.perturbation_map(theta, base, length), expected, atol=1e-10, rtol=0)
        target = theta + rng.normal(size=theta.size)
        _, _, vt = np.linalg.svd(expected)
        null = vt[3:].T
        direction = null @ (null.T @ (target - theta))
        step = baseline.zpm_step(theta, target, base, length, 0.01) - theta
        np.testing.assert_allclose(step, 0.01 * direction / np.linalg.norm(direction), atol=1e-10, rtol=0)
