"""Poses of bases and bodies: rotation vectors in 3D, planar poses as homogeneous matrices."""

from __future__ import annotations

import numpy as np


def turned_angles(poses: np.ndarray) -> np.ndarray:
    """The angle (rad, in [0, pi]) of each rotation in ``poses``: homogeneous poses (shape (k, 4, 4)) or
    rotation matrices (shape (k, 3, 3))."""
    return np.array([np.linalg.norm(rotation_vector(g[:3, :3])) for g in poses])


def rotation_vector(rotation: np.ndarray) -> np.ndarray:
    """The axis times the angle (rad, in [0, pi]) of a rotation matrix, accurate at every angle."""
    w = 0.5 * np.array([rotation[2, 1] - rotation[1, 2], rotation[0, 2] - rotation[2, 0],
                        rotation[1, 0] - rotation[0, 1]])
    sine, cosine = np.linalg.norm(w), 0.5 * (np.trace(rotation) - 1.0)
    angle = np.arctan2(sine, cosine)
    if cosine > 0.0 or sine > 1e-3:  # the axis w / sine keeps its digits
        return w * (angle / sine) if sine > 0.0 else w
    # Near pi, w vanishes: the axis is the column of (R + I) / 2 = a a^T with the largest diagonal.
    symmetric = 0.5 * (rotation + np.eye(3))
    k = int(np.argmax(np.diag(symmetric)))
    axis = symmetric[:, k] / np.sqrt(symmetric[k, k])
    return axis * (angle if axis @ w >= 0.0 else -angle)


def planar_pose_matrix(pose) -> np.ndarray:
    """Homogeneous 4 x 4 matrices of planar poses ``(x, y, psi)`` (shape (..., 3)), in the z = 0 plane: (..., 4, 4)."""
    pose = np.asarray(pose, dtype=float)
    c, s = np.cos(pose[..., 2]), np.sin(pose[..., 2])
    g = np.zeros(pose.shape[:-1] + (4, 4))
    g[..., 0, 0], g[..., 0, 1], g[..., 1, 0], g[..., 1, 1] = c, -s, s, c
    g[..., 0, 3], g[..., 1, 3], g[..., 2, 2], g[..., 3, 3] = pose[..., 0], pose[..., 1], 1.0, 1.0
    return g
