"""A 3D robot's collision shapes among obstacles, with joint limits (FCL)."""

from __future__ import annotations

import numpy as np

from .. import _core
from .._validation import as_array
from ..manifold.scene import Scene, checked_joint_limits
from .robots import FreeFloatingRobot


class SpatialCollisionWorld(Scene):
    """A 3D robot's collision shapes among obstacles, with joint limits; the base held static.

    Shapes on one body, or on a parent body and its child, never count as
    touching (adjacent links overlap at their joints in most URDFs); every
    other pair of robot shapes, and every robot shape and obstacle, must not
    touch. Meshes count as their convex hulls. Motions are certified as in
    :class:`CollisionWorld`, with each joint's lever the offsets down to a
    shape plus its bounding sphere.

    Parameters
    ----------
    robot : zpm.FreeFloatingRobot
        The robot; its :attr:`~zpm.FreeFloatingRobot.collision_shapes` are checked.
    obstacles : sequence of zpm.shapes
        Obstacles placed in the world frame (:mod:`zpm.spatial.shapes`).
    joint_limits : array_like, shape (n_joints, 2), optional
        ``(lower, upper)`` per joint (default: the robot's URDF limits).
    base_pose : array_like, shape (4, 4), optional
        World pose of the base (default identity).
    """

    __slots__ = ("_robot",)
    _robot: FreeFloatingRobot

    def __init__(self, robot, obstacles=(), joint_limits=None, base_pose=None):
        if not isinstance(robot, FreeFloatingRobot):
            raise TypeError(f"robot must be a zpm.FreeFloatingRobot, got {type(robot).__name__}")
        if joint_limits is None:
            joint_limits = robot.urdf_joint_limits
            if joint_limits is None:
                raise ValueError("joint_limits must be given for a robot not read from a URDF")
        obstacles = list(obstacles)
        for k, shape in enumerate(obstacles):
            if not isinstance(shape, _core.CollisionShape):
                raise TypeError(f"obstacles[{k}] must be a zpm.shapes shape, got {type(shape).__name__}")
        pose = np.eye(4) if base_pose is None else as_array(base_pose, "base_pose", (4, 4))
        try:
            world = _core.SpatialCollisionWorld(robot._core, list(robot.collision_shapes), obstacles,
                                                checked_joint_limits(joint_limits, robot.n_joints), pose)
        except ValueError as error:
            raise ValueError(str(error)) from None
        object.__setattr__(self, "_core", world)
        object.__setattr__(self, "_robot", robot)

    @property
    def robot(self):
        """The robot."""
        return self._robot

    @property
    def obstacles(self) -> tuple:
        """The obstacles, in the world frame."""
        return tuple(self._core.obstacles)

    @property
    def base_pose(self) -> np.ndarray:
        """World pose of the base, (4, 4)."""
        return self._core.base_pose

    @property
    def self_pairs(self) -> list[tuple[int, int]]:
        """Pairs of robot shapes checked against each other (indices into the robot's collision_shapes)."""
        return self._core.self_pairs
