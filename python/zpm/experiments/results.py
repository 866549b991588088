"""Results files of the experiments: JSON with everything, CSV of the scalar columns, NPZ of the paths.

Every run writes ``<name>.json`` (its parameters, seeds, versions and one row
per trial), ``<name>.csv`` (the rows' scalar columns; other tables of rows,
such as a sweep, in ``<name>_<table>.csv``) and ``<name>_paths.npz``
(every returned joint path, keyed ``method/group/seed``), so figures and
checks can be redrawn and recomputed from the files alone.
"""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path

import numpy as np

from .._io import write_bytes, write_json, write_text
from .provenance import provenance


def metadata(experiment: str, **parameters) -> dict:
    """The head of a results file: what ran, with which code and parameters, when and where."""
    return {"experiment": experiment, **provenance(), "parameters": parameters, "complete": True}


def begin(out: Path, data: dict) -> dict:
    """Mark ``out/<experiment>.json`` incomplete until the run writes its results.

    A run that crashes or is interrupted leaves this marker, not a stale or
    truncated file, so ``zpm figures`` refuses it instead of drawing old data.
    """
    write_json(out / f"{data['experiment']}.json", {**data, "complete": False, "trials": []})
    return data


def path_key(method: str, group, seed: int) -> str:
    """Key of a trial's path in ``<name>_paths.npz``."""
    return f"{method}/{'-' if group is None else group}/{seed}"


def write_csv(path: Path, rows: list[dict]) -> Path:
    """The scalar columns of ``rows`` (lists and dicts left out), one line per row, atomically."""
    columns: list[str] = []
    for row in rows:
        columns += [k for k in row if k not in columns and not isinstance(row[k], (list, dict))]
    text = io.StringIO()
    writer = csv.DictWriter(text, fieldnames=columns, extrasaction="ignore")
    writer.writeheader()
    writer.writerows(rows)
    return write_text(path, text.getvalue())


def write(out: Path, name: str, data: dict, paths: dict[str, np.ndarray]) -> list[Path]:
    """``name``.json with everything, ``name``.csv with the per-trial scalar columns, ``name``_paths.npz (if any).

    Other lists of rows in ``data`` (a sweep, say) get their own ``name``_<key>.csv.
    """
    written = [write_csv(out / f"{name}.csv", data["trials"])]
    if paths:
        buffer = io.BytesIO()
        np.savez_compressed(buffer, allow_pickle=False, **paths)
        written.append(write_bytes(out / f"{name}_paths.npz", buffer.getvalue()))
    for key, rows in data.items():
        if key != "trials" and isinstance(rows, list) and rows and all(isinstance(r, dict) for r in rows):
            written.append(write_csv(out / f"{name}_{key}.csv", rows))
    written.append(write_json(out / f"{name}.json", data))  # last: it marks the run complete
    return written


def load(out: Path, name: str) -> dict | None:
    """``out/<name>.json`` if present; ValueError if it is not valid or marked incomplete."""
    path = Path(out) / f"{name}.json"
    if not path.exists():
        return None
    try:
        data = json.loads(path.read_text())
    except json.JSONDecodeError as error:
        raise ValueError(f"{path} is not valid JSON ({error}); re-run the experiment") from error
    if not data.get("complete"):
        raise ValueError(f"{path} is marked incomplete; re-run the experiment")
    return data


def load_paths(out: Path, name: str) -> dict[str, np.ndarray]:
    """The paths of ``out/<name>_paths.npz`` (empty if the file is absent)."""
    path = Path(out) / f"{name}_paths.npz"
    if not path.exists():
        return {}
    with np.load(path) as archive:
        return {key: archive[key] for key in archive.files}
