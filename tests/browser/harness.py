"""Reusable pieces for browser tests: JupyterLab in headless Chromium, driven by Playwright.

What a browser test does, in order::

    page = new_page(browser, server)           # the fixtures in conftest.py do this
    open_notebook(page, "02_keyframing")       # /lab/tree/NAME.ipynb?reset&token=..., kernel idle
    run_all_cells(page, marker="DONE")         # Run menu > Run All Cells, wait for the marker
    assert_no_error_outputs(page)              # no error output, no "Error displaying widget"
    canvas = page.locator(VISIBLE_PANEL + " canvas").first
    before = image_of(canvas)                  # a picture once it holds still
    slide(page, slider, "ArrowRight", 5, "x >= 0.25")  # readout reached, the kernel has it
    after = wait_for_picture_change(canvas, before, 150, what="the slider to redraw")
    save_image(after, tmp_path / "scene.png")  # prints the path: look at it
    assert_no_kernel_errors(page)              # no error from a cell or a widget callback
    assert_clean_console(page)                 # console errors, minus the one harmless one

Tests wait for states, never for a fixed time: a readout's text, the kernel's answer to the
page's requests (:class:`KernelTraffic` reads the page's kernel websockets), a picture that
changed or holds still, an output that appeared; every wait is bounded and says what it
waited for when it fails (:func:`wait_until`). The only timed windows are the frame-rate
probe's (:func:`measure_frame_rate`), which measures over time on purpose.

The facts these helpers rely on are in ``../shared/BROWSER_NOTES.md`` (measured with
JupyterLab 4.6, ipywidgets 8.1, pythreejs 2.4.2, Chromium 156). Nothing here writes into
the repository: the server's root is a temporary copy of ``chapters/``.
"""

from __future__ import annotations

import io
import json
import math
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
from collections.abc import Callable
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
#: Kernel stderr known to be harmless (:meth:`KernelTraffic.errors` checks the comm ids):
#: (1) when a notebook opens, the widget manager asks the kernel for its widgets through a
#: ``jupyter.widget.control`` comm before the notebook has imported ipywidgets; the kernel
#: logs that the target is unknown and then that this comm does not exist. (2) A message the
#: page sent to a widget just before the kernel closed it (the page answering a player's
#: ``stop`` as the player retires that animation action) is refused with "No such comm".
CONTROL_TARGET = "jupyter.widget.control"
_UNKNOWN_CONTROL = re.compile(r"No such comm target registered: jupyter\.widget\.control")
_NO_SUCH_COMM = re.compile(r"No such comm: ([0-9a-f-]+)")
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


def start_jupyter_lab(root_dir: Path, state_dir: Path, timeout: float = 90.0,
                      attempts: int = 5) -> JupyterServer:
    """Start ``python -m jupyter lab`` on a free loopback port with a random token.

    A port that :func:`free_port` found free can be taken by another process before the
    server binds it; the server then exits saying so, and another free port is tried (up to
    ``attempts`` ports). The server that answers is checked to be this one (its pid in the
    runtime directory's server file), not another listening on the same port.

    Parameters
    ----------
    root_dir : Path
        The server's root (a temporary copy of ``chapters/``).
    state_dir : Path
        Temporary home for the server's log, runtime files, Lab settings and workspaces,
        so that nothing is written to the user's ``~/.jupyter``.
    timeout : float
        Seconds to wait for ``/api/status`` to answer, per attempt.
    attempts : int
        Ports to try when the chosen one is taken before the server binds it.
    """
    token = secrets.token_hex(16)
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
    # Lab asks "get notified about official Jupyter news?" in a toast that can cover widgets.
    notification = state_dir / "lab-settings" / "@jupyterlab" / "apputils-extension"
    notification.mkdir(parents=True, exist_ok=True)
    (notification / "notification.jupyterlab-settings").write_text(
        json.dumps({"fetchNews": "false", "checkForUpdates": False})
    )
    failures = []
    for attempt in range(attempts):
        log_path = state_dir / f"jupyter-lab-{attempt}.log"
        server = _launch_lab(root_dir, state_dir, log_path, free_port(), token, env)
        try:
            _wait_for_server(server, state_dir / "runtime", timeout)
            return server
        except _PortTaken as exc:
            failures.append(str(exc))
    raise RuntimeError(f"JupyterLab could not bind a port in {attempts} attempts: {failures}")


class _PortTaken(RuntimeError):
    """The server exited because its port was taken between the choice and the bind."""


def _launch_lab(root_dir: Path, state_dir: Path, log_path: Path, port: int, token: str,
                env: dict) -> JupyterServer:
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
    log = open(log_path, "wb")  # noqa: SIM115 - the server keeps writing to it
    process = subprocess.Popen(
        cmd, stdout=log, stderr=subprocess.STDOUT, env=env, cwd=root_dir,
        stdin=subprocess.DEVNULL,
    )
    log.close()
    return JupyterServer(f"http://127.0.0.1:{port}", token, Path(root_dir), log_path, process)


_PORT_TAKEN = re.compile(r"already in use|is not available|no available port")


def _wait_for_server(server: JupyterServer, runtime_dir: Path, timeout: float) -> None:
    """Wait until ``server`` answers ``/api/status`` and its server file names its pid."""
    port = urllib.parse.urlsplit(server.url).port
    deadline = time.monotonic() + timeout
    while True:
        if server.process.poll() is not None:
            log = server.log_tail()
            if _PORT_TAKEN.search(log):
                raise _PortTaken(f"port {port} was taken: {log.splitlines()[-1:]}")
            raise RuntimeError(f"JupyterLab exited with code {server.process.returncode}:\n{log}")
        try:
            server.api("/api/status", timeout=2)
            if _serves_port(runtime_dir, server.process.pid, port):
                return
        except (OSError, urllib.error.URLError, ValueError):
            pass  # not listening yet, or another server on the port refuses our token
        if time.monotonic() > deadline:
            server.stop()
            raise RuntimeError(f"JupyterLab did not answer within {timeout:g} s:\n{server.log_tail()}")
        time.sleep(0.25)  # poll interval of a bounded wait


def _serves_port(runtime_dir: Path, pid: int, port: int | None) -> bool:
    """Whether the server file of process ``pid`` says it listens on ``port``."""
    try:
        info = json.loads((runtime_dir / f"jpserver-{pid}.json").read_text())
    except (OSError, ValueError):
        return False
    return info.get("port") == port


# -- waiting for a state ---------------------------------------------------------------------------
def wait_until(predicate: Callable[[], Any], timeout: float, what: str | Callable[[], str],
               page: Any = None, interval: float = 0.05) -> Any:
    """Call ``predicate`` until it returns something truthy, and return that.

    Fails after ``timeout`` seconds with "waited N s for WHAT" (``what`` may be a function
    that describes the state reached, called only then). With ``page``, the poll
    interval is spent inside Playwright, so that the page's events (console, kernel
    messages) keep arriving while the test waits.
    """
    deadline = time.monotonic() + timeout
    while True:
        value = predicate()
        if value:
            return value
        if time.monotonic() > deadline:
            raise AssertionError(f"waited {timeout:g} s for {what() if callable(what) else what}")
        if page is not None:
            page.wait_for_timeout(interval * 1000)  # poll interval of a bounded wait
        else:
            time.sleep(interval)  # poll interval of a bounded wait


def wait_for_paint(page: Any) -> None:
    """Wait until the browser has painted twice (layout and drawing after a scroll or click)."""
    page.evaluate("() => new Promise(done => requestAnimationFrame(() => requestAnimationFrame(done)))")


# -- kernel traffic ---------------------------------------------------------------------------------
@dataclass
class KernelMessage:
    """One Jupyter message on a page's kernel websocket."""

    sent: bool          # True: from the page to the kernel
    channel: str
    msg_type: str
    msg_id: str
    parent_id: str
    parent_type: str
    content: dict
    at: float           # time.monotonic() when Playwright delivered it
    doing: str          # what the test said it was doing then (KernelTraffic.doing)


#: The record's mark for a new websocket to a kernel (not a Jupyter message type).
CONNECTED = "(connected)"
_ANSI = re.compile(r"\x1b\[[0-9;]*[A-Za-z]")


def decode_kernel_frame(payload: bytes | str) -> tuple[str, dict, dict, dict]:
    """(channel, header, parent_header, content) of one websocket frame.

    JupyterLab 4 speaks ``v1.kernel.websocket.jupyter.org``: a binary frame is a count n
    (uint64, little-endian), n offsets, then the channel name and the message parts
    (header, parent header, metadata, content, buffers...). A text frame is the older
    JSON message with a ``channel`` key.
    """
    if isinstance(payload, str):
        msg = json.loads(payload)
        return msg.get("channel", ""), msg["header"], msg.get("parent_header") or {}, msg.get("content") or {}
    count = int.from_bytes(payload[:8], "little")
    offsets = [int.from_bytes(payload[8 + 8 * i:16 + 8 * i], "little") for i in range(count)]
    parts = [payload[offsets[i]:offsets[i + 1]] for i in range(count - 1)]
    channel = parts[0].decode()
    header, parent = json.loads(parts[1]), json.loads(parts[2] or b"{}")
    content = json.loads(parts[4]) if len(parts) > 4 and parts[4] else {}
    return channel, header, parent, content


class KernelTraffic:
    """The Jupyter messages between one page and its kernels, in the order they arrive.

    Set :attr:`doing` to say what the test is doing; every message records it, so that an
    error from a widget callback names the slider that was being moved.
    """

    def __init__(self) -> None:
        self.messages: list[KernelMessage] = []
        self.undecoded = 0
        self.doing = ""

    def watch(self, ws: Any) -> None:
        """Listen to a websocket of the page (a Playwright ``page.on("websocket")`` handler)."""
        if "/api/kernels/" not in ws.url:
            return
        # Lab connects anew after a kernel restart: record that (what came before is over).
        self.messages.append(KernelMessage(False, "", CONNECTED, "", "", "", {"url": ws.url},
                                           time.monotonic(), self.doing))
        ws.on("framesent", lambda payload: self._record(True, payload))
        ws.on("framereceived", lambda payload: self._record(False, payload))

    def _record(self, sent: bool, payload: bytes | str) -> None:
        try:
            channel, header, parent, content = decode_kernel_frame(payload)
        except (ValueError, KeyError, IndexError, UnicodeDecodeError):
            self.undecoded += 1
            return
        self.messages.append(KernelMessage(
            sent, channel, header.get("msg_type", ""), header.get("msg_id", ""),
            parent.get("msg_id", ""), parent.get("msg_type", ""), content,
            time.monotonic(), self.doing))

    def mark(self) -> int:
        """A position in the record: pass it as ``since`` to look only at later messages."""
        return len(self.messages)

    def restarts(self, since: int = 0) -> list[int]:
        """Positions of new kernel connections and (re)start reports since ``since``."""
        return [i for i, m in enumerate(self.messages[since:], start=since)
                if m.msg_type == CONNECTED or (not m.sent and m.msg_type == "status" and
                                               m.content.get("execution_state") in ("starting", "restarting"))]

    def since_restart(self, since: int = 0) -> int:
        """``since``, or the position of the last kernel (re)start after it."""
        restarts = self.restarts(since)
        return restarts[-1] if restarts else since

    def printed(self, text: str, since: int = 0) -> bool:
        """Whether the kernel has printed or displayed ``text`` (as plain text) since ``since``."""
        for m in self.messages[since:]:
            if m.sent:
                continue
            if m.msg_type == "stream" and text in m.content.get("text", ""):
                return True
            if m.msg_type in ("execute_result", "display_data") and \
                    text in str((m.content.get("data") or {}).get("text/plain", "")):
                return True
        return False

    def unanswered(self, since: int = 0) -> list[KernelMessage]:
        """Requests the page sent on the shell channel (cell runs, widget changes) that the
        kernel has not yet finished: no "idle" status with that parent yet."""
        start = self.since_restart(since)
        done = {m.parent_id for m in self.messages[start:] if not m.sent and
                m.msg_type == "status" and m.content.get("execution_state") == "idle"}
        return [m for m in self.messages[start:]
                if m.sent and m.channel == "shell" and m.msg_id not in done]

    def errors(self, since: int = 0) -> list[str]:
        """Errors the kernel reported: error messages, tracebacks on stderr, and anything a
        widget callback wrote to stderr (which Lab shows in no cell, only in its log)."""
        gone = {m.content.get("comm_id") for m in self.messages
                if (m.sent and m.msg_type == "comm_open" and m.content.get("target_name") == CONTROL_TARGET)
                or (not m.sent and m.msg_type == "comm_close")}

        def harmless(line: str) -> bool:
            unknown = _NO_SUCH_COMM.fullmatch(line)
            return bool(_UNKNOWN_CONTROL.fullmatch(line) or (unknown and unknown.group(1) in gone))

        found = []
        for m in self.messages[since:]:
            if m.sent:
                continue
            if m.msg_type == "error":
                text = "\n".join(m.content.get("traceback") or []) or \
                    f"{m.content.get('ename')}: {m.content.get('evalue')}"
            elif m.msg_type == "stream" and m.content.get("name") == "stderr":
                text = m.content.get("text", "")
                if m.parent_type == "execute_request" and not _ERROR_TEXT.search(_ANSI.sub("", text)):
                    continue  # a cell's stderr: error_outputs() judges it where it shows
                if all(harmless(line.strip()) for line in text.strip().splitlines()):
                    continue
            else:
                continue
            found.append(f"[while {m.doing or 'running the notebook'}, after a {m.parent_type}] "
                         f"{_ANSI.sub('', text).strip()[-1500:]}")
        return found


def kernel_traffic(page: Any) -> KernelTraffic:
    """The :class:`KernelTraffic` of a page made by :func:`new_page`."""
    try:
        return _TRAFFIC[page]
    except KeyError:
        raise RuntimeError("make the page with harness.new_page(browser, server)") from None


def assert_no_kernel_errors(page: Any, since: int = 0) -> None:
    """Fail if the kernel reported an error (a cell's or a widget callback's) since ``since``."""
    traffic = kernel_traffic(page)
    errors = traffic.errors(since)
    assert not errors, "the kernel reported errors:\n" + "\n".join(errors)
    assert traffic.undecoded == 0, f"{traffic.undecoded} kernel messages could not be read"


def wait_for_kernel_answers(page: Any, since: int = 0, timeout: float = 30.0,
                            what: str = "the kernel to finish the page's requests") -> None:
    """Wait until the kernel has finished every request the page sent since ``since``."""
    traffic = kernel_traffic(page)
    wait_until(lambda: not traffic.unanswered(since), timeout, what, page)


#: Kernel silence that counts as settled: longer than the widgets' trailing timers (a
#: throttle's 50 ms, a debounce's 300 ms), which run after the request that started them ends.
SETTLED_QUIET = 0.6


def wait_for_kernel_settled(page: Any, since: int = 0, timeout: float = 30.0,
                            quiet: float = SETTLED_QUIET) -> None:
    """Wait until the kernel has finished the page's requests and then sent nothing for
    ``quiet`` seconds (so a throttled or debounced redraw has run too)."""
    traffic = kernel_traffic(page)

    def settled() -> bool:
        if traffic.unanswered(since):
            return False
        last = traffic.messages[-1].at if traffic.messages else 0.0
        return time.monotonic() - last >= quiet

    wait_until(settled, timeout, f"the kernel to finish and stay quiet for {quiet:g} s", page)


_SHOWN = """handle => {
    const slider = handle.closest('.widget-slider');
    const readout = slider.querySelector('.widget-readout');
    return [Array.from(slider.querySelectorAll('.noUi-handle')).indexOf(handle),
            parseFloat(handle.getAttribute('aria-valuenow')),
            readout ? readout.textContent.trim() : null];
}"""
_NUMBER = re.compile(r"[-+]?\d*\.?(\d*)(?:e([-+]?\d+))?")


def _shows(state: dict, shown: list) -> bool:
    """Whether a widget state update holds what the slider shows: ``[handle index,
    aria-valuenow, readout text]`` (a selection slider's state is the index, the handle's
    position; a value is compared with the readout to the digits it shows)."""
    index, position, readout = shown
    if "index" in state:
        got = state["index"]
        return (got[index] if isinstance(got, list) else got) == position
    got = state.get("value")
    if isinstance(got, list):
        return index < len(got) and math.isclose(got[index], position, rel_tol=1e-6, abs_tol=1e-9)
    if not isinstance(got, (int, float)) or isinstance(got, bool):
        return False
    number = _NUMBER.fullmatch(readout.replace("\u2212", "-")) if readout else None
    if number is None:  # no numeric readout: the handle's position is the value
        return math.isclose(got, position, rel_tol=1e-6, abs_tol=1e-9)
    digits, exponent = len(number.group(1)), int(number.group(2) or 0)
    return abs(got - float(number.group(0))) <= 0.5 * 10.0 ** (exponent - digits) + 1e-9


def wait_for_slider_in_kernel(page: Any, handle: Any, since: int, timeout: float = 30.0,
                              what: str = "the slider") -> None:
    """Wait until the last value the page sent since ``since`` for the slider of ``handle``
    (a ``.noUi-handle`` locator) is the one the slider shows, and the kernel has finished
    handling it.

    The slider's widget is that of the first value update sent since ``since``: start from
    a kernel with nothing to do (:func:`wait_for_kernel_answers`), press the slider's keys,
    then call this. Values of other sliders that the kernel's answer moved (a scrubber whose
    range changed) are not the slider's. The page holds back a widget's changes while the
    kernel works on the previous one and then sends only the latest, so what the slider
    shows must be the last value sent, not just one of them.
    """
    traffic = kernel_traffic(page)
    found: list[str | None] = [None]

    def updates() -> list[KernelMessage]:
        sent = [m for m in traffic.messages[since:] if m.sent and m.msg_type == "comm_msg"
                and (m.content.get("data") or {}).get("method") == "update"
                and {"value", "index"} & set((m.content["data"].get("state") or {}))]
        if found[0] is None and sent:
            found[0] = sent[0].content.get("comm_id")
        return [m for m in sent if m.content.get("comm_id") == found[0]]

    def arrived() -> bool:
        sent = updates()
        if not sent or not _shows(sent[-1].content["data"]["state"], handle.evaluate(_SHOWN)):
            return False
        return sent[-1] not in traffic.unanswered(since)

    def state() -> str:
        sent = [m.content["data"]["state"] for m in updates()]
        waiting = [(m.msg_type, (m.content.get("data") or {}).get("state"))
                   for m in traffic.unanswered(since)]
        return (f"{what} to reach the kernel; it shows (handle, position, readout) "
                f"{handle.evaluate(_SHOWN)}; values sent: {sent[-5:]}; "
                f"requests unfinished: {waiting[:5]}")

    wait_until(arrived, timeout, state, page)


# -- the browser --------------------------------------------------------------------------------
def launch_browser(playwright: Any) -> Any:
    """Launch Debian's Chromium headless with software WebGL (a Playwright ``Browser``)."""
    return playwright.chromium.launch(
        executable_path=str(CHROMIUM), args=CHROMIUM_ARGS, headless=True
    )


_SERVERS: weakref.WeakKeyDictionary[Any, JupyterServer] = weakref.WeakKeyDictionary()
_CONSOLE: weakref.WeakKeyDictionary[Any, list[tuple[str, str]]] = weakref.WeakKeyDictionary()
_NOTEBOOKS: weakref.WeakKeyDictionary[Any, str] = weakref.WeakKeyDictionary()
_TRAFFIC: weakref.WeakKeyDictionary[Any, KernelTraffic] = weakref.WeakKeyDictionary()


def new_page(browser: Any, server: JupyterServer, width: int = 1280, height: int = 1000) -> Any:
    """A fresh page in its own context, tied to ``server``, recording console messages and
    the messages between the page and its kernels (:func:`kernel_traffic`)."""
    context = browser.new_context(viewport={"width": width, "height": height})
    page = context.new_page()
    page.set_default_timeout(30_000)
    _SERVERS[page] = server
    messages: list[tuple[str, str]] = []
    _CONSOLE[page] = messages
    page.on("console", lambda msg: messages.append((msg.type, msg.text)))
    page.on("pageerror", lambda exc: messages.append(("pageerror", str(exc))))
    traffic = _TRAFFIC[page] = KernelTraffic()
    page.on("websocket", traffic.watch)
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
        time.sleep(0.2)  # poll interval of a bounded wait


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
    """Run > Run All Cells; wait for ``marker`` in an output (if given) and an idle kernel.

    The marker must come from this run: the kernel must print it after the menu click (an
    output of an earlier run, still on screen until its cell runs again, does not count).
    """
    traffic = kernel_traffic(page)
    since = traffic.mark()
    _click_menu(page, "Run", "Run All Cells")
    if marker is not None:
        try:
            wait_until(lambda: traffic.printed(marker, since), timeout,
                       f"the kernel to print {marker!r}", page, interval=0.2)
            wait_for_output_text(page, marker, timeout)
        except Exception as exc:
            raise AssertionError(
                f"marker {marker!r} did not appear within {timeout:g} s\n{describe(page)}"
            ) from exc
    wait_for_kernel_idle(page, timeout)


def restart_kernel(page: Any, timeout: float = 60.0) -> None:
    """Kernel > Restart Kernel..., confirm the dialog, and wait until the new kernel is idle."""
    traffic = kernel_traffic(page)
    since = traffic.mark()
    _click_menu(page, "Kernel", "Restart Kernel\u2026")
    dialog = page.locator(".jp-Dialog")
    dialog.locator(".jp-Dialog-button.jp-mod-accept").click()
    dialog.wait_for(state="detached", timeout=timeout * 1000)
    wait_until(lambda: traffic.restarts(since), timeout, "Lab to connect to the restarted kernel", page)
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
    traffic = _TRAFFIC.get(page)
    return (
        f"cell prompts: {prompts}\nkernels: {kernels}\nerror outputs: {error_outputs(page)}\n"
        f"kernel errors: {traffic.errors() if traffic else '(not recorded)'}\n"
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
def image_of(locator: Any, still: bool = True, timeout: float = 3.0) -> np.ndarray:
    """The element as an RGB array, shape (h, w, 3) uint8, scrolled into view and painted.

    With ``still`` (the default) screenshots are taken until two in a row are the same, so
    the picture is not caught half-drawn; a picture still moving after ``timeout`` seconds
    (a clip playing) is returned as its latest frame. ``still=False`` takes one screenshot
    (a frame of a playing clip).
    """
    locator.scroll_into_view_if_needed()
    wait_for_paint(locator.page)
    image = _screenshot_array(locator)
    deadline = time.monotonic() + timeout
    while still and time.monotonic() < deadline:
        again = _screenshot_array(locator)
        if again.shape == image.shape and np.array_equal(again, image):
            break
        image = again
    return image


def _screenshot_array(locator: Any) -> np.ndarray:
    from PIL import Image

    png = locator.screenshot(animations="disabled")
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB"))


def screenshot(locator: Any, path: Path | str, still: bool = True) -> Path:
    """Save the element as a PNG at ``path`` (use a pytest tmp dir) and print the path."""
    return save_image(image_of(locator, still), path)


def wait_for_picture_change(locator: Any, reference: np.ndarray, at_least: int = 150,
                            timeout: float = 20.0, what: str = "the picture to change",
                            still: bool = True) -> np.ndarray:
    """Wait until the element differs from ``reference`` in more than ``at_least`` pixels;
    return the new picture (once it is still, with ``still``; else the first changed frame)."""
    def changed() -> list[np.ndarray]:
        image = image_of(locator, still=False)
        return [image] if changed_pixels(reference, image) > at_least else []

    (image,) = wait_until(changed, timeout, what, locator.page)
    return image_of(locator) if still else image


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
    """Number of pixels whose colour changed by more than ``tolerance`` between two images.

    Two screenshots of one element can differ by a pixel row or column (its box lies on a
    fractional pixel, and the rounding follows the layout); they are compared over the part
    they share. A larger difference in size is a different element, and an error.
    """
    if before.shape != after.shape:
        if max(abs(a - b) for a, b in zip(before.shape[:2], after.shape[:2], strict=True)) > 2:
            raise ValueError(f"images differ in shape: {before.shape} and {after.shape}")
        rows, cols = min(before.shape[0], after.shape[0]), min(before.shape[1], after.shape[1])
        before, after = before[:rows, :cols], after[:rows, :cols]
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


def slide(page: Any, slider: str, key: str, times: int, until: str, timeout: float = 30.0) -> None:
    """Press ``key`` ``times`` times on the slider ``slider`` (a selector of the ipywidgets
    slider) and wait until its readout ``x`` (a number; ipywidgets writes minus as U+2212)
    satisfies the JavaScript condition ``until``, e.g. ``"x >= 0.99"``, and until the kernel
    has finished handling the value it shows."""
    wait_for_kernel_answers(page, timeout=timeout)
    handle = page.locator(f"{slider} .noUi-handle").first
    start = handle.get_attribute("aria-valuenow")
    since = kernel_traffic(page).mark()
    press_key(page, f"{slider} .noUi-handle", key, times)
    readout = page.locator(f"{slider} .widget-readout").first
    page.wait_for_function(
        f"el => {{ const x = parseFloat(el.textContent.replace(/\u2212/g, '-')); return {until}; }}",
        arg=readout.element_handle(), timeout=timeout * 1000)
    if handle.get_attribute("aria-valuenow") != start:  # else the kernel has it already
        wait_for_slider_in_kernel(page, handle, since, timeout=timeout, what=f"the slider {slider}")


def assert_slider_changes(page: Any, slider: str, picture: Any, path: Path | str, *, times: int,
                          until: str, key: str = "ArrowRight", at_least: int = 150,
                          what: str = "the slider", timeout: float = 20.0) -> tuple[np.ndarray, np.ndarray]:
    """Move a slider (as :func:`slide`) and wait until the element ``picture`` differs from
    how it was by more than ``at_least`` pixels (fails after ``timeout`` s); saves the new
    picture at ``path``. Returns the (before, after) images for further checks."""
    before = image_of(picture)
    slide(page, slider, key, times, until)
    after = wait_for_picture_change(picture, before, at_least, timeout,
                                    f"{what} to change the picture by over {at_least} pixels")
    save_image(after, path)
    return before, after


def assert_play_moves(page: Any, scope: str, picture: Any, path: Path | str,
                      at_least: int = 150, what: str = "Play", timeout: float = 20.0) -> None:
    """Press the Play button in ``scope``; wait until the element ``picture`` differs from
    the paused picture by more than ``at_least`` pixels, and then from that frame again (it
    keeps moving), saving the last frame at ``path``; then press Pause."""
    still = image_of(picture)
    page.locator(f"{scope} .anima-play").first.click()
    first = wait_for_picture_change(picture, still, at_least, timeout,
                                    f"{what} to move the picture", still=False)
    later = wait_for_picture_change(picture, first, at_least, timeout,
                                    f"{what} to keep moving the picture", still=False)
    save_image(later, path)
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
    # A measurement over time windows, on purpose: the warm-up, the counting window
    # (_FRAME_RATES) and the pause before the later window are what is being measured.
    page.wait_for_timeout(warmup_ms)
    rates = page.evaluate(_FRAME_RATES, [int(min_bytes), int(seconds * 1000)])
    if later_ms is not None:
        page.wait_for_timeout(max(0, later_ms - 1000 * (time.monotonic() - start)))
        rates += page.evaluate(_FRAME_RATES, [int(min_bytes), int(seconds * 1000)])
    page.locator(f"{scope} .anima-pause").first.click()
    return rates
