"""Sweeps: a grid of planning trials on random scenes, run as Dask tasks, streamed to a results file.

A sweep is the product of methods (:data:`zpm.experiments.paper.METHODS`), link
counts, obstacle counts, seeds and planner-parameter values. Each point is a
:class:`SweepTask`: build :func:`zpm.scenarios.random_scene` from the seed,
plan on it with the same seed, measure the path by the one protocol of
:mod:`zpm.experiments.protocol`. Tasks run on a Dask cluster (an embedded
``distributed.LocalCluster`` by default, or an existing scheduler), and every
finished task becomes one row of the results file as soon as it arrives:

- ``.parquet``: a Parquet dataset, a folder of part files each written
  atomically (readable by pyarrow, pandas or Dask as one table);
- ``.csv``: one file, one line per row, flushed as each row arrives.

A rerun with the same results file skips the tasks it already holds
(resume), so an interrupted sweep (Ctrl-C, a killed driver, a crashed
machine) loses at most the rows not yet written; a Parquet part that does not
parse is set aside (``*.unreadable``) and its tasks run again. A task that raises is a row with ``status``
``"failed"`` and the message in ``error``; a worker that dies has its tasks
rescheduled by Dask, so the sweep still ends with one row per task.
"""

from __future__ import annotations

import csv
import io
import json
import logging
import math
import os
import platform
import sys
import time
import uuid
import warnings
from dataclasses import dataclass, field
from datetime import datetime, timezone
from functools import lru_cache
from itertools import product
from pathlib import Path
from typing import Any, Iterable, Mapping, Sequence

import numpy as np
from tqdm import tqdm

from .. import __version__, scenarios
from .._io import write_bytes
from .provenance import machine
from .revision import git_revision
from .._validation import as_int, as_positive
from .paper import METHODS
from ..planning import MAX_TIME_LIMIT, parameter_text, check_parameters, plan, planner_parameters
from .protocol import measure

SCENE_OPTIONS = ("link_radius", "joint_limit", "obstacle_radius", "clearance", "max_tries")
"""Keyword arguments of :func:`zpm.scenarios.random_scene` a sweep may fix for all its scenes."""

SPATIAL_MODELS = ("swimmer-3d", "arm-3d")
"""3D scenes a sweep can run (``model``): :func:`zpm.scenarios.swimmer_3d` and
:func:`zpm.scenarios.free_floating_arm` of ``n_links`` bodies (``n_links - 1`` joints) and the seed;
they take no obstacles and no scene options."""

MODELS = (*scenarios.RANDOM_MODELS, *SPATIAL_MODELS)
"""Every ``model`` of a sweep: the planar random scenes' models, then the 3D scenes."""

TASK_COLUMNS: dict[str, type] = {
    "task": str, "method": str, "planner": str, "connection": str, "model": str, "n_links": int, "n_obstacles": int,
    "seed": int, "time_limit": float, "attempts": int, "scene_options": str,
}
"""What a row says about its task (``param_<name>`` columns follow, one per swept planner parameter)."""

RESULT_COLUMNS: dict[str, type] = {
    "status": str, "error": str, "scene": str, "n_starts": int, "claimed": bool,
    "success": bool, "planning_time": float, "arc_length": float, "final_displacement": float,
    "final_rotation": float, "max_displacement": float, "max_rotation": float, "hand_error": float,
    "shape_error": float, "hand_error_regulated": float, "collision_free": bool, "valid_with_moving_base": bool,
    "exact": bool, "zpm_entry": int, "start_index": int, "tree_size": int, "attempts_used": int,
    "smoothing_reduction": float, "message": str, "task_time": float, "worker": str, "finished_at": str,
    "zpm_version": str, "git_revision": str, "numpy_version": str, "dask_version": str, "python_version": str,
    "cpu": str, "cores": int, "p13_ns": float,
}
"""What a row says about its outcome: the protocol's measures (:data:`zpm.experiments.protocol.COLUMNS`, empty when
no path was returned), the planner's facts, the task's wall time (scene, plan and measures, s), where
and when it ran, the versions that ran it, and the worker's machine (CPU, cores, P's time at 13 links)."""


@dataclass(frozen=True)
class SweepTask:
    """One point of a sweep: a method on one random scene with one seed and planner parameters.

    ``params`` holds ``(name, value)`` pairs (values as the planner's text)
    and ``scene_options`` ``(name, value)`` pairs of :func:`zpm.scenarios.random_scene`
    keyword arguments, both sorted by name.
    """

    method: str
    n_links: int
    n_obstacles: int
    seed: int
    model: str = "viscous"
    time_limit: float = 10.0
    attempts: int = 1
    params: tuple[tuple[str, str], ...] = ()
    scene_options: tuple[tuple[str, Any], ...] = ()

    @property
    def key(self) -> str:
        """The task's identity in a results file: every field, as text."""
        params = ",".join(f"{name}={value}" for name, value in self.params)
        return (f"{self.method}|{self.model}|links={self.n_links}|obstacles={self.n_obstacles}|seed={self.seed}"
                f"|limit={self.time_limit!r}|attempts={self.attempts}|{params}|{self._scene_text()}")

    def _scene_text(self) -> str:
        return json.dumps(dict(self.scene_options), sort_keys=True) if self.scene_options else ""

    def describe(self, parameter_names: Iterable[str]) -> dict:
        """The task's columns (:data:`TASK_COLUMNS` and ``param_<name>`` for each of ``parameter_names``)."""
        method = METHODS[self.method]
        row = {"task": self.key, "method": self.method, "planner": method["planner"],
               "connection": method.get("connection", ""), "model": self.model, "n_links": self.n_links,
               "n_obstacles": self.n_obstacles, "seed": self.seed, "time_limit": self.time_limit,
               "attempts": self.attempts, "scene_options": self._scene_text()}
        values = dict(self.params)
        row.update({f"param_{name}": values.get(name) for name in parameter_names})
        return row


def run_task(task: SweepTask, parameter_names: Sequence[str] = ()) -> dict:
    """Run ``task`` and return its row (every column, None where it has no value); an exception
    becomes a row with ``status`` "failed" and its message in ``error``.

    The scene is ``random_scene(n_links, n_obstacles, seed, model, **scene_options)``
    (or a 3D scene, :data:`SPATIAL_MODELS`) and the plan's seed is the task's seed too, so every method meets the same
    scene for a seed.
    """
    row = task.describe(parameter_names)
    begin = time.perf_counter()
    try:
        scene = _scene(task)
        result = plan(scene, seed=task.seed, time_limit=task.time_limit, attempts=task.attempts,
                      **METHODS[task.method], **dict(task.params))
        measures, _ = measure(scene, result.path, result.planning_time, result.solved, result.zpm_entry)
        row.update(measures)
        row.update(status="ok", scene=scene.name, n_starts=len(scene.starts), claimed=result.solved,
                   exact=result.exact, zpm_entry=result.zpm_entry, start_index=result.start_index,
                   tree_size=result.tree_size, attempts_used=result.attempts,
                   smoothing_reduction=result.smoothing_reduction, message=result.message)
    except Exception as error:  # noqa: BLE001 - a failed task is a result, not a crashed sweep
        row.update(status="failed", error=f"{type(error).__name__}: {error}")
    row["task_time"] = time.perf_counter() - begin
    row.update(_where_and_what())
    return {name: row.get(name) for name in _columns(parameter_names)}


def _scene(task: SweepTask):
    if task.model == "swimmer-3d":
        return scenarios.swimmer_3d(task.n_links, task.seed)
    if task.model == "arm-3d":
        return scenarios.free_floating_arm(task.n_links - 1, task.seed)
    return scenarios.random_scene(task.n_links, task.n_obstacles, task.seed, model=task.model,
                                  **dict(task.scene_options))


def _where_and_what() -> dict:
    try:
        from distributed import get_worker

        worker = get_worker().address
    except (ImportError, ValueError):
        worker = f"local:{platform.node()}:{os.getpid()}"
    return {"worker": worker, "finished_at": datetime.now(timezone.utc).isoformat(timespec="microseconds"),
            **_versions()}


@lru_cache(maxsize=1)
def _versions() -> dict:
    import dask

    here = machine()
    return {"zpm_version": __version__, "git_revision": git_revision(), "numpy_version": np.__version__,
            "dask_version": dask.__version__, "python_version": platform.python_version(), "cpu": here["cpu"],
            "cores": here["cores"], "p13_ns": here["p13_ns"]}


@dataclass(frozen=True)
class SweepGrid:
    """The tasks of a sweep, checked (:func:`grid` makes it), and the planner parameters it sweeps."""

    tasks: tuple[SweepTask, ...]
    parameter_names: tuple[str, ...]
    """Every swept parameter's name, sorted: the rows' ``param_<name>`` columns."""

    def __iter__(self):
        return iter(self.tasks)

    def __len__(self) -> int:
        return len(self.tasks)


def grid(
    methods: Sequence[str] = tuple(METHODS),
    n_links: Sequence[int] = (7, 13),
    n_obstacles: Sequence[int] = (0, 2),
    seeds: Iterable[int] = range(10),
    parameters: Mapping[str, Sequence] | None = None,
    model: str = "viscous",
    time_limit: float = 10.0,
    attempts: int = 1,
    scene_options: Mapping[str, object] | None = None,
) -> SweepGrid:
    """The tasks of a sweep, checked before anything runs: what :func:`sweep` runs.

    Every swept planner parameter applies to the methods whose planner
    declares it (:func:`zpm.planner_parameters`); a method whose planner does
    not declare it runs once per other point, with its default. Raises
    ValueError, naming the argument, for an unknown method, model, parameter
    or scene option, a value outside its declared range, or an empty or
    repeated list.
    """
    methods = _distinct(methods, "methods")
    for method in methods:
        if method not in METHODS:
            raise ValueError(f"methods must be among {tuple(METHODS)}, got {method!r}")
    links = [as_int(n, "n_links", minimum=scenarios.MIN_RANDOM_LINKS, maximum=1000) for n in _distinct(n_links, "n_links")]
    obstacles = [as_int(k, "n_obstacles", minimum=0, maximum=50) for k in _distinct(n_obstacles, "n_obstacles")]
    seeds = [as_int(s, "seeds", minimum=0, maximum=2**32 - 1) for s in _distinct(seeds, "seeds")]
    if model not in MODELS:
        raise ValueError(f"model must be one of {MODELS}, got {model!r}")
    if model in SPATIAL_MODELS and (any(obstacles) or scene_options):
        raise ValueError(f"the 3D scenes ({model!r}) take no obstacles (n_obstacles 0) and no scene_options")
    time_limit = as_positive(time_limit, "time_limit", MAX_TIME_LIMIT)
    attempts = as_int(attempts, "attempts", minimum=1, maximum=10_000)
    options = dict(scene_options or {})
    for name in options:
        if name not in SCENE_OPTIONS:
            raise ValueError(f"scene_options may hold {SCENE_OPTIONS}, got {name!r}")
    parameters = {name: _distinct(values, f"parameters[{name!r}]") for name, values in (parameters or {}).items()}

    declared = {method: planner_parameters(METHODS[method]["planner"]) for method in methods}
    tasks = []
    for method in methods:
        planner = METHODS[method]["planner"]
        fixed = {k: v for k, v in METHODS[method].items() if k != "planner"}
        swept = {name: values for name, values in parameters.items() if name in declared[method]}
        for name, values in swept.items():
            if name in fixed:
                raise ValueError(f"parameters[{name!r}] is fixed by the method {method!r}; choose the method instead")
            for value in values:
                try:
                    check_parameters(planner, **{name: value})
                except (TypeError, ValueError) as error:
                    raise ValueError(f"parameters[{name!r}]: {error}") from None
        names = sorted(swept)
        for values, n, k, seed in product(product(*(swept[name] for name in names)), links, obstacles, seeds):
            params = tuple((name, parameter_text(name, value)) for name, value in zip(names, values))
            tasks.append(SweepTask(method, n, k, seed, model, time_limit, attempts, params,
                                   tuple(sorted(options.items()))))
    unused = [name for name in parameters if not any(name in names for names in declared.values())]
    if unused:
        raise ValueError(f"parameters {unused} are declared by none of the methods {methods}")
    return SweepGrid(tuple(tasks), tuple(sorted(parameters)))


def _distinct(values, name: str) -> list:
    if isinstance(values, (str, bytes)):
        values = [values]
    values = list(values)
    if not values:
        raise ValueError(f"{name} must not be empty")
    if len({repr(v) for v in values}) != len(values):
        raise ValueError(f"{name} has repeated values: {values}")
    return values


# --- results files --------------------------------------------------------------------------------


def _columns(parameter_names: Sequence[str]) -> dict[str, type]:
    return {**TASK_COLUMNS, **{f"param_{name}": str for name in parameter_names}, **RESULT_COLUMNS}


class ResultsFile:
    """The rows of a sweep on disk: Parquet (a folder of parts) or CSV, chosen by the suffix of ``path``.

    ``finished`` is the set of task keys already written. Rows are appended
    with :meth:`append` and reach the disk at :meth:`flush` (CSV: at once).
    """

    def __init__(self, path: Path | str, columns: Mapping[str, type]):
        self.path = Path(path)
        if self.path.suffix not in (".parquet", ".csv"):
            raise ValueError(f"out must end in .parquet or .csv, got {self.path}")
        self.columns = dict(columns)
        self._pending: list[dict] = []
        existing = read_rows(self.path, set_aside=True) if self.path.exists() else []
        if existing and list(existing[0]) != list(self.columns):
            raise ValueError(f"{self.path} holds rows of a sweep with other columns ({len(existing[0])}: other "
                             "swept parameters); write this sweep to another file")
        self.finished = {row["task"] for row in existing}
        if self.path.suffix == ".csv":
            self._open_csv()

    def _open_csv(self) -> None:
        self.path.parent.mkdir(parents=True, exist_ok=True)
        if self.path.exists():
            with open(self.path, "rb+") as stream:  # a line cut off by a crash is dropped, not resumed from
                data = stream.read()
                stream.truncate(data.rfind(b"\n") + 1)
        fresh = not self.path.exists() or self.path.stat().st_size == 0
        self._csv = open(self.path, "a", newline="")
        self._writer = csv.DictWriter(self._csv, fieldnames=list(self.columns))
        if fresh:
            self._writer.writeheader()
            self._csv.flush()

    def append(self, row: dict) -> None:
        row = {name: row.get(name) for name in self.columns}
        self.finished.add(row["task"])
        if self.path.suffix == ".csv":
            self._writer.writerow(row)
            self._csv.flush()
        else:
            self._pending.append(row)

    def flush(self) -> None:
        """Write the pending rows as one new Parquet part (atomically)."""
        if not self._pending:
            return
        import pyarrow as pa
        import pyarrow.parquet as pq

        table = pa.Table.from_pylist(self._pending, schema=_schema(self.columns))
        buffer = io.BytesIO()
        pq.write_table(table, buffer)
        write_bytes(self.path / f"part-{time.time_ns()}-{uuid.uuid4().hex[:8]}.parquet", buffer.getvalue())
        self._pending = []

    def close(self) -> None:
        self.flush()
        if self.path.suffix == ".csv":
            self._csv.close()

    def compact(self) -> None:
        """Parquet: merge the parts into one (written before the others are removed; readers skip repeats)."""
        parts = sorted(self.path.glob("part-*.parquet")) if self.path.suffix == ".parquet" else []
        if len(parts) > 1:
            self._pending = read_rows(self.path)
            self.flush()
            for part in parts:
                part.unlink()


def _schema(columns: Mapping[str, type]):
    import pyarrow as pa

    types = {str: pa.string(), int: pa.int64(), float: pa.float64(), bool: pa.bool_()}
    return pa.schema([(name, types[kind]) for name, kind in columns.items()])


def read_rows(path: Path | str, set_aside: bool = False) -> list[dict]:
    """Every row of a sweep's results file (Parquet folder or CSV), in column order, one per task.

    Missing values are None; CSV text is converted to each column's type. A
    Parquet part that does not parse (cut short by a full disk, or by a copy)
    is skipped with a warning; with ``set_aside`` it is also renamed
    ``*.unreadable``, so that a resumed sweep reruns its tasks and compaction
    leaves it alone.
    """
    path = Path(path)
    if path.suffix == ".parquet":
        import pyarrow.parquet as pq

        rows = []
        for part in sorted(path.glob("part-*.parquet")):
            try:
                rows += pq.read_table(part).to_pylist()
            except (OSError, ValueError) as error:  # pyarrow's ArrowInvalid is a ValueError
                if set_aside:
                    part.rename(part.with_name(part.name + ".unreadable"))
                    warnings.warn(f"{part}: not a readable Parquet part ({error}); set aside as "
                                  f"{part.name}.unreadable, its tasks run again", stacklevel=3)
                else:
                    warnings.warn(f"{part}: not a readable Parquet part, skipped ({error})", stacklevel=2)
    elif path.suffix == ".csv":
        with open(path, newline="") as stream:
            text = stream.read()
        lines = text[: text.rfind("\n") + 1]  # a line cut off by a crash is not a row
        reader = csv.DictReader(io.StringIO(lines))
        kinds = _kinds(reader.fieldnames or [])
        rows = [{name: _parse(value, kinds[name]) for name, value in row.items()} for row in reader]
    else:
        raise ValueError(f"path must end in .parquet or .csv, got {path}")
    unique: dict[str, dict] = {}
    for row in rows:
        unique.setdefault(row["task"], row)
    return list(unique.values())


def _kinds(names: Sequence[str]) -> dict[str, type]:
    known = {**TASK_COLUMNS, **RESULT_COLUMNS}
    return {name: known.get(name, str) for name in names}


def _parse(value: str, kind: type):
    if value == "" or value is None:
        return None
    if kind is bool:
        return value == "True"
    return kind(value)


# --- running --------------------------------------------------------------------------------------


@dataclass
class SweepReport:
    """What :func:`sweep` did: the grid's rows and how the run went."""

    rows: list[dict]
    """One row per task of the grid (those run now and those found in the results file)."""
    ran: int
    """Tasks run by this call."""
    skipped: int
    """Tasks already in the results file."""
    failed: int
    """Rows of this grid with status "failed"."""
    elapsed: float
    """Seconds from the first submission to the last row (cluster start-up excluded)."""
    workers: int
    """Workers of the cluster when the tasks were submitted."""
    path: Path = field(default_factory=Path)


def sweep(
    out: Path | str,
    tasks: SweepGrid,
    *,
    scheduler: str | None = None,
    workers: int | None = None,
    progress: bool | None = None,
    flush_seconds: float = 10.0,
    chunk_size: int | None = None,
) -> SweepReport:
    """Run a grid (:func:`grid`) on Dask, streaming one row per task to ``out``.

    Parameters
    ----------
    out : path
        Results file, ``.parquet`` (a folder of parts) or ``.csv``. Tasks
        already in it are skipped (resume).
    tasks : SweepGrid
        What to run: ``grid(methods=..., n_links=..., parameters={"vertex_spacing": [0.1, 0.2]}, ...)``.
    scheduler : str, optional
        Address of a running Dask scheduler (``tcp://host:8786``, started with
        ``dask scheduler``; its workers need zpm installed). Default: a
        ``distributed.LocalCluster`` of ``workers`` single-threaded worker
        processes, started and stopped here.
    workers : int, optional
        Workers of the local cluster (default: this machine's cores). Not
        allowed with ``scheduler``.
    progress : bool, optional
        Show a progress bar (rate, ETA); default: when standard error is a terminal.
    flush_seconds : float
        Parquet only: write the rows that arrived at least this often (and at the end).
    chunk_size : int, optional
        Sweep tasks per Dask task (default: see :func:`chunks`). A chunk's rows
        are written when the whole chunk is done.

    Returns
    -------
    SweepReport
        With every row of the grid.

    Raises
    ------
    ValueError
        For a results file of another sweep, or ``workers`` with ``scheduler``.
    TypeError
        If ``tasks`` is not a :class:`SweepGrid`.
    KeyboardInterrupt
        On Ctrl-C, after the rows that finished are written and the tasks cancelled.
    """
    if not isinstance(tasks, SweepGrid):
        raise TypeError(f"tasks must be a SweepGrid (zpm.experiments.sweeps.grid(...)), got {type(tasks).__name__}")
    if scheduler is not None and workers is not None:
        raise ValueError("workers is for the local cluster; an existing scheduler has its own workers")
    workers = None if workers is None else as_int(workers, "workers", minimum=1, maximum=4096)
    flush_seconds = as_positive(flush_seconds, "flush_seconds")
    chunk_size = None if chunk_size is None else as_int(chunk_size, "chunk_size", minimum=1, maximum=100_000)
    names = list(tasks.parameter_names)
    results = ResultsFile(out, _columns(names))
    todo = [task for task in tasks if task.key not in results.finished]
    begin, cluster_workers = time.perf_counter(), 0
    try:
        if todo:
            with _client(scheduler, workers) as client:
                cluster_workers = _warm_up(client)
                begin = time.perf_counter()
                _run(client, cluster_workers, todo, names, results, progress, flush_seconds, chunk_size)
    finally:
        results.close()
    results.compact()  # only after a sweep that ran to its end
    elapsed = time.perf_counter() - begin if todo else 0.0
    keys = {task.key for task in tasks}
    rows = [row for row in read_rows(out) if row["task"] in keys]
    return SweepReport(rows=rows, ran=len(todo), skipped=len(tasks) - len(todo),
                       failed=sum(row["status"] == "failed" for row in rows), elapsed=elapsed,
                       workers=cluster_workers, path=Path(out))


def _warm_up(client) -> int:
    """Import zpm on every worker (a worker without it fails here, not task by task); returns the worker count."""
    try:
        versions = client.run(_versions)
    except ImportError as error:
        raise ValueError(f"scheduler: its workers cannot import zpm ({error})") from error
    if not versions:
        raise ValueError("scheduler: the cluster has no workers")
    return len(versions)


class _client:
    """A distributed.Client on ``scheduler``, or on a LocalCluster it starts and stops."""

    def __init__(self, scheduler: str | None, workers: int | None):
        self.scheduler, self.workers, self.cluster = scheduler, workers, None

    def __enter__(self):
        from distributed import Client, LocalCluster

        if self.scheduler is None:
            self.cluster = LocalCluster(n_workers=self.workers or os.cpu_count() or 1, threads_per_worker=1,
                                        processes=True, dashboard_address=None, silence_logs=logging.ERROR)
            self.client = Client(self.cluster)
        else:
            try:
                self.client = Client(self.scheduler, timeout=30)
            except (OSError, TimeoutError) as error:
                raise ValueError(f"scheduler: no Dask scheduler at {self.scheduler} ({error})") from error
        return self.client

    def __exit__(self, *exc):
        self.client.close()
        if self.cluster is not None:
            self.cluster.close()
        return False


def chunks(todo: Sequence[SweepTask], workers: int, chunk_size: int | None = None) -> list[list[SweepTask]]:
    """``todo`` cut into the Dask tasks of a sweep.

    With ``chunk_size``, chunks of that many sweep tasks. By default, the
    first ``1 - TAIL_SHARE`` of the tasks go in chunks of up to
    :data:`MAX_CHUNK`, leaving at least :data:`CHUNKS_PER_WORKER` chunks per
    worker, and the rest one by one, so that the workers run out of work
    together (Dask runs tasks roughly in the order submitted). A chunk takes
    every k-th task of its part, so that each mixes methods and cells and
    chunks cost alike.
    """
    if chunk_size:
        head, tail, size = list(todo), [], chunk_size
    else:
        split = len(todo) - math.ceil(TAIL_SHARE * len(todo))
        head, tail = list(todo[:split]), list(todo[split:])
        size = min(MAX_CHUNK, max(1, len(head) // (CHUNKS_PER_WORKER * max(1, workers))))
    count = math.ceil(len(head) / size)
    return [head[i::count] for i in range(count)] + [[task] for task in tail]


MAX_CHUNK = 8
CHUNKS_PER_WORKER = 16
TAIL_SHARE = 0.25
"""Default chunking: a Dask task per plan costs a few ms of scheduling and transfer, a tenth of a
small plan (13 links, hop mode); chunks of up to 8 cut that eightfold, while 16 chunks per worker and
the last quarter of the tasks sent singly keep the load balanced (plan times are heavy-tailed) and
the progress bar moving."""


def run_chunk(chunk: Sequence[SweepTask], parameter_names: Sequence[str] = ()) -> list[dict]:
    """The rows of the tasks of ``chunk``, in order (see :func:`run_task`)."""
    return [run_task(task, parameter_names) for task in chunk]


def _run(client, workers: int, todo: list[SweepTask], names: list[str], results: ResultsFile,
         progress: bool | None, flush_seconds: float, chunk_size: int | None) -> None:
    from distributed import as_completed

    pieces = chunks(todo, workers, chunk_size)
    futures = client.map(run_chunk, pieces, parameter_names=names,
                         key=[f"zpm-sweep-{uuid.uuid4().hex}" for _ in pieces], pure=False)
    chunk_of = {future.key: piece for future, piece in zip(futures, pieces)}
    show = sys.stderr.isatty() if progress is None else progress
    last_flush = time.monotonic()
    try:
        with tqdm(total=len(todo), desc="sweep", unit="task", disable=not show) as bar:
            for future, outcome in as_completed(futures, with_results=True, raise_errors=False):
                if future.status == "finished":
                    rows = outcome
                else:  # lost with its workers too often (KilledWorker), or not picklable
                    rows = [_failed(task, names, outcome) for task in chunk_of[future.key]]
                for row in rows:
                    results.append(row)
                future.release()
                bar.update(len(rows))
                if time.monotonic() - last_flush >= flush_seconds:
                    results.flush()
                    last_flush = time.monotonic()
    finally:
        client.cancel([f for f in futures if not f.done()])


def _failed(task: SweepTask, names: Sequence[str], error: BaseException) -> dict:
    row = {**task.describe(names), **_where_and_what()}
    row.update(status="failed", error=f"{type(error).__name__}: {error}", worker="")
    return {name: row.get(name) for name in _columns(names)}
