"""Curve figures draw the core's curves (headless)."""

import numpy as np

from sandbox.keyframing import Track
from widgets import curve_plots
from widgets.base.static_figure import StaticFigure


def test_curve_and_speed_lines_are_the_core_values():
    track = Track([0.0, 1.0, 3.0], [0.0, 2.0, 1.0], tension=0.3)
    fig = curve_plots.curve_and_speed_figure({"a": track})
    curve, _keys = fig.axes[0].lines[:2]
    speed = fig.axes[1].lines[0]
    t = curve.get_xdata()
    np.testing.assert_allclose(curve.get_ydata(), track(t))
    np.testing.assert_allclose(speed.get_ydata(), track.derivative(t))
    assert isinstance(fig, StaticFigure) and fig._repr_png_()[:4] == b"\x89PNG"


def test_tcb_grid_has_nine_panels_and_the_middle_column_is_catmull_rom():
    fig = curve_plots.tcb_comparison_figure()
    assert len(fig.axes) == 9
    middle = fig.axes[4]  # continuity = 0
    grey, blue = middle.lines[:2]
    np.testing.assert_allclose(grey.get_ydata(), blue.get_ydata())
    edited = fig.axes[3]  # continuity = -1
    assert not np.allclose(edited.lines[0].get_ydata(), edited.lines[1].get_ydata())


def test_printed_and_paper_curves_differ_only_near_the_edited_key():
    fig = curve_plots.printed_versus_paper_figure(bias=0.8)
    _, paper, printed = fig.axes[0].lines[:3]
    t = paper.get_xdata()
    far = (t < 0.99) | (t > 3.01)
    np.testing.assert_allclose(paper.get_ydata()[far], printed.get_ydata()[far], atol=1e-12)
    assert np.abs(paper.get_ydata() - printed.get_ydata()).max() > 0.05


def test_timeline_and_mode_figures_build():
    assert len(curve_plots.key_timeline_figure({"x": [0, 1], "c": [0.5]}).axes) == 1
    times, values = np.array([0.0, 1.0, 2.0]), np.array([0.0, 1.0, 0.0])
    assert len(curve_plots.extrapolation_figure(times, values).axes[0].lines) == 4
    assert len(curve_plots.end_conditions_figure(times, values).axes) == 2
