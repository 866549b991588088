"""Base reconstruction: where the base goes when the joints follow a path."""

from __future__ import annotations

import numpy as np

from .robot import DEFAULT_MAX_STEP, as_robot

__all__ = ["DEFAULT_MAX_STEP", "integrate_base"]


def integrate_base(model, path, base_pose=None, max_step: float | None = None) -> np.ndarray:
    """World poses of the base along a piecewise-linear joint path, planar or 3D: ``model.integrate_base``.

    See :meth:`zpm.Robot.integrate_base` for the parameters and the
    integrator (fourth-order Magnus steps of at most ``max_step`` rad).
    ``model`` is any robot zpm models; anything else raises TypeError.
    """
    return as_robot(model).integrate_base(path, base_pose, max_step)
