"""Sphinx configuration of legible's documentation (`make docs`, warnings are errors)."""

import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path[:0] = [os.path.join(ROOT, "python"), os.path.join(ROOT, "build", "python")]

project = "legible"
author = "the legible developers"
copyright = "the legible developers, BSD-3-Clause"
release = "0.1.0"

extensions = ["myst_parser", "sphinx.ext.autodoc", "sphinx.ext.napoleon", "sphinx.ext.mathjax"]
myst_enable_extensions = ["dollarmath"]
source_suffix = {".md": "markdown"}
exclude_patterns = ["_build"]
html_theme = "furo"
html_title = "legible"
autodoc_member_order = "bysource"
autodoc_typehints = "description"
napoleon_numpy_docstring = True
# Benchmark tables are included from benchmarks/results/*.md, whose headings start at '#'.
suppress_warnings = ["myst.header"]


def _escape_norm_bars(app, what, name, obj, options, lines):
    """Docstrings write norms as |x| (plain text for help()); RST would read substitutions."""
    for i, line in enumerate(lines):
        if "|" in line and not line.lstrip().startswith(("|", "+")):
            lines[i] = line.replace("|", "\\|")


def setup(app):
    app.connect("autodoc-process-docstring", _escape_norm_bars)
