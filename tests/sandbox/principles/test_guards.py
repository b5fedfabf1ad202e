"""Tests for sandbox.principles._guards, the checks the principles modules share: frame
limits, results beyond the float range, and row directions and lengths that neither
overflow nor underflow."""

import numpy as np
import pytest

from sandbox.principles._guards import (
    check_frame_count, finite_or_refused, row_lengths_scaled, unit_rows_scaled,
)


def test_frame_counts_up_to_the_limit_pass_and_beyond_it_name_the_setting():
    check_frame_count(100, 100, "a generator", "ask for less", "some.MAX_FRAMES")
    with pytest.raises(ValueError, match=r"a generator would produce 101 frames, more than the "
                                         r"limit 100; ask for less or raise some.MAX_FRAMES"):
        check_frame_count(101, 100, "a generator", "ask for less", "some.MAX_FRAMES")
    with pytest.raises(ValueError, match="about 1e\\+20 frames"):
        check_frame_count(1e20, 100, "a generator", "ask for less", "some.MAX_FRAMES")
    with pytest.raises(ValueError, match="more than can be counted frames"):
        check_frame_count(np.inf, 100, "a generator", "ask for less", "some.MAX_FRAMES")


def test_finite_results_pass_and_overflowed_ones_are_refused():
    out = np.array([1.0, 2.0])
    assert finite_or_refused(out, "`x`", "the sum") is out
    with pytest.raises(ValueError, match="`x` must be smaller: the sum overflows"):
        finite_or_refused(np.array([1.0, np.inf]), "`x`", "the sum")


@pytest.mark.parametrize("scale", [1e-320, 1e-200, 1.0, 1e200, 1e307])
def test_directions_and_lengths_are_exact_at_any_scale(scale):
    a = np.array([[3.0, 0.0, 4.0], [0.0, -2.0, 0.0]]) * scale
    np.testing.assert_allclose(unit_rows_scaled(a), [[0.6, 0.0, 0.8], [0.0, -1.0, 0.0]],
                               rtol=1e-15 if scale > 1e-300 else 1e-3)  # subnormals: few digits
    np.testing.assert_allclose(row_lengths_scaled(a), [5 * scale, 2 * scale],
                               rtol=1e-15 if scale > 1e-300 else 1e-3)


def test_lengths_beyond_the_range_are_infinite_without_a_warning():
    with np.errstate(all="raise"):
        assert row_lengths_scaled(np.array([1.7e308, 1.7e308, 0.0])) == np.inf
        assert row_lengths_scaled(np.zeros(3)) == 0.0
