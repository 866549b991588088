"""The planners' names and declared parameters, as the compiled core reports them (OMPL's ``declareParam``)."""

from __future__ import annotations

import numbers
from typing import NamedTuple

from .. import _core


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
    _core.check_planner_parameters(planner, {name: parameter_text(name, value) for name, value in params.items()})


DEFAULT_DT: float = float(planner_parameters("zpm-rrt")["dt"].default)
"""ZPM-RRT's default steering step (rad), also the resolution of returned paths off the ZPM."""


def parameter_text(name: str, value) -> str:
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
