"""Tests for sandbox.principles.exaggeration: a gain about a reference pose."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from sandbox.principles import exaggerate


def test_exaggerate():
    x = np.array([[0.0, 1.0], [2.0, 4.0]])
    np.testing.assert_allclose(exaggerate(x, [1.0, 2.0], 1.0), x)
    np.testing.assert_allclose(exaggerate(x, [1.0, 2.0], 0.0), [[1.0, 2.0], [1.0, 2.0]])
    np.testing.assert_allclose(exaggerate(x, [1.0, 2.0], 2.0), [[-1.0, 0.0], [3.0, 6.0]])
    with pytest.raises(ValueError, match="`gain` must be a finite non-negative number"):
        exaggerate(x, 0.0, -1.0)


@given(st.floats(0, 4), st.floats(0, 4), st.integers(0, 2**31))
def test_two_gains_about_one_reference_multiply(a, b, seed):
    rng = np.random.default_rng(seed)
    x, reference = rng.normal(size=(20, 3)), rng.normal(size=3)
    np.testing.assert_allclose(exaggerate(exaggerate(x, reference, a), reference, b),
                               exaggerate(x, reference, a * b), rtol=1e-12, atol=1e-12)


def test_shapes_that_do_not_broadcast_are_named():
    with pytest.raises(ValueError, match=r"`reference` \(3,\) must broadcast to the shape of `x`"):
        exaggerate(np.zeros((4, 2)), np.zeros(3), 1.0)
