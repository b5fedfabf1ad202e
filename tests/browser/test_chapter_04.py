"""Chapter 04 in a real browser: it runs clean, the gimbal draws and locks under the slider,
and the side-by-side race plays.

Screenshots go to pytest's tmp dir (paths printed with -s); look at them after a change: the
rings must read as rings, and at the lock rings 1 and 3 must lie in one plane.
"""

from __future__ import annotations

import harness
from harness import VISIBLE_PANEL

MOVED = 150  # changed pixels that count as "the picture changed"


def _text(page, selector: str) -> str:
    return page.locator(selector).first.text_content() or ""


def test_rotations_chapter(page, tmp_path):
    harness.open_chapter(page, "04_rotations")
    harness.assert_figures_loaded(page, 5)

    # -- the gimbal: draws, and locks when the middle angle reaches 90 degrees ---------------
    gimbal = f"{VISIBLE_PANEL} .anima-gimbal"
    scene = page.locator(f"{gimbal} .jupyter-threejs canvas").first
    scene.wait_for(state="visible")
    before = harness.image_of(scene)
    harness.save_image(before, tmp_path / "04_gimbal_free.png")
    assert harness.count_drawn_pixels(before) > 4000, "the gimbal's 3D view is empty"
    assert "3 degrees of freedom" in _text(page, f"{gimbal} .anima-gimbal-status")
    plot = page.locator(f"{gimbal} .anima-gimbal-plot").first
    plot_before = harness.image_of(plot)

    harness.slide(page, f"{gimbal} .anima-gimbal-angle-2", "ArrowRight", 40, "x >= 90")  # 50 -> 90
    status = page.locator(f"{gimbal} .anima-gimbal-status").first
    page.wait_for_function("el => el.textContent.includes('Gimbal lock')",
                           arg=status.element_handle(), timeout=10000)
    after = harness.wait_for_picture_change(scene, before, MOVED, what="the rings to turn into the lock")
    harness.save_image(after, tmp_path / "04_gimbal_locked.png")
    harness.screenshot(page.locator(gimbal).first, tmp_path / "04_gimbal_widget_locked.png")
    assert "one degree of freedom is lost" in _text(page, f"{gimbal} .anima-gimbal-status")
    message = _text(page, f"{gimbal} .anima-message")
    assert "gimbal lock" in message, f"no amber GimbalLockWarning line: {message!r}"
    harness.wait_for_picture_change(plot, plot_before, 20,
                                    what="the marker on the singular-value plot to move")

    # -- the collapsing object: u = 0.25 -> 0.5 flattens it --------------------------------------
    demo = f"{VISIBLE_PANEL} .anima-matrix-lerp"
    demo_scene = page.locator(f"{demo} .jupyter-threejs canvas").first
    demo_before = harness.image_of(demo_scene)
    harness.press_key(page, f"{demo} .anima-matrix-u .noUi-handle", "ArrowRight", 25)
    page.wait_for_function("el => el.textContent.includes('flattened')",
                           arg=page.locator(demo).first.element_handle(), timeout=10000)
    flattened = harness.wait_for_picture_change(
        demo_scene, demo_before, MOVED, what="the blend slider to change the collapsing object")
    harness.save_image(flattened, tmp_path / "04_matrix_flattened.png")

    # -- the race: one Play moves the five airplanes ---------------------------------------------
    race = f"{VISIBLE_PANEL} .anima-race"
    race_scene = page.locator(f"{race} .jupyter-threejs canvas").first
    race_scene.wait_for(state="visible")
    harness.screenshot(race_scene, tmp_path / "04_race_start.png")
    assert harness.count_drawn_pixels(harness.image_of(race_scene)) > 3000, "the race view is empty"
    harness.assert_play_moves(page, race, race_scene, tmp_path / "04_race_playing.png",
                              what="Play of the race")
    harness.screenshot(page.locator(race).first, tmp_path / "04_race_widget.png")

    harness.assert_no_error_outputs(page)
    harness.assert_clean_console(page)
