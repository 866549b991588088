"""Iterative time-varying LQR, the paper's trajectory-optimisation baseline (Section VI).

State ``x = (x_b, y_b, psi, theta)`` (world pose of the base, then the shape),
input ``u = theta_dot``, dynamics ``[x_b_dot; theta_dot] = [R(psi) P(theta); I] u``,
discretised at ``samples`` states over unit time by forward Euler,
``x_{k+1} = x_k + dt f(x_k, u_k)``. Cost
``sum_k (x_k - x*)^T Q (x_k - x*) + u_k^T R u_k + (x_N - x*)^T Q_f (x_N - x*)``
with ``Q = diag(I_3, 0)``, ``Q_f = diag(I_3, I_n)``, ``R = 1e-2 I`` and ``x*``
the start pose of the base with the goal shape. Each iteration linearises the
dynamics about the latest trajectory (``dP/dtheta`` from the core), solves the
time-varying LQ problem by a backward Riccati recursion, and rolls the
feedback law out through the nonlinear dynamics, halving the feed-forward
step until the cost does not increase.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._validation import as_array, as_int
from .models import ChainModel


@dataclass(frozen=True)
class TvlqrResult:
    """The optimised trajectory: ``path`` (samples, n) shapes, ``controls`` (samples - 1, n),
    ``states`` (samples, 3 + n) as the Euler model predicts them, ``costs`` per iteration
    (index 0 is the seed)."""

    path: np.ndarray
    controls: np.ndarray
    states: np.ndarray
    costs: list


def riccati_backward(a_seq, b_seq, q, r, q_final, x_err=None, u_nom=None):
    """Backward pass of the time-varying LQ problem with affine terms.

    Minimises ``sum (x_k^T Q x_k + u_k^T R u_k) + x_N^T Q_f x_N`` for deviations
    about a nominal whose state error is ``x_err`` (N+1, d) and controls
    ``u_nom`` (N, m) (zeros if omitted). Returns feedback gains ``K`` (N, m, d),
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
        gains[k] = -np.linalg.solve(q_uu, q_ux)
        feedforward[k] = -np.linalg.solve(q_uu, q_u)
        values[k] = q_xx + q_ux.T @ gains[k]
        values[k] = 0.5 * (values[k] + values[k].T)
        v = q_x + q_ux.T @ feedforward[k]
    return gains, feedforward, values


class Tvlqr:
    """The paper's iterative TVLQR for a chain model, from ``start`` shape to ``goal`` shape."""

    def __init__(self, model: ChainModel, start, goal, samples: int = 50, duration: float = 1.0):
        self.model = model
        n = model.n_joints
        self.start = as_array(start, "start", (n,))
        self.goal = as_array(goal, "goal", (n,))
        self.samples = as_int(samples, "samples", minimum=2)
        self.dt = duration / (self.samples - 1)
        self.q = np.diag(np.concatenate([np.ones(3), np.zeros(n)]))
        self.q_final = np.eye(3 + n)
        self.r = 1e-2 * np.eye(n)
        self.target = np.concatenate([np.zeros(3), self.goal])

    def step(self, x, u):
        """Forward-Euler step of the dynamics."""
        psi, theta = x[2], x[3:]
        c, s = np.cos(psi), np.sin(psi)
        xi = self.model.perturbation_map(theta) @ u
        velocity = np.array([c * xi[0] - s * xi[1], s * xi[0] + c * xi[1], xi[2]])
        return x + self.dt * np.concatenate([velocity, u])

    def linearise(self, x, u):
        """A = I + dt df/dx, B = dt df/du at (x, u)."""
        n = self.model.n_joints
        psi, theta = x[2], x[3:]
        c, s = np.cos(psi), np.sin(psi)
        rot = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
        d_rot = np.array([[-s, -c, 0.0], [c, -s, 0.0], [0.0, 0.0, 0.0]])
        p = self.model.perturbation_map(theta)
        dp = self.model.perturbation_map_derivative(theta)  # (n, 3, n): [j] = dP/dtheta_j
        jac_x = np.zeros((3 + n, 3 + n))
        jac_x[:3, 2] = d_rot @ p @ u
        jac_x[:3, 3:] = rot @ np.einsum("jrc,c->rj", dp, u)
        jac_u = np.vstack([rot @ p, np.eye(n)])
        return np.eye(3 + n) + self.dt * jac_x, self.dt * jac_u

    def cost(self, states, controls) -> float:
        err = states - self.target
        running = np.einsum("ki,ij,kj->", err[:-1], self.q, err[:-1]) + np.einsum("ki,ij,kj->", controls, self.r, controls)
        return float(running + err[-1] @ self.q_final @ err[-1])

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

    def solve(self, iterations: int = 20) -> TvlqrResult:
        """Seed with the straight joint path, then ``iterations`` re-linearised LQ solves."""
        iterations = as_int(iterations, "iterations", minimum=0)
        controls = np.tile((self.goal - self.start) / (self.dt * (self.samples - 1)), (self.samples - 1, 1))
        states, controls = self.rollout(controls)
        costs = [self.cost(states, controls)]
        for _ in range(iterations):
            linear = [self.linearise(x, u) for x, u in zip(states[:-1], controls)]
            gains, feedforward, _ = riccati_backward(
                [a for a, _ in linear], [b for _, b in linear], self.q, self.r, self.q_final,
                states - self.target, controls,
            )
            alpha, improved = 1.0, False
            while alpha > 1e-4:
                new_states, new_controls = self.rollout(controls, states, gains, feedforward, alpha)
                new_cost = self.cost(new_states, new_controls)
                if new_cost <= costs[-1]:
                    states, controls, improved = new_states, new_controls, True
                    break
                alpha *= 0.5
            costs.append(self.cost(states, controls))
            if not improved:
                continue
        return TvlqrResult(path=states[:, 3:].copy(), controls=controls, states=states, costs=costs)
