"""The degrees-of-freedom study: the paper's open question, measured in three dimensions.

"How many degrees of freedom are typically needed to achieve similar results
in three-dimensional scenarios?" A :func:`zpm.sweep` per robot kind over
joint counts: 3D swimmers that must keep all six base components
(:func:`zpm.scenarios.swimmer_3d`) and free-floating arms that must keep the
base's attitude (:func:`zpm.scenarios.free_floating_arm`), ZPM-RRT in exact
and hop mode and RRT, one attempt per scene. Per cell (robot, method, joint
count): successes, the planning time's median and p90, and over the solved
plans the medians of the whole-path base displacement (position in reach
units, attitude in rad) and of the path's arc length. ``zpm dof-study`` runs
it and writes ``dof-<robot>.parquet`` (every task), ``dof.csv`` (the
cells), ``dof.md`` and the figure ``dof.png``/``.pdf``.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Sequence

import numpy as np

from .._io import write_text
from .provenance import rows_made
from .paper import METHODS
from .results import write_csv
from .scaling import cell_statistics
from .sweeps import grid, sweep

JOINTS = (7, 10, 13, 16, 20)
SEEDS = 30
TIME_LIMIT = 10.0
"""The study's grid: joint counts, scenes per cell, seconds per plan (one attempt)."""

ROBOTS = {"swimmer-3d": "3D swimmer (resistive-force theory), all six base components held",
          "arm-3d": "free-floating arm (zero momentum), base attitude held"}
"""The robot kinds, by sweep model (:data:`zpm.experiments.sweeps.SPATIAL_MODELS`), and what each keeps."""

MEDIANS = ("final_displacement", "final_rotation", "max_displacement", "max_rotation", "arc_length")
"""Measures whose median over a cell's solved plans the study reports."""


def run_study(out: Path, joints: Sequence[int] = JOINTS, seeds: int = SEEDS, first_seed: int = 0,
              time_limit: float = TIME_LIMIT, robots: Sequence[str] = tuple(ROBOTS), scheduler: str | None = None,
              workers: int | None = None, progress: bool | None = None) -> list[dict]:
    """Sweep every method over every robot kind and joint count into ``out/dof-<robot>.parquet``
    (resumed if present), write the report (:func:`write_report`) and return every row."""
    rows = []
    for robot in robots:
        if robot not in ROBOTS:
            raise ValueError(f"robots must be among {tuple(ROBOTS)}, got {robot!r}")
        tasks = grid(methods=tuple(METHODS), n_links=[n + 1 for n in joints], n_obstacles=[0],
                     seeds=range(first_seed, first_seed + seeds), model=robot, time_limit=time_limit, attempts=1)
        report = sweep(Path(out) / f"dof-{robot}.parquet", tasks, scheduler=scheduler, workers=workers,
                       progress=progress)
        rows += report.rows
    write_report(Path(out), rows)
    return rows


def cell_table(rows: list[dict]) -> list[dict]:
    """Per (model, method, joints): :func:`zpm.experiments.scaling.cell_statistics` and the medians of :data:`MEDIANS`
    over the solved plans (NaN with none)."""
    table = []
    for stat in cell_statistics(rows, by=("model", "method", "n_links")):
        solved = [r for r in rows if r["success"] and (r["model"], r["method"], r["n_links"]) ==
                  (stat["model"], stat["method"], stat["n_links"])]
        medians = {f"median_{name}": float(np.median([r[name] for r in solved])) if solved else math.nan
                   for name in MEDIANS}
        table.append({"model": stat["model"], "method": stat["method"], "n_joints": stat["n_links"] - 1,
                      **{k: v for k, v in stat.items() if k not in ("model", "method", "n_links")}, **medians})
    return table


def write_report(out: Path, rows: list[dict]) -> list[Path]:
    """``dof.csv`` (one line per cell), ``dof.md`` (tables) and the figure ``dof.png``/``.pdf``."""
    from ..visualization.figures import dof_figure

    table = cell_table(rows)
    written = [write_csv(out / "dof.csv", table)]
    written.append(write_text(out / "dof.md", markdown(table, rows)))
    written += dof_figure(table, out / "dof")
    return written


def markdown(table: list[dict], rows: list[dict]) -> str:
    """The study as Markdown: what ran, then per robot kind one table (joint counts by method)."""
    first = rows[0] if rows else {}
    joints = sorted({c["n_joints"] for c in table})
    seeds = sorted({r["seed"] for r in rows})
    methods = [m for m in METHODS if any(c["method"] == m for c in table)]
    lines = [
        "# Degrees of freedom in three dimensions",
        "",
        f"Scenes `zpm.scenarios.swimmer_3d` and `free_floating_arm` (free space, joint limits +-2.5 rad; goal "
        f"uniform in [-1, 1] rad per joint, five starts within +-1 rad of it), seeds "
        f"{seeds[0] if seeds else '-'}..{seeds[-1] if seeds else '-'}, one attempt of "
        f"{first.get('time_limit', float('nan')):g} s per plan; zpm {first.get('zpm_version', '?')} (each robot's "
        "rows say below at which revision and on which machine they ran). Success: a path reaching the goal shape "
        "within the joint limits "
        "(`zpm.experiments.protocol`). Displacement: the base's position change over the whole path, in reach units (the "
        "robot's length); rotation: its attitude change (rad); both unregulated, medians over the solved plans.",
        "",
        f"Made by `zpm dof-study --out DIR --joints {' '.join(map(str, joints))} --seeds {len(seeds)} --seed "
        f"{seeds[0] if seeds else 0} --time-limit {first.get('time_limit', TIME_LIMIT):g}` (every task in "
        "`dof-<robot>.parquet`; the cells in `dof.csv`; the figure `dof.png`).",
        "",
    ]
    for robot, description in ROBOTS.items():
        cells = {(c["method"], c["n_joints"]): c for c in table if c["model"] == robot}
        if not cells:
            continue
        lines += [f"## {robot}: {description}", "",
                  f"Rows made {rows_made([r for r in rows if r.get('model') == robot])}.", "",
                  "| joints | " + " | ".join(methods) + " |", "|---:|" + "---|" * len(methods)]
        for n in joints:
            lines.append(f"| {n} | " + " | ".join(_cell(cells.get((m, n))) for m in methods) + " |")
        lines += ["", "Each cell: solved/tasks, median (p90) planning time; median final base rotation and "
                  "displacement, median arc length.", ""]
    return "\n".join(lines)


def _cell(cell: dict | None) -> str:
    if cell is None:
        return "-"
    text = f"{cell['success']}/{cell['tasks']}, {cell['median_time']:.2g} s ({cell['p90_time']:.2g})"
    if cell["success"]:
        text += (f"; rot {cell['median_final_rotation']:.1e} rad, disp {cell['median_final_displacement']:.1e}; "
                 f"arc {cell['median_arc_length']:.3g} rad")
    return text
