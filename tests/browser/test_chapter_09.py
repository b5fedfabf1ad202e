"""Chapter 09 in a real browser: it runs clean and its figures load; the capture stage reacts
to its camera count and noise sliders and its occlusion box; the cleaned walk plays beside the
skating one, the retargeted walk beside the performer, and a real BVH capture plays.

Screenshots go to pytest's tmp dir (paths printed with -s); look at them after a change: the
figures, cameras and markers must be in view.
"""

from __future__ import annotations

import harness
from harness import VISIBLE_PANEL

MOVED = 150  # changed pixels that count as "the picture changed"


def _scene(page, lab: str, nth: int = 0):
    scene = page.locator(f"{lab} .jupyter-threejs canvas").nth(nth)
    scene.scroll_into_view_if_needed()
    scene.wait_for(state="visible")
    return scene


def test_motion_capture_chapter(page, tmp_path):
    harness.open_chapter(page, "09_motion_capture", timeout=180)
    harness.assert_figures_loaded(page, 6)

    # -- the capture stage: fewer cameras, more noise, the body hiding markers ------------------
    stage = f"{VISIBLE_PANEL} .anima-capture-stage"
    scene = _scene(page, stage)
    assert harness.count_drawn_pixels(harness.image_of(scene)) > 6000, "the stage is empty"
    readout = page.locator(f"{stage} .anima-stage-readout").first
    before = readout.inner_text()
    harness.assert_slider_changes(page, f"{stage} .anima-stage-cameras", scene,
                                  tmp_path / "09_two_cameras.png", times=2, until="x <= 2",
                                  key="ArrowLeft", what="the cameras slider")
    page.wait_for_function("([el, old]) => el.textContent !== old",
                           arg=[readout.element_handle(), before], timeout=20000)
    assert "2 cameras" in readout.inner_text()
    harness.assert_slider_changes(page, f"{stage} .anima-stage-noise", scene,
                                  tmp_path / "09_noisy.png", times=30, until="x >= 3",
                                  at_least=10, what="the noise slider")
    shown = harness.image_of(scene)
    page.locator(f"{stage} .anima-stage-occlusion input").first.click()
    harness.wait_for_picture_change(scene, shown, 20, what="the occlusion box")

    # -- clips side by side: skating and cleaned, performer and retargeted, a real capture ------
    for name in ("cleaned", "retargeted", "real-bvh"):
        view = f"{VISIBLE_PANEL} .anima-clips-{name}"
        harness.assert_play_moves(page, view, _scene(page, view), tmp_path / f"09_{name}.png",
                                  MOVED, what=f"the {name} clips' Play")

    harness.assert_no_kernel_errors(page)
    harness.assert_no_error_outputs(page)
    harness.assert_clean_console(page)
