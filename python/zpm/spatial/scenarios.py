"""Planning problems for 3D floating-base robots: swimmers and free-floating arms, and a satellite's arm.

Re-exported by :mod:`zpm.scenarios`. The swimmers and rod arms have joint
limits but no obstacles: they measure what the ZPM itself costs in three
dimensions, the paper's open question. :func:`satellite_arm` is a URDF arm
among obstacles, with collision geometry.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import shapes
from .._validation import as_array, as_int, as_positive
from ..manifold.scene import JointLimits, Scene
from .collision import SpatialCollisionWorld
from .robots import FreeFloatingRobot, example_robot_urdf, rod_chain, viscous_rod_chain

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
    world: Scene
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
    """A 3D swimmer (:func:`zpm.spatial.robots.viscous_rod_chain`, body length 1) that must change shape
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
    """A free-floating arm (:func:`zpm.spatial.robots.rod_chain` of reach 1 on a base of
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


PANDA_URDF = "panda_description/urdf/panda.urdf"
"""example-robot-data's Franka Panda, the default arm of :func:`satellite_arm`."""

SATELLITE_GOAL = (0.0, -0.4, 0.0, -2.52, 0.54, 1.79, -0.38)
"""The Panda's goal shape in :func:`satellite_arm` (rad): link 7 0.15 m from the target's centre,
inside the truss, reached from the last stowed shape by the elbow and wrist mostly. Shoulder
motions turn the bus 10 to 200 times more per radian than the wrist's (the columns of P), so
a goal that turns the shoulder by a radian takes wrist loops of many radians to keep the
attitude: :mod:`zpm.experiments.satellite_reach` plans to such goals."""

SATELLITE_STOWED = (
    (0.0, -1.2, 0.0, -2.8, 0.0, 1.7, 0.785),
    (0.5, -1.0, 0.3, -2.6, 0.2, 1.9, 0.3),
    (-0.5, -1.1, -0.3, -2.7, -0.2, 1.6, 1.2),
    (0.0, -0.4, 0.0, -2.9, 0.0, 2.6, 0.785),
)
"""Nominal stowed shapes of the Panda in :func:`satellite_arm` (rad), folded over the bus; the
scenario's starts are these moved onto the goal's centre of mass (see there)."""


def _onto_centre_of_mass(robot: FreeFloatingRobot, shape: np.ndarray, target: np.ndarray) -> np.ndarray:
    """The shape nearest ``shape`` (Gauss-Newton, least-norm steps) whose base-frame centre of mass is ``target``."""
    q = shape.copy()
    for _ in range(30):
        gap = robot.centre_of_mass(q) - target
        if np.linalg.norm(gap) < 1e-13:
            return q
        h = 1e-6
        jacobian = np.column_stack([(robot.centre_of_mass(q + h * e) - robot.centre_of_mass(q - h * e)) / (2 * h)
                                    for e in np.eye(len(q))])
        q = q - np.linalg.pinv(jacobian) @ gap
    raise ValueError("a stowed shape could not be moved onto the goal's centre of mass")


def satellite_arm(base_mass: float = 100.0, base_size: float = 0.6, base_inertia=None, urdf=None,
                  goal=None) -> SpatialScenario:
    """A 7-joint arm on a free-flying satellite reaching, from a stowed shape, for a target inside a truss.

    The satellite's bus is a cube of ``base_mass`` (kg) and edge
    ``base_size`` (m) under the arm's root link, of rotational inertia
    ``base_inertia`` (3 x 3 about its centre; default a solid cube's); the
    arm is read from
    ``urdf`` (default example-robot-data's Panda, :data:`PANDA_URDF`) with
    its collision meshes and joint limits. Obstacles, in the world frame with
    the base at the identity: a truss of three square beams (two uprights
    and a crossbar at x = 0.55 m) and the target, a sphere of radius 0.08 m
    between the uprights. The goal is ``goal`` (7 joint angles, rad; default
    :data:`SATELLITE_GOAL`).

    The base's position and attitude must end unchanged. Its attitude is a
    path property, held by planning on the ZPM of the rows wx, wy, wz of P.
    Its position is not: with zero momentum the system's centre of mass
    stays put in the world, so the base ends where the shape's base-frame
    centre of mass puts it, whatever the path. The starts are therefore the
    shapes of :data:`SATELLITE_STOWED` each moved, by least-norm
    Gauss-Newton steps, onto the goal's centre of mass (to 1e-13 m; by up
    to 0.8 rad per joint): between them an exact plan leaves the base's
    pose unchanged, position included.

    Raises
    ------
    FileNotFoundError
        Without ``urdf``, if example-robot-data is not installed.
    ValueError
        If ``goal`` is not 7 finite angles, collides or leaves the joint limits.
    """
    mass = as_positive(base_mass, "base_mass")
    edge = as_positive(base_size, "base_size", 10.0)
    path = example_robot_urdf(PANDA_URDF) if urdf is None else urdf
    arm = FreeFloatingRobot.from_urdf(path, components=("wx", "wy", "wz"))
    if arm.n_joints != 7:
        raise ValueError(f"urdf must describe a 7-joint arm, got {arm.n_joints} joints")
    below = [0.0, 0.0, -0.5 * edge]
    if base_inertia is None:
        inertia = mass * edge * edge / 6.0 * np.eye(3)
    else:
        inertia = as_array(base_inertia, "base_inertia", (3, 3))
    robot = arm.with_base_body(mass, below, inertia, [shapes.box([edge] * 3, below)])
    beam = 0.04
    obstacles = [
        shapes.box([beam, beam, 1.6], [0.55, 0.45, 0.2]),
        shapes.box([beam, beam, 1.6], [0.55, -0.45, 0.2]),
        shapes.box([beam, 0.9 + beam, beam], [0.55, 0.0, 1.0]),
        shapes.sphere(0.08, [0.55, 0.0, 0.45]),
    ]
    world = SpatialCollisionWorld(robot, obstacles)
    goal = as_array(SATELLITE_GOAL if goal is None else goal, "goal", (arm.n_joints,)).copy()
    if not world.is_valid(goal):
        raise ValueError("goal collides with the truss, the target or the arm itself, or leaves the joint limits")
    target = robot.centre_of_mass(goal)
    starts = np.array([_onto_centre_of_mass(robot, np.array(q), target) for q in SATELLITE_STOWED])
    if not all(world.is_valid(q) for q in starts):
        raise ValueError("a stowed shape on the goal's centre of mass collides or leaves the joint limits; "
                         "try another base_mass or base_size")
    goal.flags.writeable = starts.flags.writeable = False
    return SpatialScenario("satellite-arm", robot, world, goal, starts)
