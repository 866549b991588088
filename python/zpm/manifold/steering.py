"""Steering along the zero-perturbation manifold: ZPM-RRT's extension, one call (``zpm/manifold/zpm_steering.hpp``)."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from .. import _core
from .._validation import as_array, as_positive, as_real
from ._parts import perturbation_core, scene_core
from .robot import Robot
from .scene import Scene

_DEFAULTS = _core.SteeringSettings()  # the core's defaults: ZPM-RRT's dt and max_extension


class SteeredPath(NamedTuple):
    """What :func:`steer_along_zpm` returns (unpacks as ``states, stop``)."""

    states: np.ndarray
    """Shape (k, n_joints): row 0 is the start; consecutive rows are single steps."""
    stop: str
    """Why steering stopped: "reached", "no progress", "invalid" or "arc limit"."""


def steer_along_zpm(
    model: Robot,
    start,
    target,
    dt: float = _DEFAULTS.dt,
    max_arc: float = _DEFAULTS.max_arc,
    world: Scene | None = None,
    tolerance: float = 1e-9,
) -> SteeredPath:
    """Steer from ``start`` towards ``target`` along the zero-perturbation manifold.

    Each step of length ``dt`` is a straight joint segment whose base motion
    vanishes to fourth order (see the README); the base drift of the whole
    extension falls as ``dt**4``. Steering stops on reaching the target
    (within ``tolerance``), when a step no longer approaches it, at a collision
    or joint limit of ``world`` (if given), or after ``max_arc`` rad.

    Parameters
    ----------
    model : ChainModel or FreeFloatingRobot
        The robot.
    start, target : array_like, shape (n_joints,)
        Where steering starts and the shape it heads for.
    dt : float
        Step length (rad), within ZPM-RRT's declared range for ``dt``
        (see :func:`zpm.planner_parameters`).
    max_arc : float
        Cap on the arc travelled (rad), within the range of ZPM-RRT's
        ``max_extension``.
    world : CollisionWorld or JointLimits, optional
        Collisions and joint limits to stop at.
    tolerance : float
        Distance to the target (rad) at which it counts as reached.

    Returns
    -------
    SteeredPath
        ``(states, stop)``: the steps taken and why steering stopped.

    Raises
    ------
    ValueError
        For a start or target of the wrong shape, or dt or max_arc out of range.
    """
    model_core = perturbation_core(model)
    n = model.n_joints
    start = as_array(start, "start", (n,))
    target = as_array(target, "target", (n,))
    settings = _core.SteeringSettings()
    settings.dt, settings.max_arc = as_real(dt, "dt"), as_real(max_arc, "max_arc")
    settings.check()  # ValueError naming dt or max_arc, from the core's ranges
    steered = _core.steer(model_core, None if world is None else scene_core(world, n),  # type: ignore[arg-type]
                          start, target, settings, as_positive(tolerance, "tolerance"))
    return SteeredPath(np.asarray(steered.states), steered.stop)
