"""Executing a timed trajectory in MuJoCo: joint servos on a floating-base robot, and the base it moves.

:func:`~zpm.mujoco_model` builds MuJoCo's model of a robot (a spatial
:class:`~zpm.FreeFloatingRobot` on a free joint, or a planar
:class:`~zpm.FreeFloatingChain` in its plane, or a planar
:class:`~zpm.ViscousChain` with link masses in a :class:`~zpm.Fluid`) in zero gravity;
:func:`~zpm.simulate` runs a controller on it at the trajectory's rate and
records the joints as executed and the base's world pose. MuJoCo integrates
the full rigid-body dynamics, so the base moves by what the executed joint
motion does to it, tracking errors included: nothing of zpm's perturbation
map is used but by the :class:`~zpm.Tracker`, which feeds the base's measured
error back through it. Needs ``mujoco`` (``pip install zpm[sim]``).
"""

from .controllers import DEFAULT_BANDWIDTH, PDServo, Tracker
from .fluid import Fluid
from .plant import PHYSICS_SUBSTEPS, mujoco_model
from .simulation import REST_WINDOW, Execution, SimulationDiverged, simulate
from .timing import Trajectory, time_parametrize

__all__ = ["DEFAULT_BANDWIDTH", "Execution", "Fluid", "PDServo", "PHYSICS_SUBSTEPS", "REST_WINDOW", "SimulationDiverged",
           "Tracker", "Trajectory", "mujoco_model", "simulate", "time_parametrize"]
