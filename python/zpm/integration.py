"""Base reconstruction: where the base goes when the joints follow a path."""

from __future__ import annotations

import numpy as np

from . import _core
from ._validation import as_array, as_positive
from .planar.models import ChainModel

DEFAULT_MAX_STEP = 1e-2
"""Default substep bound (rad, joint-space norm) of :func:`integrate_base`."""


def integrate_base(model, path, base_pose=None, max_step: float | None = None) -> np.ndarray:
    """World poses of the base along a piecewise-linear joint path, planar or 3D.

    Integrates ``g_dot = g * hat(xi)``, ``xi = P(q) q_dot`` (the base body
    velocity), with linear interpolation between consecutive rows of ``path``
    as the executed motion. Each segment is cut into equal substeps of
    joint-space length at most ``max_step``; each substep is a fourth-order
    Magnus step (two Gauss points, the group's exact exponential), so the
    error falls as ``max_step**4``. One integrator in the core serves both
    groups; the poses come back in the group's own form.

    Parameters
    ----------
    model : ChainModel or FreeFloatingRobot
        A planar chain model (base on SE(2)) or a 3D robot (base on SE(3)).
    path : array_like, shape (k, n_joints)
        Joint configurations (rad), one per row, k >= 1.
    base_pose : array_like, optional
        World pose of the base at ``path[0]``: ``(x, y, psi)`` for a planar
        model (default zeros), a 4 x 4 homogeneous matrix for a 3D robot
        (default identity).
    max_step : float, optional
        Substep bound in rad; default :data:`DEFAULT_MAX_STEP`.

    Returns
    -------
    numpy.ndarray
        Planar: shape (k, 3), ``(x, y, psi)`` per row with psi not wrapped (so
        a base that turned twice reads 4 pi). 3D: shape (k, 4, 4), homogeneous
        world poses of the base.
    """
    from .spatial.robots import FreeFloatingRobot  # the robots module imports this one

    core: _core.PerturbationModel | _core.SpatialModel
    start_shape: tuple[int, ...]
    default_start: np.ndarray
    if isinstance(model, ChainModel):
        core, start_shape, default_start = model._core, (3,), np.zeros(3)
    elif isinstance(model, FreeFloatingRobot):
        core, start_shape, default_start = model._map, (4, 4), np.eye(4)
    else:
        raise TypeError(f"model must be a zpm chain model or FreeFloatingRobot, got {type(model).__name__}")
    path = as_array(path, "path", (None, model.n_joints))
    if path.shape[0] == 0:
        raise ValueError("path must have at least one row")
    start = default_start if base_pose is None else as_array(base_pose, "base_pose", start_shape)
    step = DEFAULT_MAX_STEP if max_step is None else as_positive(max_step, "max_step")
    return _core.integrate_base(core, path, start, step)  # the core refuses paths too long for step


def planar_pose_matrix(pose) -> np.ndarray:
    """Homogeneous 4 x 4 matrices of planar poses ``(x, y, psi)`` (shape (..., 3)), in the z = 0 plane: (..., 4, 4)."""
    pose = np.asarray(pose, dtype=float)
    c, s = np.cos(pose[..., 2]), np.sin(pose[..., 2])
    g = np.zeros(pose.shape[:-1] + (4, 4))
    g[..., 0, 0], g[..., 0, 1], g[..., 1, 0], g[..., 1, 1] = c, -s, s, c
    g[..., 0, 3], g[..., 1, 3], g[..., 2, 2], g[..., 3, 3] = pose[..., 0], pose[..., 1], 1.0, 1.0
    return g
