"""Iterative time-varying LQR, the paper's trajectory-optimisation baseline (Section VI), tuned.

State ``x = (x_b, y_b, psi, theta)`` (world pose of the base, then the shape),
input ``u = theta_dot``, dynamics ``[x_b_dot; theta_dot] = [R(psi) P(theta); I] u``,
discretised at ``samples`` states over ``duration`` by the midpoint rule
(second order; see :meth:`Tvlqr._midpoint`). The cost is integrated over time,

    J = dt sum_k [(x_k - x*)^T Q (x_k - x*) + u_k^T R u_k] + (x_N - x*)^T Q_f (x_N - x*),

with ``x*`` the start pose of the base and the goal shape, ``Q = w B``,
``Q_f = diag(w B_3, q_shape I_n)``, ``R = r I`` and ``B = diag(1/L^2, 1/L^2, 1, 0)``
(L the body length, so base distances weigh in body lengths like the tables).

How the numbers are chosen (the sweep is ``zpm tvlqr``'s, in docs/results):

- The system is driftless, so rescaling time only trades ``R`` against ``Q``:
  ``duration`` = 1 fixes the unit. ``samples`` = 100 moves a straight
  U-to-goal path (2-3 rad) by 0.02-0.03 rad per sample, finer than
  ZPM-RRT's steps (0.1 rad steering, 0.05 rad in connections), and keeps
  the model's base motion within about 1e-5 of the simulated one (the
  midpoint rule; forward Euler at 50 samples let a high base weight exploit
  a 20-fold discretisation error).
- ``r`` = 1e-2 is the paper's effort weight, now per unit time.
- ``q_shape`` = 1e5 brings the final shape error below 1e-5 rad at every
  swept weight (the paper's ``Q_f = I``, read with undivided stage costs,
  stopped about 0.4 rad short).
- The base weight ``w`` is what the method trades, against path length (the
  shape error hardly moves): :data:`BASE_WEIGHTS` is the swept range and
  :data:`BASE_WEIGHT` the default, the swept weight of least median final
  displacement among those whose every trial succeeds.
- With a world, a penalty keeps the path valid (see :class:`Tvlqr`).

Each iteration linearises the dynamics about the latest trajectory
(``dP/dtheta`` from the core), solves the time-varying LQ problem by a backward
Riccati recursion, and rolls the feedback law out through the nonlinear
dynamics, halving the feed-forward step until the cost does not increase
(and, with a world, the samples stay valid).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._validation import as_array, as_int, as_positive, as_real
from ..planar.collision import CollisionWorld
from ..planar.models import ChainModel

BASE_WEIGHTS = (0.0, 1.0, 10.0, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7)
"""Base-drift weights ``w`` swept by ``zpm tvlqr`` for the Pareto front."""

BASE_WEIGHT = 1e6
"""Default base-drift weight (see the module docstring)."""

SAMPLES = 100
"""Default trajectory samples (see the module docstring)."""

LIMIT_MARGIN = 0.05
"""Distance (rad) from a joint limit at which the constraint penalty starts."""

RELATIVE_DECREASE = 1e-6
"""An iteration lowering the cost by less than this fraction ends the solve."""


@dataclass(frozen=True)
class TvlqrResult:
    """The optimised trajectory.

    Attributes
    ----------
    path : numpy.ndarray, shape (samples, n)
        Shapes.
    controls : numpy.ndarray, shape (samples - 1, n)
        Joint rates.
    states : numpy.ndarray, shape (samples, 3 + n)
        Base pose and shape as the discretised model predicts them.
    costs : list of float
        Cost per iteration (index 0 is the seed's).
    """

    path: np.ndarray
    controls: np.ndarray
    states: np.ndarray
    costs: list


def riccati_backward(a_seq, b_seq, q, r, q_final, x_err=None, u_nom=None, extra_x=None, extra_xx=None):
    """Backward pass of the time-varying LQ problem with affine terms.

    Minimises ``sum (x_k^T Q x_k + u_k^T R u_k) + x_N^T Q_f x_N`` for deviations
    about a nominal whose state error is ``x_err`` (N+1, d) and controls
    ``u_nom`` (N, m) (zeros if omitted), plus further running costs given by
    their gradients ``extra_x`` (N, d) and Hessians ``extra_xx`` (N, d, d) at the
    nominal (omitted: none). Returns feedback gains ``K`` (N, m, d),
    feed-forward ``k`` (N, m) and the value matrices ``V`` (N+1, d, d).
    """
    n_steps = len(a_seq)
    d, m = b_seq[0].shape
    x_err = np.zeros((n_steps + 1, d)) if x_err is None else x_err
    u_nom = np.zeros((n_steps, m)) if u_nom is None else u_nom
    gains, feedforward = np.zeros((n_steps, m, d)), np.zeros((n_steps, m))
    values = np.zeros((n_steps + 1, d, d))
    values[-1] = q_final
    v = q_final @ x_err[-1]
    for k in range(n_steps - 1, -1, -1):
        a, b, vk = a_seq[k], b_seq[k], values[k + 1]
        q_uu = r + b.T @ vk @ b
        q_ux = b.T @ vk @ a
        q_u = r @ u_nom[k] + b.T @ v
        q_xx = q + a.T @ vk @ a
        q_x = q @ x_err[k] + a.T @ v
        if extra_x is not None:
            q_x = q_x + extra_x[k]
            q_xx = q_xx + extra_xx[k]
        gains[k] = -np.linalg.solve(q_uu, q_ux)
        feedforward[k] = -np.linalg.solve(q_uu, q_u)
        values[k] = q_xx + q_ux.T @ gains[k]
        values[k] = 0.5 * (values[k] + values[k].T)
        v = q_x + q_ux.T @ feedforward[k]
    return gains, feedforward, values


class Tvlqr:
    """Iterative TVLQR for a chain model, from ``start`` shape to ``goal`` shape (see the module docstring).

    Parameters
    ----------
    model : ChainModel
    start, goal : array_like, shape (n,)
        Shapes (rad).
    samples : int
        States along the trajectory, >= 2.
    duration : float
        Horizon (s), > 0.
    base_weight : float
        ``w``, the weight of base displacement (body lengths, rad), running and terminal, >= 0.
    shape_weight : float
        ``q_shape``, the terminal weight of the shape error, > 0.
    effort_weight : float
        ``r``, the weight of joint rates per unit time, > 0.
    world : CollisionWorld, optional
        If given, a running penalty ``c |s(theta)|^2`` keeps the shapes valid:
        ``s`` holds the shortfalls ``max(0, m - d(theta))`` of the clearance
        ``d`` (self-collision and obstacles) and those of each joint within
        :data:`LIMIT_MARGIN` of a limit. Without it the drift-rejecting optimum
        passes the arms through each other and past the limits. The
        clearance's gradient is taken by central differences.
    clearance_margin : float
        ``m`` (body lengths), >= 0.
    clearance_weight : float
        ``c``, per unit time, >= 0.
    """

    def __init__(self, model: ChainModel, start, goal, samples: int = SAMPLES, duration: float = 1.0,
                 base_weight: float = BASE_WEIGHT, shape_weight: float = 1e5, effort_weight: float = 1e-2,
                 world: CollisionWorld | None = None, clearance_margin: float = 0.04, clearance_weight: float = 1e6):
        self.model = model
        n = model.n_joints
        self.start = as_array(start, "start", (n,))
        self.goal = as_array(goal, "goal", (n,))
        self.samples = as_int(samples, "samples", minimum=2)
        self.dt = as_positive(duration, "duration") / (self.samples - 1)
        base_weight = as_real(base_weight, "base_weight")
        if not 0 <= base_weight < np.inf:
            raise ValueError(f"base_weight must be finite and >= 0, got {base_weight}")
        scale = model.length_scale
        base = base_weight * np.array([1 / scale**2, 1 / scale**2, 1.0])
        self.q = np.diag(np.concatenate([base, np.zeros(n)]))
        self.q_final = np.diag(np.concatenate([base, np.full(n, as_positive(shape_weight, "shape_weight"))]))
        self.r = as_positive(effort_weight, "effort_weight") * np.eye(n)
        self.target = np.concatenate([np.zeros(3), self.goal])
        if world is not None and not isinstance(world, CollisionWorld):
            raise TypeError(f"world must be a zpm.CollisionWorld or None, got {type(world).__name__}")
        if world is not None and world.model.n_joints != n:
            raise ValueError(f"world must be of a chain with {n} joints, got {world.model.n_joints}")
        self.world = world
        self.margin = as_real(clearance_margin, "clearance_margin")
        self.clearance_weight = as_real(clearance_weight, "clearance_weight")
        if self.margin < 0 or self.clearance_weight < 0:
            raise ValueError("clearance_margin and clearance_weight must be >= 0")

    def step(self, x, u):
        """One step of the midpoint rule (see :meth:`linearise`)."""
        return self._midpoint(x, u)[0]

    def linearise(self, x, u):
        """The step ``x' = F(x, u)`` and its Jacobians ``A = dF/dx``, ``B = dF/du``."""
        return self._midpoint(x, u, derivatives=True)[1:]

    def _midpoint(self, x, u, derivatives=False):
        # Second order, so that the optimiser cannot profit from discretisation
        # error: with forward Euler at 50 samples and a high base weight, the
        # model's final base displacement was 20x below the simulated one.
        # The shape moves at u; the base twist is taken at the mid shape and
        # applied in the mid heading: theta_m = theta + dt/2 u, xi = dt P(theta_m) u,
        # psi_m = psi + xi_psi / 2, p' = p + R(psi_m) xi_xy, psi' = psi + xi_psi.
        n, dt = self.model.n_joints, self.dt
        psi, theta = x[2], x[3:]
        mid = theta + 0.5 * dt * u
        p = self.model.perturbation_map(mid)
        xi = dt * (p @ u)
        psi_m = psi + 0.5 * xi[2]
        c, s = np.cos(psi_m), np.sin(psi_m)
        rot = np.array([[c, -s], [s, c]])
        new = np.concatenate([x[:2] + rot @ xi[:2], [psi + xi[2]], theta + dt * u])
        if not derivatives:
            return (new,)
        dp = self.model.perturbation_map_derivative(mid)  # (n, 3, n): [j] = dP/dtheta_j
        d_xi = dt * np.einsum("jrc,c->rj", dp, u)  # dxi/dtheta
        d_xi_u = dt * p + 0.5 * dt * d_xi
        turned = np.array([[-s, -c], [c, -s]]) @ xi[:2]  # dR(psi_m)/dpsi_m xi_xy
        a = np.eye(3 + n)
        a[:2, 2] = turned
        a[:2, 3:] = rot @ d_xi[:2] + np.outer(turned, 0.5 * d_xi[2])
        a[2, 3:] = d_xi[2]
        b = np.zeros((3 + n, n))
        b[:2] = rot @ d_xi_u[:2] + np.outer(turned, 0.5 * d_xi_u[2])
        b[2] = d_xi_u[2]
        b[3:] = dt * np.eye(n)
        return new, a, b

    def _checked_world(self) -> CollisionWorld:
        # The penalty's terms are evaluated only when there is a world (see _penalised).
        assert self.world is not None
        return self.world

    def _clearance(self, theta) -> float:
        # The core's call, skipping the public method's argument checks: the
        # solver asks thousands of times per solve, always with valid shapes.
        return self._checked_world()._core.clearance(theta)

    def _shortfalls(self, theta) -> np.ndarray:
        """How far ``theta`` is inside the margins: of clearance, then of each joint's lower and upper limit."""
        limits = self._checked_world().joint_limits
        return np.maximum(0.0, np.concatenate([[self.margin - self._clearance(theta)],
                                               limits[:, 0] + LIMIT_MARGIN - theta, theta - limits[:, 1] + LIMIT_MARGIN]))

    def _keeps_valid(self, states, new_states) -> bool:
        # A step may not take a trajectory whose samples are all valid into an
        # invalid one: past a crossing of two links the clearance is flat (-2 r)
        # and the penalty's gradient cannot lead back.
        if not self._penalised():
            return True
        valid = self._checked_world()._core.is_valid
        return not all(valid(x[3:]) for x in states) or all(valid(x[3:]) for x in new_states)

    def _penalised(self) -> bool:
        return self.world is not None and self.clearance_weight > 0

    def constraint_cost(self, states) -> float:
        """The penalty on clearance and joint limits along a trajectory (0 without a world)."""
        if not self._penalised():
            return 0.0
        return self.dt * self.clearance_weight * sum(float(np.sum(self._shortfalls(x[3:]) ** 2)) for x in states[:-1])

    def _constraint_derivatives(self, states) -> tuple[np.ndarray, np.ndarray]:
        """Gradient and Gauss-Newton Hessian of the constraint penalty at each running state."""
        n_steps, d = len(states) - 1, states.shape[1]
        n = d - 3
        grad, hess = np.zeros((n_steps, d)), np.zeros((n_steps, d, d))
        if not self._penalised():
            return grad, hess
        weight, h = 2 * self.dt * self.clearance_weight, 1e-6
        for k, x in enumerate(states[:-1]):
            theta = x[3:]
            short = self._shortfalls(theta)
            if not short.any():
                continue
            jacobian = np.vstack([np.zeros((1, n)), -np.eye(n), np.eye(n)])  # d(shortfall)/d(theta) where active
            if short[0] > 0:
                jacobian[0] = [-(self._clearance(theta + h * e) - self._clearance(theta - h * e)) / (2 * h)
                               for e in np.eye(n)]
            jacobian[short == 0] = 0.0
            grad[k, 3:] = weight * jacobian.T @ short
            hess[k, 3:, 3:] = weight * jacobian.T @ jacobian
        return grad, hess

    def cost(self, states, controls) -> float:
        """The time-integrated cost J of a trajectory."""
        err = states - self.target
        running = np.einsum("ki,ij,kj->", err[:-1], self.q, err[:-1]) + np.einsum("ki,ij,kj->", controls, self.r, controls)
        return float(self.dt * running + err[-1] @ self.q_final @ err[-1] + self.constraint_cost(states))

    def rollout(self, controls, nominal=None, gains=None, feedforward=None, alpha=1.0):
        x = np.concatenate([np.zeros(3), self.start])
        states, applied = [x], []
        for k in range(self.samples - 1):
            u = controls[k]
            if gains is not None:
                u = u + alpha * feedforward[k] + gains[k] @ (x - nominal[k])
            applied.append(u)
            x = self.step(x, u)
            states.append(x)
        return np.array(states), np.array(applied)

    def solve(self, iterations: int = 100) -> TvlqrResult:
        """Seed with the straight joint path, then up to ``iterations`` re-linearised LQ solves.

        Stops early when no step along the new feedback law lowers the cost, or
        when an iteration lowers it by less than :data:`RELATIVE_DECREASE` of itself.
        """
        iterations = as_int(iterations, "iterations", minimum=0)
        controls = np.tile((self.goal - self.start) / (self.dt * (self.samples - 1)), (self.samples - 1, 1))
        states, controls = self.rollout(controls)
        costs = [self.cost(states, controls)]
        for _ in range(iterations):
            linear = [self.linearise(x, u) for x, u in zip(states[:-1], controls)]
            gains, feedforward, _ = riccati_backward(
                [a for a, _ in linear], [b for _, b in linear], self.dt * self.q, self.dt * self.r, self.q_final,
                states - self.target, controls, *self._constraint_derivatives(states),
            )
            alpha, accepted = 1.0, False
            while alpha > 1e-4 and not accepted:
                new_states, new_controls = self.rollout(controls, states, gains, feedforward, alpha)
                new_cost = self.cost(new_states, new_controls)
                accepted = new_cost <= costs[-1] and self._keeps_valid(states, new_states)
                alpha *= 0.5
            if not accepted:
                break  # no step improves: re-linearising the same trajectory would repeat this one
            states, controls = new_states, new_controls
            costs.append(new_cost)
            if costs[-2] - costs[-1] <= RELATIVE_DECREASE * costs[-2]:
                break
        return TvlqrResult(path=states[:, 3:].copy(), controls=controls, states=states, costs=costs)
