"""Animated GIFs: the swimmer moving, its base drifting as simulated."""

from __future__ import annotations

from pathlib import Path
from typing import Any, Mapping

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from PIL import Image  # noqa: E402

from .._validation import as_int  # noqa: E402
from .figures import COLOURS, LABELS, chain_points, draw_scene  # noqa: E402
from ..planar.metrics import BaseMotion  # noqa: E402


def animate_plans(scenario, executions: Mapping[str, BaseMotion], path: Path, frames: int = 60, fps: int = 12) -> Path:
    """One panel per plan, side by side; the base drifting as simulated, as in the snapshots."""
    names = list(executions)
    fig, axes = plt.subplots(1, len(names), figsize=(4.2 * len(names), 4.0), squeeze=False)
    lines, traces = [], []
    for ax, name in zip(axes[0], names):
        draw_scene(ax, scenario.obstacles, scenario.targets)
        ax.set_xlim(-0.65, 0.65)
        ax.set_ylim(-0.35, 0.75)
        ax.set_aspect("equal")
        ax.set_title(LABELS.get(name, name), fontsize=10)
        lines.append(ax.plot([], [], "-", color=COLOURS.get(name, "tab:purple"), lw=2)[0])
        traces.append(ax.plot([], [], "k:", lw=1)[0])
    indices = {name: np.linspace(0, len(e.path) - 1, frames).round().astype(int) for name, e in executions.items()}

    def update(frame):
        for line, trace, name in zip(lines, traces, names):
            e, k = executions[name], indices[name][frame]
            points = chain_points(scenario.model, e.path[k], e.base[k])
            line.set_data(points[:, 0], points[:, 1])
            trace.set_data(e.base[: k + 1, 0], e.base[: k + 1, 1])
        return lines + traces

    return _save_gif(fig, update, frames, fps, path)


def animate_tracking(task, runs: Mapping[str, Any], path: Path, frames: int = 80, fps: int = 12) -> Path:
    """Both tracking controllers side by side in the world frame."""
    names = list(runs)
    fig, axes = plt.subplots(1, len(names), figsize=(4.5 * len(names), 4.2), squeeze=False)
    artists = []
    for ax, name in zip(axes[0], names):
        run = runs[name]
        for outline in task.shapes:
            ax.plot(outline[:, 0], outline[:, 1], "-", color="tab:blue", lw=2, alpha=0.4)
        everything = np.vstack([run.hand, run.base[:, :2], *task.shapes])
        low, high = everything.min(axis=0) - 0.3, everything.max(axis=0) + 0.3
        ax.set_xlim(low[0], high[0])
        ax.set_ylim(low[1], high[1])
        ax.set_aspect("equal")
        ax.set_title(name, fontsize=10)
        artists.append((ax.plot([], [], "-", color="0.4", lw=2)[0], ax.plot([], [], "r-", lw=1)[0]))
    indices = {name: np.linspace(0, len(r.path) - 1, frames).round().astype(int) for name, r in runs.items()}

    def update(frame):
        out = []
        for (chain, hand), name in zip(artists, names):
            run, k = runs[name], indices[name][frame]
            points = chain_points(task.model, run.path[k], run.base[k])
            chain.set_data(points[:, 0], points[:, 1])
            hand.set_data(run.hand[: k + 1, 0], run.hand[: k + 1, 1])
            out += [chain, hand]
        return out

    return _save_gif(fig, update, frames, fps, path)


def _save_gif(fig, update, frames: int, fps: int, path: Path) -> Path:
    """Writes ``frames`` frames of ``update`` (which returns the artists it moved) to ``path``.gif, and closes ``fig``.

    Blitted: the still parts are rendered once and each frame draws only the
    moving artists over them. Matplotlib's writers render the whole figure
    (axes, ticks, text) per frame: with them, ``zpm all`` at the test suite's
    size took 81 s, 37 s blitted.
    """
    frames = as_int(frames, "frames", minimum=1)
    moving = update(0)
    for artist in moving:
        artist.set_animated(True)
    canvas = fig.canvas
    canvas.draw()
    background = canvas.copy_from_bbox(fig.bbox)
    images = []
    for frame in range(frames):
        canvas.restore_region(background)
        for artist in update(frame):
            fig.draw_artist(artist)
        images.append(Image.frombuffer("RGBA", canvas.get_width_height(), bytes(canvas.buffer_rgba()), "raw", "RGBA", 0, 1))
    path = Path(path).with_suffix(".gif")
    images[0].save(path, save_all=True, append_images=images[1:], duration=int(1000 / fps), loop=0)
    plt.close(fig)
    return path
