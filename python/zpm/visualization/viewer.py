"""An interactive 3D view of a scene in the browser, playing a path or an execution (viser).

Needs ``viser`` (``pip install 'zpm[viewer]'``). Viser because it is
maintained on PyPI, serves the page from its own wheel (no network or Node at
run time) and puts the play controls in the same page as GUI widgets.
"""

from __future__ import annotations

import socket
import threading
import time

import numpy as np

from .._validation import as_int
from .visual import Motion, SceneGeometry, bounds, motion, rotation_quaternion, scene_geometry

FPS = 30.0
"""Playback frame rate (Hz)."""

CAMERA_DIRECTION = {True: (1.0, -1.2, 0.8), False: (0.35, -1.0, 1.6)}
"""From where the camera looks at the scene's centre at first, 3D (True) and planar scenes (False)."""


def _viser():
    try:
        import viser
    except ImportError:
        raise ImportError("zpm.view needs viser (pip install 'zpm[viewer]')") from None
    return viser


def _free_port(host: str) -> int:
    with socket.socket() as probe:
        probe.bind((host, 0))
        return probe.getsockname()[1]


class Viewer:
    """A running view: the page at :attr:`url`, its motion, and play controls that the page shares.

    Made by :func:`view`; a context manager that closes the server on exit.

    Attributes
    ----------
    url : str
        Where a browser shows the view.
    motion : zpm.visualization.visual.Motion
        What it plays: frame times, joint angles and body poses.
    camera : dict
        The camera the page opens with: ``position``, ``look_at`` (world), ``up`` and the vertical ``fov`` (rad).
    """

    def __init__(self, geometry: SceneGeometry, shown: Motion, host: str, port: int):
        viser = _viser()
        self.motion = shown
        self._server = viser.ViserServer(host=host, port=port, verbose=False)
        self.url = f"http://{host}:{self._server.get_port()}"
        self._lock = threading.Lock()
        self._playing = False
        self._frame = 0
        self._closed = threading.Event()
        scene, gui = self._server.scene, self._server.gui
        scene.set_up_direction("+z")
        self._bodies = [scene.add_frame(f"/robot/body_{i}", show_axes=False)
                        for i in range(shown.body_poses.shape[1])]
        for part in geometry.parts:
            name = f"/world/{part.name}" if part.body < 0 else f"/robot/body_{part.body}/{part.name}"
            scene.add_mesh_simple(name, part.vertices, part.faces, color=part.colour, side="double")
        size = 0.2 * geometry.length_scale
        scene.add_frame(f"/robot/body_{shown.base}/base_frame", axes_length=size, axes_radius=0.04 * size)
        tip = shown.body_poses[:, -1, :3, 3]
        if len(tip) > 1:
            scene.add_spline_catmull_rom("/trace", points=tip, color=(120, 120, 120), thickness=2.0,
                                         thickness_units="screen")
        self.camera = self._fit_camera(geometry, shown)
        for key in ("position", "look_at", "up", "fov"):
            setattr(self._server.initial_camera, key, self.camera[key])
        duration = float(shown.t[-1] - shown.t[0])
        self._play = gui.add_button("Play")
        self._pause = gui.add_button("Pause")
        self._slider = gui.add_slider(f"time ({shown.time_unit})", 0.0, max(duration, 1e-9),
                                      step=max(duration, 1e-9) / 1000.0, initial_value=0.0)
        self._play.on_click(lambda _: self.play())
        self._pause.on_click(lambda _: self.pause())
        self._slider.on_update(lambda _: self._seek_from_slider())
        self._show(0)
        self._thread = threading.Thread(target=self._run, name="zpm-viewer", daemon=True)
        self._thread.start()

    @staticmethod
    def _fit_camera(geometry: SceneGeometry, shown: Motion) -> dict:
        low, high = bounds(geometry, shown)
        centre, radius = 0.5 * (low + high), 0.5 * float(np.linalg.norm(high - low))
        fov = np.deg2rad(50.0)
        direction = np.asarray(CAMERA_DIRECTION[geometry.spatial])
        distance = 1.15 * max(radius, 1e-3) / np.sin(0.5 * fov)
        return {"position": centre + distance * direction / np.linalg.norm(direction), "look_at": centre,
                "up": np.array([0.0, 0.0, 1.0]), "fov": float(fov)}

    @property
    def n_frames(self) -> int:
        return len(self.motion.t)

    @property
    def frame(self) -> int:
        """The frame shown (0 to ``n_frames - 1``); setting it moves the slider and the scene."""
        return self._frame

    @frame.setter
    def frame(self, value: int) -> None:
        self._show(as_int(value, "frame", minimum=0, maximum=self.n_frames - 1))

    @property
    def playing(self) -> bool:
        return self._playing

    def play(self) -> None:
        """Play from the frame shown, looping; the page's Play button does the same."""
        self._playing = True

    def pause(self) -> None:
        self._playing = False

    def close(self) -> None:
        """Stop playing and shut the server down; the page loses its connection."""
        if not self._closed.is_set():
            self._closed.set()
            self._thread.join()
            self._server.stop()

    def __enter__(self) -> "Viewer":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def __repr__(self) -> str:
        return f"Viewer({self.url!r}, {self.n_frames} frames)"

    def _seek_from_slider(self) -> None:
        t = self.motion.t[0] + float(self._slider.value)
        frame = int(np.argmin(np.abs(self.motion.t - t)))
        if frame != self._frame:
            self._show(frame, move_slider=False)

    def _show(self, frame: int, move_slider: bool = True) -> None:
        with self._lock:
            self._frame = frame
            poses = self.motion.body_poses[frame]
            with self._server.atomic():
                for handle, pose in zip(self._bodies, poses):
                    handle.position, handle.wxyz = pose[:3, 3], rotation_quaternion(pose[:3, :3])
                if move_slider:
                    self._slider.value = float(self.motion.t[frame] - self.motion.t[0])
            self._server.flush()

    def _run(self) -> None:
        """Advance through the frames in real time while playing (paths at 1 rad/s), looping at the end."""
        started, origin = time.monotonic(), self.motion.t[self._frame]
        was_playing = False
        while not self._closed.wait(1.0 / FPS):
            if not self._playing:
                was_playing = False
                continue
            if not was_playing:
                started, origin, was_playing = time.monotonic(), self.motion.t[self._frame], True
            t = origin + time.monotonic() - started
            if t > self.motion.t[-1]:
                started, origin, t = time.monotonic(), self.motion.t[0], self.motion.t[0]
            frame = int(np.searchsorted(self.motion.t, t, side="right") - 1)
            if frame != self._frame:
                self._show(max(frame, 0))


def view(scene, path=None, *, execution=None, port: int | None = None, host: str = "127.0.0.1") -> Viewer:
    """Show ``scene`` in the browser, playing ``path`` or ``execution``, with play, pause and a time slider.

    Parameters
    ----------
    scene : scenario, world or robot
        A planar or 3D scenario (:mod:`zpm.scenarios`), a :class:`~zpm.CollisionWorld` or
        :class:`~zpm.SpatialCollisionWorld`, or a robot alone. 3D robots show their collision
        geometry, planar chains their links extruded along z.
    path : array_like (k, n), zpm.PlanResult or zpm.Trajectory, optional
        Shapes to play, linear between rows (a path plays at 1 rad/s of joint-space arc length, a
        trajectory in its own time); the base moves as integrated along them. Default: the scene at
        rest in its goal shape (zero for a robot alone).
    execution : zpm.Execution, optional
        A simulated execution (:func:`zpm.simulate`) to play instead: the base moves as MuJoCo moved it.
    port : int, optional
        The server's port (default: a free one). If it is taken, viser serves on the next free one:
        :attr:`Viewer.url` says where.
    host : str
        The address it listens on (default loopback only).

    Returns
    -------
    Viewer
        With the page's :attr:`~Viewer.url`; :meth:`~Viewer.close` stops it.

    Raises
    ------
    ValueError
        For a scene that is none of those, a path of another joint count, both path and execution,
        or a port outside 1 to 65535.
    """
    geometry = scene_geometry(scene)
    shown = motion(geometry, path, execution)
    port = _free_port(host) if port is None else as_int(port, "port", minimum=1, maximum=65535)
    return Viewer(geometry, shown, host, port)
