"""Sweeps on Dask: the grid, the results files, a local cluster, a real scheduler with a worker killed, resume."""

import math
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

from zpm.experiments import sweeps
from zpm.tools.cli import main
from zpm.experiments.scaling import cell_statistics, growth_exponent, write_report
from zpm.experiments.sweeps import ResultsFile, SweepTask, grid, read_rows, run_task, sweep

DASK = Path(sys.executable).with_name("dask")
# ZPM-RRT hopping only within 0.01 rad never connects, so each such task plans for exactly its time limit.
SLOW = dict(methods=["zpm-rrt-hop"], parameters={"alpha": [0.01]}, n_links=[7], n_obstacles=[0])


def data_rows(path: Path) -> int:
    return max(0, path.read_text().count("\n") - 1) if path.exists() else 0


def wait_for(condition, timeout: float, what: str):
    end = time.monotonic() + timeout
    while not condition():
        if time.monotonic() > end:
            raise AssertionError(f"timed out waiting for {what}")
        time.sleep(0.05)


# --- the grid -------------------------------------------------------------------------------------


@pytest.mark.parametrize("arguments, message", [
    ({"methods": ["prm"]}, "methods"),
    ({"methods": []}, "methods must not be empty"),
    ({"n_links": [3]}, "n_links"),
    ({"n_links": [7, 7]}, "n_links has repeated"),
    ({"n_obstacles": [51]}, "n_obstacles"),
    ({"seeds": []}, "seeds must not be empty"),
    ({"model": "rigid"}, "model"),
    ({"time_limit": 0}, "time_limit"),
    ({"parameters": {"goal_bias": [2.0]}}, "goal_bias"),
    ({"parameters": {"no_such": [1]}}, "declared by none"),
    ({"parameters": {"connection": ["hop"]}}, "fixed by the method"),
    ({"scene_options": {"colour": 1}}, "scene_options"),
])
def test_grid_refuses_bad_arguments_naming_them(arguments, message):
    with pytest.raises(ValueError, match=message):
        grid(**arguments)


def test_grid_sweeps_a_parameter_for_the_methods_that_declare_it():
    tasks = grid(methods=["zpm-rrt-hop", "rrt"], n_links=[7, 13], n_obstacles=[0], seeds=range(3),
                 parameters={"alpha": [0.3, 0.5]})
    hop = [t for t in tasks if t.method == "zpm-rrt-hop"]
    rrt = [t for t in tasks if t.method == "rrt"]
    assert len(hop) == 2 * 2 * 3 and len(rrt) == 2 * 3
    assert {t.params for t in hop} == {(("alpha", "0.3"),), (("alpha", "0.5"),)}
    assert all(t.params == () for t in rrt)
    assert len({t.key for t in tasks}) == len(tasks)
    assert tasks.parameter_names == ("alpha",)


def test_sweep_takes_a_grid_and_nothing_else(tmp_path):
    tasks = grid(methods=["rrt"], n_links=[7], n_obstacles=[0], seeds=range(2))
    with pytest.raises(TypeError, match="tasks must be a SweepGrid"):
        sweep(tmp_path / "rows.csv", list(tasks))
    assert not (tmp_path / "rows.csv").exists()


def test_a_task_that_raises_is_a_failed_row_with_its_message():
    # 50 circles of radius 0.09 do not fit in one draw: random_scene raises.
    task = SweepTask("rrt", 7, 50, 0, scene_options=(("max_tries", 1),))
    row = run_task(task)
    assert row["status"] == "failed" and "no valid scene" in row["error"]
    assert row["task"] == task.key and row["n_obstacles"] == 50 and row["success"] is None


# --- results files --------------------------------------------------------------------------------


def test_csv_results_drop_a_cut_off_line_and_refuse_another_sweeps_columns(tmp_path):
    columns = sweeps._columns([])
    path = tmp_path / "rows.csv"
    results = ResultsFile(path, columns)
    tasks = grid(methods=["rrt"], n_links=[7], n_obstacles=[0], seeds=range(2))
    for task in tasks:
        results.append({**task.describe([]), "status": "ok", "success": True, "planning_time": 0.5})
    results.close()
    with open(path, "a") as stream:
        stream.write("rrt|viscous|links=7|obst")  # a crash mid-line
    rows = read_rows(path)
    assert [r["task"] for r in rows] == [t.key for t in tasks]
    assert rows[0]["success"] is True and rows[0]["planning_time"] == 0.5 and rows[0]["n_links"] == 7
    again = ResultsFile(path, columns)
    assert again.finished == {t.key for t in tasks}
    again.close()
    assert path.read_text().endswith("\n") and read_rows(path) == rows
    with pytest.raises(ValueError, match="other columns"):
        ResultsFile(path, sweeps._columns(["alpha"]))
    with pytest.raises(ValueError, match=r"\.parquet or \.csv"):
        ResultsFile(tmp_path / "rows.txt", columns)


# --- on clusters ----------------------------------------------------------------------------------


def test_sweep_on_a_local_cluster_of_two_workers_and_its_resume(tmp_path):
    out = tmp_path / "sweep.parquet"
    grid_args = dict(methods=["zpm-rrt-hop", "rrt"], n_links=[7], n_obstacles=[0, 50], seeds=range(2),
                     scene_options={"max_tries": 1}, time_limit=2.0)
    report = sweep(out, grid(**grid_args), workers=2, progress=False)
    assert report.workers == 2 and report.ran == 8 and report.skipped == 0
    assert sorted(r["task"] for r in report.rows) == sorted(t.key for t in grid(**grid_args))
    assert len({r["worker"] for r in report.rows}) == 2
    crowded = [r for r in report.rows if r["n_obstacles"] == 50]
    assert all(r["status"] == "failed" and "no valid scene" in r["error"] for r in crowded)
    assert report.failed == len(crowded) == 4
    # Every row computed on a worker is the row computed here (times and places aside).
    for row in report.rows:
        task = SweepTask(row["method"], row["n_links"], row["n_obstacles"], row["seed"], time_limit=2.0,
                         scene_options=(("max_tries", 1),))
        here = run_task(task)
        for key in ("status", "success", "arc_length", "final_rotation", "tree_size", "scene"):
            assert here[key] == row[key] or (isinstance(here[key], float) and math.isclose(here[key], row[key])), key
        assert row["dask_version"] and row["zpm_version"] and row["python_version"]
    resumed = sweep(out, grid(**grid_args), workers=2, progress=False)
    assert resumed.ran == 0 and resumed.skipped == 8 and len(resumed.rows) == 8
    assert len(list(out.glob("part-*.parquet"))) == 1  # merged once complete
    more = sweep(out, grid(**{**grid_args, "seeds": range(3)}), workers=1, progress=False)
    assert more.ran == 4 and more.skipped == 8 and len(read_rows(out)) == 12


def test_ctrl_c_keeps_finished_rows_and_a_rerun_resumes(tmp_path):
    out = tmp_path / "sweep.csv"
    command = [sys.executable, "-m", "zpm", "sweep", "--out", str(out), "--methods", "zpm-rrt-hop", "--links", "7",
               "--obstacles", "0", "--seeds", "10", "--param", "alpha=0.01", "--time-limit", "0.5", "--workers", "2"]
    # A shell that runs this suite in the background hands SIGINT down ignored; Ctrl-C needs it back.
    process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                               preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    try:
        wait_for(lambda: data_rows(out) >= 2, 60, "two rows")
        process.send_signal(signal.SIGINT)
        _, err = process.communicate(timeout=60)
    finally:
        process.kill()
    assert process.returncode == 130, err
    interrupted = read_rows(out)
    assert 2 <= len(interrupted) < 10 and all(r["status"] == "ok" for r in interrupted)
    done = subprocess.run(command, capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert f"{10 - len(interrupted)} tasks run, {len(interrupted)} already in" in done.stdout
    rows = read_rows(out)
    assert len(rows) == 10 == data_rows(out) and rows[: len(interrupted)] == interrupted


@pytest.mark.skipif(not DASK.exists(), reason="the dask command is not installed beside this Python")
def test_a_real_scheduler_with_a_worker_killed_mid_sweep_ends_with_every_row(tmp_path):
    address_file = tmp_path / "scheduler.json"
    started = []

    def start(*arguments):
        process = subprocess.Popen([str(DASK), *arguments], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                   start_new_session=True)
        started.append(process)
        return process

    try:
        start("scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard", "--scheduler-file", str(address_file))
        wait_for(address_file.exists, 60, "the scheduler")
        workers = [start("worker", "--scheduler-file", str(address_file), "--nthreads", "1", "--no-nanny",
                         "--no-dashboard", "--host", "127.0.0.1") for _ in range(2)]
        import json

        address = json.loads(address_file.read_text())["address"]
        out = tmp_path / "sweep.csv"
        outcome = {}
        grid_args = dict(SLOW, seeds=range(12), time_limit=0.5)

        def run():
            outcome["report"] = sweep(out, grid(**grid_args), scheduler=address, progress=False, chunk_size=1)

        from distributed import Client

        with Client(address, timeout=30) as client:
            client.wait_for_workers(2, timeout=60)
        thread = threading.Thread(target=run)
        thread.start()
        wait_for(lambda: data_rows(out) >= 2, 60, "two rows")
        os.killpg(workers[1].pid, signal.SIGKILL)
        assert data_rows(out) < 12  # killed mid-sweep, with tasks on it
        thread.join(timeout=120)
        assert not thread.is_alive()
        report = outcome["report"]
        assert report.workers == 2 and report.ran == 12 and report.failed == 0
        assert sorted(r["task"] for r in report.rows) == sorted(t.key for t in grid(**grid_args))
        assert data_rows(out) == 12  # exactly one line per task: none lost, none written twice
        assert all(r["status"] == "ok" and not r["success"] for r in report.rows)
    finally:
        for process in started:
            try:
                os.killpg(process.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
            process.wait(timeout=30)


def test_sweep_command_refuses_bad_arguments_in_one_line(capsys, tmp_path):
    assert main(["sweep", "--out", str(tmp_path / "x.csv"), "--param", "goal_bias=2"]) == 2
    assert "goal_bias" in capsys.readouterr().err
    assert main(["sweep", "--out", str(tmp_path / "x.txt")]) == 2
    assert main(["sweep", "--out", str(tmp_path / "x.csv"), "--scheduler", "tcp://127.0.0.1:9", "--workers", "2"]) == 2
    assert not (tmp_path / "x.csv").exists() or read_rows(tmp_path / "x.csv") == []


# --- the scaling study's statistics ---------------------------------------------------------------


def test_cell_statistics_and_growth_exponent_recover_a_power_law(tmp_path):
    rng = np.random.default_rng(0)
    rows = []
    for n in (7, 13, 25, 51):
        for seed in range(30):
            solved = n < 51 or seed < 10  # 51 links: a third solved, left out of the fit
            time_spent = 1e-3 * n ** 1.5 * np.exp(rng.normal(0.0, 0.05)) if solved else 10.0
            rows.append({"method": "zpm-rrt", "n_links": n, "n_obstacles": 2, "seed": seed, "status": "ok",
                         "success": solved, "planning_time": time_spent, "time_limit": 10.0, "model": "viscous"})
    stats = cell_statistics(rows)
    assert [s["success"] for s in stats] == [30, 30, 30, 10]
    assert stats[3]["median_time"] == 10.0
    assert stats[0]["median_time"] == pytest.approx(1e-3 * 7 ** 1.5, rel=0.05)
    exponent, used = growth_exponent(stats, "zpm-rrt")
    assert used == [7, 13, 25] and exponent == pytest.approx(1.5, abs=0.05)
    assert math.isnan(growth_exponent(stats, "rrt")[0])
    written = write_report(tmp_path, rows)
    assert {p.name for p in written} == {"scaling.csv", "scaling.md", "scaling.png", "scaling.pdf"}
    assert "| 51 | 10/30: 10 s, p90 10 s |" in (tmp_path / "scaling.md").read_text()



def test_a_killed_driver_and_a_truncated_part_are_resumed(tmp_path):
    """SIGKILL of the driver mid-sweep: the parts it wrote are kept and a rerun runs only the rest; a part
    cut short (as by a full disk) is set aside with a warning and its tasks run again."""
    out = tmp_path / "sweep.parquet"
    grid_args = dict(SLOW, seeds=range(12), time_limit=0.4)
    script = (f"import zpm.experiments.sweeps as s; s.sweep({str(out)!r}, s.grid(**{grid_args!r}), workers=2, "
              "progress=False, flush_seconds=0.1)").replace("range(0, 12)", "range(12)")
    driver = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                              start_new_session=True)
    try:
        wait_for(lambda: len(list(out.glob("part-*.parquet"))) >= 2, 120, "two parts")
        os.kill(driver.pid, signal.SIGKILL)
        driver.wait(timeout=30)
    finally:
        try:
            os.killpg(driver.pid, signal.SIGKILL)  # the cluster's worker processes, orphaned by the kill
        except ProcessLookupError:
            pass
    kept = read_rows(out)
    assert 2 <= len(kept) < 12 and all(r["status"] == "ok" for r in kept)
    parts = sorted(out.glob("part-*.parquet"))
    cut = parts[0]
    lost = len(read_rows_of(cut))
    cut.write_bytes(cut.read_bytes()[: cut.stat().st_size // 2])
    with pytest.warns(UserWarning, match="set aside"):
        report = sweep(out, grid(**grid_args), workers=2, progress=False)
    assert report.ran == 12 - len(kept) + lost and report.skipped == len(kept) - lost
    rows = read_rows(out)
    assert sorted(r["seed"] for r in rows) == list(range(12)) and all(r["status"] == "ok" for r in rows)
    assert (out / (cut.name + ".unreadable")).exists()


def read_rows_of(part: Path) -> list[dict]:
    import pyarrow.parquet as pq

    return pq.read_table(part).to_pylist()
