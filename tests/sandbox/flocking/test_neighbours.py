"""Tests for sandbox.flocking.neighbours: the neighbourhood against an every-pair oracle, the
field of view, the nearest k, nearest-neighbour distances and the pair guard."""

import math

import numpy as np
import pytest

from sandbox.flocking import Neighbours, find_neighbours, nearest_neighbour_distances


def brute_neighbours(p, v, radius, fov_deg, max_neighbours=None):
    """Slow obvious oracle: every ordered pair, one at a time."""
    n = len(p)
    half = math.radians(fov_deg) / 2
    seen = {}
    for i in range(n):
        row = []
        for j in range(n):
            if i == j:
                continue
            d = p[j] - p[i]
            dist = float(np.linalg.norm(d))
            if dist > radius:
                continue
            speed = float(np.linalg.norm(v[i]))
            if fov_deg < 360 and speed > 0:
                cos = float(d @ v[i]) / (speed * dist) if dist > 0 else 1.0
                if math.acos(max(-1.0, min(1.0, cos))) > half + 1e-9:
                    continue
            row.append((dist, j))
        row.sort()
        if max_neighbours is not None:
            row = row[:max_neighbours]
        seen[i] = {j for _, j in row}
    return seen

def as_sets(nb):
    out = {i: set() for i in range(nb.n)}
    for i, j in zip(nb.i.tolist(), nb.j.tolist(), strict=True):
        out[i].add(j)
    return out

@pytest.mark.parametrize("fov", [360.0, 270.0, 120.0, 0.0])
@pytest.mark.parametrize("seed", range(4))
def test_neighbour_search_matches_brute_force(seed, fov):
    rng = np.random.default_rng(seed)
    p = rng.uniform(0, 6, (70, 3))
    v = rng.normal(size=(70, 3))
    v[:3] = 0.0                                   # boids at rest see all round
    expected = brute_neighbours(p, v, 1.7, fov)
    for method in ("kdtree", "brute"):
        nb = find_neighbours(p, 1.7, v, fov, method=method)
        assert as_sets(nb) == expected
        np.testing.assert_allclose(nb.offset, p[nb.j] - p[nb.i], atol=1e-12)
        np.testing.assert_allclose(nb.distance, np.linalg.norm(nb.offset, axis=1), atol=1e-12)

@pytest.mark.parametrize("seed", range(3))
def test_max_neighbours_keeps_the_nearest(seed):
    rng = np.random.default_rng(10 + seed)
    p = rng.uniform(0, 4, (60, 3))
    v = rng.normal(size=(60, 3))
    nb = find_neighbours(p, 2.0, v, 300.0, max_neighbours=4)
    assert as_sets(nb) == brute_neighbours(p, v, 2.0, 300.0, max_neighbours=4)
    assert nb.count().max() <= 4

def test_neighbour_reference_values():
    nb = find_neighbours([[0, 0, 0], [1, 0, 0], [5, 0, 0]], radius=2.0)
    assert nb.count().tolist() == [1, 1, 0]
    # boid 0 flies +x with a 90 degree cone: sees the mate ahead, not the one behind
    nb = find_neighbours([[0, 0, 0], [1, 0, 0], [-1, 0, 0]], 2.0, [[1, 0, 0]] * 3, fov=90.0)
    assert sorted(as_sets(nb)[0]) == [1]

def test_the_pair_guard_is_looked_up_in_neighbours(monkeypatch):
    from sandbox.flocking import neighbours

    p = np.random.default_rng(0).uniform(0, 4, (200, 3))
    monkeypatch.setattr(neighbours, "MAX_PAIRS", 10)
    with pytest.raises(ValueError, match="sandbox.flocking.neighbours.MAX_PAIRS"):
        neighbours.find_neighbours(p, radius=2.0)


def loop_pairs(p, radius):
    """A pair search of one's own: every pair a < b, one at a time."""
    found = [(a, b) for a in range(len(p)) for b in range(a + 1, len(p))
             if np.linalg.norm(p[b] - p[a]) <= radius]
    a, b = zip(*found, strict=True) if found else ((), ())
    return np.array(a, dtype=int), np.array(b, dtype=int)


@pytest.mark.parametrize("fov", [360.0, 200.0])
def test_a_pair_search_of_ones_own_gets_the_view_cone_and_the_nearest_k(fov):
    rng = np.random.default_rng(5)
    p, v = rng.uniform(0, 5, (50, 3)), rng.normal(size=(50, 3))
    nb = find_neighbours(p, 1.6, v, fov, max_neighbours=3, method=loop_pairs)
    assert as_sets(nb) == brute_neighbours(p, v, 1.6, fov, max_neighbours=3)


@pytest.mark.parametrize(("answer", "match"), [
    (None, "two index arrays"),
    ((np.array([0]), np.array([1, 2])), "two integer arrays of one shape"),
    ((np.array([0.0]), np.array([1.0])), "two integer arrays"),
    ((np.array([1]), np.array([0])), r"pairs a < b of indices in \[0, 3\)"),
    ((np.array([0]), np.array([3])), r"pairs a < b of indices in \[0, 3\)"),
])
def test_a_pair_search_that_answers_badly_is_named(answer, match):
    with pytest.raises(ValueError, match=f"`method` must return {match}"):
        find_neighbours(np.zeros((3, 3)), 1.0, method=lambda p, r: answer)


def test_nearest_neighbour_distances_of_a_grid_are_its_spacing():
    grid = np.stack(np.meshgrid(*[np.arange(4.0)] * 3), axis=-1).reshape(-1, 3) * 1.5
    np.testing.assert_allclose(nearest_neighbour_distances(grid), 1.5)
    p = np.random.default_rng(3).uniform(0, 5, (200, 3))
    d = np.linalg.norm(p[:, None] - p[None], axis=-1)
    np.fill_diagonal(d, np.inf)
    np.testing.assert_allclose(nearest_neighbour_distances(p), d.min(axis=1), atol=1e-12)


def test_a_field_of_view_needs_velocities_and_a_valid_angle():
    p = np.zeros((3, 3))
    with pytest.raises(ValueError, match="`fov` must lie"):
        find_neighbours(p, 1.0, p, fov=400)
    with pytest.raises(ValueError, match="`v` is needed"):
        find_neighbours(p, 1.0, fov=90)


def test_too_many_pairs_are_refused():
    with pytest.raises(ValueError, match="MAX_PAIRS"):
        find_neighbours(np.random.default_rng(0).uniform(0, 1, (8000, 3)), radius=5.0)


def test_sums_over_neighbours_match_a_loop_over_pairs():
    rng = np.random.default_rng(4)
    p = rng.uniform(0, 3, (40, 3))
    nb = find_neighbours(p, 1.0)
    values = rng.normal(size=(nb.i.size, 2))
    expected = np.zeros((40, 2))
    for k, i in enumerate(nb.i):
        expected[i] += values[k]
    np.testing.assert_allclose(nb.sum(values), expected, atol=1e-12)
    np.testing.assert_allclose(nb.sum(values[:, 0]), expected[:, 0], atol=1e-12)
    by_hand = Neighbours(nb.i, nb.j, nb.offset, nb.distance, nb.n)
    np.testing.assert_array_equal(by_hand.count(), nb.count())
