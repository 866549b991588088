"""The ZPM's first Lie brackets, and a sub-Riemannian distance estimate built on them (``zpm/manifold/brackets.hpp``).

The ZPM at a shape is the null space of the rows of P that count, ``S``, with
an orthonormal basis ``N``. The vertical part of the bracket of two basis
fields, ``F_ij = S+ (dS(N_j) N_i - dS(N_i) N_j)``, is the direction off the
ZPM that a small horizontal loop enclosing area ``A_ij`` in the ``(N_i, N_j)``
plane moves the shape by: ``sum A_ij F_ij`` to second order. Closing a
vertical gap of size ``v`` therefore takes a loop of length about
``c sqrt(v)``, which is what makes the ZPM expensive to move across.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._parts import perturbation_core
from .robot import Robot
from .._validation import as_rank_tolerance
from .robot import DEFAULT_RANK_TOLERANCE


@dataclass(frozen=True)
class BracketCurvature:
    """The ZPM's first brackets at a shape (:func:`bracket_curvature`).

    Attributes
    ----------
    basis : numpy.ndarray, shape (n, k)
        Orthonormal basis ``N`` of the ZPM.
    vertical : numpy.ndarray, shape (n, k (k - 1) / 2)
        ``F``: column ``c`` is ``F_ij`` of the pair ``pairs[c] = (i, j)``, ``i < j``.
    singular_values : numpy.ndarray
        Of ``vertical``, descending.
    rank : int
        Rank of ``vertical``: how many directions off the ZPM the first brackets reach.
    missing : int
        Rank of ``S``: how many directions the ZPM lacks.
    """

    basis: np.ndarray
    vertical: np.ndarray
    singular_values: np.ndarray
    rank: int
    missing: int

    @property
    def spans(self) -> bool:
        """Whether the first brackets reach every direction the ZPM lacks (bracket-generating at first order)."""
        return self.rank >= self.missing

    @property
    def pairs(self) -> list[tuple[int, int]]:
        k = self.basis.shape[1]
        return [(i, j) for i in range(k) for j in range(i + 1, k)]


def bracket_curvature(model: Robot, theta, rank_tolerance: float = DEFAULT_RANK_TOLERANCE) -> BracketCurvature:
    """The ZPM's first brackets at ``theta`` for a planar chain or a 3D robot.

    Raises
    ------
    ValueError
        If ``theta`` is not ``n_joints`` finite values, or ``rank_tolerance`` is not in [1e-16, 0.5].
    """
    g = perturbation_core(model).bracket_curvature(theta, as_rank_tolerance(rank_tolerance))
    return BracketCurvature(np.asarray(g.basis), np.asarray(g.vertical), np.asarray(g.singular_values), g.rank,
                            g.missing)


def zpm_distance(model: Robot, a, b, rank_tolerance: float = DEFAULT_RANK_TOLERANCE) -> float:
    """An estimate of the length of the shortest zero-perturbation path from ``a`` to ``b`` (rad).

    The part of ``b - a`` along the ZPM at the midpoint, plus the length
    ``sqrt(2 pi ||A||_*)`` of a loop whose areas ``A`` (least squares over the
    bracket pairs, nuclear norm) produce the rest to first order: an upper
    bound on the first-order shortest loop, meaningful for nearby shapes;
    ``inf`` where the first brackets do not reach the gap.

    Raises
    ------
    ValueError
        If ``a`` or ``b`` is not ``n_joints`` finite values, or ``rank_tolerance`` is not in [1e-16, 0.5].
    """
    return float(perturbation_core(model).zpm_distance(a, b, as_rank_tolerance(rank_tolerance)).total)
