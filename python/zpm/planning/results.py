"""What :func:`zpm.plan` returns."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .goals import GoalError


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
        along the whole path (:data:`zpm.manifold.robot.MEASURING_STEP` substeps, fourth order); dx and dy in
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
    goal_error : GoalError or None
        For hand goals (:class:`~zpm.HandGoal`): each goal's position and
        orientation error in the world frame at the path's end, after
        integrating the base along the whole path; None for a goal shape.
    landings : int
        Landings on the hand goals' region ZPM-RRT tried (exact mode).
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
    goal_error: GoalError | None = None
    landings: int = 0
