"""Goals in the workspace: a hand (a body's frame) at a world position, optionally at a world orientation.

A :class:`HandGoal` names a region of shapes, not one shape. The world frame
is that of the scene, with the base where a plan on the ZPM holds it: a
robot that holds every base component keeps its base at the scene's base
pose; a zero-momentum robot that holds only its attitude keeps its centre
of mass still, so its base moves by the centre of mass's shift (Vafa and
Dubowsky's virtual manipulator). :func:`task_rank` tells where the ZPM
reaches a goal region without loops.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import numpy as np

from .. import _core
from .._validation import as_array, as_bool, as_positive, as_rank_tolerance
from ..manifold.robot import DEFAULT_RANK_TOLERANCE, MEASURING_STEP, Connection, Robot, as_robot
from ..poses import planar_pose_matrix, rotation_vector

HANDS = ("left", "right")
"""The body names of a planar chain's hands: the free ends of its first and last links."""

ROTATION_TOLERANCE = 1e-9
"""How far ``R^T R`` may be from the identity (and det R from 1) for ``orientation`` to count as a rotation."""


class HandGoal:
    """A body's frame origin at a world position, optionally with a world orientation.

    Parameters
    ----------
    position : array_like, shape (2,) or (3,)
        World position (a planar chain's length unit, or metres): (2,) for
        planar chains, (3,) for 3D robots.
    orientation : array_like, shape (3, 3), optional
        World orientation of the body's frame, a rotation matrix. For a
        planar chain a turn about z: the hand link's axis (x along the link,
        towards the chain's right end) at that angle.
    body : str, optional
        For 3D robots a body name (default the last body); for planar chains
        ``"left"`` or ``"right"`` (default ``"right"``).
    tolerance : float
        Largest position error at which the goal counts as reached, in (0, 1).
    orientation_tolerance : float
        Largest orientation error (rad) at which it counts as reached, in (0, 1).

    Raises
    ------
    ValueError
        Naming the argument: a position not of 2 or 3 finite entries, an
        orientation that is not a rotation, a body that is not a string, a
        tolerance outside (0, 1).
    """

    __slots__ = ("position", "orientation", "body", "tolerance", "orientation_tolerance")
    position: np.ndarray
    orientation: np.ndarray | None
    body: str | None
    tolerance: float
    orientation_tolerance: float

    def __init__(self, position, orientation=None, *, body: str | None = None, tolerance: float = 1e-9,
                 orientation_tolerance: float = 1e-9):
        position = as_array(position, "position", (None,))
        if len(position) not in (2, 3):
            raise ValueError(f"position must have 2 (planar) or 3 entries, got {len(position)}")
        if orientation is not None:
            orientation = as_array(orientation, "orientation", (3, 3))
            gram = orientation.T @ orientation
            if (np.abs(gram - np.eye(3)).max() > ROTATION_TOLERANCE
                    or abs(np.linalg.det(orientation) - 1.0) > ROTATION_TOLERANCE):
                raise ValueError("orientation must be a rotation matrix (orthonormal, determinant 1)")
            orientation.flags.writeable = False
        if body is not None and not isinstance(body, str):
            raise ValueError(f"body must be a body name (a string), got {type(body).__name__}")
        position.flags.writeable = False
        object.__setattr__(self, "position", position)
        object.__setattr__(self, "orientation", orientation)
        object.__setattr__(self, "body", body)
        object.__setattr__(self, "tolerance", _tolerance(tolerance, "tolerance"))
        object.__setattr__(self, "orientation_tolerance", _tolerance(orientation_tolerance, "orientation_tolerance"))

    def __setattr__(self, name, value):
        raise AttributeError("HandGoal is immutable")

    def __repr__(self) -> str:
        pose = "" if self.orientation is None else ", orientation=..."
        return f"HandGoal({self.position.tolist()}{pose}, body={self.body!r}, tolerance={self.tolerance:g})"


def _tolerance(value, name: str) -> float:
    value = as_positive(value, name)
    if value >= 1.0:
        raise ValueError(f"{name} must be below 1, got {value}")
    return value


def as_goals(goal) -> tuple[HandGoal, ...]:
    """``goal`` (a HandGoal or a sequence of them) as a non-empty tuple; ValueError naming ``goal`` otherwise."""
    goals = (goal,) if isinstance(goal, HandGoal) else tuple(goal) if isinstance(goal, (list, tuple)) else None
    if not goals or not all(isinstance(g, HandGoal) for g in goals):
        raise ValueError(f"goal must be a zpm.HandGoal or a sequence of them, got {type(goal).__name__}")
    return goals


@dataclass(frozen=True)
class GoalError:
    """How far a plan's end is from its hand goals in the world frame, after integrating the base along the path.

    Attributes
    ----------
    position : numpy.ndarray, shape (k,)
        Distance of each goal's body from its position (length unit or m).
    orientation : numpy.ndarray, shape (k,)
        Angle (rad) between each goal's body frame and its orientation; NaN where none was asked for.
    reached : bool
        Whether every error is within its goal's tolerance.
    """

    position: np.ndarray
    orientation: np.ndarray
    reached: bool


def _planar_rotation_angle(orientation: np.ndarray) -> float:
    if np.abs(orientation[2, :2]).max() > ROTATION_TOLERANCE or np.abs(orientation[:2, 2]).max() > ROTATION_TOLERANCE:
        raise ValueError("orientation: a planar chain's hand turns about z only")
    return float(np.arctan2(orientation[1, 0], orientation[0, 0]))


def base_held_in_place(model: Robot) -> bool:
    """Whether every base component counts as perturbation: a plan on the ZPM keeps the base where it is."""
    return set(model.components) == set(model.base_components)


def _attitude_held(model: Robot) -> bool:
    return model.connection is Connection.ZERO_MOMENTUM and {"wx", "wy", "wz"} <= set(model.components)


def task_core(model, goals: Sequence[HandGoal], world=None, starts=None):
    """The compiled task (``zpm._core.TaskMap``) of ``goals`` on ``model``, in ``world``'s frame.

    ``starts`` (m, n) are the plan's start shapes: a zero-momentum robot that
    holds only its attitude needs their centre of mass, which they must share.

    Raises
    ------
    ValueError
        Naming ``goal`` for a position of the wrong dimension or an unknown
        body, a target beyond what the links can stretch to, or a robot whose
        base a plan on the ZPM does not keep in a known place; naming
        ``scenario.starts`` for start shapes of different centres of mass.
    """
    model = as_robot(model)
    _require_goal_frame(model)
    base = scene_base_pose(model, world)
    return _spatial_task(model, goals, base, starts) if model.spatial else _planar_task(model, goals, base)


def _require_goal_frame(model: Robot) -> None:
    if not (base_held_in_place(model) or (model.spatial and _attitude_held(model))):
        raise ValueError(f"goal: a hand goal needs the base held in place (components {model.base_components}) or, "
                         f"for a zero-momentum 3D robot, its attitude held; this robot holds {model.components}")


def _start_centre(model, starts) -> np.ndarray | None:
    """The centre of mass the start shapes share, for a robot whose base translates (None if it is held)."""
    if base_held_in_place(model):
        return None
    if starts is None or len(starts) == 0:
        raise ValueError("scenario.starts: a robot whose base translates needs its start shapes for the goal's frame")
    centres = np.array([model.centre_of_mass(s) for s in np.atleast_2d(starts)])
    if np.abs(centres - centres[0]).max() > 1e-9 * model.length_scale:
        raise ValueError("scenario.starts: their centres of mass differ, so the hand goal's world frame would "
                         "depend on the start; give start shapes that share one")
    return centres[0]


def goal_body(model, goal: HandGoal) -> str:
    """The body (or frame) ``goal`` names, or its default: a planar chain's right hand, a 3D robot's last body."""
    if goal.body is not None:
        return goal.body
    return model.body_names[-1] if model.spatial else "right"


def base_matrix(model: Robot, pose) -> np.ndarray:
    """A base pose as a 4 x 4 matrix (a copy): a 3D robot's as it is, a planar one's ``(x, y, psi)`` in z = 0."""
    return np.array(pose, dtype=float) if model.spatial else planar_pose_matrix(pose)


def scene_base_pose(model: Robot, world) -> np.ndarray:
    """Where ``world`` holds the base: its base pose, or the origin for a scene without one (joint limits
    alone): ``(x, y, psi)`` in the plane, a 4 x 4 pose in 3D."""
    pose = getattr(world, "base_pose", None)
    if pose is None:
        return np.eye(4) if model.spatial else np.zeros(3)
    return np.asarray(pose, dtype=float)


def _planar_task(model, goals, base_pose: np.ndarray):
    # From the base link's centre to each hand, stretched straight.
    reaches = ((model.base_link + 0.5) * model.link_length, (model.n_links - model.base_link - 0.5) * model.link_length)
    targets = []
    for k, goal in enumerate(goals):
        if len(goal.position) != 2:
            raise ValueError(f"goal[{k}].position must have 2 entries for a planar chain, got {len(goal.position)}")
        body = goal_body(model, goal)
        if body not in HANDS:
            raise ValueError(f"goal[{k}].body must be one of {HANDS} for a planar chain, got {body!r}")
        reach, distance = reaches[HANDS.index(body)], float(np.linalg.norm(goal.position - base_pose[:2]))
        if distance > reach * (1 + 1e-12):
            raise ValueError(f"goal[{k}].position is {distance:.4g} from the base, beyond what the {body} hand can "
                             f"stretch to ({reach:.4g})")
        angle = None if goal.orientation is None else _planar_rotation_angle(goal.orientation)
        targets.append((HANDS.index(body), goal.position, angle, goal.tolerance, goal.orientation_tolerance))
    return _core.HandTask(model._chain, base_pose, targets)


def _spatial_task(model, goals, base: np.ndarray, starts):
    start_com = _start_centre(model, starts)
    rotation, origin = base[:3, :3], base[:3, 3]
    targets = []
    for k, goal in enumerate(goals):
        if len(goal.position) != 3:
            raise ValueError(f"goal[{k}].position must have 3 entries for a 3D robot, got {len(goal.position)}")
        body = goal_body(model, goal)
        if body not in model.frames:
            raise ValueError(f"goal[{k}].body must be one of the robot's bodies or frames, got {body!r}")
        index, frame = model.frames[body]
        target = rotation.T @ (goal.position - origin)  # in the base frame at the start
        # The joints' offsets down to the body, stretched in a line; a translating base adds its own excursion.
        reach = (_chain_reach(model.tree, index) + float(np.linalg.norm(frame[:3, 3]))
                 + (0.0 if start_com is None else model.length_scale))
        if np.linalg.norm(target) > reach * (1 + 1e-12):
            raise ValueError(f"goal[{k}].position is {np.linalg.norm(target):.4g} m from the base, beyond what the "
                             f"robot can stretch to ({reach:.4g} m)")
        orientation = None if goal.orientation is None else rotation.T @ goal.orientation
        targets.append((index, frame, target, orientation, goal.tolerance, goal.orientation_tolerance))
    return _core.FrameTask(model.tree, targets, start_com)


def _chain_reach(tree, body: int) -> float:
    """Sum of the joint offsets from the base down to ``body``'s frame."""
    reach = 0.0
    while body > 0:
        reach += float(np.linalg.norm(tree.placements[body - 1][:3, 3]))
        body = int(tree.parents[body - 1])
    return reach


def goal_error(model, goals, path, world=None, base_motion=None) -> GoalError:
    """The errors of ``path``'s end from ``goals`` in the world frame, with the base where the path took it.

    Independent of the task the planner used: the base is integrated along
    the whole path from the scene's pose (:meth:`zpm.Robot.integrate_base`,
    :data:`~zpm.manifold.robot.MEASURING_STEP`), or, for a path as executed,
    moved as the execution measured it, and the bodies are placed by the
    robot's own kinematics.

    Parameters
    ----------
    model : Robot
    goals : HandGoal or sequence of HandGoal
    path : array_like, shape (k, n_joints)
        Joint shapes; the last one is measured.
    world : scene, optional
        Its base pose is where the base starts (default: the origin).
    base_motion : array_like, shape (4, 4), optional
        The base's pose at the end relative to its start, as an execution
        measured it (:attr:`zpm.Execution.base_pose` ``[-1]``; planar robots in
        the z = 0 plane); default: integrated along ``path``.
    """
    model = as_robot(model)
    goals = as_goals(goals)
    path = as_array(path, "path", (None, model.n_joints))
    start = scene_base_pose(model, world)
    if base_motion is not None:
        base = base_matrix(model, start) @ as_array(base_motion, "base_motion", (4, 4))
    else:
        base = base_matrix(model, model.integrate_base(path, start, MEASURING_STEP)[-1])
    poses = base @ model.body_poses(path[-1])
    position, orientation, reached = [], [], True
    for goal in goals:
        frame = _goal_frame(model, goal, poses, path[-1], base)
        dim = len(goal.position)
        position.append(float(np.linalg.norm(frame[:dim, 3] - goal.position)))
        turned = (np.nan if goal.orientation is None else
                  float(np.linalg.norm(rotation_vector(goal.orientation @ frame[:3, :3].T))))
        orientation.append(turned)
        reached &= position[-1] <= goal.tolerance and not turned > goal.orientation_tolerance
    return GoalError(np.array(position), np.array(orientation), bool(reached))


def _goal_frame(model, goal: HandGoal, poses: np.ndarray, shape: np.ndarray, base: np.ndarray) -> np.ndarray:
    """World pose of the goal's frame: a 3D robot's body, or a planar hand at its link's free end."""
    if model.spatial:
        body, frame = model.frames[goal_body(model, goal)]
        return poses[body] @ frame
    hand = HANDS.index(goal_body(model, goal))
    frame = poses[0 if hand == 0 else model.n_links - 1].copy()
    frame[:2, 3] = (base @ np.r_[model.hand_positions(shape)[hand], 0.0, 1.0])[:2]
    return frame


def hand_goal_at(model, theta, body: str | None = None, *, with_orientation: bool = False, world=None, starts=None,
                 tolerance: float = 1e-9, orientation_tolerance: float = 1e-9) -> HandGoal:
    """The goal that shape ``theta`` reaches: ``body``'s frame where ``theta`` puts it in the plan's world frame.

    That frame is the one :func:`zpm.plan` holds the goal in: the scene's
    base pose for a robot whose base is held in place; for a zero-momentum 3D
    robot holding its attitude, the virtual manipulator (the base moves so
    that the centre of mass stays where the start shapes put it). A goal
    made here is reached by construction; whether a plan on the ZPM gets
    there is the question.

    Parameters
    ----------
    model : Robot
    theta : array_like, shape (n_joints,)
    body : str, optional
        A body or frame name (3D), ``"left"`` or ``"right"`` (planar); default as :class:`HandGoal`'s.
    with_orientation : bool
        Also fix the frame's world orientation.
    world, starts : optional
        The scene (its base pose) and start shapes, as :func:`zpm.plan` has them.
    tolerance, orientation_tolerance : float
        The goal's, as :class:`HandGoal` takes them.

    Raises
    ------
    ValueError
        Naming ``theta`` or ``body``, or as :func:`zpm.task_rank` for a robot
        or start shapes that give the goal no world frame.
    """
    model = as_robot(model)
    theta = as_array(theta, "theta", (model.n_joints,))
    _require_goal_frame(model)
    probe = HandGoal(np.zeros(3 if model.spatial else 2), body=body)
    names = tuple(model.frames) if model.spatial else HANDS
    if goal_body(model, probe) not in names:
        raise ValueError(f"body must be one of {names}, got {body!r}")
    base = base_matrix(model, scene_base_pose(model, world))
    centre = _start_centre(model, np.atleast_2d(theta) if starts is None else starts)
    if centre is not None:  # the virtual manipulator: the base moves so that the centre of mass stays
        base[:3, 3] += base[:3, :3] @ (centre - model.centre_of_mass(theta))
    frame = _goal_frame(model, probe, base @ model.body_poses(theta), theta, base)
    dim = 3 if model.spatial else 2
    return HandGoal(frame[:dim, 3], frame[:3, :3] if as_bool(with_orientation, "with_orientation") else None, body=body,
                    tolerance=tolerance, orientation_tolerance=orientation_tolerance)


def task_rank(model, theta, goal, rank_tolerance: float = DEFAULT_RANK_TOLERANCE, world=None, starts=None) -> TaskRank:
    """How the ZPM reaches a goal region at ``theta``: the rank and singular values of J N.

    J is the goal's task Jacobian (world frame, base held as a plan holds
    it), N an orthonormal basis of the ZPM at ``theta``. Where J N has full
    row rank the hands move onto the region by horizontal motion alone, no
    loop needed (Nenchev's reaction null space): the region is reached
    locally. Where it does not (more task rows than ZPM directions, or a
    singular shape), what is missing takes brackets, an exact connection.

    Parameters
    ----------
    model : Robot
    theta : array_like, shape (n_joints,)
    goal : HandGoal or sequence of HandGoal
    rank_tolerance : float
        Singular values at or below this times the largest count as zero, in [1e-16, 0.5].
    world, starts : optional
        The scene (its base pose) and start shapes, as :func:`zpm.plan` has them.
    """
    model = as_robot(model)
    theta = as_array(theta, "theta", (model.n_joints,))
    tolerance = as_rank_tolerance(rank_tolerance)
    task = task_core(model, as_goals(goal), world, np.atleast_2d(theta) if starts is None else starts)
    values = np.asarray(_core.task_reach(model._perturbation_core(), task, theta, tolerance))
    rank = int(np.sum(values > tolerance * values[0])) if values.size else 0
    return TaskRank(rank, task.n_rows, values)


@dataclass(frozen=True)
class TaskRank:
    """What :func:`task_rank` returns.

    Attributes
    ----------
    rank : int
        Numerical rank of J N.
    rows : int
        The task's rows: 2 per planar position, 1 per planar angle, 3 per 3D position or orientation.
    singular_values : numpy.ndarray
        Of J N, descending.
    """

    rank: int
    rows: int
    singular_values: np.ndarray

    @property
    def reached_locally(self) -> bool:
        """Whether J N has full row rank: horizontal steering alone can reach the region from here."""
        return self.rank == self.rows

    @property
    def conditioning(self) -> float:
        """sigma_min / sigma_max over the task's rows (0 where J N lacks rank)."""
        values = self.singular_values
        return float(values[self.rows - 1] / values[0]) if self.reached_locally and values.size else 0.0
