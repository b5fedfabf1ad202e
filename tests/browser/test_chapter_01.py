"""Chapter 01 (principles of animation) in a real browser: it runs clean, every 3D view and
figure draws, a slider reshapes the bouncing ball, and Play moves the hair.

Screenshots go to pytest's tmp dir (paths printed with -s); look at them after a change.
"""

from __future__ import annotations

import harness
from harness import VISIBLE_PANEL

MOVED = 150  # changed pixels that count as "the picture changed"
VIEWS = (".anima-timing-view", ".anima-easing-chooser", ".anima-squash-view",
         ".anima-anticipation-view", ".anima-hair-view", ".anima-arcs-view", ".anima-pose-view")


def test_principles_chapter(page, tmp_path):
    harness.open_chapter(page, "01_principles")

    harness.assert_figures_loaded(page, 1)
    for view in VIEWS:
        canvas = page.locator(f"{VISIBLE_PANEL} {view} .jupyter-threejs canvas").first
        canvas.wait_for(state="visible")
        image = harness.image_of(canvas)
        harness.save_image(image, tmp_path / f"01{view.replace('.anima-', '_')}.png")
        assert harness.count_drawn_pixels(image) > 2000, f"{view}: the 3D view is empty"
        message = page.locator(f"{VISIBLE_PANEL} {view} .anima-message").first
        assert message.text_content().strip() == "", f"{view}: {message.text_content()}"

    # The squash view opens paused on a fast frame: more gain must stretch the ball more.
    squash = f"{VISIBLE_PANEL} .anima-squash-view"
    ball = page.locator(f"{squash} .jupyter-threejs canvas").first
    harness.assert_slider_changes(page, f"{squash} .anima-squash-gain", ball,
                                  tmp_path / "01_squash_gain.png", times=25, until="x >= 0.39",
                                  at_least=MOVED, what="the gain slider")
    readout_text = page.locator(f"{squash} .anima-squash-readout").first.text_content()
    assert "largest stretch" in readout_text

    # The timing view: a longer middle turn relabels the middle head (a texture redrawn in 3D).
    timing = f"{VISIBLE_PANEL} .anima-timing-view"
    heads = page.locator(f"{timing} .jupyter-threejs canvas").first
    harness.assert_slider_changes(page, f"{timing} .anima-timing-duration", heads,
                                  tmp_path / "01_timing_duration.png", times=10, until="x >= 1.29",
                                  at_least=30, what="the duration slider")

    # Play the follow-through view: the heads turn and the hair swings.
    hair = f"{VISIBLE_PANEL} .anima-hair-view"
    scene = page.locator(f"{hair} .jupyter-threejs canvas").first
    scene.scroll_into_view_if_needed()
    harness.assert_play_moves(page, hair, scene, tmp_path / "01_hair_playing.png", MOVED,
                              what="Play of the heads and the hair")

    harness.assert_no_error_outputs(page)
    harness.assert_clean_console(page)
