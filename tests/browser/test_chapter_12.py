"""Chapter 12 in a real browser: it runs clean, the Life board responds to the mouse and to
Play, and the cloud automaton draws and plays in 3D.

Screenshots go to pytest's tmp dir (paths printed with -s); look at them after a change.
"""

from __future__ import annotations

import re

import harness
from harness import VISIBLE_PANEL

BOARD = f"{VISIBLE_PANEL} .anima-life-board"


def _status(page) -> tuple[int, int]:
    text = page.locator(f"{BOARD} .anima-life-status").first.text_content()
    generation, population = re.search(r"generation (\d+) · population (\d+)", text).groups()
    return int(generation), int(population)


def test_cellular_automata_chapter(page, tmp_path):
    harness.open_chapter(page, "12_cellular_automata")
    harness.assert_figures_loaded(page, 5)

    canvas = page.locator(f"{BOARD} .anima-life-canvas").first
    canvas.scroll_into_view_if_needed()
    page.wait_for_function(  # ipympl sizes its canvas when the first image arrives
        "el => { const c = el.querySelector('canvas'); return c && c.width > 100 && c.height > 100; }",
        arg=canvas.element_handle(), timeout=15000)
    page.wait_for_timeout(500)
    before = harness.image_of(canvas)
    harness.screenshot(canvas, tmp_path / "12_board_start.png")
    assert harness.count_drawn_pixels(before) > 2000, "the Life board did not draw"
    assert _status(page) == (0, 5)

    # paint a row of cells by dragging across the middle of the board
    box = canvas.bounding_box()
    y = box["y"] + 0.35 * box["height"]
    page.mouse.move(box["x"] + 0.35 * box["width"], y)
    page.mouse.down()
    for i in range(1, 11):
        page.mouse.move(box["x"] + (0.35 + 0.03 * i) * box["width"], y)
        page.wait_for_timeout(60)
    page.mouse.up()
    page.wait_for_function(
        """sel => { const m = document.querySelector(sel).textContent.match(/population (\\d+)/);
                   return m && parseInt(m[1]) > 10; }""",
        arg=f"{BOARD} .anima-life-status", timeout=10000)
    page.wait_for_timeout(600)
    painted = harness.image_of(canvas)
    harness.screenshot(canvas, tmp_path / "12_board_painted.png")
    assert harness.changed_pixels(before, painted) > 150, "clicking the board did not change its picture"
    generation, population = _status(page)
    assert generation == 0 and population > 10

    # Play advances generations and the picture moves
    page.locator(f"{BOARD} .anima-life-play").first.click()
    page.wait_for_function(
        """sel => { const m = document.querySelector(sel).textContent.match(/generation (\\d+)/);
                   return m && parseInt(m[1]) >= 5; }""",
        arg=f"{BOARD} .anima-life-status", timeout=15000)
    a = harness.image_of(canvas, settle_ms=0)
    page.wait_for_timeout(700)
    b = harness.image_of(canvas, settle_ms=0)
    harness.screenshot(canvas, tmp_path / "12_board_playing.png")
    page.locator(f"{BOARD} .anima-life-pause").first.click()
    assert harness.changed_pixels(a, b) > 50, "Play did not change the board"
    assert harness.changed_pixels(painted, b) > 150
    page.wait_for_timeout(400)
    stopped = _status(page)[0]
    page.wait_for_timeout(800)
    assert _status(page)[0] == stopped, "Pause did not stop the board"

    # the 3D clouds draw and play
    scene = page.locator(f"{VISIBLE_PANEL} .anima-cloud-view .jupyter-threejs canvas").first
    scene.scroll_into_view_if_needed()
    page.wait_for_timeout(800)
    harness.screenshot(scene, tmp_path / "12_clouds.png")
    assert harness.count_drawn_pixels(scene_image := harness.image_of(scene)) > 2000, "the cloud view is empty"
    page.locator(f"{VISIBLE_PANEL} .anima-cloud-view .anima-play").first.click()
    page.wait_for_timeout(1300)
    later = harness.image_of(scene, settle_ms=0)
    harness.screenshot(scene, tmp_path / "12_clouds_playing.png", settle_ms=0)
    assert harness.changed_pixels(scene_image, later) > 150, "Play did not change the clouds"
    page.locator(f"{VISIBLE_PANEL} .anima-cloud-view .anima-pause").first.click()

    harness.assert_no_error_outputs(page)
    harness.assert_clean_console(page)
