"""Result numbers rendered from committed result files, so the docs cannot state a stale number by hand.

``{result}`path/to/file.json:key.sub.key|format``` reads one value from a JSON file (path from the repository
root; keys separated by dots, list items by index; format a Python format spec, ``.2g`` by default) and renders
it as text; a missing file or key fails the build. ``{planner-parameters} NAME`` tables the parameters a planner
declares in the core (name, default, range, meaning), read from the installed ``zpm`` when the docs are built.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

from docutils import nodes
from sphinx.util.docutils import SphinxDirective
from sphinx.application import Sphinx
from sphinx.errors import ExtensionError

ROOT = Path(__file__).resolve().parents[2]
_CACHE: dict[Path, object] = {}


def _load(path: Path):
    if path not in _CACHE:
        # NaN stands for "not reached" in the studies' findings; json reads it.
        _CACHE[path] = json.loads(path.read_text())
    return _CACHE[path]


def lookup(reference: str):
    """The value a ``file:key.path`` reference names, raising ExtensionError naming what is missing."""
    try:
        file, keys = reference.split(":", 1)
    except ValueError:
        raise ExtensionError(f"result reference {reference!r} is not 'file.json:key.path'") from None
    path = ROOT / file
    if not path.is_file():
        raise ExtensionError(f"result file {file} (in {reference!r}) does not exist")
    value = _load(path)
    for key in keys.split("."):
        try:
            value = value[int(key)] if isinstance(value, list) else value[key]
        except (KeyError, IndexError, ValueError):
            raise ExtensionError(f"{file} has no {keys!r} (missing {key!r})") from None
    return value


def render(value, spec: str) -> str:
    if isinstance(value, float):
        if math.isnan(value):
            return "not reached"
        text = format(value, spec)
        # 3.6e-06 reads as 3.6e-6, as the prose writes it.
        mantissa, sep, exponent = text.partition("e")
        return f"{mantissa}e{int(exponent)}" if sep else text
    return str(value)


def result_role(name, rawtext, text, lineno, inliner, options=None, content=None):
    reference, _, spec = text.partition("|")
    try:
        value = render(lookup(reference.strip()), spec.strip() or ".2g")
    except ExtensionError as error:
        message = inliner.reporter.error(str(error), line=lineno)
        return [inliner.problematic(rawtext, rawtext, message)], [message]
    return [nodes.Text(value)], []


def table(header: list[str], rows: list[list[str]], literal: int) -> nodes.table:
    """A docutils table whose first ``literal`` columns are code, the rest text."""
    group = nodes.tgroup(cols=len(header))
    group += [nodes.colspec(colwidth=1) for _ in header]

    def row(cells, code: int):
        line = nodes.row()
        for k, cell in enumerate(cells):
            entry = nodes.entry()
            entry += nodes.paragraph("", "", nodes.literal(text=cell) if k < code else nodes.Text(cell))
            line += entry
        return line

    head = nodes.thead()
    head += row(header, 0)
    body = nodes.tbody()
    body += [row(cells, literal) for cells in rows]
    group += [head, body]
    return nodes.table("", group)


class PlannerParameters(SphinxDirective):
    """The declared parameters of one planner, from the core itself."""

    required_arguments = 1

    def run(self):
        import zpm

        declared = zpm.planner_parameters(self.arguments[0])
        rows = [[p.name, p.default, p.range, p.description] for p in declared.values()]
        return [table(["parameter", "default", "range (low:step:high, or the allowed values)", "meaning"], rows, 3)]


def setup(app: Sphinx):
    app.add_role("result", result_role)
    app.add_directive("planner-parameters", PlannerParameters)
    return {"version": "1", "parallel_read_safe": True}
