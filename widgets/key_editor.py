"""An interactive key editor: a track's curve and speed (ipympl), keys moved by mouse, and
per-key tension, continuity and bias sliders.

Mouse: drag a key to move it (in time and value); double-click empty space to add a key
there; select a key and press "Delete key" to remove it. Every edit goes through the core
(:mod:`sandbox.keyframing.keysets`, :class:`sandbox.keyframing.track.Track`); the editor only draws.
Other views follow the ``track`` trait (``editor.observe(fn, "track")``).
"""

from __future__ import annotations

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
from .base.messages import MessageLine
from .base.throttle import Throttle
from .curve_plots import CURVE_COLOR, KEY_STYLE, SPEED_COLOR

__all__ = ["KeyEditor", "show_curve"]

PICK_RADIUS_PX = 10.0
COMPONENT_NAMES = ("x", "y", "z", "w")


class KeyEditor(ipw.VBox):
    """Edit the keys of a :class:`~sandbox.keyframing.track.Track` with the mouse and sliders.

    Parameters
    ----------
    track : Track
        The starting curve; scalar (n,) or vector (n, d) values. For a vector track one
        component at a time is drawn and edited (a menu picks it).
    samples : int
        Points used to draw the curve and its speed.
    throttle : float
        Minimum time between two redraws while a slider or a drag is moving (s).

    Attributes
    ----------
    track : Track (trait)
        The current curve; replaced (never mutated) after every successful edit.
    selected : int (trait)
        Index of the selected key.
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
        self.message = MessageLine()
        self._keys: Keys = track.keys
        # a track from hand-set tangents ("hermite", no end condition) is edited as TCB keys
        self._settings = dict(interpolation=track.interpolation
                              if track.interpolation in TRACK_INTERPOLATIONS else "tcb",
                              extrapolation=track.extrapolation, ends=track.ends or "natural")
        self._dragging: int | None = None
        self._syncing = False
        self._redraw = Throttle(self._draw, throttle)
        self._make_controls(track)
        self._make_figure(figsize)
        self.children = [
            ipw.HBox([self.interpolation, self.ends, self.component, self.delete_button]),
            self.canvas,
            ipw.HBox([ipw.VBox([self.tension, self.continuity, self.bias]), self.key_label]),
            self.message.widget,
        ]
        self.add_class("anima-key-editor")
        self._current = track
        self.track = track
        self._select(len(self._keys.times) // 2)  # an interior key: its TCB sliders act at once
        self._draw(rescale=True)

    def _make_controls(self, track: Track) -> None:
        """The menus, the delete button and the TCB sliders, observed."""
        wide = {"description_width": "initial"}
        self.interpolation = ipw.Dropdown(options=TRACK_INTERPOLATIONS,
                                          value=self._settings["interpolation"],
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
        for w in (self.tension, self.continuity, self.bias):
            w.observe(self._on_tcb_slider, "value")
        self.interpolation.observe(self._on_setting, "value")
        self.ends.observe(self._on_setting, "value")
        self.component.observe(lambda change: self._draw(rescale=True), "value")
        self.delete_button.on_click(self._on_delete)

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

    # -- edits: every one builds a new Track through the core, or shows why not -------
    def _rebuild(self, keys: Keys, draw) -> None:
        """Build the Track for ``keys``, draw it, then publish it in ``self.track`` (so the
        figure is updated before slower observers such as a 3D preview). On a ValueError
        nothing changes; callers show it."""
        track = Track(keys.times, keys.values, self._settings["interpolation"],
                      keys.tension, keys.continuity, keys.bias,
                      self._settings["extrapolation"], self._settings["ends"])
        self._keys = keys
        self._current = track
        draw()
        self.track = track

    def set_tcb(self, index: int, tension=None, continuity=None, bias=None) -> None:
        """Set the TCB values of key ``index`` (None keeps a value)."""
        keys = self._keys
        params = [p.copy() for p in (keys.tension, keys.continuity, keys.bias)]
        for arr, value in zip(params, (tension, continuity, bias)):
            if value is not None:
                arr[index] = value
        with self.message.catching():
            self._rebuild(Keys(keys.times, keys.values, *params), self._redraw)

    def add_key(self, t: float, value: float | None = None) -> None:
        """Insert a key at time ``t``; ``value`` sets the edited component (default: on the curve)."""
        with self.message.catching():
            full = np.array(self._current(t), dtype=float)
            if value is not None:
                if full.ndim:
                    full[self.component.value] = value
                else:
                    full = np.array(value, dtype=float)
            self._rebuild(insert_key(self._keys, t, full), lambda: self._select_and_draw(
                int(np.searchsorted(self._keys.times, t))))

    def move_key(self, index: int, t: float | None = None, value: float | None = None) -> None:
        """Move key ``index`` (time clamped between its neighbours); ``value`` sets the edited component."""
        with self.message.catching():
            full = None
            if value is not None:
                full = np.array(self._keys.values[index], dtype=float)
                if full.ndim:
                    full[self.component.value] = value
                else:
                    full = np.array(value, dtype=float)
            self._rebuild(move_key(self._keys, index, t=t, value=full), self._redraw)

    def delete_key(self, index: int) -> None:
        """Remove key ``index`` (a track keeps at least two keys; the message says so)."""
        with self.message.catching():
            self._rebuild(delete_key(self._keys, index), lambda: self._select_and_draw(
                min(index, len(self._keys.times) - 1)))

    # -- selection and sliders ----------------------------------------------------------
    def _select_and_draw(self, index: int) -> None:
        self._select(index)
        self._draw()

    def _select(self, index: int) -> None:
        self.selected = index
        self._syncing = True
        try:
            self.tension.value = float(self._keys.tension[index])
            self.continuity.value = float(self._keys.continuity[index])
            self.bias.value = float(self._keys.bias[index])
        finally:
            self._syncing = False
        enabled = self._settings["interpolation"] == "tcb"
        for w in (self.tension, self.continuity, self.bias):
            w.disabled = not enabled
        self.key_label.value = (f"<b>key {index}</b><br>t = {self._keys.times[index]:.3f} s"
                                + ("" if enabled else "<br><i>TCB sliders act with interpolation 'tcb'</i>"))

    def _on_tcb_slider(self, change) -> None:
        if self._syncing:
            return
        name = change["owner"].description
        self.set_tcb(self.selected, **{name: change["new"]})

    def _on_setting(self, change) -> None:
        key = "interpolation" if change["owner"] is self.interpolation else "ends"
        self._settings[key] = change["new"]
        with self.message.catching():
            self._rebuild(self._keys, lambda: self._select_and_draw(self.selected))

    def _on_delete(self, _button) -> None:
        self.delete_key(self.selected)

    # -- mouse ----------------------------------------------------------------------------
    def _pick(self, event) -> int | None:
        if event.inaxes is not self._ax_curve or event.xdata is None:
            return None
        trans = self._ax_curve.transData
        comp = self.component.value if self._current.dim else None
        vals = self._keys.values if comp is None else self._keys.values[:, comp]
        pts = trans.transform(np.column_stack([self._keys.times, vals]))
        d = np.hypot(pts[:, 0] - event.x, pts[:, 1] - event.y)
        i = int(np.argmin(d))
        return i if d[i] <= PICK_RADIUS_PX else None

    def _on_press(self, event) -> None:
        index = self._pick(event)
        if index is not None:
            self._select(index)
            self._dragging = index
            self._draw()
        elif event.dblclick and event.inaxes is self._ax_curve and event.xdata is not None:
            self.add_key(float(event.xdata), float(event.ydata))

    def _on_motion(self, event) -> None:
        if self._dragging is None or event.inaxes is not self._ax_curve or event.xdata is None:
            return
        self.move_key(self._dragging, t=float(event.xdata), value=float(event.ydata))

    def _on_release(self, event) -> None:
        if self._dragging is not None:
            self._dragging = None
            self._select(self.selected)
            self._draw(rescale=True)  # fit the limits to the edited curve

    # -- drawing ----------------------------------------------------------------------------
    def curve_data(self) -> dict[str, np.ndarray]:
        """What the figure shows now: sample times, values, speeds and the keys (edited component)."""
        track = self._current
        t = np.linspace(track.start, track.end, self.samples)
        f, df = track(t), track.derivative(t)
        kv = self._keys.values
        if track.dim:
            c = self.component.value
            f, df, kv = f[:, c], df[:, c], kv[:, c]
        return {"t": t, "f": f, "df": df, "key_times": self._keys.times, "key_values": kv}

    def _draw(self, rescale: bool = False) -> None:
        """Show the current track: repaint the lines over the cached axes, or redraw the
        whole figure when the limits must change (``rescale``, or data out of view)."""
        data = self.curve_data()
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
