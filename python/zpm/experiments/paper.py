"""The paper's experiments, run: tracking (Fig. 1), emplacement trials (Figs. 2-3), TVLQR (Figs. 4-6).

Each ``run_*`` function runs an experiment, measures every method by the one
protocol of :mod:`zpm.experiments.protocol`, writes the results into ``out`` (see
:mod:`zpm.experiments.results`) and returns them; :func:`zpm.experiments.drawing.draw` makes the
figures from those files alone and :mod:`zpm.experiments.summary` the tables.
"""

from __future__ import annotations

import sys
import time
from concurrent.futures import ThreadPoolExecutor, as_completed
from pathlib import Path
from typing import Callable

import numpy as np
from tqdm import tqdm

from .. import scenarios
from ..planar.metrics import resample
from ..planning import plan
from .protocol import SHAPE_TOLERANCE, measure
from .results import begin, metadata, path_key, write
from .tracking import CONTROLLERS, paper_task, track
from .tvlqr import BASE_WEIGHT, BASE_WEIGHTS, SAMPLES, Tvlqr

CURVE_SAMPLES = 101
"""Path fractions at which displacement curves are stored."""

METHODS: dict[str, dict] = {
    "zpm-rrt": {"planner": "zpm-rrt", "connection": "exact"},
    "zpm-rrt-hop": {"planner": "zpm-rrt", "connection": "hop"},
    "rrt": {"planner": "rrt"},
}
"""The planning methods the experiments compare, as :func:`zpm.plan` arguments: ZPM-RRT with the exact
ZPM connection (zpm's default), ZPM-RRT with the paper's off-ZPM hop, and OMPL's RRT."""


def progress(items: list, label: str, work: Callable, jobs: int) -> list:
    """Map ``work`` over ``items`` on ``jobs`` threads (planning releases the GIL), with a
    progress bar (tqdm: rate and ETA) when standard error is a terminal."""
    results = [None] * len(items)
    with ThreadPoolExecutor(max_workers=max(1, jobs)) as pool, \
            tqdm(total=len(items), desc=label, unit="trial", disable=not sys.stderr.isatty()) as bar:
        futures = {pool.submit(work, item): i for i, item in enumerate(items)}
        for future in as_completed(futures):
            results[futures[future]] = future.result()
            bar.update()
    return results


def trial_row(scenario, method: str, seed: int, path, planning_time, claimed: bool = True, zpm_entry: int = 0,
              **extra) -> tuple[dict, np.ndarray | None]:
    """One trial as data: who, the protocol's measures and the displacement curves; and the path to save."""
    measures, execution = measure(scenario, path, planning_time, claimed, zpm_entry)
    row = {"method": method, "seed": seed, **extra, "claimed": bool(claimed), **measures}
    if execution is None:
        return row, None
    row["zpm_entry"] = int(zpm_entry)
    d, psi = resample(execution, np.linspace(0.0, 1.0, CURVE_SAMPLES))
    row.update(curve_displacement=d.tolist(), curve_rotation=psi.tolist())
    return row, execution.path


def _planned(scenario, method: str, seed: int, group, time_limit: float, attempts: int, **extra):
    result = plan(scenario, seed=seed, time_limit=time_limit, attempts=attempts, **METHODS[method])
    facts = {"attempts": result.attempts, "tree_size": result.tree_size, "start_index": result.start_index,
             "exact": result.exact, "smoothing_reduction": result.smoothing_reduction, "message": result.message}
    row, path = trial_row(scenario, method, seed, result.path, result.planning_time, result.solved, result.zpm_entry,
                          **{**facts, **extra})
    return row, {} if path is None else {path_key(method, group, seed): path}


def _collect(pieces: list) -> tuple[list[dict], dict]:
    rows, paths = [], {}
    for piece_rows, piece_paths in pieces:
        rows += piece_rows
        paths.update(piece_paths)
    return rows, paths


# --- emplacement (Figs. 2 and 3) -------------------------------------------------------------


def run_emplacement(out: Path, obstacles=(1, 2, 3), trials: int = 30, seed: int = 0, time_limit: float = 10.0,
                    attempts: int = 5, jobs: int = 1) -> dict:
    """Every method of :data:`METHODS`, ``trials`` seeds from ``seed``, on each obstacle layout."""
    data = begin(out, metadata("emplacement", obstacles=list(obstacles), trials=trials, seed=seed,
                               time_limit=time_limit, attempts=attempts, methods=METHODS,
                               shape_tolerance=SHAPE_TOLERANCE))
    jobs_list = [(k, method, s) for k in obstacles for method in METHODS for s in range(seed, seed + trials)]
    scenes = {k: scenarios.emplacement(k) for k in obstacles}

    def work(job):
        k, method, s = job
        row, paths = _planned(scenes[k], method, s, k, time_limit, attempts, obstacles=k, scene=scenes[k].name)
        return [row], paths

    data["trials"], paths = _collect(progress(jobs_list, "emplacement", work, jobs))
    write(out, "emplacement", data, paths)
    return data


# --- TVLQR comparison (Figs. 4, 5 and 6) -----------------------------------------------------


def tvlqr_start(scene, seed: int) -> int:
    """The row of ``scene.starts`` that seed ``seed`` draws for the TVLQR comparison."""
    return int(np.random.default_rng(seed).integers(len(scene.starts)))


def _tvlqr_trial(scene, index: int, seed: int, weight: float, samples: int, iterations: int, **extra):
    clock = time.perf_counter()
    solution = Tvlqr(scene.model, scene.starts[index], scene.goal, samples=samples, base_weight=weight,
                     world=scene.world).solve(iterations)
    elapsed = time.perf_counter() - clock
    return trial_row(scene, "tvlqr", seed, solution.path, elapsed, start_index=index, base_weight=weight,
                     iterations=iterations, final_cost=solution.costs[-1], **extra)


def run_tvlqr(out: Path, trials: int = 30, seed: int = 0, time_limit: float = 10.0, attempts: int = 5,
              iterations: int = 100, samples: int = SAMPLES, sweep_seeds: int = 10, jobs: int = 1) -> dict:
    """Obstacle-free: iterative TVLQR and ZPM-RRT (exact and hop) from the same random U-shape, per seed.

    TVLQR runs with its default base weight for the comparison, and for the
    first ``sweep_seeds`` seeds at every weight of :data:`zpm.experiments.tvlqr.BASE_WEIGHTS`
    (the Pareto front, in ``data["pareto"]``).
    """
    data = begin(out, metadata("tvlqr", trials=trials, seed=seed, time_limit=time_limit, attempts=attempts,
                               iterations=iterations, samples=samples, base_weight=BASE_WEIGHT,
                               base_weights=list(BASE_WEIGHTS), sweep_seeds=sweep_seeds,
                               shape_tolerance=SHAPE_TOLERANCE))
    scene = scenarios.obstacle_free()

    def work(s):
        index = tvlqr_start(scene, s)
        row, path = _tvlqr_trial(scene, index, s, BASE_WEIGHT, samples, iterations)
        rows, paths = [row], {} if path is None else {path_key("tvlqr", None, s): path}
        single = scene.replace(starts=scene.starts[index : index + 1])
        for method in ("zpm-rrt", "zpm-rrt-hop"):
            row, more = _planned(single, method, s, None, time_limit, attempts, start_index=index)
            rows.append(row)
            paths.update(more)
        return rows, paths

    def sweep(job):
        s, weight = job
        return _tvlqr_trial(scene, tvlqr_start(scene, s), s, weight, samples, iterations)[0]

    data["trials"], paths = _collect(progress(list(range(seed, seed + trials)), "tvlqr", work, jobs))
    grid = [(s, w) for s in range(seed, seed + min(sweep_seeds, trials)) for w in BASE_WEIGHTS]
    data["pareto"] = [{k: v for k, v in row.items() if not k.startswith("curve_")}
                      for row in progress(grid, "tvlqr sweep", sweep, jobs)]
    write(out, "tvlqr", data, paths)
    return data


# --- tracking (Fig. 1) -----------------------------------------------------------------------

TRACKING_VARIANTS = (
    {"damping": 0.0, "posture_gain": 0.0, "curl": 0.45},
    {"damping": 0.01, "posture_gain": 0.0, "curl": 0.45},
    {"damping": 0.0, "posture_gain": 1.0, "curl": 0.45},
    {"damping": 0.01, "posture_gain": 1.0, "curl": 0.45},
    {"damping": 0.0, "posture_gain": 0.0, "curl": 0.3},
    {"damping": 0.01, "posture_gain": 0.0, "curl": 0.3},
    {"damping": 0.0, "posture_gain": 0.0, "curl": 0.15},
    {"damping": 0.01, "posture_gain": 0.0, "curl": 0.15},
)
"""The tracking runs per controller: the bare pseudo-inverse (``damping`` 0, the paper's and the
default) beside damped least squares, with and without the posture term, from three start curls.
The first is Figure 1's."""


def run_tracking(out: Path, max_joint_step: float = 5e-3, variants=TRACKING_VARIANTS) -> dict:
    """Both controllers on the paper's tracking task, in every variant (the first is drawn)."""
    data = begin(out, metadata("tracking", max_joint_step=max_joint_step, hand="right", speed=0.05,
                               shapes=["square", "triangle", "circle"], variants=list(variants)))
    rows = []
    for number, variant in enumerate(variants):
        task = paper_task(curl=variant["curl"])
        for controller in CONTROLLERS:
            run = track(task, controller, max_joint_step=max_joint_step, damping=variant["damping"],
                        posture_gain=variant["posture_gain"])
            row = {
                "method": controller,
                "variant": number,
                **variant,
                "inverse": "bare" if variant["damping"] == 0 else "damped",
                "max_error": run.max_error,
                "final_error": float(run.error[-1]),
                "final_drift": run.final_drift,
                "final_rotation": float(abs(run.base[-1, 2] - run.base[0, 2])),
            }
            if number == 0:
                row.update(time=run.time.tolist(), error=run.error.tolist(), drift=run.base_drift.tolist(),
                           path=run.path[:: max(1, len(run.path) // 600)].tolist())
            rows.append(row)
    data["trials"] = rows
    write(out, "tracking", data, {})
    return data

