"""Chapter 06 in a real browser: it runs clean, the IK figure draws, moving the target slider
re-solves and redraws the arm, Play replays the iterations (the ghost chain moves), the FK
stack view steps, and the planted-feet figure draws.

Screenshots go to pytest's tmp dir (paths printed with -s); look at them after a change: the
figure must fill the view, bones must read as limbs and the red target must stand out.
"""

from __future__ import annotations

import harness
from harness import VISIBLE_PANEL

MOVED = 150  # changed pixels that count as "the picture changed"


def _text(page, selector: str) -> str:
    return page.locator(selector).first.text_content() or ""


def test_skeletons_ik_chapter(page, tmp_path):
    harness.open_chapter(page, "06_skeletons_ik")

    harness.assert_figures_loaded(page, 4)

    # -- the IK lab: draws, follows the target slider ---------------------------------------------
    root = page.locator(f"{VISIBLE_PANEL} .anima-ik").first
    scene = root.locator(".jupyter-threejs canvas").first
    scene.wait_for(state="visible")
    before = harness.image_of(scene)
    harness.save_image(before, tmp_path / "06_ik_start.png")
    assert harness.count_drawn_pixels(before) > 4000, "the IK view is empty"
    status = root.locator(".anima-ik-status").first
    assert "converged" in (status.text_content() or "")
    old_status = status.text_content()

    harness.press_key(page, f"{VISIBLE_PANEL} .anima-ik .anima-ik-x .noUi-handle", "ArrowLeft", 12)
    page.wait_for_function("([el, old]) => el.textContent !== old",
                           arg=[status.element_handle(), old_status], timeout=10000)
    moved = harness.wait_for_picture_change(scene, before, MOVED,
                                            what="moving the target slider to redraw the arm")
    harness.save_image(moved, tmp_path / "06_ik_target_moved.png")

    # -- Play replays the iterations: the ghost walks from the start pose to the solution -------
    harness.wait_for_kernel_settled(page)  # the replay clip of the new solve has arrived
    start_frame = harness.image_of(scene)
    root.locator(".anima-play").first.click()
    replayed = harness.wait_for_picture_change(scene, start_frame, MOVED, still=False,
                                               what="Play to move the ghost chain")
    harness.save_image(replayed, tmp_path / "06_ik_replayed.png")
    harness.screenshot(root, tmp_path / "06_ik_widget.png")

    # -- the solver menu: CCD re-solves ----------------------------------------------------------
    root.locator(".anima-ik-method select").first.select_option(label="CCD")
    page.wait_for_function("el => el.textContent.includes('ccd')",
                           arg=status.element_handle(), timeout=10000)

    # -- a double-click on the plane through the target moves the target there ------------------
    x_readout = root.locator(".anima-ik-x .widget-readout").first
    old_x = x_readout.text_content()
    scene.scroll_into_view_if_needed()
    box = scene.bounding_box()
    scene.dblclick(position={"x": box["width"] * 0.40, "y": box["height"] * 0.45})
    page.wait_for_function("([el, old]) => el.textContent !== old",
                           arg=[x_readout.element_handle(), old_x], timeout=10000)
    harness.wait_for_kernel_settled(page)  # the re-solve for the picked target has arrived
    harness.screenshot(scene, tmp_path / "06_ik_picked.png")

    # -- the FK stack steps ------------------------------------------------------------------------
    fk = page.locator(f"{VISIBLE_PANEL} .anima-fk").first
    readout = fk.locator(".anima-fk-readout").first
    old = readout.text_content()
    harness.press_key(page, f"{VISIBLE_PANEL} .anima-fk-step .noUi-handle", "ArrowRight", 3)
    page.wait_for_function("([el, old]) => el.textContent !== old",
                           arg=[readout.element_handle(), old], timeout=10000)
    harness.screenshot(fk, tmp_path / "06_fk_stack.png")
    assert "step 12" in (readout.text_content() or "")

    # -- the planted feet ----------------------------------------------------------------------
    feet = page.locator(f"{VISIBLE_PANEL} .anima-ik").nth(1)
    feet_scene = feet.locator(".jupyter-threejs canvas").first
    feet_scene.wait_for(state="visible")
    feet_image = harness.image_of(feet_scene)
    harness.save_image(feet_image, tmp_path / "06_feet_planted.png")
    assert harness.count_drawn_pixels(feet_image) > 4000, "the feet view is empty"
    assert "converged" in (feet.locator(".anima-ik-status").first.text_content() or "")

    harness.assert_no_error_outputs(page)
    harness.assert_clean_console(page)
