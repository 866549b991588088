"""Results files: readable by others as an ordinary file would be, and the paths round-trip exactly."""

import os
import stat

import numpy as np

from zpm.experiments.results import begin, load, load_paths, metadata, path_key, write


def test_results_files_get_the_umask_permissions_and_round_trip(tmp_path):
    old = os.umask(0o022)
    try:
        data = begin(tmp_path, metadata("demo", trials=1))
        data["trials"] = [{"method": "rrt", "seed": 0, "success": True, "curve": [1.0, 2.0]}]
        path = np.random.default_rng(0).normal(size=(7, 3))
        written = write(tmp_path, "demo", data, {path_key("rrt", None, 0): path})
    finally:
        os.umask(old)
    for file in written:
        assert stat.S_IMODE(file.stat().st_mode) == 0o644, file
    assert load(tmp_path, "demo")["trials"][0]["curve"] == [1.0, 2.0]
    np.testing.assert_array_equal(load_paths(tmp_path, "demo")["rrt/-/0"], path)
    assert (tmp_path / "demo.csv").read_text().splitlines()[0] == "method,seed,success"
    assert not (tmp_path / "other_paths.npz").exists()
    write(tmp_path, "other", {**data, "sweep": [{"w": 1.0}]}, {})
    assert not (tmp_path / "other_paths.npz").exists()
    assert (tmp_path / "other_sweep.csv").read_text().splitlines() == ["w", "1.0"]
