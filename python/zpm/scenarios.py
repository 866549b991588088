"""The paper's scenarios, read from documented data files in ``zpm/data``.

:func:`emplacement` builds the emplacement task of the paper's Section VI: the
13-link swimmer (drag ratio 10, base link 6) must reach a goal shape that puts
both hands at two targets, among 1, 2 or 3 circular obstacles, coming from any
of the generalized U-shapes. The numbers live in ``data/emplacement.json``,
which says how they were chosen.
"""

from __future__ import annotations

from importlib import resources

import numpy as np

from . import _core
from ._validation import as_array, as_int
from .collision import CollisionWorld
from .models import ChainModel, ViscousChain


class Scenario:
    """A planning problem: a model, a goal shape, start shapes and a scene.

    One type on both sides of the bindings: a read-only view of the compiled
    core's scenario, whose model and world the planner uses as they are.

    Parameters
    ----------
    name : str
        Identifier, e.g. ``"emplacement-3"``.
    model : ChainModel
        The robot.
    goal : array_like, shape (n,)
        The shape to reach precisely (rad).
    starts : array_like, shape (m, n)
        Acceptable start shapes, m >= 1.
    targets : array_like, shape (2, 2)
        World positions the hands must reach (left hand first); for the
        paper's scenes, the goal's hands with the base at the origin.
    obstacles : array_like, shape (k, 3)
        Circles ``(x, y, r)`` in the world frame (body lengths).
    link_radius : float
        Capsule radius of the links.
    joint_limits : array_like, shape (n, 2)
        Lower and upper limit of each joint (rad).
    base_pose : array_like, shape (3,)
        World pose of the base at the start (and while collision checking).

    Every attribute is read-only (arrays are read-only views); use
    :meth:`replace` for a changed copy. ``world`` is the
    :class:`~zpm.CollisionWorld` built from the scene.
    """

    __slots__ = ("_core", "_model", "_world")

    def __init__(self, name: str, model: ChainModel, goal, starts, targets, obstacles, link_radius: float,
                 joint_limits, base_pose=(0.0, 0.0, 0.0)):
        if not isinstance(name, str):
            raise TypeError(f"name must be a string, got {type(name).__name__}")
        world = CollisionWorld(model, obstacles, link_radius, joint_limits, base_pose)
        n = model.n_joints
        core = _core.Scenario(name, model._core, world._core, as_array(goal, "goal", (n,)),
                              as_array(starts, "starts", (None, n)), as_array(targets, "targets", (2, 2)))
        self._bind(core, model, world)

    def _bind(self, core: _core.Scenario, model: ChainModel, world: CollisionWorld) -> None:
        object.__setattr__(self, "_core", core)
        object.__setattr__(self, "_model", model)
        object.__setattr__(self, "_world", world)

    @classmethod
    def _from_core(cls, core: _core.Scenario) -> "Scenario":
        """Wrap a scenario the core built (its model a viscous chain), without rebuilding it."""
        model = ViscousChain._from_core(core.model)
        scenario = object.__new__(cls)
        scenario._bind(core, model, CollisionWorld._from_core(core.world, model))
        return scenario

    def __setattr__(self, name, value):
        raise AttributeError("Scenario is immutable; use Scenario.replace for a changed copy")

    __delattr__ = __setattr__

    FIELDS = ("name", "model", "goal", "starts", "targets", "obstacles", "link_radius", "joint_limits", "base_pose")
    """The constructor's arguments, in order."""

    def replace(self, **changes) -> "Scenario":
        """A new scenario with the given fields (see :attr:`FIELDS`) changed; the rest as here."""
        unknown = sorted(set(changes) - set(self.FIELDS))
        if unknown:
            raise TypeError(f"Scenario has no field(s) {unknown}; fields: {self.FIELDS}")
        return Scenario(**{field: changes.get(field, getattr(self, field)) for field in self.FIELDS})

    @property
    def name(self) -> str:
        """Identifier, e.g. ``"emplacement-3"``."""
        return self._core.name

    @property
    def model(self) -> ChainModel:
        """The robot."""
        return self._model

    @property
    def world(self) -> CollisionWorld:
        """The scene: obstacles, link radius, joint limits, base pose."""
        return self._world

    @property
    def goal(self) -> np.ndarray:
        """The shape to reach precisely (rad), shape (n,)."""
        return self._core.goal

    @property
    def starts(self) -> np.ndarray:
        """Acceptable start shapes, shape (m, n)."""
        return self._core.starts

    @property
    def targets(self) -> np.ndarray:
        """World positions the hands must reach (left hand first), shape (2, 2)."""
        return self._core.targets

    @property
    def obstacles(self) -> np.ndarray:
        """Circles ``(x, y, r)`` in the world frame, shape (k, 3)."""
        return self._world.obstacles

    @property
    def link_radius(self) -> float:
        """Capsule radius of the links."""
        return self._world.link_radius

    @property
    def joint_limits(self) -> np.ndarray:
        """Lower and upper limit of each joint (rad), shape (n, 2)."""
        return self._world.joint_limits

    @property
    def base_pose(self) -> np.ndarray:
        """World pose of the base at the start, shape (3,)."""
        return self._world.base_pose

    def __repr__(self) -> str:
        return (f"Scenario(name={self.name!r}, model={self.model!r}, starts={len(self.starts)}, "
                f"obstacles={len(self.obstacles)})")


def u_shapes(n_links: int, base_link: int) -> np.ndarray:
    """The generalized U-shapes: one joint left of the base and one right of it at +pi/2.

    In zpm's convention (every joint measured left to right) a U is
    ``theta[i] = theta[j] = +pi/2`` for ``i < base_link <= j``: both arms fold
    towards +y. (The paper's footnote measures left joints outwards from the
    base, hence its "negative left, positive right".) Rows are ordered by
    ``i``, then ``j``; ``base_link * (n_links - 1 - base_link)`` rows.
    """
    n_links = as_int(n_links, "n_links", minimum=2)
    base_link = as_int(base_link, "base_link", 0, n_links - 1)
    return np.asarray(_core.u_shapes(_core.Chain(n_links, base_link, 1.0)))


DATA = resources.files("zpm").joinpath("data")
"""Folder of the scenario data files."""

EMPLACEMENT_LAYOUTS = (1, 2, 3)
"""Obstacle counts of the named emplacement layouts."""


def emplacement(n_obstacles: int = 3) -> Scenario:
    """The emplacement scenario with ``n_obstacles`` (1, 2 or 3) obstacles.

    Start shapes are the 36 U-shapes of the 13-link swimmer minus those that
    collide with the obstacles. Layout ``k + 1`` is layout ``k`` plus one
    obstacle, as in the paper. See ``zpm/data/emplacement.json``.
    """
    if not isinstance(n_obstacles, int) or isinstance(n_obstacles, bool) or n_obstacles not in EMPLACEMENT_LAYOUTS:
        raise ValueError(f"n_obstacles must be one of {EMPLACEMENT_LAYOUTS}, got {n_obstacles!r}")
    return _emplacement_layout(n_obstacles)


def obstacle_free() -> Scenario:
    """The emplacement task without obstacles (the TVLQR comparison): all 36 U-shapes as starts."""
    return _emplacement_layout(0)


def small() -> Scenario:
    """A 7-link swimmer (drag ratio 10) without obstacles, goal 0.5 rad per joint, its 9 U-shapes.

    It plans in milliseconds: for tests, soak runs and quick experiments.
    """
    model = ViscousChain(7)
    goal = np.full(model.n_joints, 0.5)
    return Scenario(name="small", model=model, goal=goal, starts=u_shapes(7, 3), targets=model.hand_positions(goal),
                    obstacles=np.zeros((0, 3)), link_radius=0.01, joint_limits=np.tile([-2.0, 2.0], (model.n_joints, 1)))


def _emplacement_layout(n_obstacles: int) -> Scenario:
    with resources.as_file(DATA.joinpath("emplacement.json")) as path:
        return Scenario._from_core(_core.load_emplacement(str(path), n_obstacles))
