"""Slow in and slow out (§17.1.3): the easing library plotted, and an easing chooser with a
3D preview of one motion under the chosen easing beside the same motion at constant speed.

Position f(x) and speed f'(x) are drawn together: a speed that does not start or end at 0
is a motion that starts or stops with a jerk. The values come from :mod:`sandbox.principles.easing`.

Taught in: chapters/01_principles.ipynb
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence

import ipywidgets as ipw
import numpy as np

from sandbox.principles import EASINGS, Easing, cubic_bezier, ease, ease_derivative

from .base.controls import slider
from .base.lab import ClipView
from .base.static_figure import StaticFigure
from .base.style import BLUE, GRAY, RUST, VERMILION
from .base.view_parts import (
    FigureImage,
    colored_mesh,
    label_sprite,
    points_object,
    sample_times,
    set_points,
)
from .base.viewer import Viewer3D

__all__ = ["BEZIER", "EasingChooser", "easing_figure", "easing_curves"]

BEZIER = "cubic Bezier (custom)"
POSITION_COLOR, SPEED_COLOR = BLUE, RUST


def easing_curves(easing: str | Easing, samples: int = 201) -> dict[str, np.ndarray]:
    """x (samples,) on [0, 1], progress f(x) and speed f'(x) of one easing (core values)."""
    x = np.linspace(0.0, 1.0, samples)
    return {"x": x, "f": ease(easing, x), "df": ease_derivative(easing, x)}


def easing_figure(names: Sequence[str | Easing] | None = None, ncols: int = 5) -> StaticFigure:
    """Small multiples: each easing's progress f(x) (solid) and speed f'(x) (dashed).

    Parameters
    ----------
    names : sequence of str or Easing, optional
        Default: every easing of :data:`sandbox.principles.easing.EASINGS` and the CSS "ease-in-out"
        Bezier ``cubic_bezier(0.42, 0, 0.58, 1)``.
    ncols : int
        Panels per row.
    """
    if names is None:
        names = [*EASINGS, cubic_bezier(0.42, 0.0, 0.58, 1.0)]
    names = list(names)
    nrows = int(np.ceil(len(names) / ncols))
    fig = StaticFigure(figsize=(2.05 * ncols, 2.0 * nrows + 0.5), dpi=100)
    axes = np.atleast_1d(fig.subplots(nrows, ncols, sharex=True, sharey=True)).ravel()
    for ax, easing in zip(axes, names):
        c = easing_curves(easing)
        ax.plot(c["x"], c["f"], color=POSITION_COLOR, lw=2)
        ax.plot(c["x"], c["df"], color=SPEED_COLOR, lw=1.5, ls="--")
        label = easing if isinstance(easing, str) else "CSS ease-in-out (Bezier)"
        ax.set_title(label, fontsize=9)
        ax.axhline(0.0, color="0.7", lw=0.6)
        ax.grid(True, alpha=0.25)
        ax.set_ylim(-0.15, 3.2)
    for ax in axes[len(names):]:
        ax.set_visible(False)
    for ax in axes[(nrows - 1) * ncols:]:
        ax.set_xlabel("x = elapsed fraction")
    fig.legend(handles=axes[0].lines[:2], labels=["progress f(x)", "speed f'(x)"],
               loc="upper center", ncol=2, fontsize=9, frameon=False)
    fig.tight_layout(rect=(0, 0, 1, 0.94))
    return fig


class EasingChooser(ClipView):
    """Pick an easing (or shape a cubic Bezier) and see f(x), f'(x) and the motion in 3D.

    The 3D view moves two balls from left to right and back in the same time: the grey
    one at constant speed ("linear"), the orange one with the chosen easing. The dots on
    each lane are where the ball is every twelfth of the duration, the spacing of an
    animator's drawings: bunched dots are slow in and slow out.

    Attributes
    ----------
    choice : ipywidgets.Dropdown
        An easing name or :data:`BEZIER`.
    bezier : dict of ipywidgets.FloatSlider
        ``x1``, ``y1``, ``x2``, ``y2`` (x in [0, 1], as the core requires).
    plot : FigureImage
    state : dict
        ``easing`` (name or Easing), ``curves`` (:func:`easing_curves`), ``t`` (m,),
        ``x`` {"linear", "eased"} (m,) positions along the lane, ``ticks`` (13,), ``duration``.

    Taught in: chapters/01_principles.ipynb
    """

    MOVE, HOLD = 1.6, 0.45      # s per move, s of rest at each end
    X0, X1 = -1.7, 1.7
    LANES = {"linear": 0.55, "eased": -0.45}
    TICKS = 12

    def __init__(self, easing: str = "smoothstep",
                 bezier: Sequence[float] = (0.42, 0.0, 0.58, 1.0), autoplay: bool = False,
                 width: int = 640, height: int = 300) -> None:
        super().__init__()
        self.choice = ipw.Dropdown(options=[*EASINGS, BEZIER], value=easing, description="easing",
                                   layout=ipw.Layout(width="330px"))
        self.choice.add_class("anima-easing-choice")
        self.bezier = {}
        for name, value in zip(("x1", "y1", "x2", "y2"), bezier):
            low, high = (0.0, 1.0) if name[0] == "x" else (-1.0, 2.0)
            self.bezier[name] = slider(f"Bezier {name}", value, low, high, 0.01,
                                             f"anima-easing-{name}", width="260px")
        viewer = Viewer3D(width, height, camera_position=(0.0, 1.6, 3.4), target=(0.0, 0.05, 0.05),
                          grid_size=5.0, grid_divisions=10, axes_size=0.0)
        self.balls, self.ticks = {}, {}
        for name, color in (("linear", GRAY), ("eased", VERMILION)):
            z = self.LANES[name]
            self.balls[name] = viewer.add(colored_mesh("sphere", f"ease-{name}", 0.16, color))
            dots = points_object(f"ease-{name}-ticks", np.zeros((self.TICKS + 1, 3)), color, 0.08)
            self.ticks[name] = viewer.add(dots)
            viewer.add(label_sprite(f"ease-{name}-label", name if name == "linear" else "eased",
                                    (self.X0 - 0.6, 0.15, z), color, height=0.19))
        self.plot = FigureImage(self._make_figure(), "anima-easing-plot")
        self.rest_readout = ipw.HTML()
        controls = [self.choice, *self.bezier.values()]
        self._start_clip(viewer, controls, autoplay=autoplay, css_class="anima-easing-chooser",
                    below=[ipw.HBox([self.plot.widget, self.rest_readout])])
        self.player.seek(self.HOLD + 0.3 * self.MOVE)

    def easing(self) -> str | Easing:
        """The chosen easing: a name of :data:`EASINGS`, or the Bezier from the sliders."""
        if self.choice.value == BEZIER:
            return cubic_bezier(*(self.bezier[k].value for k in ("x1", "y1", "x2", "y2")))
        return self.choice.value

    def compute(self) -> dict:
        easing = self.easing()
        total = 2 * (self.MOVE + self.HOLD)
        t = sample_times(total, 60.0)
        back = self.HOLD + self.MOVE + self.HOLD
        span = self.X1 - self.X0
        x = {}
        for name, e in (("linear", "linear"), ("eased", easing)):
            x[name] = self.X0 + span * (ease(e, (t - self.HOLD) / self.MOVE)
                                        - ease(e, (t - back) / self.MOVE))
        ticks = {name: self.X0 + span * ease(e, np.linspace(0.0, 1.0, self.TICKS + 1))
                 for name, e in (("linear", "linear"), ("eased", easing))}
        return {"easing": easing, "curves": easing_curves(easing), "t": t, "x": x,
                "ticks": ticks, "duration": total}

    def tracks(self, state: dict) -> dict:
        t = state["t"]
        return {self.balls[name]: {"position": (t, self._lane(name, state["x"][name]))}
                for name in self.balls}

    def _lane(self, name: str, x: np.ndarray) -> np.ndarray:
        return np.stack([x, np.full_like(x, 0.16), np.full_like(x, self.LANES[name])], axis=-1)

    def _make_figure(self) -> StaticFigure:
        fig = StaticFigure(figsize=(6.2, 2.7), dpi=100)
        ax_f, ax_v = fig.subplots(1, 2)
        x = np.linspace(0.0, 1.0, 2)
        ax_f.plot(x, x, color="0.65", lw=1.2, ls="--", label="linear")
        ax_v.plot(x, [1.0, 1.0], color="0.65", lw=1.2, ls="--")
        self._f_line, = ax_f.plot([], [], color=POSITION_COLOR, lw=2, label="chosen")
        self._v_line, = ax_v.plot([], [], color=SPEED_COLOR, lw=2)
        ax_f.set_title("progress f(x)", fontsize=10)
        ax_v.set_title("speed f'(x) (1 = average)", fontsize=10)
        for ax in (ax_f, ax_v):
            ax.set_xlabel("x = elapsed fraction")
            ax.grid(True, alpha=0.3)
            ax.set_xlim(0.0, 1.0)
        ax_f.legend(fontsize=8, loc="upper left")
        fig.subplots_adjust(left=0.08, right=0.98, bottom=0.18, top=0.88, wspace=0.25)
        self._axes = (ax_f, ax_v)
        return fig

    def redraw(self, state: dict) -> None:
        for control in self.bezier.values():
            control.disabled = not isinstance(state["easing"], Easing)
        c = state["curves"]
        finite = np.isfinite(c["df"])
        self._f_line.set_data(c["x"], c["f"])
        self._v_line.set_data(c["x"][finite], c["df"][finite])
        ax_f, ax_v = self._axes
        ax_f.set_ylim(min(-0.05, c["f"].min() - 0.08), max(1.05, c["f"].max() + 0.08))
        dv = c["df"][finite]
        ax_v.set_ylim(min(-0.1, dv.min() - 0.15), max(1.3, min(dv.max(), 12.0) + 0.2))
        self.plot.refresh()
        for name in ("linear", "eased"):
            set_points(self.ticks[name], self._lane(name, state["ticks"][name]))
        easing = state["easing"]
        obj = EASINGS[easing] if isinstance(easing, str) else easing
        start, end = obj.starts_at_rest, obj.ends_at_rest
        top = f"{dv.max():.2f}" if finite.all() else "infinite"
        if not finite.all():  # shown by the message line (ClipView runs redraw inside it)
            warnings.warn("the speed is infinite where the Bezier curve leaves vertically "
                          "(x1 = 0 or x2 = 1 with y off the diagonal): an instant jump in speed",
                          RuntimeWarning, stacklevel=2)
        self.rest_readout.value = (
            "<div style='font-size:13px;padding:30px 0 0 10px;line-height:1.6'>"
            f"starts at rest: <b>{'yes' if start else 'no'}</b><br>"
            f"ends at rest: <b>{'yes' if end else 'no'}</b><br>"
            f"top speed: <b>{top}</b>× average</div>")
