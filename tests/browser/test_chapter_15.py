"""Chapter 15 in a real browser: it runs clean, the particles draw, Play moves them, a slider
plus Recompute changes the scene, and the fireworks burst.

Frame rates are measured by ``benchmarks/bench_browser_fps.py``, not here.
Screenshots go to pytest's tmp dir (paths printed with -s); look at them after a change.
"""

from __future__ import annotations

import re

import harness
from harness import VISIBLE_PANEL

LAB = f"{VISIBLE_PANEL} .anima-particle-lab"
TUNNEL = f"{VISIBLE_PANEL} .anima-tunnel"
MOVED = 150


def _recompute(page):
    """Press Recompute; wait for the summary line to change."""
    summary = page.locator(f"{LAB} .anima-summary").first
    before = summary.text_content()
    page.locator(f"{LAB} .anima-recompute").first.click()
    page.wait_for_function("([el, text]) => el.textContent !== text",
                           arg=[summary.element_handle(), before], timeout=30000)


def _playing_frame(scene, good, what: str, timeout: float = 30.0):
    """A frame of the playing clip for which ``good(image)`` holds (waits for one)."""
    (image,) = harness.wait_until(
        lambda: [im] if good(im := harness.image_of(scene, still=False)) else [],
        timeout, what, scene.page)
    return image


def _last_frame(page, scene):
    """The clip's last frame, shown by the scrubber (the same moment of any two clips)."""
    harness.wait_for_kernel_settled(page)  # a Pause has moved the scrubber where it stopped
    harness.slide(page, f"{LAB} .anima-scrubber", "End", 1, "x > 1")
    harness.wait_for_kernel_settled(page)  # the kernel has drawn that frame
    return harness.image_of(scene)


def test_particles_chapter(page, tmp_path):
    harness.open_chapter(page, "15_particles")

    scene = page.locator(f"{LAB} .jupyter-threejs canvas").first
    harness.image_of(scene)
    page.locator(f"{LAB} .anima-play").first.click()
    a = _playing_frame(scene, lambda image: harness.count_drawn_pixels(image) > 1500,
                       "the fountain to fill with particles")
    b = harness.wait_for_picture_change(scene, a, MOVED, still=False, what="Play to move the particles")
    harness.save_image(b, tmp_path / "15_fountain_playing.png")
    page.locator(f"{LAB} .anima-pause").first.click()
    fountain = harness.count_drawn_pixels(_last_frame(page, scene))

    # emission rate x 3.6 (26 presses of 0.1): a denser fountain after Recompute
    harness.slide(page, f"{LAB} .anima-rate", "ArrowRight", 26, "x >= 3.55")  # the kernel has it
    _recompute(page)
    live = page.locator(f"{LAB} .anima-summary").first.text_content()
    print("dense fountain:", live)
    most = int(re.search(r"up to ([\d,]+) live", live).group(1).replace(",", ""))
    assert most > 15_000, f"emission rate x 3.6 should keep over 15,000 alive: {live}"
    dense = _last_frame(page, scene)
    harness.save_image(dense, tmp_path / "15_fountain_dense.png")
    assert harness.count_drawn_pixels(dense) > fountain, \
        "a higher emission rate should draw more particles (the last frames compared)"

    # the fireworks burst: the scene menu recomputes; play to the bursts
    page.locator(f"{LAB} .anima-scene select").first.select_option("fireworks")
    summary = page.locator(f"{LAB} .anima-summary").first
    page.wait_for_function("el => el.textContent.startsWith('fireworks')",
                           arg=summary.element_handle(), timeout=30000)
    scene = page.locator(f"{LAB} .jupyter-threejs canvas").first
    launch = harness.image_of(scene)
    page.locator(f"{LAB} .anima-play").first.click()
    burst = harness.wait_for_picture_change(scene, launch, 1500, timeout=30, still=False,
                                            what="the shells to burst (about 1.6 s into the clip)")
    page.locator(f"{LAB} .anima-pause").first.click()
    harness.save_image(burst, tmp_path / "15_fireworks.png")

    page.locator(f"{LAB} .anima-scene select").first.select_option("Figure 17.29")
    page.wait_for_function("el => el.textContent.startsWith('Figure 17.29')",
                           arg=summary.element_handle(), timeout=30000)
    scene = page.locator(f"{LAB} .jupyter-threejs canvas").first
    start = harness.image_of(scene)
    page.locator(f"{LAB} .anima-play").first.click()
    harness.wait_for_picture_change(scene, start, MOVED, still=False, what="Play of Figure 17.29")
    page.locator(f"{LAB} .anima-pause").first.click()
    harness.screenshot(scene, tmp_path / "15_figure_17_29.png")
    harness.screenshot(page.locator(LAB).first, tmp_path / "15_lab.png")

    figure = page.locator(f"{TUNNEL} img").first
    figure.scroll_into_view_if_needed()
    harness.screenshot(page.locator(TUNNEL).first, tmp_path / "15_tunnelling.png")
    assert min(figure.evaluate("img => [img.naturalWidth, img.naturalHeight]")) > 100

    harness.assert_no_error_outputs(page)
    harness.assert_clean_console(page)
