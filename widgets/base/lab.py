"""The one way a view is built: controls -> recompute -> player or figure -> message line.

A lab is an ``ipywidgets.VBox`` whose subclass builds its scene and its controls, then calls
:meth:`Lab._start`. From then on a change of a watched control (throttled, so a dragged
slider recomputes a few times a second, ending on its last value), or a press of
**Recompute** for a lab whose run takes a while, calls :meth:`Lab.update`:

1. :meth:`Lab.compute` calls the core with the control values and returns a state;
2. :meth:`Lab.show` puts that state into the view (tracks into a player, data into a figure,
   numbers into a readout).

Both run inside the message line's guard: a ``ValueError`` or a warning from the core shows
as one sentence, and the view keeps what it showed before (``state`` changes only when both
steps succeed). :class:`ClipView` is the lab whose view is one precomputed clip.

Layout, top to bottom: the view widgets, the controls (two to a row, or the rows given),
Recompute with its progress bar, the message line, the widgets ``below``.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import ipywidgets as ipw

from .messages import MessageLine
from .playback import ClipPlayer
from .throttle import Throttle
from .viewer import Viewer3D

__all__ = ["ClipView", "Lab"]

Controls = Sequence[ipw.Widget | Sequence[ipw.Widget]]

#: How many times a run moves the progress bar at most (each move is one message).
PROGRESS_UPDATES = 40


def _flatten(controls: Controls) -> list[ipw.Widget]:
    flat: list[ipw.Widget] = []
    for item in controls:
        flat += list(item) if isinstance(item, Sequence) else [item]
    return flat


def _widgets(given: Sequence[ipw.Widget] | Callable[[], Sequence[ipw.Widget]]) -> list:
    return list(given() if callable(given) else given)


def _watchable(widget: ipw.Widget) -> bool:
    """A control whose value a student sets (not a button, a label or a progress bar)."""
    return widget.has_trait("value") and not isinstance(
        widget, ipw.HTML | ipw.Label | ipw.IntProgress | ipw.FloatProgress)


def control_rows(controls: Controls, columns: int = 2) -> list[ipw.HBox]:
    """Rows of controls: a sequence in ``controls`` is one row as given; single widgets in a
    run are laid ``columns`` to a row."""
    rows: list[ipw.HBox] = []
    pending: list[ipw.Widget] = []
    for item in [*controls, None]:
        if item is not None and not isinstance(item, Sequence):
            pending.append(item)
            continue
        rows += [ipw.HBox(pending[i:i + columns]) for i in range(0, len(pending), columns)]
        pending = []
        if item is not None:
            rows.append(ipw.HBox(list(item)))
    return rows


class Lab(ipw.VBox):
    """Base of the interactive views (see the module docstring for the contract).

    Attributes
    ----------
    message : MessageLine
        Where bad input and core warnings show.
    state : Any
        What :meth:`compute` returned the last time compute and show both succeeded
        (what the view shows); None before the first success.
    recompute_button : ipywidgets.Button or None
        Present when the lab recomputes on demand (``recompute="button"``).
    progress : ipywidgets.IntProgress or None
        The bar a long run moves (see :meth:`progress_callback`); with the button.
    """

    def __init__(self, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        self.message = MessageLine()
        self.state: Any = None
        self.recompute_button: ipw.Button | None = None
        self.progress: ipw.IntProgress | None = None

    def _start(self, view: Sequence[ipw.Widget] | Callable[[], Sequence[ipw.Widget]],
               controls: Controls, *, recompute: str = "change", watch: Sequence[Any] | None = None,
               throttle: float = 0.05, columns: int = 2,
               below: Sequence[ipw.Widget] | Callable[[], Sequence[ipw.Widget]] = (),
               css_class: str = "") -> None:
        """Compute and show the defaults, wire the controls, lay the lab out.

        Parameters
        ----------
        view : sequence of widgets, or a callable returning one
            What shows the state (a viewer, a player, a figure). A callable is called after
            the first :meth:`show`, for views made from the first state.
        controls : sequence of widgets or of rows (sequences of widgets)
        recompute : {"change", "button"}
            Recompute on every change of a watched control (throttled), or when the student
            presses Recompute (for runs of more than a moment; a progress bar comes with it).
        watch : sequence of widgets, optional
            The controls whose changes recompute; default every control with a value.
            Ignored for ``recompute="button"``.
        throttle : float
            Least time between two recomputes while a control is dragged (s).
        columns : int
            Single controls per row.
        below : sequence of widgets, or a callable returning one
            Shown under the message line (readouts, a second figure); called as ``view``.
        css_class : str
            A class added to the lab, for the browser tests to find it.

        The defaults must be valid: an error from the first compute propagates (it is a bug
        of the lesson, not a student's input); a warning from it shows in the message line.
        """
        if recompute not in ("change", "button"):
            raise ValueError(f"`recompute` must be 'change' or 'button'; got {recompute!r}")
        tail: list[ipw.Widget] = []
        if recompute == "button":
            self.recompute_button = ipw.Button(description="Recompute", icon="refresh",
                                               button_style="primary")
            self.recompute_button.add_class("anima-recompute")
            self.progress = ipw.IntProgress(value=0, min=0, max=1,
                                            layout=ipw.Layout(width="240px"))
            self.progress.add_class("anima-progress")
            self.recompute_button.on_click(lambda _button: self.update())
            tail.append(ipw.HBox([self.recompute_button, self.progress]))
        with self.message.catching(exceptions=()):
            self._compute_and_show()
        if recompute == "change":
            self._throttled = Throttle(self.update, throttle)
            watched = [w for w in _flatten(controls) if _watchable(w)] if watch is None else watch
            for control in watched:
                control.observe(lambda _change: self._throttled(), names="value")
        self.children = [*_widgets(view), *control_rows(controls, columns), *tail,
                         self.message.widget, *_widgets(below)]
        if css_class:
            self.add_class(css_class)

    def compute(self) -> Any:
        """Call the core with the current control values; return the new state."""
        raise NotImplementedError

    def show(self, state: Any) -> None:
        """Put ``state`` into the view."""
        raise NotImplementedError

    def update(self) -> None:
        """Recompute from the controls and show the result (errors go to the message line)."""
        with self.message.catching():
            self._compute_and_show()

    def _compute_and_show(self) -> None:
        state = self.compute()
        self.show(state)
        self.state = state

    def progress_callback(self, total: int) -> Callable[[int, int], None]:
        """A ``progress(done, total)`` for a core run of ``total`` steps: it resets the bar
        and moves it at most :data:`PROGRESS_UPDATES` times (each move is one message)."""
        bar = self.progress
        if bar is None:
            return lambda done, total: None
        every = max(1, int(total) // PROGRESS_UPDATES)
        with bar.hold_sync():
            bar.max, bar.value = max(int(total), 1), 0

        def report(done: int, total: int) -> None:
            if done % every == 0 or done == total:
                bar.value = done

        return report


class ClipView(Lab):
    """A lab whose view is one precomputed clip played by a :class:`ClipPlayer`.

    A subclass builds its scene and controls and calls :meth:`_start_clip`. Instead of
    :meth:`show` it writes :meth:`tracks` (the state as ClipPlayer tracks, with the state's
    ``"duration"``) and, if anything else follows the state (lines, a figure, a readout),
    :meth:`redraw`, which runs inside the same guard (so it may warn too).

    Attributes
    ----------
    viewer : Viewer3D
    player : ClipPlayer
    state : dict
        What the scene shows (with a ``"duration"`` in seconds).
    """

    def _start_clip(self, viewer: Viewer3D, controls: Controls, *, autoplay: bool = False,
                    interpolation: str = "linear", throttle: float = 0.05,
                    below: Sequence[ipw.Widget] | Callable[[], Sequence[ipw.Widget]] = (),
                    css_class: str = "") -> None:
        """Build the player from the default state (``autoplay`` and ``interpolation`` as
        for :class:`ClipPlayer`); see :meth:`Lab._start` for the rest."""
        self.viewer = viewer
        self.player: ClipPlayer | None = None
        self._autoplay, self._interpolation = autoplay, interpolation
        self._start(self._player_widgets, controls, throttle=throttle, below=below,
                    css_class=css_class)

    def _player_widgets(self) -> list[ipw.Widget]:
        assert self.player is not None  # made by the first show
        return [self.player.widget]

    def tracks(self, state: dict) -> dict:
        """ClipPlayer tracks ``{object: {property: (t, values)}}`` for ``state``."""
        raise NotImplementedError

    def redraw(self, state: dict) -> None:
        """Update what is not a track (lines, figures, readouts). Default: nothing."""

    def show(self, state: dict) -> None:
        tracks = self.tracks(state)
        if self.player is None:
            self.player = ClipPlayer(self.viewer, tracks, state["duration"],
                                     autoplay=self._autoplay, interpolation=self._interpolation)
        else:
            self.player.set_tracks(tracks, state["duration"])
        self.redraw(state)
