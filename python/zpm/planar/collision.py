"""A planar chain among circular obstacles: capsule links, self-collision and joint limits (FCL)."""

from __future__ import annotations

import numpy as np

from .. import _core
from .._validation import as_array, as_real
from ..manifold.scene import Scene, checked_joint_limits
from .models import MAX_LENGTH, ChainModel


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
        joint_limits = checked_joint_limits(joint_limits, model.n_joints)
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
