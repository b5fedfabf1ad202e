"""From a TCB slider change to the new curve and 3D scene on screen, in a real browser.

Usage: python benchmarks/bench_slider_latency.py [--changes 30] [--plot latency.png]

Starts JupyterLab on a free loopback port (from a temporary copy of chapters/), opens
chapters/02_keyframing.ipynb in headless Chromium, runs it, then presses an arrow key on
the key editor's tension slider ``--changes`` times, one change at a time. A script injected
into the page timestamps every key press and every draw: ``drawImage`` of an image on a 2D
canvas (ipympl showing the new figure) and WebGL draw calls (pythreejs rendering the scene).
The latency of one change is the time from the key press to the later of the first figure
draw and the first scene draw after it. The floor, a kernel round trip, is reported by
BROWSER_NOTES-style measurements at about 50 ms median here.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "browser"))
sys.path.insert(0, str(Path(__file__).resolve().parent))
import harness  # noqa: E402
from common import machine_load, markdown_table  # noqa: E402

PROBE = """
(() => {
  window.__anima = {keys: [], figure: [], scene: []};
  document.addEventListener('keydown', () => window.__anima.keys.push(performance.now()), true);
  const draw2d = CanvasRenderingContext2D.prototype.drawImage;
  CanvasRenderingContext2D.prototype.drawImage = function (source, ...rest) {
    if (source instanceof HTMLImageElement || source instanceof ImageBitmap) {
      window.__anima.figure.push(performance.now());
    }
    return draw2d.call(this, source, ...rest);
  };
  for (const proto of [WebGLRenderingContext.prototype, WebGL2RenderingContext.prototype]) {
    for (const name of ['drawElements', 'drawArrays']) {
      const original = proto[name];
      proto[name] = function (...args) {
        window.__anima.scene.push(performance.now());
        return original.apply(this, args);
      };
    }
  }
})();
"""

FIRST_AFTER = """
([t0, timeout]) => new Promise(resolve => {
  const start = performance.now();
  const poll = () => {
    const a = window.__anima;
    const fig = a.figure.find(x => x > t0), scn = a.scene.find(x => x > t0);
    if (fig !== undefined && scn !== undefined) { resolve([fig - t0, scn - t0]); return; }
    if (performance.now() - start > timeout) { resolve([fig ? fig - t0 : null, scn ? scn - t0 : null]); return; }
    requestAnimationFrame(poll);
  };
  poll();
})
"""


def measure(changes: int) -> np.ndarray:
    """Latencies (ms), shape (changes, 2): columns figure redraw, scene redraw."""
    from playwright.sync_api import sync_playwright

    tmp = Path(tempfile.mkdtemp(prefix="anima-bench-"))
    root = harness.copy_chapters(tmp / "chapters")
    server = harness.start_jupyter_lab(root, tmp / "state")
    rows = []
    try:
        with sync_playwright() as playwright:
            browser = harness.launch_browser(playwright)
            page = harness.new_page(browser, server)
            page.add_init_script(PROBE)
            harness.open_notebook(page, "02_keyframing")
            harness.run_all_cells(page, marker="chapter 02 ready", timeout=120)
            lab = f"{harness.VISIBLE_PANEL} .anima-keyframe-lab"
            handle = page.locator(f"{lab} .anima-tcb-slider .noUi-handle").first
            handle.scroll_into_view_if_needed()
            page.wait_for_timeout(1500)
            handle.focus()
            for i in range(changes):
                key = "ArrowRight" if (i // 10) % 2 == 0 else "ArrowLeft"  # stay inside [-1, 1]
                page.keyboard.press(key)
                t0 = page.evaluate("window.__anima.keys[window.__anima.keys.length - 1]")
                fig, scene = page.evaluate(FIRST_AFTER, [t0, 3000])
                rows.append((np.nan if fig is None else fig, np.nan if scene is None else scene))
                page.wait_for_timeout(500)  # let the change (and its whole-frame resend) settle
            browser.close()
    finally:
        server.stop()
    return np.array(rows, dtype=float)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--changes", type=int, default=30)
    parser.add_argument("--plot", help="write the latency distribution to this PNG")
    args = parser.parse_args(argv)
    reason = harness.browser_unavailable_reason()
    if reason:
        sys.exit(f"cannot run: {reason}")
    loaded_before = machine_load().split(" on ")[0]
    lat = measure(args.changes)
    both = np.nanmax(lat, axis=1)
    missing = int(np.isnan(lat).any(axis=1).sum())
    rows = []
    for label, col in (("figure (ipympl)", lat[:, 0]), ("3D scene (pythreejs)", lat[:, 1]), ("both on screen", both)):
        col = col[~np.isnan(col)]
        rows.append((label, float(np.median(col)), float(np.percentile(col, 95)), float(col.min()), float(col.max())))
    print(f"TCB slider change -> redraw, {args.changes} changes ({missing} without a redraw within 3 s)\n")
    print(markdown_table(["what", "median (ms)", "p95 (ms)", "min (ms)", "max (ms)"], rows))
    print(f"\ntarget: p95 under 100 ms for both; got {rows[2][2]:.0f} ms ({machine_load()}; "
          f"{loaded_before} before the run)")
    if args.plot:
        import matplotlib
        matplotlib.use("Agg")
        from matplotlib.figure import Figure

        fig = Figure(figsize=(6, 3.6), dpi=110)
        ax = fig.add_subplot()
        for label, col in (("figure", lat[:, 0]), ("3D scene", lat[:, 1]), ("both", both)):
            col = np.sort(col[~np.isnan(col)])
            ax.step(col, np.arange(1, col.size + 1) / col.size, where="post", label=label)
        ax.axvline(100, color="0.5", ls="--", lw=1)
        ax.set_xlabel("latency (ms)")
        ax.set_ylabel("fraction of changes")
        ax.set_title("Slider change to pixels on screen")
        ax.legend()
        ax.grid(True, alpha=0.3)
        fig.tight_layout()
        fig.savefig(args.plot)
        print(f"latency plot written to {args.plot}")


if __name__ == "__main__":
    main()
