"""Scenes: which shapes, and which straight joint motions, are valid with the base held static.

:class:`Scene` is the interface the planner checks validity through (the core's
``ShapeValidity``); :class:`JointLimits` is the scene of joint limits alone. The
collision worlds are :class:`zpm.CollisionWorld` (planar) and
:class:`zpm.SpatialCollisionWorld` (3D).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .. import _core
from .._validation import as_array


def checked_joint_limits(joint_limits, n_joints: int | None = None) -> np.ndarray:
    limits = as_array(joint_limits, "joint_limits", (n_joints, 2))
    if len(limits) == 0:
        raise ValueError("joint_limits must have a row per joint, got none")
    if np.any(limits[:, 0] > limits[:, 1]):
        raise ValueError("joint_limits must have lower <= upper in every row")
    return limits


class Scene:
    """Which shapes, and which straight joint motions, are valid, with the base held static.

    The common API of :class:`~zpm.CollisionWorld`, :class:`JointLimits` and
    :class:`~zpm.SpatialCollisionWorld`;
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
        object.__setattr__(self, "_core", _core.JointLimits(checked_joint_limits(joint_limits)))
