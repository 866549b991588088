"""The README's and the documentation site's Python examples run as written.

Every ```python block of a page runs, in order, in one namespace per page (so a page's later examples may use
its earlier names); ```py blocks are shown, not run (the sweep's script needs a ``__main__`` guard and a cluster).
"""

import csv
import json
import math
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


def test_readme_states_the_execution_findings_of_the_committed_results():
    # The README cannot render from the results as the site does; this fails when they go stale.
    found = json.loads((ROOT / "docs/results/execution/execution.json").read_text())["findings"]
    table = {(r["robot"], r["method"], r["condition"]): float(r["median_final_rotation"])
             for r in csv.DictReader((ROOT / "docs/results/execution/execution_cells.csv").open())}
    satellite, arm7, arm10 = found["satellite-arm"], found["free-floating-arm-7"], found["free-floating-arm-10"]
    stated = [f"{satellite['exact_default']:.2g} rad, {satellite['rrt_over_exact']:.0f}x",
              f"from {satellite['bandwidth_for_1e-3']:g} Hz",
              f"{arm7['exact_default']:.2g} rad with 7 joints, {arm10['exact_default']:.2g} rad with 10",
              f"{max(f['tracker_noise_delay'] for f in found.values()):.2g} rad or less"]
    readme = " ".join((ROOT / "README.md").read_text().split())
    for text in stated:
        assert text in readme, text
    # "unless the plan is timed 5x slower": then both arms' exact plans fall below 1e-3 rad at 10 Hz.
    for arm in ("free-floating-arm-7", "free-floating-arm-10"):
        assert table[(arm, "zpm-rrt", "pd-slow5")] < 1e-3 < table[(arm, "zpm-rrt", "pd-10hz")], arm
    # "with gains fixed at the start shape stiffer servos turn unstable first": no fixed-gain bandwidth swept
    # brings either arm to 1e-3 rad; scheduled gains do, from the bandwidths stated.
    assert math.isnan(arm7["bandwidth_for_1e-3"]) and math.isnan(arm10["bandwidth_for_1e-3"])
    assert arm7["unstable_from"] == arm10["unstable_from"]  # "on either arm"
    assert f"runs tumble or diverge from {arm7['unstable_from']:g} Hz on" in readme
    assert (f"below 1e-3 rad from {arm7['bandwidth_for_1e-3_scheduled']:g} Hz (7 joints) and "
            f"{arm10['bandwidth_for_1e-3_scheduled']:g} Hz (10 joints)") in readme
