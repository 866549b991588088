"""Pinocchio's rigid-body algorithms as an oracle for zpm's 3D robots: P from the centroidal momentum matrix,
and the base's world pose along a path by scipy's DOP853 on the SE(3) kinematics.

The model is built from a FreeFloatingRobot's tree (parents, joint placements, axes, inertias), so it
checks zpm's P and integration, not its URDF reader (test_robots.py compares those against Pinocchio's own).
"""

import numpy as np
import pinocchio as pin  # an oracle: make test installs it, and a missing one fails the run
from scipy.integrate import solve_ivp


class CentroidalMap:
    """The full 6 x n P(q) of a FreeFloatingRobot by Pinocchio: A_g(q) v = 0 with v = (xi_b, q_dot), solved for xi_b."""

    def __init__(self, robot):
        tree = robot.tree
        model = pin.Model()
        joints = [model.addJoint(0, pin.JointModelFreeFlyer(), pin.SE3.Identity(), "base")]
        for j, parent in enumerate(np.asarray(tree.parents, dtype=int)):
            placement = np.asarray(tree.placements[j])
            joints.append(model.addJoint(joints[parent], pin.JointModelRevoluteUnaligned(*tree.axes[j]),
                                         pin.SE3(placement[:3, :3], placement[:3, 3]), f"joint_{j}"))
        for body, joint in enumerate(joints):
            model.appendBodyToJoint(joint, pin.Inertia(float(tree.masses[body]), np.asarray(tree.coms[body]),
                                                       np.asarray(tree.inertias[body])), pin.SE3.Identity())
        self.model, self.data = model, model.createData()

    def __call__(self, q) -> np.ndarray:
        a_g = pin.computeCentroidalMap(self.model, self.data, self._configuration(q))
        return -np.linalg.solve(a_g[:, :6], a_g[:, 6:])

    def derivative(self, q) -> np.ndarray:
        """dP/dq, (n, 6, n), from Pinocchio's centroidal dynamics derivatives: along v = (P e_m, e_m) the
        momentum h(q, v) vanishes, so dP/dq_k e_m = -A_b^-1 dh/dq_k (the frame h is taken in drops out)."""
        configuration, p = self._configuration(q), self(q)
        a_g = pin.computeCentroidalMap(self.model, self.data, configuration)
        n = len(q)
        out = np.empty((n, 6, n))
        for m in range(n):
            v = np.concatenate([p[:, m], np.eye(n)[m]])
            dh_dq = pin.computeCentroidalDynamicsDerivatives(self.model, self.data, configuration, v,
                                                             np.zeros(n + 6))[0]
            out[:, :, m] = -np.linalg.solve(a_g[:, :6], dh_dq[:, 6:]).T
        return out

    @staticmethod
    def _configuration(q) -> np.ndarray:
        return np.concatenate([[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0], q])


def _hat(w):
    return np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])


def world_poses(p_of, path, rtol: float = 1e-11) -> np.ndarray:
    """World poses (k, 4, 4) of the base along a piecewise-linear path: R' = R hat(w), p' = R v, with
    (v, w) = P(q) q_dot, by DOP853 segment by segment from the identity."""
    state = np.concatenate([np.eye(3).ravel(), np.zeros(3)])
    poses = []
    for k in range(len(path)):
        if k:
            a, b = path[k - 1], path[k]

            def rhs(t, y, a=a, b=b):
                twist = p_of(a + t * (b - a)) @ (b - a)
                rotation = y[:9].reshape(3, 3)
                return np.concatenate([(rotation @ _hat(twist[3:])).ravel(), rotation @ twist[:3]])

            state = solve_ivp(rhs, (0.0, 1.0), state, method="DOP853", rtol=rtol, atol=1e-2 * rtol,
                              first_step=1.0).y[:, -1]
        pose = np.eye(4)
        pose[:3, :3], pose[:3, 3] = state[:9].reshape(3, 3), state[9:]
        poses.append(pose)
    return np.array(poses)


def attitude_change(poses) -> np.ndarray:
    """Angle (rad) between the base's attitude at each row and at the first."""
    start = poses[0, :3, :3]
    cosines = (np.einsum("kij,ij->k", poses[:, :3, :3], start) - 1.0) / 2.0
    sines = np.array([np.linalg.norm(0.5 * np.array([m[2, 1] - m[1, 2], m[0, 2] - m[2, 0], m[1, 0] - m[0, 1]]))
                      for m in np.einsum("ji,kjl->kil", start, poses[:, :3, :3])])
    return np.arctan2(sines, cosines)
