"""Planar floating-base chains and their perturbation maps.

Conventions (see the README): links ``0..n_links-1`` left to right; joint ``j``
joins link ``j`` and link ``j+1`` and ``theta[j]`` is the orientation of link
``j+1`` minus that of link ``j`` (rad, counter-clockwise positive). Every pose,
Jacobian and velocity is in the base frame, which sits at the centre of the
base link with its x-axis towards link ``base_link + 1``. Lengths are in body
lengths when ``link_length`` is left at its default ``1 / n_links``.

A perturbation map ``P(theta)`` (3 x n) gives the base body velocity
``(v_x, v_y, omega) = P(theta) @ theta_dot`` in the base frame.
"""

from __future__ import annotations

from typing import Callable, Sequence

import numpy as np

from .. import _core
from .._core import Chain, PerturbationModel
from .._validation import as_array, as_int, as_positive
from ..poses import planar_pose_matrix
from ..manifold.robot import Connection, Robot

COMPONENTS = ("x", "y", "psi")
MAX_LINKS = 100_000
MAX_LENGTH = 1e6  # link lengths, far past any robot; keeps l^3 and l^4 terms finite
MAX_PARAMETER = 1e100  # masses, inertias, drag ratios


def _component_mask(components: Sequence[str], names: tuple[str, ...] = COMPONENTS) -> int:
    """Bit mask of ``components``, distinct names from ``names`` (bit i for names[i])."""
    if isinstance(components, str):
        components = (components,)
    try:
        given = tuple(components)
    except TypeError as error:
        raise TypeError(f"components must be a sequence of names from {names}") from error
    unknown = [c for c in given if c not in names]
    if unknown or not given or len(set(given)) != len(given):
        raise ValueError(f"components must be distinct names from {names}, got {given!r}")
    return sum(1 << names.index(c) for c in given)


def _chain(n_links, base_link, link_length) -> _core.Chain:
    n_links = as_int(n_links, "n_links", minimum=2, maximum=MAX_LINKS)
    base_link = (n_links - 1) // 2 if base_link is None else as_int(base_link, "base_link", 0, n_links - 1)
    link_length = 1.0 / n_links if link_length is None else as_positive(link_length, "link_length", MAX_LENGTH)
    return _core.Chain(n_links, base_link, link_length)


class ChainModel(Robot):
    """A planar chain with a perturbation map; the common API of every model.

    Not constructed directly: use :class:`ViscousChain`,
    :class:`FreeFloatingChain` or :class:`CustomChain`. Models are immutable
    (every attribute is a read-only view of the compiled model) and may be
    shared between threads.
    """

    __slots__ = ("_core", "_chain")
    _core: PerturbationModel
    _chain: Chain
    base_components = COMPONENTS

    def __init__(self, core: PerturbationModel):
        object.__setattr__(self, "_core", core)
        object.__setattr__(self, "_chain", core.chain)

    def __setattr__(self, name, value):
        raise AttributeError(f"{type(self).__name__} is immutable; build a new model instead")

    def __delattr__(self, name):
        self.__setattr__(name, None)

    def _perturbation_core(self):
        return self._core

    @property
    def n_links(self) -> int:
        """Number of links."""
        return self._chain.n_links

    @property
    def n_joints(self) -> int:
        """Number of joints, ``n_links - 1``."""
        return self._chain.n_joints

    @property
    def base_link(self) -> int:
        """Index of the link that carries the base frame."""
        return self._chain.base_link

    @property
    def link_length(self) -> float:
        """Length of every link."""
        return self._chain.link_length

    @property
    def joint_names(self) -> tuple[str, ...]:
        """``joint_0`` .. ``joint_<n-1>``: joint j joins link j and link j + 1."""
        return tuple(f"joint_{j}" for j in range(self.n_joints))

    @property
    def length_scale(self) -> float:
        """The body length, ``n_links * link_length``."""
        return self.n_links * self.link_length

    @property
    def base_body(self) -> int:
        """The base link."""
        return self.base_link

    def perturbation_map(self, theta) -> np.ndarray:
        """The perturbation map P(theta): joint rates to base body velocity.

        Parameters
        ----------
        theta : array_like, shape (n_joints,) or (k, n_joints)
            A shape (rad), or k shapes, one per row.

        Returns
        -------
        numpy.ndarray, shape (3, n_joints) or (k, 3, n_joints)
            ``P(theta) @ theta_dot`` is the base body velocity ``(v_x, v_y,
            omega)`` in the base frame. A batch is evaluated in one compiled
            loop (without the GIL), far faster than a Python loop.

        Raises
        ------
        ValueError
            If ``theta`` has another shape or is not finite.
        TypeError
            If ``theta`` is not an array of real numbers.

        Examples
        --------
        >>> import numpy as np, zpm
        >>> model = zpm.ViscousChain(13)
        >>> model.perturbation_map(np.zeros(12)).shape
        (3, 12)
        >>> model.perturbation_map(np.zeros((5, 12))).shape
        (5, 3, 12)
        """
        return self._core.perturbation_map(theta)

    def link_poses(self, theta) -> np.ndarray:
        """Link centres and orientations ``(x, y, angle)`` in the base frame, shape (n_links, 3)."""
        return self._chain.link_poses(theta)

    def body_poses(self, q) -> np.ndarray:
        """The links' poses (:meth:`link_poses`) as homogeneous matrices in the z = 0 plane, (n_links, 4, 4)."""
        return planar_pose_matrix(self.link_poses(q))

    def hand_positions(self, theta) -> np.ndarray:
        """Free ends of link 0 (row 0, left hand) and of the last link (row 1), base frame, (2, 2)."""
        return self._chain.hand_positions(theta)

    def hand_jacobian(self, theta) -> np.ndarray:
        """d(hands)/d(theta) with the base fixed, base frame, shape (4, n_joints).

        Rows are (left x, left y, right x, right y).
        """
        return self._chain.hand_jacobian(theta)

    def _parameter(self, name: str) -> float:
        return self._core.parameters[name]

    def __repr__(self) -> str:
        return (
            f"{type(self).__name__}(n_links={self.n_links}, base_link={self.base_link}, "
            f"link_length={self.link_length:g}, components={self.components})"
        )


class ViscousChain(ChainModel):
    """A chain in a viscous fluid (low Reynolds number), by resistive-force theory.

    Each link of length ``l`` has the drag metric ``c * diag(l, k l, k l^3/12)``
    about its centre, ``k = drag_ratio`` the ratio of across-body to
    along-body drag. Slender-body theory gives ``k = 2``; the paper's swimmer
    uses ``k = 10`` (the default). The drag coefficient ``c`` cancels from P.
    """

    __slots__ = ()

    def __init__(
        self,
        n_links: int = 13,
        base_link: int | None = None,
        link_length: float | None = None,
        drag_ratio: float = 10.0,
        components: Sequence[str] = COMPONENTS,
    ):
        chain = _chain(n_links, base_link, link_length)
        mask = _component_mask(components)
        drag_ratio = as_positive(drag_ratio, "drag_ratio", MAX_PARAMETER)
        super().__init__(_core.viscous_model(chain, drag_ratio, mask))

    @classmethod
    def _from_core(cls, core: _core.PerturbationModel) -> "ViscousChain":
        """Wrap a compiled viscous model (e.g. a scenario's) without rebuilding it."""
        model = object.__new__(cls)
        ChainModel.__init__(model, core)
        return model

    @property
    def connection(self) -> Connection:
        """Drag balance: :attr:`Connection.VISCOUS`."""
        return Connection.VISCOUS

    @property
    def drag_ratio(self) -> float:
        """Across-body to along-body drag ratio ``k``."""
        return self._parameter("drag_ratio")


class FreeFloatingChain(ChainModel):
    """A free-floating chain with zero total momentum (orbital; the mechanical model).

    Links are uniform rods of mass ``link_mass`` (inertia ``m l^2 / 12`` about
    the centre). The base link may carry its own ``base_mass`` and
    ``base_inertia`` (default: a rod like the others), like a spacecraft hub.
    """

    __slots__ = ()

    def __init__(
        self,
        n_links: int,
        base_link: int | None = None,
        link_length: float | None = None,
        link_mass: float = 1.0,
        base_mass: float | None = None,
        base_inertia: float | None = None,
        components: Sequence[str] = COMPONENTS,
    ):
        chain = _chain(n_links, base_link, link_length)
        mask = _component_mask(components)
        link_mass = as_positive(link_mass, "link_mass", MAX_PARAMETER)
        base_mass = link_mass if base_mass is None else as_positive(base_mass, "base_mass", MAX_PARAMETER)
        l = chain.link_length
        base_inertia = (
            base_mass * l * l / 12.0 if base_inertia is None else as_positive(base_inertia, "base_inertia", MAX_PARAMETER)
        )
        super().__init__(_core.mechanical_model(chain, link_mass, base_mass, base_inertia, mask))

    @property
    def connection(self) -> Connection:
        """Zero total momentum: :attr:`Connection.ZERO_MOMENTUM`."""
        return Connection.ZERO_MOMENTUM

    @property
    def link_mass(self) -> float:
        """Mass of every link but the base link."""
        return self._parameter("link_mass")

    @property
    def base_mass(self) -> float:
        """Mass of the base link."""
        return self._parameter("base_mass")

    @property
    def base_inertia(self) -> float:
        """Rotational inertia of the base link about its centre."""
        return self._parameter("base_inertia")


class CustomChain(ChainModel):
    """A chain whose perturbation map is a Python callable ``theta -> (3, n_joints) array``.

    For systems zpm does not model. Every evaluation calls back into Python
    (with the GIL), so it is much slower than the built-in models and serial
    across threads. The callable must return finite values; anything else
    raises ``ValueError`` naming ``perturbation_map``.
    """

    __slots__ = ("_user_map",)
    _user_map: Callable[[np.ndarray], np.ndarray]

    def __init__(
        self,
        n_links: int,
        perturbation_map: Callable[[np.ndarray], np.ndarray],
        base_link: int | None = None,
        link_length: float | None = None,
        components: Sequence[str] = COMPONENTS,
    ):
        if not callable(perturbation_map):
            raise TypeError(f"perturbation_map must be callable, got {type(perturbation_map).__name__}")
        chain = _chain(n_links, base_link, link_length)
        mask = _component_mask(components)
        shape = (3, chain.n_joints)

        def checked(theta: np.ndarray) -> np.ndarray:
            return as_array(perturbation_map(theta.copy()), "perturbation_map(theta)", shape)

        super().__init__(_core.callback_model(chain, checked, mask))
        object.__setattr__(self, "_user_map", perturbation_map)

    @property
    def connection(self) -> Connection:
        """The user's map: :attr:`Connection.CUSTOM`."""
        return Connection.CUSTOM

    @property
    def user_map(self) -> Callable[[np.ndarray], np.ndarray]:
        """The callable given as ``perturbation_map``."""
        return self._user_map
