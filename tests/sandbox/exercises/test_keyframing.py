"""The keyframing checkers accept a correct answer and explain a wrong one."""

import numpy as np

from sandbox.exercises import check_hermite_segment, check_tcb_tangents
from sandbox.keyframing import hermite_segment, printed_tcb_tangents, tcb_tangents, Track


def correct_tangents(times, values, t, c, b):
    return tcb_tangents(times, values, t, c, b, ends="chord")


def test_correct_tangents_pass():
    result = check_tcb_tangents(correct_tangents)
    assert result.passed and "match" in result.message


def test_printed_formula_fails_with_the_bias_hint():
    result = check_tcb_tangents(lambda *a: printed_tcb_tangents(*a))
    assert not result.passed and "printed in the chapter" in result.message


def test_missing_spacing_adjustment_fails_on_uneven_keys():
    def uniform_only(times, values, t, c, b):
        dt = np.full_like(times, times[1] - times[0])  # assumes even spacing
        left = np.diff(values, prepend=values[0])
        right = np.diff(values, append=values[-1])
        incoming = ((1 - t) * (1 - c) * (1 + b) * left + (1 - t) * (1 + c) * (1 - b) * right) / (2 * dt)
        outgoing = ((1 - t) * (1 + c) * (1 + b) * left + (1 - t) * (1 - c) * (1 - b) * right) / (2 * dt)
        return incoming, outgoing

    result = check_tcb_tangents(uniform_only)
    assert not result.passed and "uneven key spacing" in result.message


def test_wrong_shape_and_exceptions_are_explained():
    assert "shape" in check_tcb_tangents(lambda *a: np.zeros(3)).message
    result = check_tcb_tangents(lambda *a: 1 / 0)
    assert not result.passed and "ZeroDivisionError" in result.message


def test_hermite_checker():
    assert check_hermite_segment(hermite_segment).passed
    wrong = check_hermite_segment(lambda p0, p1, m0, m1, x: (1 - x) * p0 + x * p1)
    assert not wrong.passed and "expected" in wrong.message


def test_hermite_segment_matches_track_on_one_segment():
    track = Track([0.0, 2.0], [1.0, 3.0], ends="zero")
    x = np.linspace(0, 1, 9)
    np.testing.assert_allclose(hermite_segment(1.0, 3.0, 0.0, 0.0, x), track(2 * x))
