"""The documentation site renders its equations offline: MathJax comes from the site itself
(docs/conf.py copies Debian's libjs-mathjax into _static/mathjax), no page names a network
address for it, and a headless Chromium opening a page from disk typesets every formula.

Reads the site `make docs` built (build/docs, or LEGIBLE_DOCS_DIR); `make test` builds it first.
"""

import os
import re
import time

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SITE = os.environ.get("LEGIBLE_DOCS_DIR", os.path.join(ROOT, "build", "docs"))
if not os.path.isfile(os.path.join(SITE, "index.html")):
    pytest.skip(f"no documentation site in {SITE}: `make docs` builds it", allow_module_level=True)
SCRIPT = re.compile(r'<script[^>]*\bsrc="([^"]*mathjax[^"]*)"', re.IGNORECASE)


def _pages():
    for folder, _, files in os.walk(SITE):
        if os.path.relpath(folder, SITE).startswith("_static"):
            continue
        for name in files:
            if name.endswith(".html"):
                yield os.path.join(folder, name)


def test_pages_load_mathjax_from_the_site_only():
    with_math = 0
    for page in _pages():
        html = open(page, encoding="utf-8").read()
        assert not re.search(r"https?://[^\"'\s]*mathjax", html, re.IGNORECASE), page
        scripts = SCRIPT.findall(html)
        if 'class="math' in html:
            with_math += 1
            assert scripts, f"{page} has equations but loads no MathJax"
        for src in scripts:
            local = os.path.normpath(os.path.join(os.path.dirname(page), src.split("?")[0]))
            assert local.startswith(os.path.join(SITE, "_static", "mathjax")) and os.path.isfile(local), (page, src)
    assert with_math >= 3  # concepts pages cite the thesis's equations


def test_headless_chromium_typesets_a_page_from_disk():
    cdp = pytest.importorskip("cdp")
    pytest.importorskip("websockets.sync.client")
    if cdp.find_chromium() is None:
        pytest.skip("no chromium on PATH: `make deps-viz` installs it")
    page = os.path.join(SITE, "concepts", "legibility.html")
    n_math = open(page, encoding="utf-8").read().count('class="math')
    assert n_math >= 3
    browser = cdp.Browser()
    try:
        browser.navigate("file://" + page)
        rendered, deadline = 0, time.monotonic() + 60
        while time.monotonic() < deadline and rendered < n_math:
            time.sleep(0.5)
            rendered = browser.evaluate("document.querySelectorAll('span.mjx-chtml').length") or 0
        errors = browser.evaluate("document.querySelectorAll('.MathJax_Error, .mjx-merror').length")
        version = browser.evaluate("window.MathJax && MathJax.version")
    finally:
        browser.close()
    assert version and version.startswith("2."), version
    assert rendered >= n_math and errors == 0, (rendered, n_math, errors)
