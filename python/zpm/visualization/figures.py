"""Figures: swimmer snapshots in the world frame and displacement curves."""

from __future__ import annotations

from pathlib import Path
from typing import Any, Mapping, Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402

from ..planar.collision import CollisionWorld  # noqa: E402
from ..planar.metrics import BaseMotion, to_world  # noqa: E402
from ..planar.models import ChainModel  # noqa: E402

COLOURS = {"zpm-rrt": "tab:blue", "zpm-rrt-hop": "tab:green", "rrt": "tab:red", "tvlqr": "tab:orange"}
LABELS = {"zpm-rrt": "ZPM-RRT (exact)", "zpm-rrt-hop": "ZPM-RRT (hop)", "rrt": "RRT", "tvlqr": "iterative TVLQR"}


def chain_points(model: ChainModel, theta, base_pose) -> np.ndarray:
    """World positions of the left hand, every joint and the right hand, (n_links + 1, 2)."""
    poses = model.link_poses(theta)
    half = 0.5 * model.link_length * np.column_stack([np.cos(poses[:, 2]), np.sin(poses[:, 2])])
    points = np.vstack([poses[:1, :2] - half[:1], poses[:, :2] + half])
    return to_world(base_pose, points)


def draw_robot(ax, model: ChainModel, theta, base_pose, colour: str, alpha: float = 1.0, collides: bool = False):
    """The chain as a polyline, its base link thick, a red ring if it collides."""
    points = chain_points(model, theta, base_pose)
    ax.plot(points[:, 0], points[:, 1], "-", color=colour, lw=2, alpha=alpha, solid_capstyle="round")
    b = model.base_link
    ax.plot(points[b : b + 2, 0], points[b : b + 2, 1], "-", color="k", lw=4, alpha=alpha)
    if collides:
        centre = points.mean(axis=0)
        ax.add_patch(Circle(centre, 0.55, fill=False, ec="red", lw=1.5, ls="--"))
        ax.text(centre[0], centre[1] + 0.57, "collision", color="red", ha="center", fontsize=8)


def draw_scene(ax, obstacles, targets):
    for x, y, r in np.asarray(obstacles).reshape(-1, 3):
        ax.add_patch(Circle((x, y), r, color="0.6", zorder=0))
    targets = np.asarray(targets)
    ax.plot(targets[:, 0], targets[:, 1], "x", color="green", ms=9, mew=2, label="hand targets")


def snapshot_figure(
    scenario, executions: Mapping[str, BaseMotion], path: Path, title: str = ""
) -> list[Path]:
    """Figure 2 of the paper: start, middle (ZPM entry for ZPM-RRT) and end of each plan.

    One row per planner; the base drifts as the simulation says along the
    whole path (nothing regulated), and a frame where the drifting robot
    overlaps an obstacle is marked. Writes PNG and
    PDF; returns their paths.
    """
    model = scenario.model
    rows = list(executions)
    fig, axes = plt.subplots(len(rows), 3, figsize=(10.5, 3.6 * len(rows)), squeeze=False)
    for r, name in enumerate(rows):
        execution = executions[name]
        k = len(execution.path)
        middle = execution.zpm_entry if execution.zpm_entry > 0 else k // 2
        columns = [(0, "start"), (middle, "ZPM entry" if execution.zpm_entry > 0 else "middle"), (k - 1, "end")]
        for c, (index, label) in enumerate(columns):
            ax = axes[r, c]
            draw_scene(ax, scenario.obstacles, scenario.targets)
            base = execution.base
            ax.plot(base[: index + 1, 0], base[: index + 1, 1], "k:", lw=1, label="base path")
            drifted = CollisionWorld(model, scenario.obstacles, scenario.link_radius, scenario.joint_limits,
                                     base_pose=base[index])
            theta = execution.path[index]
            draw_robot(ax, model, theta, base[index], COLOURS.get(name, "tab:purple"),
                       collides=not drifted.is_valid(theta))
            ax.set_title(f"{LABELS.get(name, name)}: {label} (s = {execution.fraction[index]:.2f})", fontsize=9)
            ax.set_aspect("equal")
            ax.set_xlim(-0.65, 0.65)
            ax.set_ylim(-0.35, 0.75)
            ax.set_xlabel("x (body lengths)")
            ax.set_ylabel("y (body lengths)")
    axes[0, 0].legend(loc="lower left", fontsize=7)
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return _save(fig, path)


def layouts_figure(scenes: Sequence, path: Path) -> list[Path]:
    """One panel per scenario: obstacles, hand targets, the goal shape and the start U-shapes (faint)."""
    fig, axes = plt.subplots(1, len(scenes), figsize=(3.6 * len(scenes), 3.6), squeeze=False)
    for ax, scene in zip(axes[0], scenes):
        draw_scene(ax, scene.obstacles, scene.targets)
        for start in scene.starts:
            draw_robot(ax, scene.model, start, np.zeros(3), "0.75", alpha=0.6)
        draw_robot(ax, scene.model, scene.goal, np.zeros(3), "tab:blue")
        ax.set_title(f"{scene.name}: {len(scene.starts)} start shapes", fontsize=9)
        ax.set_aspect("equal")
        ax.set_xlim(-0.55, 0.55)
        ax.set_ylim(-0.1, 0.65)
        ax.set_xlabel("x (body lengths)")
    axes[0, 0].set_ylabel("y (body lengths)")
    fig.tight_layout()
    return _save(fig, path)


def displacement_figure(rows: Sequence[tuple[str, Mapping[str, np.ndarray]]], path: Path) -> list[Path]:
    """Figures 3 and 5 of the paper: Delta d and Delta psi against path fraction, mean and min-max band.

    ``rows`` holds, per row (e.g. per obstacle count), a label and for each
    method an array (trials, 2, samples) of Delta d and Delta psi at evenly
    spaced path fractions from 0 to 1.
    """
    fig, axes = plt.subplots(len(rows), 2, figsize=(9, 2.8 * len(rows)), squeeze=False)
    for r, (label, methods) in enumerate(rows):
        for order, (name, curves) in enumerate(methods.items()):
            curves = np.asarray(curves)
            if curves.size == 0:
                continue
            fractions = np.linspace(0.0, 1.0, curves.shape[-1])
            colour = COLOURS.get(name, "tab:purple")
            for c in range(2):
                ax = axes[r, c]
                # The first method listed is drawn on top, so that a curve at zero stays visible.
                ax.fill_between(fractions, curves[:, c].min(axis=0), curves[:, c].max(axis=0), color=colour, alpha=0.25,
                                zorder=2 * (len(methods) - order))
                ax.plot(fractions, curves[:, c].mean(axis=0), color=colour, lw=2, zorder=2 * (len(methods) - order) + 1,
                        label=f"{LABELS.get(name, name)} ({len(curves)} trials)")
        axes[r, 0].set_ylabel(f"{label}\nΔd (body lengths)")
        axes[r, 1].set_ylabel("Δψ (rad)")
        for ax in axes[r]:
            ax.set_xlim(0, 1)
            ax.set_ylim(bottom=0)
            ax.grid(alpha=0.3)
        axes[r, 0].legend(fontsize=8)
    for ax in axes[-1]:
        ax.set_xlabel("fraction of joint-path length")
    fig.tight_layout()
    return _save(fig, path)


def tracking_figure(task, runs: Mapping[str, Any], path: Path) -> list[Path]:
    """Figure 1 of the paper: each controller in the world frame, then tracking error and base drift."""
    model = task.model
    fig = plt.figure(figsize=(10, 7.5))
    grid = fig.add_gridspec(2, 2, height_ratios=[1.6, 1])
    for c, (name, run) in enumerate(runs.items()):
        ax = fig.add_subplot(grid[0, c])
        for outline in task.shapes:
            ax.plot(outline[:, 0], outline[:, 1], "-", color="tab:blue", lw=2, alpha=0.5)
        ax.plot(run.hand[:, 0], run.hand[:, 1], "-", color="tab:red", lw=1, label="hand (traced)")
        ax.plot(run.base[:, 0], run.base[:, 1], "k-", lw=1.5, label="base path")
        draw_robot(ax, model, run.path[-1], run.base[-1], "0.4", alpha=0.8)
        ax.set_title(f"{name}: max error {run.max_error:.1e}, base drift {run.final_drift:.1e}", fontsize=9)
        ax.set_aspect("equal")
        ax.set_xlabel("x (body lengths)")
        ax.set_ylabel("y (body lengths)")
        ax.plot([], [], "-", color="tab:blue", alpha=0.5, label="desired shapes")
        ax.legend(fontsize=7, loc="lower left")
    colours = {"kinematic": "tab:red", "dynamics-aware": "tab:blue"}
    for c, (key, label) in enumerate((("error", "hand tracking error"), ("base_drift", "base drift"))):
        ax = fig.add_subplot(grid[1, c])
        for name, run in runs.items():
            ax.semilogy(run.time, np.maximum(getattr(run, key), 1e-12), color=colours.get(name, "k"), label=name)
        ax.set_xlabel("time (s)")
        ax.set_ylabel(f"{label} (body lengths)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    return _save(fig, path)


def pareto_figure(weights: Sequence[Mapping], trials: Sequence[Mapping], planners: Mapping[str, Mapping],
                  default_weight: float, path: Path) -> list[Path]:
    """TVLQR's base-weight sweep: final base displacement against final shape error, and against arc length.

    ``weights`` holds per base weight the medians (see :func:`zpm.experiments.summary.pareto_rows`), ``trials`` every
    sweep trial (drawn faint), ``planners`` the medians of other methods on the same scene, drawn as
    reference points.
    """
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    floor = 1e-12
    for ax, key, label in ((axes[0], "shape_error", "final shape error (rad)"),
                           (axes[1], "arc_length", "arc length (rad)")):
        ax.scatter([max(t[key], floor) for t in trials], [max(t["final_displacement"], floor) for t in trials],
                   s=8, color=COLOURS["tvlqr"], alpha=0.25, lw=0)
        xs = [max(r[key], floor) for r in weights if r[key] is not None]
        ys = [max(r["final_displacement"], floor) for r in weights if r[key] is not None]
        ax.plot(xs, ys, "o-", color=COLOURS["tvlqr"], label="TVLQR, median per base weight")
        for r, x, y in zip(weights, xs, ys):
            marker = "*" if r["base_weight"] == default_weight else ""
            ax.annotate(f"w={r['base_weight']:g}{marker}", (x, y), fontsize=7, xytext=(3, 3), textcoords="offset points")
        for name, row in planners.items():
            if row.get(key) is not None and row.get("final_displacement") is not None:
                ax.plot(max(row[key], floor), max(row["final_displacement"], floor), "s", color=COLOURS.get(name, "k"),
                        label=f"{LABELS.get(name, name)}, median")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(label)
        ax.set_ylabel("final base displacement (body lengths)")
        ax.grid(alpha=0.3, which="both")
    axes[0].axvline(1e-3, color="0.5", ls="--", lw=1)
    axes[0].legend(fontsize=7)
    fig.suptitle("TVLQR base-weight sweep (* the comparison's weight; dashed: shape tolerance; zeros drawn at 1e-12)",
                 fontsize=9)
    fig.tight_layout()
    return _save(fig, path)


def scaling_figure(stats: Sequence[Mapping], path: Path) -> list[Path]:
    """The scaling study: per obstacle count, median planning time (bar to p90) and success against links.

    ``stats`` holds one row per (method, n_links, n_obstacles) cell (see
    :func:`zpm.experiments.scaling.cell_statistics`); one column of panels per obstacle
    count, one line per method; time and links on logarithmic axes, the
    time limit dashed.
    """
    obstacles = sorted({s["n_obstacles"] for s in stats})
    links = sorted({s["n_links"] for s in stats})
    methods = [m for m in COLOURS if any(s["method"] == m for s in stats)]
    fig, axes = plt.subplots(2, len(obstacles), figsize=(3.2 * len(obstacles) + 1, 6), sharex=True, sharey="row",
                             squeeze=False)
    for column, k in enumerate(obstacles):
        time_ax, success_ax = axes[0, column], axes[1, column]
        for method in methods:
            cells = sorted((s for s in stats if s["method"] == method and s["n_obstacles"] == k),
                           key=lambda s: s["n_links"])
            n = np.array([s["n_links"] for s in cells], dtype=float)
            median = np.array([s["median_time"] for s in cells])
            p90 = np.array([s["p90_time"] for s in cells])
            style = dict(color=COLOURS[method], marker="o", ms=4, lw=1.2, label=LABELS[method])
            time_ax.errorbar(n, median, yerr=[np.zeros_like(median), np.maximum(p90 - median, 0.0)], capsize=2,
                             **style)
            success_ax.plot(n, [s["success"] / s["tasks"] for s in cells], **style)
        for limit in sorted({s["time_limit"] for s in stats if s["n_obstacles"] == k}):
            time_ax.axhline(limit, color="0.5", ls="--", lw=1)
        time_ax.set_title(f"{k} obstacles", fontsize=10)
        time_ax.set_yscale("log")
        success_ax.set_ylim(-0.03, 1.03)
        success_ax.set_xlabel("links")
        for ax in (time_ax, success_ax):
            ax.set_xscale("log")
            ax.set_xticks(links, [str(n) for n in links])
            ax.minorticks_off()
            ax.grid(alpha=0.3, which="both")
    axes[0, 0].set_ylabel("planning time (s)\nmedian, bar to p90")
    axes[1, 0].set_ylabel("success (share of scenes)")
    axes[1, 0].legend(fontsize=7)
    fig.tight_layout()
    return _save(fig, path)


def _save(fig, path: Path) -> list[Path]:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    written = []
    for suffix in (".png", ".pdf"):
        target = path.with_suffix(suffix)
        fig.savefig(target, dpi=150)
        written.append(target)
    plt.close(fig)
    return written


def dof_figure(table: Sequence[Mapping], path: Path) -> list[Path]:
    """The degrees-of-freedom study: per robot kind, success, median planning time and the median
    final base rotation of the solved plans against the joint count, one line per method.

    ``table`` holds one row per (model, method, n_joints) cell (see
    :func:`zpm.experiments.dof_study.cell_table`); time and rotation on logarithmic axes.
    """
    models = sorted({c["model"] for c in table})
    joints = sorted({c["n_joints"] for c in table})
    methods = [m for m in COLOURS if any(c["method"] == m for c in table)]
    fig, axes = plt.subplots(3, len(models), figsize=(3.6 * len(models) + 1, 8), sharex=True, squeeze=False)
    for column, model in enumerate(models):
        for method in methods:
            cells = sorted((c for c in table if c["model"] == model and c["method"] == method),
                           key=lambda c: c["n_joints"])
            n = [c["n_joints"] for c in cells]
            style = dict(color=COLOURS[method], marker="o", ms=4, lw=1.2, label=LABELS[method])
            axes[0, column].plot(n, [c["success"] / c["tasks"] for c in cells], **style)
            axes[1, column].plot(n, [c["median_time"] for c in cells], **style)
            axes[2, column].plot(n, [max(c["median_final_rotation"], 1e-16) for c in cells], **style)
        axes[0, column].set_title(model, fontsize=10)
        axes[0, column].set_ylim(-0.03, 1.03)
        axes[1, column].set_yscale("log")
        axes[2, column].set_yscale("log")
        axes[2, column].set_xlabel("joints")
        axes[2, column].set_xticks(joints)
        for ax in axes[:, column]:
            ax.grid(alpha=0.3, which="both")
    axes[0, 0].set_ylabel("success (share of scenes)")
    axes[1, 0].set_ylabel("planning time (s), median")
    axes[2, 0].set_ylabel("final base rotation (rad)\nmedian of solved")
    axes[0, 0].legend(fontsize=7)
    fig.tight_layout()
    return _save(fig, path)
