"""Timed joint trajectories: a planned path timed under joint limits, and its exports.

:func:`time_parametrize` times a geometric path with TOPP-RA (the ``toppra``
package): time-optimal under per-joint velocity and acceleration limits,
from rest to rest. Both models zpm models make the base's velocity
linear in the joint rates, so a zero-perturbation path stays one under any
timing; what a timing must not do is leave the path. TOPP-RA needs a path
that is twice differentiable, so the trajectory follows a cubic spline
through the path's rows (in arc length), refined until it keeps within
``tolerance`` of the polyline between every pair of rows: see
:func:`time_parametrize` for what that stray costs in base motion.
"""

from __future__ import annotations

import csv
import io
import json
import os
from pathlib import Path
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from .._io import write_json, write_text
from .._validation import as_array, as_positive, as_positive_per_joint
from ..manifold.robot import is_robot

DEFAULT_TOLERANCE = 1e-5
"""How far (rad) the timed spline may stray from the planned polyline by default."""

MAX_REFINEMENTS = 64
"""Rounds of knot insertion :func:`time_parametrize` makes at most to meet its tolerance."""

_NARROW_REFINEMENTS = 24  # rounds that halve only the straying intervals and their neighbours, before widening

GRID_STEP = 0.05
"""Largest arc length (rad) between TOPP-RA's grid points: the timing switches between its bounds only there."""

_STRAY_SAMPLES = 8  # spline samples per knot interval at which the stray is measured


@dataclass(frozen=True)
class Trajectory:
    """A joint trajectory sampled at a fixed rate, from rest to rest.

    Attributes
    ----------
    t : numpy.ndarray, shape (k,)
        Sample times (s), ``t[i] = i / rate``.
    q, qd, qdd : numpy.ndarray, shape (k, n)
        Joint angles (rad), rates (rad/s) and accelerations (rad/s^2) at ``t``.
    joint_names : tuple of str
        Name of each joint, in the order of the columns.
    """

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    joint_names: tuple[str, ...]

    def __post_init__(self):
        names = self.joint_names
        if not isinstance(names, (list, tuple)) or not all(isinstance(name, str) for name in names):
            raise ValueError(f"joint_names must be a sequence of strings, got {names!r}")
        object.__setattr__(self, "joint_names", tuple(names))
        k = len(self.t)
        for name in ("q", "qd", "qdd"):
            value = getattr(self, name)
            if value.shape != (k, len(self.joint_names)):
                raise ValueError(f"{name} must have shape ({k}, {len(self.joint_names)}), got {value.shape}")
        for name in ("t", "q", "qd", "qdd"):
            getattr(self, name).flags.writeable = False

    @property
    def duration(self) -> float:
        """Time of the last sample (s)."""
        return float(self.t[-1])

    @property
    def rate(self) -> float:
        """Samples per second (inf for a trajectory of one sample)."""
        return float((len(self.t) - 1) / self.t[-1]) if len(self.t) > 1 else float("inf")

    @property
    def n_joints(self) -> int:
        """Columns of ``q``."""
        return len(self.joint_names)

    def as_joint_trajectory(self) -> dict:
        """The trajectory as a dict in the layout of ROS ``trajectory_msgs/JointTrajectory``: ``header``,
        ``joint_names`` and ``points``, each with ``positions``, ``velocities``, ``accelerations`` and
        ``time_from_start`` (``{"sec", "nanosec"}``, a ``builtin_interfaces/Duration``)."""
        points = []
        for i, time in enumerate(self.t):
            nanoseconds = int(round(float(time) * 1e9))
            points.append({"positions": self.q[i].tolist(), "velocities": self.qd[i].tolist(),
                           "accelerations": self.qdd[i].tolist(), "effort": [],
                           "time_from_start": {"sec": nanoseconds // 10**9, "nanosec": nanoseconds % 10**9}})
        return {"header": {"stamp": {"sec": 0, "nanosec": 0}, "frame_id": ""},
                "joint_names": list(self.joint_names), "points": points}

    @classmethod
    def from_joint_trajectory(cls, message: dict) -> "Trajectory":
        """The trajectory of a dict in :meth:`as_joint_trajectory`'s layout."""
        points = message["points"]
        t = np.array([p["time_from_start"]["sec"] + 1e-9 * p["time_from_start"]["nanosec"] for p in points])
        q, qd, qdd = (np.array([p[key] for p in points], dtype=float).reshape(len(points), -1)
                      for key in ("positions", "velocities", "accelerations"))
        return cls(t, q, qd, qdd, tuple(message["joint_names"]))

    def to_json(self, path: str | os.PathLike) -> None:
        """Write :meth:`as_joint_trajectory` as JSON (atomically)."""
        write_json(Path(path), self.as_joint_trajectory())

    @classmethod
    def from_json(cls, path: str | os.PathLike) -> "Trajectory":
        """Read a file :meth:`to_json` wrote."""
        with open(path) as stream:
            return cls.from_joint_trajectory(json.load(stream))

    def to_csv(self, path: str | os.PathLike) -> None:
        """Write one line per sample: ``t``, then ``q_<joint>``, ``qd_<joint>`` and ``qdd_<joint>`` for each joint."""
        text = io.StringIO()
        writer = csv.writer(text)
        writer.writerow(["t"] + [f"{kind}_{name}" for kind in ("q", "qd", "qdd") for name in self.joint_names])
        for row in np.column_stack([self.t, self.q, self.qd, self.qdd]):
            writer.writerow([repr(float(x)) for x in row])
        write_text(Path(path), text.getvalue())

    @classmethod
    def from_csv(cls, path: str | os.PathLike) -> "Trajectory":
        """Read a file :meth:`to_csv` wrote."""
        with open(path, newline="") as stream:
            rows = list(csv.reader(stream))
        header, values = rows[0], np.array(rows[1:], dtype=float).reshape(len(rows) - 1, len(rows[0]))
        n = (len(header) - 1) // 3
        names = tuple(column[2:] for column in header[1:1 + n])
        return cls(values[:, 0], values[:, 1:1 + n], values[:, 1 + n:1 + 2 * n], values[:, 1 + 2 * n:], names)


def _stray(spline, knots: np.ndarray, rows: np.ndarray) -> np.ndarray:
    """Per knot interval, the spline's largest distance from the chord between its two rows."""
    u = (np.arange(1, _STRAY_SAMPLES) / _STRAY_SAMPLES)[None, :]
    s = knots[:-1, None] + u * np.diff(knots)[:, None]
    chord = rows[:-1, None, :] + u[..., None] * np.diff(rows, axis=0)[:, None, :]
    return np.linalg.norm(spline(s) - chord, axis=2).max(axis=1)


def _spline_through(path: np.ndarray, tolerance: float):
    """A cubic spline in arc length through the rows of ``path``, with knots added on its chords (midpoints of
    the straying ones and their neighbours) until it strays from every chord by at most ``tolerance``: its knots and rows (natural end conditions;
    two rows give their chord)."""
    from scipy.interpolate import CubicSpline

    rows = path
    for refinement in range(MAX_REFINEMENTS + 1):
        knots = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(rows, axis=0), axis=1))])
        far = _stray(CubicSpline(knots, rows, bc_type="natural"), knots, rows) > tolerance
        if not far.any():
            return knots, rows
        # Their neighbours too: halving one interval alone moves the spline's ringing next door, one a pass.
        # Along a run of slightly curved rows that wave can outlast the narrow rounds; later rounds halve
        # one more interval on either side each time, so that it cannot.
        reach = 1 + max(0, refinement - _NARROW_REFINEMENTS)
        marked = far.copy()
        for offset in range(1, reach + 1):
            marked[offset:] |= far[:-offset]
            marked[:-offset] |= far[offset:]
        midpoints = 0.5 * (rows[:-1] + rows[1:])[marked]
        rows = np.insert(rows, np.flatnonzero(marked) + 1, midpoints, axis=0)
    raise ValueError(f"tolerance {tolerance:g} rad not met after {MAX_REFINEMENTS} refinements; the path has "
                     "corners too sharp for it (raise tolerance)")


def time_parametrize(path, velocity_limits, acceleration_limits, *, rate: float = 1000.0,
                     joint_names: Sequence[str] | None = None, tolerance: float = DEFAULT_TOLERANCE) -> Trajectory:
    """Time a joint path as fast as the joints' velocity and acceleration limits allow, from rest to rest.

    TOPP-RA (``toppra``; reachability analysis, a constant path acceleration
    between grid points, so every sample is the path at its arc length)
    times a cubic spline through the path's rows, parametrized by arc length.
    The spline passes through every row and is refined (knots inserted at
    the midpoints of the chords it strays from and of their neighbours) until it strays from every chord of the polyline by at
    most ``tolerance``. That stray is the only departure from the plan, and
    it moves the base: ``zpm execute`` records what it costs for every plan
    it times (``promised_rotation`` in ``docs/results/execution``).

    Parameters
    ----------
    path : array_like, shape (k, n), or zpm.PlanResult
        Joint path (rad), k >= 1; a solved plan's ``path``. Repeated rows are dropped.
    velocity_limits : float, array_like of shape (n,), or FreeFloatingRobot
        Largest joint rate per joint (rad/s), positive; a robot read from a
        URDF supplies its joints' velocity limits (and its joint names).
    acceleration_limits : float or array_like, shape (n,)
        Largest joint acceleration per joint (rad/s^2), positive.
    rate : float
        Samples per second of the returned trajectory (at most 1e6).
    joint_names : sequence of str, optional
        Names of the columns (default the robot's, else ``joint_<j>``).
    tolerance : float
        Largest distance (rad) of the timed path from the polyline.

    Returns
    -------
    Trajectory
        Sampled at ``t = i / rate`` up to the first sample at or past the
        optimal duration, where it is at rest at ``path[-1]``.

    Raises
    ------
    ValueError
        Naming the argument: a path not of shape (k, n) or not finite, limits
        that are not positive and finite or not one per joint, a robot without
        URDF velocity limits, joint names of the wrong count.
    """
    rows = getattr(path, "path", path)
    if getattr(path, "solved", True) is False:
        raise ValueError("path is a PlanResult that was not solved")
    rows = as_array(rows, "path", (None, None))
    if len(rows) == 0:
        raise ValueError("path must have at least one row")
    n = rows.shape[1]
    if is_robot(velocity_limits):
        robot = velocity_limits
        urdf_limits = getattr(robot, "urdf_velocity_limits", None)
        if urdf_limits is None or not np.all(np.isfinite(urdf_limits)):
            raise ValueError("velocity_limits: the robot has no URDF velocity limit for every joint; pass them")
        if robot.n_joints != n:
            raise ValueError(f"velocity_limits: the robot has {robot.n_joints} joints, path has {n} columns")
        joint_names = robot.joint_names if joint_names is None else joint_names
        velocity_limits = urdf_limits
    velocity = as_positive_per_joint(velocity_limits, "velocity_limits", n)
    acceleration = as_positive_per_joint(acceleration_limits, "acceleration_limits", n)
    rate = as_positive(rate, "rate", 1e6)
    tolerance = as_positive(tolerance, "tolerance")
    names = tuple(f"joint_{j}" for j in range(n)) if joint_names is None else tuple(str(x) for x in joint_names)
    if len(names) != n:
        raise ValueError(f"joint_names must have {n} entries, got {len(names)}")

    keep = np.concatenate([[True], np.linalg.norm(np.diff(rows, axis=0), axis=1) > 0.0])
    rows = rows[keep]
    if len(rows) == 1:
        zero = np.zeros((1, n))
        return Trajectory(np.zeros(1), rows.copy(), zero, zero.copy(), names)

    try:
        import toppra
        import toppra.algorithm
        import toppra.constraint
    except ImportError:
        raise ImportError("zpm.time_parametrize needs TOPP-RA (pip install 'zpm[trajectory]')") from None

    knots, waypoints = _spline_through(rows, tolerance)
    # The very spline whose stray was checked: TOPP-RA's default boundary condition (not-a-knot) builds another.
    interpolator = toppra.SplineInterpolator(knots, waypoints, bc_type="natural")
    # At least four grid points per knot interval, at most GRID_STEP apart; the limits hold at the grid points,
    # and between them the timing is stretched uniformly (below) by the little they are exceeded there.
    pieces = np.maximum(4, np.ceil(np.diff(knots) / GRID_STEP)).astype(int)
    grid = np.concatenate([np.linspace(a, b, p, endpoint=False) for a, b, p in zip(knots[:-1], knots[1:], pieces)]
                          + [knots[-1:]])
    constraints = [toppra.constraint.JointVelocityConstraint(velocity),
                   toppra.constraint.JointAccelerationConstraint(acceleration)]
    solver = toppra.algorithm.TOPPRA(constraints, interpolator, gridpoints=grid, parametrizer="ParametrizeConstAccel")
    timed = solver.compute_trajectory(0.0, 0.0)
    if timed is None:
        raise ValueError("TOPP-RA found no timing of path within the limits")
    dense = np.linspace(0.0, timed.duration, max(2, int(np.ceil(timed.duration * rate)) + 1))
    stretch = max(1.0, float(np.max(np.abs(timed(dense, 1)) / velocity)),
                  float(np.sqrt(np.max(np.abs(timed(dense, 2)) / acceleration))))
    duration = stretch * timed.duration
    t = np.arange(int(np.ceil(duration * rate - 1e-9)) + 1) / rate
    s = np.minimum(t / stretch, timed.duration)
    q, qd, qdd = timed(s), timed(s, 1) / stretch, timed(s, 2) / stretch**2
    after = t >= duration
    q[after], qd[after], qdd[after] = rows[-1], 0.0, 0.0
    return Trajectory(t, q, qd, qdd, names)
