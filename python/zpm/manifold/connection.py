"""Exact connection of two shapes on the zero-perturbation manifold."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import _core
from .._validation import as_array, as_bool, as_int
from ._parts import perturbation_core, scene_core
from .scene import Scene
from .robot import Robot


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


_DEFAULTS = _core.ConnectorSettings()
"""The core's defaults, which the keyword arguments below take."""


def connect_on_zpm(
    model: Robot,
    a,
    b,
    world: Scene | None = None,
    *,
    modes: int = _DEFAULTS.modes,
    steps: int = _DEFAULTS.steps,
    max_step: float = _DEFAULTS.max_step,
    max_iterations: int = _DEFAULTS.max_iterations,
    guesses: int = _DEFAULTS.guesses,
    spread: float = _DEFAULTS.spread,
    tolerance: float = _DEFAULTS.tolerance,
    max_arc: float = _DEFAULTS.max_arc,
    bracket_guess: bool = _DEFAULTS.bracket_guess,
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
    modes, steps, max_step, max_iterations, guesses, spread, tolerance, max_arc
        The connector's settings, with the core's defaults, ranges and
        meanings (``zpm._core.ConnectorSettings``, its ranges in ``RANGES``;
        listed under Notes). A solve also stops early once it
        stalls: its endpoint error still above 3e-2 rad and down by less than
        a tenth over its last 6 iterations.
    bracket_guess : bool
        Whether the first guess (the chord) also carries the loop that the
        first brackets at the chord's midpoint price for its vertical part
        (see :func:`zpm.zpm_distance`), along the dominant plane of its area
        matrix, in cosine modes 1 and 2 (so with ``modes`` >= 3). A chord
        across the ZPM alone projects to no motion, and the solve cannot
        start from it.
    seed : int
        Seeds the random guesses.

    Returns
    -------
    ZpmConnection

    Raises
    ------
    ValueError
        For a setting outside its range (naming it), or shapes of the wrong size.
    TypeError
        For a setting that is not a number (or not an integer where one is needed).

    Notes
    -----
    {settings}

    ZPM-RRT joins its trees with another profile of the same settings,
    ``zpm._core.ConnectorSettings.planner_joins()``: one guess per attempt,
    16 steps, the validity check at iteration 4 and no brackets' loop (a
    failed join costs one coarse solve; the trees soon offer other pairs).
    Passing ``guesses=1, steps=16, bracket_guess=False`` here reproduces its
    joins but for that earlier check.
    """
    model_core = perturbation_core(model)
    n = model.n_joints
    world_core = None if world is None else scene_core(world, n)
    a = as_array(a, "a", (n,))
    b = as_array(b, "b", (n,))
    settings = _core.ConnectorSettings()
    given = dict(modes=modes, steps=steps, max_step=max_step, max_iterations=max_iterations, guesses=guesses,
                 spread=spread, tolerance=tolerance, max_arc=max_arc)
    for name, value in given.items():
        kind = type(getattr(settings, name))
        if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)) or (
                kind is int and not float(value).is_integer()):
            raise TypeError(f"{name} must be {'an integer' if kind is int else 'a number'}, got {value!r}")
        setattr(settings, name, kind(value))
    settings.bracket_guess = as_bool(bracket_guess, "bracket_guess")
    settings.check()  # ValueError naming the setting, from the core's ranges
    result = _core.connect(model_core, world_core, a, b, settings,  # type: ignore[arg-type]  # None: no world
                           as_int(seed, "seed", 0, 2**32 - 1))
    return ZpmConnection(connected=result.connected, status=result.status, path=np.asarray(result.path),
                         arc_length=result.arc_length, endpoint_error=result.endpoint_error,
                         iterations=result.iterations, guesses=result.guesses)


def _settings_table() -> str:
    """The connector's settings as a numpy-docstring table, from the core."""
    rows = [f"    - ``{name}`` = {getattr(_DEFAULTS, name):g}, in [{low:g}, {high:g}]: "
            f"{getattr(type(_DEFAULTS), name).__doc__}" for name, (low, high) in _core.ConnectorSettings.RANGES.items()
            if name in ("modes", "steps", "max_step", "max_iterations", "guesses", "spread", "tolerance", "max_arc")]
    return "The settings (default, range, meaning):\n\n" + "\n".join(rows)


connect_on_zpm.__doc__ = (connect_on_zpm.__doc__ or "").replace("{settings}", _settings_table())
