"""Three-dimensional floating-base robots: trees of rigid bodies on a free base, from arrays or URDF.

The base (body 0, the URDF root) floats freely and the total momentum stays
zero, so the base's body twist is a linear map of the joint rates,
``xi_b = P(q) q_dot`` with ``P`` 6 x n. Rows are ``(v_x, v_y, v_z, omega_x,
omega_y, omega_z)`` of the base's body twist in its own frame (Pinocchio's
free-flyer velocity convention).
"""

from __future__ import annotations

import os
from importlib.metadata import PackageNotFoundError, distribution
from pathlib import Path
from typing import Sequence

import numpy as np

from . import _core
from ._validation import as_array, as_positive
from .integration import DEFAULT_MAX_STEP


def example_robot_urdf(relative: str) -> Path:
    """The path of a URDF of example-robot-data (``pip install example-robot-data``), e.g.
    ``example_robot_urdf("panda_description/urdf/panda.urdf")``.

    Raises
    ------
    FileNotFoundError
        If example-robot-data is not installed or has no such file.
    """
    try:
        robots = distribution("example-robot-data").locate_file("cmeel.prefix/share/example-robot-data/robots")
    except PackageNotFoundError:
        raise FileNotFoundError("example-robot-data is not installed (pip install example-robot-data)") from None
    path = Path(robots) / relative
    if not path.is_file():
        raise FileNotFoundError(f"example-robot-data has no {relative}")
    return path


class FreeFloatingRobot:
    """A tree of rigid bodies joined by revolute joints on a free-floating base, zero total momentum.

    Parameters
    ----------
    parents : array_like of int, shape (n,)
        Body that joint j hangs from (0 the base, else an earlier joint's body
        ``j' + 1`` with ``j' < j``); joint j carries body ``j + 1``.
    placements : array_like, shape (n, 4, 4)
        Homogeneous pose of joint j's frame in its parent body's frame at q = 0.
    axes : array_like, shape (n, 3)
        Unit rotation axis of joint j in its frame.
    masses : array_like, shape (n + 1,)
        Mass of each body (body 0 the base).
    coms : array_like, shape (n + 1, 3)
        Centre of mass of each body in its frame.
    inertias : array_like, shape (n + 1, 3, 3)
        Rotational inertia of each body about its centre of mass, body axes.
    joint_names, body_names : sequence of str, optional
        Names (default ``joint_<j>`` and ``body_<i>``).

    Raises
    ------
    ValueError
        For arrays of the wrong shape or not finite, a parent that is not an
        earlier body, an axis not of unit length, a rotation that is not one,
        an inertia that is not symmetric positive semi-definite, or no mass.
    """

    __slots__ = ("_core", "_joint_names", "_body_names")

    def __init__(self, parents, placements, axes, masses, coms, inertias,
                 joint_names: Sequence[str] | None = None, body_names: Sequence[str] | None = None):
        parents = np.asarray(parents)
        if parents.ndim != 1 or not np.issubdtype(parents.dtype, np.integer):
            raise TypeError("parents must be a 1-D array of integers")
        n = len(parents)
        tree = _core.SpatialTree(parents.astype(float), as_array(placements, "placements", (n, 4, 4)),
                                 as_array(axes, "axes", (n, 3)), as_array(masses, "masses", (n + 1,)),
                                 as_array(coms, "coms", (n + 1, 3)), as_array(inertias, "inertias", (n + 1, 3, 3)))
        self._init(tree, joint_names or [f"joint_{j}" for j in range(n)],
                   body_names or [f"body_{i}" for i in range(n + 1)])

    def _init(self, tree, joint_names, body_names):
        if len(joint_names) != tree.n_joints or len(body_names) != tree.n_bodies:
            raise ValueError(f"joint_names and body_names must have {tree.n_joints} and {tree.n_bodies} entries")
        object.__setattr__(self, "_core", tree)
        object.__setattr__(self, "_joint_names", tuple(joint_names))
        object.__setattr__(self, "_body_names", tuple(body_names))

    def __setattr__(self, name, value):
        raise AttributeError(f"{type(self).__name__} is immutable")

    @classmethod
    def from_urdf(cls, path: str | os.PathLike, base_link: str | None = None,
                  joints: Sequence[str] | None = None) -> "FreeFloatingRobot":
        """Read a robot from a URDF file (urdfdom's parser, in the compiled core).

        Parameters
        ----------
        path : path
            The URDF file.
        base_link : str, optional
            The floating base; it must be the URDF root (the default).
        joints : sequence of str, optional
            Names of the joints to plan, revolute or continuous (default: all
            of those). Every other joint is locked at 0 and the link it carries
            merged into its parent, inertia included.

        Raises
        ------
        ValueError
            For a file that does not parse, a base_link that is not the root, an
            unknown or non-revolute joint name, or a floating joint below the root.
        """
        robot = _core.load_urdf(os.fspath(path), base_link or "", list(joints or []))
        self = cls.__new__(cls)
        self._init(robot.tree, robot.joint_names, robot.body_names)
        return self

    @property
    def n_joints(self) -> int:
        """Planned joints (the columns of P)."""
        return self._core.n_joints

    @property
    def n_bodies(self) -> int:
        """Bodies, the base included."""
        return self._core.n_bodies

    @property
    def joint_names(self) -> tuple[str, ...]:
        """Name of each joint, in the order of ``q``."""
        return self._joint_names

    @property
    def body_names(self) -> tuple[str, ...]:
        """Name of each body (0: the base)."""
        return self._body_names

    def perturbation_map(self, q) -> np.ndarray:
        """P(q), shape (6, n): the base's body twist ``(v, omega)`` per unit joint rate.

        Parameters
        ----------
        q : array_like, shape (n,)
            Joint angles (rad).

        Returns
        -------
        numpy.ndarray, shape (6, n)
            Computed by composite rigid bodies: the momentum in the base
            frame, ``sum_i I_i (xi_b + sum_j S_j q_dot_j)`` over the bodies and
            the joints they hang from, vanishes, so ``P = -I_total^-1 [I_subtree(j) S_j]``.
        """
        return self._core.perturbation_map(q)

    @property
    def masses(self) -> np.ndarray:
        """Mass of each body, shape (n_bodies,)."""
        return self._core.masses

    @property
    def coms(self) -> np.ndarray:
        """Centre of mass of each body in its own frame, shape (n_bodies, 3)."""
        return self._core.coms

    def body_poses(self, q) -> np.ndarray:
        """Homogeneous poses of the bodies in the base frame, shape (n_bodies, 4, 4)."""
        return self._core.body_poses(q)

    def integrate_base(self, path, base_pose=None, max_step: float = DEFAULT_MAX_STEP) -> np.ndarray:
        """World poses of the base along a piecewise-linear joint path, zero momentum throughout.

        Integrates ``g_dot = g hat(P(q) q_dot)`` with each segment cut into
        equal substeps of joint-space length at most ``max_step`` (rad), each a
        fourth-order Magnus step, so the error falls as ``max_step**4``.

        Parameters
        ----------
        path : array_like, shape (k, n)
            Configurations, k >= 1.
        base_pose : array_like, shape (4, 4), optional
            World pose of the base at ``path[0]`` (default identity).
        max_step : float
            Substep bound (rad).

        Returns
        -------
        numpy.ndarray, shape (k, 4, 4)
        """
        start = np.eye(4) if base_pose is None else as_array(base_pose, "base_pose", (4, 4))
        return self._core.integrate_base(as_array(path, "path", (None, self.n_joints)), start,
                                         as_positive(max_step, "max_step"))
