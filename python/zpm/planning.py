"""Planning on a scenario: ZPM-RRT, the anytime ZPM-RRT*, OMPL's RRT baseline, and ZPM steering."""

from __future__ import annotations

import numbers
from dataclasses import dataclass, field
from typing import Any, NamedTuple

import numpy as np

from . import _core
from ._validation import as_array, as_int, as_positive, as_real
from ._parts import Scene, perturbation_core, scene_core
from .robot import Robot

PLANNERS: tuple[str, ...] = tuple(_core.PLANNERS)
"""Planner names accepted by :func:`plan`."""

MAX_TIME_LIMIT = 1e6
"""Seconds; a longer limit is a mistake, not a plan (OMPL's clock would overflow near 1e300)."""

class PlannerParameter(NamedTuple):
    """A parameter a planner declares (OMPL's ``declareParam``), as the core reports it."""

    name: str
    default: str
    """Its default value, as OMPL prints it."""
    range: str
    """OMPL's range suggestion: ``"low:step:high"`` or the allowed values separated by commas."""
    description: str
    """What it means, from the core."""


def planner_parameters(planner: str = "zpm-rrt") -> dict[str, PlannerParameter]:
    """The parameters ``planner`` accepts, with their defaults and ranges, from the compiled core.

    :func:`plan` accepts exactly these as keyword arguments; a value outside
    its range raises ``ValueError`` naming the parameter.
    """
    if planner not in PLANNERS:
        raise ValueError(f"planner must be one of {PLANNERS}, got {planner!r}")
    return {p.name: PlannerParameter(p.name, p.default_value, p.range, p.description)
            for p in _core.planner_parameters(planner)}


def check_parameters(planner: str = "zpm-rrt", **params) -> None:
    """Check planner parameters as :func:`plan` would, without planning.

    Raises
    ------
    ValueError
        Naming the first parameter ``planner`` does not declare, or whose value
        is outside its declared range (see :func:`planner_parameters`).
    TypeError
        For a value that is not a number, a bool or a string.
    """
    if planner not in PLANNERS:
        raise ValueError(f"planner must be one of {PLANNERS}, got {planner!r}")
    _core.check_planner_parameters(planner, {name: _parameter_text(name, value) for name, value in params.items()})


DEFAULT_DT: float = float(planner_parameters("zpm-rrt")["dt"].default)
"""ZPM-RRT's default steering step (rad), also the resolution of returned paths off the ZPM."""

DEFAULT_MAX_ARC: float = float(planner_parameters("zpm-rrt")["max_extension"].default)
"""ZPM-RRT's default cap on one extension's arc (rad), also :func:`steer_along_zpm`'s."""


class SteeredPath(NamedTuple):
    """What :func:`steer_along_zpm` returns (unpacks as ``states, stop``)."""

    states: np.ndarray
    """Shape (k, n_joints): row 0 is the start; consecutive rows are single steps."""
    stop: str
    """Why steering stopped: "reached", "no progress", "invalid" or "arc limit"."""


def _parameter_text(name: str, value) -> str:
    # OMPL's ParamSet takes every value as text; bools as 0/1.
    if isinstance(value, bool):
        return str(int(value))
    if isinstance(value, numbers.Integral):
        return str(int(value))
    if isinstance(value, numbers.Real):
        return repr(float(value))
    if isinstance(value, str):
        return value
    raise TypeError(f"{name} must be a number, a bool or a string, got {type(value).__name__}")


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
    base_displacement : numpy.ndarray, shape (3,) or (6,)
        ``(dx, dy, dpsi)``: the pose of the base at the goal relative to its
        pose at the start, in the start base frame, unregulated, integrated
        along the whole path (:data:`zpm.robot.MEASURING_STEP` substeps, fourth order); dx and dy in
        body lengths. For a 3D robot ``(dx, dy, dz)`` in reach units and the
        rotation vector (rad). NaN if not solved.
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
    cost_history : numpy.ndarray, shape (k, 2)
        ZPM-RRT*: seconds into the last attempt and the arc (rad) of the best
        path then, at each improvement; empty (0, 2) for the other planners.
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
    cost_history: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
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
        An object with ``model`` (a planar ChainModel or a 3D
        FreeFloatingRobot), ``goal`` (n,), ``starts`` (m, n), and ``world``
        (CollisionWorld or JointLimits), such as
        :func:`zpm.scenarios.emplacement`.
    planner : {"zpm-rrt", "zpm-rrt*", "rrt"}
        ZPM-RRT; ZPM-RRT*, its anytime, asymptotically optimal sibling
        (exact connections only), which plans for the whole ``time_limit``
        and returns the shortest path found; or OMPL's geometric RRT on the
        same space, validity checker and start set (no dynamics knowledge).
    seed : int
        Seeds every random choice; the same seed gives the same path.
    time_limit : float
        Seconds per attempt of the search. A solved plan's path is then
        integrated for :attr:`PlanResult.base_displacement`, outside the limit.
    attempts : int
        Attempts in all, at least 1.
    **params
        Planner parameters by the names the planner declares (OMPL's, in
        OMPL's roles: the planner's start state is ``scenario.goal`` and its
        goal states are ``scenario.starts``, so ``goal_bias`` is the
        probability of sampling a start shape). Each is checked against its
        declared range by the compiled core. Defaults and ranges (from
        :func:`planner_parameters`):

{parameters}

    Returns
    -------
    PlanResult
        ``solved`` is False, with a message, if no start was reached in time.
    """
    if planner not in PLANNERS:
        raise ValueError(f"planner must be one of {PLANNERS}, got {planner!r}")
    model, model_core, world, world_core = _scenario_parts(scenario)
    seed = as_int(seed, "seed", minimum=0, maximum=2**32 - 1)
    time_limit = as_positive(time_limit, "time_limit", MAX_TIME_LIMIT)
    attempts = as_int(attempts, "attempts", minimum=1, maximum=10_000)
    values = {name: _parameter_text(name, value) for name, value in params.items()}

    n = model.n_joints
    goal = as_array(scenario.goal, "scenario.goal", (n,))
    if not world.is_valid(goal):
        raise ValueError("scenario.goal is in collision or outside the joint limits")
    starts = as_array(scenario.starts, "scenario.starts", (None, n))
    usable = np.flatnonzero([world.is_valid(s) for s in starts])
    if usable.size == 0:
        raise ValueError(f"scenario.starts has no collision-free shape inside the joint limits (of {len(starts)})")

    total_time = 0.0
    for attempt in range(attempts):
        outcome = _core.plan_once(
            model_core,
            world_core,
            goal,
            np.ascontiguousarray(starts[usable]),
            planner,
            values,
            attempt_seed(seed, attempt),
            time_limit,
        )
        total_time += outcome.planning_time
        if outcome.solved or outcome.refused:  # a refusal (e.g. only isolated start shapes) repeats
            break
    common: dict[str, Any] = dict(planning_time=total_time, attempts=attempt + 1, tree_size=outcome.tree_size,
                  params=dict(outcome.params), planner=planner, seed=seed,
                  cost_history=np.array(outcome.cost_history, dtype=float).reshape(-1, 2))
    if outcome.solved:
        path = np.asarray(outcome.path)
        return PlanResult(solved=True, path=path, start_index=int(usable[outcome.start_index]),
                          zpm_entry=outcome.zpm_entry, exact=outcome.exact,
                          base_displacement=model.base_displacement(path),
                          smoothing_reduction=outcome.smoothing_reduction,
                          message=f"solved on attempt {attempt + 1}", **common)
    return PlanResult(solved=False, path=np.zeros((0, n)), start_index=-1, zpm_entry=0, exact=False,
                      base_displacement=np.full(len(model.base_components), np.nan),
                      smoothing_reduction=0.0,
                      message=f"refused: {outcome.status}" if outcome.refused else
                      f"no start shape reached in {attempt + 1} attempt(s) of {time_limit:g} s ({outcome.status})",
                      **common)


def steer_along_zpm(
    model: Robot,
    start,
    target,
    dt: float = DEFAULT_DT,
    max_arc: float = DEFAULT_MAX_ARC,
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
        (see :func:`planner_parameters`).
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


def _scenario_parts(scenario):
    for name in ("model", "goal", "starts", "world"):
        if not hasattr(scenario, name):
            raise TypeError(f"scenario must have a {name!r} attribute (see zpm.scenarios)")
    model, world = scenario.model, scenario.world
    return (model, perturbation_core(model, "scenario.model"), world,
            scene_core(world, model.n_joints, "scenario.world"))


def _parameter_table() -> str:
    """Every planner's declared parameters, for plan's docstring: name, default, range and meaning, from the core."""
    lines = []
    for planner in PLANNERS:
        lines.append(f"        {planner}:")
        lines.append("")
        for p in planner_parameters(planner).values():
            lines.append(f"        - ``{p.name}`` = {p.default} (range {p.range}): {p.description}")
        lines.append("")
    return "\n".join(lines).rstrip()


plan.__doc__ = (plan.__doc__ or "").replace("{parameters}", _parameter_table())
