"""zpm.view and zpm.render: the robot is drawn where its kinematics put it, and it moves.

The expected pixels come from the robot's bodies posed by zpm's kinematics and integrated base, projected
by a pinhole camera written here (the viewer's camera: position, look-at point, up, vertical field of view)
or by the same matplotlib axes the renderer draws in; the pictures come from headless Chromium showing
viser's page, and from the PNG the renderer wrote.
"""

import json
import time

import numpy as np
import pytest
from PIL import Image

import zpm
from zpm import scenarios
from zpm.visualization.rendering import _Panel
from zpm.visualization.visual import bounds, motion, scene_geometry

from chromium import Chromium

WIDTH, HEIGHT = 800, 600


@pytest.fixture(scope="module")
def satellite():
    scene = scenarios.satellite_arm()
    return scene, np.array([scene.starts[0], scene.goal])


def robot_points(scene, path, frame_end: bool) -> np.ndarray:
    """World vertices of the satellite's shapes at the path's start or end, by the robot's own kinematics."""
    robot = scene.model
    q = path[-1] if frame_end else path[0]
    base = zpm.integrate_base(robot, path)[-1] if frame_end else np.eye(4)
    poses = base @ robot.body_poses(q)
    points = []
    for shape in robot.collision_shapes:
        if str(shape.kind).endswith("mesh"):
            g = poses[shape.body] @ np.asarray(shape.placement)
            points.append(np.asarray(shape.vertices) @ g[:3, :3].T + g[:3, 3])
    return np.vstack(points)


def pinhole(camera: dict, points: np.ndarray) -> np.ndarray:
    """Pixel (column, row) of world points seen by the camera in a WIDTH x HEIGHT window."""
    forward = camera["look_at"] - camera["position"]
    forward /= np.linalg.norm(forward)
    right = np.cross(forward, camera["up"])
    right /= np.linalg.norm(right)
    up = np.cross(right, forward)
    relative = points - camera["position"]
    depth = relative @ forward
    scale = 1.0 / np.tan(0.5 * camera["fov"])
    x = scale * (relative @ right) / depth / (WIDTH / HEIGHT)
    y = scale * (relative @ up) / depth
    return np.column_stack([(x + 1.0) * 0.5 * WIDTH, (1.0 - y) * 0.5 * HEIGHT])


def drawn(image: np.ndarray, background: np.ndarray, pixels: np.ndarray) -> float:
    """Fraction of the pixels whose 3 x 3 neighbourhood holds a colour clearly not the background's."""
    image = image.astype(int)
    hits = 0
    for column, row in pixels.round().astype(int):
        patch = image[max(row - 1, 0): row + 2, max(column - 1, 0): column + 2]
        hits += bool((np.abs(patch - background).sum(axis=-1) > 60).any())
    return hits / len(pixels)


def screenshot_until(browser: Chromium, ready, timeout: float = 90.0) -> np.ndarray:
    """Screenshots until ``ready(image)`` (WebGL on the CPU takes seconds to show a scene); the last one."""
    deadline = time.monotonic() + timeout
    while True:
        image = browser.screenshot()
        if ready(image) or time.monotonic() > deadline:
            return image
        time.sleep(0.5)


def test_viewer_shows_the_robot_where_it_is_and_moves_it(satellite):
    scene, path = satellite
    inside = lambda p: p[(p[:, 0] > 2) & (p[:, 0] < WIDTH - 3) & (p[:, 1] > 2) & (p[:, 1] < HEIGHT - 3)]
    rng = np.random.default_rng(0)
    with zpm.view(scene, path) as viewer, Chromium(WIDTH, HEIGHT) as browser:
        assert viewer.url.startswith("http://127.0.0.1:")
        start = inside(pinhole(viewer.camera, robot_points(scene, path, False)))
        end = inside(pinhole(viewer.camera, robot_points(scene, path, True)))
        assert len(start) > 100 and len(end) > 100, "the fitted camera must see the robot"
        sample = start[rng.choice(len(start), 300)]
        browser.open(viewer.url)
        first = screenshot_until(browser, lambda image: drawn(image, np.array([255, 255, 255]), sample) > 0.9)
        background = np.median(first.reshape(-1, 3), axis=0)
        assert drawn(first, background, sample) > 0.9
        # The pixels where the robot is not, at the start, are background over most of the window.
        assert (np.abs(first.astype(int) - background).sum(axis=-1) < 30).mean() > 0.5
        viewer.frame = viewer.n_frames - 1
        moved = end[rng.choice(len(end), 300)]
        last = screenshot_until(browser, lambda image: not np.array_equal(image, first) and
                                drawn(image, background, moved) > 0.9)
        assert drawn(last, background, moved) > 0.9
        region = np.vstack([start, end]).round().astype(int)
        changed = np.abs(last.astype(int) - first.astype(int)).sum(axis=-1)[region[:, 1], region[:, 0]] > 60
        assert changed.mean() > 0.05, "the arm must have moved in the picture"


def test_viewer_shows_a_planar_chain_extruded():
    scene = scenarios.emplacement(3)
    with zpm.view(scene, np.array([scene.starts[0], scene.goal])) as viewer, Chromium(WIDTH, HEIGHT) as browser:
        geometry = scene_geometry(scene)
        shown = motion(geometry, np.array([scene.starts[0], scene.goal]))
        links = shown.body_poses[0, :, :3, 3]  # link centres at the start, in the z = 0 plane
        assert np.allclose(links[:, 2], 0.0)
        pixels = pinhole(viewer.camera, links)
        browser.open(viewer.url)
        image = screenshot_until(browser, lambda image: drawn(image, np.array([255, 255, 255]), pixels) == 1.0)
        assert drawn(image, np.array([255, 255, 255]), pixels) == 1.0


def test_viewer_plays_and_closes(satellite):
    scene, path = satellite
    viewer = zpm.view(scene, path)
    try:
        assert viewer.frame == 0 and not viewer.playing
        viewer.play()
        deadline = time.monotonic() + 10.0
        while viewer.frame == 0 and time.monotonic() < deadline:
            time.sleep(0.05)
        assert viewer.frame > 0, "playing must advance the frames"
        viewer.pause()
        held = viewer.frame
        time.sleep(0.3)
        assert viewer.frame == held
    finally:
        viewer.close()
    with pytest.raises(OSError):
        import urllib.request

        urllib.request.urlopen(viewer.url, timeout=2)


def test_render_draws_the_robot_where_it_is(tmp_path, satellite):
    scene, path = satellite
    file = zpm.render(scene, path, tmp_path / "satellite.png", frames=(0.0, 1.0), size=4.0, dpi=100)
    image = np.asarray(Image.open(file).convert("RGB"))
    assert image.shape == (400, 800, 3)
    # The renderer's own axes, rebuilt: the same limits and view project the expected points.
    import matplotlib.pyplot as plt
    from mpl_toolkits.mplot3d import proj3d

    geometry = scene_geometry(scene)
    shown = motion(geometry, path)
    fig = plt.figure(figsize=(8.0, 4.0), dpi=100)
    panels = [_Panel(fig.add_axes((k / 2, 0.0, 0.5, 1.0), projection="3d"), geometry, shown, bounds(geometry, shown))
              for k in range(2)]
    fig.canvas.draw()
    regions = []
    for panel, end in zip(panels, (False, True)):
        x, y, _ = proj3d.proj_transform(*robot_points(scene, path, end).T, panel.ax.get_proj())
        display = panel.ax.transData.transform(np.column_stack([x, y]))
        regions.append(np.column_stack([display[:, 0], 400 - display[:, 1]]))
    plt.close(fig)
    white = np.array([255, 255, 255])
    for region in regions:
        assert drawn(image, white, region) > 0.95
    assert (np.abs(image.astype(int) - white).sum(axis=-1) < 30).mean() > 0.6
    # The end panel, moved onto the start panel, differs where the arm was or is.
    shifted = np.vstack([regions[0], regions[1] - [400, 0]]).round().astype(int)
    left, right = image[:, :400].astype(int), image[:, 400:].astype(int)
    assert (np.abs(left - right).sum(axis=-1)[shifted[:, 1], shifted[:, 0]] > 60).mean() > 0.05


def test_render_gif_moves(tmp_path):
    scene = scenarios.free_floating_arm(4, seed=1)
    file = zpm.render(scene, np.array([scene.starts[0], scene.goal]), tmp_path / "arm.gif", frames=5)
    gif = Image.open(file)
    assert gif.n_frames == 5
    frames = []
    for k in (0, 4):
        gif.seek(k)
        frames.append(np.asarray(gif.convert("RGB")).astype(int))
    assert (np.abs(frames[0] - frames[1]).sum(axis=-1) > 60).sum() > 100


def test_cli_view_and_render(tmp_path):
    from zpm.tools.cli import main

    rows = tmp_path / "path.npy"
    scene = scenarios.emplacement(2)
    np.save(rows, np.array([scene.starts[0], scene.goal]))
    assert main(["render", "emplacement-2", str(tmp_path / "e.png"), "--path", str(rows), "--frames", "0", "1"]) == 0
    assert Image.open(tmp_path / "e.png").size == (960, 480)
    made = json.loads((tmp_path / "e.png.json").read_text())
    assert made["scene"] == "emplacement-2" and made["path"] == str(rows) and made["plan"] is None
    assert made["command"].startswith("zpm render emplacement-2 ") and made["machine"]["p13_ns"] > 0
    assert main(["render", "emplacement-2", str(tmp_path / "p.png"), "--plan", "zpm-rrt", "--time-limit", "5"]) == 0
    planned = json.loads((tmp_path / "p.png.json").read_text())["plan"]
    assert planned["method"] == "zpm-rrt" and planned["rows"] > 2 and planned["base_moved"] < 1e-6
    assert main(["view", "emplacement-2", "--path", str(rows), "--seconds", "0.5"]) == 0
    assert main(["render", "emplacement-2", str(tmp_path / "e.png"), "--path", str(tmp_path / "none.npy")]) == 2
    assert main(["render", "emplacement-2", str(tmp_path / "e.mp4"), "--path", str(rows)]) == 2
    assert main(["view", "nowhere"]) == 2


@pytest.mark.parametrize("call, name", [
    (lambda s, p, d: zpm.render(s, p, d / "x.mp4"), "file"),
    (lambda s, p, d: zpm.render(s, p, d / "x.png", frames=(0.0, 1.5)), "frames"),
    (lambda s, p, d: zpm.render(s, p, d / "x.png", frames=0), "frames"),
    (lambda s, p, d: zpm.render(s, p, d / "x.png", frames=[]), "frames"),
    (lambda s, p, d: zpm.render(s, p, d / "x.png", frames="start"), "frames"),
    (lambda s, p, d: zpm.render(s, None, d / "x.png"), "path"),
    (lambda s, p, d: zpm.render(s, p[:, :3], d / "x.png"), "path"),
    (lambda s, p, d: zpm.render(s, p * np.nan, d / "x.png"), "path"),
    (lambda s, p, d: zpm.render(s, p, d / "x.png", size=-1.0), "size"),
    (lambda s, p, d: zpm.render(s, p, d / "x.png", dpi=1.5), "dpi"),
    (lambda s, p, d: zpm.render("satellite", p, d / "x.png"), "scene"),
    (lambda s, p, d: zpm.view(s, p, port=70000), "port"),
    (lambda s, p, d: zpm.view(s, p[:, :3]), "path"),
    (lambda s, p, d: zpm.view(s, p, execution=object()), "path and execution"),
    (lambda s, p, d: zpm.view(s, execution=p), "execution"),
])
def test_bad_arguments_raise_value_error(tmp_path, satellite, call, name):
    scene, path = satellite
    with pytest.raises(ValueError, match=name):
        call(scene, path, tmp_path)


def test_bad_frame_raises(satellite):
    scene, path = satellite
    with zpm.view(scene, path) as viewer:
        with pytest.raises(ValueError, match="frame"):
            viewer.frame = viewer.n_frames


def test_an_execution_plays_with_the_base_as_simulated(tmp_path):
    scene = scenarios.free_floating_arm(3, seed=2)
    trajectory = zpm.time_parametrize(np.array([scene.starts[0], scene.goal]), 2.0, 10.0, rate=500.0)
    execution = zpm.simulate(scene, trajectory, zpm.PDServo(bandwidth=2.0), settle=0.1)
    shown = motion(scene_geometry(scene), execution=execution)
    assert shown.time_unit == "s" and shown.t[-1] == execution.t[-1]
    # An RRT-like straight path turns the base: the viewer's base is MuJoCo's, not zpm's integration.
    assert np.linalg.norm(execution.base_pose[-1][:3, :3] - np.eye(3)) > 1e-3
    assert np.allclose(shown.base_poses[-1], execution.base_pose[-1])
    assert np.allclose(shown.q[-1], execution.q[-1])
    with zpm.view(scene, execution=execution) as viewer:
        viewer.frame = viewer.n_frames - 1
        assert np.allclose(viewer.motion.base_poses[viewer.frame], execution.base_pose[-1])
    assert zpm.render(scene, None, tmp_path / "run.png", execution=execution).stat().st_size > 0
