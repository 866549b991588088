"""``zpm bench``: the compiled core against its targets and against numpy, in one run.

Runs ``zpm_bench`` (Google Benchmark kernels, then planning trials on the
emplacement scenes), times the pure-numpy reference (:mod:`zpm.experiments.paper.numpy_reference`)
and zpm's Python API on the same inputs, and writes ``latest.json`` and
``latest.md`` (a markdown table with the machine and the command).
"""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
import tempfile
import timeit
from typing import Any
from pathlib import Path

import numpy as np

from . import numpy_reference
from .provenance import describe, provenance
from ..planar.models import ViscousChain
from ..planar.scenarios import DATA

LINK_COUNTS = (5, 13, 25, 51, 101)


def bench_shape(n_joints: int) -> np.ndarray:
    """The shape zpm_bench starts its kernels from (same formula as bench/zpm_bench.cpp)."""
    j = np.arange(n_joints)
    return 0.6 * np.sin(1.3 * j + 0.4) * 13.0 / (n_joints + 1)


def bench_target(n_joints: int) -> np.ndarray:
    """The target of zpm_bench's ZPM steps (same formula as bench/zpm_bench.cpp)."""
    j = np.arange(n_joints)
    return (0.6 * np.cos(0.9 * j + 1.1) + 0.5) * 13.0 / (n_joints + 1)


def find_binary(explicit: str | None) -> Path:
    """zpm_bench: the given path, the copy installed with the package, or a source-tree build."""
    candidates = [Path(explicit)] if explicit else [Path(__file__).parents[1] / "zpm_bench", Path("build/release/zpm_bench")]
    for path in candidates:
        if path.is_file() and os.access(path, os.X_OK):
            return path
    raise FileNotFoundError(
        "zpm_bench not found (looked at " + ", ".join(map(str, candidates)) + "); build it with `make ctest` "
        "or install Google Benchmark (libbenchmark-dev) before `pip install .`"
    )


def run_zpm_bench(binary: Path, seeds: int, time_limit: float, min_time: float, repetitions: int,
                  connection_pairs: int, urdf: Path | None = None) -> tuple[list, list, dict | None]:
    with tempfile.TemporaryDirectory() as tmp:
        kernels, planning = Path(tmp) / "kernels.json", Path(tmp) / "planning.json"
        connections = Path(tmp) / "connections.json"
        command = [
            str(binary),
            f"--data={DATA.joinpath('emplacement.json')}",
            f"--benchmark_min_time={min_time}",
            f"--benchmark_repetitions={repetitions}",
            "--benchmark_report_aggregates_only=true",
            f"--benchmark_out={kernels}",
            "--benchmark_out_format=json",
            f"--planning_seeds={seeds}",
            f"--planning_time_limit={time_limit}",
            f"--planning_out={planning}",
            f"--connection_pairs={connection_pairs}",
            f"--connections_out={connections}",
        ] + ([f"--urdf={urdf}"] if urdf else [])
        subprocess.run(command, check=True, stdout=sys.stderr)
        rows = json.loads(kernels.read_text())["benchmarks"]
        # The median aggregate of each kernel; with one repetition Google
        # Benchmark reports no aggregates, and the single run is the median.
        wanted = "median" if repetitions > 1 else None
        medians = [
            {"name": r["run_name"], "median_ns": r["real_time"] * {"ns": 1, "us": 1e3, "ms": 1e6}[r["time_unit"]]}
            for r in rows
            if r.get("aggregate_name") == wanted
        ]
        return (medians, json.loads(planning.read_text()) if seeds > 0 else [],
                json.loads(connections.read_text()) if connection_pairs > 0 else None)


def median_time(function, repeat: int = 7) -> float:
    """Median seconds per call over ``repeat`` timed batches."""
    timer = timeit.Timer(function)
    number, _ = timer.autorange()
    return float(np.median(timer.repeat(repeat=repeat, number=number))) / number


BATCH = 1000
"""Shapes per call of the batched perturbation_map timing."""


def api_timings(repeat: int = 7) -> dict:
    """Seconds per call of the public Python API at 13 links, on zpm_bench's inputs.

    ``perturbation_map`` and ``project_onto_zpm`` of one shape, and
    ``perturbation_map`` of :data:`BATCH` shapes at once (per shape).
    """
    model = ViscousChain(13)
    theta, delta = bench_shape(12), bench_target(12) - bench_shape(12)
    batch = np.tile(theta, (BATCH, 1))
    return {
        "perturbation_map_s": median_time(lambda: model.perturbation_map(theta), repeat),
        "project_onto_zpm_s": median_time(lambda: model.project_onto_zpm(theta, delta), repeat),
        "batched_perturbation_map_s": median_time(lambda: model.perturbation_map(batch), repeat) / BATCH,
    }


PANDA_URDF = "panda_description/urdf/panda.urdf"


def panda_urdf() -> Path | None:
    """example-robot-data's Panda, if installed."""
    from ..spatial.robots import example_robot_urdf

    try:
        return example_robot_urdf(PANDA_URDF)
    except FileNotFoundError:
        return None


def robot_timings(repeat: int = 7) -> dict | None:
    """Seconds per call for example-robot-data's Panda (7 joints) from Python, on the same robot and
    configuration: zpm's P and dP/dq against Pinocchio's ``computeCentroidalMap`` (the matrix P is solved
    from) and ``computeCentroidalDynamicsDerivatives``. None without Pinocchio or example-robot-data."""
    from ..spatial.robots import FreeFloatingRobot

    try:
        import pinocchio as pin
    except ImportError:
        return None
    urdf_path = panda_urdf()
    if urdf_path is None:
        return None
    urdf = str(urdf_path)
    robot = FreeFloatingRobot.from_urdf(urdf)
    model = pin.buildModelFromUrdf(urdf, pin.JointModelFreeFlyer())
    locked = [model.getJointId(name) for name in model.names[2:] if name not in robot.joint_names]
    model = pin.buildReducedModel(model, locked, pin.neutral(model))
    data, configuration = model.createData(), pin.neutral(model)
    q = 0.5 * np.sin(np.arange(robot.n_joints) + 0.3)
    for name, angle in zip(robot.joint_names, q):
        configuration[model.joints[model.getJointId(name)].idx_q] = angle
    velocity, zero = np.zeros(model.nv), np.zeros(model.nv)
    velocity[6:] = 1.0
    return {"zpm_perturbation_map_s": median_time(lambda: robot.perturbation_map(q), repeat),
            "pinocchio_centroidal_map_s": median_time(lambda: pin.computeCentroidalMap(model, data, configuration), repeat),
            "zpm_derivative_s": median_time(lambda: robot.perturbation_map_derivative(q), repeat),
            "pinocchio_centroidal_derivatives_s": median_time(
                lambda: pin.computeCentroidalDynamicsDerivatives(model, data, configuration, velocity, zero), repeat),
            "pinocchio_version": pin.__version__}


def python_timings(repeat: int = 7) -> dict:
    """numpy reference and zpm's Python API on zpm_bench's inputs, seconds per call."""
    out = {}
    for n_links in LINK_COUNTS:
        model = ViscousChain(n_links)
        theta, target = bench_shape(n_links - 1), bench_target(n_links - 1)
        b, l = model.base_link, model.link_length
        out[n_links] = {
            "numpy_p_s": median_time(lambda: numpy_reference.perturbation_map(theta, b, l), repeat),
            "numpy_step_s": median_time(lambda: numpy_reference.zpm_step(theta, target, b, l, 1e-3), repeat),
            "zpm_python_step_s": median_time(lambda: model.project_onto_zpm(theta, target - theta), repeat),
        }
    return out


def kernel(kernels: list, name: str) -> float:
    for row in kernels:
        if row["name"] == name:
            return row["median_ns"]
    raise KeyError(name)


SWEEP_PLANS: dict[str, Any] = dict(methods=("zpm-rrt-hop",), n_links=(13,), n_obstacles=(0, 2), time_limit=1.0)
"""The throughput benchmark's small plans: ZPM-RRT in hop mode on random 13-link scenes, 1 s each at most
(median about 0.05 s; a longer limit lets one plan in 400 run for 5 s, and the sweep's end wait for it)."""


def sweep_throughput(plans: int) -> dict:
    """The same ``plans`` small plans (:data:`SWEEP_PLANS`) swept on LocalClusters of 1 and of 2 workers.

    Per run: the wall time from the first submission to the last row (cluster
    start-up excluded), the tasks' own times (scene, plan and measures, timed
    inside each task), and where the rest of the workers' time went, from
    each task's start and end on its worker:

    - scheduling overhead: a worker's time between its first task's start and
      its last task's end not spent in tasks (Dask's dispatch, transfers and
      bookkeeping between tasks), summed over workers, per task;
    - load imbalance: the time workers sat idle before their first task or
      after their last while another still worked, summed over workers.
    """
    from datetime import datetime

    from .sweeps import grid, sweep

    runs: dict[str, Any] = {}
    for workers in (1, 2):
        with tempfile.TemporaryDirectory() as tmp:
            tasks = grid(seeds=range(math.ceil(plans / 2)), **SWEEP_PLANS)
            report = sweep(Path(tmp) / "throughput.csv", tasks, workers=workers, progress=False)
        rows = report.rows[:plans]
        times = np.array([row["task_time"] for row in rows])
        spans: dict[str, list[float]] = {}
        for row in rows:
            end = datetime.fromisoformat(row["finished_at"]).timestamp()
            first, last = spans.get(row["worker"], (math.inf, -math.inf))
            spans[row["worker"]] = [min(first, end - row["task_time"]), max(last, end)]
        busy = sum(last - first for first, last in spans.values())
        start, finish = min(f for f, _ in spans.values()), max(last for _, last in spans.values())
        overhead = (busy - times.sum()) / len(times)
        runs[str(workers)] = {"plans": len(times), "elapsed_s": report.elapsed, "task_median_s": float(np.median(times)),
                              "task_total_s": float(times.sum()), "overhead_per_task_s": float(overhead),
                              "overhead_share": float(overhead / np.median(times)),
                              "imbalance_s": float(len(spans) * (finish - start) - busy),
                              "solved": sum(bool(row["success"]) for row in rows), "failed": report.failed}
    runs["speedup"] = runs["1"]["elapsed_s"] / runs["2"]["elapsed_s"]
    return runs


def targets(kernels: list, planning: list, python: dict, api: dict, connections: dict | None,
            throughput: dict | None = None, robot: dict | None = None) -> list[dict]:
    """Each performance target of the benchmark issue, measured."""
    step13 = kernel(kernels, "BM_ZpmStepProjector/links:13")
    step101 = kernel(kernels, "BM_ZpmStepProjector/links:101")
    growth = step101 / step13
    out = [
        {"target": "ZPM step (projector) at 13 links >= 1,000,000 per second",
         "measured": f"{1e9 / step13:,.0f} per second", "met": 1e9 / step13 >= 1e6},
        {"target": "compiled ZPM step >= 100x the numpy reference (13 links)",
         "measured": f"{python[13]['numpy_step_s'] * 1e9 / step13:,.0f}x", "met": python[13]["numpy_step_s"] * 1e9 / step13 >= 100},
        {"target": "ZPM step at 101 links <= 10x the one at 13 links",
         "measured": f"{growth:.1f}x (exponent {math.log(growth) / math.log(101 / 13):.2f} in the link count)",
         "met": growth <= 10},
    ]
    # The budgets were set where P took 0.47 us in C++; machines here
    # differ by up to 1.8x, so each is met as a ratio to this run's C++ P.
    p13 = kernel(kernels, "BM_PerturbationMapViscous/links:13") * 1e-9
    for label, key, budget in [("perturbation_map", "perturbation_map_s", 1.5e-6),
                               ("project_onto_zpm", "project_onto_zpm_s", 2.5e-6)]:
        ratio, allowed = api[key] / p13, budget / 0.47e-6
        out.append({
            "target": f"{label} from Python at 13 links <= {budget * 1e6:g} us where C++ P takes 0.47 us "
                      f"(<= {allowed:.1f}x the C++ P time)",
            "measured": f"{api[key] * 1e6:.2f} us, {ratio:.1f}x the C++ P time ({p13 * 1e6:.2f} us)",
            "met": ratio <= allowed,
        })
    batched = api["batched_perturbation_map_s"] / p13
    out.append({
        "target": f"batched perturbation_map of {BATCH:,} shapes from Python <= 1.5x the C++ time per shape",
        "measured": f"{api['batched_perturbation_map_s'] * 1e9:,.0f} ns per shape, {batched:.2f}x",
        "met": batched <= 1.5,
    })
    if connections is not None:
        rate = connections["connected"] / connections["pairs"]
        out.append({
            "target": f"exact connection of random pairs {connections['distance']:g} rad apart (13 links, no obstacles) "
                      ">= 90% (the issue's test; time reported)",
            "measured": f"{connections['connected']}/{connections['pairs']}, median {connections['median_s'] * 1e3:.1f} ms "
                        f"per connection, median arc {connections['arc_median']:.2f} rad",
            "met": rate >= 0.9,
        })
    p_planar = kernel(kernels, "BM_PerturbationMapViscous/links:13")
    derivative13 = kernel(kernels, "BM_PerturbationMapDerivative/links:13") / p_planar
    derivative101 = kernel(kernels, "BM_PerturbationMapDerivative/links:101")
    p101 = kernel(kernels, "BM_PerturbationMapViscous/links:101")
    out.append({
        "target": "dP/dtheta at 13 links <= 5x P, and at 101 links <= 101 x P there (no faster growth than n P)",
        "measured": f"{derivative13:.1f}x P at 13 links; {derivative101 / p101:.1f}x P at 101 links",
        "met": derivative13 <= 5.0 and derivative101 <= 101 * p101,
    })
    shot = kernel(kernels, "BM_ConnectorShoot/jacobian:1") / kernel(kernels, "BM_ConnectorShoot/jacobian:0")
    out.append({
        "target": "a connector shot with its Jacobian <= 1.5x a shot (13 links)",
        "measured": f"{shot:.2f}x ({kernel(kernels, 'BM_ConnectorShoot/jacobian:1') / 1e3:,.0f} us against "
                    f"{kernel(kernels, 'BM_ConnectorShoot/jacobian:0') / 1e3:,.0f} us)",
        "met": shot <= 1.5,
    })
    if robot is not None:
        ratio = robot["zpm_perturbation_map_s"] / robot["pinocchio_centroidal_map_s"]
        out.append({
            "target": "P(q) of the 7-joint Panda from Python <= Pinocchio's computeCentroidalMap from Python",
            "measured": f"{robot['zpm_perturbation_map_s'] * 1e6:.2f} us against {robot['pinocchio_centroidal_map_s'] * 1e6:.2f}"
                        f" us (Pinocchio {robot['pinocchio_version']}): {ratio:.2f}x",
            "met": ratio <= 1.0,
        })
        derivative = robot["zpm_derivative_s"] / robot["pinocchio_centroidal_derivatives_s"]
        out.append({
            "target": "dP/dq of the Panda from Python against Pinocchio's computeCentroidalDynamicsDerivatives from "
                      "Python (reported: Pinocchio's gives dh/dq at one velocity, zpm's the whole 6 x n x n)",
            "measured": f"{robot['zpm_derivative_s'] * 1e6:.2f} us against "
                        f"{robot['pinocchio_centroidal_derivatives_s'] * 1e6:.2f} us: {derivative:.2f}x",
            "met": True,
        })
        if any(row["name"] == "BM_ArmPerturbationMap" for row in kernels):
            # Pinocchio's time includes its Python call (a few hundred ns): the target asks for half of it.
            compiled = kernel(kernels, "BM_ArmPerturbationMap") * 1e-9 / robot["pinocchio_centroidal_map_s"]
            out.append({
                "target": "P(q) of the Panda compiled (zpm_bench) <= half of computeCentroidalMap from Python "
                          "(Pinocchio's C++ library is not linked here)",
                "measured": f"{kernel(kernels, 'BM_ArmPerturbationMap') / 1e3:.2f} us against "
                            f"{robot['pinocchio_centroidal_map_s'] * 1e6:.2f} us: {compiled:.2f}x; dP/dq "
                            f"{kernel(kernels, 'BM_ArmPerturbationMapDerivative') / 1e3:.2f} us; one attitude-keeping "
                            f"ZPM step of 0.05 rad {kernel(kernels, 'BM_ArmZpmStep') / 1e3:.1f} us",
                "met": compiled <= 0.5,
            })
    if throughput is not None:
        one, two = throughput["1"], throughput["2"]
        out.append({
            "target": f"sweep on a LocalCluster: 2 workers >= 1.8x one worker on {one['plans']} small plans",
            "measured": f"{throughput['speedup']:.2f}x ({one['elapsed_s']:.1f} s, {two['elapsed_s']:.1f} s)",
            "met": throughput["speedup"] >= 1.8,
        })
        worst = max(one["overhead_share"], two["overhead_share"])
        out.append({
            "target": "sweep scheduling overhead per task <= 5% of the median task time",
            "measured": f"1 worker {one['overhead_per_task_s'] * 1e3:.2f} ms ({one['overhead_share']:.1%}), 2 workers "
                        f"{two['overhead_per_task_s'] * 1e3:.2f} ms ({two['overhead_share']:.1%}) of a median task of "
                        f"{one['task_median_s'] * 1e3:.0f} / {two['task_median_s'] * 1e3:.0f} ms; load imbalance with 2 "
                        f"workers {two['imbalance_s']:.2f} s of {two['elapsed_s']:.1f} s",
            "met": worst <= 0.05,
        })
    return out + planning_targets(planning)


def planning_targets(planning: list[dict]) -> list[dict]:
    """The planning trials' targets (issue 27's for exact mode and ZPM-RRT*), each against the hop mode's row of
    the same scene in the same run."""
    out = []
    hop = {row["scenario"]: row for row in planning if row["planner"] == "zpm-rrt-hop"}
    for row in planning:
        same_scene_hop = hop.get(row["scenario"])
        displaced = (row["displacement_median"] is not None and row["displacement_median"] <= 1e-7
                     and row["displacement_max"] <= 1e-6)
        if row["planner"] == "zpm-rrt" and "single-U" in row["scenario"]:
            reachable = single_u_reachable(row["seeds"])
            out.append({
                "target": f"ZPM-RRT exact from the single U-shape: every seed whose start is not an isolated point "
                          f"of the ZPM solved ({reachable} of {row['seeds']})",
                "measured": f"{row['solved']}/{row['seeds']}",
                "met": row["solved"] >= reachable,
            })
        elif row["planner"] == "zpm-rrt" and same_scene_hop is not None:
            ratio = row["median_s"] / same_scene_hop["median_s"]
            out.append({
                "target": f"ZPM-RRT exact on {row['scenario']}: {row['seeds']}/{row['seeds']} in one attempt, median "
                          "<= 2x the hop mode's in the same run, p90 <= 0.6 s, whole-path base displacement median "
                          "<= 1e-7, max <= 1e-6",
                "measured": f"{row['solved']}/{row['seeds']}, median {row['median_s']:.3f} s ({ratio:.1f}x the hop's "
                            f"{same_scene_hop['median_s']:.3f} s), p90 {row['p90_s']:.3f} s, displacement median "
                            f"{_number(row['displacement_median'])}, max {_number(row['displacement_max'])}",
                "met": row["solved"] == row["seeds"] and ratio <= 2.0 and row["p90_s"] <= 0.6 and displaced,
            })
        elif row["planner"] == "zpm-rrt*" and same_scene_hop is not None and "single-U" not in row["scenario"]:
            pairs = [(a, b) for a, b in zip(row.get("arcs", []), same_scene_hop.get("arcs", []))
                     if a is not None and b is not None]
            ratio = (float(np.median([a for a, _ in pairs])) / float(np.median([b for _, b in pairs]))
                     if pairs else math.nan)
            out.append({
                "target": f"ZPM-RRT* on {row['scenario']} after {row.get('time_limit_used', 5):g} s: median arc "
                          "<= 1.3x the hop mode's on the same seeds, whole-path base displacement median <= 1e-7, "
                          "max <= 1e-6",
                "measured": f"{row['solved']}/{row['seeds']} solved, arc ratio {ratio:.2f} on {len(pairs)} seeds "
                            f"(median arc {_arc(row.get('arc_median'))} against {_arc(same_scene_hop.get('arc_median'))} "
                            f"rad), displacement median {_number(row['displacement_median'])}, max "
                            f"{_number(row['displacement_max'])}",
                "met": bool(pairs) and ratio <= 1.3 and displaced,
            })
        elif row["planner"] == "zpm-rrt-hop" and "single-U" not in row["scenario"]:
            met = row["solved"] == row["seeds"] and row["median_s"] <= 0.1 and row["p90_s"] < 0.5
            out.append({
                "target": f"ZPM-RRT hop on {row['scenario']}: {row['seeds']}/{row['seeds']} in the first attempt, "
                          "median <= 0.1 s, p90 < 0.5 s (the previous round's target)",
                "measured": f"{row['solved']}/{row['seeds']}, median {row['median_s']:.3f} s, p90 {row['p90_s']:.3f} s",
                "met": met,
            })
    return out


def _number(value) -> str:
    return "-" if value is None else f"{value:.1e}"


def _arc(value) -> str:
    return "-" if value is None else f"{value:.2f}"


def single_u_reachable(seeds: int) -> int:
    """Of the single-U trials' seeds (zpm_bench's kTvlqrStarts: the U-shape numpy's generator draws for the
    seed), those whose start is not an isolated point of the ZPM, where no exact plan can begin."""
    from ..scenarios import obstacle_free

    scene = obstacle_free()
    starts = [scene.starts[np.random.default_rng(seed % 30).integers(len(scene.starts))] for seed in range(seeds)]
    return sum(not scene.model.isolated_on_zpm(start) for start in starts)


def markdown(results: dict) -> str:
    m = results["machine"]
    lines = [
        f"{describe(results)} Debian {m['debian']}, zpm {results['zpm_version']}.",
        "",
        "| target | measured | met |",
        "|---|---|---|",
    ]
    lines += [f"| {t['target']} | {t['measured']} | {'yes' if t['met'] else '**no**'} |" for t in results["targets"]]
    lines += ["", "| kernel (median of repetitions) | time |", "|---|---|"]
    for row in results["kernels"]:
        value = row["median_ns"]
        lines.append(f"| {row['name']} | {value / 1e3:,.2f} µs |" if value >= 1e4 else f"| {row['name']} | {value:,.0f} ns |")
    lines += ["", "| links | numpy P | numpy ZPM step | zpm step via Python | compiled step (zpm_bench) | numpy / compiled |",
              "|---|---|---|---|---|---|"]
    for n, row in results["python"].items():
        compiled = kernel(results["kernels"], f"BM_ZpmStepProjector/links:{n}")
        lines.append(
            f"| {n} | {row['numpy_p_s'] * 1e6:,.1f} µs | {row['numpy_step_s'] * 1e6:,.1f} µs | "
            f"{row['zpm_python_step_s'] * 1e6:,.1f} µs | {compiled / 1e3:,.2f} µs | {row['numpy_step_s'] * 1e9 / compiled:,.0f}x |"
        )
    if results["planning"]:
        lines += ["", "| scenario | method | solved (first attempt) | median | p90 | max | whole-path base "
                  "displacement, median / max | arc length, median |", "|---|---|---|---|---|---|---|---|"]
        for row in results["planning"]:
            lines.append(f"| {row['scenario']} | {row['planner']} | {row['solved']}/{row['seeds']} | "
                         f"{row['median_s']:.3f} s | {row['p90_s']:.3f} s | {row['max_s']:.3f} s | "
                         f"{_number(row.get('displacement_median'))} / {_number(row.get('displacement_max'))} | "
                         f"{_number(row.get('arc_median'))} rad |")
        lines += ["", "Base displacement: the largest of |(x, y)| (body lengths) and |psi| (rad) along the executed "
                  "path, unregulated, integrated at 1e-3 rad substeps. single-U: the obstacle-free scene from the "
                  "U-shape the TVLQR comparison draws for the seed. zpm-rrt* plans for its whole limit (the "
                  "time columns are that limit); its arc is the best after it."]
        anytime = [row for row in results["planning"] if row.get("best_cost_median_at")]
        if anytime:
            at = list(anytime[0]["best_cost_median_at"])
            lines += ["", "| scenario | " + " | ".join(f"ZPM-RRT* best arc at {t} s (median)" for t in at) + " |",
                      "|---|" + "---|" * len(at)]
            lines += [f"| {row['scenario']} | " + " | ".join(
                "-" if row["best_cost_median_at"][t] is None else f"{row['best_cost_median_at'][t]:.2f} rad"
                for t in at) + " |" for row in anytime]
    return "\n".join(lines) + "\n"


def run(out: Path, binary: str | None, seeds: int, time_limit: float, min_time: float, repetitions: int,
        command: str, connection_pairs: int = 1000, sweep_plans: int = 400) -> dict:
    head = provenance(command)  # the code at the start, should sources change while it runs
    kernels, planning, connections = run_zpm_bench(find_binary(binary), seeds, time_limit, min_time, repetitions,
                                                   connection_pairs, panda_urdf())
    # As many timed batches of each Python call as Google Benchmark repetitions (at least 3).
    python, api = python_timings(max(3, repetitions)), api_timings(max(3, repetitions))
    throughput = sweep_throughput(sweep_plans) if sweep_plans else None
    robot = robot_timings(max(3, repetitions))
    results = {
        **head,
        "settings": {"planning_seeds": seeds, "planning_time_limit": time_limit, "min_time": min_time,
                     "repetitions": repetitions, "connection_pairs": connection_pairs, "sweep_plans": sweep_plans},
        "kernels": kernels,
        "python": {str(n): row for n, row in python.items()},
        "api": api,
        "planning": planning,
        "connections": connections,
        "sweep_throughput": throughput,
        "robot": robot,
    }
    results["targets"] = targets(kernels, planning, python, api, connections, throughput, robot)
    out.mkdir(parents=True, exist_ok=True)
    (out / "latest.json").write_text(json.dumps(results, indent=1))
    (out / "latest.md").write_text(markdown(results))
    return results
