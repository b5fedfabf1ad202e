"""Chapter 14 in a real browser: it runs clean, the flock and the turn-back scene draw, Play
moves the boids, and a slider plus Recompute changes the flock.

Frame rates are measured by ``benchmarks/bench_browser_fps.py``, not here.
Screenshots go to pytest's tmp dir (paths printed with -s); look at them after a change.
"""

from __future__ import annotations

import harness
from harness import VISIBLE_PANEL

LAB = f"{VISIBLE_PANEL} .anima-flock-lab"
TURNBACK = f"{VISIBLE_PANEL} .anima-turnback"
MOVED = 150

def test_flocking_chapter(page, tmp_path):
    harness.open_chapter(page, "14_flocking")
    harness.assert_figures_loaded(page, 1)

    # the turn-back comparison: both runs in one scene, one player
    pair = page.locator(f"{TURNBACK} .jupyter-threejs canvas")
    assert pair.count() == 1
    left = pair.nth(0)
    before = harness.image_of(left)
    harness.screenshot(page.locator(TURNBACK).first, tmp_path / "14_turnback_start.png")
    assert harness.count_drawn_pixels(before) > 300, "the turn-back scene is empty"
    page.locator(f"{TURNBACK} .anima-play").first.click()
    harness.wait_for_picture_change(left, before, MOVED, still=False,
                                    what="Play to move the turn-back flock")
    page.locator(f"{TURNBACK} .anima-pause").first.click()
    harness.wait_for_kernel_settled(page)  # Pause has drawn the frame where the clip stopped
    after = harness.image_of(left)
    harness.screenshot(page.locator(TURNBACK).first, tmp_path / "14_turnback_later.png")
    assert harness.changed_pixels(before, after) > MOVED, "Pause went back to the first frame"

    # the lab: the flock draws, Play moves it
    scene = page.locator(f"{LAB} .jupyter-threejs canvas").first
    start = harness.image_of(scene)
    harness.save_image(start, tmp_path / "14_flock_start.png")
    assert harness.count_drawn_pixels(start) > 3000, "the flock scene is empty"
    harness.assert_play_moves(page, LAB, scene, tmp_path / "14_flock_playing.png", MOVED,
                              what="Play of the flock")

    # 20 presses of 10 boids: 500 boids, then Recompute changes the flock
    harness.slide(page, f"{LAB} .anima-count", "ArrowRight", 20, "x === 500")
    page.locator(f"{LAB} .anima-recompute").first.click()
    summary = page.locator(f"{LAB} .anima-summary").first
    page.wait_for_function("el => el.textContent.includes('500 boids')",
                           arg=summary.element_handle(), timeout=30000)
    bigger = harness.wait_for_picture_change(scene, start, MOVED, what="Recompute to change the flock")
    harness.save_image(bigger, tmp_path / "14_flock_500.png")
    assert harness.count_drawn_pixels(bigger) > harness.count_drawn_pixels(start), \
        "500 boids should cover more of the picture than 300"
    message = page.locator(f"{LAB} .anima-message").first
    assert message.text_content().strip() == "", f"unexpected message: {message.text_content()}"
    harness.screenshot(page.locator(LAB).first, tmp_path / "14_lab.png")

    harness.assert_no_error_outputs(page)
    harness.assert_clean_console(page)
