"""widgets.easing_views headless: the chooser ships the core's easing, its Bezier sliders drive
a custom ease (an infinite speed is explained), and the gallery has a panel per easing."""

import numpy as np
import pytest
from clip_views import F32, shipped, sweep_extremes

from sandbox.principles import cubic_bezier, ease, EASINGS
from widgets.base.view_parts import figure_png
from widgets.easing_views import BEZIER, EasingChooser, easing_curves, easing_figure


def test_easing_chooser_ships_the_core_easing():
    view = EasingChooser(easing="cubic_in_out")
    _, p = shipped(view, view.balls["eased"], "position")
    t, x = view.state["t"], view.state["x"]["eased"]
    np.testing.assert_allclose(p[:, 0], x, **F32)
    going = t <= EasingChooser.HOLD + EasingChooser.MOVE
    x_going = (t[going] - EasingChooser.HOLD) / EasingChooser.MOVE
    expected = EasingChooser.X0 + 3.4 * ease("cubic_in_out", x_going)
    np.testing.assert_allclose(x[going], expected, rtol=1e-12)
    curves = easing_curves("cubic_in_out")
    np.testing.assert_allclose(view._f_line.get_ydata(), curves["f"])
    assert "starts at rest: <b>yes</b>" in view.rest_readout.value


def test_bezier_sliders_drive_a_custom_ease_and_infinite_speed_is_explained():
    view = EasingChooser()
    assert all(s.disabled for s in view.bezier.values())
    view.choice.value = BEZIER
    assert not any(s.disabled for s in view.bezier.values())
    np.testing.assert_allclose(view.state["curves"]["f"],
                               cubic_bezier(0.42, 0.0, 0.58, 1.0)(np.linspace(0, 1, 201)))
    view.bezier["x1"].value, view.bezier["y1"].value = 0.0, 0.8
    assert view.message.level == "warning" and "infinite" in view.message.text
    assert "top speed: <b>infinite" in view.rest_readout.value
    view.bezier["x1"].value = 0.3
    assert view.message.text == ""
    assert sweep_extremes(view) in ("", view.message.text)


def test_easing_figure_has_a_panel_per_easing():
    fig = easing_figure()
    assert sum(ax.get_visible() for ax in fig.axes) == len(EASINGS) + 1
    assert figure_png(fig)[:4] == b"\x89PNG"


@pytest.mark.parametrize("cls", [EasingChooser])
def test_every_view_starts_clean_with_one_player(cls):
    view = cls()
    assert view.message.text == ""
    assert view.player.widget in view.children
    assert view.player.duration == pytest.approx(view.state["duration"])
