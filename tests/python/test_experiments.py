"""Smoke runs of every experiment subcommand at tiny sizes, and the TVLQR and tracking physics."""

import json

import numpy as np
import pytest
from scipy.linalg import solve_discrete_are

import zpm
from zpm.experiments import METHODS
from zpm.cli import main
from zpm.tracking import paper_task, track
from zpm.tvlqr import Tvlqr, riccati_backward

TRIAL_FIELDS = {"method", "seed", "solved", "drift_after_entry", "final_drift", "hand_error", "curve_displacement"}


def test_emplacement_and_figures_commands(tmp_path):
    out = str(tmp_path)
    assert main(["emplacement", "--out", out, "--obstacles", "1", "--trials", "2", "--time-limit", "5", "--jobs", "2"]) == 0
    data = json.loads((tmp_path / "emplacement.json").read_text())
    assert {"zpm_version", "git_revision", "parameters", "trials"} <= set(data) and data["complete"]
    assert len(data["trials"]) == 2 * len(METHODS)
    for trial in data["trials"]:
        assert TRIAL_FIELDS <= set(trial)
        assert np.all(np.isfinite([trial["final_drift"], trial["hand_error"], trial["planning_time"]]))
    assert (tmp_path / "emplacement.csv").read_text().startswith("method,")
    for name in ("fig2_emplacement_snapshots.png", "fig3_emplacement_displacement.pdf", "emplacement_1.gif"):
        assert (tmp_path / name).stat().st_size > 500
    assert "| emplacement, 1 obstacle | zpm-rrt | 2/2 |" in (tmp_path / "summary.md").read_text()
    (tmp_path / "fig3_emplacement_displacement.png").unlink()
    assert main(["figures", "--out", out]) == 0
    assert (tmp_path / "fig3_emplacement_displacement.png").exists()


def test_tvlqr_and_tracking_commands(tmp_path):
    out = str(tmp_path)
    assert main(["tvlqr", "--out", out, "--trials", "2", "--iterations", "3", "--time-limit", "5"]) == 0
    data = json.loads((tmp_path / "tvlqr.json").read_text())
    assert {t["method"] for t in data["trials"]} == {"tvlqr", "zpm-rrt", "zpm-rrt-hop"}
    assert all(np.isfinite(t["final_drift"]) for t in data["trials"] if t["solved"])
    assert main(["tracking", "--out", out]) == 0
    tracking = json.loads((tmp_path / "tracking.json").read_text())
    assert {t["method"] for t in tracking["trials"]} == {"kinematic", "dynamics-aware"}
    for name in ("fig4_tvlqr_snapshots.png", "fig5_tvlqr_displacement.png", "fig1_tracking.png", "tracking.gif", "tvlqr.gif"):
        assert (tmp_path / name).stat().st_size > 500
    summary = (tmp_path / "summary.md").read_text()
    assert "tvlqr" in summary and "tracking" in summary


def test_figures_refuses_a_truncated_results_file(tmp_path):
    (tmp_path / "emplacement.json").write_text('{"experiment": "emplacement", "trials": [')
    assert main(["figures", "--out", str(tmp_path)]) == 2


def test_riccati_recursion_converges_to_the_discrete_are():
    rng = np.random.default_rng(0)
    a = np.eye(4) + 0.1 * rng.normal(size=(4, 4))
    b = rng.normal(size=(4, 2))
    q, r = np.diag([1.0, 2.0, 0.5, 1.0]), 0.3 * np.eye(2)
    _, _, values = riccati_backward([a] * 400, [b] * 400, q, r, np.eye(4))
    np.testing.assert_allclose(values[0], solve_discrete_are(a, b, q, r), rtol=1e-8, atol=1e-10)


def test_tvlqr_reduces_its_cost():
    model = zpm.ViscousChain(7)
    start = np.zeros(6)
    start[[1, 4]] = np.pi / 2
    solution = Tvlqr(model, start, np.full(6, 0.4), samples=20).solve(8)
    costs = np.array(solution.costs)
    assert np.all(np.diff(costs) <= 1e-12) and costs[-1] < 0.9 * costs[0]


def test_tvlqr_linearisation_matches_finite_differences():
    model = zpm.ViscousChain(6)
    problem = Tvlqr(model, np.full(5, 0.3), np.full(5, -0.2), samples=10)
    rng = np.random.default_rng(2)
    x, u = np.concatenate([[0.1, -0.2, 0.4], rng.uniform(-1, 1, 5)]), rng.normal(size=5)
    a, b = problem.linearise(x, u)
    h = 1e-6
    numeric_a = np.array([(problem.step(x + h * e, u) - problem.step(x - h * e, u)) / (2 * h) for e in np.eye(8)]).T
    numeric_b = np.array([(problem.step(x, u + h * e) - problem.step(x, u - h * e)) / (2 * h) for e in np.eye(5)]).T
    np.testing.assert_allclose(a, numeric_a, atol=1e-7)
    np.testing.assert_allclose(b, numeric_b, atol=1e-7)


@pytest.fixture(scope="module")
def short_task():
    return paper_task(samples_per_shape=40)


def test_dynamics_aware_tracking_drifts_100_times_less(short_task):
    kinematic = track(short_task, "kinematic")
    aware = track(short_task, "dynamics-aware")
    assert aware.final_drift * 100 < kinematic.final_drift
    assert aware.max_error * 10 < kinematic.max_error


def test_tracking_drift_falls_with_the_integration_step(short_task):
    drifts = [track(short_task, "dynamics-aware", max_joint_step=h).final_drift for h in (1e-2, 5e-3, 2.5e-3)]
    assert drifts[0] > 2.5 * drifts[1] > 6 * drifts[2], drifts


def test_an_interrupted_run_leaves_an_incomplete_marker(tmp_path, monkeypatch):
    from zpm import experiments

    def crash(*args, **kwargs):
        raise RuntimeError("simulated crash")

    monkeypatch.setattr(experiments, "paper_task", crash)
    with pytest.raises(RuntimeError):
        experiments.run_tracking(tmp_path)
    assert json.loads((tmp_path / "tracking.json").read_text())["complete"] is False
    assert main(["figures", "--out", str(tmp_path)]) == 2


def test_all_command_at_a_tiny_size(tmp_path):
    # Seed 1: seed 0 draws the one U-shape no ZPM curve reaches (README, Measured performance).
    assert main(["all", "--out", str(tmp_path), "--trials", "1", "--seed", "1", "--time-limit", "5", "--attempts", "2"]) == 0
    for name in ("tracking.json", "emplacement.json", "tvlqr.json", "summary.md", "fig1_tracking.png",
                 "fig3_emplacement_displacement.png", "fig5_tvlqr_displacement.png"):
        assert (tmp_path / name).exists(), name


def test_bench_command_at_a_tiny_size(tmp_path):
    from zpm.benchmark import find_binary

    try:
        find_binary(None)
    except FileNotFoundError:
        pytest.skip("zpm_bench is not built here")
    code = main(["bench", "--out", str(tmp_path), "--planning-seeds", "1", "--min-time", "0.001", "--connection-pairs", "3",
                 "--repetitions", "1", "--time-limit", "2"])
    assert code in (0, 1)  # 1: a target missed, which a run this short may well do
    results = json.loads((tmp_path / "latest.json").read_text())
    assert {"kernels", "python", "planning", "targets", "machine"} <= set(results)
    assert all(np.isfinite(k["median_ns"]) and k["median_ns"] > 0 for k in results["kernels"])
    assert "| target | measured | met |" in (tmp_path / "latest.md").read_text()


def test_layouts_command(tmp_path):
    assert main(["layouts", "--out", str(tmp_path)]) == 0
    assert (tmp_path / "emplacement_layouts.png").stat().st_size > 1000


def test_zpm_bench_single_u_table_matches_the_tvlqr_draws():
    import pathlib
    import re

    source = (pathlib.Path(__file__).resolve().parents[2] / "bench" / "zpm_bench.cpp").read_text()
    table = re.search(r"kTvlqrStarts\[30\] = \{([^}]*)\}", source).group(1)
    drawn = [int(np.random.default_rng(s).integers(36)) for s in range(30)]
    assert [int(x) for x in table.split(",")] == drawn
