"""Run notebooks in JupyterLab in a real (headless) Chromium and look at what a student sees.

For every notebook: run all cells, then no cell shows an error. For the viz demo also: the
sliders render, the meshcat canvas is not blank, moving a joint slider changes the canvas,
and the IK panel lists solutions. Twice: on a JupyterLab at the root with the kernel's meshcat
server in an IFrame, and on a JupyterLab under a hub's path prefix (``/user/student/``), where
the view is the widget fed over the comm channel (no port, no IFrame). Screenshots go to
``artifacts/browser/``.
"""

from __future__ import annotations

import io
import shutil
from pathlib import Path

import numpy as np
import pytest

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[1]
ARTIFACTS = REPO / "artifacts" / "browser"  # gitignored
CANDIDATES = [
    HERE / "viz_demo.ipynb",
    REPO / "notebooks" / "02_dh_convention.ipynb",
    REPO / "notebooks" / "04_planar_arms.ipynb",
]
NOTEBOOKS = [p for p in CANDIDATES if p.exists()]

RUN_TIMEOUT_MS = 90_000


def _pixels(png: bytes) -> np.ndarray:
    from PIL import Image

    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB"), dtype=np.int16)


def _open_and_run(page, url, token, root, notebook):
    shutil.copy(notebook, root / notebook.name)
    # a workspace of its own (reset), so no tab of an earlier notebook is restored
    page.goto(f"{url}/lab/workspaces/{notebook.stem}/tree/{notebook.name}?reset&token={token}")
    page.wait_for_selector(".jp-Notebook .jp-Cell", timeout=60_000)
    page.wait_for_function(
        "() => window.jupyterapp && window.jupyterapp.shell.currentWidget"
        " && window.jupyterapp.shell.currentWidget.sessionContext"
        " && window.jupyterapp.shell.currentWidget.sessionContext.session"
        " && window.jupyterapp.shell.currentWidget.sessionContext.session.kernel"
        " && window.jupyterapp.shell.currentWidget.sessionContext.session.kernel.status === 'idle'",
        timeout=60_000,
    )
    # clear the stored outputs and counts, so that what we check is what this run produced
    page.evaluate(
        "async () => { await window.jupyterapp.commands.execute('notebook:clear-all-cell-outputs');"
        " await window.jupyterapp.commands.execute('notebook:run-all-cells'); }"
    )
    # done: the kernel is idle, no cell is queued or running ("[*]"), and every code cell has
    # run, or one failed (which stops the run; _errors then reports it)
    page.wait_for_function(
        """() => {
        const w = window.jupyterapp.shell.currentWidget;
        const kernel = w.sessionContext.session && w.sessionContext.session.kernel;
        const prompts = [...document.querySelectorAll('.jp-CodeCell .jp-InputPrompt')];
        const failed = document.querySelector(".jp-OutputArea-output[data-mime-type='application/vnd.jupyter.stderr']");
        return kernel && kernel.status === 'idle' && !prompts.some(p => p.textContent.includes('*'))
            && (failed || prompts.every(p => /\\[\\d+\\]/.test(p.textContent)));
    }""",
        timeout=RUN_TIMEOUT_MS,
        polling=500,
    )
    page.wait_for_timeout(1500)  # widgets render after the last reply


def _errors(page):
    errs = page.locator(".jp-OutputArea-output[data-mime-type='application/vnd.jupyter.stderr']")
    texts = [errs.nth(k).inner_text() for k in range(errs.count())]
    body = page.locator(".jp-Notebook").first.inner_text()
    texts += [w for w in ("Error displaying widget", "Traceback (most recent call last)") if w in body]
    return texts


def _canvas_shot(page, frame_el, name):
    frame_el.scroll_into_view_if_needed()  # Chromium stops painting an off-screen iframe
    page.wait_for_timeout(1200)
    inside = frame_el.content_frame if frame_el.evaluate("e => e.tagName") == "IFRAME" else frame_el
    canvas = inside.locator("canvas").first
    canvas.wait_for(state="visible", timeout=20_000)
    png = canvas.screenshot()  # the canvas itself, not the frame's border
    (ARTIFACTS / name).write_bytes(png)
    return _pixels(png)


def _close(page):
    """Shut the kernel down (its meshcat server goes with it) and close the tab, so the next
    notebook opens alone."""
    page.evaluate("""async () => {
        const app = window.jupyterapp;
        if (!app) return;
        const w = app.shell.currentWidget;
        if (w && w.sessionContext) await w.sessionContext.shutdown();
        await app.commands.execute('application:close-all');
    }""")
    page.close()


def test_live_view_moves_with_the_slider_under_a_hub_path_prefix(hub_lab, browser_context):
    """On a JupyterLab served under /user/student/ (as JupyterHub does) with the kernel on a
    "hub", the default View is the comm widget: no IFrame to 127.0.0.1, and a slider moves it."""
    from .conftest import HUB_BASE_URL

    def check(page):
        assert HUB_BASE_URL in page.url
        views = page.locator(".dhlab-meshcat")
        views.first.wait_for(state="visible", timeout=30_000)
        assert views.count() >= 2  # the joint-slider panel and the IK panel each show the view
        assert "live in Jupyter with a running kernel" not in page.locator(".jp-Notebook").first.inner_text()
        # every view got the scene, and each canvas fills its 420 px box, also after the window
        # is resized (meshcat's viewer would size it to the window's height)
        counts = [int(views.nth(k).get_attribute("data-commands") or 0) for k in range(views.count())]
        assert min(counts) > 50, f"a view did not receive the scene: commands per view {counts}"
        page.set_viewport_size({"width": 1100, "height": 900})
        page.wait_for_timeout(500)
        sizes = page.evaluate(
            "() => [...document.querySelectorAll('.dhlab-meshcat canvas')].map(c => [c.clientWidth, c.clientHeight])"
        )
        page.set_viewport_size({"width": 1280, "height": 1000})
        page.wait_for_timeout(500)
        assert all(h == 420 and w > 300 for w, h in sizes), sizes
        _check_viz_demo(page, views.first, prefix="hub_viz_demo")

    assert hub_lab[0].endswith(HUB_BASE_URL.rstrip("/"))
    _run(hub_lab, browser_context, HERE / "viz_demo.ipynb", _on_hub(check), prefix="hub_")


def _run(lab, browser_context, notebook, check=None, prefix=""):
    """Open a notebook, run every cell, see no error output, then ``check(page)``; close it."""
    url, token, root = lab
    page = browser_context.new_page()
    try:
        try:
            _open_and_run(page, url, token, root, notebook)
        except Exception:
            page.screenshot(path=str(ARTIFACTS / f"{prefix}{notebook.stem}_failed.png"), full_page=True)
            raise
        page.screenshot(path=str(ARTIFACTS / f"{prefix}{notebook.stem}_page.png"), full_page=True)
        assert _errors(page) == [], f"{notebook.name}: cells show errors"
        if check is not None:
            check(page)
    finally:
        _close(page)


def _on_hub(check):
    """A hub check: first, no View fell back to an IFrame to the kernel's 127.0.0.1."""

    def hub_check(page):
        assert page.locator("iframe[title='meshcat view']").count() == 0, "a View fell back to an IFrame"
        check(page)

    return hub_check


@pytest.mark.parametrize("notebook", NOTEBOOKS, ids=[p.name for p in NOTEBOOKS])
def test_notebook_runs_in_browser_without_errors(jupyter_lab, browser_context, notebook):
    _run(jupyter_lab, browser_context, notebook, _check_viz_demo if notebook.name == "viz_demo.ipynb" else None)


def _check_viz_demo(page, frame_el=None, prefix="viz_demo"):
    # the sliders render: 6 joint sliders + 6 IK target sliders (noUiSlider tracks)
    sliders = page.locator(".widget-slider")
    assert sliders.count() >= 12, f"expected >= 12 sliders, saw {sliders.count()}"

    if frame_el is None:
        frame_el = page.locator("iframe[title='meshcat view']").first
    before = _canvas_shot(page, frame_el, f"{prefix}_before.png")
    colours = len(np.unique(before.reshape(-1, 3), axis=0))
    assert before.std() > 5 and colours > 50, f"meshcat canvas looks blank ({colours} colours)"

    # move joint 1 to 60 degrees through the slider's editable readout
    readout = page.locator(".widget-slider .widget-readout").first
    readout.scroll_into_view_if_needed()
    readout.click()
    page.keyboard.press("Control+A")
    page.keyboard.type("60")
    page.keyboard.press("Enter")
    page.wait_for_function(
        "() => document.querySelector('.widget-slider .widget-readout').textContent.trim().startsWith('60')",
        timeout=10_000,
    )
    after = _canvas_shot(page, frame_el, f"{prefix}_after.png")
    assert after.shape == before.shape
    changed = np.mean(np.any(np.abs(after - before) > 30, axis=-1))
    assert changed > 0.002, f"moving joint 1 changed only {changed:.4%} of the canvas"
    assert "60" in page.locator(".widget-slider .widget-readout").first.inner_text()

    # the IK panel lists solutions, each with its branch
    table = page.locator("table.dhlab-ik")
    table.first.wait_for(timeout=10_000)
    rows = table.first.locator("tr")
    assert rows.count() >= 2, "the IK panel lists no solution"
    assert "solution" in page.locator(".jp-Notebook").first.inner_text()
    table.first.scroll_into_view_if_needed()
    page.screenshot(path=str(ARTIFACTS / f"{prefix}_ik_panel.png"))


def _type_into(page, readout, value):
    """Set a slider through its editable readout, as a student would type a value."""
    readout.scroll_into_view_if_needed()
    readout.click()
    page.keyboard.press("Control+A")
    page.keyboard.type(str(value))
    page.keyboard.press("Enter")


def _number(text):
    """A slider readout as a float (ipywidgets writes negative numbers with U+2212, the minus sign)."""
    return float(text.strip().replace("\u2212", "-"))


def _wait_for_text(page, locator, predicate, what, timeout_s=10.0):
    """Poll a locator's text until predicate(text) holds; fail with the last text seen."""
    import time

    deadline = time.monotonic() + timeout_s
    while True:
        text = locator.inner_text()
        if predicate(text):
            return text
        if time.monotonic() > deadline:
            page.screenshot(path=str(ARTIFACTS / "hub_wait_failed.png"))
            raise AssertionError(f"{what}: still {text!r}")
        page.wait_for_timeout(200)


def _changed(before, after):
    assert after.shape == before.shape
    return float(np.mean(np.any(np.abs(after - before) > 30, axis=-1)))


NB03 = REPO / "notebooks" / "03_forward_kinematics.ipynb"
NB07 = REPO / "notebooks" / "07_spherical_and_elbow_arms.ipynb"


@pytest.mark.skipif(not NB03.exists(), reason="notebook 03 not in this tree")
def test_nb03_joint_sliders_start_at_the_views_qn_and_move_the_live_view(hub_lab, browser_context):
    def check(page):
        panel = page.locator(".widget-vbox", has_text="joint sliders").first
        panel.wait_for(timeout=20_000)
        readouts = panel.locator(".widget-readout")
        values = [_number(readouts.nth(k).inner_text()) for k in range(6)]
        assert values == pytest.approx([0.0, 45.0, 180.0, 0.0, 45.0, 0.0]), values  # qn, not zeros
        view = panel.locator(".dhlab-meshcat").first
        before = _canvas_shot(page, view, "hub_nb03_before.png")
        assert len(np.unique(before.reshape(-1, 3), axis=0)) > 50, "the live view looks blank"
        _type_into(page, readouts.nth(1), -30)
        _wait_for_text(page, readouts.nth(1), lambda t: _number(t) == -30.0, "joint 2 readout")
        after = _canvas_shot(page, view, "hub_nb03_after.png")
        assert _changed(before, after) > 0.002, "moving joint 2 did not move the Puma"

    _run(hub_lab, browser_context, NB03, _on_hub(check), prefix="hub_")


@pytest.mark.skipif(not NB07.exists(), reason="notebook 07 not in this tree")
def test_nb07_ik_panel_shows_four_elbow_solutions_and_the_axis_case(hub_lab, browser_context):
    def check(page):
        panel = page.locator(".widget-vbox", has_text="inverse kinematics").first
        panel.wait_for(timeout=20_000)
        assert panel.locator(".widget-slider").count() == 3, "a position-only arm gets position sliders only"
        status = panel.locator(".widget-html", has_text="solution").first
        assert "4 solutions" in status.inner_text(), status.inner_text()
        view = panel.locator(".dhlab-meshcat").first
        before = _canvas_shot(page, view, "hub_nb07_before.png")
        readouts = panel.locator(".widget-readout")
        for k in (0, 1):  # onto axis 1: x = y = 0
            _type_into(page, readouts.nth(k), 0)
        text = _wait_for_text(page, status, lambda t: "axis 1" in t, "IK status on axis 1")
        assert "singular" in text and "orientation" not in text, text
        after = _canvas_shot(page, view, "hub_nb07_after.png")
        assert _changed(before, after) > 0.002, "the arm did not move to the on-axis solution"
        panel.scroll_into_view_if_needed()
        page.screenshot(path=str(ARTIFACTS / "hub_nb07_panel.png"))

    _run(hub_lab, browser_context, NB07, _on_hub(check), prefix="hub_")
