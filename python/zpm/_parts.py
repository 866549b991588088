"""The compiled parts behind the planning API's arguments: a robot's perturbation map and a scene.

Planning, steering and exact connections take any robot zpm models, planar
chains (:class:`~zpm.planar.models.ChainModel`) or 3D trees
(:class:`~zpm.spatial.robots.FreeFloatingRobot`), and any scene
(:class:`~zpm.collision.CollisionWorld`, :class:`~zpm.collision.JointLimits`,
:class:`~zpm.collision.SpatialCollisionWorld`);
the core sees them through one interface each.
"""

from __future__ import annotations

from .collision import CollisionWorld, JointLimits, SpatialCollisionWorld
from .planar.models import ChainModel
from .spatial.robots import FreeFloatingRobot
from .zero_perturbation import ZeroPerturbationQueries

Robot = ChainModel | FreeFloatingRobot
Scene = CollisionWorld | JointLimits | SpatialCollisionWorld


def perturbation_core(model, name: str = "model"):
    """The compiled PerturbationMap of ``model``; TypeError naming ``name`` for anything else."""
    if isinstance(model, ZeroPerturbationQueries):
        return model._perturbation_core()
    raise TypeError(f"{name} must be a zpm chain model or a zpm.FreeFloatingRobot, got {type(model).__name__}")


def scene_core(world, n_joints: int, name: str = "world"):
    """The compiled scene of ``world`` for a robot of ``n_joints``; TypeError naming ``name`` otherwise."""
    if not isinstance(world, (CollisionWorld, JointLimits, SpatialCollisionWorld)):
        raise TypeError(f"{name} must be a zpm.CollisionWorld, zpm.JointLimits or zpm.SpatialCollisionWorld, "
                        f"got {type(world).__name__}")
    if world.n_joints != n_joints:
        raise TypeError(f"{name} has {world.n_joints} joints, the robot {n_joints}")
    return world._core
