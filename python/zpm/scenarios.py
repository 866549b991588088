"""The paper's scenarios, read from documented data files in ``zpm/data``.

:func:`emplacement` builds the emplacement task of the paper's Section VI: the
13-link swimmer (drag ratio 10, base link 6) must reach a goal shape that puts
both hands at two targets, among 1, 2 or 3 circular obstacles, coming from any
of the generalized U-shapes. The numbers live in ``data/emplacement.json``,
which says how they were chosen.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from importlib import resources

import numpy as np

from . import _core
from ._validation import as_int
from .collision import CollisionWorld
from .models import ChainModel, ViscousChain


@dataclass(frozen=True)
class Scenario:
    """A planning problem: a model, a goal shape, start shapes and a scene.

    Attributes
    ----------
    name : str
        Identifier, e.g. ``"emplacement-3"``.
    model : ChainModel
        The robot.
    goal : numpy.ndarray, shape (n,)
        The shape to reach precisely (rad).
    starts : numpy.ndarray, shape (m, n)
        Acceptable start shapes, all collision-free.
    targets : numpy.ndarray, shape (2, 2)
        World positions the hands must reach (left hand first); the goal's
        hands with the base at the origin.
    obstacles : numpy.ndarray, shape (k, 3)
        Circles ``(x, y, r)`` in the world frame (body lengths).
    link_radius : float
        Capsule radius of the links.
    joint_limits : numpy.ndarray, shape (n, 2)
        Lower and upper limit of each joint (rad).
    base_pose : numpy.ndarray, shape (3,)
        World pose of the base at the start (and while collision checking).
    world : CollisionWorld
        The scene, built from the fields above.
    """

    name: str
    model: ChainModel
    goal: np.ndarray
    starts: np.ndarray
    targets: np.ndarray
    obstacles: np.ndarray
    link_radius: float
    joint_limits: np.ndarray
    base_pose: np.ndarray = field(default_factory=lambda: np.zeros(3))
    world: CollisionWorld = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        world = CollisionWorld(self.model, self.obstacles, self.link_radius, self.joint_limits, self.base_pose)
        object.__setattr__(self, "world", world)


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
        data = _core.load_emplacement(str(path), n_obstacles)
    model = ViscousChain(data["n_links"], base_link=data["base_link"], drag_ratio=data["drag_ratio"])
    goal = np.asarray(data["goal"])
    return Scenario(
        name=data["name"],
        model=model,
        goal=goal,
        starts=np.asarray(data["starts"]),
        targets=model.hand_positions(goal),
        obstacles=np.asarray(data["obstacles"]),
        link_radius=float(data["link_radius"]),
        joint_limits=np.asarray(data["joint_limits"]),
    )
