"""Tests for sandbox.flocking.allocation: priority allocation against a one-urge-at-a-time
oracle, its invariance under exact scaling, plain averaging, and the clamps."""

import numpy as np
from hypothesis import assume, example, given
from hypothesis import strategies as st

from sandbox.flocking import (
    allocate_acceleration,
    allocation_fractions,
    average_urges,
    clamp_speed,
)


def allocation_oracle(requests, budget):
    """Hand out the budget one urge at a time, in a plain loop, for each boid."""
    u, n, _ = requests.shape
    out = np.zeros((n, 3))
    for b in range(n):
        left = budget
        for k in range(u):
            mag = float(np.linalg.norm(requests[k, b]))
            if left <= 0:
                break
            share = min(mag, left)
            if mag > 0:
                out[b] += requests[k, b] * share / mag
            left -= share
    return out

def test_allocation_reference_values():
    np.testing.assert_allclose(allocation_fractions([3.0, 4.0, 5.0], 5.0), [1.0, 0.5, 0.0])
    r = np.array([[[3.0, 0, 0]], [[0, 4.0, 0]], [[0, 0, 9.0]]])
    np.testing.assert_allclose(allocate_acceleration(r, 5.0), [[3.0, 2.0, 0]])
    np.testing.assert_allclose(allocate_acceleration(r, 100.0), [[3.0, 4.0, 9.0]])  # all fits
    np.testing.assert_allclose(allocate_acceleration(r, 2.0), [[2.0, 0, 0]])        # top only
    # averaging cancels opposing urges that allocation resolves in favour of the first
    opposed = np.array([[[4.0, 0, 0]], [[-4.0, 0, 0]]])
    np.testing.assert_allclose(average_urges(opposed, [1.0, 1.0]), 0.0)
    np.testing.assert_allclose(allocate_acceleration(opposed, 4.0), [[4.0, 0, 0]])

def test_allocation_of_tiny_requests_after_tiny_ones_is_exact():
    # a request far smaller than the next one must still count before it: the budget it
    # takes is gone for the second urge, whatever the magnitudes
    f = allocation_fractions([[7.9e-60], [1.0]], 1.7e-241)
    assert 0 < f[0, 0] < 1 and f[1, 0] == 0.0
    f = allocation_fractions([[1e-300], [1e-300], [1.0]], 1.5e-300)
    np.testing.assert_allclose(f[:, 0], [1.0, 0.5, 0.0])
    assert f[2, 0] == 0.0

@given(st.lists(st.floats(0.0, 50.0), min_size=1, max_size=6), st.floats(0.0, 60.0),
       st.integers(-1000, 1000))
@example(magnitudes=[1.0, 7.9e-60, 3.0], budget=1.0, power=-700)
def test_allocation_follows_one_rule_at_every_magnitude(magnitudes, budget, power):
    # scaling requests and budget by a power of two is exact in floating point, so the
    # fractions must not change unless the scaled values leave the normal range
    scale = 2.0 ** power
    m = np.array(magnitudes)
    scaled_m, scaled_b = m * scale, budget * scale
    tiny, huge = np.finfo(float).tiny, np.finfo(float).max / 8
    assume(np.all((m == 0) | ((scaled_m >= tiny) & (scaled_m <= huge))))
    assume(budget == 0 or tiny <= scaled_b <= huge)
    np.testing.assert_allclose(allocation_fractions(scaled_m, scaled_b),
                               allocation_fractions(m, budget), rtol=1e-12, atol=0)

vectors = st.lists(st.floats(-50, 50), min_size=3, max_size=3)

@given(st.lists(st.lists(vectors, min_size=1, max_size=4), min_size=1, max_size=6),
       st.floats(0.0, 60.0))
@example(raw=[[[7.9e-60, 0.0, 0.0]], [[1.0, 0.0, 0.0]]], budget=1.7e-241)  # underflow
def test_allocation_never_exceeds_budget_and_serves_priorities_in_order(raw, budget):
    n = min(len(row) for row in raw)
    requests = np.array([row[:n] for row in raw], dtype=float)       # (u, n, 3)
    a = allocate_acceleration(requests, budget)
    assert np.all(np.linalg.norm(a, axis=1) <= budget * (1 + 1e-12) + 1e-12)
    np.testing.assert_allclose(a, allocation_oracle(requests, budget), atol=1e-9)
    mags = np.linalg.norm(requests, axis=2)
    f = allocation_fractions(mags, budget)
    for b in range(n):
        served = f[mags[:, b] > 0, b]
        assert np.all(np.diff(served) <= 1e-12)                       # never a later one first
        partial = np.flatnonzero((served > 0) & (served < 1))
        assert partial.size <= 1                                      # one urge is cut short
        if partial.size:
            assert np.all(served[partial[0] + 1:] == 0)

def test_clamp_speed_bounds():
    rng = np.random.default_rng(3)
    v = rng.normal(size=(500, 3)) * rng.uniform(0.01, 10, (500, 1))
    speed = np.linalg.norm(clamp_speed(v, 0.5, 2.0), axis=1)
    assert speed.min() >= 0.5 - 1e-12 and speed.max() <= 2.0 + 1e-12
    assert clamp_speed([[0.0, 0, 0]], 1.0, 2.0).tolist() == [[0.0, 0.0, 0.0]]
