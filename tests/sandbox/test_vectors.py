"""Tests for sandbox.vectors: the blocking helper against a plain cover of the rows."""

import pytest
from hypothesis import given
from hypothesis import strategies as st

from sandbox.vectors import BLOCK_BYTES, row_blocks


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
