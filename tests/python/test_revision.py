"""The revision recorded in results files says when uncommitted sources made them."""

import shutil
import subprocess

import pytest

from zpm.experiments.revision import git_revision

pytestmark = pytest.mark.skipif(shutil.which("git") is None, reason="git is not installed")


def git(where, *args):
    return subprocess.run(["git", *args], cwd=where, check=True, capture_output=True, text=True).stdout.strip()


def test_changed_sources_are_marked_and_changed_results_are_not(tmp_path):
    (tmp_path / "python").mkdir()
    (tmp_path / "bench" / "results").mkdir(parents=True)
    (tmp_path / "python" / "module.py").write_text("x = 1\n")
    (tmp_path / "bench" / "results" / "latest.json").write_text("{}\n")
    git(tmp_path, "init", "-q")
    git(tmp_path, "add", ".")
    git(tmp_path, "-c", "user.name=t", "-c", "user.email=t@t", "commit", "-q", "-m", "first")
    head = git(tmp_path, "rev-parse", "--short", "HEAD")
    assert git_revision(tmp_path / "python") == head
    (tmp_path / "bench" / "results" / "latest.json").write_text('{"new": 1}\n')
    assert git_revision(tmp_path / "python") == head
    (tmp_path / "python" / "module.py").write_text("x = 2\n")
    assert git_revision(tmp_path / "python") == head + "+changes"


def test_outside_a_checkout_the_revision_is_unknown(tmp_path):
    assert git_revision(tmp_path) == "unknown"
