"""Reusable pieces for browser tests: JupyterLab in headless Chromium, driven by Playwright.

What a browser test does, in order::

    page = new_page(browser, server)           # the fixtures in conftest.py do this
    open_notebook(page, "02_keyframing")       # /lab/tree/NAME.ipynb?reset&token=..., kernel idle
    run_all_cells(page, marker="DONE")         # Run menu > Run All Cells, wait for the marker
    assert_no_error_outputs(page)              # no error output, no "Error displaying widget"
    canvas = page.locator(VISIBLE_PANEL + " canvas").first
    assert canvas_has_drawing(canvas)          # non-background pixels
    screenshot(canvas, tmp_path / "scene.png") # prints the path: look at it
    assert_clean_console(page)                 # console errors, minus the one harmless one

The facts these helpers rely on are in ``../shared/BROWSER_NOTES.md`` (measured with
JupyterLab 4.6, ipywidgets 8.1, pythreejs 2.4.2, Chromium 156). Nothing here writes into
the repository: the server's root is a temporary copy of ``chapters/``.
"""

from __future__ import annotations

import io
import json
import os
import re
import secrets
import shutil
import socket
import subprocess
import sys
import time
import urllib.error
import urllib.parse
import urllib.request
import weakref
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

REPO_ROOT = Path(__file__).resolve().parents[2]
REPO_CHAPTERS = REPO_ROOT / "chapters"
CHROMIUM = Path("/usr/bin/chromium")
#: WebGL in software, and no attempts to reach the (closed) network.
CHROMIUM_ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--use-gl=angle",
    "--use-angle=swiftshader",
    "--enable-unsafe-swiftshader",
]
#: Console errors known to be harmless, matched exactly. pythreejs' DirectionalLight logs
#: this once per light (BROWSER_NOTES, trap 5). Add nothing here without a measured reason.
HARMLESS_CONSOLE_ERRORS = frozenset({"Error setting state: t.on is not a function"})
#: The notebook panel on screen (Lab keeps hidden panels of other tabs in the DOM).
VISIBLE_PANEL = ".jp-NotebookPanel:not(.lm-mod-hidden)"

STDERR_MIME = "application/vnd.jupyter.stderr"
# JupyterLab renders error outputs and stderr streams alike (mime type above, same classes);
# an error shows a traceback or a line that starts with the exception's name.
_ERROR_TEXT = re.compile(
    r"Traceback \(most recent call last\)|^[A-Za-z_][\w.]*(Error|Exception|Exit|Interrupt)\b",
    re.MULTILINE,
)


# -- availability -----------------------------------------------------------------------------
def browser_unavailable_reason() -> str | None:
    """Why browser tests cannot run here, or None when Chromium and Playwright are present."""
    if not (CHROMIUM.is_file() and os.access(CHROMIUM, os.X_OK)):
        return (
            f"Chromium not found at {CHROMIUM}; install Debian's package "
            "(`sudo apt-get install chromium`) to run the browser tests"
        )
    try:
        import playwright.sync_api  # noqa: F401
    except ImportError:
        return "the Python package `playwright` is missing; install the test extras (.[test])"
    return None


def in_ci() -> bool:
    """True when the environment says it is CI (``CI=true``): missing browsers then fail."""
    return os.environ.get("CI", "").strip().lower() == "true"


# -- the JupyterLab server ---------------------------------------------------------------------
def free_port() -> int:
    """A TCP port on 127.0.0.1 that is free right now."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as sock:
        sock.bind(("127.0.0.1", 0))
        return int(sock.getsockname()[1])


def copy_chapters(dest: Path, source: Path = REPO_CHAPTERS) -> Path:
    """Copy the chapters folder to ``dest`` (tests write only into the copy)."""
    shutil.copytree(
        source, dest, ignore=shutil.ignore_patterns(".ipynb_checkpoints", "__pycache__")
    )
    return dest


@dataclass
class JupyterServer:
    """A JupyterLab server started by :func:`start_jupyter_lab`."""

    url: str
    token: str
    root_dir: Path
    log_path: Path
    process: subprocess.Popen = field(repr=False)

    def api(self, path: str, method: str = "GET", timeout: float = 5.0) -> Any:
        """Call the REST API (``/api/...``) with the token; return the decoded JSON."""
        request = urllib.request.Request(
            f"{self.url}{path}", method=method, headers={"Authorization": f"token {self.token}"}
        )
        with urllib.request.urlopen(request, timeout=timeout) as response:
            body = response.read()
        return json.loads(body) if body else None

    def lab_url(self, name: str) -> str:
        """Address that opens notebook ``name`` with a fresh workspace (``?reset``)."""
        if not name.endswith(".ipynb"):
            name += ".ipynb"
        return f"{self.url}/lab/tree/{urllib.parse.quote(name)}?reset&token={self.token}"

    def log_tail(self, lines: int = 40) -> str:
        try:
            return "\n".join(self.log_path.read_text(errors="replace").splitlines()[-lines:])
        except OSError:
            return "(no server log)"

    def stop(self, timeout: float = 15.0) -> None:
        """Shut down kernels, then the server; kill it if it does not exit in time."""
        if self.process.poll() is not None:
            return
        try:
            for kernel in self.api("/api/kernels"):
                self.api(f"/api/kernels/{kernel['id']}", method="DELETE", timeout=10)
        except (OSError, urllib.error.URLError, ValueError):
            pass
        self.process.terminate()
        try:
            self.process.wait(timeout)
        except subprocess.TimeoutExpired:
            self.process.kill()
            self.process.wait(5)


def start_jupyter_lab(root_dir: Path, state_dir: Path, timeout: float = 90.0) -> JupyterServer:
    """Start ``python -m jupyter lab`` on a free loopback port with a random token.

    Parameters
    ----------
    root_dir : Path
        The server's root (a temporary copy of ``chapters/``).
    state_dir : Path
        Temporary home for the server's log, runtime files, Lab settings and workspaces,
        so that nothing is written to the user's ``~/.jupyter``.
    timeout : float
        Seconds to wait for ``/api/status`` to answer.
    """
    port, token = free_port(), secrets.token_hex(16)
    state_dir.mkdir(parents=True, exist_ok=True)
    env = dict(os.environ)
    env.pop("MPLBACKEND", None)  # the kernel must pick its own (inline/ipympl) backend
    for var, sub in [
        ("JUPYTER_RUNTIME_DIR", "runtime"),
        ("JUPYTER_CONFIG_DIR", "config"),
        ("JUPYTERLAB_SETTINGS_DIR", "lab-settings"),
        ("JUPYTERLAB_WORKSPACES_DIR", "lab-workspaces"),
        ("JUPYTER_DATA_DIR", "data"),
        ("IPYTHONDIR", "ipython"),
    ]:
        (state_dir / sub).mkdir(exist_ok=True)
        env[var] = str(state_dir / sub)
    cmd = [
        sys.executable, "-m", "jupyter", "lab",
        "--no-browser",
        "--ServerApp.ip=127.0.0.1",
        f"--ServerApp.port={port}",
        "--ServerApp.port_retries=0",
        f"--ServerApp.root_dir={root_dir}",
        f"--IdentityProvider.token={token}",
        "--LabApp.news_url=None",
        "--LabApp.check_for_updates_class=jupyterlab.NeverCheckForUpdate",
    ]
    if hasattr(os, "geteuid") and os.geteuid() == 0:
        cmd.append("--allow-root")
    # Lab asks "get notified about official Jupyter news?" in a toast that can cover widgets.
    notification = state_dir / "lab-settings" / "@jupyterlab" / "apputils-extension"
    notification.mkdir(parents=True, exist_ok=True)
    (notification / "notification.jupyterlab-settings").write_text(
        json.dumps({"fetchNews": "false", "checkForUpdates": False})
    )
    log_path = state_dir / "jupyter-lab.log"
    log = open(log_path, "wb")  # noqa: SIM115 - the server keeps writing to it
    process = subprocess.Popen(
        cmd, stdout=log, stderr=subprocess.STDOUT, env=env, cwd=root_dir,
        stdin=subprocess.DEVNULL,
    )
    log.close()
    server = JupyterServer(f"http://127.0.0.1:{port}", token, Path(root_dir), log_path, process)
    deadline = time.monotonic() + timeout
    while True:
        if process.poll() is not None:
            raise RuntimeError(
                f"JupyterLab exited with code {process.returncode}:\n{server.log_tail()}"
            )
        try:
            server.api("/api/status", timeout=2)
            return server
        except (OSError, urllib.error.URLError, ValueError):
            pass
        if time.monotonic() > deadline:
            server.stop()
            raise RuntimeError(f"JupyterLab did not answer within {timeout:g} s:\n{server.log_tail()}")
        time.sleep(0.25)


# -- the browser --------------------------------------------------------------------------------
def launch_browser(playwright: Any) -> Any:
    """Launch Debian's Chromium headless with software WebGL (a Playwright ``Browser``)."""
    return playwright.chromium.launch(
        executable_path=str(CHROMIUM), args=CHROMIUM_ARGS, headless=True
    )


_SERVERS: weakref.WeakKeyDictionary[Any, JupyterServer] = weakref.WeakKeyDictionary()
_CONSOLE: weakref.WeakKeyDictionary[Any, list[tuple[str, str]]] = weakref.WeakKeyDictionary()
_NOTEBOOKS: weakref.WeakKeyDictionary[Any, str] = weakref.WeakKeyDictionary()


def new_page(browser: Any, server: JupyterServer, width: int = 1280, height: int = 1000) -> Any:
    """A fresh page in its own context, tied to ``server``, recording console messages."""
    context = browser.new_context(viewport={"width": width, "height": height})
    page = context.new_page()
    page.set_default_timeout(30_000)
    _SERVERS[page] = server
    messages: list[tuple[str, str]] = []
    _CONSOLE[page] = messages
    page.on("console", lambda msg: messages.append((msg.type, msg.text)))
    page.on("pageerror", lambda exc: messages.append(("pageerror", str(exc))))
    return page


def _server(page: Any) -> JupyterServer:
    try:
        return _SERVERS[page]
    except KeyError:
        raise RuntimeError("make the page with harness.new_page(browser, server)") from None


def console_errors(page: Any) -> list[str]:
    """Console errors and uncaught page errors so far, without the known harmless one."""
    return [
        text for kind, text in _CONSOLE.get(page, [])
        if kind in ("error", "pageerror") and text.strip() not in HARMLESS_CONSOLE_ERRORS
    ]


def console_messages(page: Any) -> list[tuple[str, str]]:
    """Every console message so far as ``(type, text)`` (for debugging a failure)."""
    return list(_CONSOLE.get(page, []))


def assert_clean_console(page: Any) -> None:
    """Fail if the console shows an error other than the known harmless one."""
    errors = console_errors(page)
    assert not errors, "console errors:\n" + "\n".join(errors)


# -- notebooks ---------------------------------------------------------------------------------
def write_notebook(path: Path, cells: list[str]) -> Path:
    """Write a notebook of code cells (for scratch notebooks in the temporary root)."""
    import nbformat

    nb = nbformat.v4.new_notebook()
    nb.cells = [nbformat.v4.new_code_cell(src) for src in cells]
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    path = Path(path)
    nbformat.write(nb, str(path))
    return path


def notebook_kernel(server: JupyterServer, name: str) -> dict | None:
    """The kernel model (id, execution_state, connections...) of notebook ``name``'s session."""
    path = name if name.endswith(".ipynb") else f"{name}.ipynb"
    for session in server.api("/api/sessions"):
        if session.get("path") == path and session.get("kernel"):
            return session["kernel"]
    return None


def shutdown_kernels(server: JupyterServer) -> None:
    """End every session and kernel on the server (between tests; frees memory and CPU)."""
    for session in server.api("/api/sessions"):
        server.api(f"/api/sessions/{session['id']}", method="DELETE", timeout=10)
    for kernel in server.api("/api/kernels"):
        server.api(f"/api/kernels/{kernel['id']}", method="DELETE", timeout=10)


def wait_for_kernel_idle(page: Any, timeout: float = 60.0) -> None:
    """Wait until the visible notebook's kernel is connected and idle.

    Checks the panel's execution indicator and, through ``/api/sessions``, that the
    notebook's own kernel exists, has a browser connection and is idle (other notebooks'
    kernels may still be around).
    """
    page.locator(
        f"{VISIBLE_PANEL} .jp-Notebook-ExecutionIndicator[data-status='idle']"
    ).first.wait_for(state="attached", timeout=timeout * 1000)
    server, name = _server(page), _NOTEBOOKS.get(page)
    deadline = time.monotonic() + timeout
    while True:
        if name is None:
            kernels = server.api("/api/kernels")
        else:
            kernel = notebook_kernel(server, name)
            kernels = [kernel] if kernel and kernel.get("connections", 1) > 0 else []
        if kernels and all(k.get("execution_state") == "idle" for k in kernels):
            return
        if time.monotonic() > deadline:
            raise AssertionError(f"kernel of {name or 'the server'} not idle after {timeout:g} s: {kernels}")
        time.sleep(0.2)


def open_notebook(page: Any, name: str, timeout: float = 60.0) -> Any:
    """Open ``NAME.ipynb`` from the server root and wait for its kernel to be idle.

    Returns the locator of the visible notebook panel.
    """
    page.goto(_server(page).lab_url(name), wait_until="domcontentloaded")
    _NOTEBOOKS[page] = name
    panel = page.locator(VISIBLE_PANEL).first
    panel.wait_for(state="visible", timeout=timeout * 1000)
    wait_for_kernel_idle(page, timeout)
    return panel


def _click_menu(page: Any, menu: str, item: str) -> None:
    page.locator(".lm-MenuBar-itemLabel", has_text=re.compile(f"^{re.escape(menu)}$")).click()
    page.locator(
        ".lm-Menu-content .lm-Menu-itemLabel", has_text=re.compile(f"^{re.escape(item)}$")
    ).first.click()


def wait_for_output_text(page: Any, text: str, timeout: float = 60.0) -> None:
    """Wait until an output of the visible notebook contains ``text`` (cell sources excluded)."""
    page.wait_for_function(
        """([panelSel, text]) => {
            const panel = document.querySelector(panelSel);
            if (!panel) { return false; }
            return Array.from(panel.querySelectorAll('.jp-OutputArea-output'))
                .some(el => el.textContent.includes(text));
        }""",
        arg=[VISIBLE_PANEL, text],
        timeout=timeout * 1000,
    )


def run_all_cells(page: Any, marker: str | None = None, timeout: float = 60.0) -> None:
    """Run > Run All Cells; wait for ``marker`` in an output (if given) and an idle kernel."""
    _click_menu(page, "Run", "Run All Cells")
    if marker is not None:
        try:
            wait_for_output_text(page, marker, timeout)
        except Exception as exc:
            raise AssertionError(
                f"marker {marker!r} did not appear within {timeout:g} s\n{describe(page)}"
            ) from exc
    wait_for_kernel_idle(page, timeout)


def open_chapter(page: Any, name: str, timeout: float = 120.0) -> None:
    """Open ``chapters/NAME.ipynb``, run every cell until it prints "chapter NN ready", and
    check that no cell shows an error (NN: the first two characters of ``name``)."""
    open_notebook(page, name)
    run_all_cells(page, marker=f"chapter {name[:2]} ready", timeout=timeout)
    assert_no_error_outputs(page)


def assert_figures_loaded(page: Any, at_least: int) -> None:
    """At least ``at_least`` static figures (PNG outputs) in the notebook, each loaded."""
    figures = page.locator(f"{VISIBLE_PANEL} .jp-OutputArea-output img")
    assert figures.count() >= at_least, \
        f"expected at least {at_least} of the chapter's figures, found {figures.count()}"
    for i in range(figures.count()):
        size = figures.nth(i).evaluate("img => [img.naturalWidth, img.naturalHeight]")
        assert min(size) > 100, f"figure {i} did not load: {size}"


def describe(page: Any) -> str:
    """What the notebook looks like now: prompts, kernels, errors, and a saved screenshot."""
    import tempfile

    prompts = page.evaluate(
        """sel => Array.from(document.querySelectorAll(sel + ' .jp-InputPrompt'))
                  .map(el => el.textContent.trim())""",
        VISIBLE_PANEL,
    )
    try:
        kernels = [(k["id"][:8], k.get("execution_state")) for k in _server(page).api("/api/kernels")]
    except Exception as exc:  # noqa: BLE001 - a description must not raise
        kernels = [f"unavailable: {exc}"]
    shot = Path(tempfile.mkdtemp(prefix="anima-browser-")) / "page.png"
    try:
        page.screenshot(path=str(shot), full_page=True)
    except Exception:  # noqa: BLE001
        shot = None
    return (
        f"cell prompts: {prompts}\nkernels: {kernels}\nerror outputs: {error_outputs(page)}\n"
        f"console errors: {console_errors(page)}\npage screenshot: {shot}"
    )


def error_outputs(page: Any, allow_stderr: bool = False) -> list[str]:
    """Texts of error outputs (and stderr, unless allowed) and widget display failures."""
    found = page.evaluate(
        """([panelSel, stderrMime]) => {
            const panel = document.querySelector(panelSel);
            if (!panel) { return [['missing', 'no visible notebook panel']]; }
            const out = [];
            for (const el of panel.querySelectorAll('.jp-OutputArea-output')) {
                const text = el.textContent || '';
                if (el.getAttribute('data-mime-type') === stderrMime) { out.push(['stderr', text]); }
                if (text.includes('Error displaying widget')) { out.push(['widget', text]); }
            }
            return out;
        }""",
        [VISIBLE_PANEL, STDERR_MIME],
    )
    problems = []
    for kind, text in found:
        if kind == "stderr" and _ERROR_TEXT.search(text):
            kind = "error"
        if allow_stderr and kind == "stderr":
            continue
        problems.append(f"[{kind}] {text.strip()[:600]}")
    return problems


def assert_no_error_outputs(page: Any, allow_stderr: bool = False) -> None:
    """Fail on an error output, on "Error displaying widget", and on stderr unless allowed."""
    problems = error_outputs(page, allow_stderr)
    assert not problems, "notebook shows errors:\n" + "\n".join(problems)


# -- pictures ----------------------------------------------------------------------------------
def image_of(locator: Any, settle_ms: int = 300) -> np.ndarray:
    """The element as an RGB array, shape (h, w, 3) uint8 (scrolled into view first)."""
    from PIL import Image

    locator.scroll_into_view_if_needed()
    locator.page.wait_for_timeout(settle_ms)
    png = locator.screenshot(animations="disabled")
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB"))


def screenshot(locator: Any, path: Path | str, settle_ms: int = 300) -> Path:
    """Save the element as a PNG at ``path`` (use a pytest tmp dir) and print the path."""
    from PIL import Image

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    Image.fromarray(image_of(locator, settle_ms)).save(path)
    print(f"screenshot: {path}")
    return path


def count_drawn_pixels(image: np.ndarray, tolerance: int = 24) -> int:
    """Pixels that differ from the background (the most common colour) by > ``tolerance``."""
    rgb = np.asarray(image)[..., :3].astype(np.int16)
    flat = rgb.reshape(-1, 3)
    packed = (flat[:, 0].astype(np.int32) << 16) | (flat[:, 1] << 8) | flat[:, 2]
    values, counts = np.unique(packed, return_counts=True)
    bg = values[np.argmax(counts)]
    background = np.array([(bg >> 16) & 255, (bg >> 8) & 255, bg & 255], dtype=np.int16)
    return int(np.count_nonzero(np.abs(flat - background).max(axis=1) > tolerance))


def canvas_has_drawing(locator: Any, min_pixels: int = 500, tolerance: int = 24) -> bool:
    """Whether the element shows at least ``min_pixels`` non-background pixels."""
    return count_drawn_pixels(image_of(locator), tolerance) >= min_pixels


def changed_pixels(before: np.ndarray, after: np.ndarray, tolerance: int = 24) -> int:
    """Number of pixels whose colour changed by more than ``tolerance`` between two images."""
    if before.shape != after.shape:
        raise ValueError(f"images differ in shape: {before.shape} and {after.shape}")
    diff = np.abs(before.astype(np.int16) - after.astype(np.int16)).max(axis=-1)
    return int(np.count_nonzero(diff > tolerance))


def color_centroid(image: np.ndarray, rgb: tuple[int, int, int], rows: slice = slice(None),
                   tolerance: int = 40) -> tuple[float, float] | None:
    """Mean (x, y) in pixels of the pixels within ``tolerance`` of colour ``rgb`` among
    ``rows`` of an image from :func:`image_of` (None if there are none): where a marker is."""
    part = np.asarray(image)[rows, :, :3].astype(np.int16)
    ys, xs = np.nonzero(np.abs(part - np.array(rgb, dtype=np.int16)).max(axis=-1) <= tolerance)
    if xs.size == 0:
        return None
    return float(xs.mean()), float(ys.mean() + (rows.start or 0))


# -- controls ------------------------------------------------------------------------------------
def press_key(page: Any, selector: str, key: str, times: int = 1) -> None:
    """Focus the first element matching ``selector`` (e.g. a slider's ``.noUi-handle``),
    scrolled into view, and press ``key`` ``times`` times (a student's arrow keys)."""
    handle = page.locator(selector).first
    handle.scroll_into_view_if_needed()
    handle.focus()
    for _ in range(times):
        page.keyboard.press(key)


def slide(page: Any, slider: str, key: str, times: int, until: str, timeout: float = 5.0) -> None:
    """Press ``key`` ``times`` times on the slider ``slider`` (a selector of the ipywidgets
    slider) and wait until its readout ``x`` satisfies the JavaScript condition ``until``,
    e.g. ``"x >= 0.99"``: the kernel has the new value once the readout shows it."""
    press_key(page, f"{slider} .noUi-handle", key, times)
    readout = page.locator(f"{slider} .widget-readout").first
    page.wait_for_function(
        f"el => {{ const x = parseFloat(el.textContent); return {until}; }}",
        arg=readout.element_handle(), timeout=timeout * 1000)


def assert_slider_changes(page: Any, slider: str, picture: Any, path: Path | str, *, times: int,
                          until: str, key: str = "ArrowRight", settle_ms: int = 800,
                          at_least: int = 150, what: str = "the slider") -> tuple[np.ndarray, np.ndarray]:
    """Move a slider (as :func:`slide`) and check that the element ``picture`` changed by more
    than ``at_least`` pixels ``settle_ms`` later; saves the new picture at ``path``.
    Returns the (before, after) images for further checks."""
    before = image_of(picture)
    slide(page, slider, key, times, until)
    page.wait_for_timeout(settle_ms)
    after = image_of(picture, settle_ms=0)
    save_image(after, path)
    changed = changed_pixels(before, after)
    assert changed > at_least, f"{what} left the picture as it was ({changed} pixels changed)"
    return before, after


def assert_play_moves(page: Any, scope: str, picture: Any, path: Path | str,
                      at_least: int = 150, what: str = "Play", start_ms: int = 500,
                      gap_ms: int = 400) -> None:
    """Press the Play button in ``scope``, check that two pictures ``gap_ms`` apart (the first
    ``start_ms`` after the press) differ by more than ``at_least`` pixels, saving the second
    at ``path``; then press Pause."""
    page.locator(f"{scope} .anima-play").first.click()
    page.wait_for_timeout(start_ms)
    a = image_of(picture, settle_ms=0)
    page.wait_for_timeout(gap_ms)
    b = image_of(picture, settle_ms=0)
    save_image(b, path)
    moved = changed_pixels(a, b)
    assert moved > at_least, f"{what} did not move the picture ({moved} pixels changed)"
    page.locator(f"{scope} .anima-pause").first.click()


def save_image(image: np.ndarray, path: Path | str) -> Path:
    """Save an RGB array from :func:`image_of` as a PNG and print the path."""
    from PIL import Image

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    Image.fromarray(image).save(path)
    print(f"screenshot: {path}")
    return path


#: Injected before a page loads (``page.add_init_script(FRAME_PROBE)``): counts render passes
#: (animation-frame callbacks that issue WebGL draw calls) and *fresh* passes, those that
#: draw something new: a pass that uploads a buffer or texture of at least
#: ``window.__frames.minBytes`` bytes (a skinned flock's bone texture, a streamed vertex
#: array) or draws points from another vertex buffer than the pass before (a flipbook
#: frame). Read it with :func:`measure_frame_rate`.
FRAME_PROBE = """
(() => {
  const f = window.__frames = {passes: [], fresh: [], pass: 0, drawnPass: -1, freshPass: -1,
                               dirty: false, lastPoints: null, minBytes: 1e12};
  const raf = window.requestAnimationFrame.bind(window);
  window.requestAnimationFrame = cb => raf(t => { f.pass += 1; cb(t); });
  for (const proto of [WebGLRenderingContext.prototype, WebGL2RenderingContext.prototype]) {
    const bind = proto.bindBuffer;
    proto.bindBuffer = function (target, buffer) {
      if (target === this.ARRAY_BUFFER) this.__arrayBuffer = buffer;
      return bind.call(this, target, buffer);
    };
    for (const name of ['bufferData', 'bufferSubData', 'texImage2D', 'texSubImage2D']) {
      const original = proto[name];
      proto[name] = function (...args) {
        if (args.some(a => ArrayBuffer.isView(a) && a.byteLength >= f.minBytes)) f.dirty = true;
        return original.apply(this, args);
      };
    }
    for (const name of ['drawElements', 'drawArrays']) {
      const original = proto[name];
      proto[name] = function (...args) {
        const now = performance.now();
        if (name === 'drawArrays' && args[0] === this.POINTS && this.__arrayBuffer !== f.lastPoints) {
          f.lastPoints = this.__arrayBuffer;
          f.dirty = true;
        }
        if (f.drawnPass !== f.pass) { f.drawnPass = f.pass; f.passes.push(now); }
        if (f.dirty && f.freshPass !== f.pass) { f.freshPass = f.pass; f.fresh.push(now); }
        f.dirty = false;
        return original.apply(this, args);
      };
    }
  }
})();
"""

_FRAME_RATES = """
([minBytes, ms]) => new Promise(resolve => {
  const f = window.__frames;
  f.minBytes = minBytes;
  const t0 = performance.now();
  setTimeout(() => {
    const t1 = performance.now(), inside = ts => ts.filter(t => t >= t0 && t <= t1).length;
    resolve([1000 * inside(f.passes) / (t1 - t0), 1000 * inside(f.fresh) / (t1 - t0)]);
  }, ms);
})
"""


def measure_frame_rate(page: Any, scope: str, min_bytes: int, seconds: float = 3.0,
                       warmup_ms: int = 600, later_ms: int | None = None) -> list[float]:
    """Press the Play button inside ``scope``, wait ``warmup_ms``, count for ``seconds``;
    with ``later_ms``, keep playing until that long after Play and count again; then press
    Pause. Returns [render passes per second, fresh frames per second] for each window
    (needs :data:`FRAME_PROBE` injected before the page loaded)."""
    page.locator(f"{scope} .anima-play").first.click()
    start = time.monotonic()
    page.wait_for_timeout(warmup_ms)
    rates = page.evaluate(_FRAME_RATES, [int(min_bytes), int(seconds * 1000)])
    if later_ms is not None:
        page.wait_for_timeout(max(0, later_ms - 1000 * (time.monotonic() - start)))
        rates += page.evaluate(_FRAME_RATES, [int(min_bytes), int(seconds * 1000)])
    page.locator(f"{scope} .anima-pause").first.click()
    return rates
