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
SELECTED_RED = (0xE0, 0x31, 0x31)  # the selected control point (widgets.base.style.RED)


def _scene(page, lab: str):
    scene = page.locator(f"{lab} .jupyter-threejs canvas").first
    scene.scroll_into_view_if_needed()
    scene.wait_for(state="visible")
    return scene


def _dy_in_readout() -> str:
    """JavaScript: the selected point's dy in the lattice readout ("moved by (dx, dy, dz)")."""
    return ("el => { const m = el.textContent.match(/moved by \\(([-+.0-9]+), ([-+.0-9]+),/);"
            " return m ? parseFloat(m[2]) : null; }")


def _drag_a_lattice_point(page, lattice: str, scene, tmp_path) -> None:
    """Switch to "drag points", press the selected (red) sphere and drag it up: the point
    rises (the readout's dy grows) and the object follows (the picture changes)."""
    readout = page.locator(f"{lattice} .anima-lattice-readout").first
    dy_before = readout.evaluate(_dy_in_readout())
    page.locator(f"{lattice} .anima-lattice-mode button", has_text="drag points").click()
    before = harness.image_of(scene)
    # the selected point is in the lattice's top layer; the red x axis is on the floor
    found = harness.color_centroid(before, SELECTED_RED, rows=slice(0, before.shape[0] // 2),
                                   tolerance=45)
    assert found is not None, "the selected control point (red) is not in view"
    box = scene.bounding_box()
    x = box["x"] + found[0] * box["width"] / before.shape[1]
    y = box["y"] + found[1] * box["height"] / before.shape[0]
    page.mouse.move(x, y)
    page.mouse.down()
    page.wait_for_timeout(300)  # the drag plane reaches the browser
    for step in range(1, 16):
        page.mouse.move(x + 2 * step, y - 5 * step)
        page.wait_for_timeout(40)
    page.mouse.up()
    page.wait_for_function(f"el => ({_dy_in_readout()})(el) > {dy_before} + 0.1",
                           arg=readout.element_handle(), timeout=20000)
    dragged = harness.wait_for_picture_change(scene, before, MOVED, what="dragging a point")
    harness.save_image(dragged, tmp_path / "05_lattice_dragged.png")
    page.locator(f"{lattice} .anima-lattice-mode button", has_text="turn the view").click()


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
    _drag_a_lattice_point(page, lattice, scene, tmp_path)
    keyed = f"{VISIBLE_PANEL} .anima-keyed-lattice"
    harness.assert_play_moves(page, keyed, _scene(page, keyed), tmp_path / "05_keyed_lattice.png",
                              MOVED, what="the keyed lattice's Play")
    bulge = f"{VISIBLE_PANEL} .anima-bulge"
    harness.assert_play_moves(page, bulge, _scene(page, bulge), tmp_path / "05_bulge.png", MOVED,
                              what="the bulge tool's Play")

    harness.assert_no_kernel_errors(page)
    harness.assert_no_error_outputs(page)
    harness.assert_clean_console(page)
