"""The one measurement protocol every method is held to, in every table and figure.

A method hands over a joint path (and how long it took to make it); the
protocol executes it (the base moves as the simulation says, nothing is
regulated) and measures, for ZPM-RRT, RRT and TVLQR alike:

- ``success``: the method claims a path, its last shape is within
  :data:`SHAPE_TOLERANCE` of the goal, and the path is collision-free with the
  base held at its start pose (the planners' definition; every straight
  segment certified by :meth:`zpm.CollisionWorld.is_motion_valid`);
- ``final_displacement``, ``final_rotation``: the base's distance from its
  start pose (body lengths) and its rotation (rad) at the end;
- ``max_displacement``, ``max_rotation``: the largest of both along the path;
- ``hand_error``: the largest distance of a hand from its target at the end,
  with the base where the simulation left it (body lengths);
- ``hand_error_regulated``: the same with the base returned to its start pose
  at the end of the path, one station-keeping correction applied to every
  method alike (an extra column, never the headline);
- ``shape_error``: the largest joint error at the end (rad);
- ``arc_length``: the joint path's length (rad);
- ``valid_with_moving_base``: whether every row of the path is also
  collision-free with the base at its simulated pose (on the ZPM the two
  coincide; off it, a plan certified with a still base may hit an obstacle);
- ``planning_time``: seconds the method spent (s).

3D scenes (:class:`~zpm.scenarios.SpatialScenario`) are measured alike:
displacement in the robot's reach (:attr:`zpm.FreeFloatingRobot.length_scale`),
rotation as the angle of the base's attitude change; they have no hands
(the hand columns are None) and no obstacles, so a path valid with the
base still is valid with it moving.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..planar.collision import CollisionWorld
from ..planar.metrics import BaseMotion, base_motion, to_world
from ..poses import turned_angles
from ..manifold.robot import MEASURING_STEP

SHAPE_TOLERANCE = 1e-3
"""Largest final joint error (rad) with which a path counts as reaching the goal shape."""

COLUMNS = ("success", "planning_time", "arc_length", "final_displacement", "final_rotation", "max_displacement",
           "max_rotation", "hand_error", "shape_error", "hand_error_regulated", "valid_with_moving_base")
"""The protocol's measures, in table order."""


def shape_error(path: np.ndarray, goal: np.ndarray) -> float:
    """Largest joint error (rad) of the path's last shape."""
    return float(np.abs(np.asarray(path)[-1] - goal).max())


def hand_error(model, shape: np.ndarray, base_pose, targets) -> float:
    """Largest world-frame distance (body lengths) between a hand and its target, base at ``base_pose``."""
    hands = to_world(base_pose, model.hand_positions(shape))
    return float(np.linalg.norm(hands - np.asarray(targets), axis=1).max() / model.length_scale)


def collision_free(world: CollisionWorld, path: np.ndarray) -> bool:
    """Every straight segment of ``path`` certified valid with the base still."""
    return bool(world.is_valid(path[0])) and all(world.is_motion_valid(a, b) for a, b in zip(path[:-1], path[1:]))


def valid_with_moving_base(scenario, execution: BaseMotion) -> bool:
    """Every row of the path collision-free with the base at its simulated pose."""
    for shape, pose in zip(execution.path, execution.base):
        world = CollisionWorld(scenario.model, scenario.obstacles, scenario.link_radius, scenario.joint_limits,
                               base_pose=pose)
        if not world.is_valid(shape):
            return False
    return True


def measure(scenario, path, planning_time: float | None, claimed: bool = True, zpm_entry: int = 0) -> tuple[dict, BaseMotion | None]:
    """The protocol's measures of ``path`` on ``scenario`` (see the module docstring).

    ``claimed`` is whether the method returned the path as a solution; an
    unclaimed or empty path is a failure with only its planning time. Returns
    the measures as a dict and the execution (None when there is no path).
    """
    row: dict[str, Any] = {"success": False, "planning_time": planning_time}
    path = np.asarray(path, dtype=float)
    if not claimed or path.size == 0:
        return row, None
    if scenario.model.spatial:
        return _measure_spatial(scenario, path, row), None
    start = scenario.base_pose
    execution = base_motion(scenario.model, path, zpm_entry, base_pose=start)
    moved = execution.base[-1]
    row.update(
        arc_length=float(np.linalg.norm(np.diff(path, axis=0), axis=1).sum()),
        final_displacement=float(execution.displacement[-1]),
        final_rotation=float(execution.rotation[-1]),
        max_displacement=float(execution.displacement.max()),
        max_rotation=float(execution.rotation.max()),
        hand_error=hand_error(scenario.model, path[-1], moved, scenario.targets),
        shape_error=shape_error(path, scenario.goal),
        hand_error_regulated=hand_error(scenario.model, path[-1], start, scenario.targets),
        collision_free=collision_free(scenario.world, path),
        valid_with_moving_base=valid_with_moving_base(scenario, execution),
    )
    row["success"] = bool(row["shape_error"] <= SHAPE_TOLERANCE and row["collision_free"])
    return row, execution


def _measure_spatial(scenario, path: np.ndarray, row: dict) -> dict:
    robot = scenario.model
    poses = robot.integrate_base(path, max_step=MEASURING_STEP)
    displacement = np.linalg.norm(poses[:, :3, 3] - poses[0, :3, 3], axis=1) / robot.length_scale
    rotation = turned_angles(poses[0, :3, :3].T @ poses[:, :3, :3])
    row.update(
        arc_length=float(np.linalg.norm(np.diff(path, axis=0), axis=1).sum()),
        final_displacement=float(displacement[-1]), final_rotation=float(rotation[-1]),
        max_displacement=float(displacement.max()), max_rotation=float(rotation.max()),
        hand_error=None, hand_error_regulated=None,
        shape_error=shape_error(path, scenario.goal), collision_free=collision_free(scenario.world, path),
    )
    row["valid_with_moving_base"] = row["collision_free"]  # nothing in the scene but the joints' own limits
    row["success"] = bool(row["shape_error"] <= SHAPE_TOLERANCE and row["collision_free"])
    return row
