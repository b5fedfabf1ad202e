"""Chapter 03 (motion control) in a real browser: it runs clean, the 3D views and figures draw,
the Δt slider changes the ticks, a timing slider redraws s, v, a, and Play moves the balls.

Screenshots go to pytest's tmp dir (paths printed with -s); look at them after a change.
"""

from __future__ import annotations

import harness
from harness import VISIBLE_PANEL

MOVED = 150  # changed pixels that count as "the picture changed"


def test_motion_control_chapter(page, tmp_path):
    harness.open_chapter(page, "03_motion_control")

    harness.assert_figures_loaded(page, 5)
    for view in (".anima-keys-view", ".anima-ticks-view"):
        canvas = page.locator(f"{VISIBLE_PANEL} {view} .jupyter-threejs canvas").first
        canvas.wait_for(state="visible")
        harness.screenshot(canvas, tmp_path / f"03{view.replace('.anima-', '_')}.png")
        assert harness.canvas_has_drawing(canvas, min_pixels=2000), f"{view}: the 3D view is empty"

    # The distance-time lab: a longer acceleration phase redraws the three plots.
    lab = f"{VISIBLE_PANEL} .anima-distance-lab"
    plot = page.locator(f"{lab} .anima-distance-plot").first
    harness.assert_slider_changes(page, f"{lab} .anima-timing-accel", plot,
                                  tmp_path / "03_lab_accel.png", times=20, until="x >= 0.49",
                                  at_least=MOVED, what="the timing slider (s, v, a)")

    # Figure 17.7: a longer Δt leaves fewer ticks on the three paths.
    ticks = f"{VISIBLE_PANEL} .anima-ticks-view"
    scene = page.locator(f"{ticks} .jupyter-threejs canvas").first
    harness.assert_slider_changes(page, f"{ticks} .anima-ticks-dt", scene,
                                  tmp_path / "03_ticks_dt.png", times=4, until="x >= 1.49",
                                  at_least=MOVED, what="the Δt slider (ticks)")
    message = page.locator(f"{ticks} .anima-message").first
    assert message.text_content().strip() == "", f"unexpected message: {message.text_content()}"

    harness.assert_play_moves(page, ticks, scene, tmp_path / "03_ticks_playing.png", MOVED,
                              what="Play of the balls")

    harness.assert_no_error_outputs(page)
    harness.assert_clean_console(page)
