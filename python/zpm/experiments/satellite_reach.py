"""The satellite's reach: exact plans to a goal that turns the Panda's shoulder.

A shoulder motion turns the bus 10 to 200 times more per radian than a wrist
motion, so keeping the attitude while the shoulder turns takes long wrist
loops. :func:`shoulder_goal` is :data:`zpm.spatial.scenarios.SATELLITE_GOAL` with its
first joint (``panda_joint1``, the shoulder's turn about the bus's axis)
turned by ``turn`` rad; :func:`zpm.scenarios.satellite_arm` moves the stowed
starts onto that goal's centre of mass. ZPM-RRT in exact mode plans each seed
in one attempt of :data:`TIME_LIMIT` s; a row per seed holds the protocol's
measures (:func:`zpm.experiments.protocol.measure`: success, planning time,
arc, the base's final and largest attitude and position change). ``zpm
satellite-reach`` runs it and writes ``reach.csv``, ``reach.json`` and
``reach.md``.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from .. import scenarios
from .._io import write_text
from .._validation import as_int, as_positive, as_real
from ..planning import plan
from ..spatial.scenarios import SATELLITE_GOAL
from .provenance import describe
from . import _study
from .protocol import measure
from .results import write_csv

TURN = 1.0
SEEDS = 5
TIME_LIMIT = 60.0
"""The study's defaults: the shoulder's turn (rad), seeds, seconds per plan (one attempt)."""

SHOULDER = 0
"""The joint turned: ``panda_joint1``."""

ATTITUDE = 1e-8
"""rad: the attitude change an exact plan must stay within."""


def shoulder_goal(turn: float = TURN) -> np.ndarray:
    """:data:`zpm.spatial.scenarios.SATELLITE_GOAL` with joint :data:`SHOULDER` turned by ``turn`` rad."""
    goal = np.array(SATELLITE_GOAL)
    goal[SHOULDER] += as_real(turn, "turn")
    return goal


def run_task(turn: float, seed: int, time_limit: float) -> list[dict]:
    """One exact plan to :func:`shoulder_goal` and its measures."""
    scene = scenarios.satellite_arm(goal=shoulder_goal(turn))
    result = plan(scene, seed=seed, time_limit=time_limit, attempts=1)
    measures, _ = measure(scene, result.path, result.planning_time, result.solved, result.zpm_entry)
    return [{"turn": turn, "seed": seed, "time_limit": time_limit, "claimed": result.solved,
             "tree_size": result.tree_size, "start_index": result.start_index, **measures}]


def _task(args):
    return run_task(*args)


def run_study(out: Path, turn: float = TURN, seeds: int = SEEDS, first_seed: int = 0,
              time_limit: float = TIME_LIMIT, workers: int = 2, command: str = "") -> list[dict]:
    """Every seed on ``workers`` processes, then the report (:func:`write_report`)."""
    scenarios.satellite_arm(goal=shoulder_goal(turn))  # a goal that collides fails here, before any process starts
    seeds, first_seed = as_int(seeds, "seeds", minimum=1), as_int(first_seed, "first_seed", minimum=0)
    limit = as_positive(time_limit, "time_limit")
    tasks = [(float(turn), k, limit) for k in range(first_seed, first_seed + seeds)]
    return _study.run_study(out, "satellite-reach", _task, tasks, workers, command, write_report)


def findings(rows: list[dict]) -> dict:
    """Solved plans, and over them the planning time's median and largest, the largest attitude change along
    a path, and whether it stays within :data:`ATTITUDE`."""
    solved = [r for r in rows if r["success"]]
    turned = max((r["max_rotation"] for r in solved), default=math.nan)
    return {"plans": len(rows), "solved": len(solved),
            "median_time": float(np.median([r["planning_time"] for r in solved])) if solved else math.nan,
            "max_time": max((r["planning_time"] for r in solved), default=math.nan),
            "max_rotation": turned, "attitude_kept": bool(solved) and turned <= ATTITUDE}


def write_report(out: Path, rows: list[dict], meta: dict) -> list[Path]:
    """``reach.csv`` (a row per seed), ``reach.json`` (what ran, and the findings) and ``reach.md``."""
    answer = findings(rows)
    return [write_csv(out / "reach.csv", rows),
            write_text(out / "reach.json", json.dumps({**meta, "findings": answer}, indent=1)),
            write_text(out / "reach.md", markdown(rows, answer, meta))]


def rewrite_report(out: Path) -> list[Path]:
    """The table and findings again from ``out/reach.csv``, keeping what ran (``reach.json``)."""
    meta = json.loads((Path(out) / "reach.json").read_text())
    meta.pop("findings", None)
    return write_report(Path(out), _study.load_rows(Path(out) / "reach.csv"), meta)


def markdown(rows: list[dict], answer: dict, meta: dict) -> str:
    turn = rows[0]["turn"] if rows else TURN
    limit = rows[0]["time_limit"] if rows else TIME_LIMIT
    lines = [
        "# The satellite's reach: a goal that turns the shoulder", "",
        describe(meta) + f" {meta.get('wall_seconds', math.nan):g} s.", "",
        f"`zpm.scenarios.satellite_arm` with the goal's shoulder (`panda_joint1`) turned by {turn:g} rad, ZPM-RRT "
        f"in exact mode, one attempt of {limit:g} s per seed. Solved {answer['solved']}/{answer['plans']}; "
        f"planning time median {answer['median_time']:.3g} s, largest {answer['max_time']:.3g} s; the bus's "
        f"largest attitude change along a solved path {answer['max_rotation']:.2g} rad.", "",
        "| seed | solved | planning time (s) | arc (rad) | final rotation (rad) | largest rotation (rad) "
        "| final displacement | vertices |",
        "|---:|---|---:|---:|---:|---:|---:|---:|",
    ]
    def measured(row: dict, name: str) -> str:
        return f"{row[name]:.3g}" if row["success"] else ""

    for r in rows:
        lines.append(f"| {r['seed']} | {'yes' if r['success'] else 'no'} | {r['planning_time']:.3g} | "
                     f"{measured(r, 'arc_length')} | {measured(r, 'final_rotation')} | {measured(r, 'max_rotation')} | "
                     f"{measured(r, 'final_displacement')} | {r['tree_size']} |")
    lines += ["", "Rotation: the bus's attitude change (rad); displacement: its position change in reach units, "
              "along the whole path (zero-momentum integration of the path)."]
    return "\n".join(lines) + "\n"
