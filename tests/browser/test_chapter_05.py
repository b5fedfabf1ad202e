"""Chapter 05 in a real browser: it runs clean and its figures load; the global deformers'
twist slider and order menu reshape the bar and the keyed twist plays; a pulled vertex moves
the mesh, and the straight-line metric drags the folded strip's far sheet; a lattice point
moved by its slider moves the object, and the bulge tool plays.

Screenshots go to pytest's tmp dir (paths printed with -s); look at them after a change: each
object must be in view and visibly deformed.
"""

from __future__ import annotations

import harness
from harness import VISIBLE_PANEL

MOVED = 150  # changed pixels that count as "the picture changed"


def _scene(page, lab: str):
    scene = page.locator(f"{lab} .jupyter-threejs canvas").first
    scene.scroll_into_view_if_needed()
    scene.wait_for(state="visible")
    return scene


def test_deformations_chapter(page, tmp_path):
    harness.open_chapter(page, "05_deformations")
    harness.assert_figures_loaded(page, 5)
    figures = page.locator(f"{VISIBLE_PANEL} .jp-OutputArea-output img")
    harness.screenshot(figures.nth(3), tmp_path / "05_falloff.png")

    # -- global deformers: the twist slider and the order menu reshape the bar ---------------
    lab = f"{VISIBLE_PANEL} .anima-global-deform"
    scene = _scene(page, lab)
    assert harness.count_drawn_pixels(harness.image_of(scene)) > 6000, "the deformers' view is empty"
    _, twisted = harness.assert_slider_changes(page, f"{lab} .anima-deform-twist", scene,
                                               tmp_path / "05_twist.png", times=60, until="x >= 120",
                                               what="the twist slider")
    page.locator(f"{lab} .anima-deform-order select").first.select_option(label="bend, twist, taper")
    reordered = harness.wait_for_picture_change(scene, twisted, MOVED, what="the order menu")
    harness.save_image(reordered, tmp_path / "05_reordered.png")

    # -- the keyed twist plays -----------------------------------------------------------------
    keyed = f"{VISIBLE_PANEL} .anima-keyed-twist"
    harness.assert_play_moves(page, keyed, _scene(page, keyed), tmp_path / "05_keyed_twist.png",
                              MOVED, what="the keyed twist's Play")

    # -- local deformation: a pull moves the mesh; Euclidean drags the strip's far sheet -------
    local = f"{VISIBLE_PANEL} .anima-local"
    scene = _scene(page, local)
    harness.assert_slider_changes(page, f"{local} .anima-local-amount", scene,
                                  tmp_path / "05_pulled.png", times=40, until="x >= 0.79",
                                  what="the pull slider")
    readout = page.locator(f"{local} .anima-local-readout").first
    page.locator(f"{local} .anima-local-mesh select").first.select_option("folded strip")
    page.locator(f"{local} .anima-local-metric select").first.select_option(
        label="straight line (Euclidean)")
    page.wait_for_function("el => el.textContent.includes('dragged')",
                           arg=readout.element_handle(), timeout=20000)
    harness.screenshot(scene, tmp_path / "05_strip_euclidean.png")

    # -- the lattice: a control point's slider moves the object; the bulge tool plays ---------
    lattice = f"{VISIBLE_PANEL} .anima-lattice"
    scene = _scene(page, lattice)
    assert harness.count_drawn_pixels(harness.image_of(scene)) > 6000, "the lattice view is empty"
    harness.assert_slider_changes(page, f"{lattice} .anima-lattice-dy", scene,
                                  tmp_path / "05_lattice_dy.png", times=40, until="x >= 0.3",
                                  what="the lattice point's dy slider")
    bulge = f"{VISIBLE_PANEL} .anima-bulge"
    harness.assert_play_moves(page, bulge, _scene(page, bulge), tmp_path / "05_bulge.png", MOVED,
                              what="the bulge tool's Play")

    harness.assert_no_kernel_errors(page)
    harness.assert_no_error_outputs(page)
    harness.assert_clean_console(page)
