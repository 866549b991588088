"""The exact ZPM connection and exact-mode plans, checked by integrators zpm does not use."""

import numpy as np
import pytest

import zpm

from oracle import viscous_p, world_frame_poses


def random_pairs(n, count, distance, seed):
    rng = np.random.default_rng(seed)
    a = rng.uniform(-1.5, 1.5, (count, n))
    d = rng.normal(size=(count, n))
    return a, a + distance * d / np.linalg.norm(d, axis=1, keepdims=True)


def test_connection_lands_on_b_and_leaves_the_base_still():
    model = zpm.ViscousChain(13)
    a, b = (x[0] for x in random_pairs(12, 1, 0.3, 8))
    connection = zpm.connect_on_zpm(model, a, b)
    assert connection.connected, connection.status
    assert np.linalg.norm(connection.path[-1] - b) <= 1e-9
    np.testing.assert_array_equal(connection.path[0], a)
    assert connection.arc_length > 0.3
    # zpm's fourth-order integrator, and an ODE solver on the independent resistive-force P of the oracle.
    fourth = zpm.integrate_base(model, connection.path, max_step=1e-3)
    reference = world_frame_poses(lambda t: viscous_p(t, model.base_link, model.link_length, 10.0), connection.path)
    for poses in (fourth, reference):
        assert np.abs(poses).max() <= 1e-8, np.abs(poses).max()
    # The straight chord, for scale: it moves the base by about 1e-2.
    assert np.abs(zpm.integrate_base(model, [a, b], max_step=1e-3)[-1]).max() > 1e-4


def test_random_connections_succeed_nine_times_in_ten():
    model = zpm.ViscousChain(13)
    starts, ends = random_pairs(12, 10, 0.3, 1)
    connected = [zpm.connect_on_zpm(model, a, b, seed=1).connected for a, b in zip(starts, ends)]
    assert sum(connected) >= 9


@pytest.mark.parametrize("robot", ["swimmer", "arm"])
def test_the_brackets_loop_joins_shapes_straight_across_the_zpm(robot):
    # b - a orthogonal to the ZPM at a: the chord projects to no motion, so only a loop can join them.
    model = zpm.ViscousChain(13) if robot == "swimmer" else zpm.scenarios.free_floating_arm(7).model
    rng = np.random.default_rng(4)
    connected = 0
    for _ in range(6):
        a = rng.uniform(-1.0, 1.0, model.n_joints)
        basis = zpm.bracket_curvature(model, a).basis
        w = rng.normal(size=model.n_joints)
        w -= basis @ (basis.T @ w)
        b = a + 0.01 * w / np.linalg.norm(w)
        assert not zpm.connect_on_zpm(model, a, b, guesses=1, bracket_guess=False).connected
        connection = zpm.connect_on_zpm(model, a, b, guesses=1)
        if not connection.connected:
            continue
        connected += 1
        assert np.linalg.norm(connection.path[-1] - b) <= 1e-9
        if robot == "swimmer":  # the oracle's independent resistive-force P, integrated by an ODE solver
            poses = world_frame_poses(lambda t: viscous_p(t, model.base_link, model.link_length, 10.0),
                                      connection.path)
            chord = world_frame_poses(lambda t: viscous_p(t, model.base_link, model.link_length, 10.0), [a, b])
            assert np.abs(poses).max() <= 1e-8 < np.abs(chord[-1]).max()
        else:  # the attitude the arm holds; |R - I|_F / sqrt(2) = 2 sin(angle / 2), exact where arccos is not
            def largest_turn(path):
                rotations = zpm.integrate_base(model, path, max_step=1e-3)[:, :3, :3]
                return (np.linalg.norm(rotations - np.eye(3), axis=(1, 2)) / np.sqrt(2)).max()
            assert largest_turn(connection.path) <= 1e-8 < 1e-3 < largest_turn([a, b])
    assert connected >= 5


def test_connection_respects_the_world():
    scene = zpm.scenarios.emplacement(1)
    starts, ends = random_pairs(12, 60, 0.3, 3)
    tried = 0
    for a, b in zip(starts, ends):
        if not (scene.world.is_valid(a) and scene.world.is_valid(b)):
            continue
        tried += 1
        connection = zpm.connect_on_zpm(scene.model, a, b, scene.world)
        if connection.connected:
            fine = np.concatenate([np.linspace(p, q, 9, endpoint=False) for p, q in zip(connection.path[:-1], connection.path[1:])])
            assert all(scene.world.is_valid(t) for t in fine)
            return
        if tried == 5:
            break
    pytest.fail("no connection among the first valid pairs")


def test_exact_plan_is_on_the_zpm_from_start_to_goal():
    scene = zpm.scenarios.small()
    result = zpm.plan(scene, seed=2, connection="exact")
    assert result.solved and result.exact and result.zpm_entry == 0
    np.testing.assert_array_equal(result.path[0], scene.starts[result.start_index])
    np.testing.assert_array_equal(result.path[-1], scene.goal)
    poses = zpm.integrate_base(scene.model, result.path, max_step=1e-3)
    assert np.abs(poses).max() <= 1e-7
    # base_displacement against an independent ODE solve of the whole path.
    reference = world_frame_poses(scene.model.perturbation_map, result.path)[-1]
    np.testing.assert_allclose(result.base_displacement, reference, atol=1e-9)
    # Smoothing shortens the very path the tree gave (the same seed without smoothing), by what it reports.
    raw = zpm.plan(scene, seed=2, connection="exact", smoothing_passes=0)
    assert raw.smoothing_reduction == 0.0 and raw.tree_size == result.tree_size
    arc = [np.linalg.norm(np.diff(p, axis=0), axis=1).sum() for p in (raw.path, result.path)]
    assert result.smoothing_reduction > 0.05 * arc[0]
    assert arc[0] - arc[1] == pytest.approx(result.smoothing_reduction, rel=1e-9)


def test_hop_plan_pays_its_hop():
    scene = zpm.scenarios.small()
    result = zpm.plan(scene, seed=2, connection="hop")
    assert result.solved and not result.exact and result.zpm_entry > 0
    hop = zpm.integrate_base(scene.model, result.path[: result.zpm_entry + 1], max_step=1e-3)[-1]
    assert np.abs(hop).max() > 1e-4
    reference = world_frame_poses(scene.model.perturbation_map, result.path)[-1]
    start = np.zeros(3)
    # base_displacement is in the start base frame with x, y in body lengths (body length 1 here).
    np.testing.assert_allclose(result.base_displacement, reference - start, atol=1e-8)


def test_bad_arguments_name_themselves():
    model = zpm.ViscousChain(7)
    with pytest.raises(ValueError, match="a must have shape"):
        zpm.connect_on_zpm(model, np.zeros(3), np.zeros(6))
    with pytest.raises(ValueError, match="b must be finite"):
        zpm.connect_on_zpm(model, np.zeros(6), np.full(6, np.nan))
    with pytest.raises(ValueError, match="modes"):
        zpm.connect_on_zpm(model, np.zeros(6), np.ones(6), modes=0)
    with pytest.raises(TypeError, match="bracket_guess"):
        zpm.connect_on_zpm(model, np.zeros(6), np.ones(6), bracket_guess=1)
    with pytest.raises(ValueError, match="connection"):
        zpm.plan(zpm.scenarios.small(), connection="straight")
    with pytest.raises(ValueError, match="connect_radius"):
        zpm.plan(zpm.scenarios.small(), connect_radius=-1.0)
