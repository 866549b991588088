"""The ZPM's first brackets against small horizontal loops integrated here, bracket ranks against outside
measurements, and the distance estimate against the connector's arcs."""

import numpy as np
import pytest
from scipy.stats import spearmanr

import zpm
from zpm import scenarios
from zpm.planar.models import COMPONENTS
from zpm.spatial.robots import SPATIAL_COMPONENTS, FreeFloatingRobot


def selected_rows(model, q) -> np.ndarray:
    names = SPATIAL_COMPONENTS if isinstance(model, FreeFloatingRobot) else COMPONENTS
    return model.perturbation_map(q)[[names.index(c) for c in model.components]]


def null_space(model, q) -> np.ndarray:
    """An orthonormal basis of the ZPM by numpy's SVD of the selected rows."""
    s = selected_rows(model, q)
    return np.linalg.svd(s)[2][s.shape[0]:].T


def horizontal_loop(model, q0, u, v, radius, steps=400) -> np.ndarray:
    """The end of the horizontal lift of the circle radius (cos t u + sin t v), t in [0, 2 pi], from q0: RK4 on
    q' = N(q) N(q)^T gamma'(t), the ZPM projection at q of the circle's velocity."""
    def rate(t, q):
        n = null_space(model, q)
        return n @ (n.T @ (radius * (-np.sin(t) * u + np.cos(t) * v)))

    q, h = q0.copy(), 2 * np.pi / steps
    for k in range(steps):
        t = k * h
        k1 = rate(t, q)
        k2 = rate(t + h / 2, q + h / 2 * k1)
        k3 = rate(t + h / 2, q + h / 2 * k2)
        k4 = rate(t + h, q + h * k3)
        q = q + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return q


@pytest.mark.parametrize("model", [zpm.ViscousChain(13), scenarios.free_floating_arm(7).model], ids=["planar", "arm"])
def test_a_small_loop_moves_the_shape_off_the_zpm_as_its_brackets_predict(model):
    rng = np.random.default_rng(2)
    q0 = rng.uniform(-1.0, 1.0, model.n_joints)
    curvature = zpm.bracket_curvature(model, q0)
    n, f = curvature.basis, curvature.vertical
    e = np.linalg.svd(f)[0][:, 0]  # the vertical direction the brackets reach most
    k = n.shape[1]
    m = np.zeros((k, k))
    for column, (i, j) in enumerate(curvature.pairs):
        m[i, j], m[j, i] = e @ f[:, column], -(e @ f[:, column])
    left, sigma, right_t = np.linalg.svd(m)
    for radius in (0.01, 0.02):
        # The loop from u towards v, with M v = sigma u, encloses pi R^2 there: e . displacement = sigma pi R^2.
        moved = horizontal_loop(model, q0, n @ left[:, 0], n @ right_t[0], radius) - q0
        predicted = sigma[0] * np.pi * radius**2
        assert e @ moved == pytest.approx(predicted, rel=0.1), (radius, e @ moved, predicted)


def test_bracket_ranks_match_outside_measurements():
    """DESIGN's Round 3 measurements: 13-link planar swimmer 3 of 3; swimmer_3d(13), six rows, 6 of 6;
    swimmer_3d(10) 3 of 6; free_floating_arm(7), attitude, 3 of 3."""
    rng = np.random.default_rng(5)
    for model, rank, missing in [(zpm.ViscousChain(13), 3, 3), (scenarios.swimmer_3d(13).model, 6, 6),
                                 (scenarios.swimmer_3d(10).model, 3, 6), (scenarios.free_floating_arm(7).model, 3, 3)]:
        curvature = zpm.bracket_curvature(model, rng.uniform(-1.2, 1.2, model.n_joints))
        assert (curvature.rank, curvature.missing) == (rank, missing)
        assert curvature.spans == (rank == missing)


def test_with_too_few_joints_loops_reach_only_what_the_first_brackets_span():
    """swimmer_3d(10) holds six base components with nine joints; its first brackets reach 3 of the 6 directions
    the ZPM lacks. Integrated small loops move the shape along those three, not the others (to second order), and
    the distance estimate is finite for gaps along the reached directions only."""
    model = scenarios.swimmer_3d(10).model
    rng = np.random.default_rng(8)
    q0 = rng.uniform(-1.2, 1.2, model.n_joints)
    curvature = zpm.bracket_curvature(model, q0)
    assert (curvature.rank, curvature.missing) == (3, 6)
    n = curvature.basis
    vertical = np.linalg.svd(selected_rows(model, q0))[2][:6].T  # the row space of S: off the ZPM
    reached = np.linalg.svd(curvature.vertical)[0][:, :3]
    unreached = vertical - reached @ (reached.T @ vertical)
    unreached = np.linalg.svd(unreached)[0][:, :3]
    for _ in range(3):
        u, v = np.linalg.qr(n @ rng.normal(size=(n.shape[1], 2)))[0].T
        moved = horizontal_loop(model, q0, u, v, 0.02) - q0
        off = vertical @ (vertical.T @ moved)
        assert np.linalg.norm(off) > 1e-6  # the loop did leave the ZPM's leaf
        assert np.linalg.norm(unreached.T @ off) < 0.1 * np.linalg.norm(off)
    assert np.isfinite(zpm.zpm_distance(model, q0 - 0.005 * reached[:, 0], q0 + 0.005 * reached[:, 0]))
    assert np.isinf(zpm.zpm_distance(model, q0 - 0.005 * unreached[:, 0], q0 + 0.005 * unreached[:, 0]))


def test_a_zpm_of_one_dimension_has_no_brackets_and_joins_only_along_itself():
    """A 4-joint arm holding its base's attitude: the ZPM is a line field, which no loop can leave."""
    model = scenarios.free_floating_arm(4).model
    q0 = np.random.default_rng(9).uniform(-1.0, 1.0, model.n_joints)
    curvature = zpm.bracket_curvature(model, q0)
    assert (curvature.missing, curvature.rank, curvature.vertical.shape[1]) == (3, 0, 0)
    along = curvature.basis[:, 0]
    across = np.linalg.svd(selected_rows(model, q0))[2][0]
    # Gaps about q0, where the estimate takes the brackets.
    assert zpm.zpm_distance(model, q0 - 1e-3 * along, q0 + 1e-3 * along) == pytest.approx(2e-3, rel=1e-9)
    assert np.isinf(zpm.zpm_distance(model, q0 - 1e-3 * across, q0 + 1e-3 * across))
    assert not zpm.connect_on_zpm(model, q0 - 1e-3 * across, q0 + 1e-3 * across).connected


def test_the_distance_estimate_ranks_pairs_as_the_connectors_arcs_do():
    """On the 13-link swimmer, b = a + eps w with w a unit vector in the row space of P(a): the estimate's order
    over shapes follows the connector's arcs, and its size is theirs within a factor 2."""
    model = zpm.ViscousChain(13)
    rng = np.random.default_rng(0)
    shapes = rng.uniform(-1.2, 1.2, (8, 12))
    for eps in (0.02, 0.08):
        estimates, arcs = [], []
        for a in shapes:
            w = np.linalg.pinv(model.perturbation_map(a)) @ rng.normal(size=3)
            b = a + eps * w / np.linalg.norm(w)
            connection = zpm.connect_on_zpm(model, a, b)
            if connection.connected:
                estimates.append(zpm.zpm_distance(model, a, b))
                arcs.append(connection.arc_length)
        assert len(arcs) >= 6
        assert spearmanr(estimates, arcs).correlation > 0.6
        assert 0.5 < np.median(np.array(arcs) / estimates) < 2.0


def test_the_distance_to_the_end_of_a_short_horizontal_curve_tends_to_its_length():
    """At the midpoint the chord of a horizontal curve of length s leaves the ZPM by O(s^3), so the estimate
    is s plus a loop of O(s^1.5): its excess over s falls as sqrt(s) (measured: a factor 0.31 to 0.37 from
    s = 0.04 to 0.005 rad). And a shape is at distance 0 from itself."""
    model = zpm.ViscousChain(9)
    a = np.linspace(-0.5, 0.7, 8)
    assert zpm.zpm_distance(model, a, a) == 0.0
    rng = np.random.default_rng(3)
    for _ in range(3):
        states, _ = zpm.steer_along_zpm(model, a, a + rng.normal(size=8), dt=0.005, max_arc=0.1)

        def excess(rows: int) -> float:  # steps of 0.005 rad
            arc = np.linalg.norm(np.diff(states[:rows], axis=0), axis=1).sum()
            return zpm.zpm_distance(model, a, states[rows - 1]) / arc - 1.0

        short, long = excess(2), excess(9)
        assert -0.01 < short < 0.15 and short < 0.5 * long, (short, long)


@pytest.mark.parametrize("call, name", [
    (lambda m: zpm.bracket_curvature(m, np.zeros(3)), "theta"),
    (lambda m: zpm.bracket_curvature(m, np.full(8, np.nan)), "theta"),
    (lambda m: zpm.zpm_distance(m, np.zeros(8), np.zeros(7)), "b"),
    (lambda m: zpm.zpm_distance(m, np.zeros(8), np.zeros(8), rank_tolerance=2.0), "rank_tolerance"),
])
def test_bad_arguments_raise(call, name):
    with pytest.raises(ValueError, match=name):
        call(zpm.ViscousChain(9))
