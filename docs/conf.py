"""Sphinx configuration of legible's documentation (`make docs`, warnings are errors)."""

import os
import re
import shutil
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

# MathJax from Debian's libjs-mathjax (2.7), copied into the site: the pages render their
# equations without network. Only the pieces the TeX-to-CommonHTML configuration loads are copied
# (about 3 MB of the package's 54 MB).
MATHJAX_SOURCES = [os.environ.get("LEGIBLE_MATHJAX_DIR", ""), "/usr/share/javascript/mathjax",
                   "/usr/share/mathjax"]
MATHJAX_PIECES = ["MathJax.js", "config/TeX-AMS_CHTML.js", "extensions", "jax/input/TeX", "jax/element",
                  "jax/output/CommonHTML", "fonts/HTML-CSS/TeX/woff"]
mathjax_path = "mathjax/MathJax.js?config=TeX-AMS_CHTML"
# MathJax 2's own settings. MyST marks its pages mathjax_ignore and writes the MathJax 3/4
# setting that lifts this for class "math", which MathJax 2 would misread as its whole
# configuration (window.MathJax); the same rule in MathJax 2's terms instead.
myst_update_mathjax = False
mathjax2_config = {"messageStyle": "none",
                   "tex2jax": {"ignoreClass": "tex2jax_ignore|mathjax_ignore", "processClass": "math|mathjax_process"}}


def _escape_norm_bars(app, what, name, obj, options, lines):
    """Docstrings write norms as |x| (plain text for help()); RST would read substitutions."""
    for i, line in enumerate(lines):
        if "|" in line and not line.lstrip().startswith(("|", "+")):
            lines[i] = line.replace("|", "\\|")


def _mathjax_source():
    for root in MATHJAX_SOURCES:
        if root and os.path.isfile(os.path.join(root, "MathJax.js")):
            return root
    raise RuntimeError("MathJax not found in " + ", ".join(r for r in MATHJAX_SOURCES if r) +
                       ": install Debian's libjs-mathjax (make deps) or set LEGIBLE_MATHJAX_DIR")


def _copy_mathjax(app, exception):
    """Copies the MathJax pieces into <site>/_static/mathjax, then checks every page: no
    http(s) MathJax address, and each MathJax script a page references exists in the site."""
    if exception is not None or app.builder.format != "html":
        return
    root = _mathjax_source()
    target = os.path.join(app.outdir, "_static", "mathjax")
    for piece in MATHJAX_PIECES:
        src, dst = os.path.join(root, piece), os.path.join(target, piece)
        os.makedirs(os.path.dirname(dst), exist_ok=True)
        if os.path.isdir(src):
            shutil.copytree(src, dst, dirs_exist_ok=True)
        else:
            shutil.copyfile(src, dst)
    script = re.compile(r'<script[^>]*src="([^"]*mathjax[^"]*)"', re.IGNORECASE)
    problems = []
    for folder, _, files in os.walk(app.outdir):
        for name in files:
            if not name.endswith(".html"):
                continue
            page = os.path.join(folder, name)
            with open(page, encoding="utf-8") as f:
                html = f.read()
            if re.search(r"https?://[^\"']*mathjax", html, re.IGNORECASE):
                problems.append(f"{page}: loads MathJax from the network")
            for src in script.findall(html):
                local = os.path.normpath(os.path.join(folder, src.split("?")[0]))
                if not os.path.isfile(local):
                    problems.append(f"{page}: MathJax script {src} is not in the site")
    if problems:
        raise RuntimeError("offline MathJax check failed:\n" + "\n".join(problems))


def setup(app):
    app.connect("autodoc-process-docstring", _escape_norm_bars)
    app.connect("build-finished", _copy_mathjax)
