"""Coalescing of rapid UI events (slider storms, mouse drags) into a bounded update rate."""

from __future__ import annotations

import asyncio
import time
from collections.abc import Callable


class Throttle:
    """Call ``fn`` at most once per ``interval`` seconds, always ending on the latest call.

    The first call in a quiet period runs at once; calls that arrive sooner are merged
    into one trailing call scheduled on the kernel's event loop, with the most recent
    arguments. Without a running event loop (plain Python, tests) every call runs at once.

    Parameters
    ----------
    fn : callable
        The update to run.
    interval : float
        Minimum time between two runs (s); 0 disables throttling.
    """

    def __init__(self, fn: Callable[..., object], interval: float = 0.04) -> None:
        self.fn = fn
        self.interval = float(interval)
        self._last = -float("inf")
        self._pending: tuple | None = None
        self._handle: asyncio.TimerHandle | None = None

    def __call__(self, *args, **kwargs) -> None:
        try:
            loop = asyncio.get_running_loop()
        except RuntimeError:
            loop = None
        wait = self._last + self.interval - time.monotonic()
        if loop is None or wait <= 0:
            self._run(args, kwargs)
            return
        self._pending = (args, kwargs)
        if self._handle is None:
            self._handle = loop.call_later(wait, self._flush)

    def _flush(self) -> None:
        self._handle = None
        if self._pending is not None:
            args, kwargs = self._pending
            self._pending = None
            self._run(args, kwargs)

    def _run(self, args, kwargs) -> None:
        self._last = time.monotonic()
        self.fn(*args, **kwargs)


class Debounce:
    """Call ``fn`` once, ``wait`` seconds after the last of a burst of calls.

    For work that only matters once an interaction settles (a whole frame after difference
    frames, a clip rebuilt after a slider drag). Each call cancels the pending one and
    schedules a new one on the kernel's event loop with the latest arguments.

    Parameters
    ----------
    fn : callable
    wait : float
        Quiet time before ``fn`` runs (s).
    without_loop : {"call", "skip"}
        What a call does with no running event loop (plain Python, tests): run ``fn`` at
        once, or do nothing (when nothing is displayed anyway).
    """

    def __init__(self, fn: Callable[..., object], wait: float = 0.3,
                 without_loop: str = "call") -> None:
        if without_loop not in ("call", "skip"):
            raise ValueError(f"`without_loop` must be 'call' or 'skip'; got {without_loop!r}")
        self.fn = fn
        self.wait = float(wait)
        self.without_loop = without_loop
        self._handle: asyncio.TimerHandle | None = None
        self._pending: tuple | None = None

    @property
    def pending(self) -> bool:
        """Whether a call is waiting to run."""
        return self._handle is not None

    def __call__(self, *args, **kwargs) -> None:
        try:
            loop = asyncio.get_running_loop()
        except RuntimeError:
            if self.without_loop == "call":
                self.fn(*args, **kwargs)
            return
        self.cancel()
        self._pending = (args, kwargs)
        self._handle = loop.call_later(self.wait, self.flush)

    def cancel(self) -> None:
        """Drop the pending call, if any."""
        if self._handle is not None:
            self._handle.cancel()
        self._handle = None
        self._pending = None

    def flush(self) -> None:
        """Run the pending call now (if any)."""
        pending = self._pending
        self.cancel()
        if pending is not None:
            args, kwargs = pending
            self.fn(*args, **kwargs)
