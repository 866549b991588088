"""End-effector tracking (the paper's Section IV, Figure 1).

The swimmer's hand nearest the shapes traces them one after another (right to
left) while the other hand is free. Two controllers drive the joints from the
residual between the hand and its desired position, both measured in the base
frame (the robot assumes its base stays where it started):

- kinematic: ``theta_dot = pinv(J) x_dot``, the hand Jacobian alone;
- dynamics-aware: ``theta_dot = pinv([J; P]) [x_dot; 0]``, which also asks for
  zero base velocity, i.e. moves on the zero-perturbation manifold.

Both use the bare pseudo-inverse, as the paper states; ``damping`` > 0
switches to damped least squares, ``A^T (A A^T + lambda^2 I)^-1``, bounded
near singular shapes. The dynamics-aware controller is solved on the ZPM
itself: ``theta_dot = N z`` with N an orthonormal basis of null(P) and
``z = pinv(J N) x_dot``, the same minimum-norm solution as
``pinv([J; P]) [x_dot; 0]`` wherever that has full rank, with
``P theta_dot = 0`` exact even where the hand task is damped. An optional
redundancy resolution (``posture_gain`` > 0) pulls towards the start shape in
the null space of the task (``(I - A^+ A) k (theta_0 - theta)``). Measured
(``zpm tracking``, docs/results/summary.md): neither damping nor the posture
term is needed on this task, from any of the start curls tried; the bare
pseudo-inverse tracks best, so both are off by default.

The base is then simulated (:func:`zpm.integrate_base`); errors are measured in
the world frame, where the shapes really are.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._validation import as_array, as_positive, as_real
from ..manifold.robot import MEASURING_STEP
from ..planar.metrics import to_world
from ..planar.models import ChainModel, ViscousChain

CONTROLLERS = ("kinematic", "dynamics-aware")


@dataclass(frozen=True)
class TrackingTask:
    """A hand, a desired hand trajectory and the starting shape.

    Attributes
    ----------
    model : ChainModel
    start : numpy.ndarray, shape (n,)
        Initial shape.
    hand : int
        0 (left) or 1 (right): the hand that tracks.
    desired : numpy.ndarray, shape (k, 2)
        Desired hand positions (world frame = initial base frame), one per time step.
    duration : float
        Seconds the trajectory lasts; sample i is at time ``i * duration / (k - 1)``.
    shapes : list of numpy.ndarray
        The outlines traced, for drawing.
    """

    model: ChainModel
    start: np.ndarray
    hand: int
    desired: np.ndarray
    duration: float
    shapes: list


def _outline(kind: str, centre, size: float, samples: int) -> np.ndarray:
    t = np.linspace(0.0, 1.0, samples)
    cx, cy = centre
    if kind == "circle":
        return np.column_stack([cx + size * np.cos(2 * np.pi * t), cy + size * np.sin(2 * np.pi * t)])
    corners = {
        "square": np.array([[1, 1], [-1, 1], [-1, -1], [1, -1], [1, 1]]) * size,
        "triangle": np.array([[size, -0.8 * size], [0, size], [-size, -0.8 * size], [size, -0.8 * size]]),
    }[kind]
    segments = np.linspace(0.0, len(corners) - 1, samples)
    x = np.interp(segments, np.arange(len(corners)), corners[:, 0])
    y = np.interp(segments, np.arange(len(corners)), corners[:, 1])
    return np.column_stack([cx + x, cy + y])


def paper_task(model: ChainModel | None = None, samples_per_shape: int = 300, speed: float = 0.05,
               curl: float = 0.45) -> TrackingTask:
    """The Figure-1 task: the right hand traces a square, a triangle and a circle, right to left.

    The swimmer starts curled, every joint at ``curl`` rad (arms towards +y).
    The shapes, 0.05 body lengths across, sit in a row 0.12 below the right
    hand; the hand moves between and around them at ``speed`` body lengths per
    second. The default 0.45 rad is not needed by the dynamics-aware
    controller (it tracks as well from 0.15 and 0.3, where J N is nearly
    singular: its smallest singular value is 0.004 at 0.15); it is kept
    because there the kinematic baseline tracks best, the comparison least
    favourable to zpm.
    """
    model = ViscousChain() if model is None else model
    start = np.full(model.n_joints, as_real(curl, "curl"))
    hand = model.hand_positions(start)[1]
    scale = model.length_scale
    size = 0.025 * scale
    offsets = np.array([[0.02, -0.12], [-0.04, -0.12], [-0.10, -0.12]]) * scale
    shapes = [_outline(kind, hand + o, size, samples_per_shape) for kind, o in zip(("square", "triangle", "circle"), offsets)]
    waypoints = [hand[None, :]]
    for outline in shapes:
        waypoints += [np.linspace(waypoints[-1][-1], outline[0], samples_per_shape // 4), outline]
    desired = np.vstack(waypoints)
    length = np.linalg.norm(np.diff(desired, axis=0), axis=1).sum()
    return TrackingTask(model, start, 1, desired, length / speed, shapes)


@dataclass(frozen=True)
class TrackingRun:
    """One controller on one task.

    ``path``, ``base`` and ``hand`` (world frame) hold every integration
    substep; ``time``, ``error`` and ``base_drift`` (body lengths, world frame)
    one value per sample of the desired trajectory.
    """

    controller: str
    time: np.ndarray
    path: np.ndarray
    base: np.ndarray
    hand: np.ndarray
    error: np.ndarray
    base_drift: np.ndarray

    @property
    def max_error(self) -> float:
        return float(self.error.max())

    @property
    def final_drift(self) -> float:
        return float(self.base_drift[-1])


def _damped_inverse(a: np.ndarray, damping: float) -> np.ndarray:
    if damping == 0.0:
        return np.linalg.pinv(a)
    return a.T @ np.linalg.inv(a @ a.T + damping**2 * np.eye(a.shape[0]))


def _posture(task: np.ndarray, pull: np.ndarray) -> np.ndarray:
    # The exact projector onto null(task): with the damped inverse, I - A+_l A
    # is not one, and the pull would leak into the task in weak directions.
    return pull - np.linalg.pinv(task) @ (task @ pull)


def _joint_rates(model: ChainModel, theta, hand: int, x_dot, controller: str, posture, posture_gain: float,
                 damping: float) -> np.ndarray:
    jacobian = model.hand_jacobian(theta)[2 * hand : 2 * hand + 2]
    pull = posture_gain * (posture - theta)
    if controller == "kinematic":
        return _damped_inverse(jacobian, damping) @ x_dot + _posture(jacobian, pull)
    basis = model.zpm_basis(theta)
    reduced = jacobian @ basis
    return basis @ (_damped_inverse(reduced, damping) @ x_dot + _posture(reduced, basis.T @ pull))


def track(
    task: TrackingTask,
    controller: str,
    max_joint_step: float = 5e-3,
    gain: float = 5.0,
    posture_gain: float = 0.0,
    damping: float = 0.0,
) -> TrackingRun:
    """Run ``controller`` on ``task``.

    The joints follow ``theta_dot = controller(x_dot)`` with ``x_dot = x_d_dot +
    gain (x_d - x)`` (base frame), integrated by the midpoint rule with as many
    substeps per sample of the desired trajectory as keep every substep's joint
    motion below ``max_joint_step`` rad; the base follows the resulting joint
    path (fourth-order Magnus, 1e-3 rad substeps).
    """
    if controller not in CONTROLLERS:
        raise ValueError(f"controller must be one of {CONTROLLERS}, got {controller!r}")
    gain = as_positive(gain, "gain")
    posture_gain = as_real(posture_gain, "posture_gain")
    damping = as_real(damping, "damping")
    if posture_gain < 0 or damping < 0:
        raise ValueError(f"posture_gain and damping must be >= 0, got {posture_gain} and {damping}")
    max_joint_step = as_positive(max_joint_step, "max_joint_step")
    model, desired = task.model, task.desired
    k = len(desired)
    interval = task.duration / (k - 1)
    velocity = np.gradient(desired, interval, axis=0)
    theta = as_array(task.start, "start", (model.n_joints,)).copy()
    posture = theta.copy()
    rows = [theta.copy()]
    sample_rows = [0]  # the row of path at each sample of the desired trajectory

    def rates(shape, i, a):
        target = (1 - a) * desired[i] + a * desired[i + 1]
        x_dot = (1 - a) * velocity[i] + a * velocity[i + 1] + gain * (target - model.hand_positions(shape)[task.hand])
        return _joint_rates(model, shape, task.hand, x_dot, controller, posture, posture_gain, damping)

    for i in range(k - 1):
        # Rates at both ends of the interval (the start alone can be small where
        # the feed-forward vanishes, e.g. at a waypoint).
        fastest = max(np.abs(rates(theta, i, 0.0)).max(), np.abs(rates(theta, i, 1.0)).max())
        substeps = max(1, int(np.ceil(fastest * interval / max_joint_step)))
        dt = interval / substeps
        for s in range(substeps):
            half = theta + 0.5 * dt * rates(theta, i, s / substeps)
            theta = theta + dt * rates(half, i, (s + 0.5) / substeps)
            rows.append(theta.copy())
        sample_rows.append(len(rows) - 1)
    path = np.array(rows)
    base = model.integrate_base(path, max_step=MEASURING_STEP)
    hands = np.array([to_world(g, model.hand_positions(t)[task.hand][None, :])[0] for g, t in zip(base, path)])
    scale = model.length_scale
    return TrackingRun(
        controller=controller,
        time=np.linspace(0.0, task.duration, k),
        path=path,
        base=base,
        hand=hands,
        error=np.linalg.norm(hands[sample_rows] - desired, axis=1) / scale,
        base_drift=np.hypot(base[:, 0] - base[0, 0], base[:, 1] - base[0, 1])[sample_rows] / scale,
    )
