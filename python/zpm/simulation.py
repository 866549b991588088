"""Executing a timed trajectory in MuJoCo: joint servos on a floating-base robot, and the base it moves.

:func:`mujoco_model` builds MuJoCo's model of a robot (a spatial
:class:`~zpm.FreeFloatingRobot` on a free joint, or a planar
:class:`~zpm.FreeFloatingChain` in its plane, or a planar
:class:`~zpm.ViscousChain` with link masses in a :class:`Fluid`) in zero gravity;
:func:`simulate` runs a controller on it at the trajectory's rate and
records the joints as executed and the base's world pose. MuJoCo integrates
the full rigid-body dynamics, so the base moves by what the executed joint
motion does to it, tracking errors included: nothing of zpm's perturbation
map is used but by the :class:`Tracker`, which feeds the base's measured
error back through it. Needs ``mujoco`` (``pip install zpm[sim]``).
"""

from __future__ import annotations

import threading
from dataclasses import dataclass, field

import numpy as np

from typing import TYPE_CHECKING, cast

from ._validation import as_bool, as_int, as_positive, as_positive_per_joint, as_real
from .poses import planar_pose_matrix, rotation_vector, turned_angles
from .robot import Connection, Robot, is_robot
from .trajectory import Trajectory

if TYPE_CHECKING:
    from .planar.models import ViscousChain

_PASSIVE_CALLBACK = threading.RLock()
"""Held while a swimmer's drag is MuJoCo's (process-wide) passive-force callback, and while a model compiles:
MuJoCo's Python callback fails on a model it is compiling."""

PHYSICS_SUBSTEPS = 4
"""MuJoCo RK4 steps per control period: the base pose agrees with zpm's integration of the executed path to
about 1e-9 at 0.25 ms steps (``tests/python/test_mujoco_oracle.py``)."""

DEFAULT_BANDWIDTH = 10.0
"""Default servo bandwidth (Hz): a stock arm's joint position loop; Franka's example joint-impedance gains on
the Panda of :func:`zpm.scenarios.satellite_arm` give 5.6 to 14 Hz at its goal shape."""

REST_WINDOW = 0.1
"""Seconds every joint must stay below :func:`simulate`'s ``rest`` speed: longer than a turning point of
any mode slower than a few hertz, whose rates all pass zero at once."""


def _mujoco():
    try:
        import mujoco
    except ImportError:
        raise ImportError("zpm.simulate needs MuJoCo 3 (pip install 'zpm[sim]')") from None
    return mujoco


def _robot(scene_or_robot, name: str = "scene_or_robot") -> Robot:
    """The robot of a scenario (or the robot itself) if MuJoCo can run its physics; ValueError naming ``name``."""
    robot = getattr(scene_or_robot, "model", scene_or_robot)
    if not is_robot(robot) or robot.connection is Connection.CUSTOM:
        raise ValueError(f"{name} must be a FreeFloatingRobot, a FreeFloatingChain, a ViscousChain or a scenario of "
                         f"one, got {type(robot).__name__}")
    if robot.spatial and robot.connection is Connection.VISCOUS:
        # MuJoCo would move it by momentum alone, a few percent off its drag physics: refused, never run wrong.
        raise ValueError(f"{name}: a 3D swimmer (viscous connection) cannot be simulated; zpm applies drag in "
                         "MuJoCo to planar ViscousChains only")
    return robot


@dataclass(frozen=True)
class Fluid:
    """The fluid a :class:`~zpm.ViscousChain` swims in, and the links' mass, for :func:`simulate`.

    Each link is a uniform rod of ``link_mass`` (inertia ``m l^2 / 12``); the
    fluid acts on it with the chain's resistive-force drag,
    ``-c diag(l, k l, k l^3 / 12)`` times the link's body velocity at its
    centre (along, across, turning), ``c = drag_coefficient`` and ``k`` the
    chain's drag ratio: zpm's viscous model, which holds where the
    links' inertia vanishes. The Reynolds-like number of an execution
    (:meth:`reynolds`) weighs that inertia against the drag.
    """

    link_mass: float
    drag_coefficient: float = 1.0

    def __post_init__(self):
        as_positive(self.link_mass, "link_mass")
        as_positive(self.drag_coefficient, "drag_coefficient")

    def reynolds(self, chain: ViscousChain, joint_rate: float) -> float:
        """``m U / (c l)``: a link's velocity relaxation time under along-body drag, ``m / (c l)``, over the
        time the execution takes to turn a joint by a radian, ``1 / U`` (``U = joint_rate``, rad/s)."""
        return self.link_mass * as_positive(joint_rate, "joint_rate") / (self.drag_coefficient * chain.link_length)

    @classmethod
    def at_reynolds(cls, chain: ViscousChain, reynolds: float, joint_rate: float,
                    drag_coefficient: float = 1.0) -> "Fluid":
        """The link mass that gives ``reynolds`` at ``joint_rate`` (see :meth:`reynolds`)."""
        return cls(as_positive(reynolds, "reynolds") * drag_coefficient * chain.link_length
                   / as_positive(joint_rate, "joint_rate"), drag_coefficient)

    def relaxation_time(self, chain: ViscousChain) -> float:
        """``m / (c k l)``: the fastest a link's velocity relaxes, across the body (s)."""
        return self.link_mass / (self.drag_coefficient * chain.drag_ratio * chain.link_length)


def _fluid(fluid) -> Fluid:
    if not isinstance(fluid, Fluid):
        raise ValueError("fluid: a ViscousChain needs a zpm.Fluid (its links' mass and the drag on them)")
    return fluid


class _ResistiveDrag:
    """The fluid's drag on every link of a planar chain as generalized forces, for MuJoCo's passive-force
    callback (evaluated at every RK4 stage)."""

    def __init__(self, model, chain: ViscousChain, fluid: Fluid):
        n, b = chain.n_links, chain.base_link
        self.l, self.k, self.c = chain.link_length, chain.drag_ratio, fluid.drag_coefficient
        self.site = np.array([model.site(f"centre_{i}").id for i in range(n)])
        self.body = model.site_bodyid[self.site]
        self.root = model.body_rootid[self.body[0]]
        self.base_body = model.joint("base_psi").bodyid[0]
        self.base_dof = np.array([model.joint(name).dofadr[0] for name in ("base_x", "base_y", "base_psi")])
        self.joint_body = np.array([model.joint(f"joint_{j}").bodyid[0] for j in range(n - 1)])
        self.joint_dof = np.array([model.joint(f"joint_{j}").dofadr[0] for j in range(n - 1)])
        # turns_t[j, i]: how joint j turns link i (+1 right of the base, -1 left of it, 0 if not between them).
        i, j = np.arange(n)[:, None], np.arange(n - 1)[None, :]
        self.turns_t = (np.where((b <= j) & (j < i), 1.0, 0.0) - np.where((i <= j) & (j < b), 1.0, 0.0)).T
        self.spin = -self.c * self.k * self.l**3 / 12.0
        self.address = model._address

    def __call__(self, model, data) -> None:
        if model._address != self.address:  # the callback is process-wide: other models feel no fluid
            return
        # Component by component: this runs at every RK4 stage, where numpy's call overhead dominates.
        px, py = data.site_xpos[self.site, 0], data.site_xpos[self.site, 1]
        xmat = data.site_xmat[self.site]
        cos, sin = xmat[:, 0], xmat[:, 3]
        cvel = data.cvel[self.body]
        w = cvel[:, 2]
        centre = data.subtree_com[self.root]  # cvel's linear part is at the root's centre of mass
        vx, vy = cvel[:, 3] - w * (py - centre[1]), cvel[:, 4] + w * (px - centre[0])
        along, across = vx * cos + vy * sin, self.k * (vy * cos - vx * sin)
        cl = self.c * self.l
        fx, fy = -cl * (along * cos - across * sin), -cl * (along * sin + across * cos)
        moment = self.spin * w + px * fy - py * fx  # about the world origin
        base = data.xpos[self.base_body]
        total_x, total_y = fx.sum(), fy.sum()
        data.qfrc_passive[self.base_dof] += (total_x, total_y,
                                             moment.sum() - (base[0] * total_y - base[1] * total_x))
        arm = self.turns_t @ np.array((fx, fy, moment)).T
        at = data.xpos[self.joint_body]  # joint j sits at the origin of the body it turns
        data.qfrc_passive[self.joint_dof] += arm[:, 2] - (at[:, 0] * arm[:, 1] - at[:, 1] * arm[:, 0])


def _inertial(body, mass: float, com, inertia: np.ndarray) -> None:
    body.mass = max(float(mass), 1e-9)
    body.ipos = np.asarray(com, dtype=float)
    # MuJoCo needs a positive definite inertia; a thin rod's about its own axis is floored.
    floor = 1e-9 * max(1.0, float(np.trace(inertia)))
    i = inertia + floor * np.eye(3)
    body.fullinertia = [i[0, 0], i[1, 1], i[2, 2], i[0, 1], i[0, 2], i[1, 2]]
    body.explicitinertial = True


def _add_geometry(spec, body, shape, name: str) -> None:
    mujoco = _mujoco()
    kinds = {"box": mujoco.mjtGeom.mjGEOM_BOX, "sphere": mujoco.mjtGeom.mjGEOM_SPHERE,
             "cylinder": mujoco.mjtGeom.mjGEOM_CYLINDER, "mesh": mujoco.mjtGeom.mjGEOM_MESH}
    kind = str(shape.kind).split(".")[-1].lower()
    placement = np.asarray(shape.placement)
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, placement[:3, :3].flatten())
    geom = body.add_geom(type=kinds[kind], pos=placement[:3, 3], quat=quat, contype=0, conaffinity=0,
                         mass=0.0, group=1, name=name)
    size = np.asarray(shape.size)
    if kind == "box":
        geom.size = 0.5 * size
    elif kind == "sphere":
        geom.size = [size[0], 0.0, 0.0]
    elif kind == "cylinder":
        geom.size = [size[0], 0.5 * size[1], 0.0]
    else:
        spec.add_mesh(name=name, uservert=np.asarray(shape.vertices).flatten(),
                      userface=np.asarray(shape.triangles).astype(np.int32).flatten())
        geom.meshname = name


def mujoco_model(robot, *, time_step: float = 2.5e-4, fluid: Fluid | None = None):
    """MuJoCo's model of ``robot`` on a free base in zero gravity, integrated by RK4 at ``time_step`` (s).

    A :class:`~zpm.FreeFloatingRobot` becomes bodies with its inertias
    (URDF links merged as zpm merges them, a satellite's bus included) and
    its collision shapes as geometry that does not collide (meshes as
    zpm holds them); the base on a free joint. A planar
    :class:`~zpm.FreeFloatingChain` becomes rods in the z = 0 plane (body
    length units, its link masses and inertias), the base link on x and y
    slides and a z hinge; a :class:`~zpm.ViscousChain` likewise, every link of
    ``fluid.link_mass`` (the drag itself is applied by :func:`simulate`).
    Joints are unlimited and undamped; ``qpos[-n:]`` are the robot's joint
    angles in zpm's order and sign.

    Raises
    ------
    ValueError
        Naming ``robot`` for a 3D swimmer (its drag is not modelled in
        MuJoCo) or a CustomChain; naming ``fluid`` for a ViscousChain without one.

    Returns
    -------
    mujoco.MjModel
    """
    mujoco = _mujoco()
    time_step = as_positive(time_step, "time_step", 1.0)
    spec = mujoco.MjSpec()
    spec.option.gravity = [0.0, 0.0, 0.0]
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_RK4
    spec.option.timestep = time_step
    spec.option.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONTACT
    robot = _robot(robot, "robot")
    if robot.spatial:
        tree = robot.tree
        bodies = [spec.worldbody.add_body(name=robot.body_names[0])]
        bodies[0].add_freejoint(name="base")
        for j, parent in enumerate(tree.parents):
            placement = tree.placements[j]
            quat = np.zeros(4)
            mujoco.mju_mat2Quat(quat, placement[:3, :3].flatten())
            body = bodies[parent].add_body(name=robot.body_names[j + 1], pos=placement[:3, 3], quat=quat)
            body.add_joint(name=robot.joint_names[j], type=mujoco.mjtJoint.mjJNT_HINGE, axis=tree.axes[j])
            bodies.append(body)
        for i, body in enumerate(bodies):
            _inertial(body, tree.masses[i], tree.coms[i], tree.inertias[i])
        for k, shape in enumerate(robot.collision_shapes):
            _add_geometry(spec, bodies[shape.body], shape, f"shape_{k}")
    elif robot.connection is Connection.ZERO_MOMENTUM:
        _planar_chain(spec, robot, robot.link_mass, robot.base_mass, robot.base_inertia)
    else:
        mass = _fluid(fluid).link_mass
        _planar_chain(spec, robot, mass, mass, mass * robot.link_length**2 / 12.0)
    with _PASSIVE_CALLBACK:
        return spec.compile()


def _planar_chain(spec, chain, link_mass: float, base_mass: float, base_inertia: float) -> None:
    mujoco = _mujoco()
    l, b = chain.link_length, chain.base_link
    base = spec.worldbody.add_body(name="link_%d" % b)
    for axis, name in (((1, 0, 0), "base_x"), ((0, 1, 0), "base_y")):
        base.add_joint(name=name, type=mujoco.mjtJoint.mjJNT_SLIDE, axis=axis)
    base.add_joint(name="base_psi", type=mujoco.mjtJoint.mjJNT_HINGE, axis=[0, 0, 1])

    def rod(body, index: int, mass: float, inertia: float, centre: float) -> None:
        _inertial(body, mass, [centre, 0.0, 0.0], np.diag([1e-9 * inertia, inertia, inertia]))
        body.add_geom(type=mujoco.mjtGeom.mjGEOM_CAPSULE, fromto=[centre - l / 2, 0, 0, centre + l / 2, 0, 0],
                      size=[0.02 * l * chain.n_links, 0, 0], contype=0, conaffinity=0, mass=0.0)
        body.add_site(name=f"centre_{index}", pos=[centre, 0.0, 0.0])

    rod(base, b, base_mass, base_inertia, 0.0)
    link_inertia = link_mass * l * l / 12.0
    parent = base
    for i in range(b + 1, chain.n_links):  # joint i - 1 at the right end of link i - 1 turns link i by +theta
        parent = parent.add_body(name=f"link_{i}", pos=[l / 2 if i - 1 == b else l, 0, 0])
        parent.add_joint(name=f"joint_{i - 1}", type=mujoco.mjtJoint.mjJNT_HINGE, axis=[0, 0, 1])
        rod(parent, i, link_mass, link_inertia, l / 2)
    parent = base
    for i in range(b - 1, -1, -1):  # joint i at the left end of link i + 1 turns link i by -theta
        parent = parent.add_body(name=f"link_{i}", pos=[-l / 2 if i + 1 == b else -l, 0, 0])
        parent.add_joint(name=f"joint_{i}", type=mujoco.mjtJoint.mjJNT_HINGE, axis=[0, 0, -1])
        rod(parent, i, link_mass, link_inertia, -l / 2)


class SimulationDiverged(RuntimeError):
    """MuJoCo's state blew up: the controller is unstable (too high a bandwidth or gain for the control rate
    and delay)."""


class _Plant:
    """A MuJoCo model and data of a robot, with its joints' addresses in zpm's order."""

    def __init__(self, robot, substeps: int, rate: float, fluid: Fluid | None = None):
        mujoco = _mujoco()
        self.mujoco = mujoco
        self.robot = robot
        self.model = mujoco_model(robot, time_step=1.0 / (rate * substeps), fluid=fluid)
        self.drag = None if fluid is None else _ResistiveDrag(self.model, robot, fluid)
        self.data = mujoco.MjData(self.model)
        self.spatial = robot.spatial
        self.n_base = 6 if self.spatial else 3
        names = robot.joint_names
        self.qpos = np.array([self.model.joint(name).qposadr[0] for name in names])
        self.dof = np.array([self.model.joint(name).dofadr[0] for name in names])
        self.base_dof = np.arange(self.n_base)
        self.mass = np.zeros((self.model.nv, self.model.nv))

    def base_pose(self, data=None) -> np.ndarray:
        data = self.data if data is None else data
        if not self.spatial:
            return planar_pose_matrix(data.qpos[:3])
        pose = np.eye(4)
        rotation = np.zeros(9)
        self.mujoco.mju_quat2Mat(rotation, data.qpos[3:7])
        pose[:3, :3] = rotation.reshape(3, 3)
        pose[:3, 3] = data.qpos[:3]
        return pose

    def joint_inertia(self, data) -> np.ndarray:
        """The joints' inertia with the base free to move (its Schur complement in MuJoCo's mass matrix)."""
        self.mujoco.mj_fullM(self.model, data, self.mass)
        m = self.mass
        b, j = self.base_dof, self.dof
        return m[np.ix_(j, j)] - m[np.ix_(j, b)] @ np.linalg.solve(m[np.ix_(b, b)], m[np.ix_(b, j)])

    def free_base_torque(self, data, acceleration: np.ndarray) -> np.ndarray:
        """Joint torques that give the joints ``acceleration`` with the base free, at ``data``'s state."""
        self.mujoco.mj_fullM(self.model, data, self.mass)
        m, bias = self.mass, data.qfrc_bias - data.qfrc_passive
        b, j = self.base_dof, self.dof
        base = -np.linalg.solve(m[np.ix_(b, b)], m[np.ix_(b, j)] @ acceleration + bias[b])
        return m[np.ix_(j, b)] @ base + m[np.ix_(j, j)] @ acceleration + bias[j]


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

    def gains(self, plant: "_Plant", data) -> tuple[np.ndarray, np.ndarray]:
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


def _base_error(plant: _Plant, pose: np.ndarray) -> np.ndarray:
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
    robot = _robot(scene_or_robot)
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
        fluid, swimmer = _fluid(fluid), cast("ViscousChain", robot)  # a planar one: _robot refuses 3D swimmers
        if fluid.relaxation_time(swimmer) * rate < 1.0 - 1e-6:
            raise ValueError(f"trajectory: its rate ({rate:g} Hz) is below the fluid's relaxation rate; time it at "
                             f"rate >= {1.0 / fluid.relaxation_time(swimmer):.4g}")
    elif fluid is not None:
        raise ValueError("fluid: only a ViscousChain swims; this robot floats in vacuum")
    plant = _Plant(robot, substeps, rate, fluid)
    if plant.drag is None:
        return _run(plant, robot, trajectory, controller, noise, delay, settle, rest, limit, rng, substeps, rate)
    with _PASSIVE_CALLBACK:  # MuJoCo has one passive-force callback per process: one swimmer at a time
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
