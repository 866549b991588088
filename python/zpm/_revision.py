"""The git revision of the source tree, recorded in results files."""

from __future__ import annotations

import subprocess
from pathlib import Path


def git_revision() -> str:
    """The source tree's short git revision, or "unknown" outside a checkout."""
    try:
        out = subprocess.run(
            ["git", "rev-parse", "--short", "HEAD"], cwd=Path(__file__).parent, capture_output=True, text=True, timeout=5
        )
        return out.stdout.strip() or "unknown"
    except (OSError, subprocess.SubprocessError):
        return "unknown"
