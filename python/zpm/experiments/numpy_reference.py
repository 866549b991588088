"""A pure-numpy baseline of P(theta) and of one ZPM step, for the benchmark.

The core's algorithm written as a researcher would in Python: per-link
adjoints and metrics, the sums of the README's formula ("Physics"), and the
null space from numpy's SVD. It is what the compiled core is timed against
(zpm bench, python/zpm/experiments/benchmark.py). Being the same algorithm it is no test
oracle: tests/python/test_numpy_reference.py checks it against the oracle's
quadrature, as test_models.py checks the core.
"""

from __future__ import annotations

import numpy as np


def link_poses(theta: np.ndarray, base_link: int, l: float) -> np.ndarray:
    """(N, 3) poses (x, y, angle) of link centres in the base frame."""
    n_links = len(theta) + 1
    poses = np.zeros((n_links, 3))
    for i in range(base_link + 1, n_links):
        prev = poses[i - 1]
        a = prev[2] + theta[i - 1]
        joint = prev[:2] + 0.5 * l * np.array([np.cos(prev[2]), np.sin(prev[2])])
        poses[i] = [*(joint + 0.5 * l * np.array([np.cos(a), np.sin(a)])), a]
    for i in range(base_link - 1, -1, -1):
        nxt = poses[i + 1]
        a = nxt[2] - theta[i]
        joint = nxt[:2] - 0.5 * l * np.array([np.cos(nxt[2]), np.sin(nxt[2])])
        poses[i] = [*(joint - 0.5 * l * np.array([np.cos(a), np.sin(a)])), a]
    return poses


def adjoint(x: float, y: float, a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, y], [s, c, -x], [0.0, 0.0, 1.0]])


def inverse(x: float, y: float, a: float) -> tuple[float, float, float]:
    c, s = np.cos(a), np.sin(a)
    return -c * x - s * y, s * x - c * y, -a


def perturbation_map(theta: np.ndarray, base_link: int, l: float, drag_ratio: float = 10.0) -> np.ndarray:
    """P = -(sum A_i^T M_i A_i)^-1 (sum A_i^T M_i J_i), viscous metric diag(l, k l, k l^3/12)."""
    theta = np.asarray(theta, dtype=float)
    n = len(theta)
    poses = link_poses(theta, base_link, l)
    metric = np.diag([l, drag_ratio * l, drag_ratio * l**3 / 12.0])
    total = np.zeros((3, 3))
    coupling = np.zeros((3, n))
    for i, (x, y, a) in enumerate(poses):
        A = adjoint(*inverse(x, y, a))
        J = np.zeros((3, n))
        joints = range(base_link, i) if i > base_link else range(i, base_link)
        for j in joints:
            # Joint j sits between links j and j+1; it turns link i about itself.
            left = poses[j]
            q = left[:2] + 0.5 * l * np.array([np.cos(left[2]), np.sin(left[2])])
            sign = 1.0 if j >= base_link else -1.0
            J[:, j] = A @ (sign * np.array([q[1], -q[0], 1.0]))
        total += A.T @ metric @ A
        coupling += A.T @ metric @ J
    return -np.linalg.solve(total, coupling)


def zpm_step(theta: np.ndarray, target: np.ndarray, base_link: int, l: float, dt: float) -> np.ndarray:
    """One first-order ZPM step: theta + dt * unit(N N^T (target - theta)), N from the SVD of P."""
    p = perturbation_map(theta, base_link, l)
    _, _, vt = np.linalg.svd(p)
    basis = vt[3:].T
    projected = basis @ (basis.T @ (target - theta))
    return theta + dt * projected / np.linalg.norm(projected)
