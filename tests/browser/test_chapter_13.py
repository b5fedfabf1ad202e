"""Chapter 13 in a real browser: it runs clean, the 3D plant draws, editing the angle redraws
it, and Play animates its growth.

Screenshots go to pytest's tmp dir (paths printed with -s); look at them after a change.
"""

from __future__ import annotations

import harness
from harness import VISIBLE_PANEL

LAB = f"{VISIBLE_PANEL} .anima-plant-lab"
MOVED = 150


def test_lsystems_chapter(page, tmp_path):
    harness.open_chapter(page, "13_lsystems")
    harness.assert_figures_loaded(page, 5)

    scene = page.locator(f"{LAB} .jupyter-threejs canvas").first
    grown = harness.image_of(scene)
    harness.save_image(grown, tmp_path / "13_plant.png")
    assert harness.count_drawn_pixels(grown) > 3000, "the 3D plant is empty"

    # edit the angle: 20 key presses of 0.5 degrees on the slider
    harness.assert_slider_changes(page, f"{LAB} .anima-plant-angle", scene,
                                  tmp_path / "13_plant_angle.png", times=20, until="x >= 32.4",
                                  at_least=MOVED, what="changing the angle")
    message = page.locator(f"{LAB} .anima-message").first
    assert message.text_content().strip() == "", f"unexpected message: {message.text_content()}"

    # play the growth: the picture changes from one moment to the next
    harness.wait_for_kernel_settled(page)  # the growth clip of the edited plant has arrived
    edited = harness.image_of(scene)
    page.locator(f"{LAB} .anima-play").first.click()
    a = harness.wait_for_picture_change(scene, edited, MOVED, still=False,
                                        what="Play to restart the growth")
    harness.save_image(a, tmp_path / "13_growing_a.png")
    b = harness.wait_for_picture_change(scene, a, MOVED, still=False, what="Play to animate the growth")
    harness.save_image(b, tmp_path / "13_growing_b.png")
    page.locator(f"{LAB} .anima-pause").first.click()
    assert harness.count_drawn_pixels(a) < harness.count_drawn_pixels(edited), \
        "the growth did not start from a younger (smaller) plant"

    harness.assert_no_error_outputs(page)
    harness.assert_clean_console(page)
