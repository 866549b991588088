"""The command line: smoke runs at tiny sizes, and one-line errors."""

import json
import os
import subprocess
import sys

import numpy as np
import pytest

from zpm.tools.cli import main


def test_demo_writes_data_and_figures(tmp_path, capsys):
    assert main(["demo", "--out", str(tmp_path), "--trials", "1", "--time-limit", "5", "--jobs", "1"]) == 0
    out = capsys.readouterr().out
    assert "zpm-rrt" in out and "rrt" in out
    data = json.loads((tmp_path / "emplacement.json").read_text())
    assert {"zpm_version", "git_revision", "parameters", "trials"} <= set(data)
    for trial in data["trials"]:
        assert trial["claimed"] and np.isfinite(trial["hand_error"]) and np.isfinite(trial["final_displacement"])
    for name in ("fig2_emplacement_snapshots", "fig3_emplacement_displacement"):
        for suffix in (".png", ".pdf"):
            assert (tmp_path / (name + suffix)).stat().st_size > 1000


def run_cli(*args):
    return subprocess.run([sys.executable, "-m", "zpm", *args], capture_output=True, text=True, timeout=120)


@pytest.mark.parametrize(
    "args",
    [
        ["nonsense"],
        ["demo", "--trials", "0"],
        ["demo", "--time-limit", "-1"],
        ["demo", "--bogus"],
        ["emplacement", "--obstacles", "4"],
        ["tvlqr", "--trials", "-3"],
        ["emplacement", "--jobs", "zero"],
        ["execute", "--seeds", "0"],
        ["execute", "--robots", "mars-rover"],
        ["reynolds", "--reynolds", "-1"],
        ["reynolds", "--report", "--out", "/tmp/zpm-test-cli-no-results"],
        ["satellite-reach", "--turn", "nan"],
        ["satellite-reach", "--turn", "3.5"],
    ],
)
def test_bad_arguments_exit_nonzero_without_traceback(args):
    result = run_cli(*args)
    assert result.returncode != 0
    assert "Traceback" not in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1 and "error" in result.stderr


@pytest.mark.skipif(os.geteuid() == 0, reason="root can write anywhere")
def test_unwritable_output_directory(tmp_path):
    locked = tmp_path / "locked"
    locked.mkdir(mode=0o500)
    result = run_cli("demo", "--out", str(locked / "sub"), "--trials", "1")
    assert result.returncode == 2 and "cannot write" in result.stderr and "Traceback" not in result.stderr


def test_output_path_that_is_a_file(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    result = run_cli("demo", "--out", str(blocker), "--trials", "1")
    assert result.returncode == 2 and "cannot write" in result.stderr and "Traceback" not in result.stderr
