"""What the execution and Reynolds studies share: tasks on processes, what made the results, rows read back."""

from __future__ import annotations

import csv
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Callable, Sequence

from .provenance import provenance


def run_study(out: Path, experiment: str, function: Callable[[tuple], list[dict]], tasks: Sequence[tuple],
              workers: int, command: str, report: Callable[[Path, list[dict], dict], object]) -> list[dict]:
    """The rows of every task (:func:`run_tasks`), written by ``report(out, rows, metadata)``: what ran, with
    which code (when the study started), where and how long."""
    started = time.time()
    # What ran is the code at the start: sources edited during a long run must not relabel its results.
    head = {"experiment": experiment, **provenance(command)}
    rows = run_tasks(function, tasks, workers)
    report(Path(out), rows, {**head, "wall_seconds": round(time.time() - started, 1)})
    return rows


def run_tasks(function: Callable[[tuple], list[dict]], tasks: Sequence[tuple], workers: int) -> list[dict]:
    """``function(task)`` for every task, on ``workers`` processes (in this one for 1): their rows, in order."""
    if workers > 1:
        with ProcessPoolExecutor(workers) as pool:
            return [row for rows in pool.map(function, tasks) for row in rows]
    return [row for task in tasks for row in function(task)]


def load_rows(path: Path) -> list[dict]:
    """The rows of a CSV that :func:`zpm.experiments.results.write_csv` wrote, with their types back (numbers and
    booleans; None where empty)."""
    def value(text: str):
        if text == "":
            return None
        if text in ("True", "False"):
            return text == "True"
        try:
            number = float(text)
        except ValueError:
            return text
        return int(number) if number.is_integer() and "." not in text and "e" not in text else number

    with open(path, newline="") as stream:
        return [{key: value(text) for key, text in row.items()} for row in csv.DictReader(stream)]
