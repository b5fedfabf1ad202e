"""Step through precomputed frames from a kernel timer: play, pause and a scrubber that follows.

Some motion three.js cannot play from a clip: in pythreejs 2.4.2 a keyframe track on a
mesh's ``morphTargetInfluences`` runs without moving the mesh (see
docs/design-notes/face.md). For such contents the view precomputes its frames with the core
and :class:`TimerPlayer` shows them one at a time from the asyncio loop that runs the kernel.
Each tick moves the scrubber to the elapsed time; the scrubber's observer asks the view to
show the frame nearest that time, so the timeline follows the playback and dragging it
shows any frame. The view sends only what a frame changes (a few morph influences, a
quaternion), never whole buffers.

Where a clip can carry the motion, prefer :class:`widgets.base.playback.ClipPlayer`: it
needs no message from the kernel per frame.
"""

from __future__ import annotations

import asyncio
import time
from collections.abc import Callable

import ipywidgets as ipw
import numpy as np
import numpy.typing as npt

from sandbox.checks import as_finite_array, check_positive, check_strictly_increasing

from .controls import slider
from .messages import MessageLine

__all__ = ["TimerPlayer"]


class TimerPlayer:
    """Play, Pause and a time scrubber over frames sampled at ``times``, from a kernel timer.

    Parameters
    ----------
    times : array-like, shape (m,)
        Time of each frame in seconds, strictly increasing, m >= 1.
    show_frame : callable
        ``show_frame(i)`` shows frame ``i`` (an int in [0, m)); called whenever the scrubber
        moves, by a tick, a drag or :meth:`seek`.
    fps : float, optional
        Ticks per second while playing (and the scrubber's step is ``1 / fps``).
    message : MessageLine, optional
        Where a refused value from ``show_frame`` is shown (a new line by default; the
        view places ``message.widget`` in its layout).
    width : str, optional
        CSS width of the scrubber.

    Attributes
    ----------
    times : ndarray, shape (m,)
    fps : float
    play_button, pause_button : ipywidgets.Button
        CSS classes ``anima-play`` and ``anima-pause``.
    time_slider : ipywidgets.FloatSlider
        The scrubber, from ``times[0]`` to ``times[-1]`` (CSS class ``anima-scrubber``).
    widget : ipywidgets.HBox
        The three controls, to place under the view.
    message : MessageLine

    Examples
    --------
    >>> shown = []
    >>> player = TimerPlayer([0.0, 0.5, 1.0], shown.append, fps=2)
    >>> player.frame(0.3), player.frame(0.2)
    (1, 0)
    >>> player.seek(1.0); shown
    [2]
    >>> player.play()  # no running event loop (plain Python): shows the last frame
    >>> player.playing, player.time_slider.value
    (False, 1.0)
    """

    def __init__(
        self,
        times: npt.ArrayLike,
        show_frame: Callable[[int], object],
        fps: float = 30.0,
        *,
        message: MessageLine | None = None,
        width: str = "340px",
    ) -> None:
        self.times = as_finite_array("times", times, ndim=1)
        if self.times.size == 0:
            raise ValueError("`times` must hold at least one frame time; got none")
        check_strictly_increasing("times", self.times)
        if not callable(show_frame):
            raise ValueError(f"`show_frame` must be callable; got {show_frame!r}")
        self.fps = check_positive("fps", fps)
        self._show_frame = show_frame
        self._midpoints = 0.5 * (self.times[1:] + self.times[:-1])
        self._task: asyncio.Task | None = None
        self.message = MessageLine() if message is None else message
        self.play_button = ipw.Button(description="Play", icon="play",
                                      layout=ipw.Layout(width="auto"))
        self.pause_button = ipw.Button(description="Pause", icon="pause",
                                       layout=ipw.Layout(width="auto"))
        self.play_button.add_class("anima-play")
        self.pause_button.add_class("anima-pause")
        self.time_slider = slider("t (s)", float(self.times[0]), float(self.times[0]),
                                  float(self.times[-1]), 1.0 / self.fps, width=width,
                                  label_width="60px")
        self.time_slider.add_class("anima-scrubber")
        self.play_button.on_click(self.message.guard(lambda _button: self.play()))
        self.pause_button.on_click(self.message.guard(lambda _button: self.pause()))
        self.time_slider.observe(self.message.guard(self._on_scrub), names="value")
        self.widget = ipw.HBox([self.play_button, self.pause_button, self.time_slider])

    # -- public ----------------------------------------------------------------------------
    @property
    def duration(self) -> float:
        """Seconds from the first frame to the last."""
        return float(self.times[-1] - self.times[0])

    @property
    def playing(self) -> bool:
        """Whether the timer is stepping the frames now."""
        return self._task is not None and not self._task.done()

    def frame(self, t: float) -> int:
        """Index of the frame nearest time ``t`` (s); times outside the clip give an end frame."""
        return int(np.searchsorted(self._midpoints, float(t), side="left"))

    def seek(self, t: float) -> None:
        """Move the scrubber to ``t`` (s, clamped to the clip) and show the frame nearest it."""
        t = float(np.clip(float(t), self.times[0], self.times[-1]))
        if self.time_slider.value == t:
            self._show_frame(self.frame(t))  # the observer fires only on a change
        else:
            self.time_slider.value = t

    def play(self) -> None:
        """Play from the first frame on the running event loop (the kernel's).

        Without a running loop (plain Python, a test) there is no timer: the last frame is
        shown at once.
        """
        self.pause()
        try:
            loop = asyncio.get_running_loop()
        except RuntimeError:
            self.seek(float(self.times[-1]))
            return
        self._task = loop.create_task(self.run())

    def pause(self) -> None:
        """Stop the timer; the frame shown stays."""
        if self._task is not None:
            self._task.cancel()
            self._task = None

    async def run(self) -> None:
        """Step through the frames once, a tick every ``1 / fps`` s, ending on the last one."""
        start = time.monotonic()
        while (elapsed := time.monotonic() - start) <= self.duration:
            self.seek(float(self.times[0]) + elapsed)
            await asyncio.sleep(1.0 / self.fps)
        self.seek(float(self.times[-1]))
        self._task = None

    def _on_scrub(self, change: dict) -> None:
        self._show_frame(self.frame(change["new"]))

    def _repr_mimebundle_(self, **kwargs):
        return self.widget._repr_mimebundle_(**kwargs)
