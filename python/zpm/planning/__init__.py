"""Planning: :func:`zpm.plan` over ZPM-RRT, ZPM-RRT* and RRT, its result and the planners' parameters."""

from .parameters import (DEFAULT_DT, MAX_TIME_LIMIT, PLANNERS, PlannerParameter, check_parameters, parameter_text,
                         planner_parameters)
from .planners import attempt_seed, plan
from .results import PlanResult

__all__ = ["DEFAULT_DT", "MAX_TIME_LIMIT", "PLANNERS", "PlannerParameter", "PlanResult", "attempt_seed",
           "check_parameters", "parameter_text", "plan", "planner_parameters"]
