"""A kernel restart in the middle of a lab, then Run All again: the lab comes back whole.

A student who restarts the kernel (Kernel > Restart Kernel..., confirmed) while a lab is in
use and runs the chapter again must get the same chapter: every output renders with no
error and no "Error displaying widget", the views draw, and a slider still changes the
picture. Chapter 02's keyframe lab stands for them all: it has both kinds of view, an
interactive (ipympl) figure, the key editor, and a 3D scene.

Screenshots go to pytest's tmp dir (paths printed with -s); look at them after a change.
"""

from __future__ import annotations

import pytest

import harness
from harness import VISIBLE_PANEL

MOVED = 150  # changed pixels that count as "the picture changed"

#: chapter: (the lab, its slider, presses of ArrowLeft after the restart, the pictures that
#: the slider changes)
LABS = {
    "02_keyframing": (".anima-keyframe-lab", ".anima-tcb-slider", 20,
                      (".anima-key-editor-canvas", ".jupyter-threejs canvas")),
}


def _from_old_widgets(text: str, old_comms: set) -> bool:
    """Whether a console error is a widget from before the restart reaching for its comm.

    Lab disposes the old views as their cells run again; their models then try to send
    through comms that went with the old kernel ("Cannot send", from the disposed comm) or
    that the new kernel does not know ("Comm not found for comm id ...").
    """
    if text == "Cannot send":
        return True
    return text.startswith("Comm not found for comm id ") and text.split()[-1] in old_comms


def _pictures(page, lab: str, parts) -> list:
    return [page.locator(f"{VISIBLE_PANEL} {lab}").first.locator(part).first for part in parts]


@pytest.mark.parametrize("name", sorted(LABS))
def test_restart_in_the_middle_of_a_lab(page, name, tmp_path):
    lab, slider, presses, parts = LABS[name]
    harness.open_chapter(page, name)
    traffic = harness.kernel_traffic(page)
    harness.press_key(page, f"{VISIBLE_PANEL} {lab} {slider} .noUi-handle", "ArrowRight", 5)
    harness.assert_clean_console(page)
    harness.restart_kernel(page)  # with the lab's last change perhaps still on its way
    restarted = traffic.mark()

    harness.run_all_cells(page, marker=f"chapter {name[:2]} ready", timeout=120)
    rerun = harness.console_errors(page)
    old_comms = {m.content.get("comm_id") for m in traffic.messages[:restarted]
                 if not m.sent and m.msg_type == "comm_open"}
    unexpected = [text for text in rerun if not _from_old_widgets(text, old_comms)]
    assert not unexpected, "console errors while the chapter ran again:\n" + "\n".join(unexpected)
    harness.assert_no_error_outputs(page)
    harness.assert_no_kernel_errors(page, since=restarted)
    pictures = _pictures(page, lab, parts)
    for i, picture in enumerate(pictures):
        picture.wait_for(state="visible")
        image = harness.image_of(picture)
        harness.save_image(image, tmp_path / f"{name}_after_restart_{i}.png")
        assert harness.count_drawn_pixels(image) > 2000, f"{parts[i]} is empty after the restart"

    before = [harness.image_of(picture) for picture in pictures]
    readout = page.locator(f"{VISIBLE_PANEL} {lab} {slider} .widget-readout").first
    start = float(readout.text_content().replace("\u2212", "-"))
    harness.slide(page, f"{VISIBLE_PANEL} {lab} {slider}", "ArrowLeft", presses, f"x < {start}")
    for i, picture in enumerate(pictures):
        after = harness.wait_for_picture_change(
            picture, before[i], MOVED, what=f"the slider to change {parts[i]} after the restart")
        harness.save_image(after, tmp_path / f"{name}_slider_after_restart_{i}.png")
    harness.wait_for_kernel_settled(page)
    harness.assert_no_kernel_errors(page, since=restarted)
    harness.assert_no_error_outputs(page)
    later = harness.console_errors(page)[len(rerun):]
    assert not later, "console errors after the chapter ran again:\n" + "\n".join(later)
