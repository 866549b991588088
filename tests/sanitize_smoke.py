"""A Python smoke run for the sanitizer build: every binding, valid and invalid input.

Run by `make sanitize` with the sanitized zpm._core and libasan preloaded.
"""


import numpy as np

import zpm
from zpm.experiments.paper import METHODS
from zpm.experiments.tracking import paper_task, track
from zpm.experiments.tvlqr import Tvlqr


def expect_error(function, *args, **kwargs):
    try:
        function(*args, **kwargs)
    except (ValueError, TypeError):
        return
    raise AssertionError(f"{function.__name__} accepted bad input")


def main():
    rng = np.random.default_rng(0)
    for model in (zpm.ViscousChain(), zpm.FreeFloatingChain(9, base_mass=3.0), zpm.ViscousChain(4, components=["psi"]),
                  zpm.CustomChain(6, lambda t: np.outer([1.0, 0.5, 0.2], np.cos(t)))):
        theta = rng.uniform(-1, 1, model.n_joints)
        model.perturbation_map(theta), model.perturbation_map_derivative(theta), model.zpm_basis(theta)
        model.project_onto_zpm(theta, np.ones(model.n_joints)), model.hand_jacobian(theta), model.link_poses(theta)
        zpm.integrate_base(model, [theta, -theta, theta], max_step=0.05)
        expect_error(model.perturbation_map, np.full(model.n_joints, np.nan))
        expect_error(model.zpm_basis, np.zeros(model.n_joints + 1))
    expect_error(zpm.ViscousChain, 1)
    expect_error(zpm.CustomChain(5, lambda t: np.zeros((2, 4))).perturbation_map, np.zeros(4))
    for k in (1, 3):
        scene = zpm.scenarios.emplacement(k)
        scene.world.clearance(scene.goal), scene.world.is_motion_valid(scene.goal, scene.starts[0])
        for name, method in METHODS.items():
            if name == "zpm-rrt" and k == 3:
                continue  # seconds per attempt uninstrumented; emplacement-1 and small() cover exact mode here
            result = zpm.plan(scene, seed=k, time_limit=20.0 if name == "zpm-rrt" else 5.0, **method)
            assert result.solved, result.message
        failed = zpm.plan(scene, seed=0, time_limit=0.05, attempts=1, connection="hop", alpha=0.01)
        assert not failed.solved
        expect_error(zpm.plan, scene, bogus=1)
        expect_error(zpm.plan, scene.replace(goal=np.full(12, 3.0)))
    assert zpm.plan(zpm.scenarios.small(), seed=1, time_limit=20.0).exact
    assert zpm.connect_on_zpm(zpm.ViscousChain(), np.full(12, 0.3), np.full(12, 0.3) + 0.1 * np.sin(np.arange(12.0)),
                              guesses=2).status in ("connected", "not converged")
    states, _ = zpm.steer_along_zpm(zpm.ViscousChain(), np.zeros(12), np.full(12, 0.5))
    Tvlqr(zpm.ViscousChain(7), np.full(6, 0.2), np.full(6, -0.3), samples=10).solve(2)
    track(paper_task(samples_per_shape=10), "dynamics-aware")
    print("sanitizer smoke run passed")


if __name__ == "__main__":
    main()
