"""The harness end to end: a scratch notebook with a Viewer3D and a ClipPlayer, in Chromium.

It checks what a student sees: the scene draws, nothing moves until Play is pressed, Play
moves the sphere at display rate, Pause holds it, and dragging the scrubber while paused
shows another frame. Screenshots go to pytest's tmp dir (paths printed; look at them).
"""

from __future__ import annotations

import harness
from harness import VISIBLE_PANEL

MARKER = "SMOKE-" + "READY"  # built, so the marker is in the output and not the source
NOTEBOOK = "scratch_smoke"
CELLS = [
    """\
import numpy as np
from widgets.base.playback import ClipPlayer
from widgets.base.viewer import Viewer3D, make_mesh

viewer = Viewer3D(width=480, height=320)
ball = make_mesh("sphere", "ball")
t = np.linspace(0.0, 2.0, 41)
# half a turn around the y axis at radius 1.2, rising from 0.25 to 1.25
p = np.stack([1.2 * np.cos(np.pi * t / 2), 0.25 + 0.5 * t, 1.2 * np.sin(np.pi * t / 2)], axis=1)
player = ClipPlayer(viewer, {ball: {"position": (t, p)}}, loop=True)
player""",
    'print("SMOKE-" + "READY")',
]
MOVED = 150  # changed pixels that count as "the sphere moved" (it covers ~800)


def assert_holds_still(page, canvas, image, what: str) -> None:
    """The picture does not change over the next animation frames: with a clip playing,
    three.js draws a new position every frame."""
    for _ in range(10):
        harness.wait_for_paint(page)
        assert harness.changed_pixels(image, harness.image_of(canvas, still=False)) == 0, what


def test_viewer_and_player_in_the_browser(page, chapters_copy, tmp_path):
    harness.write_notebook(chapters_copy / f"{NOTEBOOK}.ipynb", CELLS)
    harness.open_notebook(page, NOTEBOOK)
    harness.run_all_cells(page, marker=MARKER)
    harness.assert_no_error_outputs(page)

    canvas = page.locator(f"{VISIBLE_PANEL} .jupyter-threejs canvas").first
    canvas.wait_for(state="visible")
    still_a = harness.image_of(canvas)
    harness.screenshot(canvas, tmp_path / "01_first_frame.png")
    drawn = harness.count_drawn_pixels(still_a)
    assert drawn > 2000, f"the 3D view looks empty ({drawn} non-background pixels)"
    assert_holds_still(page, canvas, still_a, "the scene moves before Play")

    page.locator(f"{VISIBLE_PANEL} .anima-play").first.click()
    playing_a = harness.wait_for_picture_change(canvas, still_a, MOVED, still=False,
                                                what="Play to move the sphere")
    playing_b = harness.wait_for_picture_change(canvas, playing_a, MOVED, still=False,
                                                what="Play to keep moving the sphere")
    harness.save_image(playing_b, tmp_path / "02_playing.png")

    page.locator(f"{VISIBLE_PANEL} .anima-pause").first.click()
    readout = page.locator(f"{VISIBLE_PANEL} .anima-scrubber .widget-readout").first
    page.wait_for_function(  # on pause the scrubber jumps to where the clip stopped
        "el => parseFloat(el.textContent) > 0", arg=readout.element_handle(), timeout=5000
    )
    paused_at = float(readout.text_content())
    harness.wait_for_kernel_settled(page)  # Pause has drawn the frame where the clip stopped
    paused_b = harness.image_of(canvas)
    harness.save_image(paused_b, tmp_path / "03_paused.png")
    assert_holds_still(page, canvas, paused_b, "the sphere moves after Pause")

    # drag the scrubber far from where it paused
    target = 0.1 if paused_at > 1.0 else 0.9
    handle = page.locator(f"{VISIBLE_PANEL} .anima-scrubber .noUi-handle").first
    bar = page.locator(f"{VISIBLE_PANEL} .anima-scrubber .noUi-target").first
    hb, bb = handle.bounding_box(), bar.bounding_box()
    page.mouse.move(hb["x"] + hb["width"] / 2, hb["y"] + hb["height"] / 2)
    page.mouse.down()
    page.mouse.move(bb["x"] + target * bb["width"], hb["y"] + hb["height"] / 2, steps=6)
    page.mouse.up()
    page.wait_for_function(
        "([el, want]) => Math.abs(parseFloat(el.textContent) - want) < 0.25",
        arg=[readout.element_handle(), 2.0 * target], timeout=5000,
    )
    harness.wait_for_kernel_settled(page)  # the kernel has drawn the paused frame
    scrubbed = harness.image_of(canvas)
    harness.screenshot(canvas, tmp_path / "04_scrubbed.png")
    changed = harness.changed_pixels(paused_b, scrubbed)
    assert changed > MOVED, (
        f"scrubbing from t={paused_at} to t~{2.0 * target:.1f} did not change the picture "
        f"({changed} pixels)"
    )
    harness.assert_no_error_outputs(page)
    harness.assert_clean_console(page)


FAILING = "scratch_failing_callbacks"
FAILING_CELLS = [
    """\
import asyncio
import ipywidgets as ipw

slider = ipw.IntSlider(0, 0, 10, description="fails")
slider.add_class("anima-failing")
later = ipw.IntSlider(0, 0, 10, description="fails later")
later.add_class("anima-failing-later")

def fail(change):
    raise ZeroDivisionError("raised by a slider callback")

def fail_later(change):
    asyncio.get_running_loop().call_later(0.05, lambda: 1 / 0)  # as a throttle's trailing call

slider.observe(fail, names="value")
later.observe(fail_later, names="value")
ipw.VBox([slider, later])""",
    'print("FAILING-" + "READY")',
]


def test_kernel_errors_of_widget_callbacks_are_caught(page, chapters_copy):
    """An exception in a widget callback shows in no cell (Lab logs it aside): the kernel
    traffic must catch it, whether it is raised in the callback or in a timer it starts."""
    harness.write_notebook(chapters_copy / f"{FAILING}.ipynb", FAILING_CELLS)
    harness.open_notebook(page, FAILING)
    harness.run_all_cells(page, marker="FAILING-READY")
    harness.assert_no_kernel_errors(page)
    traffic = harness.kernel_traffic(page)
    for css, text in (("anima-failing", "raised by a slider callback"),
                      ("anima-failing-later", "ZeroDivisionError")):
        since = traffic.mark()
        harness.slide(page, f"{VISIBLE_PANEL} .{css}", "End", 1, "x === 10")
        harness.wait_for_kernel_settled(page)
        errors = traffic.errors(since)
        assert any(text in error for error in errors), f"{css}: not caught: {errors}"
    harness.assert_no_error_outputs(page)  # Lab shows them in no cell
