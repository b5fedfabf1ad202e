"""IntervalLookup agrees with binary search everywhere, including at and next to nodes."""

import numpy as np
import pytest

from sandbox.keyframing import IntervalLookup, search_interval


def oracle(nodes, values):
    """Slow obvious loop: the last k with nodes[k] <= value, kept in [0, n-2]."""
    out = []
    for v in values:
        k = max(i for i in range(len(nodes)) if nodes[i] <= v)
        out.append(min(k, len(nodes) - 2))
    return np.array(out)


@pytest.mark.parametrize("gap", [1.0, 1e-9])  # 1e-9: too uneven for buckets
def test_agrees_with_oracle_at_and_around_nodes(gap):
    rng = np.random.default_rng(0)
    nodes = np.concatenate([[0.0, gap], gap + np.cumsum(rng.uniform(0.3, 3.0, 40))])
    near = np.concatenate([nodes, np.nextafter(nodes, -np.inf), np.nextafter(nodes, np.inf)])
    values = np.clip(np.concatenate([near, rng.uniform(nodes[0], nodes[-1], 3000)]), nodes[0], nodes[-1])
    lookup = IntervalLookup(nodes)
    assert lookup.uses_buckets == (gap == 1.0)
    np.testing.assert_array_equal(lookup(values), oracle(nodes, values))
    np.testing.assert_array_equal(search_interval(nodes, values), oracle(nodes, values))


def test_ties_fall_back_to_binary_search():
    nodes = np.array([0.0, 1.0, 1.0, 2.0])
    lookup = IntervalLookup(nodes)
    assert not lookup.uses_buckets
    values = np.array([0.5, 1.0, 1.5, 2.0])
    np.testing.assert_array_equal(lookup(values), search_interval(nodes, values))


def test_random_tables_with_ties_and_uneven_nodes():
    rng = np.random.default_rng(10)
    used = []
    for trial in range(40):
        n = int(rng.integers(2, 300))
        spread = (0.3, 1.0) if trial % 4 else (1e-4, 1.0)  # mildly uneven, or very (fallback)
        nodes = rng.normal() + np.concatenate([[0.0], np.cumsum(rng.uniform(*spread, n - 1))])
        if trial % 10 == 9 and n > 2:
            nodes[n // 2] = nodes[n // 2 - 1]  # a tie: fallback
        values = np.concatenate([nodes, rng.uniform(nodes[0], nodes[-1], 500),
                                 np.nextafter(nodes[1:], -np.inf)])
        lookup = IntervalLookup(nodes)
        used.append(lookup.uses_buckets)
        np.testing.assert_array_equal(lookup(values), search_interval(nodes, values))
    assert 10 < sum(used) < 40  # both paths were exercised
