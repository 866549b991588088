"""The baseline the space-robotics field would pick for hand goals: reaction null-space steering.

Nenchev's reaction null space, the local method behind ETS-VII's
zero-reaction manoeuvres: ``theta' = N (J N)^+ r``, steered from a start shape
until the hands are on their targets, with no planner around it. zpm runs it
with ZPM-RRT's own landing (zero-perturbation steps, collisions and joint
limits checked), from each start shape in turn, so it is measured by the same
protocol as the planners: :func:`zpm.plan` with ``planner="rns"``.
"""

from __future__ import annotations

import time
from collections import Counter

import numpy as np

from .. import _core
from .._validation import as_real

RNS = "rns"
"""The planner name :func:`zpm.plan` takes for reaction null-space steering."""


def steering_settings(params: dict) -> _core.SteeringSettings:
    """The landing's settings from ``dt`` and ``max_extension`` (ZPM-RRT's names and ranges); ValueError naming
    any other parameter or a value out of range."""
    unknown = sorted(set(params) - {"dt", "max_extension"})
    if unknown:
        raise ValueError(f"{unknown[0]}: planner 'rns' takes only dt and max_extension")
    settings = _core.SteeringSettings()
    if "dt" in params:
        settings.dt = as_real(params["dt"], "dt")
    if "max_extension" in params:
        settings.max_arc = as_real(params["max_extension"], "max_extension")
    try:
        settings.check()
    except ValueError as error:
        raise ValueError(str(error).replace("max_arc", "max_extension")) from None
    return settings


def why_stopped(stop: str, state: np.ndarray, limits: np.ndarray, dt: float) -> str:
    """A landing's stop in the field's words: reached, stall, joint limit or collision, arc limit."""
    if stop == "invalid":
        near_limit = np.minimum(state - limits[:, 0], limits[:, 1] - state).min() < dt
        return "joint limit" if near_limit else "collision"
    return {"no progress": "stall"}.get(stop, stop)


def land_from_starts(model_core, world, task, starts: np.ndarray, usable: np.ndarray, settings,
                     time_limit: float) -> tuple[int, np.ndarray, float, Counter]:
    """Landings from each usable start in turn until one reaches the region or the time is up.

    Returns the index into ``starts`` that landed (-1 if none), its path, the
    seconds spent, and how the others stopped.
    """
    begin = time.monotonic()
    stops: Counter = Counter()
    for index in usable:
        if time.monotonic() - begin >= time_limit:
            break
        states, stop, _ = _core.land_on_task(model_core, task, world._core, starts[index], settings)
        if stop == "reached":
            return int(index), np.asarray(states), time.monotonic() - begin, stops
        stops[why_stopped(stop, np.asarray(states)[-1], np.asarray(world.joint_limits), settings.dt)] += 1
    return -1, np.zeros((0, starts.shape[1])), time.monotonic() - begin, stops
