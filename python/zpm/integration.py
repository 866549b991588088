"""Base reconstruction: where the base goes when the joints follow a path."""

from __future__ import annotations

import numpy as np

from . import _core
from ._validation import as_array, as_positive
from .planar.models import ChainModel

DEFAULT_MAX_STEP = 1e-2
"""Default substep bound (rad, joint-space norm) of :func:`integrate_base`."""


def integrate_base(model: ChainModel, path, base_pose=(0.0, 0.0, 0.0), max_step: float | None = None) -> np.ndarray:
    """World poses of the base along a piecewise-linear joint path.

    Integrates ``g_dot = g * hat(xi)``, ``xi = P(theta) theta_dot`` (the base
    body velocity), with linear interpolation between consecutive rows of
    ``path`` as the executed motion. Each segment is cut into equal substeps
    of joint-space length at most ``max_step``; each substep is a fourth-order
    Magnus step (two Gauss points, exact SE(2) exponential), so the error falls
    as ``max_step**4``.

    Parameters
    ----------
    model : ChainModel
        The chain and its perturbation map.
    path : array_like, shape (k, n_joints)
        Shapes (rad), one per row, k >= 1.
    base_pose : array_like, shape (3,)
        World pose ``(x, y, psi)`` of the base at ``path[0]``.
    max_step : float, optional
        Substep bound in rad; default :data:`DEFAULT_MAX_STEP`.

    Returns
    -------
    numpy.ndarray, shape (k, 3)
        World pose ``(x, y, psi)`` of the base at each row of ``path``; psi is
        not wrapped.
    """
    if not isinstance(model, ChainModel):
        raise TypeError(f"model must be a zpm chain model, got {type(model).__name__}")
    path = as_array(path, "path", (None, model.n_joints))
    if path.shape[0] == 0:
        raise ValueError("path must have at least one row")
    base_pose = as_array(base_pose, "base_pose", (3,))
    step = DEFAULT_MAX_STEP if max_step is None else as_positive(max_step, "max_step")
    return _core.integrate_base(model._core, path, base_pose, step)  # the core refuses paths too long for step


def planar_pose_matrix(pose) -> np.ndarray:
    """Homogeneous 4 x 4 matrices of planar poses ``(x, y, psi)`` (shape (..., 3)), in the z = 0 plane: (..., 4, 4)."""
    pose = np.asarray(pose, dtype=float)
    c, s = np.cos(pose[..., 2]), np.sin(pose[..., 2])
    g = np.zeros(pose.shape[:-1] + (4, 4))
    g[..., 0, 0], g[..., 0, 1], g[..., 1, 0], g[..., 1, 1] = c, -s, s, c
    g[..., 0, 3], g[..., 1, 3], g[..., 2, 2], g[..., 3, 3] = pose[..., 0], pose[..., 1], 1.0, 1.0
    return g
