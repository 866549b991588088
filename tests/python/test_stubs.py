"""The committed stubs of zpm._core (PEP 561, for type checkers) are those of the module as built."""

import pathlib
import shutil
import subprocess
import sys

import zpm

COMMITTED = pathlib.Path(__file__).resolve().parents[2] / "python" / "zpm" / "_core.pyi"


def test_committed_stubs_match_the_built_module(tmp_path):
    stubgen = shutil.which("pybind11-stubgen", path=str(pathlib.Path(sys.executable).parent))
    assert stubgen, "pybind11-stubgen is a test dependency (make test-deps installs it)"
    subprocess.run([stubgen, "zpm._core", "-o", str(tmp_path)], check=True, capture_output=True, timeout=120)
    fresh = (tmp_path / "zpm" / "_core.pyi").read_text()
    assert fresh == COMMITTED.read_text(), "python/zpm/_core.pyi is stale: run make stubs"


def test_the_package_says_it_is_typed():
    package = pathlib.Path(zpm.__file__).parent
    assert (package / "py.typed").is_file() and (package / "_core.pyi").is_file()
