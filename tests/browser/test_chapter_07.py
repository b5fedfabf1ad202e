"""Chapter 07 in a real browser: it runs clean, both skinned arms draw, the elbow slider bends
them, the twist slider pinches the smooth wrist, and the bulge toggle changes the elbow.

Screenshots go to pytest's tmp dir (paths printed with -s); look at them after a change: both
arms must be in view, coloured by their weights, and the bend must read as an elbow.
"""

from __future__ import annotations

import harness
from harness import VISIBLE_PANEL

MOVED = 150  # changed pixels that count as "the picture changed"


def test_skinning_chapter(page, tmp_path):
    harness.open_chapter(page, "07_skinning")

    harness.assert_figures_loaded(page, 2)

    lab = page.locator(f"{VISIBLE_PANEL} .anima-skinning").first
    scene = lab.locator(".jupyter-threejs canvas").first
    scene.wait_for(state="visible")
    before = harness.image_of(scene)
    harness.save_image(before, tmp_path / "07_skin_90.png")
    assert harness.count_drawn_pixels(before) > 6000, "the skinning view is empty"
    readout = lab.locator(".anima-skin-readout").first
    old = readout.text_content()

    # -- the elbow slider bends both skins -----------------------------------------------------
    harness.press_key(page, f"{VISIBLE_PANEL} .anima-skin-elbow .noUi-handle", "ArrowRight", 40)  # 90 -> 130
    page.wait_for_function("([el, old]) => el.textContent !== old && el.textContent.includes('collapsing')",
                           arg=[readout.element_handle(), old], timeout=10000)
    bent = harness.wait_for_picture_change(scene, before, MOVED, what="the elbow slider to bend the skin")
    harness.save_image(bent, tmp_path / "07_skin_130.png")

    # -- the bulge toggle restores the elbow -------------------------------------------------------
    lab.locator(".anima-skin-bulge input").first.check()
    page.wait_for_function("el => el.textContent.includes('with the bulge')",
                           arg=readout.element_handle(), timeout=10000)
    bulged = harness.wait_for_picture_change(scene, bent, 50, what="the bulge to change the smooth elbow")
    harness.save_image(bulged, tmp_path / "07_skin_bulge.png")

    # -- the twist slider makes the candy wrapper -------------------------------------------------
    harness.press_key(page, f"{VISIBLE_PANEL} .anima-skin-twist .noUi-handle", "End", 1)
    page.wait_for_function("el => el.textContent.includes('candy wrapper')",
                           arg=readout.element_handle(), timeout=10000)
    twisted = harness.wait_for_picture_change(scene, bulged, MOVED, what="the twist to show")
    harness.save_image(twisted, tmp_path / "07_skin_twist.png")
    harness.screenshot(lab, tmp_path / "07_skin_widget.png")

    harness.assert_no_error_outputs(page)
    harness.assert_clean_console(page)
