"""An interactive key editor: a track's curve and speed (ipympl), keys moved by mouse, and
per-key tension, continuity and bias sliders.

Mouse: drag a key to move it (in time and value); double-click empty space to add a key
there; select a key and press "Delete key" to remove it. The editor is a
:class:`~widgets.base.lab.Lab`: the mouse edits, the TCB sliders of the selected key and the
menus ask for new keys or settings, :meth:`KeyEditor.compute` builds the track through the
core (:mod:`sandbox.keyframing.keysets`, :class:`sandbox.keyframing.track.Track`) and
:meth:`KeyEditor.show` draws it; a refused edit shows in the message line and the keys stay
as they were. Other views follow the ``track`` trait (``editor.observe(fn, "track")``).
"""

from __future__ import annotations

from collections.abc import Callable

import ipywidgets as ipw
import numpy as np
import traitlets
from matplotlib.figure import Figure

from sandbox.keyframing import (
    END_CONDITIONS,
    TRACK_INTERPOLATIONS,
    Keys,
    Track,
    delete_key,
    insert_key,
    move_key,
)

from .base.blit_canvas import BlitCanvas
from .base.controls import slider
from .base.lab import Lab
from .base.throttle import Throttle
from .curve_plots import CURVE_COLOR, KEY_STYLE, SPEED_COLOR

__all__ = ["KeyEditor", "show_curve"]

PICK_RADIUS_PX = 10.0
COMPONENT_NAMES = ("x", "y", "z", "w")

#: An edit asked for by the mouse or a method: the shown keys -> (new keys, selected key).
Edit = Callable[[Keys], tuple[Keys, int]]


def _with_tcb(keys: Keys, index: int, tension: float | None = None,
              continuity: float | None = None, bias: float | None = None) -> Keys:
    """``keys`` with the TCB values of key ``index`` replaced (None keeps a value)."""
    params = [p.copy() for p in (keys.tension, keys.continuity, keys.bias)]
    for arr, value in zip(params, (tension, continuity, bias), strict=True):
        if value is not None:
            arr[index] = value
    return Keys(keys.times, keys.values, *params)


class KeyEditor(Lab):
    """Edit the keys of a :class:`~sandbox.keyframing.track.Track` with the mouse and sliders.

    A :class:`~widgets.base.lab.Lab` whose view is the figure: a change of the TCB sliders
    (they set the selected key's values) or of the interpolation and ends menus rebuilds
    the track (throttled), and so does a mouse edit (a drag at most once per ``throttle``
    seconds, ending on where the key was let go). The component menu only redraws.

    Parameters
    ----------
    track : Track
        The starting curve; scalar (n,) or vector (n, d) values. For a vector track one
        component at a time is drawn and edited (a menu picks it). It is shown as given
        until the first edit; a track from hand-set tangents is then edited as TCB keys.
    samples : int
        Points used to draw the curve and its speed.
    throttle : float
        Minimum time between two rebuilds while a slider or a drag is moving (s).
    figsize : tuple of float
        Size of the figure (inches, at 100 dpi).

    Attributes
    ----------
    track : Track (trait)
        The current curve; replaced (never mutated) after every successful edit, once the
        figure shows it.
    selected : int (trait)
        Index of the selected key.
    state : dict
        What the figure shows: the ``track``, its ``keys``, the ``selected`` key the last
        edit chose, and the ``interpolation`` and ``ends`` it was built with.
    interpolation, ends, component : ipywidgets.Dropdown
    tension, continuity, bias : ipywidgets.FloatSlider
        The selected key's TCB values (CSS class ``anima-tcb-slider``).
    delete_button : ipywidgets.Button
    key_label : ipywidgets.HTML
        Which key is selected, and its time.
    figure : matplotlib.figure.Figure
    canvas : ipympl Canvas
        The figure's widget (CSS class ``anima-key-editor-canvas``), taking the mouse.
    message : MessageLine
        Where a refused edit is explained.

    Taught in: chapters/02_keyframing.ipynb
    """

    track = traitlets.Instance(Track)
    selected = traitlets.Int(0)

    def __init__(self, track: Track, samples: int = 300, throttle: float = 0.04,
                 figsize=(7.2, 4.4)) -> None:
        if not isinstance(track, Track):
            raise ValueError(f"`track` must be a sandbox.keyframing.track.Track; got {type(track).__name__}")
        super().__init__()
        self.samples = int(samples)
        self._given = track
        self._extrapolation = track.extrapolation
        self._edit: Edit | None = None
        self._dragging: int | None = None
        self._syncing = False
        self._follow_drag = Throttle(self.update, throttle)
        self._make_controls(track)
        self._make_figure(figsize)
        self.selected = len(track.keys.times) // 2  # an interior key: its TCB sliders act at once
        self._start([self.canvas],
                    [[self.interpolation, self.ends, self.component, self.delete_button],
                     [ipw.VBox([self.tension, self.continuity, self.bias]), self.key_label]],
                    watch=[self.interpolation, self.ends, self.tension, self.continuity, self.bias],
                    throttle=throttle, css_class="anima-key-editor")

    def _make_controls(self, track: Track) -> None:
        """The menus, the delete button and the TCB sliders (the base watches the menus
        and the sliders; the component menu and the button are wired here)."""
        wide = {"description_width": "initial"}
        # a track from hand-set tangents ("hermite", no end condition) is edited as TCB keys
        self.interpolation = ipw.Dropdown(options=TRACK_INTERPOLATIONS,
                                          value=track.interpolation
                                          if track.interpolation in TRACK_INTERPOLATIONS else "tcb",
                                          description="interpolation", style=wide,
                                          layout=ipw.Layout(width="210px"))
        open_ends = [e for e in END_CONDITIONS if e != "cyclic"]  # a drag breaks a cycle
        self.ends = ipw.Dropdown(options=open_ends,
                                 value=track.ends if track.ends in open_ends else "natural",
                                 description="ends", style=wide, layout=ipw.Layout(width="150px"))
        dim = track.dim or 1
        self.component = ipw.Dropdown(options=[(COMPONENT_NAMES[i], i) for i in range(dim)], value=0,
                                      description="component", style=wide, layout=ipw.Layout(width="150px"),
                                      disabled=track.dim is None)
        self.delete_button = ipw.Button(description="Delete key", icon="trash",
                                        layout=ipw.Layout(width="120px"))
        tcb = dict(readout_format="+.2f", width="300px", label_width="", css_class="anima-tcb-slider")
        self.tension = slider("tension", 0.0, -1.0, 1.0, 0.05, **tcb)
        self.continuity = slider("continuity", 0.0, -1.0, 1.0, 0.05, **tcb)
        self.bias = slider("bias", 0.0, -1.0, 1.0, 0.05, **tcb)
        self.key_label = ipw.HTML()
        # another component is another picture of the same track: a redraw, no rebuild
        self.component.observe(lambda _change: self._draw(self.state, rescale=True), "value")
        self.delete_button.on_click(lambda _button: self.delete_key(self.selected))

    def _make_figure(self, figsize) -> None:
        """The curve above its speed, drawn by blitting, with the mouse connected."""
        fig = Figure(figsize=figsize, dpi=100)
        self._ax_curve, self._ax_speed = fig.subplots(
            2, 1, sharex=True, gridspec_kw={"height_ratios": [3, 2]})
        # The data artists are "animated": a full draw paints only the axes, which are kept
        # as a background; an edit then repaints just these lines over it (blitting).
        self._curve, = self._ax_curve.plot([], [], color=CURVE_COLOR, lw=2, animated=True)
        self._key_marks, = self._ax_curve.plot([], [], markeredgecolor=CURVE_COLOR, animated=True,
                                               **KEY_STYLE)
        self._selected_mark, = self._ax_curve.plot([], [], "o", color=SPEED_COLOR, ms=8, zorder=6,
                                                   animated=True)
        self._speed, = self._ax_speed.plot([], [], color=SPEED_COLOR, lw=1.6, animated=True)
        self._ax_speed.axhline(0.0, color="0.6", lw=0.8)
        self._ax_curve.set_ylabel("value f(t)")
        self._ax_speed.set_ylabel("speed df/dt (1/s)")
        self._ax_speed.set_xlabel("time t (s)   —   drag a key · double-click to add")
        for ax in (self._ax_curve, self._ax_speed):
            ax.grid(True, alpha=0.3)
        fig.tight_layout()
        self.figure = fig
        self._frames = BlitCanvas(fig, self._animated)
        self.canvas = self._frames.canvas
        self.canvas.add_class("anima-key-editor-canvas")
        self.canvas.mpl_connect("button_press_event", self._on_press)
        self.canvas.mpl_connect("motion_notify_event", self._on_motion)
        self.canvas.mpl_connect("button_release_event", self._on_release)

    # -- the lab: what the controls ask for, built by the core, then drawn ----------------
    def _asks_for_change(self) -> bool:
        """Whether the controls ask for other keys or settings than the figure shows."""
        state = self.state
        if state is None or self._edit is not None:
            return True
        if (self.interpolation.value, self.ends.value) != (state["interpolation"], state["ends"]):
            return True
        keys, i = state["keys"], self.selected
        return any(float(w.value) != float(p[i]) for w, p in zip(
            (self.tension, self.continuity, self.bias), keys[2:], strict=True))

    def compute(self) -> dict:
        """The shown keys with the TCB sliders' values on the selected key, then the edit
        asked for (if any), built into a Track with the menus' interpolation and ends.

        Until the first edit the state holds the track as it was given.

        Raises
        ------
        ValueError
            From the core, for a refused edit (a key on another key, fewer than two keys).
        """
        interpolation, ends = self.interpolation.value, self.ends.value
        if self.state is None:
            track = self._given
            return dict(track=track, keys=track.keys, selected=self.selected,
                        interpolation=interpolation, ends=ends)
        edit, self._edit = self._edit, None  # asked once: a refused edit is dropped
        keys = _with_tcb(self.state["keys"], self.selected, self.tension.value,
                         self.continuity.value, self.bias.value)
        selected = self.selected
        if edit is not None:
            keys, selected = edit(keys)
        track = Track(keys.times, keys.values, interpolation, keys.tension, keys.continuity,
                      keys.bias, self._extrapolation, ends)
        return dict(track=track, keys=keys, selected=selected, interpolation=interpolation,
                    ends=ends)

    def show(self, state: dict) -> None:
        """Select the key the edit chose (sliders and label follow), redraw the curve, then
        publish the track in ``self.track`` (so the figure is updated before slower
        observers such as a 3D preview)."""
        if self._dragging is None:  # while dragging, the label follows on release
            self._select(state["selected"], state)
        self._draw(state, rescale=self.state is None)
        self.track = state["track"]

    def update(self) -> None:
        """Rebuild and redraw (see :meth:`compute`) when the controls ask for other keys or
        settings than shown; setting the sliders to a newly selected key asks for nothing."""
        if not self._syncing and self._asks_for_change():
            super().update()

    # -- edits: each asks for new keys; compute makes them through the core ------------
    def set_tcb(self, index: int, tension=None, continuity=None, bias=None) -> None:
        """Set the TCB values of key ``index`` (None keeps a value)."""
        self._edit = lambda keys: (_with_tcb(keys, index, tension, continuity, bias), self.selected)
        self.update()

    def _edited_value(self, full: np.ndarray, value: float | None) -> np.ndarray:
        """A key value ``full`` with the edited component set to ``value`` (None keeps it)."""
        full = np.array(full, dtype=float)
        if value is None:
            return full
        if full.ndim:
            full[self.component.value] = value
            return full
        return np.array(value, dtype=float)

    def add_key(self, t: float, value: float | None = None) -> None:
        """Insert a key at time ``t``; ``value`` sets the edited component (default: on the curve)."""
        def added(keys: Keys) -> tuple[Keys, int]:
            new = insert_key(keys, t, self._edited_value(self.state["track"](t), value))
            return new, int(np.searchsorted(new.times, t))

        self._edit = added
        self.update()

    def _moved(self, index: int, t: float | None, value: float | None) -> Edit:
        def moved(keys: Keys) -> tuple[Keys, int]:
            full = None if value is None else self._edited_value(keys.values[index], value)
            return move_key(keys, index, t=t, value=full), self.selected

        return moved

    def move_key(self, index: int, t: float | None = None, value: float | None = None) -> None:
        """Move key ``index`` (time clamped between its neighbours); ``value`` sets the edited component."""
        self._edit = self._moved(index, t, value)
        self.update()

    def delete_key(self, index: int) -> None:
        """Remove key ``index`` (a track keeps at least two keys; the message says so)."""
        def deleted(keys: Keys) -> tuple[Keys, int]:
            new = delete_key(keys, index)
            return new, min(index, len(new.times) - 1)

        self._edit = deleted
        self.update()

    # -- selection --------------------------------------------------------------------------
    def _select(self, index: int, state: dict | None = None) -> None:
        """Select key ``index`` of ``state`` (default: the shown one): the TCB sliders and
        the label show its values (setting them asks for no rebuild)."""
        state = self.state if state is None else state
        keys = state["keys"]
        self.selected = index
        enabled = state["interpolation"] == "tcb"
        self._syncing = True
        try:
            for w, p in zip((self.tension, self.continuity, self.bias), keys[2:], strict=True):
                with w.hold_sync():
                    w.value = float(p[index])
                    w.disabled = not enabled
        finally:
            self._syncing = False
        note = "" if enabled else "<br><i>TCB sliders act with interpolation 'tcb'</i>"
        self.key_label.value = f"<b>key {index}</b><br>t = {keys.times[index]:.3f} s{note}"

    # -- mouse ----------------------------------------------------------------------------
    def _pick(self, event) -> int | None:
        if event.inaxes is not self._ax_curve or event.xdata is None:
            return None
        keys = self.state["keys"]
        comp = self.component.value if self.state["track"].dim else None
        vals = keys.values if comp is None else keys.values[:, comp]
        pts = self._ax_curve.transData.transform(np.column_stack([keys.times, vals]))
        d = np.hypot(pts[:, 0] - event.x, pts[:, 1] - event.y)
        i = int(np.argmin(d))
        return i if d[i] <= PICK_RADIUS_PX else None

    def _on_press(self, event) -> None:
        index = self._pick(event)
        if index is not None:
            self.update()  # a slider change the throttle still holds goes to its own key
            self._select(index)
            self._dragging = index
            self._draw(self.state)
        elif event.dblclick and event.inaxes is self._ax_curve and event.xdata is not None:
            self.add_key(float(event.xdata), float(event.ydata))

    def _on_motion(self, event) -> None:
        if self._dragging is None or event.inaxes is not self._ax_curve or event.xdata is None:
            return
        self._edit = self._moved(self._dragging, float(event.xdata), float(event.ydata))
        self._follow_drag()

    def _on_release(self, event) -> None:
        if self._dragging is not None:
            self.update()  # where the key was let go, if the throttle still holds it
            self._dragging = None
            self._select(self.selected)
            self._draw(self.state, rescale=True)  # fit the limits to the edited curve

    # -- drawing ----------------------------------------------------------------------------
    def curve_data(self, state: dict | None = None) -> dict[str, np.ndarray]:
        """What the figure shows for ``state`` (default: now): sample times, values,
        speeds and the keys (edited component)."""
        state = self.state if state is None else state
        track, keys = state["track"], state["keys"]
        t = np.linspace(track.start, track.end, self.samples)
        f, df = track(t), track.derivative(t)
        kv = keys.values
        if track.dim:
            c = self.component.value
            f, df, kv = f[:, c], df[:, c], kv[:, c]
        return {"t": t, "f": f, "df": df, "key_times": keys.times, "key_values": kv}

    def _draw(self, state: dict, rescale: bool = False) -> None:
        """Show ``state``: repaint the lines over the cached axes, or redraw the whole
        figure when the limits must change (``rescale``, or data out of view)."""
        data = self.curve_data(state)
        self._curve.set_data(data["t"], data["f"])
        self._speed.set_data(data["t"], data["df"])
        self._key_marks.set_data(data["key_times"], data["key_values"])
        i = min(self.selected, len(data["key_times"]) - 1)
        self._selected_mark.set_data([data["key_times"][i]], [data["key_values"][i]])
        values = np.concatenate([data["f"], data["key_values"]])
        span = data["t"][-1] - data["t"][0]
        x_range = (data["t"][0] - 0.04 * span, data["t"][-1] + 0.04 * span)
        ranges = [(self._ax_curve, values), (self._ax_speed, data["df"])]
        outside = any(np.min(y) < ax.get_ylim()[0] or np.max(y) > ax.get_ylim()[1] for ax, y in ranges)
        outside |= x_range[0] < self._ax_curve.get_xlim()[0] or x_range[1] > self._ax_curve.get_xlim()[1]
        if rescale or outside or not self._frames.has_background:
            for ax, y in ranges:
                lo, hi = float(np.min(y)), float(np.max(y))
                pad = 0.12 * (hi - lo) + 1e-6
                ax.set_ylim(lo - pad, hi + pad)
            self._ax_curve.set_xlim(*x_range)
            self._frames.full_redraw()
        else:
            self._frames.update()

    def _animated(self):
        return (self._curve, self._key_marks, self._selected_mark, self._speed)


def show_curve(track: Track, **kwargs) -> KeyEditor:
    """One call: a :class:`KeyEditor` for ``track`` (display it as the cell's last value)."""
    return KeyEditor(track, **kwargs)
