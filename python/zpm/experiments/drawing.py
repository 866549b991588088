"""Every figure and animation of the experiments, drawn from their results files alone."""

from __future__ import annotations

from pathlib import Path
from types import SimpleNamespace

import numpy as np

from .. import scenarios
from .paper import CURVE_SAMPLES, METHODS
from ..manifold.robot import MEASURING_STEP
from ..planar.metrics import BaseMotion, base_motion, to_world
from .results import load, load_paths, path_key
from .summary import pareto_rows, planning_rows, write_summary
from .tracking import paper_task


def _curves(trials: list[dict], method: str) -> np.ndarray:
    rows = [t for t in trials if t["method"] == method and t["success"]]
    return np.array([[t["curve_displacement"], t["curve_rotation"]] for t in rows]).reshape(-1, 2, CURVE_SAMPLES)


def _first_seed(scene, data: dict, paths: dict, methods, group=None) -> dict[str, BaseMotion]:
    """The first seed's trial of each of ``methods`` (in ``group``) that returned a path, re-simulated."""
    seed = data["parameters"]["seed"]
    found = {}
    for method in methods:
        key = path_key(method, group, seed)
        if key in paths:
            row = next(t for t in data["trials"]
                       if t["method"] == method and t["seed"] == seed and t.get("obstacles") == group)
            found[method] = base_motion(scene.model, paths[key], row.get("zpm_entry", 0), base_pose=scene.base_pose)
    return found


def draw(out: Path) -> list[Path]:
    """Every figure and animation from the results files in ``out`` (those present), and ``summary.md``."""
    from ..visualization.animation import animate_plans, animate_tracking
    from ..visualization.figures import displacement_figure, pareto_figure, snapshot_figure, tracking_figure

    written: list[Path] = []
    data = load(out, "tracking")
    if data is not None:
        task = paper_task(curl=data["trials"][0]["curl"])
        runs = {}
        for row in (t for t in data["trials"] if t["variant"] == 0):
            path = np.array(row["path"])
            base = task.model.integrate_base(path, max_step=MEASURING_STEP)
            hand = np.array([to_world(g, task.model.hand_positions(t)[task.hand][None, :])[0] for g, t in zip(base, path)])
            runs[row["method"]] = SimpleNamespace(path=path, base=base, hand=hand, time=np.array(row["time"]),
                                                  error=np.array(row["error"]), base_drift=np.array(row["drift"]),
                                                  max_error=row["max_error"], final_drift=row["final_drift"])
        written += tracking_figure(task, runs, out / "fig1_tracking")
        written.append(animate_tracking(task, runs, out / "tracking"))

    data = load(out, "emplacement")
    if data is not None:
        paths = load_paths(out, "emplacement")
        layouts = data["parameters"]["obstacles"]
        rows = [(f"{k} obstacle{'s' if k != 1 else ''}",
                 {m: _curves([t for t in data["trials"] if t["obstacles"] == k], m) for m in METHODS})
                for k in layouts]
        written += displacement_figure(rows, out / "fig3_emplacement_displacement")
        k = max(layouts)
        scene = scenarios.emplacement(k)
        shown = _first_seed(scene, data, paths, ("rrt", "zpm-rrt-hop", "zpm-rrt"), group=k)
        if shown:
            written += snapshot_figure(scene, shown, out / "fig2_emplacement_snapshots",
                                       title=f"{scene.name}, seed {data['parameters']['seed']}")
            written.append(animate_plans(scene, shown, out / f"emplacement_{k}"))

    data = load(out, "tvlqr")
    if data is not None:
        paths = load_paths(out, "tvlqr")
        scene = scenarios.obstacle_free()
        methods = ("zpm-rrt", "zpm-rrt-hop", "tvlqr")
        written += displacement_figure([("no obstacles", {m: _curves(data["trials"], m) for m in methods})],
                                       out / "fig5_tvlqr_displacement")
        shown = _first_seed(scene, data, paths, ("tvlqr", "zpm-rrt-hop", "zpm-rrt"))
        if shown:
            written += snapshot_figure(scene, shown, out / "fig4_tvlqr_snapshots",
                                       title=f"obstacle-free, seed {data['parameters']['seed']}")
            written.append(animate_plans(scene, shown, out / "tvlqr"))
        if data.get("pareto"):
            planners = {r["method"]: r for r in planning_rows("tvlqr", data) if r["method"] != "tvlqr"}
            written += pareto_figure(pareto_rows(data), data["pareto"], planners, data["parameters"]["base_weight"],
                                     out / "fig6_tvlqr_pareto")
    summary = write_summary(out)
    return written + ([summary] if summary else [])
