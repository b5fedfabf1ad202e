"""Distance-time functions s(t) as controls (§17.2.1): pick or edit one, see s, v and a.

:class:`TimingPicker` turns a menu and a few sliders into one
:mod:`sandbox.motion.distance_time` object covering a distance D in a duration T: constant
speed, constant acceleration, ease in/out, an s(t) edited through keys, or a velocity or an
acceleration given by keys and integrated. :class:`DistanceTimeLab` plots the picked s(t),
v(t) and a(t) together; :func:`distance_time_figure` does the same for fixed motions. Both
labs are :class:`~widgets.base.lab.Lab` subclasses.

Taught in: chapters/03_motion_control.ipynb
"""

from __future__ import annotations

from collections.abc import Mapping

import ipywidgets as ipw
import numpy as np
import traitlets

from sandbox.motion import (
    PROFILES,
    ConstantAcceleration,
    ConstantSpeed,
    DistanceCurve,
    DistanceTime,
    EaseInOut,
    from_acceleration,
    from_velocity,
)

from .base.controls import slider
from .base.lab import Lab
from .base.static_figure import StaticFigure
from .base.style import BLUE, DARK_GRAY, GREEN, OCHRE, PURPLE, RUST
from .base.view_parts import FigureImage

__all__ = ["KINDS", "DistanceTimeLab", "TimingPicker", "distance_time_figure"]

#: Menu label -> kind of distance-time control.
KINDS = {
    "constant speed": "speed",
    "constant acceleration": "acceleration",
    "ease in / ease out": "ease",
    "edited s(t) keys": "distance_keys",
    "velocity keys v(t), integrated": "velocity_keys",
    "acceleration keys a(t), integrated twice": "acceleration_keys",
}
KEY_FRACTIONS = np.linspace(0.0, 1.0, 5)   # key times of the keyed controls, as fractions of T
COLORS = (BLUE, RUST, GREEN, PURPLE, OCHRE, DARK_GRAY)


class TimingPicker(Lab):
    """A menu and sliders that build one distance-time function for distance D in time T.

    Every change of the menu, the ramp profile or a slider rebuilds the function in the
    core (:meth:`compute`) and replaces :attr:`motion` (:meth:`show`); only the sliders of
    the chosen kind are visible.

    Parameters
    ----------
    distance : float
        D > 0, the distance to cover (a path's length).
    duration : float
        T > 0 in seconds.
    kind : str
        A label of :data:`KINDS`.

    Attributes
    ----------
    motion : DistanceTime (trait)
        The current s(t); replaced after every accepted change (observe it).
    key_marks : tuple of ndarray or None
        ``(times, values, panel)`` of the keyed controls for plotting (panel 0 s, 1 v, 2 a),
        None for the closed-form ones.
    kind : ipywidgets.Dropdown
    sliders : dict of ipywidgets.FloatSlider
    profile : ipywidgets.ToggleButtons
        Ease in/out ramps: "trapezoid" (constant acceleration) or "sine".
    message : MessageLine
        Why a combination was refused (the previous motion then stays).
    state : tuple
        ``(motion, key_marks)`` of the last accepted combination.

    Taught in: chapters/03_motion_control.ipynb
    """

    motion = traitlets.Instance(DistanceTime, allow_none=True)

    def __init__(self, distance: float, duration: float, kind: str = "ease in / ease out") -> None:
        super().__init__()
        self.distance, self.duration = float(distance), float(duration)
        if not (self.distance > 0 and self.duration > 0):
            raise ValueError("`distance` and `duration` must be positive; "
                             f"got {distance}, {duration}")
        self.kind = ipw.Dropdown(options=list(KINDS), value=kind, description="timing",
                                 layout=ipw.Layout(width="360px"))
        self.kind.add_class("anima-timing-kind")
        self.profile = ipw.ToggleButtons(options=PROFILES, value="trapezoid",
                                         style={"button_width": "90px"})
        self.sliders = self._make_sliders()
        self._groups = {
            "speed": [], "acceleration": ["start_speed"],
            "ease": ["accel_fraction", "decel_fraction"],
            "distance_keys": ["s1", "s2", "s3"], "velocity_keys": [f"v{i}" for i in range(5)],
            "acceleration_keys": [f"a{i}" for i in range(5)],
        }
        self._note = ipw.HTML()
        self.key_marks: tuple | None = None
        self._show_controls()
        self.kind.observe(lambda _change: self._show_controls(), names="value")  # first
        self._start([], [self.kind, self.profile, *self.sliders.values(), self._note],
                    columns=1, css_class="anima-timing-picker")

    def _make_sliders(self) -> dict[str, ipw.FloatSlider]:
        """Every kind's sliders; :meth:`_show_controls` shows those of the chosen kind."""
        s = {}
        s["start_speed"] = slider("start speed (× D/T)", 0.0, 0.0, 1.98, 0.02,
                                  "anima-timing-v0")
        s["accel_fraction"] = slider("accelerate for (× T)", 0.3, 0.0, 1.0, 0.01,
                                     "anima-timing-accel")
        s["decel_fraction"] = slider("decelerate for (× T)", 0.3, 0.0, 1.0, 0.01,
                                     "anima-timing-decel")
        for i, f in enumerate((0.12, 0.45, 0.8), start=1):  # a slow start, a rush, a slow end
            s[f"s{i}"] = slider(f"s at t = {KEY_FRACTIONS[i] * self.duration:g} s (× D)", f,
                                0.0, 1.0, 0.01, f"anima-timing-s{i}")
        for i, v in enumerate((0.2, 1.0, 1.6, 1.0, 0.2)):
            s[f"v{i}"] = slider(f"v at t = {KEY_FRACTIONS[i] * self.duration:g} s", v,
                                0.0, 2.0, 0.05, f"anima-timing-v{i}")
        for i, a in enumerate((1.0, 0.6, 0.0, -0.5, -0.9)):  # ends moving: no rounding to v < 0
            s[f"a{i}"] = slider(f"a at t = {KEY_FRACTIONS[i] * self.duration:g} s", a,
                                -1.0, 1.0, 0.05, f"anima-timing-a{i}")
        return s

    # -- the core objects -------------------------------------------------------------------
    def compute(self) -> tuple[DistanceTime, tuple | None]:
        """The distance-time function for the current controls, and its keys for plotting
        (``(times, values, panel)`` or None); ValueError if the core refuses them."""
        D, T, v = self.distance, self.duration, {k: w.value for k, w in self.sliders.items()}
        kind = KINDS[self.kind.value]
        times = KEY_FRACTIONS * T
        if kind == "speed":
            return ConstantSpeed(D / T, T), None
        if kind == "acceleration":
            v0 = v["start_speed"] * D / T
            return ConstantAcceleration(v0, 2 * (D - v0 * T) / T**2, T), None  # covers D in T
        if kind == "ease":
            return EaseInOut(D, T, v["accel_fraction"], v["decel_fraction"],
                             profile=self.profile.value), None
        if kind == "distance_keys":
            values = D * np.array([0.0, v["s1"], v["s2"], v["s3"], 1.0])
            return DistanceCurve(times, values), (times, values, 0)
        builder, name = (from_acceleration, "a") if kind == "acceleration_keys" else (
            from_velocity, "v")
        shape = np.array([v[f"{name}{i}"] for i in range(5)])
        reached = float(builder(shape, times)(T))  # raises if the velocity would turn negative
        if not reached > 0:
            raise ValueError(f"with these {name} keys the object never moves forward (s(T) = "
                             f"{reached:.3g}); raise some of them")
        scale = D / reached  # the keys give the shape; scaled so that s(T) = D
        return builder(shape * scale, times), (times, shape * scale, 1 if name == "v" else 2)

    def show(self, state: tuple[DistanceTime, tuple | None]) -> None:
        """Replace :attr:`motion` (its observers find the new :attr:`key_marks` set)."""
        self.key_marks = state[1]
        self.motion = state[0]

    def _show_controls(self) -> None:
        """Show the sliders of the chosen kind only, and its note."""
        kind = KINDS[self.kind.value]
        for name, control in self.sliders.items():
            control.layout.display = "" if name in self._groups[kind] else "none"
        self.profile.layout.display = "" if kind == "ease" else "none"
        notes = {
            "velocity_keys": "The keys set the shape of v(t) (joined by straight lines); it is "
                             "scaled so that the object covers the whole path in T.",
            "acceleration_keys": "a(t) through the keys (straight lines), from rest, "
                                 "integrated twice and scaled to cover the path in T; v(t) "
                                 "may not go negative.",
            "distance_keys": "PCHIP through the keys: never overshoots, so s(t) only moves "
                             "forward while the keys do.",
        }
        self._note.value = f"<span style='font-size:12px;color:#555'>{notes.get(kind, '')}</span>"


def _draw(axes, motion: DistanceTime, color: str, label: str | None, samples: int = 400):
    t = np.linspace(motion.start, motion.end, samples)
    values = (motion(t), motion.derivative(t), motion.derivative(t, order=2))
    return [ax.plot(t, y, color=color, lw=2, label=label)[0]
            for ax, y in zip(axes, values, strict=True)]


def _style(axes) -> None:
    titles = ("distance s(t) (m)", "speed v(t) (m/s)", "acceleration a(t) (m/s²)")
    for ax, name in zip(axes, titles, strict=True):
        ax.set_title(name, fontsize=10)
        ax.set_xlabel("time t (s)")
        ax.grid(True, alpha=0.3)
        ax.axhline(0.0, color="0.6", lw=0.8)


def distance_time_figure(motions: Mapping[str, DistanceTime], title: str = "") -> StaticFigure:
    """s(t), v(t) and a(t) side by side for labelled distance-time functions."""
    fig = StaticFigure(figsize=(10.0, 3.0), dpi=100)
    axes = fig.subplots(1, 3)
    for i, (label, motion) in enumerate(motions.items()):
        _draw(axes, motion, COLORS[i % len(COLORS)], label)
    _style(axes)
    axes[0].legend(fontsize=8, loc="upper left")
    if title:
        fig.suptitle(title, fontsize=11)
    fig.tight_layout()
    return fig


class DistanceTimeLab(Lab):
    """A :class:`TimingPicker` under the plots of its s(t), v(t) and a(t).

    Each accepted change of the picker (its :attr:`TimingPicker.motion`) samples the new
    motion (:meth:`compute`) and redraws the three panels and the readout (:meth:`show`).

    Parameters
    ----------
    distance, duration : float
        The distance D (m) to cover in T (s); the default is the chapter's 20 m in 10 s.
    kind : str
        Starting label of :data:`KINDS`.

    Attributes
    ----------
    picker : TimingPicker
    plot : FigureImage
    readout : ipywidgets.HTML
    state : dict
        What the plot shows: :meth:`curves` and the picker's ``keys``.

    Taught in: chapters/03_motion_control.ipynb
    """

    def __init__(self, distance: float = 20.0, duration: float = 10.0,
                 kind: str = "ease in / ease out") -> None:
        super().__init__()
        self.picker = TimingPicker(distance, duration, kind)
        fig = StaticFigure(figsize=(10.0, 2.9), dpi=100)
        self._axes = fig.subplots(1, 3)
        _style(self._axes)
        self._lines = [ax.plot([], [], color=COLORS[0], lw=2)[0] for ax in self._axes]
        self._marks = [ax.plot([], [], "o", ms=7, mfc="white", mec="k", mew=1.5, zorder=5)[0]
                       for ax in self._axes]
        fig.subplots_adjust(left=0.06, right=0.99, bottom=0.17, top=0.9, wspace=0.28)
        self.plot = FigureImage(fig, "anima-distance-plot")
        self.readout = ipw.HTML()
        self.picker.observe(lambda _change: self.update(), names="motion")  # already throttled
        self._start([self.plot.widget, self.readout], [self.picker], watch=[],
                    css_class="anima-distance-lab")

    def curves(self) -> dict[str, np.ndarray]:
        """What the plot shows: ``t``, ``s``, ``v``, ``a`` (core values of the picked motion)."""
        motion = self.picker.motion
        assert motion is not None  # the picker's defaults are valid: it always has one
        t = np.linspace(motion.start, motion.end, 400)
        return {"t": t, "s": motion(t), "v": motion.derivative(t), "a": motion.derivative(t, 2)}

    def compute(self) -> dict:
        """:meth:`curves` and the picker's key marks (``keys``, None for closed forms)."""
        return {**self.curves(), "keys": self.picker.key_marks}

    def show(self, state: dict) -> None:
        """The three panels, fitted to the curves, with the keys marked; the readout."""
        c = state
        for ax, line, y in zip(self._axes, self._lines, (c["s"], c["v"], c["a"]), strict=True):
            line.set_data(c["t"], y)
            low, high = min(float(y.min()), 0.0), max(float(y.max()), 0.0)
            pad = 0.1 * (high - low) + 1e-3
            span = c["t"][-1] - c["t"][0]
            ax.set_xlim(c["t"][0] - 0.03 * span, c["t"][-1] + 0.03 * span)
            ax.set_ylim(low - pad, high + pad)
        for mark in self._marks:
            mark.set_data([], [])
        if c["keys"] is not None:
            times, values, panel = c["keys"]
            self._marks[panel].set_data(times, values)
        self.plot.refresh()
        self.readout.value = (
            f"<span style='font-size:13px'>s(T) = <b>{c['s'][-1]:.3f}</b> m · top speed "
            f"<b>{c['v'].max():.3f}</b> m/s · largest |a| <b>{np.abs(c['a']).max():.3f}</b> m/s²"
            "</span>")
