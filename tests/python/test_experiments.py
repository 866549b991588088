"""Smoke runs of every experiment subcommand at tiny sizes, and the TVLQR and tracking physics."""

import json

import numpy as np
import pytest
from scipy.linalg import solve_discrete_are

import zpm
from zpm.experiments.paper import METHODS
from zpm.experiments.protocol import COLUMNS, SHAPE_TOLERANCE
from zpm.tools.cli import main
from zpm.experiments.tracking import paper_task, track
from zpm.experiments.tvlqr import BASE_WEIGHTS, Tvlqr, riccati_backward

TRIAL_FIELDS = {"method", "seed", "claimed", "curve_displacement"} | set(COLUMNS)


def test_emplacement_and_figures_commands(smoke_results, tmp_path):
    data = json.loads((smoke_results / "emplacement.json").read_text())
    assert {"zpm_version", "git_revision", "parameters", "trials"} <= set(data) and data["complete"]
    assert len(data["trials"]) == 2 * len(METHODS)
    for trial in data["trials"]:
        assert TRIAL_FIELDS <= set(trial)
        assert np.all(np.isfinite([trial[c] for c in COLUMNS if c not in ("success", "valid_with_moving_base")]))
    assert (smoke_results / "emplacement.csv").read_text().startswith("method,")
    for name in ("fig2_emplacement_snapshots.png", "fig3_emplacement_displacement.pdf", "emplacement_1.gif"):
        assert (smoke_results / name).stat().st_size > 500
    assert "| emplacement, 1 obstacle | zpm-rrt | 2/2 |" in (smoke_results / "summary.md").read_text()
    # Figures are redrawn from the files alone, in another folder.
    for name in ("emplacement.json", "emplacement_paths.npz"):
        (tmp_path / name).write_bytes((smoke_results / name).read_bytes())
    assert main(["figures", "--out", str(tmp_path)]) == 0
    assert (tmp_path / "fig3_emplacement_displacement.png").exists()
    assert (tmp_path / "fig2_emplacement_snapshots.png").exists()


def test_tvlqr_command_and_its_sweep(smoke_results):
    data = json.loads((smoke_results / "tvlqr.json").read_text())
    assert {t["method"] for t in data["trials"]} == {"tvlqr", "zpm-rrt", "zpm-rrt-hop"}
    assert all(np.isfinite(t["final_displacement"]) for t in data["trials"] if t["success"])
    assert sorted(t["base_weight"] for t in data["pareto"]) == sorted(BASE_WEIGHTS)
    assert (smoke_results / "tvlqr_pareto.csv").read_text().startswith("method,")
    for name in ("fig4_tvlqr_snapshots.png", "fig5_tvlqr_displacement.png", "fig6_tvlqr_pareto.png", "tvlqr.gif"):
        assert (smoke_results / name).stat().st_size > 500
    summary = (smoke_results / "summary.md").read_text()
    assert "| tvlqr | tvlqr |" in summary and "TVLQR base-weight sweep" in summary


def test_tracking_command_reports_bare_and_damped(smoke_results):
    tracking = json.loads((smoke_results / "tracking.json").read_text())
    assert {t["method"] for t in tracking["trials"]} == {"kinematic", "dynamics-aware"}
    assert {t["inverse"] for t in tracking["trials"]} == {"bare", "damped"}
    for name in ("fig1_tracking.png", "tracking.gif"):
        assert (smoke_results / name).stat().st_size > 500
    assert "| dynamics-aware | bare | off | 0.45 |" in (smoke_results / "summary.md").read_text()


def test_tvlqr_reaches_the_goal_and_a_base_weight_buys_less_drift():
    scene = zpm.scenarios.obstacle_free()
    start = scene.starts[24]
    runs = [Tvlqr(scene.model, start, scene.goal, samples=40, base_weight=w, world=scene.world).solve(40)
            for w in (0.0, 1e4)]
    for run in runs:
        assert np.abs(run.path[-1] - scene.goal).max() <= SHAPE_TOLERANCE
        assert all(scene.world.is_valid(theta) for theta in run.path)
    # The simulated base (zpm's fourth-order integrator, not TVLQR's midpoint model).
    drift = [zpm.integrate_base(scene.model, run.path, max_step=1e-3)[-1] for run in runs]
    assert np.hypot(*drift[1][:2]) < 0.1 * np.hypot(*drift[0][:2])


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
    from zpm.experiments import paper as experiments

    def crash(*args, **kwargs):
        raise RuntimeError("simulated crash")

    monkeypatch.setattr(experiments, "paper_task", crash)
    with pytest.raises(RuntimeError):
        experiments.run_tracking(tmp_path)
    assert json.loads((tmp_path / "tracking.json").read_text())["complete"] is False
    assert main(["figures", "--out", str(tmp_path)]) == 2


def test_all_command_writes_every_experiment(smoke_results):
    # smoke_results is `zpm all`; one summary holds the three experiments.
    summary = (smoke_results / "summary.md").read_text()
    assert "dynamics-aware" in summary and "emplacement, 1 obstacle" in summary and "| tvlqr | tvlqr |" in summary
    for name in ("tracking.json", "emplacement.json", "tvlqr.json", "fig1_tracking.png",
                 "fig3_emplacement_displacement.png", "fig5_tvlqr_displacement.png"):
        assert (smoke_results / name).exists(), name


def test_bench_command_at_a_tiny_size(tmp_path):
    from zpm.experiments.benchmark import find_binary

    try:
        find_binary(None)
    except FileNotFoundError:
        pytest.skip("zpm_bench is not built here")
    code = main(["bench", "--out", str(tmp_path), "--planning-seeds", "1", "--min-time", "0.001", "--connection-pairs", "3",
                 "--repetitions", "1", "--time-limit", "2", "--sweep-plans", "4"])
    results = json.loads((tmp_path / "latest.json").read_text())
    # 1 says a target was missed, which a run this short may well do: it must say what the results say.
    assert code == (0 if all(t["met"] for t in results["targets"]) else 1)
    assert {"kernels", "python", "planning", "targets", "machine"} <= set(results)
    assert all(np.isfinite(k["median_ns"]) and k["median_ns"] > 0 for k in results["kernels"])
    assert "| target | measured | met |" in (tmp_path / "latest.md").read_text()
    throughput = results["sweep_throughput"]
    assert throughput["1"]["plans"] == throughput["2"]["plans"] == 4 and throughput["speedup"] > 0
    assert any(t["target"].startswith("sweep scheduling overhead") for t in results["targets"])
    from zpm.experiments.benchmark import panda_urdf

    if panda_urdf() is not None:  # the 7-joint arm's kernels
        assert {"BM_ArmPerturbationMap", "BM_ArmZpmStep"} <= {k["name"] for k in results["kernels"]}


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


def test_single_u_reachable_counts_the_starts_that_are_not_isolated():
    from zpm.experiments.benchmark import single_u_reachable

    # Issue 27 counts them from outside: of the 30 seeds' U-shapes, 28 are not isolated points of the ZPM.
    assert single_u_reachable(30) == 28


def test_planning_targets_compare_with_the_hop_on_the_same_seeds():
    from zpm.experiments.benchmark import planning_targets

    common = dict(seeds=3, p90_s=0.5, max_s=1.0, displacement_median=2e-9, displacement_max=5e-8)
    rows = [
        {**common, "scenario": "emplacement-1", "planner": "zpm-rrt-hop", "solved": 3, "median_s": 0.1,
         "arcs": [3.0, 4.0, 10.0], "arc_median": 4.0},
        {**common, "scenario": "emplacement-1", "planner": "zpm-rrt", "solved": 3, "median_s": 0.19,
         "arcs": [9.0, 9.0, 9.0], "arc_median": 9.0},
        {**common, "scenario": "emplacement-1", "planner": "zpm-rrt*", "solved": 2, "median_s": 5.0,
         "time_limit_used": 5.0, "arcs": [4.0, 5.0, None], "arc_median": 4.5},
    ]
    exact, star = planning_targets(rows)[1:]
    assert exact["met"] and "1.9x" in exact["measured"]  # 0.19 s against 0.1 s, p90 0.5 s
    # On seeds 0 and 1 only: 4.5 against 3.5 rad, 1.29x (against the hop's median over all three, 4 rad, 1.13x).
    assert star["met"] and "ratio 1.29 on 2 seeds" in star["measured"]
    rows[2]["arcs"] = [5.0, 6.0, None]  # 5.5 against 3.5
    assert not planning_targets(rows)[2]["met"]
    rows[1]["p90_s"] = 0.7
    assert not planning_targets(rows)[1]["met"]
    rows[1]["p90_s"], rows[1]["median_s"] = 0.5, 0.21  # 2.1x the hop's
    assert not planning_targets(rows)[1]["met"]
