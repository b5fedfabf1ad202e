"""Static figures of chapter 05 (deformations, §17.3): the global deformers on a grid, the
order of two deformers, the attenuation kernels, a straight-line falloff against one over the
surface on a folded strip, and the Bernstein weights of a lattice.

Every number comes from :mod:`sandbox.deformation`; these functions only draw it.

Taught in: chapters/05_deformations.ipynb
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from sandbox.deformation import (
    ATTENUATIONS,
    attenuation,
    bernstein,
    compose,
    deformer,
    folded_strip,
    local_deform,
)

from .base.static_figure import StaticFigure
from .base.style import BLUE, BRICK, CHARCOAL, GREEN, SAFFRON, SILVER_GRAY, VERMILION

__all__ = [
    "bernstein_figure",
    "deformer_gallery_figure",
    "falloff_figure",
    "kernels_figure",
    "order_figure",
]


def _bar_outline(height: float = 2.0, width: float = 0.5, rows: int = 41, cols: int = 6):
    """The grid lines of a bar's front face (x across, y up, z = 0.25 in front): a list of
    (m, 3) polylines, the first ``cols`` running up, the others across."""
    x = np.linspace(-width / 2, width / 2, cols)
    y = np.linspace(0.0, height, rows)
    up = [np.c_[np.full(rows, xi), y, np.full(rows, width / 2)] for xi in x]
    across = [np.c_[x, np.full(cols, yi), np.full(cols, width / 2)] for yi in y[::4]]
    return up + across


def _draw(ax, lines: Sequence[np.ndarray], deform, colour: str, title: str) -> None:
    for rest in lines:
        ax.plot(rest[:, 0], rest[:, 1], color=SILVER_GRAY, lw=0.6)
    for rest in lines:
        moved = deform(rest)
        ax.plot(moved[:, 0], moved[:, 1], color=colour, lw=1.2)
    ax.set_title(title, fontsize=9)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])


def deformer_gallery_figure(figsize=(8.4, 3.4)) -> StaticFigure:
    """A bar (grey) tapered, twisted and bent along y (blue), each by the core's function,
    seen from the front: what each deformer's parameter does along the axis."""
    lines = _bar_outline()
    cases = [
        ("taper: r(y) = 1 - 0.35 y", deformer("taper", scale=lambda y: 1.0 - 0.35 * y, axis="y")),
        ("twist: 1.2 rad per unit", deformer("twist", angle=1.2, axis="y")),
        ("bend: k = 0.8 over y in [0, 1.5]",
         deformer("bend", rate=0.8, center=0.0, region=(0.0, 1.5), axis="y", toward="x")),
        ("stretch 1.3 along y, volume kept",
         deformer("scale", scale=1.3, axis="y", preserve_volume=True)),
    ]
    fig = StaticFigure(figsize=figsize, dpi=100)
    for ax, (title, deform) in zip(fig.subplots(1, len(cases)), cases, strict=True):
        _draw(ax, lines, deform, BLUE, title)
    fig.tight_layout()
    return fig


def order_figure(rate: float = 1.6, bend_rate: float = 0.9, figsize=(6.0, 3.4)) -> StaticFigure:
    """The same twist and bend composed in both orders (:func:`sandbox.deformation.compose`):
    the two results differ, so the order is part of the animation."""
    lines = _bar_outline()
    twisting = deformer("twist", angle=rate, axis="y")
    bending = deformer("bend", rate=bend_rate, center=0.0, region=(0.0, 1.6), axis="y",
                       toward="x")
    fig = StaticFigure(figsize=figsize, dpi=100)
    ax1, ax2 = fig.subplots(1, 2, sharey=True)
    _draw(ax1, lines, compose([twisting, bending]), BLUE, "twist, then bend")
    _draw(ax2, lines, compose([bending, twisting]), BRICK, "bend, then twist")
    fig.tight_layout()
    return fig


def kernels_figure(radius: float = 1.0, figsize=(4.8, 2.8)) -> StaticFigure:
    """The attenuation a(d / r) of every kernel of :data:`sandbox.deformation.ATTENUATIONS`:
    1 at the seed, 0 from the radius on."""
    d = np.linspace(0.0, 1.3 * radius, 261)
    fig = StaticFigure(figsize=figsize, dpi=100)
    ax = fig.subplots()
    for name, colour in zip(ATTENUATIONS, (SAFFRON, BLUE, GREEN, VERMILION), strict=False):
        ax.plot(d, attenuation(d, radius, name), color=colour, lw=1.8, label=name)
    ax.axvline(radius, color=CHARCOAL, ls=":", lw=0.9)
    ax.set(xlabel="distance from the seed d", ylabel="attenuation", ylim=(-0.05, 1.05))
    ax.legend(fontsize=8)
    ax.grid(True, alpha=0.25)
    fig.tight_layout()
    return fig


def falloff_figure(pull: float = 0.35, radius: float = 0.6, figsize=(8.4, 2.8)) -> StaticFigure:
    """A folded strip seen from the side, its lower sheet pulled down at one vertex: the
    straight-line falloff drags the upper sheet too, the falloff over the surface does not."""
    strip = folded_strip(length=2.0, width=0.4, gap=0.12, cells=40)
    v, f = strip.vertices, strip.faces
    middle = np.flatnonzero(strip.sheet == 0)
    seed = int(middle[np.argmin(np.abs(v[middle, 0] - 0.8) + np.abs(v[middle, 2] - 0.2))])
    fig = StaticFigure(figsize=figsize, dpi=100)
    for ax, metric in zip(fig.subplots(1, 2, sharey=True), ("euclidean", "surface"), strict=True):
        moved = local_deform(v, f, seed, (0.0, -pull, 0.0), radius, "smoothstep", metric)
        front = np.abs(v[:, 2] - 0.2) < 1e-9
        for sheet, colour in ((0, BLUE), (1, BRICK), (-1, CHARCOAL)):
            keep = front & (strip.sheet == sheet)
            order = np.argsort(v[keep, 0])
            ax.plot(v[keep][order, 0], v[keep][order, 1], color=SILVER_GRAY, lw=0.8)
            ax.plot(moved[keep][order, 0], moved[keep][order, 1], ".", ms=2.5, color=colour)
        ax.plot(*moved[seed, :2], "o", color=VERMILION, ms=5)
        ax.set_title(f"{metric} distance", fontsize=9)
        ax.set_xlabel("x")
        ax.set_aspect("equal")
        ax.grid(True, alpha=0.25)
    fig.axes[0].set_ylabel("y")
    fig.tight_layout()
    return fig


def bernstein_figure(degree: int = 3, figsize=(4.8, 2.8)) -> StaticFigure:
    """The Bernstein weights B_i(s) of one lattice direction: every control point's share of
    a point at s; they sum to 1 everywhere."""
    s = np.linspace(0.0, 1.0, 201)
    B = bernstein(degree, s)
    fig = StaticFigure(figsize=figsize, dpi=100)
    ax = fig.subplots()
    for i in range(degree + 1):
        ax.plot(s, B[:, i], lw=1.8, label=f"B{i}")
    ax.plot(s, B.sum(axis=1), color=CHARCOAL, ls="--", lw=1.0, label="sum")
    ax.set(xlabel="s", ylabel="weight", title=f"degree {degree}: {degree + 1} control points")
    ax.legend(fontsize=7, ncol=3)
    ax.grid(True, alpha=0.25)
    fig.tight_layout()
    return fig
