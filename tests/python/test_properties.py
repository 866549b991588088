"""Property-based tests over the Python API (hypothesis).

Valid input: the physics invariants hold. Invalid input: ValueError or
TypeError naming the argument, never a crash or a hang. The default profile
keeps CI fast; ``pytest --hypothesis-profile=long`` runs thousands of examples.
"""


import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

import zpm
import oracle
from zpm.scenarios import Scenario

angles = st.floats(-np.pi, np.pi, allow_nan=False)


@st.composite
def models(draw):
    n_links = draw(st.integers(2, 30))
    base_link = draw(st.integers(0, n_links - 1))
    length = draw(st.floats(0.01, 10.0))
    if draw(st.booleans()):
        return zpm.ViscousChain(n_links, base_link, length, drag_ratio=draw(st.floats(0.1, 100.0)))
    mass = draw(st.floats(0.01, 100.0))
    return zpm.FreeFloatingChain(n_links, base_link, length, link_mass=mass,
                                 base_mass=draw(st.floats(0.01, 100.0)), base_inertia=draw(st.floats(1e-4, 10.0)))


@st.composite
def model_and_shape(draw):
    model = draw(models())
    theta = np.array(draw(st.lists(angles, min_size=model.n_joints, max_size=model.n_joints)))
    return model, theta


@given(model_and_shape())
def test_zpm_basis_is_an_orthonormal_null_space(case):
    model, theta = case
    p = model.perturbation_map(theta)
    assert np.all(np.isfinite(p))
    basis = model.zpm_basis(theta)
    rank = model.zpm_rank(theta)
    assert basis.shape == (model.n_joints, model.n_joints - rank)
    np.testing.assert_allclose(basis.T @ basis, np.eye(basis.shape[1]), atol=1e-10)
    np.testing.assert_allclose(p @ basis, 0.0, atol=1e-9 * max(1.0, np.abs(p).max()))


@given(model_and_shape())
def test_huge_but_finite_shapes_give_finite_maps(case):
    model, theta = case
    assert np.all(np.isfinite(model.perturbation_map(theta * 1e12)))


bad_vectors = st.one_of(
    st.integers(0, 40).flatmap(lambda n: arrays(np.float64, n, elements=st.floats(-3, 3))),
    arrays(np.float64, st.tuples(st.integers(1, 4), st.integers(1, 4))),
    st.sampled_from([np.nan, np.inf, -np.inf]).map(lambda v: np.full(12, v)),
    st.text(max_size=5),
    st.none(),
    st.lists(st.text(max_size=2), min_size=12, max_size=12),
    st.just(np.zeros(12, dtype=complex) + 1j),
)


@given(bad_vectors)
def test_bad_shapes_raise_naming_theta(value):
    model = zpm.ViscousChain()
    assume(not (isinstance(value, np.ndarray) and value.shape == (12,) and value.dtype == np.float64
                and np.all(np.isfinite(value))))
    for method in (model.perturbation_map, model.zpm_basis, model.hand_positions, model.perturbation_map_derivative):
        with pytest.raises((ValueError, TypeError), match="theta"):
            method(value)


@given(
    st.one_of(st.integers(-5, 1), st.integers(100_001, 10**9), st.floats(allow_nan=True), st.text(max_size=3), st.none()),
)
def test_bad_link_counts(n_links):
    with pytest.raises((ValueError, TypeError), match="n_links"):
        zpm.ViscousChain(n_links)


@given(st.sampled_from(["link_length", "drag_ratio"]),
       st.one_of(st.floats(max_value=0.0), st.just(np.nan), st.just(np.inf), st.floats(1e101, 1e300), st.text(max_size=2)))
def test_bad_lengths_and_ratios(name, value):
    with pytest.raises((ValueError, TypeError), match=name):
        zpm.ViscousChain(5, **{name: value})


@given(arrays(np.float64, st.tuples(st.integers(0, 3), st.integers(1, 4)),
              elements=st.one_of(st.floats(-1e7, 1e7), st.sampled_from([np.nan, np.inf, -1.0]))))
def test_collision_world_obstacles_are_checked(obstacles):
    model = zpm.ViscousChain(5)
    limits = np.tile([-2.0, 2.0], (4, 1))
    valid = (obstacles.shape[1] == 3 and np.all(np.isfinite(obstacles))
             and np.all(obstacles[:, 2] >= 0) if obstacles.size else True) and np.all(np.abs(obstacles) <= 1e6)
    valid = valid and (obstacles.shape[1] == 3 or obstacles.shape[0] == 0)
    if valid:
        world = zpm.CollisionWorld(model, obstacles, 0.01, limits)
        theta = np.full(4, 0.3)
        clearance = world.clearance(theta)
        assert world.is_valid(theta) == (clearance > 1e-9) or abs(clearance) <= 1e-9
    else:
        with pytest.raises((ValueError, TypeError), match="obstacles"):
            zpm.CollisionWorld(model, obstacles, 0.01, limits)


@st.composite
def small_scenes(draw):
    # Not 5 links: four joints leave a one-dimensional ZPM, along which exact mode reaches almost nothing.
    n_links = draw(st.sampled_from([7, 9]))
    model = zpm.ViscousChain(n_links, drag_ratio=draw(st.floats(2.0, 10.0)))
    n = model.n_joints
    goal = np.array(draw(st.lists(st.floats(-1.2, 1.2), min_size=n, max_size=n)))
    obstacles = np.array(draw(st.lists(st.tuples(st.floats(-0.6, 0.6), st.floats(-0.6, 0.6), st.floats(0.02, 0.1)),
                                       max_size=2))).reshape(-1, 3)
    offsets = np.array(draw(st.lists(st.floats(-0.6, 0.6), min_size=3 * n, max_size=3 * n))).reshape(3, n)
    scene = Scenario(name="random", model=model, goal=goal, starts=np.clip(goal + offsets, -2.0, 2.0),
                     targets=model.hand_positions(goal), obstacles=obstacles, link_radius=0.01,
                     joint_limits=np.tile([-2.0, 2.0], (n, 1)))
    usable = np.array([scene.world.is_valid(s) for s in scene.starts])
    assume(scene.world.is_valid(goal) and usable.any())
    return scene.replace(starts=scene.starts[usable])


EXACT_DRIFT_BOUND = 1e-7
"""Base drift (body lengths, rad) along exact plans by the oracle; they achieve about 1e-9 here."""


def test_plans_are_valid_by_an_independent_check():
    """Every solved plan joins a start to the goal without collision (dense segment geometry) and, in exact
    mode, leaves the base still along the whole path (the oracle's P by quadrature, DOP853); and most plans
    solve, so that an early return on failure cannot carry the property."""
    tried, solved, drifts = {}, {}, []

    @given(small_scenes(), st.sampled_from(zpm.PLANNERS), st.integers(0, 2**31))
    def check(scene, planner, seed):
        result = zpm.plan(scene, planner=planner, seed=seed, time_limit=2.0, attempts=1)
        tried[planner] = tried.get(planner, 0) + 1
        if not result.solved:
            assert result.path.shape == (0, scene.model.n_joints) and result.message
            return
        solved[planner] = solved.get(planner, 0) + 1
        np.testing.assert_array_equal(result.path[0], scene.starts[result.start_index])
        np.testing.assert_array_equal(result.path[-1], scene.goal)
        assert oracle.path_collision_free(scene.model, scene.obstacles, scene.link_radius, scene.joint_limits,
                                          result.path)
        if planner in ("zpm-rrt", "zpm-rrt*"):  # both exact
            assert result.exact and result.zpm_entry == 0
            model = scene.model
            poses = oracle.world_frame_poses(
                lambda t: oracle.viscous_p(t, model.base_link, model.link_length, model.drag_ratio), result.path,
                rtol=1e-11)
            drifts.append(np.abs(poses).max())
            assert drifts[-1] < EXACT_DRIFT_BOUND

    check()
    for planner, count in tried.items():  # a planner drawn a few times says little
        assert count < 4 or solved.get(planner, 0) >= 0.5 * count, (planner, solved, tried)
    assert sum(solved.values()) >= 0.5 * sum(tried.values()), (solved, tried)


@given(st.dictionaries(st.sampled_from(["dt", "vertex_spacing", "goal_bias", "alpha", "range", "bogus", "max_extension", "smoothing_passes"]),
                       st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.text(max_size=3), st.integers(-3, 3)),
                       min_size=1, max_size=2))
def test_planner_parameters_are_checked(params):
    scene = zpm.scenarios.emplacement(1)
    try:
        result = zpm.plan(scene, seed=0, time_limit=0.2, attempts=1, **params)
    except (ValueError, TypeError) as error:
        assert any(name in str(error) for name in params)
    else:
        # Accepted: every name is declared, every value a finite number inside its declared range
        # ("low:step:high"), and the plan ran with it.
        declared = zpm.planner_parameters()
        for name, value in params.items():
            low, _, high = (float(x) for x in declared[name].range.split(":"))
            assert not isinstance(value, str) and np.isfinite(value) and low <= value <= high, (name, value)
            assert float(result.params[name]) == pytest.approx(value), name
