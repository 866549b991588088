"""The paper's experiments: tracking (Fig. 1), emplacement trials (Figs. 2-3), TVLQR (Figs. 4-5).

Each ``run_*`` function runs an experiment, writes its results as data into
``out`` (JSON with every parameter, the seeds, versions and per-trial rows;
CSV of the rows), and returns them; :func:`draw` makes the figures and
animations from those files alone, so ``zpm figures`` can redraw without
re-running. :func:`write_summary` collects ``summary.md``.
"""

from __future__ import annotations

import csv
import dataclasses
import io
import json
import sys
from types import SimpleNamespace
from concurrent.futures import ThreadPoolExecutor, as_completed
from pathlib import Path
from typing import Callable

import numpy as np

from . import __version__, scenarios
from ._io import write_json, write_text
from ._revision import git_revision
from .metrics import Execution, execute, hand_error, resample
from .planning import plan
from .tracking import CONTROLLERS, paper_task, track
from .tvlqr import Tvlqr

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
    progress bar on a terminal."""
    results = [None] * len(items)
    show = sys.stderr.isatty()
    with ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:
        futures = {pool.submit(work, item): i for i, item in enumerate(items)}
        for done, future in enumerate(as_completed(futures), start=1):
            results[futures[future]] = future.result()
            if show:
                bar = "#" * (30 * done // len(items))
                print(f"\r{label:12} [{bar:30}] {done}/{len(items)}", end="", file=sys.stderr, flush=True)
    if show:
        print(file=sys.stderr)
    return results


def metadata(experiment: str, **parameters) -> dict:
    return {
        "experiment": experiment,
        "zpm_version": __version__,
        "git_revision": git_revision(),
        "numpy_version": np.__version__,
        "parameters": parameters,
        "complete": True,
    }


def begin(out: Path, data: dict) -> dict:
    """Mark ``out/<experiment>.json`` incomplete until the run writes its results.

    A run that crashes or is interrupted leaves this marker, not a stale or
    truncated file, so ``zpm figures`` refuses it instead of drawing old data.
    """
    write_json(out / f"{data['experiment']}.json", {**data, "complete": False, "trials": []})
    return data


def trial_row(scenario, method: str, seed: int, solved: bool, execution: Execution | None, **extra) -> dict:
    """One trial as data: what happened, how the base moved, and the curves."""
    row = {"method": method, "seed": seed, "solved": solved, **extra}
    if execution is None:
        return row
    after_d, after_psi = execution.drift_after_entry
    final_d, final_psi = execution.final_drift
    fractions = np.linspace(0.0, 1.0, CURVE_SAMPLES)
    d, psi = resample(execution, fractions)
    row.update(
        zpm_entry=execution.zpm_entry,
        path_length=float(np.linalg.norm(np.diff(execution.path, axis=0), axis=1).sum()),
        drift_after_entry=after_d,
        rotation_after_entry=after_psi,
        final_drift=final_d,
        final_rotation=final_psi,
        hand_error=hand_error(scenario.model, execution, scenario.targets),
        curve_displacement=d.tolist(),
        curve_rotation=psi.tolist(),
    )
    return row


def write_rows(out: Path, name: str, data: dict) -> list[Path]:
    """``name``.json with everything, ``name``.csv with the scalar per-trial columns."""
    paths = [write_json(out / f"{name}.json", data)]
    rows = data["trials"]
    columns = [k for k in rows[0] if not isinstance(rows[0][k], (list, dict))] if rows else []
    for row in rows:
        columns += [k for k in row if k not in columns and not isinstance(row[k], (list, dict))]
    text = io.StringIO()
    writer = csv.DictWriter(text, fieldnames=columns, extrasaction="ignore")
    writer.writeheader()
    writer.writerows(rows)
    paths.append(write_text(out / f"{name}.csv", text.getvalue()))
    return paths


# --- emplacement (Figs. 2 and 3) -------------------------------------------------------------


def run_emplacement(out: Path, obstacles=(1, 2, 3), trials: int = 30, seed: int = 0, time_limit: float = 10.0,
                    attempts: int = 5, jobs: int = 1) -> dict:
    """Every method of :data:`METHODS`, ``trials`` seeds from ``seed``, on each obstacle layout."""
    data = begin(out, metadata("emplacement", obstacles=list(obstacles), trials=trials, seed=seed,
                               time_limit=time_limit, attempts=attempts, methods=METHODS))
    jobs_list = [(k, method, s) for k in obstacles for method in METHODS for s in range(seed, seed + trials)]
    scenes = {k: scenarios.emplacement(k) for k in obstacles}

    def work(job):
        k, method, s = job
        scene = scenes[k]
        result = plan(scene, seed=s, time_limit=time_limit, attempts=attempts, **METHODS[method])
        execution = execute(scene.model, result.path, result.zpm_entry) if result.solved else None
        row = trial_row(scene, method, s, result.solved, execution, obstacles=k, scene=scene.name,
                        planning_time=result.planning_time, attempts=result.attempts, tree_size=result.tree_size,
                        start_index=result.start_index, message=result.message, exact=result.exact,
                        smoothing_reduction=result.smoothing_reduction)
        if result.solved and s == seed:
            row["path"] = result.path.tolist()  # the snapshot and animation trial
        return row

    data["trials"] = progress(jobs_list, "emplacement", work, jobs)
    write_rows(out, "emplacement", data)
    return data


# --- TVLQR comparison (Figs. 4 and 5) --------------------------------------------------------


def run_tvlqr(out: Path, trials: int = 30, seed: int = 0, time_limit: float = 10.0, attempts: int = 5,
              iterations: int = 20, samples: int = 50, jobs: int = 1) -> dict:
    """Obstacle-free: iterative TVLQR and ZPM-RRT (exact and hop) from the same random U-shape, per seed."""
    data = begin(out, metadata("tvlqr", trials=trials, seed=seed, time_limit=time_limit, attempts=attempts,
                               iterations=iterations, samples=samples, Q="diag(I_3, 0)", Q_f="diag(I_3, I_n)",
                               R="1e-2 I"))
    scene = scenarios.obstacle_free()

    def work(s):
        index = int(np.random.default_rng(s).integers(len(scene.starts)))
        start = scene.starts[index]
        solution = Tvlqr(scene.model, start, scene.goal, samples=samples).solve(iterations)
        rows = [trial_row(scene, "tvlqr", s, True, execute(scene.model, solution.path), start_index=index,
                          costs=solution.costs, shape_error=float(np.abs(solution.path[-1] - scene.goal).max()))]
        if s == seed:
            rows[0]["path"] = solution.path.tolist()
        single = dataclasses.replace(scene, starts=scene.starts[index : index + 1])
        for method in ("zpm-rrt", "zpm-rrt-hop"):
            result = plan(single, seed=s, time_limit=time_limit, attempts=attempts, **METHODS[method])
            execution = execute(scene.model, result.path, result.zpm_entry) if result.solved else None
            rows.append(trial_row(scene, method, s, result.solved, execution, start_index=index,
                                  planning_time=result.planning_time, attempts=result.attempts,
                                  message=result.message, exact=result.exact))
            if result.solved and s == seed:
                rows[-1]["path"] = result.path.tolist()
        return rows

    data["trials"] = [row for pair in progress(list(range(seed, seed + trials)), "tvlqr", work, jobs) for row in pair]
    write_rows(out, "tvlqr", data)
    return data


# --- tracking (Fig. 1) -----------------------------------------------------------------------


def run_tracking(out: Path, max_joint_step: float = 5e-3) -> dict:
    """Both controllers on the paper's tracking task."""
    data = begin(out, metadata("tracking", max_joint_step=max_joint_step, hand="right", speed=0.05,
                               shapes=["square", "triangle", "circle"]))
    task = paper_task()
    rows = []
    for controller in CONTROLLERS:
        run = track(task, controller, max_joint_step=max_joint_step)
        rows.append({
            "method": controller,
            "seed": None,
            "solved": True,
            "max_error": run.max_error,
            "final_error": float(run.error[-1]),
            "final_drift": run.final_drift,
            "final_rotation": float(abs(run.base[-1, 2] - run.base[0, 2])),
            "time": run.time.tolist(),
            "error": run.error.tolist(),
            "drift": run.base_drift.tolist(),
            "path": run.path[:: max(1, len(run.path) // 600)].tolist(),
        })
    data["trials"] = rows
    write_rows(out, "tracking", data)
    return data


# --- summary and figures ---------------------------------------------------------------------


def load(out: Path, name: str) -> dict | None:
    path = out / f"{name}.json"
    if not path.exists():
        return None
    try:
        data = json.loads(path.read_text())
    except json.JSONDecodeError as error:
        raise ValueError(f"{path} is not valid JSON ({error}); re-run the experiment") from error
    if not data.get("complete"):
        raise ValueError(f"{path} is marked incomplete; re-run the experiment")
    return data


def _median(values) -> float | None:
    values = [v for v in values if v is not None]
    return float(np.median(values)) if values else None


def summary_rows(name: str, data: dict) -> list[dict]:
    rows = []
    methods = sorted({t["method"] for t in data["trials"]}, key=lambda m: (not m.startswith("zpm-rrt"), m))
    groups = sorted({t.get("obstacles") for t in data["trials"]}, key=lambda g: (g is None, g))
    for group in groups:
        for method in methods:
            trials = [t for t in data["trials"] if t["method"] == method and t.get("obstacles") == group]
            if not trials:
                continue
            solved = [t for t in trials if t["solved"]]
            label = name if group is None else f"{name}, {group} obstacle{'s' if group != 1 else ''}"
            rows.append({
                "experiment": label,
                "method": method,
                "success": f"{len(solved)}/{len(trials)}",
                "planning_time": _median(t.get("planning_time") for t in trials),
                "drift_after_entry": _median(t.get("drift_after_entry") for t in solved),
                "final_drift": _median(t.get("final_drift") for t in solved),
                "hand_error": _median(t.get("hand_error", t.get("max_error")) for t in solved),
            })
    return rows


def write_summary(out: Path) -> Path | None:
    """``summary.md``: per experiment and method, success, medians of time, drift and hand error."""
    rows = []
    for name in ("tracking", "emplacement", "tvlqr"):
        data = load(out, name)
        if data is not None:
            rows += summary_rows(name, data)
    if not rows:
        return None

    def cell(value, unit=""):
        return "-" if value is None else f"{value:.2g}{unit}"

    lines = [
        "| experiment | method | success | median planning time | median drift after ZPM entry | median final drift | median hand error |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(f"| {r['experiment']} | {r['method']} | {r['success']} | {cell(r['planning_time'], ' s')} | "
                     f"{cell(r['drift_after_entry'])} | {cell(r['final_drift'])} | {cell(r['hand_error'])} |")
    lines.append("")
    lines.append("Drift and hand error in body lengths, world frame; hand error with the base regulated back at "
                 "ZPM entry (for tracking: the largest tracking error). Planning time summed over attempts.")
    return write_text(out / "summary.md", "\n".join(lines) + "\n")


def one_line(name: str, data: dict) -> str:
    """The closing line of an experiment: success and median final drift per group and method."""
    parts = [f"{r['experiment']} {r['method']} {r['success']}, median final drift "
             + ("-" if r["final_drift"] is None else f"{r['final_drift']:.1e}") for r in summary_rows(name, data)]
    return "; ".join(parts)


def _curves(trials: list[dict], method: str) -> np.ndarray:
    rows = [t for t in trials if t["method"] == method and t["solved"]]
    return np.array([[t["curve_displacement"], t["curve_rotation"]] for t in rows]).reshape(-1, 2, CURVE_SAMPLES)


def _recorded(scene, trials: list[dict], methods) -> dict[str, Execution]:
    """The trials that carry their path (the first seed's), re-simulated."""
    out = {}
    for method in methods:
        for t in trials:
            if t["method"] == method and "path" in t:
                out[method] = execute(scene.model, np.array(t["path"]), t.get("zpm_entry", 0))
                break
    return out


def draw(out: Path) -> list[Path]:
    """Every figure and animation from the results files in ``out`` (those present)."""
    from .animation import animate_plans, animate_tracking
    from .figures import displacement_figure, snapshot_figure, tracking_figure
    from .integration import integrate_base
    from .metrics import to_world

    written: list[Path] = []
    data = load(out, "tracking")
    if data is not None:
        task = paper_task()
        runs = {}
        for row in data["trials"]:
            path = np.array(row["path"])
            base = integrate_base(task.model, path, max_step=1e-3)
            hand = np.array([to_world(g, task.model.hand_positions(t)[task.hand][None, :])[0] for g, t in zip(base, path)])
            runs[row["method"]] = SimpleNamespace(path=path, base=base, hand=hand, time=np.array(row["time"]),
                                                  error=np.array(row["error"]), base_drift=np.array(row["drift"]),
                                                  max_error=row["max_error"], final_drift=row["final_drift"])
        written += tracking_figure(task, runs, out / "fig1_tracking")
        written.append(animate_tracking(task, runs, out / "tracking"))

    data = load(out, "emplacement")
    if data is not None:
        layouts = data["parameters"]["obstacles"]
        rows = [(f"{k} obstacle{'s' if k != 1 else ''}",
                 {m: _curves([t for t in data["trials"] if t["obstacles"] == k], m) for m in METHODS})
                for k in layouts]
        written += displacement_figure(rows, out / "fig3_emplacement_displacement")
        k = max(layouts)
        scene = scenarios.emplacement(k)
        shown = _recorded(scene, [t for t in data["trials"] if t["obstacles"] == k], ("rrt", "zpm-rrt-hop", "zpm-rrt"))
        if shown:
            written += snapshot_figure(scene, shown, out / "fig2_emplacement_snapshots",
                                       title=f"{scene.name}, seed {data['parameters']['seed']}")
            written.append(animate_plans(scene, shown, out / f"emplacement_{k}"))

    data = load(out, "tvlqr")
    if data is not None:
        scene = scenarios.obstacle_free()
        methods = ("zpm-rrt", "zpm-rrt-hop", "tvlqr")
        written += displacement_figure([("no obstacles", {m: _curves(data["trials"], m) for m in methods})],
                                       out / "fig5_tvlqr_displacement")
        shown = _recorded(scene, data["trials"], ("tvlqr", "zpm-rrt-hop", "zpm-rrt"))
        if shown:
            written += snapshot_figure(scene, shown, out / "fig4_tvlqr_snapshots",
                                       title=f"obstacle-free, seed {data['parameters']['seed']}")
            written.append(animate_plans(scene, shown, out / "tvlqr"))
    summary = write_summary(out)
    return written + ([summary] if summary else [])
