"""Goals where users state them: plans to hand goals, beside the stipulated shape and reaction null-space steering.

Each task is one plan, one attempt of ``time_limit`` s:

- the paper's scenes (``emplacement-1`` to ``-3``) with their targets as
  stated (``scene.hand_goal``): ZPM-RRT in exact mode (``exact``) and in hop
  mode (``hop``), and reaction null-space steering (``rns``); beside them the
  paper's method, the hop mode to the stipulated goal shape (``hop-shape``);
- ``free_floating_arm`` (7 joints, one start), ``satellite_arm`` and
  ``swimmer_3d`` (13 links, all six base components held): the last body at
  the position a random valid shape within :data:`SPREAD` rad of the scene's
  goal puts it (:func:`zpm.hand_goal_at`, seeded), ``exact`` and ``rns``.

A row per task: success, planning time, arc, the hand's position error in
the world after integrating the base along the path (scene length units),
the base's displacement after the whole path (its largest translation and
rotation component, and the largest of the components the robot holds),
landings, and why an unsolved plan stopped. ``zpm goals`` runs
it and writes ``goals.csv``, ``goals.json`` and ``goals.md``.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from .. import scenarios
from .._io import write_text
from .._validation import as_int, as_positive
from ..planning import goal_error, hand_goal_at, plan
from . import _study
from .provenance import describe
from .results import write_csv

SCENES = ("emplacement-1", "emplacement-2", "emplacement-3", "free_floating_arm", "satellite_arm", "swimmer_3d")
SEEDS = 30
TIME_LIMIT = 10.0
"""The study's defaults: scenes, seeds per scene and method, seconds per plan (one attempt)."""

SPREAD = 0.5
"""rad: the 3D scenes' goal shapes lie within this of the scene's goal, joint by joint."""

METHODS = {"emplacement": ("exact", "hop", "rns", "hop-shape"), "3d": ("exact", "rns")}


def scene(name: str, seed: int):
    """The scenario of ``name`` (one of :data:`SCENES`) and its hand goal for ``seed``."""
    layout: Any
    if name.startswith("emplacement-"):
        layout = scenarios.emplacement(int(name.rsplit("-", 1)[1]))
        return layout, layout.hand_goal
    if name == "free_floating_arm":
        layout = scenarios.free_floating_arm(7, seed=seed, n_starts=1)
    elif name == "satellite_arm":
        layout = scenarios.satellite_arm()
    elif name == "swimmer_3d":
        layout = scenarios.swimmer_3d(13, seed=seed)
    else:
        raise ValueError(f"scenes must name some of {SCENES}, got {name!r}")
    rng = np.random.default_rng(seed)
    low, high = np.asarray(layout.world.joint_limits, dtype=float).T
    for _ in range(1000):
        shape = np.clip(layout.goal + rng.uniform(-SPREAD, SPREAD, layout.model.n_joints), low, high)
        if layout.world.is_valid(shape):
            return layout, hand_goal_at(layout.model, shape, world=layout.world, starts=layout.starts)
    raise ValueError(f"{name}: no valid shape within {SPREAD} rad of the goal in 1000 draws")


def methods(name: str) -> tuple[str, ...]:
    return METHODS["emplacement" if name.startswith("emplacement-") else "3d"]


def run_task(name: str, method: str, seed: int, time_limit: float) -> list[dict]:
    """One plan of ``method`` on ``name``'s hand goal for ``seed``, and its measures."""
    layout, goal = scene(name, seed)
    options = {"hop": dict(connection="hop", goal=goal), "rns": dict(planner="rns", goal=goal),
               "hop-shape": dict(connection="hop"), "exact": dict(goal=goal)}[method]
    result = plan(layout, seed=seed, time_limit=time_limit, attempts=1, **options)
    row = {"scene": name, "method": method, "seed": seed, "time_limit": time_limit, "success": result.solved,
           "planning_time": result.planning_time, "landings": result.landings, "message": result.message,
           "arc_length": math.nan, "hand_error": math.nan, "translation": math.nan, "rotation": math.nan,
           "held_displacement": math.nan}
    if result.solved:
        model = layout.model
        displacement = np.abs(np.asarray(result.base_displacement))
        dim = 3 if model.spatial else 2
        held = [model.base_components.index(c) for c in model.components]
        error = result.goal_error if result.goal_error is not None else goal_error(
            model, goal, result.path, layout.world)  # hop-shape: the same hands, measured alike
        row.update(arc_length=float(np.linalg.norm(np.diff(result.path, axis=0), axis=1).sum()),
                   hand_error=float(error.position.max() / model.length_scale),
                   translation=float(displacement[:dim].max()), rotation=float(displacement[dim:].max()),
                   held_displacement=float(displacement[held].max()))
    return [row]


def _task(args):
    return run_task(*args)


def run_study(out: Path, scenes=SCENES, seeds: int = SEEDS, first_seed: int = 0, time_limit: float = TIME_LIMIT,
              workers: int = 2, command: str = "") -> list[dict]:
    """Every scene, method and seed on ``workers`` processes, then the report (:func:`write_report`)."""
    names = list(scenes)
    for name in names:
        scene(name, first_seed)  # an unknown scene fails here, before any process starts
    seeds, first_seed = as_int(seeds, "seeds", minimum=1), as_int(first_seed, "first_seed", minimum=0)
    limit = as_positive(time_limit, "time_limit")
    tasks = [(name, method, k, limit) for name in names for method in methods(name)
             for k in range(first_seed, first_seed + seeds)]
    return _study.run_study(out, "goals", _task, tasks, workers, command, write_report)


def cells(rows: list[dict]) -> list[dict]:
    """Per scene and method: plans, solved, and over the solved ones the planning time's median and 90th
    percentile, the median arc, the largest hand error and the held displacement's median and largest; and why
    the others stopped, counted."""
    out = []
    for name in dict.fromkeys(r["scene"] for r in rows):
        for method in dict.fromkeys(r["method"] for r in rows if r["scene"] == name):
            group = [r for r in rows if r["scene"] == name and r["method"] == method]
            solved = [r for r in group if r["success"]]
            times = [r["planning_time"] for r in solved]
            moved = [r["held_displacement"] for r in solved]
            reasons: dict[str, int] = {}
            for r in group:
                if not r["success"]:  # the reason without its counts: "no start shape landed (3 collision)"
                    reason = (r["message"] or "unsolved").split(" (")[0]
                    reasons[reason] = reasons.get(reason, 0) + 1

            def stat(values, function):
                return float(function(values)) if values else math.nan

            out.append({"scene": name, "method": method, "plans": len(group), "solved": len(solved),
                        "median_time": stat(times, np.median), "p90_time": stat(times, lambda v: np.percentile(v, 90)),
                        "median_arc": stat([r["arc_length"] for r in solved], np.median),
                        "max_hand_error": stat([r["hand_error"] for r in solved], max),
                        "median_displacement": stat(moved, np.median), "max_displacement": stat(moved, max),
                        "failures": reasons})
    return out


def write_report(out: Path, rows: list[dict], meta: dict) -> list[Path]:
    """``goals.csv`` (a row per plan), ``goals.json`` (what ran, and the cells) and ``goals.md``."""
    summary = cells(rows)
    return [write_csv(out / "goals.csv", rows),
            write_text(out / "goals.json", json.dumps({**meta, "cells": summary}, indent=1)),
            write_text(out / "goals.md", markdown(summary, meta))]


def rewrite_report(out: Path) -> list[Path]:
    """The tables again from ``out/goals.csv``, keeping what ran (``goals.json``)."""
    meta = json.loads((Path(out) / "goals.json").read_text())
    meta.pop("cells", None)
    return write_report(Path(out), _study.load_rows(Path(out) / "goals.csv"), meta)


def markdown(summary: list[dict], meta: dict) -> str:
    def number(value: float, spec: str) -> str:
        return "" if math.isnan(value) else format(value, spec)

    lines = ["# Goals where users state them", "", describe(meta) + f" {meta.get('wall_seconds', math.nan):g} s.", "",
             "One attempt per plan. exact and hop: ZPM-RRT to the hand goal; hop-shape: the hop mode to the "
             "paper's stipulated goal shape, the hands measured alike; rns: reaction null-space steering. Hand "
             "error: the largest over the goal's hands, in the world after integrating the base along the path, "
             "in scene length units. Displacement: the largest of the base components the robot holds (length "
             "units, rad) after the whole path; a zero-momentum arm holding its attitude translates by design.", "",
             "| scene | method | solved | median time (s) | p90 (s) | median arc (rad) | largest hand error "
             "| displacement, median / largest | unsolved, why |",
             "|---|---|---:|---:|---:|---:|---:|---:|---|"]
    for c in summary:
        why = ", ".join(f"{count} {reason}" for reason, count in sorted(c["failures"].items(), key=lambda kv: -kv[1]))
        lines.append(f"| {c['scene']} | {c['method']} | {c['solved']}/{c['plans']} | {number(c['median_time'], '.3f')} "
                     f"| {number(c['p90_time'], '.3f')} | {number(c['median_arc'], '.2f')} "
                     f"| {number(c['max_hand_error'], '.1e')} | {number(c['median_displacement'], '.1e')} / "
                     f"{number(c['max_displacement'], '.1e')} | {why} |")
    return "\n".join(lines) + "\n"
