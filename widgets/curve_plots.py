"""Static figures of animation curves: a curve with its speed, the TCB comparison grid, and
the chapter's printed TCB formula beside the paper's.

Each function returns a :class:`matplotlib.figure.Figure` built without pyplot, so it can be
shown with ``display(fig)`` next to interactive ipympl figures without blanking them.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from sandbox.keyframing import Track, printed_tcb_tangents

from .base.static_figure import StaticFigure as Figure
from .base.style import BLUE, GREEN, OCHRE, PURPLE, RUST

KEY_STYLE = dict(marker="o", linestyle="none", markersize=7, markerfacecolor="white",
                 markeredgewidth=1.6, zorder=5)
CURVE_COLOR = BLUE
SPEED_COLOR = RUST


def draw_curve_and_speed(track: Track, ax_curve, ax_speed, samples: int = 400, component: int | None = None,
                         color: str = CURVE_COLOR, label: str | None = None):
    """Draw f(t) with its keys on ``ax_curve`` and df/dt on ``ax_speed``; return the artists.

    ``component`` picks one coordinate of a vector track. Returns a dict with the
    ``curve``, ``keys`` and ``speed`` Line2D objects so callers can update them in place.
    """
    t = np.linspace(track.start, track.end, samples)
    f, df = track(t), track.derivative(t)
    keys = track.keys
    kv = keys.values
    if component is not None:
        f, df, kv = f[:, component], df[:, component], kv[:, component]
    curve, = ax_curve.plot(t, f, color=color, lw=2, label=label)
    key_line, = ax_curve.plot(keys.times, kv, markeredgecolor=color, **KEY_STYLE)
    speed, = ax_speed.plot(t, df, color=SPEED_COLOR if label is None else color, lw=1.6)
    ax_speed.axhline(0.0, color="0.6", lw=0.8)
    ax_curve.set_ylabel("value f(t)")
    ax_speed.set_ylabel("speed df/dt (1/s)")
    ax_speed.set_xlabel("time t (s)")
    for ax in (ax_curve, ax_speed):
        ax.grid(True, alpha=0.3)
    return {"curve": curve, "keys": key_line, "speed": speed}


def curve_and_speed_figure(tracks: dict[str, Track], component: int | None = None,
                           title: str = "", figsize=(7.5, 4.8)) -> Figure:
    """One figure, value above and speed below, for one or several labelled tracks."""
    fig = Figure(figsize=figsize, dpi=100)
    ax_curve, ax_speed = fig.subplots(2, 1, sharex=True, gridspec_kw={"height_ratios": [3, 2]})
    colors = [BLUE, RUST, GREEN, PURPLE, OCHRE]
    for i, (label, track) in enumerate(tracks.items()):
        draw_curve_and_speed(track, ax_curve, ax_speed, component=component,
                             color=colors[i % len(colors)], label=label)
    if len(tracks) > 1:
        ax_curve.legend(loc="best", fontsize=9)
    ax_curve.set_title(title)
    fig.tight_layout()
    return fig


# Keys shaped like the chapter's comparison figure (§17.2, Figure 17.6): a rise, a peak, a fall.
COMPARISON_TIMES = np.array([0.0, 1.0, 2.0, 3.0, 4.0])
COMPARISON_VALUES = np.array([0.0, 2.0, 0.8, 2.6, 1.4])
# Tension acts through the size of the tangent, so its row edits a key on a steep slope.
TENSION_VALUES = np.array([0.0, 0.3, 1.5, 2.7, 2.9])


def tcb_comparison_figure(settings: Sequence[float] = (-1.0, 0.0, 1.0), key: int = 2,
                          times: np.ndarray = COMPARISON_TIMES,
                          values: np.ndarray = COMPARISON_VALUES,
                          tension_values: np.ndarray = TENSION_VALUES) -> Figure:
    """A 3 x 3 grid: rows vary tension, continuity and bias at one key; the middle column is
    the default Catmull-Rom curve. Every key stays where it is; only the shape near the
    edited key changes (compare §17.2, Figure 17.6). The tension row uses keys on a slope,
    where the tangent is large enough for its scaling to show."""
    fig = Figure(figsize=(9, 6.6), dpi=100)
    axes = fig.subplots(3, len(settings), sharex=True)
    t = np.linspace(times[0], times[-1], 300)
    rows = (("tension", tension_values), ("continuity", values), ("bias", values))
    for row, (name, keyed) in enumerate(rows):
        default = Track(times, keyed, "catmull-rom")(t)
        for col, value in enumerate(settings):
            per_key = np.zeros_like(times)
            per_key[key] = value
            track = Track(times, keyed, "tcb", **{name: per_key})
            ax = axes[row, col]
            ax.plot(t, default, color="0.75", lw=1.2)
            ax.plot(t, track(t), color=CURVE_COLOR, lw=2)
            ax.plot(times, keyed, markeredgecolor=CURVE_COLOR, **KEY_STYLE)
            ax.plot(times[key], keyed[key], "o", color=SPEED_COLOR, ms=7, zorder=6)
            ax.set_title(f"{name[0]} = {value:+.1f}" if value else f"{name} = 0 (Catmull-Rom)", fontsize=10)
            ax.grid(True, alpha=0.25)
            ax.set_xticks(times)
    for ax in axes[-1]:
        ax.set_xlabel("t (s)")
    fig.suptitle("Tension, continuity and bias at the orange key (grey: Catmull-Rom)", fontsize=11)
    fig.tight_layout()
    return fig


def printed_versus_paper_figure(bias: float = 0.8, key: int = 2,
                                times: np.ndarray = COMPARISON_TIMES,
                                values: np.ndarray = COMPARISON_VALUES) -> Figure:
    """The same bias at one key with the paper's tangents and with the chapter's printed
    ones (a misprint): only the paper's leans on the left neighbour, as the prose says."""
    per_key = np.zeros_like(times)
    per_key[key] = bias
    paper = Track(times, values, "tcb", bias=per_key, ends="chord")
    printed_track = Track.from_tangents(times, values, *printed_tcb_tangents(times, values, bias=per_key))
    t = np.linspace(times[0], times[-1], 300)
    printed = printed_track(t)
    fig = Figure(figsize=(7.5, 3.6), dpi=100)
    ax = fig.add_subplot()
    ax.plot(t, Track(times, values, "catmull-rom", ends="chord")(t), color="0.75", lw=1.2, label="b = 0")
    ax.plot(t, paper(t), color=CURVE_COLOR, lw=2, label=f"b = {bias:+.1f}, Kochanek & Bartels (1984)")
    ax.plot(t, printed, color=SPEED_COLOR, lw=2, ls="--", label=f"b = {bias:+.1f}, formula as printed")
    ax.plot(times, values, markeredgecolor="k", **KEY_STYLE)
    ax.annotate("edited key", (times[key], values[key]), xytext=(10, 12), textcoords="offset points")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("f(t)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=9, loc="lower center")
    fig.tight_layout()
    return fig


def key_timeline_figure(key_times: dict[str, np.ndarray], figsize=(7.5, 2.2)) -> Figure:
    """One row per animated parameter with a dot at each of its key times (compare §17.2,
    Figure 17.4): parameters need not share key frames, and keys crowd where action is complex."""
    fig = Figure(figsize=figsize, dpi=100)
    ax = fig.add_subplot()
    names = list(key_times)
    for row, name in enumerate(names):
        times = np.asarray(key_times[name], dtype=float)
        ax.plot(times, np.full_like(times, row), "o", color="k", ms=7)
        ax.axhline(row, color="0.85", lw=1, zorder=0)
    ax.set_yticks(range(len(names)), names)
    ax.set_ylim(-0.6, len(names) - 0.4)
    ax.invert_yaxis()
    ax.set_xlabel("time t (s)")
    ax.grid(True, axis="x", alpha=0.3)
    fig.tight_layout()
    return fig


def end_conditions_figure(times: np.ndarray, values: np.ndarray,
                          ends: Sequence[str] = ("natural", "chord", "zero")) -> Figure:
    """The same keys under each end condition: only the first and last segments differ."""
    return curve_and_speed_figure({e: Track(times, values, ends=e) for e in ends},
                                  title="End conditions")


def extrapolation_figure(times: np.ndarray, values: np.ndarray, before: float = 1.5,
                         after: float = 1.5) -> Figure:
    """A track evaluated outside its keys with each extrapolation mode."""
    fig = Figure(figsize=(7.5, 3.2), dpi=100)
    ax = fig.add_subplot()
    t = np.linspace(times[0] - before, times[-1] + after, 500)
    colors = {"clamp": BLUE, "linear": RUST, "cycle": GREEN}
    for mode, color in colors.items():
        ax.plot(t, Track(times, values, extrapolation=mode)(t), color=color, lw=2, label=mode)
    ax.plot(times, values, markeredgecolor="k", **KEY_STYLE)
    ax.axvspan(times[0], times[-1], color="0.93", zorder=0)
    ax.set_xlabel("time t (s)   (shaded: the keyed span)")
    ax.set_ylabel("f(t)")
    ax.legend(fontsize=9)
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    return fig
