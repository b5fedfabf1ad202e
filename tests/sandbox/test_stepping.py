"""Tests for sandbox.stepping: the shared run loop against a count made by hand."""

import pytest
from hypothesis import given
from hypothesis import strategies as st

from sandbox.stepping import check_progress, run_recorded


@given(steps=st.integers(1, 200), every=st.integers(1, 50))
def test_frames_steps_and_progress_are_counted_as_the_contract_says(steps, every):
    stepped, frames, seen = [], [], []
    run_recorded(stepped.append, frames.append, steps, 0.25, every, lambda k, n: seen.append((k, n)))
    assert stepped == [0.25] * steps
    assert frames == list(range(steps // every + 1))
    assert seen == [(k, steps) for k in range(1, steps + 1)]


def test_progress_must_be_callable():
    assert check_progress(None) is None and check_progress(print) is print
    with pytest.raises(ValueError, match=r"`progress` must be None or a callable\(done, total\); got int"):
        check_progress(3)
