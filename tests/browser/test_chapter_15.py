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


def test_particles_chapter(page, tmp_path):
    harness.open_chapter(page, "15_particles")

    scene = page.locator(f"{LAB} .jupyter-threejs canvas").first
    scene.scroll_into_view_if_needed()
    page.wait_for_timeout(800)
    page.locator(f"{LAB} .anima-play").first.click()
    page.wait_for_timeout(1500)
    a = harness.image_of(scene, settle_ms=0)
    page.wait_for_timeout(600)
    b = harness.image_of(scene, settle_ms=0)
    harness.screenshot(scene, tmp_path / "15_fountain_playing.png", settle_ms=0)
    page.locator(f"{LAB} .anima-pause").first.click()
    assert harness.count_drawn_pixels(b) > 1500, "the fountain is empty"
    assert harness.changed_pixels(a, b) > MOVED, "Play did not move the particles"

    # emission rate x 3.6 (26 presses of 0.1): a denser fountain after Recompute
    harness.slide(page, f"{LAB} .anima-rate", "ArrowRight", 26, "x >= 3.55")
    page.wait_for_timeout(600)  # let the slider's last value reach the kernel
    harness.wait_for_kernel_idle(page)
    _recompute(page)
    live = page.locator(f"{LAB} .anima-summary").first.text_content()
    print("dense fountain:", live)
    most = int(re.search(r"up to ([\d,]+) live", live).group(1).replace(",", ""))
    assert most > 15_000, f"emission rate x 3.6 should keep over 15,000 alive: {live}"
    page.locator(f"{LAB} .anima-play").first.click()
    page.wait_for_timeout(2100)
    dense = harness.image_of(scene, settle_ms=0)
    page.locator(f"{LAB} .anima-pause").first.click()
    harness.screenshot(scene, tmp_path / "15_fountain_dense.png", settle_ms=0)
    assert harness.count_drawn_pixels(dense) > harness.count_drawn_pixels(b), \
        "a higher emission rate should draw more particles"

    # the fireworks burst: the scene menu recomputes; play to the bursts
    page.locator(f"{LAB} .anima-scene select").first.select_option("fireworks")
    summary = page.locator(f"{LAB} .anima-summary").first
    page.wait_for_function("el => el.textContent.startsWith('fireworks')",
                           arg=summary.element_handle(), timeout=30000)
    scene = page.locator(f"{LAB} .jupyter-threejs canvas").first
    scene.scroll_into_view_if_needed()
    launch = harness.image_of(scene, settle_ms=800)
    page.locator(f"{LAB} .anima-play").first.click()
    sparks = 0
    for _ in range(40):  # the shells burst after about 1.6 s of the clip
        page.wait_for_timeout(200)
        burst = harness.image_of(scene, settle_ms=0)
        if (sparks := harness.changed_pixels(launch, burst)) > 1500:
            break
    page.locator(f"{LAB} .anima-pause").first.click()
    harness.screenshot(scene, tmp_path / "15_fireworks.png")
    assert sparks > 1500, f"no fireworks to be seen ({sparks} px changed)"

    page.locator(f"{LAB} .anima-scene select").first.select_option("Figure 17.29")
    page.wait_for_function("el => el.textContent.startsWith('Figure 17.29')",
                           arg=summary.element_handle(), timeout=30000)
    scene = page.locator(f"{LAB} .jupyter-threejs canvas").first
    page.locator(f"{LAB} .anima-play").first.click()
    page.wait_for_timeout(2500)
    page.locator(f"{LAB} .anima-pause").first.click()
    harness.screenshot(scene, tmp_path / "15_figure_17_29.png")
    harness.screenshot(page.locator(LAB).first, tmp_path / "15_lab.png")

    figure = page.locator(f"{TUNNEL} img").first
    figure.scroll_into_view_if_needed()
    harness.screenshot(page.locator(TUNNEL).first, tmp_path / "15_tunnelling.png")
    assert min(figure.evaluate("img => [img.naturalWidth, img.naturalHeight]")) > 100

    harness.assert_no_error_outputs(page)
    harness.assert_clean_console(page)
