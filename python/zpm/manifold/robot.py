"""The interface every robot zpm models offers: planar chains and spatial trees, viscous or zero momentum.

Planning, integration, simulation, drawing and the protocol use a robot
through these members only, never through its type: :class:`Robot` holds
what every robot computes alike (the ZPM at a shape, the base along a path),
and each kind of robot supplies its kinematics and its compiled map.
"""

from __future__ import annotations

import enum
from typing import TypeGuard

import numpy as np

from .. import _core
from .._validation import as_array, as_positive, as_rank_tolerance
from ..poses import rotation_vector

DEFAULT_RANK_TOLERANCE: float = _core.DEFAULT_RANK_TOLERANCE
"""Singular values of P's selected rows at or below this times the largest count as zero (the core's)."""

DEFAULT_MAX_STEP = 1e-2
"""Default substep bound (rad, joint-space norm) of :meth:`Robot.integrate_base`."""

MEASURING_STEP = 1e-3
"""Substep bound (rad) of every measurement of a plan's base motion (:meth:`Robot.base_displacement`, the
protocol, the studies): fourth order, so its own error is far below what it measures."""


class Connection(str, enum.Enum):
    """What makes the base move when the joints do: the physics behind a robot's perturbation map."""

    VISCOUS = "viscous"
    """Drag balance at low Reynolds number (resistive-force theory): a swimmer."""
    ZERO_MOMENTUM = "zero_momentum"
    """Conservation of zero total momentum: a free-floating (orbital) robot."""
    CUSTOM = "custom"
    """A map given by the user: zpm does not know its physics."""


class Robot:
    """A floating-base robot: its joints, its perturbation map P and the zero-perturbation manifold it defines.

    Not constructed directly; every robot zpm models derives from it
    (:class:`~zpm.ChainModel` and :class:`~zpm.FreeFloatingRobot`). Rows of
    P are named by :attr:`base_components`; the rows that count as
    perturbation are :attr:`components`.
    """

    __slots__ = ()

    base_components: tuple[str, ...]
    """Names of the rows of P: the base's body velocity, ``("x", "y", "psi")`` in the plane, ``(v, omega)`` in 3D."""

    def _perturbation_core(self):
        """The compiled ``PerturbationMap``."""
        raise NotImplementedError

    @property
    def n_joints(self) -> int:
        """Joints: the columns of P."""
        return self._perturbation_core().n_joints

    @property
    def joint_names(self) -> tuple[str, ...]:
        """Name of each joint, in the order of the shape vector."""
        raise NotImplementedError

    @property
    def components(self) -> tuple[str, ...]:
        """The base components that count as perturbation, from :attr:`base_components`."""
        mask = self._perturbation_core().components
        return tuple(name for i, name in enumerate(self.base_components) if mask & (1 << i))

    @property
    def held_rows(self) -> np.ndarray:
        """Indices of :attr:`components` among P's rows."""
        return np.array([i for i, name in enumerate(self.base_components) if name in self.components], dtype=int)

    @property
    def spatial(self) -> bool:
        """Whether the base moves in 3D (on SE(3); P has 6 rows) rather than in the plane (SE(2); 3 rows)."""
        return len(self.base_components) == 6

    @property
    def connection(self) -> Connection:
        """The physics behind P."""
        raise NotImplementedError

    @property
    def length_scale(self) -> float:
        """The robot's size, the unit of :meth:`base_displacement`'s translation: a planar chain's body length,
        a 3D robot's reach."""
        raise NotImplementedError

    @property
    def base_body(self) -> int:
        """Index of the base among :meth:`body_poses`' bodies."""
        raise NotImplementedError

    def body_poses(self, q) -> np.ndarray:
        """Homogeneous poses of the bodies in the base frame, shape (n_bodies, 4, 4); planar links in z = 0."""
        raise NotImplementedError

    def perturbation_map(self, q) -> np.ndarray:
        """P(q): joint rates to the base's body velocity; for ``q`` of shape (k, n), k maps in one compiled loop."""
        return self._perturbation_core().perturbation_map(q)

    def perturbation_map_derivative(self, q) -> np.ndarray:
        """dP/dq, shape (n_joints, rows, n_joints): entry ``[j]`` is dP/dq_j.

        Exact to rounding for the built-in connections (one sweep over the
        bodies, then O(n^2)); a fourth-order central difference with step
        1e-3 rad for a map given as a function.
        """
        n = self.n_joints
        blocks = self._perturbation_core().perturbation_map_derivative(q)
        return np.ascontiguousarray(blocks.reshape(-1, n, n).transpose(1, 0, 2))

    def zpm_basis(self, theta, rank_tolerance: float = DEFAULT_RANK_TOLERANCE) -> np.ndarray:
        """Orthonormal basis of the zero-perturbation manifold at ``theta``.

        The null space of the rows of P(theta) named by ``components``, from a
        full SVD (Eigen's JacobiSVD). Singular values at or below
        ``rank_tolerance`` times the largest count as zero. Shape
        ``(n_joints, n_joints - r)`` with ``r`` the rank (see :meth:`zpm_rank`);
        ``(n, 0)`` where no motion is free of perturbation.
        """
        return self._perturbation_core().zpm_basis(theta, as_rank_tolerance(rank_tolerance))

    def zpm_rank(self, theta, rank_tolerance: float = DEFAULT_RANK_TOLERANCE) -> int:
        """Numerical rank of the selected rows of P(theta); below their count at singular shapes."""
        return self._perturbation_core().zpm_rank(theta, as_rank_tolerance(rank_tolerance))

    def isolated_on_zpm(self, theta, rank_tolerance: float = DEFAULT_RANK_TOLERANCE) -> bool:
        """Whether ``theta`` is an isolated point of the ZPM: no zero-perturbation motion reaches it.

        At a singular shape (see :meth:`zpm_rank`) with left null vector y of
        the selected rows S, a motion leaving along v needs ``v`` in the ZPM
        and ``v^T Q v = 0``, ``Q_ij = y^T dS[:, j]/dtheta_i``; where Q is
        definite on the ZPM, no motion does, and an exact plan cannot start
        there (ZPM-RRT's exact mode refuses such start shapes). The planar
        swimmer's U-shape folded at both ends of its base link is one; the
        straight shape is singular but not isolated.
        """
        return self._perturbation_core().isolated_on_zpm(theta, as_rank_tolerance(rank_tolerance))

    def project_onto_zpm(self, theta, delta, rank_tolerance: float = DEFAULT_RANK_TOLERANCE) -> np.ndarray:
        """Orthogonal projection of a joint displacement onto the ZPM at ``theta``.

        Parameters
        ----------
        theta : array_like, shape (n_joints,)
            The shape (rad).
        delta : array_like, shape (n_joints,)
            The joint displacement to project.
        rank_tolerance : float
            Singular values of the selected rows S of P at or below this
            times the largest count as zero, in [1e-16, 0.5].

        Returns
        -------
        numpy.ndarray, shape (n_joints,)
            ``delta - S^T (S S^T)^-1 S delta``, or, where S is close to losing
            rank, the projection onto the SVD basis of :meth:`zpm_basis`.
        """
        if type(rank_tolerance) is not float:  # the core checks a float's range itself
            rank_tolerance = as_rank_tolerance(rank_tolerance)
        return self._perturbation_core().project_onto_zpm(theta, delta, rank_tolerance)

    def integrate_base(self, path, base_pose=None, max_step: float | None = None) -> np.ndarray:
        """World poses of the base along a piecewise-linear joint path.

        Integrates ``g_dot = g * hat(xi)``, ``xi = P(q) q_dot`` (the base body
        velocity), with linear interpolation between consecutive rows of ``path``
        as the executed motion. Each segment is cut into equal substeps of
        joint-space length at most ``max_step``; each substep is a fourth-order
        Magnus step (two Gauss points, the group's exact exponential), so the
        error falls as ``max_step**4``. One integrator in the core serves both
        groups; the poses come back in the group's own form.

        Parameters
        ----------
        path : array_like, shape (k, n_joints)
            Joint configurations (rad), one per row, k >= 1.
        base_pose : array_like, optional
            World pose of the base at ``path[0]``: ``(x, y, psi)`` for a planar
            robot (default zeros), a 4 x 4 homogeneous matrix for a 3D robot
            (default identity).
        max_step : float, optional
            Substep bound in rad; default :data:`DEFAULT_MAX_STEP`.

        Returns
        -------
        numpy.ndarray
            Planar: shape (k, 3), ``(x, y, psi)`` per row with psi not wrapped (so
            a base that turned twice reads 4 pi). 3D: shape (k, 4, 4), homogeneous
            world poses of the base.
        """
        path = as_array(path, "path", (None, self.n_joints))
        if path.shape[0] == 0:
            raise ValueError("path must have at least one row")
        pose_shape, default = ((4, 4), np.eye(4)) if self.spatial else ((3,), np.zeros(3))
        start = default if base_pose is None else as_array(base_pose, "base_pose", pose_shape)
        step = DEFAULT_MAX_STEP if max_step is None else as_positive(max_step, "max_step")
        # The core refuses paths too long for the step.
        return _core.integrate_base(self._perturbation_core(), path, start, step)

    def base_displacement(self, path, max_step: float = MEASURING_STEP) -> np.ndarray:
        """The base's motion from ``path[0]`` to ``path[-1]`` in its start frame, the whole path integrated.

        Planar: ``(dx, dy, dpsi)``; 3D: ``(dx, dy, dz)`` then the rotation
        vector (rad). Translations in :attr:`length_scale` units.
        """
        end = self.integrate_base(path, max_step=max_step)[-1]
        if self.spatial:
            return np.concatenate([end[:3, 3] / self.length_scale, rotation_vector(end[:3, :3])])
        return np.array([end[0] / self.length_scale, end[1] / self.length_scale, end[2]])


def is_robot(value) -> TypeGuard[Robot]:
    """Whether ``value`` is a robot zpm models."""
    return isinstance(value, Robot)


def as_robot(value, name: str = "model") -> Robot:
    """``value`` if it is a robot zpm models; TypeError naming ``name`` otherwise."""
    if not is_robot(value):
        raise TypeError(f"{name} must be a zpm chain model or a zpm.FreeFloatingRobot, got {type(value).__name__}")
    return value
