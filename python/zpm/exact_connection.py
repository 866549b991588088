"""Exact connection of two shapes on the zero-perturbation manifold."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import _core
from ._validation import as_array, as_int, as_positive, as_real
from ._parts import Robot, Scene, perturbation_core, scene_core


@dataclass(frozen=True)
class ZpmConnection:
    """The outcome of :func:`connect_on_zpm`.

    Attributes
    ----------
    connected : bool
        Whether the curve reaches ``b`` within the tolerance and is valid.
    status : str
        Why the connector stopped: ``"connected"``, ``"invalid"`` (every
        converged curve collided or left the joint limits), ``"too long"``,
        ``"not converged"``, ``"step failed"`` or ``"interrupted"``.
    path : numpy.ndarray, shape (k, n_joints)
        Dense joint path from ``a`` (row 0); the straight motion between rows
        is zero-perturbation to fourth order. For a failed connection, the
        curve that came closest (empty if none was integrated).
    arc_length : float
        Joint-space length of ``path`` (rad).
    endpoint_error : float
        ``|path[-1] - b|`` (rad).
    iterations, guesses : int
        Levenberg-Marquardt iterations and initial guesses used.
    """

    connected: bool
    status: str
    path: np.ndarray
    arc_length: float
    endpoint_error: float
    iterations: int
    guesses: int


def connect_on_zpm(
    model: Robot,
    a,
    b,
    world: Scene | None = None,
    *,
    modes: int = 4,
    steps: int = 32,
    max_step: float = 0.05,
    max_iterations: int = 30,
    guesses: int = 4,
    spread: float = 0.5,
    tolerance: float = 1e-10,
    max_arc: float = 20.0,
    seed: int = 0,
) -> ZpmConnection:
    """Join shape ``a`` to shape ``b`` by a curve on the zero-perturbation manifold.

    The ZPM is not integrable: two nearby shapes are joined on it by a curve
    longer than the chord (typically 2-6 rad for 0.3 rad apart on the 13-link
    swimmer). The connector shoots along ``theta' = Proj_ZPM(theta) v(s)``
    with ``v`` a sum of ``modes`` cosine modes per joint, integrated by
    zero-perturbation steps, and solves for the end by Levenberg-Marquardt
    with minimum-norm steps. A converged curve whose longest step exceeds
    ``max_step`` is solved again with more steps, so the base drift stays
    near 1e-9 body lengths per radian of arc.

    Parameters
    ----------
    model : ChainModel or FreeFloatingRobot
        The robot.
    a, b : array_like, shape (n_joints,)
        The shapes to join (rad).
    world : CollisionWorld or JointLimits, optional
        If given, every segment must be valid in it (collision-free, inside the joint limits).
    modes : int
        Cosine modes per joint (1 to 16).
    steps : int
        Zero-perturbation steps while solving (4 to 1000).
    max_step : float
        Longest step (rad) of the returned curve.
    max_iterations : int
        Levenberg-Marquardt iterations per initial guess. A solve stops
        earlier once it stalls: its endpoint error still above 3e-2 rad and
        down by less than a tenth over its last 6 iterations.
    guesses : int
        Initial guesses: the chord first, then random cosine modes of standard
        deviation ``spread`` (rad).
    spread : float
        See ``guesses``.
    tolerance : float
        Endpoint error (rad) at which a solve has converged (1e-14 to 1e-3).
    max_arc : float
        Longer curves are refused (rad).
    seed : int
        Seeds the random guesses.

    Returns
    -------
    ZpmConnection
    """
    model_core = perturbation_core(model)
    n = model.n_joints
    world_core = None if world is None else scene_core(world, n)
    a = as_array(a, "a", (n,))
    b = as_array(b, "b", (n,))
    tolerance = as_positive(tolerance, "tolerance", 1e-3)
    if tolerance < 1e-14:
        raise ValueError(f"tolerance must be at least 1e-14, got {tolerance:g}")
    spread = as_real(spread, "spread")
    if spread < 0:
        raise ValueError(f"spread must be >= 0, got {spread}")
    result = _core.connect(
        model_core, world_core, a, b,  # type: ignore[arg-type]  # None: no world
        modes=as_int(modes, "modes", 1, 16),
        steps=as_int(steps, "steps", 4, 1000),
        max_step=as_positive(max_step, "max_step", 1.0),
        max_iterations=as_int(max_iterations, "max_iterations", 0, 10_000),
        guesses=as_int(guesses, "guesses", 1, 1000),
        spread=spread,
        tolerance=tolerance,
        max_arc=as_positive(max_arc, "max_arc", 1e4),
        seed=as_int(seed, "seed", 0, 2**32 - 1),
    )
    return ZpmConnection(connected=result.connected, status=result.status, path=np.asarray(result.path),
                         arc_length=result.arc_length, endpoint_error=result.endpoint_error,
                         iterations=result.iterations, guesses=result.guesses)
