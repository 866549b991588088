"""The compiled parts behind the API's arguments: a robot's perturbation map and a scene's validity.

Steering, exact connections and planning take any robot zpm models
(:class:`~zpm.Robot`) and any scene (:class:`~zpm.manifold.scene.Scene`: a
collision world or joint limits); the core sees them through one interface each.
"""

from __future__ import annotations

from .robot import as_robot
from .scene import Scene


def perturbation_core(model, name: str = "model"):
    """The compiled PerturbationMap of ``model``; TypeError naming ``name`` for anything else."""
    return as_robot(model, name)._perturbation_core()


def scene_core(world, n_joints: int, name: str = "world"):
    """The compiled scene of ``world`` for a robot of ``n_joints``; TypeError naming ``name`` otherwise."""
    if not isinstance(world, Scene):
        raise TypeError(f"{name} must be a zpm.CollisionWorld, zpm.JointLimits or zpm.SpatialCollisionWorld, "
                        f"got {type(world).__name__}")
    if world.n_joints != n_joints:
        raise TypeError(f"{name} has {world.n_joints} joints, the robot {n_joints}")
    return world._core
