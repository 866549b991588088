"""The goals study (``zpm goals``) at a tiny size: its rows, cells and report."""

import json
import math

import numpy as np

from zpm.experiments import goals_study
from zpm.tools.cli import main


def test_every_method_on_a_paper_scene_and_a_3d_one_gives_measured_rows():
    rows = [row for method in goals_study.methods("emplacement-1")
            for row in goals_study.run_task("emplacement-1", method, 0, 5.0)]
    by_method = {row["method"]: row for row in rows}
    assert set(by_method) == {"exact", "hop", "rns", "hop-shape"}
    exact = by_method["exact"]
    assert exact["success"] and exact["hand_error"] < 1e-8 and exact["held_displacement"] < 1e-6
    # The hop mode moves the base, and its hands with it; the stipulated shape then misses the targets.
    assert by_method["hop-shape"]["success"] and by_method["hop-shape"]["hand_error"] > 1e-4
    arm = goals_study.run_task("free_floating_arm", "rns", 1, 2.0)[0]
    assert arm["scene"] == "free_floating_arm" and (arm["success"] or arm["message"])
    cells = goals_study.cells(rows + [arm])
    assert [(c["scene"], c["method"]) for c in cells][:4] == [("emplacement-1", m) for m in
                                                               ("exact", "hop", "rns", "hop-shape")]
    assert all(c["plans"] == 1 for c in cells)
    assert cells[0]["solved"] == 1 and math.isclose(cells[0]["median_time"], exact["planning_time"])


def test_goals_command_writes_its_report(tmp_path):
    assert main(["goals", "--scenes", "emplacement-1", "--seeds", "1", "--time-limit", "5", "--workers", "1",
                 "--out", str(tmp_path)]) == 0
    meta = json.loads((tmp_path / "goals.json").read_text())
    assert meta["experiment"] == "goals" and len(meta["cells"]) == 4
    assert "| emplacement-1 | exact | 1/1 |" in (tmp_path / "goals.md").read_text()
    assert main(["goals", "--report", "--out", str(tmp_path)]) == 0
    assert np.isfinite(json.loads((tmp_path / "goals.json").read_text())["cells"][0]["median_time"])
