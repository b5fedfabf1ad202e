"""Tests for widgets.base.messages: bad input becomes a short line in the widget, not a traceback."""

import warnings

import ipywidgets as ipw
import pytest

from widgets.base.messages import MessageLine


def test_value_error_is_shown_and_swallowed():
    line = MessageLine()
    reached_after = False
    with line.catching():
        raise ValueError("`tension` must lie in [-1, 1]; got 3")
    reached_after = True
    assert reached_after
    assert line.text == "`tension` must lie in [-1, 1]; got 3"
    assert line.level == "error"
    assert "must lie in [-1, 1]; got 3" in line.widget.value
    assert isinstance(line.widget, ipw.HTML)
    assert "anima-message" in line.widget._dom_classes


def test_success_clears_the_line():
    line = MessageLine()
    line.show("old problem")
    with line.catching():
        pass
    assert line.text == "" and line.widget.value == ""


def test_markup_is_escaped():
    line = MessageLine()
    line.show("<script>alert(1)</script> & more")
    assert "<script>" not in line.widget.value
    assert "&lt;script&gt;" in line.widget.value and "&amp;" in line.widget.value


def test_other_exceptions_still_raise():
    line = MessageLine()
    with pytest.raises(ZeroDivisionError):
        with line.catching():
            1 / 0  # noqa: B018 - a bug must keep its traceback
    assert line.text == ""


def test_chosen_exceptions_are_caught():
    line = MessageLine()
    with line.catching((ValueError, KeyError)):
        raise KeyError("missing")
    assert "missing" in line.text


def test_warning_is_shown_as_warning_and_not_printed():
    line = MessageLine()
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # would raise if the warning escaped the block
        with line.catching():
            warnings.warn("near gimbal lock", RuntimeWarning, stacklevel=2)
    assert line.level == "warning" and line.text == "near gimbal lock"


def test_warnings_pass_through_when_not_asked_for():
    line = MessageLine()
    with pytest.warns(UserWarning, match="hello"):
        with line.catching(warn=False):
            warnings.warn("hello", UserWarning, stacklevel=2)
    assert line.text == ""


def test_guard_decorator():
    line = MessageLine()

    @line.guard
    def callback(x):
        if x < 0:
            raise ValueError(f"`x` must be non-negative; got {x}")
        return 2 * x

    assert callback(-1) is None
    assert line.text == "`x` must be non-negative; got -1"
    assert callback(3) == 6
    assert line.text == ""
    assert callback.__name__ == "callback"


def test_long_and_multiline_messages_stay_one_short_line():
    line = MessageLine(max_length=40)
    line.show("word " * 50 + "\nsecond line")
    assert len(line.text) == 40 and line.text.endswith("\u2026")
    assert "\n" not in line.text


def test_unknown_level_is_refused():
    with pytest.raises(ValueError, match="`level` must be one of 'error', 'warning', 'info'; got 'loud'"):
        MessageLine().show("x", level="loud")
