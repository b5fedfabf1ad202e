"""Every chapter in a real browser: it runs clean, its views draw, and its controls act.

Screenshots go to pytest's tmp dir (paths printed with -s); look at them after a change.
"""

from __future__ import annotations

import harness
from harness import VISIBLE_PANEL

MOVED = 150  # changed pixels that count as "the picture changed"


def test_welcome_chapter(page, tmp_path):
    harness.open_chapter(page, "00_welcome")
    canvas = page.locator(f"{VISIBLE_PANEL} .jupyter-threejs canvas").first
    image = harness.image_of(canvas)
    harness.save_image(image, tmp_path / "00_viewer.png")
    assert harness.count_drawn_pixels(image) >= 2000, "the welcome 3D view is empty"
    harness.assert_play_moves(page, VISIBLE_PANEL, canvas, tmp_path / "00_playing.png", MOVED,
                              what="00: Play")
    harness.assert_clean_console(page)


def test_keyframing_chapter(page, tmp_path):
    harness.open_chapter(page, "02_keyframing")
    harness.assert_figures_loaded(page, 6)

    lab = f"{VISIBLE_PANEL} .anima-keyframe-lab"
    curve = page.locator(f"{lab} .anima-key-editor-canvas").first
    scene = page.locator(f"{lab} .jupyter-threejs canvas").first
    curve.wait_for(state="visible")
    scene.wait_for(state="visible")
    curve.scroll_into_view_if_needed()
    page.wait_for_function(  # ipympl sizes its canvas when the first image arrives
        "el => { const c = el.querySelector('canvas'); return c && c.width > 100 && c.height > 100; }",
        arg=curve.element_handle(), timeout=15000)
    curve_before = harness.image_of(curve)
    scene_before = harness.image_of(scene)
    harness.save_image(curve_before, tmp_path / "02_editor_before.png")
    harness.save_image(scene_before, tmp_path / "02_scene_before.png")
    assert harness.count_drawn_pixels(curve_before) > 3000, "the key editor's figure is empty"
    assert harness.count_drawn_pixels(scene_before) > 2000, "the keyframing 3D view is empty"

    # Move the tension slider of the selected (middle) key by keyboard: 20 steps of 0.05.
    harness.slide(page, f"{lab} .anima-tcb-slider", "ArrowRight", 20, "x >= 0.99")
    curve_after = harness.wait_for_picture_change(curve, curve_before, MOVED,
                                                  what="tension to change the plotted curve")
    scene_after = harness.wait_for_picture_change(scene, scene_before, MOVED,
                                                  what="tension to change the 3D path")
    harness.save_image(curve_after, tmp_path / "02_editor_tension1.png")
    harness.save_image(scene_after, tmp_path / "02_scene_tension1.png")
    message = page.locator(f"{lab} .anima-message").first
    assert message.text_content().strip() == "", f"unexpected message: {message.text_content()}"

    harness.assert_play_moves(page, lab, scene, tmp_path / "02_playing.png", MOVED,
                              what="02: Play")
    _edit_keys_by_mouse(page, lab, curve, tmp_path)
    harness.assert_no_error_outputs(page)
    harness.assert_clean_console(page)


def _wait_for_label(page, label, text):
    page.wait_for_function("([el, text]) => el.textContent.includes(text)",
                           arg=[label.element_handle(), text], timeout=8000)


def _edit_keys_by_mouse(page, lab, curve, tmp_path):
    """Drag the selected key, double-click to add one, delete it: a student's mouse."""
    label = page.locator(f"{lab} .anima-key-editor .widget-html-content").first
    before = harness.image_of(curve)
    height, width = before.shape[:2]
    # the selected key is the orange disc in the upper (curve) axes; the speed curve, also
    # orange, is in the lower axes
    found = harness.color_centroid(before, (0xC4, 0x51, 0x2B), rows=slice(0, int(0.5 * height)))
    assert found is not None, "no selected key found in the key editor"
    box = curve.bounding_box()
    x, y = box["x"] + found[0], box["y"] + found[1]
    page.mouse.move(x, y)
    page.mouse.down()
    page.mouse.move(x + 25, y - 35, steps=8)
    page.mouse.up()
    _wait_for_label(page, label, "key 2")
    page.wait_for_function("el => !el.textContent.includes('t = 2.000 s')",
                           arg=label.element_handle(), timeout=8000)  # dragged later in time
    harness.wait_for_kernel_settled(page)  # the whole frame after the drag's quick ones
    dragged = harness.wait_for_picture_change(curve, before, MOVED, what="dragging a key to move the curve")
    harness.save_image(dragged, tmp_path / "02_editor_dragged.png")

    # between the last two keys (t = 3 and 4 of 0..4), far from both
    page.mouse.dblclick(box["x"] + 0.74 * width, box["y"] + 0.3 * height)
    _wait_for_label(page, label, "key 4")
    harness.wait_for_kernel_settled(page)
    added = harness.wait_for_picture_change(curve, dragged, MOVED, what="the added key to change the curve")
    harness.save_image(added, tmp_path / "02_editor_added.png")

    page.locator(f"{lab} .anima-key-editor button", has_text="Delete key").first.click()
    _wait_for_label(page, label, "key 4")  # the old last key moves into the freed index
    page.wait_for_function("el => el.textContent.includes('t = 4.000 s')",
                           arg=label.element_handle(), timeout=8000)
    harness.wait_for_kernel_settled(page)
    deleted = harness.wait_for_picture_change(curve, added, MOVED,
                                              what="deleting the key to change the curve")
    assert harness.changed_pixels(dragged, deleted) < harness.changed_pixels(dragged, added), \
        "after deleting the added key the curve should be back near the dragged one"
