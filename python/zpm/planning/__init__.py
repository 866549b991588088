"""Planning: :func:`zpm.plan` over ZPM-RRT, ZPM-RRT* and RRT, its goals (shapes or hands), its result and the
planners' parameters."""

from .parameters import (DEFAULT_DT, MAX_TIME_LIMIT, PLANNERS, PlannerParameter, check_parameters, parameter_text,
                         planner_parameters)
from .goals import GoalError, HandGoal, TaskRank, goal_error, hand_goal_at, task_rank
from .planners import attempt_seed, plan
from .results import PlanResult

__all__ = ["DEFAULT_DT", "GoalError", "HandGoal", "MAX_TIME_LIMIT", "PLANNERS", "PlannerParameter", "PlanResult",
           "TaskRank", "attempt_seed", "check_parameters", "goal_error", "hand_goal_at", "parameter_text", "plan", "planner_parameters",
           "task_rank"]
