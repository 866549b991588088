"""Robots from MJCF, read through MuJoCo's own compiler (``pip install zpm[sim]``).

MuJoCo compiles the file (defaults, includes, ``fullinertia``, meshes); this
module reads the compiled model: bodies, their inertias (diagonal in each
body's inertial frame), hinge anchors and axes, joint ranges, and the geoms
that collide. A body welded to its parent (no joint, or only joints that are
not planned, locked at 0) is merged into it by the parallel-axis theorem, its
name kept as a frame a :class:`~zpm.HandGoal` can name. Armature is left out:
MuJoCo adds it to the joints' own diagonal of the mass matrix, never to the
base's coupling, so the zero-momentum map does not see it.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from typing import Sequence

import numpy as np

from .. import _core
from .shapes import box, capsule, cylinder, mesh, sphere

UNLIMITED = np.pi
"""The range (+-rad) given to hinges MJCF leaves unlimited, as zpm gives URDF's continuous joints."""


@dataclass
class _Body:
    """A rigid body of the zpm tree being built: what MuJoCo bodies it merges, and their mass properties."""

    parent: int
    placement: np.ndarray = field(default_factory=lambda: np.eye(4))
    axis: np.ndarray = field(default_factory=lambda: np.zeros(3))
    mass: float = 0.0
    moment: np.ndarray = field(default_factory=lambda: np.zeros(3))  # sum of m c
    second: np.ndarray = field(default_factory=lambda: np.zeros((3, 3)))  # sum of I_c + m (|c|^2 I - c c^T)

    def add(self, mass: float, centre: np.ndarray, inertia: np.ndarray) -> None:
        self.mass += mass
        self.moment += mass * centre
        self.second += inertia + mass * (centre @ centre * np.eye(3) - np.outer(centre, centre))

    def centre(self) -> np.ndarray:
        return self.moment / self.mass if self.mass > 0.0 else np.zeros(3)

    def inertia(self) -> np.ndarray:
        """About the centre of mass: the parallel-axis theorem backwards."""
        c = self.centre()
        return self.second - self.mass * (c @ c * np.eye(3) - np.outer(c, c))


def _pose(rotation: np.ndarray, translation) -> np.ndarray:
    pose = np.eye(4)
    pose[:3, :3], pose[:3, 3] = rotation, translation
    return pose


def read_mjcf(path: str | os.PathLike, base_body: str | None = None, joints: Sequence[str] | None = None,
              components: Sequence[str] | None = None, collision: bool = True):
    """The FreeFloatingRobot of an MJCF file; see :meth:`zpm.FreeFloatingRobot.from_mjcf`."""
    from .robots import SPATIAL_COMPONENTS, FreeFloatingRobot

    try:
        import mujoco
    except ImportError:
        raise ImportError("FreeFloatingRobot.from_mjcf needs MuJoCo 3 (pip install 'zpm[sim]')") from None
    try:
        model = mujoco.MjModel.from_xml_path(os.fspath(path))
    except ValueError as error:
        raise ValueError(f"path: MuJoCo could not compile {os.fspath(path)!r}: {error}") from None
    names = [mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, i) or f"body_{i}" for i in range(model.nbody)]
    joint_names = [mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, j) or f"joint_{j}" for j in range(model.njnt)]
    free, hinge = mujoco.mjtJoint.mjJNT_FREE, mujoco.mjtJoint.mjJNT_HINGE
    base = _base(model, names, base_body, free)
    subtree = [i for i in range(model.nbody) if _descends(model, i, base)]
    hinges = [j for j in range(model.njnt) if model.jnt_type[j] == hinge and model.jnt_bodyid[j] in subtree]
    if joints is None:
        planned = hinges
    else:
        unknown = [name for name in joints if name not in [joint_names[j] for j in hinges]]
        if unknown:
            raise ValueError(f"joints: {unknown[0]!r} is not a hinge joint below {names[base]!r}")
        planned = [j for j in hinges if joint_names[j] in joints]

    bodies = [_Body(parent=-1)]
    body_names = [names[base]]
    owner = {base: (0, np.eye(4))}  # MuJoCo body -> (zpm body, its frame in that body's frame)
    frames = {names[base]: (0, np.eye(4))}
    for i in subtree[1:]:
        p = int(model.body_parentid[i])
        parent, in_parent = owner[p]
        rotation = np.zeros(9)
        mujoco.mju_quat2Mat(rotation, model.body_quat[i])
        frame = in_parent @ _pose(rotation.reshape(3, 3), model.body_pos[i])
        own = [j for j in range(model.body_jntadr[i], model.body_jntadr[i] + model.body_jntnum[i]) if j in planned]
        others = [j for j in range(model.body_jntadr[i], model.body_jntadr[i] + model.body_jntnum[i])
                  if j not in planned and model.jnt_type[j] != hinge]
        if others or len(own) > 1:
            raise ValueError(f"path: body {names[i]!r} moves by other than one planned hinge; zpm plans revolute "
                             "joints, one per body")
        if own:
            j = own[0]
            # zpm's body frame sits on the joint's anchor, with MuJoCo's body axes: the hinge turns about its origin.
            anchor = frame @ _pose(np.eye(3), model.jnt_pos[j])
            bodies.append(_Body(parent=parent, placement=anchor, axis=np.array(model.jnt_axis[j], dtype=float)))
            body_names.append(names[i])
            owner[i] = (len(bodies) - 1, _pose(np.eye(3), -np.asarray(model.jnt_pos[j])))
        else:
            owner[i] = (parent, frame)
        frames[names[i]] = owner[i]
    for i in subtree:
        body, frame = owner[i]
        rotation = np.zeros(9)
        mujoco.mju_quat2Mat(rotation, model.body_iquat[i])
        axes = frame[:3, :3] @ rotation.reshape(3, 3)
        centre = frame[:3, :3] @ model.body_ipos[i] + frame[:3, 3]
        bodies[body].add(float(model.body_mass[i]), centre, axes @ np.diag(model.body_inertia[i]) @ axes.T)

    moving = bodies[1:]
    tree = _core.SpatialTree(np.array([b.parent for b in moving], dtype=float),
                             np.array([b.placement for b in moving]).reshape(-1, 4, 4),
                             np.array([b.axis for b in moving]).reshape(-1, 3),
                             np.array([b.mass for b in bodies]), np.array([b.centre() for b in bodies]),
                             np.array([b.inertia() for b in bodies]))
    planned_names = [joint_names[j] for j in planned]
    limits = np.array([model.jnt_range[j] if model.jnt_limited[j] else (-UNLIMITED, UNLIMITED) for j in planned])
    shapes = _collision_shapes(mujoco, model, subtree, owner) if collision else ()
    from .robots import _component_mask

    robot = FreeFloatingRobot.__new__(FreeFloatingRobot)
    robot._init(tree, planned_names, body_names,
                _core.spatial_zero_momentum(tree, _component_mask(components or SPATIAL_COMPONENTS,
                                                                  SPATIAL_COMPONENTS)),
                shapes, limits.reshape(-1, 2), None, frames=frames)
    return robot


def _base(model, names: list[str], base_body: str | None, free) -> int:
    if base_body is not None:
        if base_body not in names:
            raise ValueError(f"base_body: {base_body!r} is not a body of the file")
        return names.index(base_body)
    floating = [int(model.jnt_bodyid[j]) for j in range(model.njnt) if model.jnt_type[j] == free]
    if len(floating) != 1:
        raise ValueError(f"base_body: the file has {len(floating)} bodies with a free joint; name the base")
    return floating[0]


def _descends(model, body: int, ancestor: int) -> bool:
    while body != ancestor and body > 0:
        body = int(model.body_parentid[body])
    return body == ancestor


def _collision_shapes(mujoco, model, subtree: list[int], owner: dict) -> tuple:
    """The geoms of the robot's bodies that collide (contype or conaffinity set), on the zpm bodies."""
    kinds = {mujoco.mjtGeom.mjGEOM_BOX: "box", mujoco.mjtGeom.mjGEOM_SPHERE: "sphere",
             mujoco.mjtGeom.mjGEOM_CAPSULE: "capsule", mujoco.mjtGeom.mjGEOM_CYLINDER: "cylinder",
             mujoco.mjtGeom.mjGEOM_MESH: "mesh"}
    shapes = []
    for g in range(model.ngeom):
        body = int(model.geom_bodyid[g])
        if body not in subtree or not (model.geom_contype[g] or model.geom_conaffinity[g]):
            continue
        kind = kinds.get(int(model.geom_type[g]))
        if kind is None:
            raise ValueError(f"path: geom {g} is of a type zpm does not check for collisions "
                             f"({int(model.geom_type[g])}); give it contype=0 conaffinity=0 to leave it out")
        zpm_body, frame = owner[body]
        rotation = np.zeros(9)
        mujoco.mju_quat2Mat(rotation, model.geom_quat[g])
        placement = frame @ _pose(rotation.reshape(3, 3), model.geom_pos[g])
        size = np.asarray(model.geom_size[g], dtype=float)
        if kind == "box":
            shape = box(2.0 * size, placement)
        elif kind == "sphere":
            shape = sphere(size[0], placement)
        elif kind == "capsule":
            shape = capsule(size[0], 2.0 * size[1], placement)
        elif kind == "cylinder":
            shape = cylinder(size[0], 2.0 * size[1], placement)
        else:
            data = int(model.geom_dataid[g])
            start, count = model.mesh_vertadr[data], model.mesh_vertnum[data]
            first, faces = model.mesh_faceadr[data], model.mesh_facenum[data]
            shape = mesh(model.mesh_vert[start:start + count], model.mesh_face[first:first + faces], placement)
        shapes.append(_core.CollisionShape(shape.kind, zpm_body, shape.placement, shape.size, shape.vertices,
                                           shape.triangles))
    return tuple(shapes)
