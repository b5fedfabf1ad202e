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
    before = harness.image_of(canvas)
    harness.save_image(before, tmp_path / "12_board_start.png")
    assert harness.count_drawn_pixels(before) > 2000, "the Life board did not draw"
    assert _status(page) == (0, 5)

    # paint a row of cells by dragging across the middle of the board
    box = canvas.bounding_box()
    y = box["y"] + 0.35 * box["height"]
    page.mouse.move(box["x"] + 0.35 * box["width"], y)
    page.mouse.down()
    for i in range(1, 11):  # one step at a time, each handled by the kernel, as a slow drag
        since = harness.kernel_traffic(page).mark()
        page.mouse.move(box["x"] + (0.35 + 0.03 * i) * box["width"], y)
        harness.wait_for_kernel_answers(page, since, what="the kernel to paint the cells of a drag step")
    page.mouse.up()
    page.wait_for_function(
        """sel => { const m = document.querySelector(sel).textContent.match(/population (\\d+)/);
                   return m && parseInt(m[1]) > 10; }""",
        arg=f"{BOARD} .anima-life-status", timeout=10000)
    painted = harness.wait_for_picture_change(canvas, before, 150,
                                              what="painting cells to change the board's picture")
    harness.save_image(painted, tmp_path / "12_board_painted.png")
    generation, population = _status(page)
    assert generation == 0 and population > 10

    # Play advances generations and the picture moves
    page.locator(f"{BOARD} .anima-life-play").first.click()
    page.wait_for_function(
        """sel => { const m = document.querySelector(sel).textContent.match(/generation (\\d+)/);
                   return m && parseInt(m[1]) >= 5; }""",
        arg=f"{BOARD} .anima-life-status", timeout=15000)
    a = harness.image_of(canvas, still=False)
    b = harness.wait_for_picture_change(canvas, a, 50, still=False, what="Play to change the board")
    harness.save_image(b, tmp_path / "12_board_playing.png")
    page.locator(f"{BOARD} .anima-life-pause").first.click()
    assert harness.changed_pixels(painted, b) > 150
    # Paused, the kernel goes quiet: a playing board sends a frame every generation.
    try:
        harness.wait_for_kernel_settled(page, timeout=15)
    except AssertionError as exc:
        raise AssertionError(f"Pause did not stop the board: {exc}") from None
    stopped = _status(page)[0]
    harness.wait_for_kernel_settled(page)
    assert _status(page)[0] == stopped, "Pause did not stop the board"

    # the 3D clouds draw and play
    scene = page.locator(f"{VISIBLE_PANEL} .anima-cloud-view .jupyter-threejs canvas").first
    scene_image = harness.image_of(scene)
    harness.save_image(scene_image, tmp_path / "12_clouds.png")
    assert harness.count_drawn_pixels(scene_image) > 2000, "the cloud view is empty"
    page.locator(f"{VISIBLE_PANEL} .anima-cloud-view .anima-play").first.click()
    later = harness.wait_for_picture_change(scene, scene_image, 150, still=False,
                                            what="Play to change the clouds")
    harness.save_image(later, tmp_path / "12_clouds_playing.png")
    page.locator(f"{VISIBLE_PANEL} .anima-cloud-view .anima-pause").first.click()

    harness.assert_no_error_outputs(page)
    harness.assert_clean_console(page)
