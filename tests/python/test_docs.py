"""The README's and the documentation site's Python examples run as written.

Every ```python block of a page runs, in order, in one namespace per page (so a page's later examples may use
its earlier names); ```py blocks are shown, not run (the sweep's script needs a ``__main__`` guard and a cluster).
"""

import pathlib
import re

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
PAGES = [ROOT / "README.md"] + sorted(p for p in (ROOT / "docs").rglob("*.md") if "results" not in p.parts)
BLOCK = re.compile(r"^```python\n(.*?)^```", re.S | re.M)


def test_pages_are_found():
    # Guards the glob: if the docs moved, the parametrized test below would run nothing and pass.
    names = {p.relative_to(ROOT).as_posix() for p in PAGES}
    assert {"README.md", "docs/quickstart.md", "docs/guide/planning.md"} <= names


@pytest.mark.parametrize("page", [p for p in PAGES if BLOCK.search(p.read_text())],
                         ids=lambda p: p.relative_to(ROOT).as_posix())
def test_page_examples_run(page, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)  # examples that write files write them here
    namespace = {"__name__": "docs_example"}
    for block in BLOCK.findall(page.read_text()):
        exec(compile(block, str(page), "exec"), namespace)
    capsys.readouterr()


def test_quickstart_prints_the_zpm_basis(capsys):
    namespace = {}
    exec(compile(BLOCK.findall((ROOT / "docs" / "quickstart.md").read_text())[0], "quickstart", "exec"), namespace)
    assert "ZPM basis shape: (12, 9)" in capsys.readouterr().out
