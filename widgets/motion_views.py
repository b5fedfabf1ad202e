"""Motion control along a path (§17.2.1): keys that do not fix speed, the arc-length table
and its accuracy, and the chapter's Figure 17.7 as a widget, ticks every Δt along one path
under three timings, played in 3D.

Every number drawn here comes from :mod:`sandbox.motion.arclength` and :mod:`sandbox.motion.distance_time`
(p(t) = p(u(s(t))) through :func:`sandbox.motion.distance_time.reparameterize`); this module draws.

Taught in: chapters/03_motion_control.ipynb
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import ipywidgets as ipw
import numpy as np
import numpy.typing as npt

from sandbox.keyframing import Track
from sandbox.motion import ArcLengthTable, ConstantSpeed, arc_length, from_velocity, reparameterize

from .base.controls import slider
from .base.lab import ClipView
from .base.static_figure import StaticFigure
from .base.style import BLUE, GRAY, GREEN, INK, RUST, SAFFRON, VERMILION
from .base.view_parts import (
    caption,
    colored_mesh,
    label_sprite,
    points_object,
    polyline_object,
    sample_times,
    set_points,
)
from .base.viewer import Viewer3D
from .distance_time_views import TimingPicker

__all__ = [
    "DEFAULT_PATH_KEYS", "DEFAULT_PATH_TIMES", "KeysOnlyView", "TicksAlongPath",
    "arc_length_accuracy", "arc_length_accuracy_figure", "arc_length_table_figure",
    "chapter_motions", "keys_only_figure",
]

FPS = 60.0
#: The path of the Figure 17.7 widget: position keys (5, 3) at these times (s), unevenly
#: spaced in space, so the fitted curve's own timing speeds up in the middle.
DEFAULT_PATH_TIMES = np.array([0.0, 2.5, 5.0, 7.5, 10.0])
DEFAULT_PATH_KEYS = np.array([[-2.4, 0.0, 0.45], [-1.95, 0.22, -0.25], [-0.55, 0.08, 0.4],
                              [1.45, 0.3, -0.35], [2.4, 0.0, 0.2]])


# -- keys alone do not fix speed ----------------------------------------------------------
def chapter_motions() -> dict[str, Any]:
    """The chapter's two motions meeting the keys (0 s, 0 m) and (10 s, 20 m).

    ``"jerky"``: 11 m/s for 1 s, then 1 m/s for 9 s (:func:`sandbox.motion.distance_time.from_velocity`);
    ``"uniform"``: 2 m/s throughout (:class:`sandbox.motion.distance_time.ConstantSpeed`).
    """
    return {"jerky": from_velocity(lambda t: np.where(t < 1.0, 11.0, 1.0), np.arange(11.0)),
            "uniform": ConstantSpeed(2.0, 10.0)}


def keys_only_figure() -> StaticFigure:
    """s(t) and v(t) of :func:`chapter_motions`, with the two keys marked."""
    motions = chapter_motions()
    t = np.linspace(0.0, 10.0, 1001)
    fig = StaticFigure(figsize=(9.0, 2.9), dpi=100)
    ax_s, ax_v = fig.subplots(1, 2)
    for (name, motion), color in zip(motions.items(), (RUST, BLUE)):
        label = {"jerky": "11 m/s for 1 s, then 1 m/s", "uniform": "2 m/s throughout"}[name]
        ax_s.plot(t, motion(t), color=color, lw=2, label=label)
        ax_v.plot(t, motion.derivative(t), color=color, lw=2)
    ax_s.plot([0.0, 10.0], [0.0, 20.0], "ks", ms=9, mfc="white", mew=2, zorder=5, label="keys")
    ax_s.set_title("distance s(t) (m)", fontsize=10)
    ax_v.set_title("speed v(t) (m/s)", fontsize=10)
    for ax in (ax_s, ax_v):
        ax.set_xlabel("time t (s)")
        ax.grid(True, alpha=0.3)
    ax_s.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    return fig


class KeysOnlyView(ClipView):
    """The two motions of :func:`chapter_motions` in 3D, with a dot every second on each lane.

    Both balls leave at 0 s and arrive at 20 m at 10 s: both meet the keys. (20 m are
    drawn as 4 scene units.) Press Play and watch the first second.

    Taught in: chapters/03_motion_control.ipynb
    """

    LANES = {"jerky": 0.45, "uniform": -0.45}
    SCALE, X0, TAIL = 4.0 / 20.0, -2.0, 0.8

    def __init__(self, autoplay: bool = False, width: int = 720, height: int = 300) -> None:
        super().__init__()
        viewer = Viewer3D(width, height, camera_position=(0.0, 1.25, 3.0), target=(0.0, 0.0, -0.1),
                          grid_size=5.0, grid_divisions=10, axes_size=0.0)
        self.balls, self.ticks = {}, {}
        for name, color in (("jerky", RUST), ("uniform", BLUE)):
            self.balls[name] = viewer.add(colored_mesh("sphere", f"keys-{name}", 0.13, color))
            self.ticks[name] = viewer.add(points_object(f"keys-{name}-ticks", np.zeros((11, 3)),
                                                        color, 0.1))
            viewer.add(label_sprite(f"keys-{name}-label", name, (self.X0 + 0.1, 0.45,
                                                                 self.LANES[name]), color))
        viewer.add(points_object("keys-marks", [[self.X0, 0.02, 0.0], [self.X0 + 4.0, 0.02, 0.0]],
                                 INK, 0.22))
        self._start_clip(viewer, [], autoplay=autoplay, css_class="anima-keys-view", below=[caption(
            "Dots: where each ball is at t = 0, 1, ..., 10 s. Black squares: the keys, "
            "(0 s, 0 m) and (10 s, 20 m), met by both.")])

    def _lane(self, name: str, s: np.ndarray) -> np.ndarray:
        return np.stack([self.X0 + self.SCALE * s, np.full_like(s, 0.13),
                         np.full_like(s, self.LANES[name])], axis=-1)

    def compute(self) -> dict:
        total = 10.0 + self.TAIL
        t = sample_times(total, FPS)
        motions = chapter_motions()
        return {"t": t, "s": {name: m(t) for name, m in motions.items()},
                "ticks": {name: m(np.arange(11.0)) for name, m in motions.items()},
                "duration": total}

    def tracks(self, state: dict) -> dict:
        return {self.balls[n]: {"position": (state["t"], self._lane(n, s))}
                for n, s in state["s"].items()}

    def redraw(self, state: dict) -> None:
        for name, s in state["ticks"].items():
            set_points(self.ticks[name], self._lane(name, s))


# -- the arc-length table ------------------------------------------------------------------
def arc_length_table_figure(curve: Any, u0: float, u1: float, samples: int = 6,
                            S: float | None = None, components: Sequence[int] = (0, 2),
                            figsize=(10.0, 3.6)) -> StaticFigure:
    """The chord table of a curve and how u(S) is read from it (compare §17.2.1, Fig. 17.9).

    Left: the curve (two of its components) and the polyline through ``samples`` points at
    equal steps of u. Right: s(u) by quadrature (grey) and the chord table's piecewise
    linear s(u); the table interval holding S, and u(S) by linear interpolation and by
    Newton refinement. S defaults to 65 % of the length.
    """
    chord = ArcLengthTable(curve, u0, u1, samples, method="chord")
    exact = ArcLengthTable(curve, u0, u1, 2000)
    S = 0.65 * chord.length if S is None else float(S)
    u_fine = np.linspace(u0, u1, 400)
    p_fine, p_nodes = np.asarray(curve(u_fine)), np.asarray(curve(chord.u_nodes))
    i, j = components
    fig = StaticFigure(figsize=figsize, dpi=100)
    ax_p, ax_s = fig.subplots(1, 2, gridspec_kw={"width_ratios": [1.1, 1.0]})
    ax_p.plot(p_fine[:, i], p_fine[:, j], color="0.6", lw=2.5, label="curve p(u)")
    ax_p.plot(p_nodes[:, i], p_nodes[:, j], "o-", color=BLUE, lw=1.5, ms=6,
              label=f"chords at {samples} equal steps of u")
    for u, point in zip(chord.u_nodes, p_nodes):
        ax_p.annotate(f"u={u:.2g}", point[[i, j]], xytext=(4, 6), textcoords="offset points",
                      fontsize=8, color=BLUE)
    ax_p.set_aspect("equal", adjustable="datalim")
    ax_p.set_xlabel("xyz"[i])
    ax_p.set_ylabel("xyz"[j])
    ax_p.legend(fontsize=8, loc="best")
    ax_p.grid(True, alpha=0.3)

    k = int(np.clip(np.searchsorted(chord.s_nodes, S, side="right") - 1, 0, samples - 2))
    u_lin = float(chord.u(S))
    u_newton = float(exact.u(S, newton=True))
    ax_s.plot(u_fine, exact.s(u_fine, exact=True), color="0.6", lw=2.5, label="s(u), quadrature")
    ax_s.plot(chord.u_nodes, chord.s_nodes, "o-", color=BLUE, lw=1.5, ms=6,
              label="chord table")
    ax_s.axvspan(chord.u_nodes[k], chord.u_nodes[k + 1], color=SAFFRON, alpha=0.18,
                 label="interval holding S")
    ax_s.axhline(S, color=RUST, lw=1, ls="--")
    ax_s.plot([u_lin], [S], "D", color=RUST, ms=7, label=f"linear: u = {u_lin:.4f}")
    ax_s.plot([u_newton], [S], "*", color=GREEN, ms=12, label=f"Newton: u = {u_newton:.4f}")
    ax_s.set_xlabel("curve parameter u")
    ax_s.set_ylabel("arc length s")
    ax_s.set_title(f"looking up S = {S:.3g}", fontsize=10)
    ax_s.legend(fontsize=8, loc="upper left")
    ax_s.grid(True, alpha=0.3)
    fig.tight_layout()
    return fig


def arc_length_accuracy(curve: Any, u0: float, u1: float,
                        sizes: Sequence[int] = tuple(2 ** np.arange(2, 13)),
                        queries: int = 2001,
                        breakpoints: npt.ArrayLike | None = None) -> dict[str, np.ndarray]:
    """Errors of the arc-length table against table size (what the accuracy figure plots).

    Reference: ``arc_length`` (scipy's adaptive quadrature) for the length, and for s(u) a
    4096-interval Gauss-Legendre table read with ``s(u, exact=True)``. Pass the keys of a
    piecewise curve as ``breakpoints`` (every table gets them as extra nodes): Gauss-Legendre
    over an interval straddling a jump of p'' is only O(h^3) accurate.

    Returns
    -------
    dict of ndarray, each shape (len(sizes),)
        ``sizes``; ``chord_length``, ``quadrature_length``: relative error of the table's
        total length; ``chord_lookup``, ``quadrature_lookup``, ``newton_lookup``: the
        largest |s(u(S)) - S| / length over ``queries`` values of S, for u(S) by linear
        interpolation in each table and by Newton refinement (tol 1e-12).
    """
    length = arc_length(curve, u0, u1, epsrel=1e-13, breakpoints=breakpoints)
    reference = ArcLengthTable(curve, u0, u1, 4097, breakpoints=breakpoints)
    S = np.linspace(0.0, 1.0, queries)
    out: dict[str, list[float]] = {k: [] for k in ("chord_length", "quadrature_length",
                                                   "chord_lookup", "quadrature_lookup",
                                                   "newton_lookup")}
    for n in sizes:
        for method in ("chord", "quadrature"):
            table = ArcLengthTable(curve, u0, u1, int(n), method=method, breakpoints=breakpoints)
            out[f"{method}_length"].append(abs(table.length - length) / length)
            s = S * table.length
            out[f"{method}_lookup"].append(float(np.max(np.abs(reference.s(table.u(s), exact=True)
                                                               - s))) / length)
        s = S * table.length
        u = table.u(s, newton=True, max_iter=8)
        out["newton_lookup"].append(float(np.max(np.abs(reference.s(u, exact=True) - s))) / length)
    return {"sizes": np.asarray(sizes, dtype=int), **{k: np.array(v) for k, v in out.items()}}


def arc_length_accuracy_figure(curve: Any, u0: float, u1: float,
                               sizes: Sequence[int] = tuple(2 ** np.arange(2, 13)),
                               breakpoints: npt.ArrayLike | None = None) -> StaticFigure:
    """Log-log errors of the table's length and of u(s) against the table size N
    (:func:`arc_length_accuracy`; ``breakpoints`` as there)."""
    acc = arc_length_accuracy(curve, u0, u1, sizes, breakpoints=breakpoints)
    floor = 1e-17  # rounding-level errors drawn on the axis instead of vanishing
    fig = StaticFigure(figsize=(9.0, 3.4), dpi=100)
    ax_l, ax_u = fig.subplots(1, 2, sharey=True)
    n = acc["sizes"]
    ax_l.loglog(n, np.maximum(acc["chord_length"], floor), "o-", color=BLUE,
                label="chord table")
    ax_l.loglog(n, np.maximum(acc["quadrature_length"], floor), "s-", color=GREEN,
                label="Gauss-Legendre table")
    ax_l.loglog(n, 0.5 * acc["chord_length"][0] * (n / n[0]) ** -2.0, ":", color="0.5",
                label="slope -2 (error ∝ 1/N²)")
    ax_l.set_title("total length: relative error", fontsize=10)
    ax_u.loglog(n, np.maximum(acc["chord_lookup"], floor), "o-", color=BLUE,
                label="chord table, linear")
    ax_u.loglog(n, np.maximum(acc["quadrature_lookup"], floor), "s-", color=GREEN,
                label="quadrature table, linear")
    ax_u.loglog(n, np.maximum(acc["newton_lookup"], floor), "*-", color=RUST, ms=9,
                label="quadrature table + Newton")
    ax_u.set_title("u(S): largest |s(u(S)) − S| / length", fontsize=10)
    for ax in (ax_l, ax_u):
        ax.set_xlabel("table size N (entries)")
        ax.grid(True, which="both", alpha=0.25)
        ax.legend(fontsize=8, loc="lower left")
    ax_l.set_ylim(1e-17, 1.0)
    fig.tight_layout()
    return fig


# -- Figure 17.7: ticks every Δt under three timings ------------------------------------------
class TicksAlongPath(ClipView):
    """One path, three timings, a dot every Δt (the chapter's Figure 17.7, in 3D).

    The path is a keyframe :class:`~sandbox.keyframing.track.Track` through position keys (the
    black squares), drawn three times, one row per timing:

    * top, **uniform speed**: p(u(s(t))) with s(t) = L t / T;
    * middle, **as fitted**: the Track played in its own time (u = t), which passes each key
      at its key time and changes speed in between;
    * bottom, **your timing**: p(u(s(t))) with the s(t) of the :class:`TimingPicker`.

    Top and bottom leave the first key at 0 s and reach the last at T; in between only the
    path is kept, not the key times. Dots are where the ball is at t = 0, Δt, 2Δt, ...

    Parameters
    ----------
    times, keys : array-like, shapes (n,) and (n, 3), optional
        Position keys of the path (default :data:`DEFAULT_PATH_TIMES`, :data:`DEFAULT_PATH_KEYS`).
    dt : float
        Starting tick interval Δt (s).

    Attributes
    ----------
    track : Track
    table : ArcLengthTable
    picker : TimingPicker
    dt_slider : ipywidgets.FloatSlider
    state : dict
        ``t`` (m,), ``p`` {"uniform", "fitted", "yours"} (m, 3) on the path (no row offset),
        ``ticks`` {...} (k, 3), ``speed`` {...} (m,) |dp/dt|, ``duration``.

    Taught in: chapters/03_motion_control.ipynb
    """

    ROWS = {"uniform": 2.45, "fitted": 1.3, "yours": 0.15}
    COLORS = {"uniform": BLUE, "fitted": GRAY, "yours": VERMILION}
    LABELS = {"uniform": "uniform speed", "fitted": "as fitted (u = t)", "yours": "your timing"}
    TAIL = 0.8

    def __init__(self, times: npt.ArrayLike | None = None, keys: npt.ArrayLike | None = None,
                 dt: float = 0.5, kind: str = "ease in / ease out", autoplay: bool = False,
                 width: int = 720, height: int = 420) -> None:
        super().__init__()
        times = DEFAULT_PATH_TIMES if times is None else times
        keys = DEFAULT_PATH_KEYS if keys is None else keys
        self.track = Track(times, keys, interpolation="catmull-rom")
        if self.track.dim != 3:
            raise ValueError(f"`keys` must have shape (n, 3); got dimension {self.track.dim}")
        self.table = ArcLengthTable(self.track, self.track.start, self.track.end, 1000,
                                    breakpoints=self.track.keys.times)
        T = self.track.duration
        self.picker = TimingPicker(self.table.length, T, kind)
        self.dt_slider = slider("tick every Δt (s)", dt, 0.25, 2.0, 0.25, "anima-ticks-dt")
        viewer = Viewer3D(width, height, camera_position=(0.0, 2.7, 5.3), target=(0.0, 1.2, 0.0),
                          grid_size=6.0, grid_divisions=12, axes_size=0.0)
        path = self.track(np.linspace(self.track.start, self.track.end, 240))
        self.balls, self.ticks = {}, {}
        for name, y in self.ROWS.items():
            lift = np.array([0.0, y, 0.0])
            color = self.COLORS[name]
            viewer.add(polyline_object(f"ticks-{name}-path", path + lift, color))
            viewer.add(points_object(f"ticks-{name}-keys", self.track.keys.values + lift,
                                     INK, 0.17))
            self.ticks[name] = viewer.add(points_object(f"ticks-{name}-dots", path[:2] + lift,
                                                        color, 0.11))
            self.balls[name] = viewer.add(colored_mesh("sphere", f"ticks-{name}-ball", 0.1, color))
            viewer.add(label_sprite(f"ticks-{name}-label", self.LABELS[name],
                                    (path[0, 0] + 0.55, y + 0.5, path[0, 2]), color, height=0.16))
        self.readout = ipw.HTML()
        self.readout.add_class("anima-ticks-readout")
        self._start_clip(viewer, [self.dt_slider], autoplay=autoplay, css_class="anima-ticks-view",
                    below=[ipw.HBox([self.picker, self.readout])])
        self.picker.observe(lambda _change: self._throttled(), names="motion")

    def compute(self) -> dict:
        T = self.track.duration
        t = sample_times(T + self.TAIL, FPS)
        dt = self.dt_slider.value
        ticks_t = np.arange(0.0, T + 1e-9, dt)
        uniform = reparameterize(self.track, ConstantSpeed(self.table.length / T, T), self.table)
        yours = reparameterize(self.track, self.picker.motion, self.table)
        fitted_t = np.clip(t, self.track.start, self.track.end)
        p = {"uniform": uniform(t), "fitted": self.track(fitted_t), "yours": yours(t)}
        ticks = {"uniform": uniform(ticks_t), "fitted": self.track(ticks_t),
                 "yours": yours(ticks_t)}
        fitted_speed = np.linalg.norm(self.track.derivative(fitted_t), axis=-1)
        speed = {"uniform": np.linalg.norm(uniform.derivative(t), axis=-1),
                 "fitted": np.where(t <= T, fitted_speed, 0.0),
                 "yours": np.linalg.norm(yours.derivative(t), axis=-1)}
        return {"t": t, "p": p, "ticks": ticks, "speed": speed, "duration": T + self.TAIL}

    def _lift(self, name: str, p: np.ndarray) -> np.ndarray:
        return p + np.array([0.0, self.ROWS[name] + 0.1, 0.0])

    def tracks(self, state: dict) -> dict:
        return {self.balls[name]: {"position": (state["t"], self._lift(name, p))}
                for name, p in state["p"].items()}

    def redraw(self, state: dict) -> None:
        for name, p in state["ticks"].items():
            set_points(self.ticks[name], p + np.array([0.0, self.ROWS[name], 0.0]))
        inside = state["t"] <= self.track.duration
        rows = "".join(
            f"<tr><td style='color:{self.COLORS[n]};padding-right:10px'>{self.LABELS[n]}</td>"
            f"<td>{v[inside].min():.2f} to {v[inside].max():.2f} m/s</td></tr>"
            for n, v in state["speed"].items())
        self.readout.value = (
            "<div style='font-size:13px;padding:8px 0 0 18px'>speed along the path "
            f"(length {self.table.length:.2f} m, {self.track.duration:g} s):"
            f"<table>{rows}</table></div>")
