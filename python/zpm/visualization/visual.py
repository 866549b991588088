"""A scene as triangle meshes on its bodies, and the bodies' world poses along a motion: what
:func:`zpm.view` and :func:`zpm.render` draw.

A 3D robot is drawn with its collision shapes (a URDF's collision geometry, a
satellite's bus); rod chains, which have none, as cylinders between their
joints. A planar chain is drawn in the z = 0 plane: its links are their
collision capsules extruded along z, its circular obstacles cylinders and its
hands' targets small spheres. The base moves as integrated along a path
(:func:`zpm.integrate_base`) or
as simulated in an execution (:func:`zpm.simulate`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, cast

import numpy as np

from .._validation import as_array, as_int
from ..planar.collision import CollisionWorld
from ..spatial.collision import SpatialCollisionWorld
from ..poses import planar_pose_matrix
from ..manifold.robot import Robot, is_robot

if TYPE_CHECKING:
    from ..planar.models import ChainModel
    from ..spatial.robots import FreeFloatingRobot

ROBOT_COLOUR = (70, 130, 180)
BASE_COLOUR = (90, 90, 90)
OBSTACLE_COLOUR = (205, 92, 70)
TARGET_COLOUR = (235, 180, 30)

MAX_FRAMES = 300
"""Frames a motion is sampled at, at most: enough for a smooth slider and GIF, few enough to send at once."""


@dataclass(frozen=True)
class Part:
    """A triangle mesh fixed to a body (``body`` >= 0, vertices in the body's frame) or to the world (-1)."""

    name: str
    vertices: np.ndarray
    faces: np.ndarray
    colour: tuple[int, int, int]
    body: int


@dataclass(frozen=True)
class Motion:
    """A scene's bodies along a motion, one row per frame.

    Attributes
    ----------
    t : numpy.ndarray, shape (k,)
        Time of each frame: seconds for a trajectory or an execution, joint-space arc length (rad) for a path.
    time_unit : str
        ``"s"`` or ``"rad"``.
    q : numpy.ndarray, shape (k, n)
        Joint angles.
    body_poses : numpy.ndarray, shape (k, n_bodies, 4, 4)
        World pose of every body; planar links in the z = 0 plane.
    base : int
        The base body's index.
    """

    t: np.ndarray
    time_unit: str
    q: np.ndarray
    body_poses: np.ndarray
    base: int

    @property
    def base_poses(self) -> np.ndarray:
        """World pose of the base at each frame, (k, 4, 4)."""
        return self.body_poses[:, self.base]

    def frame_at(self, fraction: float) -> int:
        """The frame nearest ``fraction`` (0 the start, 1 the end) of the motion's duration."""
        t = self.t[0] + fraction * (self.t[-1] - self.t[0])
        return int(np.argmin(np.abs(self.t - t)))


@dataclass(frozen=True)
class SceneGeometry:
    """What a scene draws: its robot's parts on bodies, the world's parts, and how to pose the bodies."""

    robot: Robot
    parts: tuple[Part, ...]
    base_pose: np.ndarray
    rest: np.ndarray

    @property
    def spatial(self) -> bool:
        return self.robot.spatial

    @property
    def n_joints(self) -> int:
        return self.robot.n_joints

    @property
    def length_scale(self) -> float:
        """The robot's size: reach for a 3D robot, body length for a planar chain."""
        return self.robot.length_scale

    def body_poses(self, q: np.ndarray, base_poses: np.ndarray) -> np.ndarray:
        """World poses of every body, (k, n_bodies, 4, 4), for shapes ``q`` (k, n) and world base poses (k, 4, 4)."""
        local = np.stack([self.robot.body_poses(row) for row in q])
        return base_poses[:, None] @ local

    def path_motion(self, path) -> Motion:
        """The motion along a path's rows (linear between them), resampled uniformly in arc length."""
        path = as_array(path, "path", (None, self.n_joints))
        if len(path) == 0:
            raise ValueError("path must have at least one row")
        arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(path, axis=0), axis=1))])
        if arc[-1] > 0.0:
            s = np.unique(np.concatenate([arc, np.linspace(0.0, arc[-1], MAX_FRAMES)]))
            rows = np.column_stack([np.interp(s, arc, path[:, j]) for j in range(self.n_joints)])
        else:
            s, rows = arc[:1], path[:1]
        frames = _frames(len(s))
        base = self._integrated_base(rows)
        return Motion(s[frames], "rad", rows[frames], self.body_poses(rows[frames], base[frames]), self._base_body)

    def timed_motion(self, t, q, base_poses=None) -> Motion:
        """The motion of timed samples ``q`` at ``t``; the base as integrated along them, or at ``base_poses``
        (relative to the start, as :class:`zpm.Execution` gives them)."""
        t = as_array(t, "t", (None,))
        q = as_array(q, "q", (len(t), self.n_joints))
        if len(t) == 0 or np.any(np.diff(t) < 0.0):
            raise ValueError("t must be a non-empty non-decreasing array")
        if base_poses is None:
            world = self._integrated_base(q)
        else:
            world = self._world_base() @ as_array(base_poses, "base_pose", (len(t), 4, 4))
        frames = _frames(len(t))
        return Motion(t[frames], "s", q[frames], self.body_poses(q[frames], world[frames]), self._base_body)

    @property
    def _base_body(self) -> int:
        return self.robot.base_body

    def _world_base(self) -> np.ndarray:
        if self.spatial:
            return self.base_pose
        return planar_pose_matrix(self.base_pose)

    def _integrated_base(self, rows: np.ndarray) -> np.ndarray:
        poses = self.robot.integrate_base(rows, self.base_pose)
        return poses if self.spatial else planar_pose_matrix(poses)


def _frames(count: int, at_most: int = MAX_FRAMES) -> np.ndarray:
    """At most ``at_most`` indices into ``count`` samples, evenly spread, first and last included."""
    return np.unique(np.linspace(0, count - 1, min(count, at_most)).round().astype(int))


def scene_geometry(scene) -> SceneGeometry:
    """The parts and base pose of ``scene``: a planning scenario (planar or 3D), a collision world, or a robot alone.

    Raises
    ------
    ValueError
        If ``scene`` is none of those.
    """
    model = getattr(scene, "model", None)
    world: Any = getattr(scene, "world", None)
    if isinstance(scene, (CollisionWorld, SpatialCollisionWorld)):
        world, model = scene, getattr(scene, "robot", None) or getattr(scene, "model")
    elif is_robot(scene):
        model = scene
    if is_robot(model) and model.spatial:
        parts = _robot_parts(cast("FreeFloatingRobot", model))
        base_pose = np.eye(4)
        if isinstance(world, SpatialCollisionWorld):
            base_pose = np.asarray(world.base_pose)
            parts += [_shape_part(f"obstacle_{k}", shape, OBSTACLE_COLOUR, -1)
                      for k, shape in enumerate(world.obstacles)]
        return SceneGeometry(model, tuple(parts), base_pose, _rest(scene, model))
    if is_robot(model):
        model = cast("ChainModel", model)
        planar = isinstance(world, CollisionWorld)
        radius = world.link_radius if planar else 0.02 * model.length_scale
        height = 2.0 * radius
        parts = [Part(f"link_{i}", _stadium(model.link_length, radius, height),
                      _stadium_faces(), BASE_COLOUR if i == model.base_link else ROBOT_COLOUR, i)
                 for i in range(model.n_links)]
        if planar:
            for k, (x, y, r) in enumerate(np.asarray(world.obstacles)):
                vertices, faces = _cylinder(r, 3.0 * height)
                parts.append(Part(f"obstacle_{k}", vertices + [x, y, 0.0], faces, OBSTACLE_COLOUR, -1))
        for k, target in enumerate(np.asarray(getattr(scene, "targets", np.zeros((0, 2))))):
            vertices, faces = _sphere(1.5 * radius)
            parts.append(Part(f"target_{k}", vertices + [target[0], target[1], 0.0], faces, TARGET_COLOUR, -1))
        base_pose = np.asarray(world.base_pose if planar else getattr(scene, "base_pose", (0.0, 0.0, 0.0)))
        return SceneGeometry(model, tuple(parts), base_pose, _rest(scene, model))
    raise ValueError("scene must be a zpm scenario, a CollisionWorld, a SpatialCollisionWorld, a FreeFloatingRobot "
                     f"or a chain model, got {type(scene).__name__}")


def _rest(scene, model) -> np.ndarray:
    """The shape a scene shows without a path: a scenario's goal, else zero."""
    goal = getattr(scene, "goal", None)
    return np.zeros(model.n_joints) if goal is None else np.asarray(goal, dtype=float)


def motion(geometry: SceneGeometry, path=None, execution=None) -> Motion:
    """The motion to show: an execution's, a path's (array of rows, :class:`zpm.PlanResult` or
    :class:`zpm.Trajectory`), or the scene standing still in its goal shape (or at zero) if neither.

    Raises
    ------
    ValueError
        For both or a path of another robot's joint count.
    """
    from ..planning import PlanResult
    from ..execution import Execution
    from ..execution.timing import Trajectory

    if path is not None and execution is not None:
        raise ValueError("path and execution: give one of them, not both")
    if execution is not None:
        if not isinstance(execution, Execution):
            raise ValueError(f"execution must be a zpm.Execution (from zpm.simulate), got {type(execution).__name__}")
        return geometry.timed_motion(execution.t, execution.q, execution.base_pose)
    if isinstance(path, Trajectory):
        return geometry.timed_motion(path.t, path.q)
    if isinstance(path, PlanResult):
        if not path.solved:
            raise ValueError("path: the plan did not solve")
        path = path.path
    if path is None:
        return geometry.path_motion(geometry.rest[None])
    return geometry.path_motion(path)


def _robot_parts(robot: FreeFloatingRobot) -> list[Part]:
    if robot.collision_shapes:
        return [_shape_part(f"shape_{k}", shape, BASE_COLOUR if shape.body == 0 else ROBOT_COLOUR, int(shape.body))
                for k, shape in enumerate(robot.collision_shapes)]
    # Rod chains carry no shapes: a cylinder from each body's origin to its children's joints (or its centre
    # of mass and as far again, for a leaf).
    tree = robot.tree
    parents, placements = np.asarray(tree.parents, dtype=int), np.asarray(tree.placements)
    radius = 0.025 * robot.length_scale
    parts = []
    for body in range(robot.n_bodies):
        ends = [placements[j][:3, 3] for j in np.flatnonzero(parents == body)] or [2.0 * np.asarray(tree.coms[body])]
        for k, end in enumerate(ends):
            length = float(np.linalg.norm(end))
            if length < 1e-12:
                continue
            vertices, faces = _cylinder(radius, length)
            vertices = vertices + [0.0, 0.0, 0.5 * length]
            parts.append(Part(f"rod_{body}_{k}", vertices @ _rotation_onto(end / length).T, faces,
                              BASE_COLOUR if body == 0 else ROBOT_COLOUR, body))
    return parts


def _shape_part(name: str, shape, colour, body: int) -> Part:
    kind = str(shape.kind).split(".")[-1].lower()
    size = np.asarray(shape.size)
    if kind == "box":
        vertices, faces = _box(size)
    elif kind == "sphere":
        vertices, faces = _sphere(size[0])
    elif kind == "cylinder":
        vertices, faces = _cylinder(size[0], size[1])
    elif kind == "capsule":
        vertices, faces = _sphere(size[0], stretch=size[1])
    else:
        vertices, faces = np.asarray(shape.vertices, dtype=float), np.asarray(shape.triangles, dtype=int)
    placement = np.asarray(shape.placement)
    return Part(name, vertices @ placement[:3, :3].T + placement[:3, 3], faces, colour, body)


def _rotation_onto(direction: np.ndarray) -> np.ndarray:
    """A rotation taking the z axis onto the unit ``direction``."""
    z = np.array([0.0, 0.0, 1.0])
    axis = np.cross(z, direction)
    sine, cosine = np.linalg.norm(axis), float(z @ direction)
    if sine < 1e-12:
        return np.eye(3) if cosine > 0.0 else np.diag([1.0, -1.0, -1.0])
    k = axis / sine
    cross = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    return np.eye(3) + sine * cross + (1.0 - cosine) * cross @ cross


def _box(size) -> tuple[np.ndarray, np.ndarray]:
    corners = np.array([[x, y, z] for x in (-0.5, 0.5) for y in (-0.5, 0.5) for z in (-0.5, 0.5)]) * size
    faces = np.array([[0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5], [0, 4, 5], [0, 5, 1],
                      [2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3]])
    return corners, faces


SEGMENTS = 24


def _sphere(radius: float, stretch: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """A UV sphere; with ``stretch`` its halves moved apart along z by that much: a capsule."""
    rings, segments = SEGMENTS // 2, SEGMENTS
    polar = np.linspace(0.0, np.pi, rings + 1)
    azimuth = np.linspace(0.0, 2.0 * np.pi, segments, endpoint=False)
    p, a = np.meshgrid(polar, azimuth, indexing="ij")
    vertices = radius * np.stack([np.sin(p) * np.cos(a), np.sin(p) * np.sin(a), np.cos(p)], axis=-1).reshape(-1, 3)
    vertices[:, 2] += np.where(np.repeat(polar, segments) <= 0.5 * np.pi, 0.5, -0.5) * stretch
    faces = []
    for i in range(rings):
        for j in range(segments):
            a0, a1 = i * segments + j, i * segments + (j + 1) % segments
            b0, b1 = a0 + segments, a1 + segments
            faces += [[a0, b0, b1], [a0, b1, a1]]
    return vertices, np.array(faces)


def _cylinder(radius: float, length: float) -> tuple[np.ndarray, np.ndarray]:
    """A closed cylinder along z, centred."""
    return _prism(radius * np.column_stack([np.cos(_ANGLES), np.sin(_ANGLES)]), length)


_ANGLES = np.linspace(0.0, 2.0 * np.pi, SEGMENTS, endpoint=False)


def _stadium(length: float, radius: float, height: float) -> np.ndarray:
    """Vertices of a planar link: its capsule's outline (a segment of ``length`` along x swept by ``radius``)
    extruded to ``height``."""
    half = np.linspace(-0.5 * np.pi, 0.5 * np.pi, SEGMENTS // 2 + 1)
    outline = np.vstack([np.column_stack([0.5 * length + radius * np.cos(half), radius * np.sin(half)]),
                         np.column_stack([-0.5 * length - radius * np.cos(half), -radius * np.sin(half)])])
    return _prism(outline, height)[0]


def _stadium_faces() -> np.ndarray:
    return _prism_faces(2 * (SEGMENTS // 2 + 1))


def _prism(outline: np.ndarray, height: float) -> tuple[np.ndarray, np.ndarray]:
    """A convex outline (m, 2), counter-clockwise, extruded from -height/2 to height/2 along z, closed by fans."""
    m = len(outline)
    bottom = np.column_stack([outline, np.full(m, -0.5 * height)])
    top = np.column_stack([outline, np.full(m, 0.5 * height)])
    return np.vstack([bottom, top]), _prism_faces(m)


def _prism_faces(m: int) -> np.ndarray:
    sides = [[j, (j + 1) % m, m + (j + 1) % m] for j in range(m)] + [[j, m + (j + 1) % m, m + j] for j in range(m)]
    caps = [[0, j + 1, j] for j in range(1, m - 1)] + [[m, m + j, m + j + 1] for j in range(1, m - 1)]
    return np.array(sides + caps)


def rotation_quaternion(rotation: np.ndarray) -> np.ndarray:
    """The unit quaternion ``(w, x, y, z)`` of a rotation matrix (Shepperd's method: stable at every angle)."""
    r = np.asarray(rotation)
    trace = np.trace(r)
    k = int(np.argmax([trace, r[0, 0], r[1, 1], r[2, 2]]))
    if k == 0:
        w = 0.5 * np.sqrt(1.0 + trace)
        q = [w, (r[2, 1] - r[1, 2]) / (4 * w), (r[0, 2] - r[2, 0]) / (4 * w), (r[1, 0] - r[0, 1]) / (4 * w)]
    else:
        i, j, l = k - 1, k % 3, (k + 1) % 3
        v = np.zeros(3)
        v[i] = 0.5 * np.sqrt(1.0 + r[i, i] - r[j, j] - r[l, l])
        v[j] = (r[j, i] + r[i, j]) / (4 * v[i])
        v[l] = (r[l, i] + r[i, l]) / (4 * v[i])
        q = [(r[l, j] - r[j, l]) / (4 * v[i]), *v]
    return np.asarray(q) / np.linalg.norm(q)


def world_vertices(part: Part, poses: np.ndarray) -> np.ndarray:
    """A part's vertices in the world at one frame's body poses (n_bodies, 4, 4)."""
    if part.body < 0:
        return part.vertices
    g = poses[part.body]
    return part.vertices @ g[:3, :3].T + g[:3, 3]


def bounds(geometry: SceneGeometry, motion: Motion, samples: int = 12) -> tuple[np.ndarray, np.ndarray]:
    """Lower and upper corners of everything drawn, over ``samples`` frames of the motion."""
    samples = as_int(samples, "samples", minimum=1, maximum=10_000)
    drawn = [world_vertices(part, motion.body_poses[k]) for k in
             _frames(len(motion.t), samples) for part in geometry.parts]
    points = np.vstack(drawn + [motion.base_poses[:, :3, 3]])
    return points.min(axis=0), points.max(axis=0)
