"""Independent derivations of the chain physics, used as test oracles.

Nothing here shares code or formulas with zpm's core: no adjoints, no body
Jacobians, no link metrics. Positions come from cumulative angle sums, point
velocities from cross products about the joints, and the base velocity from
balancing forces (resistive-force theory) or momenta (point masses) integrated
along each link by Gauss-Legendre quadrature, which is exact here since the
integrands are polynomials of degree <= 2 along a link. Every function accepts
complex shapes, so derivatives can be taken by complex step.
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp

GAUSS_NODES, GAUSS_WEIGHTS = np.polynomial.legendre.leggauss(3)


def link_angles(theta, base_link):
    """Absolute angle of every link in the base frame, by cumulative sums."""
    theta = np.asarray(theta)
    n_links = theta.size + 1
    angles = np.zeros(n_links, dtype=theta.dtype)
    right = np.cumsum(theta[base_link:])
    angles[base_link + 1 :] = right
    left = -np.cumsum(theta[:base_link][::-1])
    angles[:base_link] = left[::-1]
    return angles


def joint_points(theta, base_link, l):
    """Joint positions: joint j is the point shared by link j and link j+1."""
    angles = link_angles(theta, base_link)
    n_links = angles.size
    ends = np.zeros((n_links + 1, 2), dtype=angles.dtype)  # ends[i] = left end of link i
    ends[base_link] = (-l / 2, 0)
    for i in range(base_link, n_links):
        ends[i + 1] = ends[i] + l * np.array([np.cos(angles[i]), np.sin(angles[i])])
    for i in range(base_link - 1, -1, -1):
        ends[i] = ends[i + 1] - l * np.array([np.cos(angles[i]), np.sin(angles[i])])
    return ends[1:-1], ends, angles


def _cross_z(vector):
    """z x vector for planar vectors (last axis 2)."""
    return np.stack([-vector[..., 1], vector[..., 0]], axis=-1)


def _link_samples(theta, base_link, l):
    """Quadrature points of every link with their weights, tangents and joint Jacobians.

    Returns positions (N, q, 2), tangents (N, 2), weights (q,) for ds, and
    jac (N, q, 2, n): d(point)/d(theta) with the base fixed.
    """
    joints, ends, angles = joint_points(theta, base_link, l)
    n_links, n = angles.size, angles.size - 1
    tangents = np.stack([np.cos(angles), np.sin(angles)], axis=-1)
    s = 0.5 * l * GAUSS_NODES
    centres = 0.5 * (ends[:-1] + ends[1:])
    points = centres[:, None, :] + s[None, :, None] * tangents[:, None, :]
    # Raising theta[j] turns the links on the far side of joint j from the
    # base about the joint: counter-clockwise on the right, clockwise on the left.
    i, j = np.arange(n_links)[:, None], np.arange(n)[None, :]
    right = j >= base_link
    moved = np.where(right, i > j, i <= j) * np.where(right, 1.0, -1.0)  # (N, n): sign where link i moves
    arms = _cross_z(points[:, :, None, :] - joints[None, None, :, :])  # (N, q, n, 2)
    jac = np.moveaxis(arms * moved[:, None, :, None], 2, 3)
    return points, tangents, 0.5 * l * GAUSS_WEIGHTS, jac


def _base_velocity_basis(points):
    """d(point velocity)/d(xi_b): v = v_b + omega z x p, shape (N, q, 2, 3)."""
    basis = np.zeros(points.shape[:2] + (2, 3), dtype=points.dtype)
    basis[..., 0, 0] = 1.0
    basis[..., 1, 1] = 1.0
    basis[..., :, 2] = _cross_z(points)
    return basis


def _totals(points, jac, density):
    """Summed force and z-torque about the base (or linear and angular momentum).

    ``density`` (N, q, 2, 2), already weighted for quadrature, maps a point's
    velocity to its force (or momentum) per unit length. Returns the 3x3 map
    from the base velocity and the 3xn map from the joint rates to the totals.
    """
    def totals(f):
        linear = f.sum(axis=(0, 1))
        angular = (points[..., 0, None] * f[..., 1, :] - points[..., 1, None] * f[..., 0, :]).sum(axis=(0, 1))
        return np.vstack([linear, angular])

    base = _base_velocity_basis(points)
    return (totals(np.einsum("iqab,iqbk->iqak", density, base)),
            totals(np.einsum("iqab,iqbk->iqak", density, jac)))


def viscous_p(theta, base_link, l, drag_ratio):
    """P(theta) by resistive-force theory integrated along each link.

    Force density on a segment moving at v: -c (v.t) t - c k (v.n) n.
    """
    theta = np.asarray(theta)
    points, tangents, weights, jac = _link_samples(theta, base_link, l)
    t = tangents
    normals = _cross_z(t)
    drag = np.einsum("ia,ib->iab", t, t) + drag_ratio * np.einsum("ia,ib->iab", normals, normals)
    density = drag[:, None, :, :] * weights[None, :, None, None]
    of_base, of_joints = _totals(points, jac, density)
    return -np.linalg.solve(of_base, of_joints)


def free_floating_p(theta, base_link, l, link_mass=1.0, base_mass=None, base_inertia=None):
    """P(theta) from zero total linear and angular momentum of point masses along each rod.

    The base link is a rod of base_mass plus, if base_inertia differs from a
    rod's, a pure rotational inertia for the difference.
    """
    theta = np.asarray(theta)
    points, tangents, weights, jac = _link_samples(theta, base_link, l)
    n_links = points.shape[0]
    masses = np.full(n_links, float(link_mass))
    if base_mass is not None:
        masses[base_link] = base_mass
    density = (masses[:, None] / l * weights[None, :])[..., None, None] * np.eye(2)
    m_xi, m_th = _totals(points, jac, density)
    if base_inertia is not None:
        rod = masses[base_link] * l * l / 12.0
        m_xi[2, 2] += base_inertia - rod  # spins with the base; the base link has no joint rate of its own
    return -np.linalg.solve(m_xi, m_th)


def complex_step_derivative(function, theta, h=1e-30):
    """d function / d theta by complex step: entry [j] is the derivative along theta_j."""
    theta = np.asarray(theta, dtype=float)
    return np.stack([function(theta + 1j * h * e).imag / h for e in np.eye(theta.size)])


def point_segment_distance(point, a, b):
    """Euclidean distance from a point to the segment ab; arrays of them broadcast over the leading axes."""
    ab, ap = b - a, point - a
    t = np.clip((ap * ab).sum(-1) / (ab * ab).sum(-1), 0.0, 1.0)
    return np.linalg.norm(ap - t[..., None] * ab, axis=-1)


def segment_segment_distance(a, b, c, d):
    """Distance between segments ab and cd (zero if they cross)."""

    def orient(p, q, r):
        return np.sign((q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]))

    if orient(a, b, c) * orient(a, b, d) < 0 and orient(c, d, a) * orient(c, d, b) < 0:
        return 0.0
    return min(
        point_segment_distance(a, c, d),
        point_segment_distance(b, c, d),
        point_segment_distance(c, a, b),
        point_segment_distance(d, a, b),
    )


def path_collision_free(model, obstacles, link_radius, joint_limits, path, substeps=8):
    """Link segments against circles and each other, and joint limits, along the interpolated path."""
    for a, b in zip(path[:-1], path[1:]):
        for t in np.linspace(0.0, 1.0, substeps + 1):
            theta = a + t * (b - a)
            if np.any(theta < joint_limits[:, 0]) or np.any(theta > joint_limits[:, 1]):
                return False
            _, ends, _ = joint_points(theta, model.base_link, model.link_length)
            segs = [(ends[i], ends[i + 1]) for i in range(model.n_links)]
            for s0, s1 in segs:
                for x, y, r in obstacles:
                    if point_segment_distance(np.array([x, y]), s0, s1) <= r + link_radius:
                        return False
            for i in range(model.n_links):
                for j in range(i + 2, model.n_links):
                    if segment_segment_distance(*segs[i], *segs[j]) <= 2 * link_radius:
                        return False
    return True


def world_frame_poses(p_of, path, start=(0.0, 0.0, 0.0), rtol=1e-12):
    """World poses of the base along a piecewise-linear path by scipy's DOP853 on the world-frame ODE, segment by segment."""
    state = np.asarray(start, dtype=float)
    poses = [state]
    for a, b in zip(path[:-1], path[1:]):
        def rhs(t, g, a=a, b=b):
            xi = p_of(a + t * (b - a)) @ (b - a)
            c, s = np.cos(g[2]), np.sin(g[2])
            return [c * xi[0] - s * xi[1], s * xi[0] + c * xi[1], xi[2]]

        # A first step of the whole segment: the solver shortens it where its error estimate asks.
        state = solve_ivp(rhs, (0.0, 1.0), state, method="DOP853", rtol=rtol, atol=1e-2 * rtol, first_step=1.0).y[:, -1]
        poses.append(state)
    return np.array(poses)
