"""Threads through the Python bindings, run against a ThreadSanitizer build of zpm._core by `make tsan`.

Several threads at once: planning on one scene (both models, and RRT), a CustomChain whose Python
callback the core calls from each steering thread, queries of shared planar and spatial worlds, and the
spatial bindings (maps, body poses, base integration). Every thread's answers must equal one thread's;
ThreadSanitizer, preloaded, halts on any data race it sees.
"""

from concurrent.futures import ThreadPoolExecutor

import numpy as np

import zpm
from zpm import scenarios

THREADS = 3


def same_in_threads(job, items) -> None:
    alone = [job(item) for item in items]
    with ThreadPoolExecutor(THREADS) as pool:
        together = list(pool.map(job, items))
    for a, b in zip(alone, together):
        for x, y in zip(a if isinstance(a, tuple) else (a,), b if isinstance(b, tuple) else (b,)):
            np.testing.assert_array_equal(x, y)


def main() -> None:
    scene = scenarios.small()
    methods = [{"connection": "exact"}, {"connection": "hop"}, {"planner": "rrt"}]
    same_in_threads(lambda k: zpm.plan(scene, seed=k, time_limit=600.0, **methods[k % 3]).path, range(3))

    viscous = zpm.ViscousChain(scene.model.n_links)
    custom = zpm.CustomChain(viscous.n_links, viscous.perturbation_map, viscous.base_link, viscous.link_length)
    targets = np.random.default_rng(1).uniform(-1.0, 1.0, (6, custom.n_joints))
    same_in_threads(lambda target: zpm.steer_along_zpm(custom, scene.goal, target, dt=0.05, max_arc=0.5)[0],
                    targets)

    rng = np.random.default_rng(0)
    world = scenarios.emplacement(3).world
    shapes = rng.uniform(-2.0, 2.0, (30, world.n_joints))
    same_in_threads(lambda q: (world.is_valid(q), world.clearance(q)), shapes)

    satellite = scenarios.satellite_arm()
    robot, spatial_world = satellite.model, satellite.world
    arm_shapes = satellite.goal + rng.uniform(-0.3, 0.3, (12, robot.n_joints))
    same_in_threads(lambda q: (spatial_world.is_valid(q), robot.perturbation_map(q), robot.body_poses(q),
                               zpm.integrate_base(robot, np.array([satellite.goal, q]))), arm_shapes)
    print("tsan smoke: threads agree")


if __name__ == "__main__":
    main()
