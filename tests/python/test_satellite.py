"""The satellite arm's scene and plans: collision-free paths, and exact plans that leave the bus still.

Checked by zpm's own collision world on dense samples, the centre of mass from
body poses alone, and the base integrated along the whole path; no oracle
package is needed, so the only 3D plan with obstacles runs wherever zpm does.
"""

import numpy as np

import zpm


def test_satellite_arm_plans_without_collision_and_exact_plans_leave_the_base_still():
    scene = zpm.scenarios.satellite_arm()
    assert scene.world.is_valid(scene.goal) and all(scene.world.is_valid(q) for q in scene.starts)
    assert scene.model.components == ("wx", "wy", "wz")

    def centre_of_mass(q):  # from the body poses, masses and centres alone
        poses, m = scene.model.body_poses(q), scene.model.masses
        return sum(m[i] * (poses[i][:3, :3] @ scene.model.coms[i] + poses[i][:3, 3]) for i in range(len(m))) / m.sum()

    for start in scene.starts:  # on the goal's centre of mass, so that the base's position can end unchanged
        np.testing.assert_allclose(centre_of_mass(start), centre_of_mass(scene.goal), atol=1e-12)
    for method, options in (("rrt", {"planner": "rrt"}), ("hop", {"connection": "hop"}), ("exact", {})):
        result = zpm.plan(scene, seed=1, time_limit=60.0 if method == "exact" else 10.0, attempts=1, **options)
        assert result.solved, (method, result.message)
        np.testing.assert_array_equal(result.path[-1], scene.goal)
        for a, b in zip(result.path[:-1], result.path[1:]):
            assert all(scene.world.is_valid(a + f * (b - a)) for f in np.linspace(0.0, 1.0, 9)), method
        poses = zpm.integrate_base(scene.model, result.path[result.zpm_entry:], max_step=1e-3)
        turned = [np.linalg.norm(zpm.spatial.robots.rotation_vector(p[:3, :3] @ poses[0][:3, :3].T)) for p in poses]
        if method == "rrt":
            assert max(turned) > 1e-3
        else:  # the part on the ZPM keeps the attitude
            assert max(turned) < 1e-7
        if method == "exact":  # the whole path, and the position returns with the centre of mass
            assert result.exact and np.abs(poses[-1][:3, 3]).max() < 1e-9
