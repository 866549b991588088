"""Time limits, Ctrl-C, threads, singular shapes and memory under repetition."""

import importlib.util
import os
import pathlib
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

import zpm

from zpm.scenarios import emplacement, obstacle_free, small

BENCH = pathlib.Path(__file__).resolve().parents[2] / "bench"


@pytest.mark.timing
@pytest.mark.parametrize("planner", zpm.PLANNERS)
@pytest.mark.parametrize("limit", [0.005, 0.05, 0.3])
def test_time_limit_is_honoured(planner, limit):
    # ZPM-RRT hopping only within a tiny alpha never connects, so it runs to the limit; RRT
    # (median 0.04 s here) is cut off by the shorter limits.
    scene = emplacement(3)
    params = {"connection": "hop", "alpha": 0.01} if planner == "zpm-rrt" else {}
    begin = time.monotonic()
    result = zpm.plan(scene, planner=planner, time_limit=limit, attempts=1, **params)
    elapsed = time.monotonic() - begin
    if planner == "zpm-rrt":
        assert not result.solved
    assert result.planning_time <= 1.05 * limit + 0.02, result.planning_time
    # After the search a solved plan's path is integrated for its base_displacement (ZPM-RRT*, which
    # searches to the limit, returns that much later); nothing else may take long.
    integration = 0.0
    if result.solved:
        begin = time.monotonic()
        scene.model.base_displacement(result.path)
        integration = time.monotonic() - begin
    assert elapsed <= 1.05 * limit + 0.02 + 1.5 * integration, (elapsed, integration)


@pytest.mark.timing
@pytest.mark.parametrize("connection", ["hop", "exact"])
def test_ctrl_c_interrupts_planning_quickly_and_the_process_stays_usable(connection):
    # The measurement of docs/reliability.md, once: a SIGINT 0.3 s into a 30 s
    # plan, in a subprocess, then a plan in the same process; in exact mode the
    # connector is what runs when the signal arrives.
    spec = importlib.util.spec_from_file_location("reliability", BENCH / "reliability.py")
    reliability = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(reliability)
    result = reliability.interrupt_latency(repeats=1, connection=connection)
    assert result["latency_max_ms"] < 200 and result["usable_after"], result


def test_threads_reproduce_single_thread_results():
    scene = emplacement(2)
    seeds = [0, 1, 2, 3]

    def digest(seed):
        # Smoothing stops at the time limit, so a plan cut short there differs:
        # these take 1-5 s alone, and three on two cores hit 10 s in a CI run.
        return zpm.plan(scene, seed=seed, time_limit=60.0).path

    alone = [digest(s) for s in seeds]
    with ThreadPoolExecutor(max_workers=2) as pool:
        together = list(pool.map(digest, seeds))
    for a, b in zip(alone, together):
        np.testing.assert_array_equal(a, b)


def test_straight_chain_goal_is_planned_with_its_rank_reported():
    # The straight chain is singular: P loses its x row, the rank drops to 2
    # and the ZPM grows by one. Steering refuses a step whose zero-perturbation
    # condition does not converge (the null space jumps there), so from this
    # shape only some directions are taken, and those stay on the ZPM; the
    # planner grows its tree from them.
    scene = obstacle_free()
    straight = scene.replace(goal=np.zeros(12))
    assert straight.model.zpm_rank(straight.goal) == 2
    rng = np.random.default_rng(0)
    moved = 0
    for target in rng.uniform(-2.0, 2.0, size=(20, 12)):
        states, _ = zpm.steer_along_zpm(straight.model, straight.goal, target, dt=0.1, max_arc=1.0)
        assert np.all(np.isfinite(states))
        if len(states) > 1:
            moved += 1
            assert np.abs(zpm.integrate_base(straight.model, states, max_step=1e-3)).max() < 1e-6
    assert moved >= 1
    result = zpm.plan(straight, seed=0, time_limit=10.0)
    assert result.solved and np.all(np.isfinite(result.path))


def test_coincident_links_and_near_singular_steering_never_give_nan():
    model = zpm.ViscousChain(7)
    folded = np.array([np.pi, -np.pi, np.pi, 0.0, 0.0, 0.0])  # links folded onto each other
    for theta in (folded, np.full(6, 1e-12), np.zeros(6)):
        basis = model.zpm_basis(theta)
        assert np.all(np.isfinite(basis)) and np.all(np.isfinite(model.project_onto_zpm(theta, np.ones(6))))
        states, stop = zpm.steer_along_zpm(model, theta, theta + 0.5, dt=0.05, max_arc=0.5)
        assert np.all(np.isfinite(states)), stop


def resident_kib() -> int:
    with open(f"/proc/{os.getpid()}/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") // 1024


@pytest.mark.skipif(not os.path.exists("/proc/self/statm"), reason="needs /proc")
def test_repeated_small_plans_do_not_grow_memory():
    scene = small()
    for seed in range(20):  # warm-up
        zpm.plan(scene, seed=seed, time_limit=2.0, connection=("exact", "hop")[seed % 2])
    before = resident_kib()
    for seed in range(20, 100):  # both models: exact mode grows two kinds of tree
        zpm.plan(scene, seed=seed, time_limit=2.0, connection=("exact", "hop")[seed % 2])
    assert resident_kib() <= before * 1.05 + 1024
