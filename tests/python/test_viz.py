"""The 3-D viewer as a user sees it: a headless Chromium opens the page, the robot is drawn,
and clicking the time slider moves it (legible.viz on viser).

Skips where viser or Chromium is missing (`make deps-viz` installs Debian's chromium).
Set LEGIBLE_SCREENSHOT_DIR to keep the screenshots.
"""

import os
import time

import numpy as np
import pytest

import legible as lg

viz = pytest.importorskip("legible.viz")
pytest.importorskip("viser")
pytest.importorskip("websockets.sync.client")
pytest.importorskip("PIL")
cdp = pytest.importorskip("cdp")  # tests/python/cdp.py (rootdir on sys.path)

if cdp.find_chromium() is None:
    pytest.skip("no chromium on PATH: `make deps-viz` (apt-get install chromium) enables the viewer test",
                allow_module_level=True)

SLIDER_JS = """(() => {
  const thumbs = [...document.querySelectorAll('[role="slider"]')];
  if (!thumbs.length) return null;
  const root = thumbs[0].closest('.mantine-Slider-root') || thumbs[0].parentElement.parentElement;
  const r = root.getBoundingClientRect();
  return [r.left, r.top, r.width, r.height];
})()"""


def _foreground(img):
    """Pixels that differ from the page's light background (grid lines are light grey too)."""
    return np.abs(img.astype(int) - 255).sum(axis=2) > 120


def _settled(browser, predicate=lambda img: True, timeout=90.0, what="the page"):
    """Screenshots until two in a row are equal and `predicate` holds (bounded by `timeout`)."""
    deadline = time.monotonic() + timeout
    last = None
    while time.monotonic() < deadline:
        time.sleep(0.7)
        img = browser.screenshot()
        if last is not None and np.array_equal(img, last) and predicate(img):
            return img
        last = img
    raise AssertionError(f"{what} did not settle within {timeout} s")


def _save(img, name):
    folder = os.environ.get("LEGIBLE_SCREENSHOT_DIR")
    if folder:
        from PIL import Image
        os.makedirs(folder, exist_ok=True)
        Image.fromarray(img).save(os.path.join(folder, name))


@pytest.fixture(scope="module")
def viewer():
    from legible.demos.legibility import WAM_START, hand_goals, table_scene

    wam, scene, goals = lg.wam7(), table_scene(), hand_goals()
    obs = lg.Observer(goals, space="end_effector", robot=wam)
    pred = lg.plan_predictable(wam, WAM_START, goals, 0, scene=scene, space="end_effector")
    leg = lg.plan_legible(wam, WAM_START, goals, 0, scene=scene, trust_region=1.3 * obs.cost(pred.trajectory),
                          space="end_effector", initial=pred.trajectory)
    v = viz.show(wam, scene, {"predictable": pred, "legible": leg}, goals=goals, observer=obs)
    yield v
    v.close()


def test_robot_is_drawn_and_the_slider_moves_it(viewer):
    assert viewer.url.startswith("http://127.0.0.1:")
    browser = cdp.Browser()
    try:
        browser.navigate(viewer.url)
        scene_region = (slice(0, None), slice(0, 820))   # left of the side panel
        drawn = _settled(browser, lambda img: _foreground(img)[scene_region].mean() > 0.01, what="the first render")
        _save(drawn, "viewer_t0.png")

        # The robot's region: what disappears when the robot is hidden.
        viewer.set_robot_visible(False)
        hidden = _settled(browser, lambda img: not np.array_equal(img, drawn), what="hiding the robot")
        viewer.set_robot_visible(True)
        _save(hidden, "viewer_hidden.png")
        robot = np.abs(drawn.astype(int) - hidden.astype(int)).sum(axis=2) > 40
        assert robot.sum() > 800, f"the robot covers only {robot.sum()} pixels"
        assert _foreground(drawn)[robot].mean() > 0.5   # drawn, not background, where the robot is
        # Shown again: the robot's pixels are back (90 % of them as first drawn; pixels elsewhere,
        # e.g. the panel's widgets, may re-render differently on a loaded machine).
        shown = _settled(browser, lambda img: (np.abs(img.astype(int) - drawn.astype(int)).sum(axis=2)[robot] <= 40).mean() >= 0.9,
                         what="showing the robot again")

        # A user clicks near the end of the time slider.
        rect = browser.evaluate(SLIDER_JS)
        assert rect is not None, "no slider on the page"
        left, top, width, height = rect
        browser.click(left + 0.9 * width, top + height / 2)
        deadline = time.monotonic() + 30
        while viewer.slider.value < 0.5 and time.monotonic() < deadline:
            time.sleep(0.1)
        assert viewer.slider.value >= 0.5, f"the click did not reach the server (slider {viewer.slider.value})"
        moved = _settled(browser, lambda img: not np.array_equal(img, shown), what="the moved robot")
        _save(moved, "viewer_t09.png")
        ys, xs = np.nonzero(robot)
        box = (slice(max(0, ys.min() - 40), ys.max() + 40), slice(max(0, xs.min() - 40), xs.max() + 40))
        changed = np.abs(moved.astype(int) - shown.astype(int)).sum(axis=2) > 40
        assert changed[box].sum() > 300, "moving the slider did not change the robot's region"
    finally:
        browser.close()


def test_export_html_is_a_page_that_draws_without_a_server(viewer, tmp_path):
    path = tmp_path / "motion.html"
    legible_path = viewer.paths[1]
    out = viz.export_html(str(path), viewer.robot, None, {"legible": legible_path}, frames=20, seconds=2.0)
    assert out == str(path)
    html = path.read_text()
    assert "__VISER_EMBED_DATA__" in html and len(html) > 100_000
    browser = cdp.Browser()
    try:
        browser.navigate(path.as_uri())
        deadline = time.monotonic() + 30
        fraction = 0.0
        while time.monotonic() < deadline and fraction <= 0.01:
            time.sleep(0.7)
            img = browser.screenshot()
            fraction = float((np.abs(img.astype(int) - 255).sum(axis=2) > 120)[:700].mean())
        _save(img, "export.png")
        assert fraction > 0.01, "the exported page shows nothing"
    finally:
        browser.close()
    with pytest.raises(lg.InvalidArgumentError, match="frames"):
        viz.export_html(str(path), viewer.robot, None, legible_path, frames=1)
