"""GIFs: the blitted frames against full renders of the same figure."""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from PIL import Image  # noqa: E402

from zpm.visualization.animation import _save_gif  # noqa: E402


def figure_with_a_moving_line():
    fig, ax = plt.subplots(figsize=(2.0, 2.0), dpi=50)
    ax.plot([0.0, 1.0], [1.0, 0.0], "k-")  # still
    ax.set_xlim(0.0, 1.0)
    ax.set_ylim(0.0, 1.0)
    ax.set_title("still text")
    line = ax.plot([], [], "r-", lw=3)[0]

    def update(frame):
        line.set_data([0.0, 1.0], [frame / 4, 1.0 - frame / 4])
        return [line]

    return fig, update


def test_blitted_frames_match_full_renders(tmp_path):
    fig, update = figure_with_a_moving_line()
    path = _save_gif(fig, update, 5, 10, tmp_path / "moving")
    gif = Image.open(path)
    assert path.suffix == ".gif" and gif.n_frames == 5
    for frame in range(5):
        fig, update = figure_with_a_moving_line()
        update(frame)
        fig.canvas.draw()
        full = np.asarray(fig.canvas.buffer_rgba())[..., :3].astype(float)
        plt.close(fig)
        gif.seek(frame)
        got = np.asarray(gif.convert("RGB"), dtype=float)
        assert got.shape == full.shape
        assert (np.abs(got - full) > 30).mean() < 1e-3, frame  # GIF frames have a 256-colour palette


def test_no_frames_is_refused(tmp_path):
    fig, update = figure_with_a_moving_line()
    with pytest.raises(ValueError, match="frames"):
        _save_gif(fig, update, 0, 10, tmp_path / "none")
    plt.close(fig)
