"""Scenes of the scaling study that no planner can solve from some starts: proofs by a certified grid.

One arm of a planar chain among circles, obstacles only: dropping the other
arm, self-collision and the ZPM only enlarges the valid set, so two shapes
whose arms lie in different components of it are joined by no valid motion at
all. The components come from a grid over the arm's joint box whose cells are
marked blocked only when every shape in them collides (a bound on how far the
links move within a cell), so the grid can merge components but never split
one.
"""

import itertools

import numpy as np
import pytest
from scipy import ndimage

import oracle
import zpm
from zpm import scenarios

CELLS = 64  # per joint; fine enough that seed 20's cut survives the cells' bounds


def arm_ends(q, side, l):
    """Joint points of one arm outwards from the base link, base frame: shape (..., 4, 2).

    ``q`` (..., 3) holds the arm's joints from the base outwards; every joint is
    measured left to right, so the left arm's links turn by -q.
    """
    sign = -1.0 if side == "left" else 1.0
    angles = np.cumsum(sign * q, axis=-1)
    steps = sign * l * np.stack([np.cos(angles), np.sin(angles)], axis=-1)
    root = np.zeros(q.shape[:-1] + (1, 2))
    root[..., 0, 0] = sign * l / 2
    return np.concatenate([root, root + np.cumsum(steps, axis=-2)], axis=-2)


def arm_joints(model, side):
    """Indices of the arm's joints from the base outwards."""
    base = model.base_link
    return list(range(base - 1, -1, -1)) if side == "left" else list(range(base, model.n_joints))


def obstacles_in_base_frame(scene):
    x, y, psi = scene.base_pose
    rotation = np.array([[np.cos(psi), np.sin(psi)], [-np.sin(psi), np.cos(psi)]])
    centres = (scene.obstacles[:, :2] - [x, y]) @ rotation.T
    return centres, scene.obstacles[:, 2]


def certainly_blocked(scene, side, cells):
    """Cells of the arm's joint box (cell centres, half-width) in which every shape touches a circle."""
    model, lower, upper = scene.model, *scene.joint_limits[arm_joints(scene.model, side)].T
    half = (upper - lower) / cells / 2
    axes = [lo + h * (2 * np.arange(cells) + 1) for lo, h in zip(lower, half)]
    l = model.link_length
    # Within a cell a point of the k-th link moves by at most sum_j |x - joint_j| h_j, with |x - joint_j| at
    # most the k - j + 1 links between them.
    reach = [sum((k - j + 1) * l * half[j] for j in range(k + 1)) for k in range(3)]
    centres, radii = obstacles_in_base_frame(scene)
    blocked = np.zeros((cells,) * 3, bool)
    for i, first in enumerate(axes[0]):
        q = np.stack(np.meshgrid([first], axes[1], axes[2], indexing="ij"), axis=-1)[0]
        ends = arm_ends(q, side, l)
        for k in range(3):
            for centre, radius in zip(centres, radii):
                depth = radius + scene.link_radius - oracle.point_segment_distance(centre, ends[..., k, :],
                                                                                   ends[..., k + 1, :])
                blocked[i] |= depth > reach[k]
    return blocked, axes, half


def component_labels(scene, side, cells=CELLS):
    """A function giving the labels of the grid's components whose cells hold a shape."""
    blocked, axes, half = certainly_blocked(scene, side, cells)
    labels, _ = ndimage.label(~blocked, structure=np.ones((3, 3, 3)))  # paths may cross cells at a corner
    joints = arm_joints(scene.model, side)

    def labels_at(theta):
        # A shape on a face between cells lies in both.
        ranges = [np.flatnonzero(np.abs(axis - value) <= h * (1 + 1e-9))
                  for value, axis, h in zip(np.asarray(theta)[joints], axes, half)]
        return {int(labels[c]) for c in itertools.product(*ranges)}

    return labels_at


def test_arm_ends_follow_the_chain_convention(rng):
    model = zpm.ViscousChain(7, base_link=3)
    for theta in rng.uniform(-2, 2, (5, 6)):
        _, ends, _ = oracle.joint_points(theta, model.base_link, model.link_length)
        left = arm_ends(theta[arm_joints(model, "left")], "left", model.link_length)
        right = arm_ends(theta[arm_joints(model, "right")], "right", model.link_length)
        np.testing.assert_allclose(left, ends[3::-1], atol=1e-12)
        np.testing.assert_allclose(right, ends[4:], atol=1e-12)


@pytest.mark.parametrize("side", ["left", "right"])
def test_cells_marked_blocked_hold_no_valid_shape(rng, side):
    scene = scenarios.random_scene(7, 6, 20)
    blocked, axes, half = certainly_blocked(scene, side, 16)  # coarse cells: the bound matters most
    joints = arm_joints(scene.model, side)
    cells = np.argwhere(blocked)
    assert len(cells) > 50
    shape = scene.goal.copy()
    for cell in cells[rng.choice(len(cells), min(len(cells), 200), replace=False)]:
        corner = np.array([axis[c] for axis, c in zip(axes, cell)]) + rng.choice([-1.0, 1.0], 3) * half
        inside = np.array([axis[c] for axis, c in zip(axes, cell)]) + rng.uniform(-1, 1, 3) * half
        for q in (corner, inside):
            shape[joints] = q
            assert not scene.world.is_valid(shape)


def test_random_scene_7_6_20_is_solvable_from_one_start_at_most():
    """The scaling study's cell of 7 links among 6 circles, seed 20 (unsolved in every run).

    Of its six U-shapes, starts 0-3 hold the left arm in a component of the
    valid set other than the goal's, and start 4 is an isolated point of the
    ZPM; only start 5 is left, and the relaxation does not cut it off.
    """
    scene = scenarios.random_scene(7, 6, 20)
    assert len(scene.starts) == 6
    labels_at = component_labels(scene, "left")
    goal = labels_at(scene.goal)
    assert len(goal) == 1
    for start in scene.starts[:4]:
        assert labels_at(start).isdisjoint(goal)
    assert scene.model.isolated_on_zpm(scene.starts[4])
    assert goal <= labels_at(scene.starts[5])
    assert not scene.model.isolated_on_zpm(scene.starts[5])
