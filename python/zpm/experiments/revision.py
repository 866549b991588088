"""The git revision of the source tree, recorded in results files."""

from __future__ import annotations

import subprocess
from pathlib import Path

# Where the code that makes results lives, from the checkout's top (git's ":/" pathspecs).
SOURCES = (":/cpp", ":/python", ":/bench/*.cpp", ":/CMakeLists.txt")


def git_revision(where: Path | None = None) -> str:
    """The short git revision of the checkout holding ``where`` (this package by default).

    "+changes" is appended when its sources (:data:`SOURCES`) differ from that
    revision, so that results made by uncommitted code do not carry the name
    of a commit that did not make them; changed results files do not count.
    "unknown" outside a checkout.
    """
    where = Path(__file__).parent if where is None else where

    def git(*args: str) -> subprocess.CompletedProcess:
        return subprocess.run(["git", *args], cwd=where, capture_output=True, text=True, timeout=5)

    try:
        revision = git("rev-parse", "--short", "HEAD").stdout.strip()
        if not revision:
            return "unknown"
        changed = git("diff", "--quiet", "HEAD", "--", *SOURCES).returncode == 1
        return revision + ("+changes" if changed else "")
    except (OSError, subprocess.SubprocessError):
        return "unknown"
