"""The scaling study: how planning cost grows with the link count and the clutter.

A :func:`zpm.sweep` over random scenes (:func:`zpm.scenarios.random_scene`)
for ZPM-RRT (exact and hop) and RRT, then per cell (method, link count,
obstacle count) the success count and the planning time's median and p90,
and per method the exponent b of median time ~ n_links**b. ``zpm scaling``
runs it and writes ``scaling.parquet`` (every task), ``scaling.csv`` (the
cells), ``scaling.md`` and the figure ``scaling.png``/``.pdf``.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Sequence

import numpy as np

from .._io import write_text
from .provenance import sweep_machine
from .paper import METHODS
from .results import write_csv
from .sweeps import SweepReport, grid, sweep

LINKS = (7, 13, 25, 51)
OBSTACLES = (0, 2, 4, 6)
SEEDS = 30
TIME_LIMIT = 10.0
"""The study's grid: link counts, obstacle counts, scenes per cell, seconds per plan (one attempt)."""

LEAST_SUCCESS = 2 / 3
"""Cells fitted for the growth exponent: at least this share of tasks solved, so that the median over all
tasks is at most the 75th percentile of the solution times, not a time pressed against the limit."""


def run_study(out: Path, links: Sequence[int] = LINKS, obstacles: Sequence[int] = OBSTACLES, seeds: int = SEEDS,
              first_seed: int = 0, time_limit: float = TIME_LIMIT, scheduler: str | None = None,
              workers: int | None = None, progress: bool | None = None) -> SweepReport:
    """Sweep every method of :data:`zpm.experiments.paper.METHODS` over the grid into ``out/scaling.parquet``
    (resumed if present), then write the report (:func:`write_report`)."""
    tasks = grid(methods=tuple(METHODS), n_links=links, n_obstacles=obstacles,
                 seeds=range(first_seed, first_seed + seeds), time_limit=time_limit, attempts=1)
    report = sweep(Path(out) / "scaling.parquet", tasks, scheduler=scheduler, workers=workers, progress=progress)
    write_report(Path(out), report.rows)
    return report


def cell_statistics(rows: list[dict], by: Sequence[str] = ("method", "n_links", "n_obstacles")) -> list[dict]:
    """Per group of ``by``: tasks, successes, failed tasks, and the planning time's median and p90 (s).

    Planning times are over every task that ran (a plan that failed took the
    time limit), so the median is the time to a solution while more than
    half the tasks succeed, and is censored at the limit otherwise.
    """
    groups: dict[tuple, list[dict]] = {}
    for row in rows:
        groups.setdefault(tuple(row[k] for k in by), []).append(row)
    stats = []
    for key in sorted(groups):
        cell = groups[key]
        times = [r["planning_time"] for r in cell if r["status"] == "ok" and r["planning_time"] is not None]
        stats.append({**dict(zip(by, key)), "tasks": len(cell), "success": sum(bool(r["success"]) for r in cell),
                      "failed": sum(r["status"] == "failed" for r in cell),
                      "time_limit": max(r["time_limit"] for r in cell),
                      "median_time": float(np.median(times)) if times else math.nan,
                      "p90_time": float(np.percentile(times, 90)) if times else math.nan})
    return stats


def growth_exponent(stats: list[dict], method: str, n_obstacles: int | None = None,
                    least_success: float = LEAST_SUCCESS) -> tuple[float, list[int]]:
    """The exponent b of median planning time ~ n_links**b, fitted by least squares in log-log.

    Over the cells of ``method`` (and ``n_obstacles``, else every obstacle
    count) in which at least ``least_success`` of the tasks succeeded, so
    that the median is a solution time and not the time limit. Returns b and
    the link counts used (b is NaN with fewer than two).
    """
    cells = [s for s in stats if s["method"] == method and (n_obstacles is None or s["n_obstacles"] == n_obstacles)
             and s["success"] >= least_success * s["tasks"] and s["median_time"] > 0]
    links = sorted({s["n_links"] for s in cells})
    if len(links) < 2:
        return math.nan, links
    x = np.log([s["n_links"] for s in cells])
    y = np.log([s["median_time"] for s in cells])
    return float(np.polyfit(x, y, 1)[0]), links


def write_report(out: Path, rows: list[dict]) -> list[Path]:
    """``scaling.csv`` (one line per cell), ``scaling.md`` (tables and exponents) and the figure."""
    from ..visualization.figures import scaling_figure

    stats = cell_statistics(rows)
    written = [write_csv(out / "scaling.csv", stats)]
    written.append(write_text(out / "scaling.md", markdown(stats, rows)))
    written += scaling_figure(stats, out / "scaling")
    return written


def markdown(stats: list[dict], rows: list[dict]) -> str:
    """The study as Markdown: what ran, one table per method, the fitted exponents."""
    first = rows[0] if rows else {}
    methods = [m for m in METHODS if any(s["method"] == m for s in stats)]
    links = sorted({s["n_links"] for s in stats})
    obstacles = sorted({s["n_obstacles"] for s in stats})
    seeds = sorted({r["seed"] for r in rows})
    lines = [
        "# Scaling study: planning cost against link count and clutter",
        "",
        f"Random scenes (`zpm.scenarios.random_scene`, {first.get('model', 'viscous')} chains), seeds "
        f"{seeds[0] if seeds else '-'}..{seeds[-1] if seeds else '-'}, one attempt of "
        f"{first.get('time_limit', float('nan')):g} s per plan; zpm {first.get('zpm_version', '?')} "
        f"at {first.get('git_revision', '?')}, Dask {first.get('dask_version', '?')}, on {sweep_machine(first)}. Each cell: successes of "
        "tasks (a path reaching the goal shape, collision-free, by the protocol of `zpm.experiments.protocol`), and the "
        "planning time's median and p90 over every task (a failed plan counts its time limit).",
        "",
        f"Made by `zpm scaling --out DIR --links {' '.join(map(str, links))} --obstacles "
        f"{' '.join(map(str, obstacles))} --seeds {len(seeds)} --seed {seeds[0] if seeds else 0} --time-limit "
        f"{first.get('time_limit', TIME_LIMIT):g}` (every task in `scaling.parquet`, one row each; the cells in "
        "`scaling.csv`; the figure `scaling.png`).",
        "",
    ]
    for method in methods:
        lines += [f"## {method}", "", "| links | " + " | ".join(f"{k} obstacles" for k in obstacles) + " |",
                  "|---:|" + "---:|" * len(obstacles)]
        for n in links:
            cells = {s["n_obstacles"]: s for s in stats if s["method"] == method and s["n_links"] == n}
            lines.append(f"| {n} | " + " | ".join(_cell(cells.get(k)) for k in obstacles) + " |")
        lines.append("")
    lines += ["## Growth of the median planning time", "",
              f"Exponent b of median time ~ n_links^b, least squares in log-log over the cells with at least "
              f"{LEAST_SUCCESS:.0%} solved (link counts used in brackets).", "",
              "| method | all obstacle counts | " + " | ".join(f"{k} obstacles" for k in obstacles) + " |",
              "|---|---:|" + "---:|" * len(obstacles)]
    for method in methods:
        fits = [growth_exponent(stats, method)] + [growth_exponent(stats, method, k) for k in obstacles]
        lines.append(f"| {method} | " + " | ".join(_fit(b, used) for b, used in fits) + " |")
    lines.append("")
    return "\n".join(lines)


def _cell(stat: dict | None) -> str:
    if stat is None:
        return "-"
    failed = f", {stat['failed']} failed" if stat["failed"] else ""
    return f"{stat['success']}/{stat['tasks']}{failed}: {stat['median_time']:.3g} s, p90 {stat['p90_time']:.3g} s"


def _fit(b: float, used: list[int]) -> str:
    return "-" if math.isnan(b) else f"{b:.2f} ({', '.join(map(str, used))})"
