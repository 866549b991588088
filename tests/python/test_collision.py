"""The collision world against hand-computed segment-circle and segment-segment distances."""

import numpy as np
import pytest

import zpm
import oracle


def segments(model, theta):
    _, ends, _ = oracle.joint_points(theta, model.base_link, model.link_length)
    return [(ends[i], ends[i + 1]) for i in range(model.n_links)]


def hand_clearance(model, theta, obstacles, link_radius):
    segs = segments(model, theta)
    gaps = [
        oracle.point_segment_distance(np.array(o[:2]), a, b) - o[2] - link_radius for a, b in segs for o in obstacles
    ]
    gaps += [
        oracle.segment_segment_distance(*segs[i], *segs[j]) - 2 * link_radius
        for i in range(len(segs))
        for j in range(i + 2, len(segs))
    ]
    return min(gaps)


def test_clearance_matches_hand_computed_distances(rng):
    model = zpm.ViscousChain(7, base_link=3)
    obstacles = np.array([[0.3, 0.4, 0.1], [-0.5, -0.3, 0.15], [0.1, -0.6, 0.05]])
    world = zpm.CollisionWorld(model, obstacles, link_radius=0.02, joint_limits=np.tile([-2.5, 2.5], (6, 1)))
    checked = 0
    for theta in rng.uniform(-2.0, 2.0, size=(300, 6)):
        expected = hand_clearance(model, theta, obstacles, 0.02)
        # Overlaps too: the penetration depth (-2 r where two link axes cross).
        assert world.clearance(theta) == pytest.approx(expected, abs=1e-9)
        if abs(expected) > 1e-9:
            assert world.is_valid(theta) == (expected > 0)
            checked += 1
    assert checked > 250


def test_base_pose_moves_the_obstacles_into_the_base_frame():
    model = zpm.ViscousChain(5)
    limits = np.tile([-2.0, 2.0], (4, 1))
    # An obstacle at the world point (1, 1) seen from a base at (1, 0.5) turned a
    # quarter turn lies at (0.5, 0) in the base frame: on the straight chain.
    world = zpm.CollisionWorld(model, [[1.0, 1.0, 0.01]], 0.01, limits, base_pose=(1.0, 0.5, np.pi / 2))
    np.testing.assert_allclose(world._core.obstacles_in_base, [[0.5, 0.0, 0.01]], atol=1e-15)
    assert not world.is_valid(np.zeros(4))
    assert world.is_valid(np.array([0.0, 0.0, 0.0, 1.5]))


def test_self_collision_and_joint_limits():
    model = zpm.ViscousChain(6, base_link=0)
    world = zpm.CollisionWorld(model, np.zeros((0, 3)), 0.01, np.tile([-3.0, 3.0], (5, 1)))
    assert world.is_valid(np.zeros(5))
    assert world.clearance(np.zeros(5)) == pytest.approx(1 / 6 - 0.02)  # links 0 and 2 end to end
    folded = np.array([2.9, 2.9, 0.0, 0.0, 0.0])  # links 0, 1, 2 folded onto each other
    assert not world.is_valid(folded)
    narrow = zpm.CollisionWorld(model, [], 0.01, np.tile([-1.0, 1.0], (5, 1)))
    assert not narrow.is_valid(np.array([0, 0, 1.01, 0, 0]))
    assert narrow.is_valid(np.array([0, 0, 1.0, 0, 0]))
    with pytest.raises(ValueError, match="theta"):
        narrow.is_valid(np.array([0, 0, np.nan, 0, 0]))


def test_certified_motion_check_agrees_with_dense_sampling(rng):
    model = zpm.ViscousChain(9, base_link=4)
    obstacles = np.array([[0.2, 0.25, 0.12], [-0.3, 0.15, 0.1], [0.0, -0.3, 0.1]])
    world = zpm.CollisionWorld(model, obstacles, 0.01, np.tile([-2.0, 2.0], (8, 1)))
    starts = rng.uniform(-1.2, 1.2, size=(300, 8))
    ends = starts + rng.normal(scale=0.5, size=(300, 8))
    verdicts = {True: 0, False: 0}
    for a, b in zip(starts, ends):
        if not (world.is_valid(a) and world.is_valid(b)):
            continue
        certified = world.is_motion_valid(a, b)
        dense = min(hand_clearance(model, a + t * (b - a), obstacles, 0.01) for t in np.linspace(0, 1, 101))
        if certified:
            assert dense > 0, "certified motion collides"
        elif dense > 1e-3:
            pytest.fail(f"free motion (clearance {dense:.2g} everywhere) refused")
        verdicts[certified] += 1
    assert verdicts[True] >= 20 and verdicts[False] >= 5, verdicts
