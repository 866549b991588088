"""Figures of a scene's motion without a browser: PNG (or PDF, SVG) snapshots and animated GIFs, by matplotlib.

Each frame draws every triangle of the scene in one depth-sorted collection,
shaded by a light from the camera's side, with the base's frame (x red, y
green, z blue) at its pose and the last body's trace.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Sequence

import numpy as np

from .visual import Motion, SceneGeometry, bounds, motion, scene_geometry, world_vertices

STILL_FRACTIONS = (0.0, 0.5, 1.0)
"""The default snapshots: start, middle and end of the motion."""

GIF_FRAMES = 60
FPS = 12

VIEW = {True: (22.0, -50.0), False: (60.0, -75.0)}
"""matplotlib's (elevation, azimuth) in degrees for 3D (True) and planar scenes (False)."""

STILLS = (".png", ".pdf", ".svg")


def _frames(frames, suffix: str, shown: Motion) -> list[int]:
    if frames is None:
        frames = GIF_FRAMES if suffix == ".gif" else STILL_FRACTIONS
    if isinstance(frames, (int, np.integer)) and not isinstance(frames, bool):
        if not 1 <= frames <= 10_000:
            raise ValueError(f"frames must be between 1 and 10000 frames, got {frames}")
        fractions = np.linspace(0.0, 1.0, int(frames))
    else:
        try:
            fractions = np.asarray(frames, dtype=float)
        except (TypeError, ValueError):
            raise ValueError(f"frames must be a frame count or fractions in [0, 1], got {frames!r}") from None
        if fractions.ndim != 1 or len(fractions) == 0 or not np.all((fractions >= 0.0) & (fractions <= 1.0)):
            raise ValueError(f"frames must be a frame count or fractions in [0, 1], got {frames!r}")
    if suffix in STILLS and len(fractions) > 12:
        raise ValueError(f"frames: a still shows at most 12 snapshots, got {len(fractions)}")
    return [shown.frame_at(f) for f in fractions]


class _Panel:
    """One 3D axes drawing the scene at a frame."""

    def __init__(self, ax, geometry: SceneGeometry, shown: Motion, limits: tuple[np.ndarray, np.ndarray]):
        from mpl_toolkits.mplot3d.art3d import Line3DCollection, Poly3DCollection

        self.ax, self.geometry, self.motion = ax, geometry, shown
        low, high = limits
        centre, half = 0.5 * (low + high), 0.5 * max(float(np.max(high - low)), 1e-6)
        for set_limits, c in zip((ax.set_xlim, ax.set_ylim, ax.set_zlim), centre):
            set_limits(c - half, c + half)
        ax.set_box_aspect((1.0, 1.0, 1.0))
        elevation, azimuth = VIEW[geometry.spatial]
        ax.view_init(elev=elevation, azim=azimuth)
        ax.set_axis_off()
        ax.computed_zorder = False  # the base frame and trace drawn over the meshes, which hide the base otherwise
        e, a = np.deg2rad(elevation), np.deg2rad(azimuth)
        self._light = np.array([np.cos(e) * np.cos(a), np.cos(e) * np.sin(a), np.sin(e)])
        self._colours = np.vstack([np.tile(np.asarray(part.colour) / 255.0, (len(part.faces), 1))
                                   for part in geometry.parts])
        self._mesh = Poly3DCollection([], edgecolor="none", linewidth=0.0, zorder=1)
        ax.add_collection3d(self._mesh, autolim=False)
        self._axes = Line3DCollection([], colors=["#d62728", "#2ca02c", "#1f77b4"], linewidths=2.5, zorder=3)
        ax.add_collection3d(self._axes, autolim=False)
        self._trace = ax.plot([], [], [], "-", color="0.3", lw=1.0, zorder=2)[0]
        self._label = ax.text2D(0.02, 0.02, "", transform=ax.transAxes, fontsize=8)

    def draw(self, frame: int) -> None:
        poses = self.motion.body_poses[frame]
        triangles = np.concatenate([world_vertices(part, poses)[part.faces] for part in self.geometry.parts])
        normals = np.cross(triangles[:, 1] - triangles[:, 0], triangles[:, 2] - triangles[:, 0])
        lengths = np.linalg.norm(normals, axis=1)
        cosine = np.abs(normals @ self._light) / np.where(lengths > 0.0, lengths, 1.0)
        self._mesh.set_verts(triangles)
        self._mesh.set_facecolor(self._colours * (0.45 + 0.55 * cosine)[:, None])
        base = self.motion.base_poses[frame]
        size = 0.3 * self.geometry.length_scale
        self._axes.set_segments([[base[:3, 3], base[:3, 3] + size * base[:3, k]] for k in range(3)])
        tip = self.motion.body_poses[: frame + 1, -1, :3, 3]
        self._trace.set_data_3d(tip[:, 0], tip[:, 1], tip[:, 2])
        self._label.set_text(f"t = {self.motion.t[frame] - self.motion.t[0]:.3g} {self.motion.time_unit}")


def render(scene, path, file: str | os.PathLike, *, frames: int | Sequence[float] | None = None, execution=None,
           size: float = 4.0, dpi: int = 120) -> Path:
    """Draw ``scene`` moving along ``path`` (or ``execution``) into ``file``: snapshots side by side, or a GIF.

    Parameters
    ----------
    scene : scenario, world or robot
        As for :func:`zpm.view`.
    path : array_like (k, n), zpm.PlanResult or zpm.Trajectory, or None
        The motion; the base moves as integrated along it. None with ``execution``.
    file : path
        Ends in ``.png``, ``.pdf`` or ``.svg`` (snapshots side by side) or ``.gif`` (an animation).
    frames : int or sequence of float, optional
        A frame count spread evenly over the motion, or fractions of its duration in [0, 1]
        (default: start, middle and end for snapshots, 60 frames for a GIF at 12 per second).
    execution : zpm.Execution, optional
        A simulated execution to draw instead of ``path``: the base as MuJoCo moved it.
    size : float
        Each panel's width and height (inches).
    dpi : int
        Pixels per inch.

    Returns
    -------
    pathlib.Path
        The file written.

    Raises
    ------
    ValueError
        For a scene that is not one, a path of another joint count, both or neither of path and
        execution, frames that are not a count or fractions, or another file type.
    """
    try:
        import matplotlib
    except ImportError:
        raise ImportError("zpm.render needs matplotlib (pip install 'zpm[viz]')") from None
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    file = Path(file)
    suffix = file.suffix.lower()
    if suffix not in STILLS + (".gif",):
        raise ValueError(f"file must end in .png, .pdf, .svg or .gif, got {file.name!r}")
    if path is None and execution is None:
        raise ValueError("path: give a path (or an execution) to render")
    if not (np.isfinite(size) and 0.5 <= size <= 50.0):
        raise ValueError(f"size must be between 0.5 and 50 inches, got {size}")
    if not (isinstance(dpi, (int, np.integer)) and 10 <= dpi <= 1200):
        raise ValueError(f"dpi must be an integer between 10 and 1200, got {dpi!r}")
    geometry = scene_geometry(scene)
    shown = motion(geometry, path, execution)
    indices = _frames(frames, suffix, shown)
    limits = bounds(geometry, shown)
    file.parent.mkdir(parents=True, exist_ok=True)
    if suffix == ".gif":
        from PIL import Image

        fig = plt.figure(figsize=(size, size), dpi=dpi)
        panel = _Panel(fig.add_axes((0.0, 0.0, 1.0, 1.0), projection="3d"), geometry, shown, limits)
        images = []
        for index in indices:  # the whole figure each frame: everything drawn moves, and 3D artists need projecting
            panel.draw(index)
            fig.canvas.draw()
            images.append(Image.fromarray(np.asarray(fig.canvas.buffer_rgba())[..., :3].copy()))  # type: ignore[attr-defined]  # Agg
        plt.close(fig)
        images[0].save(file, save_all=True, append_images=images[1:], duration=int(1000 / FPS), loop=0)
        return file
    fig = plt.figure(figsize=(size * len(indices), size))
    for k, index in enumerate(indices):
        panel = _Panel(fig.add_axes((k / len(indices), 0.0, 1.0 / len(indices), 1.0), projection="3d"),
                       geometry, shown, limits)
        panel.draw(index)
    fig.savefig(file, dpi=dpi)
    plt.close(fig)
    return file
