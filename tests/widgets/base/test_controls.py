"""Tests for widgets.base.controls: the slider factory builds what it is asked, and refuses
bounds a lesson could not use."""

import ipywidgets as ipw
import pytest

from widgets.base.controls import slider


def test_a_float_slider_with_the_house_defaults():
    s = slider("speed", 1.5, 0.0, 4.0, 0.1, css_class="anima-speed")
    assert isinstance(s, ipw.FloatSlider)
    assert (s.value, s.min, s.max, s.step) == (1.5, 0.0, 4.0, 0.1)
    assert s.continuous_update and s.readout_format == ".2f"
    assert s.style.description_width == "initial" and s.layout.width == "380px"
    assert "anima-speed" in s._dom_classes


def test_integers_give_an_int_slider():
    s = slider("boids", 100, 10, 500, 10, continuous=False, width="300px")
    assert isinstance(s, ipw.IntSlider) and s.value == 100 and s.readout_format == "d"
    assert not s.continuous_update and s.layout.width == "300px"


@pytest.mark.parametrize(
    ("args", "match"),
    [
        ((2.0, 0.0, 1.0, 0.1), "low <= value <= high"),
        ((0.5, 1.0, 0.0, 0.1), "low <= value <= high"),
        ((0.5, 0.0, 1.0, 0.0), r"`step` of slider 'x' must be > 0; got 0.0"),
        ((True, 0, 1, 1), "`value` of slider 'x' must be a number; got True"),
        (("1", 0, 2, 1), "`value` of slider 'x' must be a number"),
    ],
)
def test_bounds_a_lesson_cannot_use_are_refused(args, match):
    with pytest.raises(ValueError, match=match):
        slider("x", *args)
