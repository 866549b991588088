"""What drives the joints in :func:`zpm.simulate`: PD servos, and the tracker that feeds the base's error back."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from .._validation import as_bool, as_positive

if TYPE_CHECKING:
    from .plant import Plant


DEFAULT_BANDWIDTH = 10.0
"""Default servo bandwidth (Hz): a stock arm's joint position loop; Franka's example joint-impedance gains on
the Panda of :func:`zpm.scenarios.satellite_arm` give 5.6 to 14 Hz at its goal shape."""


@dataclass(frozen=True)
class PDServo:
    """Joint position servos of a given bandwidth, per joint or through MuJoCo's inverse dynamics.

    With ``w = 2 pi bandwidth`` and damping ratio ``zeta``:

    - ``feedforward=False``, stock servos, one per joint:
      ``tau_j = M_j (w^2 (q_ref - q) + 2 zeta w (qd_ref - qd))``, with ``M_j``
      the inertia joint j meets with the base and the other joints free
      (``1 / (M^-1)_jj`` of the Schur complement of MuJoCo's mass matrix over
      the base), so every joint alone responds like a second-order system of
      that bandwidth however light the base. ``M_j`` is taken at the start
      shape, as a stock arm's fixed gains, or with ``scheduled=True`` at the
      measured shape every period (gains scheduled on the inertia: fixed
      gains exceed the control rate's stability limit where the arm folds to
      a smaller inertia).
    - ``feedforward=True``, computed torque: the torques MuJoCo's inverse
      dynamics gives, base free, at the measured state, for the joint
      acceleration ``qdd_ref + w^2 (q_ref - q) + 2 zeta w (qd_ref - qd)``:
      the reference's feed-forward, and the same error dynamics on every joint
      whatever the coupling.

    Parameters
    ----------
    bandwidth : float
        Hz (default :data:`DEFAULT_BANDWIDTH`).
    damping : float
        Damping ratio zeta (1: critically damped).
    feedforward : bool
        Computed torque instead of independent joint servos.
    scheduled : bool
        Independent servos' gains from the inertia at the measured shape,
        every period, instead of at the start shape (computed torque always
        works at the measured state).
    """

    bandwidth: float = DEFAULT_BANDWIDTH
    damping: float = 1.0
    feedforward: bool = False
    scheduled: bool = False

    def __post_init__(self):
        as_positive(self.bandwidth, "bandwidth", 1e4)
        as_positive(self.damping, "damping", 100.0)
        as_bool(self.feedforward, "feedforward")
        as_bool(self.scheduled, "scheduled")

    def gains(self, plant: "Plant", data) -> tuple[np.ndarray, np.ndarray]:
        """Position and rate gains as joint accelerations per unit error: ``(w^2, 2 zeta w)``, scaled by each
        joint's inertia at ``data``'s shape for the independent servos (torques)."""
        w = 2 * np.pi * self.bandwidth
        scale = 1.0 if self.feedforward else 1.0 / np.diag(np.linalg.inv(plant.joint_inertia(data)))
        return np.asarray(scale * w * w), np.asarray(scale * 2 * self.damping * w)


@dataclass(frozen=True)
class Tracker:
    """Servos (``servo``) following the plan, with the base's measured error fed back through P.

    The servos' reference rate is ``qd_plan + joint_gain N N^T (q_plan - q) -
    P^+ (base_gain e)``: the plan's rate, a correction towards the plan
    projected onto the ZPM at the measured shape (``N N^T = I - P^+ P``, P the
    held rows of the robot's perturbation map there, so it moves the base
    only to second order), and the motion that turns the base back at rate
    ``base_gain`` (``e`` the measured rotation vector of the base, and its
    position in the base frame where the robot holds it). The reference
    angle integrates that rate. Driving ``e`` back changes the shape in P's
    row space: that trade is the price of a still base.

    Parameters
    ----------
    servo : PDServo
        The joint servos that track the reference.
    base_gain : float
        1/s; at most a fraction of the servos' bandwidth.
    joint_gain : float
        1/s.
    """

    servo: PDServo = field(default_factory=lambda: PDServo(feedforward=True))
    base_gain: float = 5.0
    joint_gain: float = 5.0

    def __post_init__(self):
        if not isinstance(self.servo, PDServo):
            raise ValueError(f"servo must be a PDServo, got {type(self.servo).__name__}")
        as_positive(self.base_gain, "base_gain", 1e4)
        as_positive(self.joint_gain, "joint_gain", 1e4)
