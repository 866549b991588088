"""MuJoCo's model of a robot on a free base in zero gravity, and the plant that :func:`zpm.simulate` runs."""

from __future__ import annotations

import threading

import numpy as np

from ..manifold.robot import Connection, Robot, is_robot
from ..poses import planar_pose_matrix
from .._validation import as_positive
from .fluid import Fluid, ResistiveDrag, required_fluid


PASSIVE_CALLBACK = threading.RLock()
"""Held while a swimmer's drag is MuJoCo's (process-wide) passive-force callback, and while a model compiles:
MuJoCo's Python callback fails on a model it is compiling."""


PHYSICS_SUBSTEPS = 4
"""MuJoCo RK4 steps per control period: the base pose agrees with zpm's integration of the executed path to
about 1e-9 at 0.25 ms steps (``tests/python/test_mujoco_oracle.py``)."""


def _mujoco():
    try:
        import mujoco
    except ImportError:
        raise ImportError("zpm.simulate needs MuJoCo 3 (pip install 'zpm[sim]')") from None
    return mujoco


def simulated_robot(scene_or_robot, name: str = "scene_or_robot") -> Robot:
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
    robot = simulated_robot(robot, "robot")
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
        mass = required_fluid(fluid).link_mass
        _planar_chain(spec, robot, mass, mass, mass * robot.link_length**2 / 12.0)
    with PASSIVE_CALLBACK:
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


class Plant:
    """A MuJoCo model and data of a robot, with its joints' addresses in zpm's order."""

    def __init__(self, robot, substeps: int, rate: float, fluid: Fluid | None = None):
        mujoco = _mujoco()
        self.mujoco = mujoco
        self.robot = robot
        self.model = mujoco_model(robot, time_step=1.0 / (rate * substeps), fluid=fluid)
        self.drag = None if fluid is None else ResistiveDrag(self.model, robot, fluid)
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
