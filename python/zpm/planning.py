"""Planning on a scenario: ZPM-RRT, OMPL's RRT baseline, and ZPM steering."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from . import _core
from ._validation import as_array, as_int, as_positive, as_real
from .collision import CollisionWorld
from .integration import integrate_base
from .metrics import body_length
from .models import ChainModel

PLANNERS: tuple[str, ...] = tuple(_core.PLANNERS)
"""Planner names accepted by :func:`plan`."""

MAX_TIME_LIMIT = 1e6
"""Seconds; a longer limit is a mistake, not a plan (OMPL's clock would overflow near 1e300)."""

CONNECTIONS: tuple[str, ...] = ("exact", "hop")
"""How ZPM-RRT joins a start shape: an exact ZPM connection (default) or the paper's straight hop."""

DEFAULT_DT = 0.1
"""ZPM-RRT's default steering step (rad), also the resolution of returned paths."""


def _positive(name: str) -> Callable[[object], float]:
    return lambda value: as_positive(value, name)


def _within(value, name: str, low: float, high: float) -> float:
    number = as_real(value, name)
    if not low <= number <= high:
        raise ValueError(f"{name} must be in [{low:g}, {high:g}], got {number}")
    return number


def _fraction(name: str) -> Callable[[object], float]:
    return lambda value: _within(value, name, 0.0, 1.0)


def _choice(value, name: str, choices: tuple[str, ...]) -> str:
    if value not in choices:
        raise ValueError(f"{name} must be one of {choices}, got {value!r}")
    return value


def _count(name: str) -> Callable[[object], int]:
    return lambda value: as_int(value, name, minimum=0)


# Value checks for the parameters each planner declares (the names are the
# OMPL planners' own; the C++ side rejects any other name).
_PARAMETER_CHECKS: dict[str, dict[str, Callable[[object], object]]] = {
    "zpm-rrt": {
        "dt": lambda value: _within(value, "dt", 1e-3, 1.0),
        "connection": lambda value: _choice(value, "connection", CONNECTIONS),
        "connect_radius": lambda value: _within(value, "connect_radius", 0.01, 3.0),
        "vertex_spacing": _positive("vertex_spacing"),
        "start_bias": _fraction("start_bias"),
        "alpha": _positive("alpha"),
        "max_extension": _positive("max_extension"),
        "smoothing_passes": _count("smoothing_passes"),
    },
    "rrt": {"range": _positive("range"), "goal_bias": _fraction("goal_bias")},
}


@dataclass(frozen=True)
class PlanResult:
    """The outcome of :func:`plan`.

    Attributes
    ----------
    solved : bool
        Whether a start shape was connected to the goal shape.
    path : numpy.ndarray, shape (k, n_joints)
        Dense joint path from ``scenario.starts[start_index]`` (row 0) to the
        goal shape (last row); the straight motion between consecutive rows is
        the executed motion. Empty (0, n) if not solved.
    start_index : int
        Row of ``scenario.starts`` the path begins at (-1 if not solved).
    zpm_entry : int
        ``path[zpm_entry:]`` lies on the zero-perturbation manifold; in hop
        mode the segment before it is the one off-ZPM hop. 0 in exact mode
        (the whole path is on the ZPM), and for RRT, which knows nothing of
        the ZPM (see ``exact``).
    exact : bool
        Whether the path lies on the ZPM from the start shape to the goal
        (ZPM-RRT in exact mode; False for RRT and for hop plans).
    base_displacement : numpy.ndarray, shape (3,)
        ``(dx, dy, dpsi)``: the pose of the base at the goal relative to its
        pose at the start, in the start base frame, unregulated, integrated
        along the whole path (1e-3 rad substeps, fourth order); dx and dy in
        body lengths. NaN if not solved.
    smoothing_reduction : float
        Arc length (rad) that ZPM smoothing removed (0 for RRT).
    planning_time : float
        Seconds spent in the planner, summed over attempts.
    attempts : int
        Attempts made (replanning while none succeeded).
    tree_size : int
        Vertices in the tree of the last attempt.
    params : dict
        Every parameter of the planner as used (OMPL's names, as strings).
    planner, seed, message
        The planner's name, the seed given, and a sentence saying what happened.
    """

    solved: bool
    path: np.ndarray
    start_index: int
    zpm_entry: int
    exact: bool
    base_displacement: np.ndarray
    smoothing_reduction: float
    planning_time: float
    attempts: int
    tree_size: int
    params: dict = field(default_factory=dict)
    planner: str = "zpm-rrt"
    seed: int = 0
    message: str = ""


def attempt_seed(seed: int, attempt: int) -> int:
    """The seed of attempt ``attempt`` (0-based) of a plan with ``seed``: distinct per pair."""
    return (seed * 104729 + attempt) % 2**32


def plan(
    scenario,
    planner: str = "zpm-rrt",
    seed: int = 0,
    time_limit: float = 10.0,
    attempts: int = 5,
    **params,
) -> PlanResult:
    """Plan a motion from one of ``scenario.starts`` to ``scenario.goal``.

    The tree grows from the goal shape (where precision matters) towards the
    start shapes; the returned path is reversed for execution. Replanning
    follows the paper: an attempt of ``time_limit`` seconds, and further
    attempts, up to ``attempts`` in all, while none succeeds.

    Parameters
    ----------
    scenario
        An object with ``model`` (ChainModel), ``goal`` (n,), ``starts``
        (m, n), and ``world`` (CollisionWorld), such as
        :func:`zpm.scenarios.emplacement`.
    planner : {"zpm-rrt", "rrt"}
        ZPM-RRT, or OMPL's geometric RRT on the same space, validity checker
        and start set (no dynamics knowledge).
    seed : int
        Seeds every random choice; the same seed gives the same path.
    time_limit : float
        Seconds per attempt.
    attempts : int
        Attempts in all, at least 1.
    **params
        Planner parameters by their OMPL names. ZPM-RRT: ``connection``
        ("exact", the default: an exact ZPM connection to the start shape, so
        that nothing perturbs the base; or "hop", the paper's straight hop),
        ``connect_radius`` (0.6 rad; exact mode), ``alpha`` (0.5 rad; hop
        mode), ``dt`` (0.1), ``vertex_spacing`` (0.5), ``start_bias`` (0.5),
        ``max_extension`` (10), ``smoothing_passes`` (3). RRT: ``range``,
        ``goal_bias``.

    Returns
    -------
    PlanResult
        ``solved`` is False, with a message, if no start was reached in time.
    """
    if planner not in PLANNERS:
        raise ValueError(f"planner must be one of {PLANNERS}, got {planner!r}")
    model, world = _scenario_parts(scenario)
    seed = as_int(seed, "seed", minimum=0, maximum=2**32 - 1)
    time_limit = as_positive(time_limit, "time_limit", MAX_TIME_LIMIT)
    attempts = as_int(attempts, "attempts", minimum=1, maximum=10_000)
    checks = _PARAMETER_CHECKS[planner]
    unknown = sorted(set(params) - set(checks))
    if unknown:
        raise ValueError(f"unknown parameter(s) {unknown} for planner {planner!r}; known: {sorted(checks)}")
    values = {name: checks[name](value) for name, value in params.items()}

    n = model.n_joints
    goal = as_array(scenario.goal, "scenario.goal", (n,))
    if not world.is_valid(goal):
        raise ValueError("scenario.goal is in collision or outside the joint limits")
    starts = as_array(scenario.starts, "scenario.starts", (None, n))
    usable = np.flatnonzero([world.is_valid(s) for s in starts])
    if usable.size == 0:
        raise ValueError(f"scenario.starts has no collision-free shape inside the joint limits (of {len(starts)})")
    resolution = values.get("dt", DEFAULT_DT)

    total_time = 0.0
    for attempt in range(attempts):
        outcome = _core.plan_once(
            model._core,
            world._core,
            goal,
            np.ascontiguousarray(starts[usable]),
            planner,
            {name: _ompl_value(value) for name, value in values.items()},
            attempt_seed(seed, attempt),
            time_limit,
            resolution,
        )
        total_time += outcome.planning_time
        if outcome.solved:
            break
    common = dict(planning_time=total_time, attempts=attempt + 1, tree_size=outcome.tree_size,
                  params=dict(outcome.params), planner=planner, seed=seed)
    if outcome.solved:
        path = np.asarray(outcome.path)
        return PlanResult(solved=True, path=path, start_index=int(usable[outcome.start_index]),
                          zpm_entry=outcome.zpm_entry, exact=outcome.exact,
                          base_displacement=base_displacement(model, path),
                          smoothing_reduction=outcome.smoothing_reduction,
                          message=f"solved on attempt {attempt + 1}", **common)
    return PlanResult(solved=False, path=np.zeros((0, n)), start_index=-1, zpm_entry=0, exact=False,
                      base_displacement=np.full(3, np.nan), smoothing_reduction=0.0,
                      message=f"no start shape reached in {attempts} attempt(s) of {time_limit:g} s ({outcome.status})",
                      **common)


def steer_along_zpm(
    model: ChainModel,
    start,
    target,
    dt: float = DEFAULT_DT,
    max_arc: float = 10.0,
    world: CollisionWorld | None = None,
    tolerance: float = 1e-9,
) -> tuple[np.ndarray, str]:
    """Steer from ``start`` towards ``target`` along the zero-perturbation manifold.

    Each step of length ``dt`` is a straight joint segment whose base motion
    vanishes to fourth order (see the README); the base drift of the whole
    extension falls as ``dt**4``. Steering stops on reaching the target
    (within ``tolerance``), when a step no longer approaches it, at a collision
    or joint limit of ``world`` (if given), or after ``max_arc`` rad.

    Returns
    -------
    states : numpy.ndarray, shape (k, n_joints)
        Row 0 is ``start``; consecutive rows are single steps.
    stop : str
        "reached", "no progress", "invalid" or "arc limit".
    """
    if not isinstance(model, ChainModel):
        raise TypeError(f"model must be a zpm chain model, got {type(model).__name__}")
    n = model.n_joints
    start = as_array(start, "start", (n,))
    target = as_array(target, "target", (n,))
    if world is not None and not isinstance(world, CollisionWorld):
        raise TypeError(f"world must be a zpm.CollisionWorld or None, got {type(world).__name__}")
    states, stop, _ = _core.steer(
        model._core,
        None if world is None else world._core,
        start,
        target,
        _within(dt, "dt", 1e-4, 1.0),
        _within(max_arc, "max_arc", 1e-9, 1e4),
        as_positive(tolerance, "tolerance"),
    )
    return np.asarray(states), stop


DISPLACEMENT_STEP = 1e-3
"""Substep bound (rad) of the integration behind :attr:`PlanResult.base_displacement`."""


def base_displacement(model: ChainModel, path) -> np.ndarray:
    """``(dx, dy, dpsi)`` of the base from ``path[0]`` to ``path[-1]``, in the start base frame.

    dx and dy are in body lengths; the whole path is integrated (nothing is
    regulated), with substeps of at most :data:`DISPLACEMENT_STEP` rad.
    """
    end = integrate_base(model, path, max_step=DISPLACEMENT_STEP)[-1]
    return np.array([end[0] / body_length(model), end[1] / body_length(model), end[2]])


def _scenario_parts(scenario) -> tuple[ChainModel, CollisionWorld]:
    for name in ("model", "goal", "starts", "world"):
        if not hasattr(scenario, name):
            raise TypeError(f"scenario must have a {name!r} attribute (see zpm.scenarios)")
    model, world = scenario.model, scenario.world
    if not isinstance(model, ChainModel):
        raise TypeError("scenario.model must be a zpm chain model")
    if not isinstance(world, CollisionWorld) or world.model.n_joints != model.n_joints:
        raise TypeError("scenario.world must be a zpm.CollisionWorld of the same chain")
    return model, world


def _ompl_value(value) -> str:
    # OMPL's ParamSet parses doubles and ints from their decimal text.
    return repr(float(value)) if isinstance(value, float) and math.isfinite(value) else str(value)
