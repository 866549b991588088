"""What made a results file: the code's revision, the command, the date, and the machine with P's speed on it."""

from __future__ import annotations

import os
import platform
import shlex
import sys
from datetime import datetime, timezone
from functools import lru_cache
from pathlib import Path

import numpy as np

from .. import __version__
from .revision import git_revision

P_TIMING_LINKS = 13
"""Link count of the viscous chain whose P is timed: the paper's swimmer, which the benchmarks time too."""


def p_seconds(n_links: int = P_TIMING_LINKS) -> float:
    """Median seconds of one evaluation of P in C++, for the viscous chain of ``n_links`` at a fixed curl."""
    from ..planar.models import ViscousChain

    chain = ViscousChain(n_links)
    return chain._core.time_selected_rows(np.full(chain.n_joints, 0.3), 20000, 7)


@lru_cache(maxsize=1)
def machine() -> dict:
    """The CPU model, core count, system and versions of this machine, and how fast it evaluates P."""
    cpu = platform.processor() or "unknown"
    try:
        cpu = next(line.split(":", 1)[1].strip() for line in Path("/proc/cpuinfo").read_text().splitlines()
                   if line.startswith("model name"))
    except (OSError, StopIteration):
        pass
    debian = Path("/etc/debian_version")
    return {"cpu": cpu, "cores": os.cpu_count(), "system": platform.platform(),
            "debian": debian.read_text().strip() if debian.exists() else None,
            "python": platform.python_version(), "numpy": np.__version__,
            f"p{P_TIMING_LINKS}_ns": round(p_seconds() * 1e9, 1)}


def command_line() -> str:
    """The command this process runs: ``zpm ...`` from the command line, else Python's own."""
    script = Path(sys.argv[0])
    if script.name == "zpm" or script.resolve() == Path(__file__).resolve().parents[1] / "__main__.py":
        return shlex.join(["zpm", *sys.argv[1:]])
    return shlex.join([Path(sys.executable).name, *sys.argv])


def provenance(command: str | None = None) -> dict:
    """The head of a results file: revision, zpm's version, command, date (UTC) and :func:`machine`."""
    return {"git_revision": git_revision(), "zpm_version": __version__, "command": command or command_line(),
            "date": datetime.now(timezone.utc).isoformat(timespec="seconds"), "machine": machine()}


def describe(head: dict) -> str:
    """One sentence for a results file's Markdown: what made it, with which code, when and where."""
    m = head.get("machine", {})
    speed = m.get(f"p{P_TIMING_LINKS}_ns")
    return (f"Made by `{head.get('command', '?')}` at {head.get('git_revision', '?')} on {head.get('date', '?')}, "
            f"{m.get('cpu', '?')} ({m.get('cores', '?')} cores"
            + (f"; P at {P_TIMING_LINKS} links {speed:g} ns" if speed else "") + ").")


def sweep_machine(row: dict) -> str:
    """Where a sweep row ran: its CPU, cores and P's time (rows made before sweeps recorded it say so)."""
    if not row.get("cpu"):
        return "a machine the rows do not record"
    return f"{row['cpu']} ({row.get('cores', '?')} cores; P at {P_TIMING_LINKS} links {row.get('p13_ns', 0):g} ns)"


def rows_made(rows: list[dict]) -> str:
    """Where and with which code sweep rows ran: each revision once, with the machine of its first row."""
    first: dict[str, dict] = {}
    for row in rows:
        first.setdefault(row.get("git_revision", "?"), row)
    return "; ".join(f"at {revision} on {sweep_machine(row)}" for revision, row in first.items()) or "no rows"
