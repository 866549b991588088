"""Sphinx configuration of zpm's documentation site (``make docs``: warnings are errors)."""

import sys
from pathlib import Path

DOCS = Path(__file__).resolve().parent
sys.path.insert(0, str(DOCS / "_ext"))

project = "zpm"
author = "the zpm developers"
copyright = "2026, the zpm developers"

extensions = [
    "myst_parser",
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.napoleon",
    "sphinx.ext.mathjax",
    "breathe",
    "zpm_results",
]

source_suffix = {".md": "markdown", ".rst": "restructuredtext"}
# results/ holds the studies' generated tables, included where a page shows them; reliability.md is a page.
exclude_patterns = ["_build", "results/**", "_doxygen/**"]
myst_enable_extensions = ["dollarmath", "colon_fence", "deflist"]
myst_heading_anchors = 3

autodoc_default_options = {"members": True, "show-inheritance": True}
autodoc_typehints = "description"
autodoc_member_order = "bysource"
napoleon_numpy_docstring = True
napoleon_google_docstring = False

# The C++ API: Doxygen's XML of cpp/include (make docs runs doxygen into build/docs/doxygen).
breathe_projects = {"zpm": str(DOCS.parent / "build" / "docs" / "doxygen" / "xml")}
breathe_default_project = "zpm"
breathe_default_members = ("members",)

# Commands in the text keep their "--" options (smart quotes would turn them into dashes).
smartquotes = False

html_theme = "furo"
html_title = "zpm"

# numpy-style types such as "shape (k, n_joints)" become cross-references, and n_joints names an attribute of
# several classes; Sphinx then links the first, which is harmless, and warns, which -W would make fatal.
# Each header's doxygenfile directive declares the namespace zpm its header opens, once per header: a
# duplicate the C++ domain warns of although nothing is declared twice.
suppress_warnings = ["ref.python", "duplicate_declaration.cpp"]
