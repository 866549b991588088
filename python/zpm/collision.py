"""Scenes: validity of shapes with the base held static (collisions, joint limits)."""

from __future__ import annotations

from typing import Any

import numpy as np

from . import _core
from ._validation import as_array, as_real
from .planar.models import MAX_LENGTH, ChainModel
from .spatial.robots import FreeFloatingRobot


def _joint_limits(joint_limits, n_joints: int | None = None) -> np.ndarray:
    limits = as_array(joint_limits, "joint_limits", (n_joints, 2))
    if len(limits) == 0:
        raise ValueError("joint_limits must have a row per joint, got none")
    if np.any(limits[:, 0] > limits[:, 1]):
        raise ValueError("joint_limits must have lower <= upper in every row")
    return limits


class Scene:
    """Which shapes, and which straight joint motions, are valid, with the base held static.

    The common API of :class:`CollisionWorld`, :class:`JointLimits` and
    :class:`SpatialCollisionWorld`;
    immutable, safe to share between threads.
    """

    __slots__ = ("_core",)
    _core: Any

    def __setattr__(self, name, value):
        raise AttributeError(f"{type(self).__name__} is immutable; build a new one instead")

    def __delattr__(self, name):
        self.__setattr__(name, None)

    @property
    def n_joints(self) -> int:
        """Joints."""
        return self._core.n_joints

    @property
    def joint_limits(self) -> np.ndarray:
        """``(lower, upper)`` per joint (rad), shape (n_joints, 2), read-only."""
        return self._core.joint_limits

    def is_valid(self, theta) -> bool:
        """True if ``theta`` is inside the joint limits and, in a collision world, nothing touches."""
        return self._core.is_valid(theta)

    def is_motion_valid(self, start, end) -> bool:
        """True if the straight joint motion from ``start`` to ``end`` is valid throughout.

        Certified, not sampled. In a collision world each pair of links (or
        link and obstacle) is cleared for the whole motion when its gap
        exceeds a bound on how far the joints between them can move it;
        otherwise the motion is bisected; a gap below 1e-9 counts as contact.
        Joint limits alone: both ends inside (the box is convex).
        """
        return self._core.is_motion_valid(start, end)

    def clearance(self, theta) -> float:
        """Distance to the nearest invalid shape, zero or negative inside.

        Collision world: the least gap to an obstacle or non-adjacent link
        (penetration depth when overlapping, exact unless two link axes cross,
        where it is ``-2 link_radius``; joint limits not part of it; ``inf``
        with nothing to touch). Spatial collision world: the least gap (m)
        between shapes that may not touch, 0 when some touch (no penetration
        depth for meshes). Joint limits alone: the least distance (rad) to a
        limit.
        """
        return self._core.clearance(theta)


class CollisionWorld(Scene):
    """Circular obstacles, capsule links, self-collision and joint limits (FCL).

    The base is held static at ``base_pose`` while checking, the paper's
    definition of a collision-free path. Links are capsules of radius
    ``link_radius`` around their segments; links that are not neighbours must
    not touch; obstacles are circles. Immutable (every attribute is a
    read-only view of the compiled world) and safe to share between threads.

    Parameters
    ----------
    model : ChainModel
        The chain (its geometry is used; the perturbation map is not).
    obstacles : array_like, shape (k, 3)
        Circles ``(x, y, r)`` in the world frame, ``r >= 0``; k may be 0.
    link_radius : float
        Capsule radius of every link, ``>= 0``.
    joint_limits : array_like, shape (n_joints, 2)
        ``(lower, upper)`` per joint in rad, ``lower <= upper``.
    base_pose : array_like, shape (3,)
        World pose ``(x, y, psi)`` of the base.
    """

    __slots__ = ("_model",)
    _model: ChainModel

    def __init__(self, model: ChainModel, obstacles, link_radius: float, joint_limits, base_pose=(0.0, 0.0, 0.0)):
        if not isinstance(model, ChainModel):
            raise TypeError(f"model must be a zpm chain model, got {type(model).__name__}")
        obstacles = np.asarray(obstacles, dtype=np.float64) if np.size(obstacles) else np.zeros((0, 3))
        obstacles = as_array(obstacles, "obstacles", (None, 3))
        if np.any(obstacles[:, 2] < 0):
            raise ValueError("obstacles must have radius r >= 0 in column 2")
        if np.any(np.abs(obstacles) > MAX_LENGTH):
            raise ValueError(f"obstacles must lie within {MAX_LENGTH:g} of the origin, with radius at most that")
        link_radius = as_real(link_radius, "link_radius")
        if not 0 <= link_radius <= MAX_LENGTH:
            raise ValueError(f"link_radius must be in [0, {MAX_LENGTH:g}], got {link_radius}")
        joint_limits = _joint_limits(joint_limits, model.n_joints)
        base_pose = as_array(base_pose, "base_pose", (3,))
        if np.any(np.abs(base_pose) > MAX_LENGTH):
            raise ValueError(f"base_pose must lie within {MAX_LENGTH:g} of the origin")
        world = _core.CollisionWorld(model._chain, obstacles, link_radius, joint_limits, base_pose)
        object.__setattr__(self, "_core", world)
        object.__setattr__(self, "_model", model)

    @classmethod
    def _from_core(cls, core: _core.CollisionWorld, model: ChainModel) -> "CollisionWorld":
        """Wrap a compiled world (e.g. a scenario's) without rebuilding it."""
        world = object.__new__(cls)
        object.__setattr__(world, "_core", core)
        object.__setattr__(world, "_model", model)
        return world

    @property
    def model(self) -> ChainModel:
        """The chain model whose geometry is checked."""
        return self._model

    @property
    def obstacles(self) -> np.ndarray:
        """Circles ``(x, y, r)`` in the world frame, shape (k, 3), read-only."""
        return self._core.obstacles

    @property
    def link_radius(self) -> float:
        """Capsule radius of every link."""
        return self._core.link_radius

    @property
    def base_pose(self) -> np.ndarray:
        """World pose ``(x, y, psi)`` of the base, read-only."""
        return self._core.base_pose


class JointLimits(Scene):
    """A scene of joint limits alone: free space, no self-collision.

    For robots whose geometry is not modelled (a 3D robot from arrays, say).
    The joint box is convex, so a straight motion is valid iff both ends are.

    Parameters
    ----------
    joint_limits : array_like, shape (n_joints, 2)
        ``(lower, upper)`` per joint in rad, ``lower <= upper``.
    """

    __slots__ = ()

    def __init__(self, joint_limits):
        object.__setattr__(self, "_core", _core.JointLimits(_joint_limits(joint_limits)))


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
        Obstacles placed in the world frame (:mod:`zpm.shapes`).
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
                                                _joint_limits(joint_limits, robot.n_joints), pose)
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
