"""Chapter 05 in a real browser: it runs clean and its figures load (the deformer gallery, the
composition order, the kernels, the folded strip, the Bernstein weights).

Screenshots go to pytest's tmp dir (paths printed with -s); look at them after a change.
"""

from __future__ import annotations

import harness
from harness import VISIBLE_PANEL


def test_deformations_chapter(page, tmp_path):
    harness.open_chapter(page, "05_deformations")
    harness.assert_figures_loaded(page, 5)
    figures = page.locator(f"{VISIBLE_PANEL} .jp-OutputArea-output img")
    figures.nth(0).scroll_into_view_if_needed()
    harness.screenshot(figures.nth(0), tmp_path / "05_gallery.png")
    harness.screenshot(figures.nth(3), tmp_path / "05_falloff.png")
    harness.assert_no_kernel_errors(page)
    harness.assert_clean_console(page)
