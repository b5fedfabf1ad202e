"""The chapter 05 figures draw what the core computes: the kernels' curves are the core's
attenuation, the two composition orders differ, the surface falloff leaves the far sheet."""

import numpy as np
import pytest

from sandbox.deformation import ATTENUATIONS, attenuation, bend, twist
from widgets.base.static_figure import StaticFigure
from widgets.deformation_figures import (
    bernstein_figure,
    deformer_gallery_figure,
    falloff_figure,
    kernels_figure,
    order_figure,
)


@pytest.mark.parametrize(("make", "panels"), [(deformer_gallery_figure, 4), (order_figure, 2),
                                              (kernels_figure, 1), (falloff_figure, 2),
                                              (bernstein_figure, 1)])
def test_every_figure_draws_its_panels(make, panels):
    fig = make()
    assert isinstance(fig, StaticFigure) and len(fig.axes) == panels
    assert fig._repr_png_()[:8] == b"\x89PNG\r\n\x1a\n"


def test_the_kernel_curves_are_the_cores_attenuation():
    ax = kernels_figure(radius=1.0).axes[0]
    curves = {line.get_label(): line for line in ax.get_lines() if line.get_label() in ATTENUATIONS}
    assert set(curves) == set(ATTENUATIONS)
    for name, line in curves.items():
        d, a = line.get_data()
        np.testing.assert_allclose(a, attenuation(d, 1.0, name))


def test_the_two_orders_draw_different_bars():
    left, right = order_figure().axes
    moved = [np.concatenate([np.c_[line.get_data()] for line in ax.get_lines()])
             for ax in (left, right)]
    assert np.abs(moved[0] - moved[1]).max() > 0.5


def test_the_order_figure_draws_the_cores_twist_and_bend_in_both_orders():
    rate, bend_rate = 1.2, 0.7
    left, right = order_figure(rate, bend_rate).axes

    def twisting(p):
        return twist(p, rate, axis="y")

    def bending(p):
        return bend(p, bend_rate, region=(0.0, 1.6), axis="y", toward="x")

    for ax, steps in ((left, (twisting, bending)), (right, (bending, twisting))):
        lines = ax.get_lines()
        half = len(lines) // 2  # the rest lines first, then the moved ones
        for rest, moved in zip(lines[:half], lines[half:], strict=True):
            # a line of the front face, at z = 0.25: rebuilt from its drawn rest x and y
            x, y = (np.asarray(a, dtype=float) for a in rest.get_data())
            p = np.c_[x, y, np.full_like(x, 0.25)]
            for step in steps:
                p = step(p)
            np.testing.assert_allclose(np.c_[moved.get_data()], p[:, :2], atol=1e-12)


def test_the_surface_falloff_leaves_the_far_sheet_where_it_was():
    euclidean, surface = falloff_figure().axes

    def far_sheet_drop(ax):  # rest line, then moved dots, per sheet: the upper sheet is second
        rest, moved = ax.get_lines()[2], ax.get_lines()[3]
        return float(np.abs(np.asarray(rest.get_ydata()) - np.asarray(moved.get_ydata())).max())

    assert far_sheet_drop(euclidean) > 0.1 and far_sheet_drop(surface) == 0.0
