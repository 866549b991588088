"""Planning problems for 3D floating-base robots: swimmers and free-floating arms in free space.

Re-exported by :mod:`zpm.scenarios`. The scenes have joint limits but no
obstacles: zpm has no 3D collision geometry yet, so these measure what the
ZPM itself costs in three dimensions, the paper's open question.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._validation import as_int, as_positive
from .collision import JointLimits
from .robots import FreeFloatingRobot, rod_chain, viscous_rod_chain

JOINT_LIMIT = 2.5
"""Joint limits of the 3D scenes, +-rad."""

ARM_BASE_MASS = 10.0
"""Base mass of :func:`free_floating_arm`, in link masses (a satellite-like body)."""


@dataclass(frozen=True)
class SpatialScenario:
    """A 3D planning problem: a robot, a scene, the goal shape and acceptable start shapes.

    Accepted by :func:`zpm.plan` like the planar :class:`~zpm.scenarios.Scenario`.
    """

    name: str
    model: FreeFloatingRobot
    world: JointLimits
    goal: np.ndarray
    starts: np.ndarray

    @property
    def base_pose(self) -> np.ndarray:
        """World pose of the base at the start (4 x 4): the identity."""
        return np.eye(4)


def _shapes(n_joints: int, seed, n_starts, spread) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(as_int(seed, "seed", minimum=0, maximum=2**32 - 1))
    spread = as_positive(spread, "spread", JOINT_LIMIT)
    n_starts = as_int(n_starts, "n_starts", minimum=1, maximum=10_000)
    goal = rng.uniform(-1.0, 1.0, n_joints)
    starts = np.clip(goal + rng.uniform(-spread, spread, (n_starts, n_joints)), -JOINT_LIMIT, JOINT_LIMIT)
    goal.flags.writeable = starts.flags.writeable = False
    return goal, starts


def swimmer_3d(n_links: int, seed: int = 0, n_starts: int = 5, spread: float = 1.0,
               drag_ratio: float = 2.0) -> SpatialScenario:
    """A 3D swimmer (:func:`zpm.robots.viscous_rod_chain`, body length 1) that must change shape
    without moving or turning its base: all six base components count.

    The goal shape is uniform in [-1, 1] rad per joint; each start adds a
    uniform offset in [-spread, spread] per joint (clipped to the limits).
    """
    n_links = as_int(n_links, "n_links", minimum=2, maximum=10_000)
    robot = viscous_rod_chain(n_links - 1, link_length=1.0 / n_links, drag_ratio=drag_ratio)
    goal, starts = _shapes(robot.n_joints, seed, n_starts, spread)
    return SpatialScenario(f"swimmer-3d-{n_links}-seed{seed}", robot,
                           JointLimits(np.tile([-JOINT_LIMIT, JOINT_LIMIT], (robot.n_joints, 1))), goal, starts)


def free_floating_arm(n_joints: int, seed: int = 0, n_starts: int = 5, spread: float = 1.0) -> SpatialScenario:
    """A free-floating arm (:func:`zpm.robots.rod_chain` of reach 1 on a base of
    :data:`ARM_BASE_MASS` link masses) that must change shape without turning its base.

    Only the attitude counts: with zero momentum the centre of mass stays
    put, so the base's position is fixed by the shape (a holonomic
    constraint, not a path property) and no motion between shapes of
    different base-frame centres of mass keeps it. Shapes as in :func:`swimmer_3d`.
    """
    n_joints = as_int(n_joints, "n_joints", minimum=1, maximum=10_000)
    robot = rod_chain(n_joints, link_length=1.0 / n_joints, base_mass=ARM_BASE_MASS, components=("wx", "wy", "wz"))
    goal, starts = _shapes(n_joints, seed, n_starts, spread)
    return SpatialScenario(f"free-floating-arm-{n_joints}-seed{seed}", robot,
                           JointLimits(np.tile([-JOINT_LIMIT, JOINT_LIMIT], (n_joints, 1))), goal, starts)
