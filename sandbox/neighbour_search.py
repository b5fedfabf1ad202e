"""Neighbour search for a flock: who each boid can see (§17.7).

A boid perceives only the mates inside a ball of ``radius`` round it, cut to a cone of
vision of full angle ``fov`` (degrees) round its heading, optionally thinned to the nearest
``max_neighbours``. :func:`find_neighbours` returns the answer as directed pairs in a
:class:`Neighbours` structure (boid ``i[k]`` sees boid ``j[k]``), whose ``count`` and
``sum`` reduce per-pair values to per-boid ones, which is how every urge reads it.

Candidate pairs come from scipy's k-d tree (``cKDTree.query_pairs``, about N log N for a
flock of bounded density) or, as a baseline, from measuring every pair with scipy's
``cdist`` (N^2, :func:`_brute_pairs`); the field of view is applied to the candidates
afterwards. :data:`MAX_PAIRS` guards memory against a radius far too large for the flock.

Conventions: positions ``p`` and velocities ``v`` of shape (n, 3), y up; ``fov`` in
degrees, the only angle in degrees in the flocking modules; a boid at rest has no heading
and sees all round.

References
----------
Reynolds, C. W. (1987). Flocks, herds and schools: a distributed behavioral model.
SIGGRAPH '87, Computer Graphics 21(4), 25-34.
Bentley, J. L. (1975). Multidimensional binary search trees used for associative
searching. Communications of the ACM 18(9), 509-517 (the k-d tree).

Taught in: chapters/14_flocking.ipynb
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
from scipy.spatial import cKDTree
from scipy.spatial.distance import cdist

from ._validation import check_choice, check_in_range, check_positive
from ._vectors import _norm, _points, _unit_rows

__all__ = ["MAX_PAIRS", "Neighbours", "find_neighbours", "nearest_neighbour_distances"]

MAX_PAIRS = 20_000_000
"""Largest expected number of neighbour pairs (memory guard); raise it on purpose
(``sandbox.neighbour_search.MAX_PAIRS = ...``: :func:`find_neighbours` reads it here)."""


@dataclass(frozen=True, eq=False)
class Neighbours:
    """Directed neighbour pairs: boid ``i[k]`` sees boid ``j[k]``.

    Attributes
    ----------
    i, j : ndarray of int, shape (m,)
    offset : ndarray, shape (m, 3)
        p[j] - p[i].
    distance : ndarray, shape (m,)
    n : int
        Number of boids.
    """

    i: np.ndarray
    j: np.ndarray
    offset: np.ndarray
    distance: np.ndarray
    n: int

    def count(self) -> np.ndarray:
        """Number of visible neighbours of each boid, shape (n,)."""
        return np.bincount(self.i, minlength=self.n)

    def sum(self, values: np.ndarray) -> np.ndarray:
        """Sum of per-pair values (m,) or (m, 3) over each boid's neighbours."""
        if values.ndim == 1:
            return np.bincount(self.i, weights=values, minlength=self.n)
        return np.stack([np.bincount(self.i, weights=values[:, c], minlength=self.n)
                         for c in range(values.shape[1])], axis=-1)


def _brute_pairs(p: np.ndarray, radius: float) -> tuple[np.ndarray, np.ndarray]:
    """Pairs a < b within ``radius`` by measuring every pair (scipy's cdist, blocks of rows)."""
    n = p.shape[0]
    block = max(1, 4_000_000 // max(n, 1))
    rows, cols = [], []
    for start in range(0, n, block):
        close = cdist(p[start:start + block], p, "sqeuclidean") <= radius * radius
        a, b = np.nonzero(close)
        keep = b > a + start
        rows.append(a[keep] + start)
        cols.append(b[keep])
    if not rows:
        return np.empty(0, np.intp), np.empty(0, np.intp)
    return np.concatenate(rows), np.concatenate(cols)


def find_neighbours(
    p: npt.ArrayLike,
    radius: float,
    v: npt.ArrayLike | None = None,
    fov: float = 360.0,
    max_neighbours: int | None = None,
    method: str = "kdtree",
) -> Neighbours:
    """Each boid's visible neighbours: within ``radius`` and inside its cone of vision.

    Boid j is visible to boid i when |p_j - p_i| <= radius and the angle between v_i and
    p_j - p_i is at most fov/2. A boid at rest has no heading and sees all round.

    Parameters
    ----------
    p : array-like, shape (n, 3)
        Positions.
    radius : float, > 0
    v : array-like, shape (n, 3), optional
        Velocities (headings); needed when fov < 360.
    fov : float in [0, 360]
        Full angle of the cone of vision, degrees.
    max_neighbours : int, optional
        Keep only the nearest this many visible mates of each boid.
    method : {"kdtree", "brute"}
        scipy's ``cKDTree.query_pairs`` (about N log N) or measuring every pair with scipy's
        ``cdist`` (N^2; a baseline in benchmarks/bench_boids.py).

    Returns
    -------
    Neighbours

    Raises
    ------
    ValueError
        Bad shapes, NaN, non-positive radius, fov outside [0, 360], or a radius so large for
        the flock's extent that the pairs would exceed :data:`MAX_PAIRS`.

    Examples
    --------
    >>> nb = find_neighbours([[0, 0, 0], [1, 0, 0], [5, 0, 0]], radius=2.0)
    >>> nb.count().tolist()
    [1, 1, 0]
    """
    p = _points("p", p)
    n = p.shape[0]
    radius = check_positive("radius", radius)
    fov = float(check_in_range("fov", fov, 0.0, 360.0))
    check_choice("method", method, ("kdtree", "brute"))
    if n > 1:
        extent = np.maximum(p.max(axis=0) - p.min(axis=0), radius)
        expected = 0.5 * n * n * min(1.0, (4 / 3 * np.pi * radius**3) / float(np.prod(extent)))
        if expected > MAX_PAIRS:
            raise ValueError(
                f"`radius` {radius:g} is large for {n:,} boids spread over {extent.round(3)}: "
                f"about {expected:,.0f} neighbour pairs expected, above the limit "
                f"{MAX_PAIRS:,} (lower the radius or raise sandbox.neighbour_search.MAX_PAIRS)")
    if method == "kdtree":
        # the sliding-midpoint tree without node compaction builds in about half the time
        # of the default median tree and answers as fast (benchmarks/bench_boids.py)
        pairs = cKDTree(p, balanced_tree=False, compact_nodes=False).query_pairs(
            radius, output_type="ndarray")
        a, b = pairs[:, 0], pairs[:, 1]
    else:
        a, b = _brute_pairs(p, radius)
    # np.take and np.compress: several times faster than fancy and boolean indexing here
    half = np.take(p, b, axis=0) - np.take(p, a, axis=0)        # p_b - p_a, pairs a < b
    half_distance = _norm(half)
    if fov < 360.0:
        if v is None:
            raise ValueError("`v` is needed to apply a field of view below 360 degrees")
        unit = _unit_rows(_points("v", v, n))
        at_rest = _norm(unit) < 0.5                                # no heading: sees all round
        limit = np.cos(np.radians(fov / 2)) * half_distance - 1e-12
        a_sees_b = np.einsum("mi,mi->m", np.take(unit, a, axis=0), half) >= limit
        b_sees_a = -np.einsum("mi,mi->m", np.take(unit, b, axis=0), half) >= limit
        if at_rest.any():
            a_sees_b |= np.take(at_rest, a)
            b_sees_a |= np.take(at_rest, b)
        i = np.concatenate([np.compress(a_sees_b, a), np.compress(b_sees_a, b)])
        j = np.concatenate([np.compress(a_sees_b, b), np.compress(b_sees_a, a)])
        offset = np.concatenate([np.compress(a_sees_b, half, axis=0),
                                 -np.compress(b_sees_a, half, axis=0)])
        distance = np.concatenate([np.compress(a_sees_b, half_distance),
                                   np.compress(b_sees_a, half_distance)])
    else:
        i, j = np.concatenate([a, b]), np.concatenate([b, a])
        offset = np.concatenate([half, -half])
        distance = np.concatenate([half_distance, half_distance])
    if max_neighbours is not None and i.size:
        order = np.lexsort((distance, i))             # by boid, nearest first
        ii = i[order]
        rank = np.arange(ii.size) - np.searchsorted(ii, ii)
        order = order[rank < max_neighbours]
        i, j, offset, distance = i[order], j[order], offset[order], distance[order]
    return Neighbours(i, j, offset, distance, n)


def nearest_neighbour_distances(p: npt.ArrayLike) -> np.ndarray:
    """Distance from each boid to its nearest flock mate, shape (n,) (k-d tree query)."""
    p = _points("p", p)
    if p.shape[0] < 2:
        raise ValueError(f"`p` must hold at least 2 boids; got {p.shape[0]}")
    d, _ = cKDTree(p).query(p, k=2)
    return d[:, 1]

