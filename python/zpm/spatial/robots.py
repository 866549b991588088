"""Three-dimensional floating-base robots: trees of rigid bodies on a free base, from arrays or URDF.

The base (body 0, by default the URDF root) floats freely and the total momentum stays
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

from .. import _core
from .._core import SpatialModel, SpatialTree
from .._validation import as_array, as_int, as_positive
from ..planar.models import _component_mask
from ..manifold.robot import Connection, Robot

SPATIAL_COMPONENTS = ("vx", "vy", "vz", "wx", "wy", "wz")
"""Names of the rows of P for 3D robots: the base's body twist (v, omega)."""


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
    path = Path(str(robots)) / relative
    if not path.is_file():
        raise FileNotFoundError(f"example-robot-data has no {relative}")
    return path


class FreeFloatingRobot(Robot):
    """A tree of rigid bodies joined by revolute joints on a floating base.

    Built from arrays or URDF, the base floats freely with zero total
    momentum (a free-flying arm, a satellite). :func:`viscous_rod_chain`
    builds the other kind, a swimmer whose base moves by drag balance.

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
    components : sequence of str
        The base motions that count as perturbation when planning, from
        :data:`SPATIAL_COMPONENTS` (default all six: position and attitude).

    Raises
    ------
    ValueError
        For arrays of the wrong shape or not finite, a parent that is not an
        earlier body, an axis not of unit length, a rotation that is not one,
        an inertia that is not symmetric positive semi-definite, or no mass.
    """

    __slots__ = ("_core", "_map", "_connection", "_joint_names", "_body_names", "_frames", "_collision",
                 "_urdf_limits", "_urdf_rates")
    _core: SpatialTree
    _map: SpatialModel
    _connection: Connection
    base_components = SPATIAL_COMPONENTS
    _joint_names: tuple[str, ...]
    _body_names: tuple[str, ...]
    _frames: dict[str, tuple[int, np.ndarray]]
    _collision: tuple
    _urdf_limits: np.ndarray | None
    _urdf_rates: np.ndarray | None

    def __init__(self, parents, placements, axes, masses, coms, inertias,
                 joint_names: Sequence[str] | None = None, body_names: Sequence[str] | None = None,
                 components: Sequence[str] = SPATIAL_COMPONENTS):
        parents = np.asarray(parents)
        if parents.ndim != 1 or not np.issubdtype(parents.dtype, np.integer):
            raise TypeError("parents must be a 1-D array of integers")
        n = len(parents)
        tree = _core.SpatialTree(parents.astype(float), as_array(placements, "placements", (n, 4, 4)),
                                 as_array(axes, "axes", (n, 3)), as_array(masses, "masses", (n + 1,)),
                                 as_array(coms, "coms", (n + 1, 3)), as_array(inertias, "inertias", (n + 1, 3, 3)))
        self._init(tree, joint_names or [f"joint_{j}" for j in range(n)],
                   body_names or [f"body_{i}" for i in range(n + 1)],
                   _core.spatial_zero_momentum(tree, _component_mask(components, SPATIAL_COMPONENTS)))

    def _init(self, tree, joint_names, body_names, model, collision=(), joint_limits=None, rate_limits=None,
              connection: Connection = Connection.ZERO_MOMENTUM, frames=None):
        if len(joint_names) != tree.n_joints or len(body_names) != tree.n_bodies:
            raise ValueError(f"joint_names and body_names must have {tree.n_joints} and {tree.n_bodies} entries")
        frames = {name: (i, np.eye(4)) for i, name in enumerate(body_names)} if frames is None else dict(frames)
        for _, placement in frames.values():
            placement.flags.writeable = False
        object.__setattr__(self, "_frames", frames)
        object.__setattr__(self, "_connection", connection)
        object.__setattr__(self, "_collision", tuple(collision))
        object.__setattr__(self, "_urdf_limits", joint_limits)
        object.__setattr__(self, "_urdf_rates", rate_limits)
        object.__setattr__(self, "_core", tree)
        object.__setattr__(self, "_map", model)
        object.__setattr__(self, "_joint_names", tuple(joint_names))
        object.__setattr__(self, "_body_names", tuple(body_names))

    def __setattr__(self, name, value):
        raise AttributeError(f"{type(self).__name__} is immutable")

    def _perturbation_core(self):
        return self._map

    @classmethod
    def from_urdf(cls, path: str | os.PathLike, base_link: str | None = None,
                  joints: Sequence[str] | None = None,
                  components: Sequence[str] = SPATIAL_COMPONENTS, collision: bool = True,
                  package_dirs: Sequence[str | os.PathLike] = ()) -> "FreeFloatingRobot":
        """Read a robot from a URDF file (urdfdom's parser, in the compiled core), with its
        collision geometry and joint limits.

        Parameters
        ----------
        path : path
            The URDF file.
        base_link : str, optional
            The floating base link (default the URDF root). Below another
            link the tree is re-rooted there: a joint crossed from child to
            parent turns the parent by -q, q keeping the URDF's sign and limits.
        joints : sequence of str, optional
            Names of the joints to plan, revolute or continuous (default: all
            of those). Every other joint is locked at 0 and the link it carries
            merged into its parent, inertia included.
        components : sequence of str
            As for the constructor.
        collision : bool
            Read the links' collision geometry (boxes, spheres, cylinders, STL
            meshes; :attr:`collision_shapes`). False skips it, and the mesh files.
        package_dirs : sequence of path
            Where ``package://name/...`` mesh names are looked up: folders
            holding the package folder ``name``, or that folder itself; then
            the folders above the URDF's.

        Raises
        ------
        ValueError
            For a file that does not parse, a base_link that is not a link, an
            unknown or non-revolute joint name, a floating joint below the root,
            or a mesh that cannot be found or is not STL.
        """
        robot = _core.load_urdf(os.fspath(path), base_link or "", list(joints or []), bool(collision),
                                [os.fspath(d) for d in package_dirs])
        self = cls.__new__(cls)
        self._init(robot.tree, robot.joint_names, robot.body_names,
                   _core.spatial_zero_momentum(robot.tree, _component_mask(components, SPATIAL_COMPONENTS)),
                   robot.collision, robot.joint_limits, (robot.velocity_limits, robot.effort_limits))
        return self

    @classmethod
    def from_mjcf(cls, path: str | os.PathLike, base_body: str | None = None, joints: Sequence[str] | None = None,
                  components: Sequence[str] = SPATIAL_COMPONENTS, collision: bool = True) -> "FreeFloatingRobot":
        """Read a robot from an MJCF file through MuJoCo's own compiler (``pip install zpm[sim]``).

        Parameters
        ----------
        path : path
            The MJCF (MuJoCo XML) file; MuJoCo resolves its includes, defaults and meshes.
        base_body : str, optional
            The floating base (default: the body with the free joint). Its
            subtree is the robot; what lies above it is left out.
        joints : sequence of str, optional
            The hinge joints to plan (default: every hinge below the base).
            Bodies that no planned hinge moves are merged into their parents,
            inertia included, and keep their names as frames
            (:attr:`frames`) a :class:`~zpm.HandGoal` can name.
        components : sequence of str
            As for the constructor.
        collision : bool
            Read the geoms that collide (contype or conaffinity set): boxes,
            spheres, capsules, cylinders and meshes, as collision shapes.

        Raises
        ------
        ValueError
            For a file MuJoCo does not compile, an unknown base body (or no
            single free joint to default to), a joint name that is not a hinge
            below the base, a body moved by a slide, ball or several planned
            joints, or a colliding geom of another type (a plane, an ellipsoid).
        ImportError
            Without MuJoCo.
        """
        from .mjcf import read_mjcf

        return read_mjcf(path, base_body, joints, components, collision)

    def with_base_body(self, mass: float, com, inertia, shapes: Sequence = ()) -> "FreeFloatingRobot":
        """This robot with a rigid body fixed to its base: a satellite's bus under an arm.

        Parameters
        ----------
        mass : float
            Its mass (kg), positive.
        com : array_like, shape (3,)
            Its centre of mass in the base frame.
        inertia : array_like, shape (3, 3)
            Its rotational inertia about its centre of mass, base axes.
        shapes : sequence of zpm.shapes
            Its collision shapes, placed in the base frame (see :mod:`zpm.spatial.shapes`).

        Raises
        ------
        ValueError
            Naming ``mass``, ``com`` or ``inertia`` for bad values; naming the
            robot for a swimmer, whose drag a rigid body would change.
        """
        if self._connection is not Connection.ZERO_MOMENTUM:
            raise ValueError("with_base_body: the robot is a swimmer (viscous connection); a body fixed to its base "
                             "would change its drag, which zpm does not model")
        tree = _core.with_base_body(self._core, as_positive(mass, "mass"), as_array(com, "com", (3,)),
                                    as_array(inertia, "inertia", (3, 3)))
        placed = []
        for k, s in enumerate(shapes):
            if not isinstance(s, _core.CollisionShape):
                raise TypeError(f"shapes[{k}] must be a zpm.shapes shape, got {type(s).__name__}")
            placed.append(_core.CollisionShape(s.kind, 0, s.placement, s.size, s.vertices, s.triangles))
        robot = type(self).__new__(type(self))
        robot._init(tree, self._joint_names, self._body_names,
                    _core.spatial_zero_momentum(tree, self._map.components),
                    self._collision + tuple(placed), self._urdf_limits, self._urdf_rates, frames=self._frames)
        return robot

    @property
    def collision_shapes(self) -> tuple:
        """The robot's collision shapes on its bodies (from the URDF, and :meth:`with_base_body`)."""
        return self._collision

    @property
    def urdf_joint_limits(self) -> np.ndarray | None:
        """``(lower, upper)`` of each planned joint from the URDF (continuous: +-pi); None if not from a URDF."""
        return self._urdf_limits

    @property
    def urdf_velocity_limits(self) -> np.ndarray | None:
        """Velocity limit of each planned joint from the URDF (rad/s; inf where it gives none); None if not from a URDF."""
        return None if self._urdf_rates is None else self._urdf_rates[0]

    @property
    def urdf_effort_limits(self) -> np.ndarray | None:
        """Effort (torque) limit of each planned joint from the URDF (N m; inf where it gives none); None if not
        from a URDF."""
        return None if self._urdf_rates is None else self._urdf_rates[1]

    @property
    def tree(self):
        """The compiled description of the bodies and joints (``zpm._core.SpatialTree``): ``parents``,
        ``placements``, ``axes``, ``masses``, ``coms``, ``inertias``, with body 0 the base."""
        return self._core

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
    def connection(self) -> Connection:
        """Zero total momentum (a free-floating robot), or drag balance for :func:`viscous_rod_chain`'s swimmers."""
        return self._connection

    @property
    def base_body(self) -> int:
        """Body 0."""
        return 0

    @property
    def length_scale(self) -> float:
        """The robot's reach (m): the longest sum of joint offsets from the base, the unit of
        :meth:`base_displacement`'s translation."""
        return self._map.length_scale

    @property
    def body_names(self) -> tuple[str, ...]:
        """Name of each body (0: the base)."""
        return self._body_names

    @property
    def frames(self) -> dict[str, tuple[int, np.ndarray]]:
        """Every named frame, by name: the body it is fixed to and its pose there (4 x 4, read-only). Each body's
        own frame, and the frames of bodies merged into it (MJCF bodies welded to their parents)."""
        return dict(self._frames)

    def perturbation_map(self, q) -> np.ndarray:
        """P(q), shape (6, n): the base's body twist ``(v, omega)`` per unit joint rate.

        Parameters
        ----------
        q : array_like, shape (n,) or (k, n)
            Joint angles (rad), or k shapes, one per row.

        Returns
        -------
        numpy.ndarray, shape (6, n) or (k, 6, n)
            Computed by composite bodies (a batch in one compiled loop, without the GIL): the momentum (or, for a swimmer,
            the drag force and torque) in the base frame,
            ``sum_i M_i (xi_b + sum_j S_j q_dot_j)`` over the bodies and the
            joints they hang from, vanishes, so ``P = -M_total^-1 [M_subtree(j) S_j]``
            with ``M_i`` each body's spatial inertia (or drag matrix).
        """
        return self._map.perturbation_map(q)

    @property
    def masses(self) -> np.ndarray:
        """Mass of each body, shape (n_bodies,)."""
        return self._core.masses

    @property
    def coms(self) -> np.ndarray:
        """Centre of mass of each body in its own frame, shape (n_bodies, 3)."""
        return self._core.coms

    def centre_of_mass(self, q) -> np.ndarray:
        """The whole robot's centre of mass (3,) in the base frame at shape ``q``.

        With zero momentum it stays put in the world, so the base's position
        between two shapes follows from this alone, whatever the path.
        """
        poses = self.body_poses(q)
        weighted = self.masses[:, None] * (np.einsum("bij,bj->bi", poses[:, :3, :3], self.coms) + poses[:, :3, 3])
        return weighted.sum(axis=0) / self.masses.sum()

    def body_poses(self, q) -> np.ndarray:
        """Homogeneous poses of the bodies in the base frame, shape (n_bodies, 4, 4)."""
        return self._core.body_poses(q)


def _rod_geometry(n_joints, link_length, link_radius, components) -> tuple[int, float, float, int]:
    """Checked (n, length, radius, component mask) of a rod chain."""
    n = as_int(n_joints, "n_joints", minimum=1, maximum=10_000)
    length = as_positive(link_length, "link_length")
    radius = 0.05 * length if link_radius is None else as_positive(link_radius, "link_radius")
    return n, length, radius, _component_mask(components, SPATIAL_COMPONENTS)


def _rod_tree(n: int, length: float, masses: np.ndarray, radius: float, planar: bool):
    """A serial tree of solid cylinders along their x axes, joints at their far ends turning about z, y, z, ...
    (about z only if planar)."""
    placements = np.tile(np.eye(4), (n, 1, 1))
    placements[:, 0, 3] = length
    axes = np.array([[0.0, 0.0, 1.0] if planar or j % 2 == 0 else [0.0, 1.0, 0.0] for j in range(n)])
    coms = np.zeros((n + 1, 3))
    coms[:, 0] = 0.5 * length
    across = (3.0 * radius**2 + length**2) / 12.0
    inertias = masses[:, None, None] * np.diag([0.5 * radius**2, across, across])[None]
    return _core.SpatialTree(np.arange(n, dtype=float), placements, axes, masses, coms, inertias)


def _rod_robot(tree, model, connection: Connection) -> FreeFloatingRobot:
    robot = FreeFloatingRobot.__new__(FreeFloatingRobot)
    robot._init(tree, [f"joint_{j}" for j in range(tree.n_joints)],
                ["base"] + [f"link_{j}" for j in range(tree.n_joints)], model, connection=connection)
    return robot


def rod_chain(n_joints: int, link_length: float = 1.0, link_mass: float = 1.0, base_mass: float | None = None,
              link_radius: float | None = None, planar: bool = False,
              components: Sequence[str] = SPATIAL_COMPONENTS) -> FreeFloatingRobot:
    """A free-floating serial chain of uniform solid cylinders in 3D, the spatial kin of :class:`FreeFloatingChain`.

    The base is a rod like the others (or of mass ``base_mass``) along its x
    axis; joint j sits at the far end of the body before it and turns about
    z for even j and y for odd j (yaw, pitch, yaw, ...), so the chain leaves
    the plane. A cylinder of radius r has inertia ``m (3 r^2 + l^2) / 12``
    across and ``m r^2 / 2`` about its axis (without it a straight chain
    could spin about its line for free: a singular locked inertia).

    Parameters
    ----------
    n_joints : int
        Joints (>= 1); the chain has ``n_joints + 1`` bodies.
    link_length, link_mass : float
        Length and mass of each rod.
    base_mass : float, optional
        Mass of the base rod (default ``link_mass``).
    link_radius : float, optional
        Cylinder radius (default ``link_length / 20``).
    planar : bool
        Every joint about z: the chain stays in the base's xy-plane.
    components : sequence of str
        As for :class:`FreeFloatingRobot`.
    """
    n, length, radius, mask = _rod_geometry(n_joints, link_length, link_radius, components)
    mass = as_positive(link_mass, "link_mass")
    base = mass if base_mass is None else as_positive(base_mass, "base_mass")
    tree = _rod_tree(n, length, np.r_[base, np.full(n, mass)], radius, bool(planar))
    return _rod_robot(tree, _core.spatial_zero_momentum(tree, mask), Connection.ZERO_MOMENTUM)


def viscous_rod_chain(n_joints: int, link_length: float = 1.0, drag_ratio: float = 2.0,
                      link_radius: float | None = None, planar: bool = False,
                      components: Sequence[str] = SPATIAL_COMPONENTS) -> FreeFloatingRobot:
    """A 3D swimmer: the chain of :func:`rod_chain` in a viscous fluid, by resistive-force theory.

    The spatial kin of :class:`ViscousChain`: drag per unit length 1 along a
    rod and ``drag_ratio`` across it, so the drag matrix of a rod about its
    centre is ``diag(l, k l, k l, s, k l^3/12, k l^3/12)``; spin about its own
    axis, which the theory leaves free, is resisted as for a cylinder of
    radius r, ``s = k r^2 l``. The base (the first rod) moves so that drag
    forces and torques balance; inertia plays no part (the bodies' masses,
    one per rod, only describe them).

    Parameters
    ----------
    n_joints : int
        Joints (>= 1); ``n_joints + 1`` rods.
    link_length : float
        Length of each rod.
    drag_ratio : float
        Across-body to along-body drag (2 for slender filaments).
    link_radius : float, optional
        Rod radius for the spin drag (default ``link_length / 20``).
    planar : bool
        Every joint about z: the chain stays in the base's xy-plane.
    components : sequence of str
        As for :class:`FreeFloatingRobot`.
    """
    n, length, radius, mask = _rod_geometry(n_joints, link_length, link_radius, components)
    ratio = as_positive(drag_ratio, "drag_ratio")
    tree = _rod_tree(n, length, np.ones(n + 1), radius, bool(planar))
    return _rod_robot(tree, _core.spatial_viscous_rods(tree, [length] * (n + 1), ratio, radius, mask), Connection.VISCOUS)
