"""The ZPM at a shape, for every robot: its basis, rank, isolated points and projections onto it.

Planar chains (:class:`zpm.ChainModel`) and spatial robots (:class:`zpm.FreeFloatingRobot`) inherit these
from :class:`ZeroPerturbationQueries`; the compiled core computes them from the rows of P that count.
"""

from __future__ import annotations

import numpy as np

from . import _core
from ._validation import as_rank_tolerance

DEFAULT_RANK_TOLERANCE: float = _core.DEFAULT_RANK_TOLERANCE
"""Singular values of P's selected rows at or below this times the largest count as zero (the core's)."""


class ZeroPerturbationQueries:
    """The zero-perturbation manifold of a robot at a shape; mixed into every model."""

    __slots__ = ()

    def _perturbation_core(self):
        """The compiled ``PerturbationMap``."""
        raise NotImplementedError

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
            times the largest count as zero, in (0, 1).

        Returns
        -------
        numpy.ndarray, shape (n_joints,)
            ``delta - S^T (S S^T)^-1 S delta``, or, where S is close to losing
            rank, the projection onto the SVD basis of :meth:`zpm_basis`.
        """
        if type(rank_tolerance) is not float:  # the core checks a float's range itself
            rank_tolerance = as_rank_tolerance(rank_tolerance)
        return self._perturbation_core().project_onto_zpm(theta, delta, rank_tolerance)
