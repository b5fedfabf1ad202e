"""Tests for sandbox.vectors: the blocking helper against a plain cover of the rows, unit rows
and norms at every scale, and the checks of recorded frames."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from sandbox.vectors import (
    BLOCK_BYTES,
    EPS,
    MAX_MAGNITUDE,
    bounded_positive,
    bounded_real,
    check_frames,
    row_blocks,
    row_norms,
    unit_rows,
)


@given(n=st.integers(0, 5000), row_bytes=st.integers(1, 10_000), budget=st.integers(1, 1 << 20))
def test_blocks_cover_every_row_once_in_order_within_the_budget(n, row_bytes, budget):
    blocks = list(row_blocks(n, row_bytes, budget))
    covered = [i for b in blocks for i in range(b.start, b.stop)]
    assert covered == list(range(n))
    rows = max(1, budget // row_bytes)
    assert all(b.stop - b.start <= rows for b in blocks)
    assert all(b.stop - b.start == rows for b in blocks[:-1])  # only the last is short


def test_a_row_larger_than_the_budget_is_still_one_block():
    assert [(b.start, b.stop) for b in row_blocks(3, row_bytes=10 * BLOCK_BYTES)] == [
        (0, 1), (1, 2), (2, 3)]


@pytest.mark.parametrize("n", [0, 1, 7])
def test_the_default_budget_covers_small_batches_in_one_block(n):
    assert len(list(row_blocks(n, row_bytes=64))) == min(n, 1)


def test_unit_rows_have_length_one_and_zero_rows_stay_zero():
    x = np.array([[3.0, 4.0, 0.0], [0.0, 0.0, 0.0], [EPS / 2, 0.0, 0.0], [3e200, 4e200, 0.0]])
    u = unit_rows(x)
    np.testing.assert_allclose(u, [[0.6, 0.8, 0], [0, 0, 0], [0, 0, 0], [0.6, 0.8, 0]])
    np.testing.assert_allclose(row_norms(x), [5.0, 0.0, EPS / 2, 5e200], rtol=1e-15)


def test_frames_are_checked_in_place_and_named():
    frames = np.zeros((2, 5, 3))
    assert check_frames("p", frames, (2, None, 3)) is frames  # no copy of a large clip
    assert check_frames("alive", [[True, False]], (1, 2), bool).dtype == bool
    assert check_frames("x", [1, 2], (None,), np.float32).dtype == np.float32
    np.testing.assert_array_equal(check_frames("d", [np.nan, 1.0], (2,), allow_nan=True),
                                  [np.nan, 1.0])
    for values, shape, dtype, message in [
        (np.zeros((2, 4, 3)), (2, None, 2), float, r"`v` must have shape \(2, any, 2\)"),
        (np.zeros((2, 3)), (2, None, 3), float, "must have shape"),
        ([1 + 1j], (None,), float, "`v` must hold real numbers"),
        ([True], (None,), float, "`v` must hold real numbers"),
        ([1.0], (None,), bool, "`v` must hold booleans"),
        ([[0.0, np.inf]], (1, 2), float, r"`v` must be finite; got inf at index \(0, 1\)"),
    ]:
        with pytest.raises(ValueError, match=message):
            check_frames("v", values, shape, dtype)


def _verdict(fn, *args, **kwargs):
    try:
        return "ok", fn(*args, **kwargs)
    except ValueError:
        return "refused", None


@given(st.floats(allow_nan=True, allow_infinity=True), st.booleans(), st.booleans())
def test_the_float_fast_path_accepts_exactly_what_the_full_checks_accept(x, strict, bounded):
    # np.float64 is a float subclass, so it takes the general path: the oracle
    fast = _verdict(bounded_positive, "x", x, strict=strict, bounded=bounded)
    full = _verdict(bounded_positive, "x", np.float64(x), strict=strict, bounded=bounded)
    assert fast == full
    for bound in (MAX_MAGNITUDE, None):
        fast = _verdict(bounded_real, "x", x, bound=bound)
        full = _verdict(bounded_real, "x", np.float64(x), bound=bound)
        assert fast[0] == full[0] and (fast[1] == full[1] or fast[0] == "refused")
