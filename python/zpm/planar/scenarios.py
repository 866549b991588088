"""The paper's scenarios, read from documented data files in ``zpm/planar/data``.

:func:`emplacement` builds the emplacement task of the paper's Section VI: the
13-link swimmer (drag ratio 10, base link 6) must reach a goal shape that puts
both hands at two targets, among 1, 2 or 3 circular obstacles, coming from any
of the generalized U-shapes. The numbers live in ``data/emplacement.json``,
which says how they were chosen.
"""

from __future__ import annotations

from importlib import resources

import numpy as np

from .. import _core
from .._core import Scenario as CoreScenario
from .._validation import as_array, as_int, as_positive
from .collision import CollisionWorld
from ..planning.goals import HandGoal
from .models import ChainModel, FreeFloatingChain, ViscousChain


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

    Notes
    -----
    Every attribute is read-only (arrays are read-only views); use
    :meth:`replace` for a changed copy. ``world`` is the
    :class:`~zpm.CollisionWorld` built from the scene.
    """

    __slots__ = ("_core", "_model", "_world")
    _core: CoreScenario
    _model: ChainModel
    _world: CollisionWorld

    def __init__(self, name: str, model: ChainModel, goal, starts, targets, obstacles, link_radius: float,
                 joint_limits, base_pose=(0.0, 0.0, 0.0)):
        if not isinstance(name, str):
            raise TypeError(f"name must be a string, got {type(name).__name__}")
        world = CollisionWorld(model, obstacles, link_radius, joint_limits, base_pose)
        n = model.n_joints
        core = _core.Scenario(name, model._core, world._core, as_array(goal, "goal", (n,)),
                              as_array(starts, "starts", (None, n)), as_array(targets, "targets", (2, 2)))
        self._bind(core, model, world)

    def _bind(self, core: CoreScenario, model: ChainModel, world: CollisionWorld) -> None:
        object.__setattr__(self, "_core", core)
        object.__setattr__(self, "_model", model)
        object.__setattr__(self, "_world", world)

    @classmethod
    def _from_core(cls, core: CoreScenario) -> "Scenario":
        """Wrap a scenario the core built (its model a viscous chain), without rebuilding it."""
        model = ViscousChain._from_core(core.model)
        scenario = object.__new__(cls)
        scenario._bind(core, model, CollisionWorld._from_core(core.world, model))
        return scenario

    def __setattr__(self, name, value):
        raise AttributeError("Scenario is immutable; use Scenario.replace for a changed copy")

    def __delattr__(self, name):
        self.__setattr__(name, None)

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
    def hand_goal(self) -> tuple[HandGoal, HandGoal]:
        """The task as the paper states it: the left hand at ``targets[0]``, the right at ``targets[1]``, as
        goals for :func:`zpm.plan` (``zpm.plan(scene, goal=scene.hand_goal)``)."""
        return HandGoal(self.targets[0], body="left"), HandGoal(self.targets[1], body="right")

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


DATA = resources.files("zpm.planar").joinpath("data")
"""Folder of the scenario data files."""

EMPLACEMENT_LAYOUTS = (1, 2, 3)
"""Obstacle counts of the named emplacement layouts."""


def emplacement(n_obstacles: int = 3) -> Scenario:
    """The emplacement scenario with ``n_obstacles`` (1, 2 or 3) obstacles.

    Start shapes are the 36 U-shapes of the 13-link swimmer minus those that
    collide with the obstacles. Layout ``k + 1`` is layout ``k`` plus one
    obstacle, as in the paper. See ``zpm/planar/data/emplacement.json``.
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


RANDOM_MODELS = ("viscous", "free-floating")
"""Models :func:`random_scene` builds."""

MIN_RANDOM_LINKS = 5
"""Fewest links of a random scene: with 3 joints or fewer the ZPM is empty at regular shapes."""


def random_scene(
    n_links: int,
    n_obstacles: int,
    seed: int,
    model: str = "viscous",
    link_radius: float | None = None,
    joint_limit: float = 2.0,
    obstacle_radius: tuple[float, float] = (0.04, 0.09),
    clearance: float = 0.03,
    max_tries: int = 200,
) -> Scenario:
    """A random emplacement-like scene: circles around the workspace, a goal found by inverse kinematics.

    Built from ``seed`` alone (the same seed gives the same scene), like the
    paper's emplacement task for any chain:

    1. Two hand targets: the hands of a random curl, both arms turning
       towards +y by a total of 1.5 to 3 rad each (the emplacement goal turns
       by 2.8), plus 0.05 rad of noise per joint.
    2. ``n_obstacles`` circles of radius drawn from ``obstacle_radius``,
       centred 0.15 to 0.6 body lengths from the base in any direction, each
       at least ``clearance`` (plus the link radius) from the targets and the
       base link and 0.02 from each other.
    3. The goal: damped least squares on the two hands from the curl and
       from random shapes, until the hands are within 1e-9 body lengths of
       the targets, inside the joint limits, free of self-collision and at
       least ``clearance`` from every obstacle.
    4. The starts: the U-shapes (:func:`u_shapes`) that are collision-free.

    A draw whose circles do not fit, or leave no collision-free goal or
    U-shape, is drawn again (targets and circles), up to ``max_tries`` times. Every scene returned is valid (its goal
    and every start collision-free); it need not be solvable.

    Parameters
    ----------
    n_links : int
        Links of the chain, at least :data:`MIN_RANDOM_LINKS`; the base link
        is the middle one, the link length ``1 / n_links``.
    n_obstacles : int
        Circles, 0 to 50.
    seed : int
        Seeds every random choice.
    model : {"viscous", "free-floating"}
        :class:`ViscousChain` (drag ratio 10) or :class:`FreeFloatingChain`
        (uniform rods).
    link_radius : float, optional
        Capsule radius of the links, below half the link length (so that a
        straight chain is free of self-collision); default 0.01 (the
        emplacement scenes'), or a quarter of the link length if smaller.
    joint_limit : float
        Every joint within ``[-joint_limit, joint_limit]``.
    obstacle_radius : (float, float)
        Smallest and largest circle radius (body lengths).
    clearance : float
        Least gap between the goal (and the targets) and the obstacles.
    max_tries : int
        Draws of obstacles before giving up.

    Returns
    -------
    Scenario
        Named ``"random-<model>-<n_links>-<n_obstacles>-<seed>"``.

    Raises
    ------
    ValueError
        For an argument out of range, or if ``max_tries`` draws give no valid scene.
    """
    n_links = as_int(n_links, "n_links", minimum=MIN_RANDOM_LINKS, maximum=1000)
    n_obstacles = as_int(n_obstacles, "n_obstacles", minimum=0, maximum=50)
    seed = as_int(seed, "seed", minimum=0, maximum=2**63 - 1)
    if model not in RANDOM_MODELS:
        raise ValueError(f"model must be one of {RANDOM_MODELS}, got {model!r}")
    link_length = 1.0 / n_links
    link_radius = min(0.01, 0.25 * link_length) if link_radius is None else as_positive(link_radius, "link_radius")
    if link_radius >= 0.5 * link_length:
        raise ValueError(f"link_radius must be below half the link length ({0.5 * link_length:g}), got {link_radius:g}")
    joint_limit = as_positive(joint_limit, "joint_limit", np.pi)
    low, high = (as_positive(r, "obstacle_radius", 0.5) for r in _pair(obstacle_radius, "obstacle_radius"))
    if low > high:
        raise ValueError(f"obstacle_radius must be (smallest, largest), got ({low}, {high})")
    clearance = as_positive(clearance, "clearance", 0.5)
    max_tries = as_int(max_tries, "max_tries", minimum=1, maximum=100_000)

    rng = np.random.default_rng(seed)
    chain = ViscousChain(n_links) if model == "viscous" else FreeFloatingChain(n_links)
    n, b, l = chain.n_joints, chain.base_link, chain.link_length
    limits = np.tile([-joint_limit, joint_limit], (n, 1))
    starts_all = u_shapes(n_links, b)
    for _ in range(max_tries):
        turns = rng.uniform(1.5, 3.0, size=2)
        curl = np.where(np.arange(n) < b, turns[0] / b, turns[1] / (n - b)) + rng.normal(0.0, 0.05, n)
        curl = np.clip(curl, -joint_limit, joint_limit)
        targets = chain.hand_positions(curl)
        obstacles = _random_circles(rng, n_obstacles, (low, high), targets, l, link_radius + clearance)
        if obstacles is None:
            continue
        inflated = obstacles + np.array([0.0, 0.0, clearance])  # the goal keeps clearance from every circle
        goal = _reach(chain, CollisionWorld(chain, inflated, link_radius, limits), targets,
                      [curl] + [rng.uniform(-1.0, 1.0, n) for _ in range(4)])
        if goal is None:
            continue
        world = CollisionWorld(chain, obstacles, link_radius, limits)
        starts = starts_all[[world.is_valid(s) for s in starts_all]]
        if len(starts):
            return Scenario(name=f"random-{model}-{n_links}-{n_obstacles}-{seed}", model=chain, goal=goal,
                            starts=starts, targets=targets, obstacles=obstacles, link_radius=link_radius,
                            joint_limits=limits)
    raise ValueError(f"no valid scene in {max_tries} draws (n_links={n_links}, n_obstacles={n_obstacles}, seed={seed})")


def _pair(value, name: str) -> tuple:
    try:
        first, second = value
    except (TypeError, ValueError) as error:
        raise ValueError(f"{name} must be a pair (smallest, largest)") from error
    return first, second


CIRCLE_DRAWS = 100
"""Draws per circle :func:`random_scene` makes before it starts the scene's obstacles again."""


def _random_circles(rng, count: int, radii: tuple[float, float], targets: np.ndarray, link_length: float,
                    margin: float) -> np.ndarray | None:
    """count circles around the workspace, clear of the targets, the base link and each other; None if they do not fit."""
    circles: list[tuple[float, float, float]] = []
    for _ in range(CIRCLE_DRAWS * max(count, 1)):
        if len(circles) == count:
            break
        r = rng.uniform(*radii)
        distance, angle = rng.uniform(0.15, 0.6), rng.uniform(0.0, 2.0 * np.pi)
        centre = distance * np.array([np.cos(angle), np.sin(angle)])
        if np.linalg.norm(targets - centre, axis=1).min() < r + margin:
            continue
        if np.linalg.norm(centre) < r + 0.5 * link_length + margin:  # the base link lies along x at the origin
            continue
        if any(np.linalg.norm(centre - c[:2]) < r + c[2] + 0.02 for c in circles):
            continue
        circles.append((float(centre[0]), float(centre[1]), float(r)))
    return np.array(circles).reshape(-1, 3) if len(circles) == count else None


def _reach(model: ChainModel, world: CollisionWorld, targets: np.ndarray, initial: list) -> np.ndarray | None:
    """A shape whose hands are on the targets and which world finds valid, by damped least squares, or None."""
    lower, upper = world.joint_limits[:, 0], world.joint_limits[:, 1]
    for theta in initial:
        theta = np.clip(theta, lower, upper)
        for _ in range(200):
            error = (targets - model.hand_positions(theta)).ravel()
            if np.linalg.norm(error) < 1e-9:
                break
            jacobian = model.hand_jacobian(theta)
            step = jacobian.T @ np.linalg.solve(jacobian @ jacobian.T + 1e-8 * np.eye(4), error)
            step *= min(1.0, 0.2 / max(float(np.linalg.norm(step)), 1e-300))  # at most 0.2 rad per iteration
            theta = np.clip(theta + step, lower, upper)
        if np.linalg.norm(targets - model.hand_positions(theta)) < 1e-9 and world.is_valid(theta):
            return theta
    return None
