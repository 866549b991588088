"""Planning on a scenario: ZPM-RRT, the anytime ZPM-RRT*, and OMPL's RRT baseline (:func:`zpm.plan`)."""

from __future__ import annotations

import time
from typing import Any

import numpy as np

from .. import _core
from .._validation import as_array, as_int, as_positive
from ..manifold._parts import perturbation_core, scene_core
from ..manifold.robot import MEASURING_STEP
from .goals import (HandGoal, as_goals, base_held_in_place, base_matrix, goal_error, scene_base_pose,
                    task_core)
from .parameters import MAX_TIME_LIMIT, PLANNERS, parameter_text, planner_parameters
from .reaction_null_space import RNS, land_from_starts, steering_settings
from .results import PlanResult


def attempt_seed(seed: int, attempt: int) -> int:
    """The seed of attempt ``attempt`` (0-based) of a plan with ``seed``: distinct per pair."""
    return (seed * 104729 + attempt) % 2**32


def plan(
    scenario,
    planner: str = "zpm-rrt",
    seed: int = 0,
    time_limit: float = 10.0,
    attempts: int = 5,
    goal=None,
    **params,
) -> PlanResult:
    """Plan a motion from one of ``scenario.starts`` to ``scenario.goal``, or to hand goals.

    The tree grows from the goal shape (where precision matters) towards the
    start shapes; the returned path is reversed for execution. Replanning
    follows the paper: an attempt of ``time_limit`` seconds, and further
    attempts, up to ``attempts`` in all, while none succeeds.

    With ``goal`` (hand goals) the target is a region of shapes. The tree's
    root is a valid shape on it (solved by damped least squares from the
    start shapes, the one nearest its start, else from random shapes), and
    ZPM-RRT in exact mode also lands on the region from the start shapes'
    trees by horizontal steering, ``theta' = N (J N)^+ r`` with
    zero-perturbation steps: where J N has full rank (:func:`task_rank`)
    no loop is needed. The path then ends where it landed. The other
    planners plan to the root.

    Parameters
    ----------
    scenario
        An object with ``model`` (a planar ChainModel or a 3D
        FreeFloatingRobot), ``goal`` (n,), ``starts`` (m, n), and ``world``
        (CollisionWorld or JointLimits), such as
        :func:`zpm.scenarios.emplacement`.
    planner : {"zpm-rrt", "zpm-rrt*", "rrt", "rns"}
        ZPM-RRT; ZPM-RRT*, its anytime, asymptotically optimal sibling
        (exact connections only), which plans for the whole ``time_limit``
        and returns the shortest path found; OMPL's geometric RRT on the
        same space, validity checker and start set (no dynamics knowledge);
        or, for hand goals only, reaction null-space steering from each start
        shape in turn with no planner around it (the field's local baseline;
        parameters ``dt`` and ``max_extension`` as ZPM-RRT's).
    seed : int
        Seeds every random choice; the same seed gives the same path.
    time_limit : float
        Seconds per attempt of the search. A solved plan's path is then
        integrated for :attr:`PlanResult.base_displacement`, outside the limit.
    attempts : int
        Attempts in all, at least 1.
    goal : HandGoal or sequence of HandGoal, optional
        Hands (bodies) at world positions or poses, instead of
        ``scenario.goal`` (which may then be None); see :class:`HandGoal`.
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
    if planner not in PLANNERS + (RNS,):
        raise ValueError(f"planner must be one of {PLANNERS + (RNS,)}, got {planner!r}")
    if planner == RNS and goal is None:
        raise ValueError("goal: planner 'rns' steers onto hand goals; give goal=zpm.HandGoal(...)")
    model, model_core, world, world_core = _scenario_parts(scenario, goal is None)
    seed = as_int(seed, "seed", minimum=0, maximum=2**32 - 1)
    time_limit = as_positive(time_limit, "time_limit", MAX_TIME_LIMIT)
    attempts = as_int(attempts, "attempts", minimum=1, maximum=10_000)
    settings = steering_settings(params) if planner == RNS else None
    values = {} if planner == RNS else {name: parameter_text(name, value) for name, value in params.items()}

    n = model.n_joints
    starts = as_array(scenario.starts, "scenario.starts", (None, n))
    usable = np.flatnonzero([world.is_valid(s) for s in starts])
    if usable.size == 0:
        raise ValueError(f"scenario.starts has no collision-free shape inside the joint limits (of {len(starts)})")
    goals = None if goal is None else as_goals(goal)
    task = None if goals is None else task_core(model, goals, world, starts[usable])
    if goals is None:
        shape = as_array(scenario.goal, "scenario.goal", (n,))
        if not world.is_valid(shape):
            raise ValueError("scenario.goal is in collision or outside the joint limits")
    else:
        shape = np.zeros(0)
    if planner == RNS:
        return _reaction_null_space(model, model_core, world, task, goals, starts, usable, settings, time_limit, seed)

    total_time = 0.0
    for attempt in range(attempts):
        outcome = _core.plan_once(
            model_core,
            world_core,
            shape,
            np.ascontiguousarray(starts[usable]),
            planner,
            values,
            attempt_seed(seed, attempt),
            time_limit,
            task,
        )
        total_time += outcome.planning_time
        if outcome.solved or outcome.refused:  # a refusal (e.g. only isolated start shapes) repeats
            break
    common: dict[str, Any] = dict(planning_time=total_time, attempts=attempt + 1, tree_size=outcome.tree_size,
                  params=dict(outcome.params), planner=planner, seed=seed, landings=outcome.landings,
                  cost_history=np.array(outcome.cost_history, dtype=float).reshape(-1, 2))
    if outcome.solved:
        path = np.asarray(outcome.path)
        if goals is not None and outcome.exact:
            begin = time.monotonic()
            path = _relanded(model, model_core, world, goals, path, starts[usable])
            common["planning_time"] += time.monotonic() - begin
        return _solved(model, goals, world, path, start_index=int(usable[outcome.start_index]),
                       zpm_entry=outcome.zpm_entry, exact=outcome.exact,
                       smoothing_reduction=outcome.smoothing_reduction,
                       message=f"solved on attempt {attempt + 1}", **common)
    return _unsolved(model, f"refused: {outcome.status}" if outcome.refused else
                     f"no start shape reached in {attempt + 1} attempt(s) of {time_limit:g} s ({outcome.status})",
                     **common)


def _reaction_null_space(model, model_core, world, task, goals, starts, usable, settings, time_limit, seed):
    index, path, seconds, stops = land_from_starts(model_core, world, task, starts, usable, settings, time_limit)
    common: dict[str, Any] = dict(planning_time=seconds, attempts=1, tree_size=0, planner=RNS, seed=seed,
                                  params={"dt": repr(settings.dt), "max_extension": repr(settings.max_arc)})
    if index >= 0:
        return _solved(model, goals, world, path, start_index=index, zpm_entry=0, exact=True, smoothing_reduction=0.0,
                       message=f"landed from start {index} after {sum(stops.values())} that did not", **common)
    how = ", ".join(f"{count} {why}" for why, count in sorted(stops.items())) or "none tried"
    return _unsolved(model, f"no start shape landed ({how})", **common)


def _relanded(model, model_core, world, goals, path: np.ndarray, starts: np.ndarray) -> np.ndarray:
    """An exact plan lands on the region with the base where it started; the whole path's drift (about 1e-9)
    moves the hands by as much. For a robot holding its base in place, one more landing, on the goals as seen
    from where the base actually is, takes the hands back onto their targets; the path is kept if that fails."""
    if not base_held_in_place(model):
        return path
    start = scene_base_pose(model, world)
    end = model.integrate_base(path, start, MEASURING_STEP)[-1]
    origin = base_matrix(model, start)
    if goal_error(model, goals, path, world, np.linalg.solve(origin, base_matrix(model, end))).reached:
        return path
    seen = origin @ np.linalg.inv(base_matrix(model, end))  # where a world point sits, seen from the unmoved base
    dim = 3 if model.spatial else 2

    def moved(goal: HandGoal) -> HandGoal:
        position = (seen @ np.r_[goal.position, np.zeros(3 - dim), 1.0])[:dim]
        orientation = None if goal.orientation is None else seen[:3, :3] @ goal.orientation
        return HandGoal(position, orientation, body=goal.body, tolerance=goal.tolerance,
                        orientation_tolerance=goal.orientation_tolerance)

    task = task_core(model, tuple(moved(g) for g in goals), world, starts)
    states, stop, _ = _core.land_on_task(model_core, task, world._core, path[-1], _core.SteeringSettings())
    if stop != "reached":
        return path
    landing = np.asarray(states)
    end = model.integrate_base(landing, end, MEASURING_STEP)[-1]  # the base along the landing alone
    landed = np.vstack([path, landing[1:]])
    reached = goal_error(model, goals, landed, world, np.linalg.solve(origin, base_matrix(model, end))).reached
    return landed if reached else path


def _solved(model, goals, world, path: np.ndarray, **fields) -> PlanResult:
    """A solved plan, with what its whole path does to the base and, for hand goals, where the hands end."""
    return PlanResult(solved=True, path=path, base_displacement=model.base_displacement(path),
                      goal_error=None if goals is None else goal_error(model, goals, path, world), **fields)


def _unsolved(model, message: str, **fields) -> PlanResult:
    return PlanResult(solved=False, path=np.zeros((0, model.n_joints)), start_index=-1, zpm_entry=0, exact=False,
                      base_displacement=np.full(len(model.base_components), np.nan), smoothing_reduction=0.0,
                      message=message, **fields)


def _scenario_parts(scenario, needs_goal: bool = True):
    for name in ("model", "goal", "starts", "world") if needs_goal else ("model", "starts", "world"):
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
