"""The satellite arm's scene and plans: collision-free paths, and exact plans that leave the bus still.

Checked by zpm's own collision world on dense samples, the centre of mass from
body poses alone, and the base integrated along the whole path; no oracle
package is needed, so the only 3D plan with obstacles runs wherever zpm does.
"""

import json

import numpy as np
import pytest

import zpm
from zpm.experiments import satellite_reach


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
        turned = [np.linalg.norm(zpm.poses.rotation_vector(p[:3, :3] @ poses[0][:3, :3].T)) for p in poses]
        if method == "rrt":
            assert max(turned) > 1e-3
        else:  # the part on the ZPM keeps the attitude
            assert max(turned) < 1e-7
        if method == "exact":  # the whole path, and the position returns with the centre of mass
            assert result.exact and np.abs(poses[-1][:3, 3]).max() < 1e-9


@pytest.mark.parametrize("goal, message", [
    ([0.0] * 6, "goal must have shape"),
    ([np.nan, -0.4, 0.0, -2.52, 0.54, 1.79, -0.38], "goal must be finite"),
    ([3.5, -0.4, 0.0, -2.52, 0.54, 1.79, -0.38], "goal collides .* or leaves the joint limits"),
])
def test_satellite_arm_refuses_a_goal_it_cannot_plan_to(goal, message):
    with pytest.raises(ValueError, match=message):
        zpm.scenarios.satellite_arm(goal=goal)


def test_a_turned_shoulder_goal_keeps_the_other_joints_and_the_starts_follow_its_centre_of_mass():
    default = zpm.scenarios.satellite_arm()
    scene = zpm.scenarios.satellite_arm(goal=satellite_reach.shoulder_goal(1.0))
    np.testing.assert_allclose(scene.goal - default.goal, np.eye(7)[satellite_reach.SHOULDER])
    for start in scene.starts:
        np.testing.assert_allclose(scene.model.centre_of_mass(start), scene.model.centre_of_mass(scene.goal),
                                   atol=1e-12)
    assert not np.allclose(scene.starts, default.starts)  # moved onto the new goal's centre of mass


def test_satellite_reach_study_writes_a_row_per_seed_and_its_findings(tmp_path):
    rows = satellite_reach.run_study(tmp_path, seeds=2, time_limit=0.5, workers=1, command="test")
    assert [r["seed"] for r in rows] == [0, 1]
    meta = json.loads((tmp_path / "reach.json").read_text())
    assert meta["findings"]["plans"] == 2
    assert meta["findings"]["solved"] == sum(r["success"] for r in rows)
    assert len(satellite_reach.rewrite_report(tmp_path)) == 3
    assert (tmp_path / "reach.md").read_text().count("\n| ") == 2 + 1  # the header and a row per seed
