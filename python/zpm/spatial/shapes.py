"""Collision shapes for 3D scenes: obstacles in the world frame, or bodies fixed to a robot's base.

Each function returns a compiled shape placed by ``pose``: a 4 x 4 homogeneous
transform, or a translation (3,) with no rotation; identity by default.
Cylinders and capsules have their axis along the local z, centred. Meshes
count as their convex hull in collision checks (a superset: no contact is
missed).
"""

from __future__ import annotations

import os

import numpy as np

from .. import _core
from .._validation import as_array, as_positive


def _pose(pose) -> np.ndarray:
    if pose is None:
        return np.eye(4)
    array = np.asarray(pose, dtype=float)
    if array.shape == (3,):
        placed = np.eye(4)
        placed[:3, 3] = as_array(array, "pose", (3,))
        return placed
    return as_array(array, "pose", (4, 4))


def _shape(kind: str, size, pose, vertices=None, triangles=None):
    try:
        return _core.CollisionShape(kind, 0, _pose(pose), np.asarray(size, dtype=float), vertices, triangles)
    except ValueError as error:
        raise ValueError(f"{kind}: {error}") from None


def sphere(radius: float, pose=None):
    """A sphere of ``radius`` centred at the pose's origin."""
    return _shape("sphere", [as_positive(radius, "radius"), 0.0, 0.0], pose)


def box(size, pose=None):
    """A box of edge lengths ``size`` (x, y, z), centred."""
    return _shape("box", as_array(size, "size", (3,)), pose)


def cylinder(radius: float, length: float, pose=None):
    """A cylinder of ``radius`` and ``length`` along the local z, centred."""
    return _shape("cylinder", [as_positive(radius, "radius"), as_positive(length, "length"), 0.0], pose)


def capsule(radius: float, length: float, pose=None):
    """A capsule: the segment of ``length`` along the local z, centred, swept by a sphere of ``radius``."""
    return _shape("capsule", [as_positive(radius, "radius"), as_positive(length, "length"), 0.0], pose)


def mesh(vertices, triangles, pose=None):
    """A triangle mesh: ``vertices`` (k, 3), ``triangles`` (m, 3) vertex indices."""
    vertices = as_array(vertices, "vertices", (None, 3))
    triangles = np.asarray(triangles)
    if triangles.ndim != 2 or triangles.shape[1] != 3 or not np.issubdtype(triangles.dtype, np.integer):
        raise TypeError("triangles must be an (m, 3) array of integers")
    return _shape("mesh", [0.0, 0.0, 0.0], pose, vertices, triangles.astype(np.int32))


def load_stl(path: str | os.PathLike, scale: float = 1.0, pose=None):
    """A mesh read from a binary or ASCII STL file, every coordinate times ``scale``."""
    try:
        read = _core.load_stl(os.fspath(path), np.full(3, as_positive(scale, "scale")))
    except ValueError as error:
        raise ValueError(f"path: {error}") from None
    return mesh(read.vertices, read.triangles, pose)
