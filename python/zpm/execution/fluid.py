"""The fluid a planar swimmer moves in when MuJoCo executes it: the links' mass and the drag on them."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from .._validation import as_positive

if TYPE_CHECKING:
    from ..planar.models import ViscousChain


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


def required_fluid(fluid) -> Fluid:
    if not isinstance(fluid, Fluid):
        raise ValueError("fluid: a ViscousChain needs a zpm.Fluid (its links' mass and the drag on them)")
    return fluid


class ResistiveDrag:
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
