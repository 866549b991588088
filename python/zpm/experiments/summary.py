"""The tables of ``summary.md``: every method by the one protocol (see :mod:`zpm.experiments.protocol`)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .._io import write_text
from .provenance import describe
from .protocol import COLUMNS, SHAPE_TOLERANCE
from .results import load

PLANNING_HEADINGS = {
    "success": "success",
    "planning_time": "planning time (s)",
    "arc_length": "arc length (rad)",
    "final_displacement": "final displacement",
    "final_rotation": "final rotation (rad)",
    "max_displacement": "max displacement",
    "max_rotation": "max rotation (rad)",
    "hand_error": "hand error",
    "shape_error": "shape error (rad)",
    "hand_error_regulated": "hand error, base regulated",
    "valid_with_moving_base": "valid with moving base",
}

PLANNING_NOTE = (
    "Medians over successful trials (planning time: over all trials, summed over attempts; TVLQR's is its "
    "Python solve). Success: a returned path whose final shape is within {tol:g} rad of the goal and whose every "
    "segment is certified collision-free with the base held still. Distances in body lengths, rotations in rad, "
    "nothing regulated: final and max displacement and rotation of the base as simulated along the whole path, "
    "hand error with the base where it ended. Extra column, the same rule for every method: hand error with the "
    "base returned to its start pose at the end of the path. Valid with moving base: plans whose every path row "
    "is also collision-free with the base at its simulated pose."
)


def _median(values) -> float | None:
    values = [v for v in values if v is not None]
    return float(np.median(values)) if values else None


def _methods(trials: list[dict]) -> list[str]:
    return sorted({t["method"] for t in trials}, key=lambda m: (not m.startswith("zpm-rrt"), m))


def planning_rows(name: str, data: dict) -> list[dict]:
    """Per group (obstacle count) and method: the protocol's columns, medians as documented in the note."""
    rows = []
    groups = sorted({t.get("obstacles") for t in data["trials"]}, key=lambda g: (g is None, g))
    for group in groups:
        for method in _methods(data["trials"]):
            trials = [t for t in data["trials"] if t["method"] == method and t.get("obstacles") == group]
            if not trials:
                continue
            good = [t for t in trials if t["success"]]
            label = name if group is None else f"{name}, {group} obstacle{'s' if group != 1 else ''}"
            row = {"experiment": label, "method": method, "success": f"{len(good)}/{len(trials)}",
                   "planning_time": _median(t.get("planning_time") for t in trials),
                   "valid_with_moving_base": f"{sum(t['valid_with_moving_base'] for t in good)}/{len(good)}"}
            for column in COLUMNS:
                if column not in row:
                    row[column] = _median(t.get(column) for t in good)
            rows.append(row)
    return rows


def pareto_rows(data: dict) -> list[dict]:
    """TVLQR per base weight: success and medians over the sweep's seeds."""
    rows = []
    for weight in data["parameters"]["base_weights"]:
        trials = [t for t in data.get("pareto", []) if t["base_weight"] == weight]
        row = {"base_weight": weight, "success": f"{sum(t['success'] for t in trials)}/{len(trials)}"}
        for column in ("final_displacement", "final_rotation", "max_displacement", "shape_error", "arc_length",
                       "planning_time"):
            row[column] = _median(t.get(column) for t in trials)
        row["max_shape_error"] = max(t["shape_error"] for t in trials) if trials else None
        rows.append(row)
    return rows


def _cell(value) -> str:
    if value is None:
        return "-"
    return value if isinstance(value, str) else f"{value:.2g}"


def _table(headings: list[str], rows: list[list]) -> list[str]:
    lines = ["| " + " | ".join(headings) + " |", "|" + "---|" * len(headings)]
    return lines + ["| " + " | ".join(_cell(v) for v in row) + " |" for row in rows]


def write_summary(out: Path) -> Path | None:
    """``summary.md`` from the results files in ``out`` (those present)."""
    lines: list[str] = []
    files = {name: load(out, name) for name in ("tracking", "emplacement", "tvlqr")}
    tracking = files["tracking"]
    if tracking is not None:
        lines += ["## Tracking", ""]
        lines += _table(["controller", "inverse", "posture term", "start curl (rad)", "max tracking error",
                         "final displacement", "final rotation (rad)"],
                        [[t["method"], t["inverse"], "on" if t["posture_gain"] else "off", t["curl"], t["max_error"],
                          t["final_drift"], t["final_rotation"]] for t in tracking["trials"]])
        lines += ["", "World-frame hand error and base displacement in body lengths. Bare: the pseudo-inverse; "
                      "damped: damped least squares, lambda = damping. Figure 1 shows the first two rows.", ""]
    planning = []
    for name in ("emplacement", "tvlqr"):
        data = files[name]
        if data is not None:
            planning += planning_rows(name, data)
    if planning:
        lines += ["## Planning, one protocol", ""]
        lines += _table(["experiment", "method"] + [PLANNING_HEADINGS[c] for c in COLUMNS],
                        [[r["experiment"], r["method"]] + [r[c] for c in COLUMNS] for r in planning])
        lines += ["", PLANNING_NOTE.format(tol=SHAPE_TOLERANCE), ""]
    data = files["tvlqr"]
    if data is not None and data.get("pareto"):
        lines += ["## TVLQR base-weight sweep", ""]
        lines += _table(["base weight", "success", "final displacement", "final rotation (rad)", "max displacement",
                         "shape error (rad)", "largest shape error (rad)", "arc length (rad)", "solve time (s)"],
                        [[r["base_weight"], r["success"], r["final_displacement"], r["final_rotation"],
                          r["max_displacement"], r["shape_error"], r["max_shape_error"], r["arc_length"],
                          r["planning_time"]] for r in pareto_rows(data)])
        lines += ["", f"Medians over seeds {data['parameters']['seed']}.."
                      f"{data['parameters']['seed'] + min(data['parameters']['sweep_seeds'], data['parameters']['trials']) - 1}"
                      f"; the comparison above runs base weight {data['parameters']['base_weight']:g}.", ""]
    if not lines:
        return None
    made = [describe(head) for head in files.values() if head and "machine" in head]  # older files have none
    return write_text(Path(out) / "summary.md", "\n".join(made + [""] + lines if made else lines))


def one_line(name: str, data: dict) -> str:
    """The closing line of an experiment."""
    if name == "tracking":
        return "; ".join(f"tracking {t['method']} ({t['inverse']}) max error {t['max_error']:.1e}, final drift "
                         f"{t['final_drift']:.1e}" for t in data["trials"] if t["variant"] == 0)
    return "; ".join(f"{r['experiment']} {r['method']} {r['success']}, median final displacement "
                     + ("-" if r["final_displacement"] is None else f"{r['final_displacement']:.1e}")
                     for r in planning_rows(name, data))
