"""Frame rates in a real browser: the flock (skinned, one bone per boid) and the particles
(a flipbook) against the naive baseline of streaming every frame from a kernel timer.

Usage: python benchmarks/bench_browser_fps.py [--boids 100 300 500 800]
           [--particles 5000 20000 40000] [--seconds 3] [--plot fps.png]

Each configuration starts one page of JupyterLab (a temporary copy of ``chapters/``) in
headless Chromium with software WebGL (SwiftShader: the CPU draws, so a real GPU does
better), builds the chapter's widget and, beside it, :mod:`browser_streaming`'s kernel-timer
version of the same clip, then plays each for ``--seconds``. A script injected into the page
counts render passes and *fresh frames*: passes that draw something new (see
``tests/browser/harness.py``, ``FRAME_PROBE``). The skinned flock interpolates its bones at
every pass, so its fresh frames are its render passes; the particle flipbook can show at most
its clip's frame rate (30 per second by default); the stream (sending frames at the clip's
rate) shows what reaches the browser. Each is counted over the first pass through the clip
and again once it has looped. Figures are for this machine and its load (printed); nothing
here asserts a rate. Needs Chromium and the test extras (``scripts/setup-env.sh --test``);
takes about a minute per configuration.
"""

from __future__ import annotations

import argparse
import shutil
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "tests" / "browser"))
sys.path.insert(0, str(HERE))
import harness  # noqa: E402
from common import machine_load, markdown_table  # noqa: E402

FLOCK_VIEW = dict(width=720, height=380, camera_position=(-3.0, 12.0, 27.0),
                  target=(-3.0, 2.5, 0.0), grid_size=40, grid_divisions=20, axes_size=0,
                  antialias=False)
FOUNTAIN_VIEW = dict(width=720, height=400, camera_position=(4.5, 3.0, 6.0),
                     target=(0.0, 1.8, 0.0), grid_size=24, grid_divisions=24, axes_size=0,
                     antialias=False)


def flock_cells(n: int) -> list[str]:
    return [
        "from IPython.display import display\n"
        "from widgets.flock_views import FlockLab\n"
        "from browser_streaming import stream_flock\n"
        f"lab = FlockLab(0, n={n}, steps=240)\n"
        "display(lab)\n"
        f"stream = stream_flock(lab.clip, {FLOCK_VIEW!r})\n"
        "display(stream)",
        "print(f'bench ready: {lab.clip.positions.shape[1]} boids')",
    ]


def particle_cells(capacity: int) -> list[str]:
    rate = min(4.0, round(3.6 * capacity / 20_000, 1))
    return [
        "from IPython.display import display\n"
        "from widgets.particle_views import ParticleLab\n"
        "from browser_streaming import stream_particles\n"
        f"lab = ParticleLab(0, 'fountain', capacity={capacity})\n"
        f"lab.rate.value = {rate}\n"
        "lab.update()\n"
        "display(lab)\n"
        f"stream = stream_particles(lab.clip, {FOUNTAIN_VIEW!r}, fps=1 / lab.dt)\n"
        "display(stream)",
        "live = lab.clip.alive.sum(axis=1)\n"
        "print(f'bench ready: {live.max()} live at most, {live.mean():.0f} on average')",
    ]


def measure(browser, server, root: Path, name: str, cells: list[str], scope: str,
            min_bytes: int, seconds: float, clip_seconds: float) -> tuple[str, list[float]]:
    """Open a scratch notebook, run it, play the widget in ``scope``, then the stream.

    Each is counted twice: from just after Play (the first pass through the clip, when
    every frame is drawn, and so uploaded, for the first time) and once the clip has looped
    (steady state). Returns the readout and, for the widget then the stream,
    [passes, fresh] of the first window followed by [passes, fresh] of the later one.
    """
    harness.write_notebook(root / f"{name}.ipynb", cells)
    page = harness.new_page(browser, server)
    try:
        page.add_init_script(harness.FRAME_PROBE)
        harness.open_notebook(page, name)
        harness.run_all_cells(page, marker="bench ready", timeout=240)
        readout = page.locator(f"{harness.VISIBLE_PANEL} .jp-OutputArea-output",
                               has_text="bench ready").last.text_content()
        rates = []
        for where in (scope, ".anima-stream"):
            block = page.locator(f"{harness.VISIBLE_PANEL} {where}").first
            block.scroll_into_view_if_needed()
            page.wait_for_timeout(1500)
            rates += harness.measure_frame_rate(
                page, f"{harness.VISIBLE_PANEL} {where}", min_bytes, seconds, warmup_ms=300,
                later_ms=int(1000 * (clip_seconds + 0.5)))
        return readout.split(":", 1)[1].strip(), rates
    finally:
        harness.shutdown_kernels(server)
        page.context.close()


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--boids", type=int, nargs="*", default=[100, 300, 500, 800])
    parser.add_argument("--particles", type=int, nargs="*", default=[5000, 20_000, 40_000])
    parser.add_argument("--seconds", type=float, default=3.0)
    parser.add_argument("--plot", help="write fresh frames per second against size to this PNG")
    args = parser.parse_args(argv)
    reason = harness.browser_unavailable_reason()
    if reason:
        raise SystemExit(f"cannot measure in a browser: {reason}")
    from playwright.sync_api import sync_playwright

    scratch = Path(tempfile.mkdtemp(prefix="anima-fps-"))
    root = harness.copy_chapters(scratch / "chapters")
    shutil.copy(HERE / "browser_streaming.py", root / "browser_streaming.py")
    server = harness.start_jupyter_lab(root, scratch / "state")
    results = {"flock": [], "particles": []}
    try:
        with sync_playwright() as playwright:
            browser = harness.launch_browser(playwright)
            for n in args.boids:
                label, rates = measure(browser, server, root, f"fps_flock_{n}", flock_cells(n),
                                       ".anima-flock-lab", 48 * n, args.seconds, 8.0)
                results["flock"].append((n, label, rates))
                _report("flock", label, rates)
            for c in args.particles:
                label, rates = measure(browser, server, root, f"fps_particles_{c}",
                                       particle_cells(c), ".anima-particle-lab", 10 * c,
                                       args.seconds, 4.0)
                results["particles"].append((c, label, rates))
                _report("particles", label, rates)
            browser.close()
    finally:
        server.stop()
        shutil.rmtree(scratch, ignore_errors=True)

    rows = [[kind, label, f"{r[1]:.1f} / {r[0]:.1f}", f"{r[3]:.1f} / {r[2]:.1f}",
             f"{r[5]:.1f} / {r[4]:.1f}", f"{r[7]:.1f} / {r[6]:.1f}",
             f"{r[3] / r[7]:.1f}x" if r[7] else "-"]
            for kind in ("flock", "particles") for _, label, r in results[kind]]
    print(f"\n{machine_load()}; "
          f"{args.seconds:g} s counted per window; software WebGL (SwiftShader); "
          "fresh frames / render passes per second\n")
    print(markdown_table(["scene", "size", "first loop", "steady", "stream: first loop",
                          "stream: steady", "steady vs stream"], rows))
    print("\ntarget: 30 frames per second or better for 500 boids and 20,000 particles")
    if args.plot:
        _plot(args.plot, results)
        print(f"plot written to {args.plot}")


def _report(kind: str, label: str, r: list[float]) -> None:
    print(f"{kind} {label}: fresh/passes per s {r[1]:.1f}/{r[0]:.1f} first loop, "
          f"{r[3]:.1f}/{r[2]:.1f} steady; stream {r[5]:.1f}/{r[4]:.1f}, "
          f"{r[7]:.1f}/{r[6]:.1f}", flush=True)


def _plot(path: str, results: dict) -> None:
    import matplotlib
    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    fig = Figure(figsize=(8.4, 3.4), dpi=110)
    for ax, kind, xlabel in zip(fig.subplots(1, 2), ("flock", "particles"),
                                ("boids", "particle slots (capacity)"), strict=True):
        sizes = [size for size, _, _ in results[kind]]
        if not sizes:
            ax.set_visible(False)
            continue
        name = "skinned bones" if kind == "flock" else "flipbook"
        ax.plot(sizes, [r[3] for _, _, r in results[kind]], "o-", label=f"{name}, steady")
        ax.plot(sizes, [r[1] for _, _, r in results[kind]], "o:", label=f"{name}, first loop")
        ax.plot(sizes, [r[7] for _, _, r in results[kind]], "s--",
                label="streamed from a kernel timer")
        ax.axhline(30, color="tab:red", lw=0.8, ls=":", label="30 frames/s")
        ax.set_xticks(sizes, [f"{size:,}" for size in sizes])
        ax.set(xlabel=xlabel, ylabel="fresh frames per second", title=kind, ylim=(0, None))
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path)


if __name__ == "__main__":
    main()
