"""Executing a timed trajectory in MuJoCo (:func:`zpm.simulate`): the controller at the trajectory's rate, the
base as MuJoCo's rigid-body dynamics moves it."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, cast

import numpy as np

from .._validation import as_int, as_positive, as_positive_per_joint, as_real
from ..manifold.robot import Connection
from ..poses import rotation_vector, turned_angles
from .controllers import PDServo, Tracker
from .fluid import Fluid, required_fluid
from .plant import PASSIVE_CALLBACK, PHYSICS_SUBSTEPS, Plant, simulated_robot
from .timing import Trajectory

if TYPE_CHECKING:
    from ..planar.models import ViscousChain


REST_WINDOW = 0.1
"""Seconds every joint must stay below :func:`simulate`'s ``rest`` speed: longer than a turning point of
any mode slower than a few hertz, whose rates all pass zero at once."""


class SimulationDiverged(RuntimeError):
    """MuJoCo's state blew up: the controller is unstable (too high a bandwidth or gain for the control rate
    and delay)."""


@dataclass(frozen=True)
class Execution:
    """What :func:`simulate` returns: one row per control period, from the trajectory's start to the end of
    the settling time.

    Attributes
    ----------
    t : numpy.ndarray, shape (k,)
    q, qd : numpy.ndarray, shape (k, n)
        Joint angles and rates as executed (MuJoCo's state, not the measurements).
    reference : numpy.ndarray, shape (k, n)
        The planned joint angles at ``t`` (the trajectory's, held at its end).
    torque : numpy.ndarray, shape (k, n)
        Joint torques applied over the period that starts at ``t``.
    base_pose : numpy.ndarray, shape (k, 4, 4)
        World pose of the base (the identity at the start); planar robots in the z = 0 plane.
    length_scale : float
        The robot's size (reach, or body length for a planar chain): the unit of :attr:`final_displacement`.
    """

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    reference: np.ndarray
    torque: np.ndarray
    base_pose: np.ndarray
    length_scale: float

    @property
    def rotation(self) -> np.ndarray:
        """Angle (rad) the base has turned by at each row."""
        return turned_angles(self.base_pose)

    @property
    def displacement(self) -> np.ndarray:
        """Distance the base has moved at each row, in :attr:`length_scale` units."""
        return np.linalg.norm(self.base_pose[:, :3, 3], axis=1) / self.length_scale

    @property
    def final_rotation(self) -> float:
        return float(self.rotation[-1])

    @property
    def final_displacement(self) -> float:
        return float(self.displacement[-1])

    @property
    def tracking_error(self) -> float:
        """Largest joint-space distance (rad) between the executed and the planned angles."""
        return float(np.linalg.norm(self.q - self.reference, axis=1).max())


def _base_error(plant: Plant, pose: np.ndarray) -> np.ndarray:
    """The base's pose error in the order of P's rows: position in the base frame, then rotation vector."""
    if plant.spatial:
        return np.concatenate([pose[:3, :3].T @ pose[:3, 3], rotation_vector(pose[:3, :3])])
    return np.array([*(pose[:2, :2].T @ pose[:2, 3]), np.arctan2(pose[1, 0], pose[0, 0])])


def simulate(scene_or_robot, trajectory: Trajectory, controller: PDServo | Tracker | None = None, *,
             noise: float = 0.0, delay: int = 0, settle: float = 0.5, rest: float | None = None,
             torque_limits=None, seed: int = 0, substeps: int = PHYSICS_SUBSTEPS,
             fluid: Fluid | None = None) -> Execution:
    """Execute ``trajectory`` on the robot in MuJoCo, from rest at its first row, base at the identity.

    The controller runs once per sample of the trajectory (its rate), holding
    its torques over the period; MuJoCo integrates ``substeps`` RK4 steps per
    period. After the trajectory, the controller holds its last row for
    ``settle`` seconds.

    Parameters
    ----------
    scene_or_robot : FreeFloatingRobot, FreeFloatingChain, ViscousChain, or a scenario of one
    trajectory : Trajectory
        For this robot: one column per joint, named as the robot's joints (or ``joint_<j>``).
    controller : PDServo or Tracker
        Default ``PDServo()``.
    noise : float
        Standard deviation (rad) of Gaussian noise on every joint angle
        measured; the measured rates carry the noise of its backward
        difference. The base's attitude and position are measured exactly.
    delay : int
        Control periods by which every measurement reaches the controller late.
    settle : float
        Seconds simulated after the trajectory (with ``rest``, at most).
    rest : float, optional
        Joint speed (rad/s): once every joint of MuJoCo's state has stayed
        below it for :data:`REST_WINDOW` seconds, the arm is at rest and the
        hold ends. The base's final pose is then where the arm stopped, not
        a sample of its ringing: servos whose gains leave slow coupled modes
        may still move seconds after the trajectory.
    torque_limits : float or array_like, shape (n,), optional
        N m; default the URDF's effort limits (none for robots without them).
    seed : int
        Of the noise.
    substeps : int
        Physics steps per control period.
    fluid : Fluid
        For a ViscousChain (required there): its links' mass and the drag on
        them, applied at every RK4 stage. The controller holds its torques
        over a period, so the trajectory's period must not exceed the links'
        fastest velocity relaxation time (:meth:`Fluid.relaxation_time`).
        The drag goes through MuJoCo's process-wide passive-force callback:
        swimmers in several threads are simulated one after the other.

    Raises
    ------
    ValueError
        Naming the argument: a robot whose physics MuJoCo does not run here
        (a 3D swimmer, a CustomChain), a trajectory for another robot (other
        joint count or names), noise or settle negative, rest not positive,
        delay not a whole number >= 0.
    ImportError
        Without MuJoCo.
    SimulationDiverged
        If MuJoCo's state blows up (an unstable controller).
    """
    robot = simulated_robot(scene_or_robot)
    if not isinstance(trajectory, Trajectory):
        raise ValueError(f"trajectory must be a zpm.Trajectory, got {type(trajectory).__name__}")
    n = robot.n_joints
    default_names = tuple(f"joint_{j}" for j in range(n))
    names = robot.joint_names
    if trajectory.n_joints != n or trajectory.joint_names not in (names, default_names):
        raise ValueError(f"trajectory is for another robot: joints {trajectory.joint_names}, the robot's {names}")
    if len(trajectory.t) < 2:
        raise ValueError("trajectory must have at least two samples")
    controller = PDServo() if controller is None else controller
    if not isinstance(controller, (PDServo, Tracker)):
        raise ValueError(f"controller must be a PDServo or a Tracker, got {type(controller).__name__}")
    noise = as_real(noise, "noise")
    settle = as_real(settle, "settle")
    if noise < 0 or settle < 0:
        raise ValueError(f"noise and settle must be >= 0, got {noise} and {settle}")
    rest = 0.0 if rest is None else as_positive(rest, "rest", 1e3)  # no speed is below 0: the whole hold
    delay = as_int(delay, "delay", minimum=0, maximum=10_000)
    substeps = as_int(substeps, "substeps", minimum=1, maximum=1000)
    rng = np.random.default_rng(as_int(seed, "seed", minimum=0))
    if torque_limits is None:
        effort = getattr(robot, "urdf_effort_limits", None)
        limit = np.full(n, np.inf) if effort is None else np.asarray(effort)
    else:
        limit = as_positive_per_joint(torque_limits, "torque_limits", n)

    rate = trajectory.rate
    if robot.connection is Connection.VISCOUS:
        fluid, swimmer = required_fluid(fluid), cast("ViscousChain", robot)  # a planar one: _robot refuses 3D swimmers
        if fluid.relaxation_time(swimmer) * rate < 1.0 - 1e-6:
            raise ValueError(f"trajectory: its rate ({rate:g} Hz) is below the fluid's relaxation rate; time it at "
                             f"rate >= {1.0 / fluid.relaxation_time(swimmer):.4g}")
    elif fluid is not None:
        raise ValueError("fluid: only a ViscousChain swims; this robot floats in vacuum")
    plant = Plant(robot, substeps, rate, fluid)
    if plant.drag is None:
        return _run(plant, robot, trajectory, controller, noise, delay, settle, rest, limit, rng, substeps, rate)
    with PASSIVE_CALLBACK:  # MuJoCo has one passive-force callback per process: one swimmer at a time
        previous = plant.mujoco.get_mjcb_passive()
        plant.mujoco.set_mjcb_passive(plant.drag)
        try:
            return _run(plant, robot, trajectory, controller, noise, delay, settle, rest, limit, rng, substeps, rate)
        finally:
            plant.mujoco.set_mjcb_passive(previous)


def _run(plant, robot, trajectory, controller, noise, delay, settle, rest, limit, rng, substeps, rate) -> Execution:
    n = robot.n_joints
    mujoco, model, data = plant.mujoco, plant.model, plant.data
    data.qpos[plant.qpos] = trajectory.q[0]
    mujoco.mj_forward(model, data)
    servo = controller.servo if isinstance(controller, Tracker) else controller
    kp, kd = servo.gains(plant, data)  # at the start shape, unless scheduled
    belief = mujoco.MjData(model)  # the controller's model state, set from the measurements
    rows = robot.held_rows

    extra = int(round(settle * rate))
    k = len(trajectory.t) + extra
    t = np.arange(k) / rate
    plan_q = np.vstack([trajectory.q, np.repeat(trajectory.q[-1:], extra, axis=0)])
    plan_qd, plan_qdd = (np.vstack([values, np.zeros((extra, n))]) for values in (trajectory.qd, trajectory.qdd))

    unstable = [mujoco.mjtWarning.mjWARN_BADQACC, mujoco.mjtWarning.mjWARN_BADQVEL, mujoco.mjtWarning.mjWARN_BADQPOS]
    q_out, qd_out, torque_out = np.zeros((k, n)), np.zeros((k, n)), np.zeros((k, n))
    poses = np.zeros((k, 4, 4))
    previous_noise = np.zeros(n)
    history: list[tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]] = []
    reference = trajectory.q[0].copy()
    still = 0  # consecutive periods at rest
    for i in range(k):
        q_true, qd_true = data.qpos[plant.qpos].copy(), data.qvel[plant.dof].copy()
        q_out[i], qd_out[i], poses[i] = q_true, qd_true, plant.base_pose()
        still = still + 1 if i >= len(trajectory.t) - 1 and np.abs(qd_true).max() < rest else 0
        sample = rng.normal(0.0, noise, n) if noise > 0 else np.zeros(n)
        history.append((q_true + sample, qd_true + (sample - previous_noise) * rate, data.qpos.copy(),
                        data.qvel.copy()))
        previous_noise = sample
        q_meas, qd_meas, qpos_meas, qvel_meas = history[max(0, len(history) - 1 - delay)]
        if len(history) > delay + 1:
            history.pop(0)
        q_plan, qd_plan, qdd_plan = plan_q[i], plan_qd[i], plan_qdd[i]
        if isinstance(controller, Tracker):
            p = robot.perturbation_map(q_meas)[rows]
            pinv = np.linalg.pinv(p)
            error = _base_error(plant, poses[max(0, i - delay)])[rows]
            rate_ref = (qd_plan + controller.joint_gain * (q_plan - q_meas - pinv @ (p @ (q_plan - q_meas)))
                        - controller.base_gain * pinv @ error)
            reference = reference + rate_ref / rate
            q_ref, qd_ref = reference, rate_ref
        else:
            q_ref, qd_ref = q_plan, qd_plan
        if servo.feedforward or servo.scheduled:
            belief.qpos[:], belief.qvel[:] = qpos_meas, qvel_meas
            belief.qpos[plant.qpos], belief.qvel[plant.dof] = q_meas, qd_meas
            mujoco.mj_forward(model, belief)
        if servo.scheduled:
            kp, kd = servo.gains(plant, belief)
        correction = kp * (q_ref - q_meas) + kd * (qd_ref - qd_meas)
        if servo.feedforward:
            tau = plant.free_base_torque(belief, qdd_plan + correction)
        else:
            tau = correction
        tau = np.clip(tau, -limit, limit)
        torque_out[i] = tau
        data.qfrc_applied[plant.dof] = tau
        for _ in range(substeps):
            mujoco.mj_step(model, data)
        if any(data.warning[w].number for w in unstable):
            raise SimulationDiverged(f"the simulation diverged at t = {t[i]:.4g} s: the controller is unstable "
                                     "at this bandwidth, gain or delay")
        if still > REST_WINDOW * rate:  # at rest: this row, with its period's torque, is the last
            k = i + 1
            break
    return Execution(t[:k], q_out[:k], qd_out[:k], plan_q[:k], torque_out[:k], poses[:k], float(robot.length_scale))
