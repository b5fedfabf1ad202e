"""Chapter 08 in a real browser: it runs clean, the face draws, an action-unit slider (AU12
lip corner puller) moves the face through three.js morph targets, the jaw drop opens the
mouth, the keyed expression view's Play turns the head, blinks and smiles, and the lip-sync
Play animates the mouth.

Screenshots go to pytest's tmp dir (paths printed with -s); look at them after a change: the
face must fill the view in a front three-quarter view and a smile must read as a smile.
"""

from __future__ import annotations

import harness
from harness import VISIBLE_PANEL

MOVED = 150  # changed pixels that count as "the picture changed"


def test_face_chapter(page, tmp_path):
    harness.open_chapter(page, "08_facial_animation", timeout=150)

    lab = page.locator(f"{VISIBLE_PANEL} .anima-face-lab").first
    scene = lab.locator(".jupyter-threejs canvas").first
    scene.wait_for(state="visible")
    scene.scroll_into_view_if_needed()
    neutral = harness.image_of(scene)
    harness.save_image(neutral, tmp_path / "08_face_neutral.png")
    assert harness.count_drawn_pixels(neutral) > 20000, "the face view is empty"
    readout = lab.locator(".anima-face-readout").first

    # -- AU12 (lip corner puller, both sides together): a smile, by morph targets -------------
    old = readout.text_content()
    harness.press_key(page, f"{VISIBLE_PANEL} .anima-au-au12l .noUi-handle", "End", 1)
    page.wait_for_function("([el, old]) => el.textContent !== old && el.textContent.includes('AU12R 1.00')",
                           arg=[readout.element_handle(), old], timeout=10000)
    assert "morph targets blended by three.js" in readout.text_content()
    smile = harness.wait_for_picture_change(scene, neutral, MOVED, what="the AU12 slider to move the face")
    harness.save_image(smile, tmp_path / "08_face_au12.png")

    # -- AU6 (cheek raiser) with AU12: the Duchenne smile -------------------------------------
    headers = lab.locator(".jupyter-widget-Collapse-header")  # brows/eyes, nose/cheeks, mouth/jaw
    headers.nth(1).click()
    old = readout.text_content()
    harness.press_key(page, f"{VISIBLE_PANEL} .anima-au-au6l .noUi-handle", "End", 1)
    page.wait_for_function("([el, old]) => el.textContent !== old && el.textContent.includes('AU6R 1.00')",
                           arg=[readout.element_handle(), old], timeout=10000)
    harness.wait_for_kernel_settled(page)  # the face with AU6 has arrived
    smile = harness.image_of(scene)
    harness.save_image(smile, tmp_path / "08_face_au6_12.png")
    headers.nth(2).click()  # back to the mouth and jaw

    # -- AU26 jaw drop opens the mouth --------------------------------------------------------
    old = readout.text_content()
    harness.press_key(page, f"{VISIBLE_PANEL} .anima-au-au26 .noUi-handle", "End", 1)
    page.wait_for_function("([el, old]) => el.textContent !== old && el.textContent.includes('AU26 1.00')",
                           arg=[readout.element_handle(), old], timeout=10000)
    jaw = harness.wait_for_picture_change(scene, smile, MOVED, what="the AU26 slider to open the jaw")
    harness.save_image(jaw, tmp_path / "08_face_au12_26.png")
    harness.screenshot(lab, tmp_path / "08_face_lab.png")

    # -- keyed expressive parameters: Play turns the head and smiles ------------------------
    keyed = page.locator(f"{VISIBLE_PANEL} .anima-expression-keys").first
    view = keyed.locator(".jupyter-threejs canvas").first
    view.scroll_into_view_if_needed()
    view.hover()
    start = harness.image_of(view)
    harness.save_image(start, tmp_path / "08_keys_start.png")
    assert harness.count_drawn_pixels(start) > 20000, "the keyed-expression view is empty"
    keyed.locator(".anima-play").first.click()
    turned = harness.wait_for_picture_change(view, start, 20 * MOVED, still=False,
                                             what="keyed-expression Play to turn the head")
    harness.save_image(turned, tmp_path / "08_keys_playing.png")
    keyed.locator(".anima-pause").first.click()
    harness.wait_for_kernel_settled(page)  # the kernel timer has stopped moving the scrubber
    harness.slide(page, f"{VISIBLE_PANEL} .anima-expression-keys .anima-scrubber", "Home", 1, "x === 0")
    harness.slide(page, f"{VISIBLE_PANEL} .anima-expression-keys .anima-scrubber", "ArrowRight", 63,
                  "x >= 2.09")
    harness.wait_for_kernel_settled(page)
    harness.screenshot(view, tmp_path / "08_keys_2s1.png")  # head turned right, full smile
    harness.screenshot(keyed, tmp_path / "08_keys_view.png")

    # -- lip sync: Play runs the clip (the timeline follows it); at "OW" the mouth is open -----
    # The clip lasts 1.57 s, about as long as a few screenshots take under load, so the
    # picture is checked on the scrubber (deterministic) and Play by its timeline.
    lips = page.locator(f"{VISIBLE_PANEL} .anima-lipsync").first
    mouth = lips.locator(".jupyter-threejs canvas").first
    scrubber = f"{VISIBLE_PANEL} .anima-lipsync .anima-scrubber"
    readout = lips.locator(".anima-scrubber .widget-readout").first
    mouth.scroll_into_view_if_needed()
    mouth.hover()  # pythreejs shares 8 WebGL contexts; a view that lost one thaws on mouse-over
    harness.slide(page, scrubber, "Home", 1, "x === 0")
    harness.wait_for_kernel_settled(page)
    rest = harness.image_of(mouth)
    harness.save_image(rest, tmp_path / "08_lips_rest.png")
    assert harness.count_drawn_pixels(rest) > 20000, "the lip-sync view is empty"
    lips.locator(".anima-play").first.click()
    page.wait_for_function("el => parseFloat(el.textContent) > 0.1", arg=readout.element_handle(),
                           timeout=10000)  # the kernel timer runs and moves the timeline
    # ... to the end of the clip: 1.56 s of kernel timer ticks, which a loaded machine can
    # stretch several times over, so the bound is generous (it is a state, not a time)
    page.wait_for_function("el => parseFloat(el.textContent) >= 1.56", arg=readout.element_handle(),
                           timeout=60000)
    harness.slide(page, scrubber, "Home", 1, "x === 0")  # back to the closed mouth
    harness.wait_for_kernel_idle(page)
    harness.assert_slider_changes(page, scrubber, mouth, tmp_path / "08_lips_ow.png", times=16,
                                  until="x >= 0.53", at_least=MOVED,
                                  what='the scrubber at "OW" (0.53 s)')

    harness.assert_no_error_outputs(page)
    harness.assert_clean_console(page)
