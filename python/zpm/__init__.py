"""zpm: motion planning on zero-perturbation manifolds for floating-base robots."""

from importlib.metadata import PackageNotFoundError, version

from . import scenarios
from .execution import (Execution, Fluid, PDServo, SimulationDiverged, Tracker, Trajectory, mujoco_model, simulate,
                        time_parametrize)
from .manifold.brackets import BracketCurvature, bracket_curvature, zpm_distance
from .manifold.connection import ZpmConnection, connect_on_zpm
from .manifold.integration import DEFAULT_MAX_STEP, integrate_base
from .manifold.robot import Connection, Robot
from .manifold.scene import JointLimits
from .manifold.steering import SteeredPath, steer_along_zpm
from .planar.collision import CollisionWorld
from .planar.models import COMPONENTS, ChainModel, CustomChain, FreeFloatingChain, ViscousChain
from .planning import (PLANNERS, GoalError, HandGoal, PlannerParameter, PlanResult, TaskRank, check_parameters, goal_error,
                       hand_goal_at, plan, planner_parameters, task_rank)
from .scenarios import Scenario
from .spatial import shapes
from .spatial.collision import SpatialCollisionWorld
from .spatial.robots import SPATIAL_COMPONENTS, FreeFloatingRobot


def __getattr__(name: str):
    # zpm.sweep is imported on first use: it brings in the experiments and, when run, Dask.
    if name == "sweep":
        try:
            from .experiments.sweeps import sweep
        except ImportError as missing:
            raise ImportError(f"zpm.sweep needs {missing.name} (pip install 'zpm[experiments]')") from None
        return sweep
    # zpm.view and zpm.render are imported on first use: they need viser (the [viewer] extra) and matplotlib.
    if name in ("view", "Viewer"):
        from .visualization import viewer

        return getattr(viewer, name)
    if name == "render":
        from .visualization.rendering import render

        return render
    raise AttributeError(f"module 'zpm' has no attribute {name!r}")


try:
    __version__ = version("zpm")
except PackageNotFoundError:  # running from a source tree
    __version__ = "0.0.0+unknown"

__all__ = [
    "BracketCurvature",
    "bracket_curvature",
    "COMPONENTS",
    "ChainModel",
    "check_parameters",
    "CollisionWorld",
    "Connection",
    "connect_on_zpm",
    "CustomChain",
    "DEFAULT_MAX_STEP",
    "Execution",
    "FreeFloatingChain",
    "Fluid",
    "FreeFloatingRobot",
    "goal_error",
    "hand_goal_at",
    "GoalError",
    "HandGoal",
    "view",
    "Viewer",
    "ViscousChain",
    "integrate_base",
    "JointLimits",
    "mujoco_model",
    "PDServo",
    "render",
    "SpatialCollisionWorld",
    "PLANNERS",
    "PlannerParameter",
    "PlanResult",
    "plan",
    "Robot",
    "planner_parameters",
    "Scenario",
    "scenarios",
    "shapes",
    "simulate",
    "SimulationDiverged",
    "SPATIAL_COMPONENTS",
    "SteeredPath",
    "task_rank",
    "TaskRank",
    "steer_along_zpm",
    "sweep",
    "time_parametrize",
    "Tracker",
    "Trajectory",
    "ZpmConnection",
    "zpm_distance",
    "__version__",
]
