"""From a TCB slider change to the new curve and 3D scene on screen, in a real browser.

Usage: python benchmarks/bench_slider_latency.py [--case tcb|lattice|drag] [--changes 30]
[--plot latency.png]

Starts JupyterLab on a free loopback port (from a temporary copy of chapters/), opens
chapters/02_keyframing.ipynb in headless Chromium, runs it, then presses an arrow key on
the key editor's tension slider ``--changes`` times, one change at a time. A script injected
into the page timestamps every key press and every draw: ``drawImage`` of an image on a 2D
canvas (ipympl showing the new figure) and WebGL draw calls (pythreejs rendering the scene).
The latency of one change is the time from the key press to the later of the first figure
draw and the first scene draw after it. The floor, a kernel round trip, is reported by
BROWSER_NOTES-style measurements at about 50 ms median here.

``--case lattice`` opens chapters/05_deformations.ipynb instead, appends to the temporary
copy one cell that shows a lattice lab round a sphere of 20,000 vertices (a
``LatticeLab(solid=uv_sphere(...))``: the lab takes its object whole), and presses an arrow
key on that lab's dy slider: each change deforms all the vertices in the kernel and sends
them to the browser. Its latency is the time from the key press to the first WebGL draw on
that lab's own canvas (the chapter's other 3D views are not counted).

``--case drag`` uses the same lab, switches it to "drag points", presses the selected
(red) control point and moves the mouse ``--changes`` times by a few pixels, one move at a
time: each move is reported by the lab's picker, moves the point in the kernel and deforms
the 20,000 vertices. Its latency is the time from the mouse move to the first WebGL draw on
that lab's canvas after it.
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "browser"))
sys.path.insert(0, str(Path(__file__).resolve().parent))
import harness  # noqa: E402
from common import machine_load, markdown_table  # noqa: E402

#: The lattice case's sphere: (RINGS - 1) * SEGMENTS + 2 = 20,000 vertices.
RINGS, SEGMENTS = 100, 202
LATTICE_MARKER = "lattice latency lab ready"
LATTICE_CELL = f"""\
from sandbox.deformation import uv_sphere

latency_lab = LatticeLab(solid=uv_sphere(radius=0.6, center=(0.0, 0.75, 0.0), rings={RINGS},
                                         segments={SEGMENTS}))
print("{LATTICE_MARKER}:", latency_lab.solid.vertices.shape[0], "vertices")
latency_lab"""
TARGET = "anima-latency-target"  # class the benchmark puts on the lab it measures

PROBE = """
(() => {
  window.__anima = {keys: [], moves: [], figure: [], scene: [], target: []};
  document.addEventListener('keydown', () => window.__anima.keys.push(performance.now()), true);
  document.addEventListener('mousemove', () => window.__anima.moves.push(performance.now()), true);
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
        const now = performance.now();
        window.__anima.scene.push(now);
        const canvas = this.canvas;
        if (canvas && canvas.closest && canvas.closest('.TARGET')) window.__anima.target.push(now);
        return original.apply(this, args);
      };
    }
  }
})();
""".replace("TARGET", TARGET)

FIRST_AFTER = """
([t0, timeout, names]) => new Promise(resolve => {
  const start = performance.now();
  const poll = () => {
    const first = names.map(name => window.__anima[name].find(x => x > t0));
    if (first.every(x => x !== undefined)) { resolve(first.map(x => x - t0)); return; }
    if (performance.now() - start > timeout) {
      resolve(first.map(x => x === undefined ? null : x - t0)); return;
    }
    requestAnimationFrame(poll);
  };
  poll();
})
"""

#: Per case: the notebook, its ready marker, the slider's handle (in the lab measured, the
#: last one of its class in the notebook) and the draws timed (FIRST_AFTER's names).
CASES = {
    "tcb": ("02_keyframing", "chapter 02 ready", ".anima-keyframe-lab",
            ".anima-tcb-slider .noUi-handle", ["figure", "scene"]),
    "lattice": ("05_deformations", LATTICE_MARKER, ".anima-lattice",
                ".anima-lattice-dy .noUi-handle", ["target"]),
    "drag": ("05_deformations", LATTICE_MARKER, ".anima-lattice", "", ["target"]),
}
SELECTED_RED = (0xE0, 0x31, 0x31)  # the lattice lab's selected point (widgets.base.style.RED)


def append_cell(notebook: Path, source: str) -> None:
    """Append a code cell to the (temporary) notebook file."""
    nb = json.loads(notebook.read_text(encoding="utf-8"))
    nb["cells"].append({"cell_type": "code", "execution_count": None, "id": "latency-lab",
                        "metadata": {}, "outputs": [], "source": source.splitlines(keepends=True)})
    notebook.write_text(json.dumps(nb, indent=1), encoding="utf-8")


def measure(changes: int, case: str = "tcb") -> np.ndarray:
    """Latencies (ms), shape (changes, k): for "tcb" columns figure redraw, scene redraw;
    for "lattice" one column, the redraw of the lab's scene."""
    from playwright.sync_api import sync_playwright

    notebook, marker, lab_class, handle_css, names = CASES[case]
    tmp = Path(tempfile.mkdtemp(prefix="anima-bench-"))
    root = harness.copy_chapters(tmp / "chapters")
    if case != "tcb":
        append_cell(root / f"{notebook}.ipynb", LATTICE_CELL)
    server = harness.start_jupyter_lab(root, tmp / "state")
    rows = []
    try:
        with sync_playwright() as playwright:
            browser = harness.launch_browser(playwright)
            page = harness.new_page(browser, server)
            page.add_init_script(PROBE)
            harness.open_notebook(page, notebook)
            harness.run_all_cells(page, marker=marker, timeout=120 if case == "tcb" else 240)
            if case == "tcb":
                handle = page.locator(f"{harness.VISIBLE_PANEL} {lab_class} {handle_css}").first
            else:
                lab = page.locator(f"{harness.VISIBLE_PANEL} {lab_class}").last
                lab.evaluate(f"el => el.classList.add('{TARGET}')")
                if case == "drag":
                    rows = _drag(page, lab, changes, names)
                    browser.close()
                    return np.array(rows, dtype=float)
                handle = lab.locator(handle_css).first
            handle.scroll_into_view_if_needed()
            page.wait_for_timeout(1500)
            handle.focus()
            for i in range(changes):
                key = "ArrowRight" if (i // 10) % 2 == 0 else "ArrowLeft"  # stay inside the range
                page.keyboard.press(key)
                t0 = page.evaluate("window.__anima.keys[window.__anima.keys.length - 1]")
                first = page.evaluate(FIRST_AFTER, [t0, 3000, names])
                rows.append([np.nan if x is None else x for x in first])
                page.wait_for_timeout(500)  # let the change (and its whole-frame resend) settle
            browser.close()
    finally:
        server.stop()
    return np.array(rows, dtype=float)


def _drag(page, lab, changes: int, names: list[str]) -> list[list[float]]:
    """Press the lab's selected point in "drag points" mode and time ``changes`` mouse moves
    (ms from each move to the first draw of the lab's scene after it)."""
    scene = lab.locator(".jupyter-threejs canvas").first
    scene.scroll_into_view_if_needed()
    lab.locator(".anima-lattice-mode button", has_text="drag points").click()
    page.wait_for_timeout(1500)
    picture = harness.image_of(scene)
    found = harness.color_centroid(picture, SELECTED_RED, rows=slice(0, picture.shape[0] // 2),
                                   tolerance=45)
    if found is None:
        raise RuntimeError("the selected control point (red) is not in the lab's view")
    box = scene.bounding_box()
    x = box["x"] + found[0] * box["width"] / picture.shape[1]
    y = box["y"] + found[1] * box["height"] / picture.shape[0]
    page.mouse.move(x, y)
    page.mouse.down()
    page.wait_for_timeout(1000)  # the drag plane reaches the browser
    rows = []
    for i in range(changes):
        y += -4 if (i // 10) % 2 == 0 else 4  # up ten moves, down ten: stay in the view
        page.mouse.move(x, y)
        t0 = page.evaluate("window.__anima.moves[window.__anima.moves.length - 1]")
        first = page.evaluate(FIRST_AFTER, [t0, 3000, names])
        rows.append([np.nan if v is None else v for v in first])
        page.wait_for_timeout(500)
    page.mouse.up()
    return rows


def stats(label: str, col: np.ndarray) -> tuple[str, float, float, float, float]:
    """A table row: median, p95, min and max of the latencies that arrived (ms)."""
    col = col[~np.isnan(col)]
    if col.size == 0:
        return (label, np.nan, np.nan, np.nan, np.nan)
    return (label, float(np.median(col)), float(np.percentile(col, 95)), float(col.min()),
            float(col.max()))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--case", choices=sorted(CASES), default="tcb",
                        help="tcb: chapter 02's key editor (default); lattice: chapter 05's "
                             f"lattice lab on a {(RINGS - 1) * SEGMENTS + 2:,}-vertex sphere, "
                             "its dy slider; drag: that lab's point dragged with the mouse")
    parser.add_argument("--changes", type=int, default=30)
    parser.add_argument("--plot", help="write the latency distribution to this PNG")
    args = parser.parse_args(argv)
    reason = harness.browser_unavailable_reason()
    if reason:
        sys.exit(f"cannot run: {reason}")
    loaded_before = machine_load().split(" on ")[0]
    lat = measure(args.changes, args.case)
    missing = int(np.isnan(lat).any(axis=1).sum())
    headers = ["what", "median (ms)", "p95 (ms)", "min (ms)", "max (ms)"]
    if args.case == "tcb":
        both = np.nanmax(lat, axis=1)
        series = [("figure", lat[:, 0]), ("3D scene", lat[:, 1]), ("both", both)]
        rows = [stats(label, col) for label, col in
                (("figure (ipympl)", lat[:, 0]), ("3D scene (pythreejs)", lat[:, 1]),
                 ("both on screen", both))]
        print(f"TCB slider change -> redraw, {args.changes} changes "
              f"({missing} without a redraw within 3 s)\n")
        print(markdown_table(headers, rows))
        print(f"\ntarget: p95 under 100 ms for both; got {rows[2][2]:.0f} ms ({machine_load()}; "
              f"{loaded_before} before the run)")
    else:
        vertices = (RINGS - 1) * SEGMENTS + 2
        series = [("3D scene", lat[:, 0])]
        rows = [stats(f"lattice scene, {vertices:,} vertices (pythreejs)", lat[:, 0])]
        what = ("lattice dy slider change" if args.case == "lattice" else
                "mouse move dragging a lattice point")
        print(f"{what} -> redraw of the lab's scene, {args.changes} changes "
              f"({missing} without a redraw within 3 s)\n")
        print(markdown_table(headers, rows))
        median = rows[0][1]
        verdict = "interactive" if median < 100 else "not interactive"
        print(f"\ntarget: interactive = median under 100 ms; got {median:.0f} ms median, "
              f"{rows[0][2]:.0f} ms p95: {verdict} ({machine_load()}; "
              f"{loaded_before} before the run)")
    if args.plot:
        import matplotlib
        matplotlib.use("Agg")
        from matplotlib.figure import Figure

        fig = Figure(figsize=(6, 3.6), dpi=110)
        ax = fig.add_subplot()
        for label, col in series:
            col = np.sort(col[~np.isnan(col)])
            ax.step(col, np.arange(1, col.size + 1) / col.size, where="post", label=label)
        ax.axvline(100, color="0.5", ls="--", lw=1)
        ax.set_xlabel("latency (ms)")
        ax.set_ylabel("fraction of changes")
        ax.set_title("Slider change to pixels on screen" if args.case != "drag" else
                     "Mouse move to pixels on screen")
        ax.legend()
        ax.grid(True, alpha=0.3)
        fig.tight_layout()
        fig.savefig(args.plot)
        print(f"latency plot written to {args.plot}")


if __name__ == "__main__":
    main()
