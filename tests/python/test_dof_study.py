"""The 3D scenes and the degrees-of-freedom study (a smoke-sized run; the full one is `zpm dof-study`)."""

import numpy as np
import pytest

import zpm
from zpm.experiments import dof_study
from zpm.experiments import sweeps
from zpm.experiments.paper import METHODS
from zpm.experiments.protocol import measure
from zpm.scenarios import free_floating_arm, swimmer_3d
from zpm.spatial.scenarios import JOINT_LIMIT


def test_the_3d_scenes_hold_what_they_say():
    swimmer = swimmer_3d(9, seed=4)
    assert swimmer.model.n_joints == 8 and swimmer.model.components == zpm.SPATIAL_COMPONENTS
    arm = free_floating_arm(7, seed=4)
    assert arm.model.n_joints == 7 and arm.model.components == ("wx", "wy", "wz")
    assert arm.model.length_scale == pytest.approx(1.0)
    for scene in (swimmer, arm):
        assert np.all(np.abs(scene.starts) <= JOINT_LIMIT) and np.all(np.abs(scene.goal) <= 1.0)
        assert scene.world.is_valid(scene.goal) and all(scene.world.is_valid(s) for s in scene.starts)
        assert not scene.goal.flags.writeable
    np.testing.assert_array_equal(swimmer_3d(9, seed=4).starts, swimmer.starts)
    assert not np.array_equal(swimmer_3d(9, seed=5).starts, swimmer.starts)


def test_3d_plans_are_measured_by_the_protocol():
    scene = free_floating_arm(7, seed=1)
    result = zpm.plan(scene, planner="rrt", seed=1, time_limit=2.0, attempts=1)
    row, _ = measure(scene, result.path, result.planning_time, result.solved, result.zpm_entry)
    assert row["success"] and row["hand_error"] is None
    # RRT knows nothing of the ZPM: its straight path turns the base; the protocol sees it,
    # the same number as the robot's own integration.
    rotation = np.linalg.norm(scene.model.base_displacement(result.path)[3:])
    assert row["final_rotation"] == pytest.approx(rotation, rel=1e-9) and rotation > 1e-2
    assert row["max_rotation"] >= row["final_rotation"]


@pytest.mark.parametrize("call, match", [
    (lambda: swimmer_3d(1), "n_links"),
    (lambda: free_floating_arm(7, spread=0.0), "spread"),
    (lambda: free_floating_arm(7, seed=-1), "seed"),
    (lambda: sweeps.grid(model="arm-3d", n_links=[8], n_obstacles=[2]), "obstacles"),
    (lambda: sweeps.grid(model="cube", n_links=[8], n_obstacles=[0]), "model"),
])
def test_bad_3d_arguments_are_refused(call, match):
    with pytest.raises(ValueError, match=match):
        call()


def test_dof_study_at_a_tiny_size(tmp_path):
    rows = dof_study.run_study(tmp_path, joints=(7,), seeds=1, time_limit=1.0, robots=("arm-3d",), workers=1,
                               progress=False)
    assert len(rows) == 3 and all(r["status"] == "ok" and r["model"] == "arm-3d" for r in rows)
    assert {r["method"] for r in rows} == set(METHODS)
    rrt = next(r for r in rows if r["method"] == "rrt")
    assert rrt["success"] and rrt["final_rotation"] > 1e-2
    for name in ("dof.md", "dof.csv", "dof.png", "dof.pdf", "dof-arm-3d.parquet"):
        assert (tmp_path / name).exists(), name
    text = (tmp_path / "dof.md").read_text()
    assert "## arm-3d" in text and "| 7 |" in text
    # Resumed: nothing runs again. A rerun would give the same task keys but other planning times, to the bit.
    again = dof_study.run_study(tmp_path, joints=(7,), seeds=1, time_limit=1.0, robots=("arm-3d",), workers=1,
                                progress=False)
    by_task = {r["task"]: r for r in rows}
    assert sorted(by_task) == sorted(r["task"] for r in again)
    for r in again:
        assert r["planning_time"] == by_task[r["task"]]["planning_time"], r["task"]
