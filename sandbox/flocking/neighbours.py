"""Neighbour search for a flock: who each boid can see (§17.7).

A boid perceives only the mates inside a ball of ``radius`` round it, cut to a cone of
vision of full angle ``fov`` (degrees) round its heading, optionally thinned to the nearest
``max_neighbours``. :func:`find_neighbours` returns the answer as directed pairs in a
:class:`Neighbours` structure (boid ``i[k]`` sees boid ``j[k]``), whose ``count`` and
``sum`` reduce per-pair values to per-boid ones, which is how every urge reads it.

Candidate pairs come from scipy's k-d tree (``cKDTree.query_pairs``, about N log N for a
flock of bounded density) or, as a baseline, from measuring every pair with scipy's
``cdist`` (N^2, :func:`_brute_pairs`); the field of view is applied to the candidates
afterwards. :data:`MAX_PAIRS` guards memory against a radius far too large for the flock:
before any pair is listed, a bound on the number of pairs is taken from a grid of cells of
edge ``radius`` (every pair lies in two neighbouring cells, so there are at most
(27 Σ n_c² - n) / 2 of them, n_c boids in cell c), and only when that bound exceeds the
limit are the pairs counted exactly (``cKDTree.count_neighbors``, which lists none). One
dense cluster far from the rest is judged by its own crowding, not by the flock's extent.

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

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
from scipy.spatial import cKDTree
from scipy.spatial.distance import cdist

from ..checks import check_choice, check_int
from ..vectors import (
    EPS,
    bounded_array,
    bounded_in_range,
    bounded_positive,
    check_points,
    row_norms,
    unit_rows,
)
from . import _kernel

__all__ = [
    "MAX_PAIRS",
    "Neighbours",
    "PairSearch",
    "find_neighbours",
    "nearest_neighbour_distances",
]

MAX_PAIRS = 20_000_000
"""Largest expected number of neighbour pairs (memory guard); raise it on purpose
(``sandbox.flocking.neighbours.MAX_PAIRS = ...``: :func:`find_neighbours` reads it here)."""


PairSearch = Callable[[np.ndarray, float], tuple[np.ndarray, np.ndarray]]
"""A pair search ``(p (n, 3), radius) -> (a, b)``: the pairs a < b within ``radius``."""


@dataclass(frozen=True, eq=False)
class Neighbours:
    """Directed neighbour pairs: boid ``i[k]`` sees boid ``j[k]``.

    Built by :func:`find_neighbours`; built by hand, the fields are checked (integer
    indices below ``n``, one row of each array per pair, finite offsets and distances).

    Attributes
    ----------
    i, j : ndarray of int, shape (m,)
    offset : ndarray, shape (m, 3)
        p[j] - p[i].
    distance : ndarray, shape (m,)
    n : int
        Number of boids.

    Examples
    --------
    >>> nb = Neighbours([0, 1], [1, 0], [[1.0, 0, 0], [-1.0, 0, 0]], [1.0, 1.0], 2)
    >>> nb.count().tolist(), nb.sum(nb.distance).tolist()
    ([1, 1], [1.0, 1.0])
    """

    i: np.ndarray
    j: np.ndarray
    offset: np.ndarray
    distance: np.ndarray
    n: int

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        n = check_int("n", self.n, low=0)
        set_(self, "n", n)
        for name in ("i", "j"):
            idx = np.asarray(getattr(self, name))
            if idx.ndim != 1 or (idx.size and idx.dtype.kind not in "iu"):
                raise ValueError(
                    f"`{name}` must be a 1-D array of boid indices; got "
                    f"{idx.dtype} of shape {idx.shape}"
                )
            idx = idx.astype(np.intp)
            if idx.size and (idx.min() < 0 or idx.max() >= n):
                raise ValueError(
                    f"`{name}` must hold indices in [0, {n}); got "
                    f"{int(idx.min())} to {int(idx.max())}"
                )
            set_(self, name, idx)
        m = self.i.shape[0]
        if self.j.shape[0] != m:
            raise ValueError(f"`j` must have one entry per pair ({m}); got {self.j.shape[0]}")
        set_(self, "offset", check_points("offset", self.offset, m))
        distance = bounded_array("distance", self.distance, ndim=1)
        if distance.shape[0] != m:
            raise ValueError(
                f"`distance` must have one entry per pair ({m}); got {distance.shape[0]}"
            )
        if np.any(distance < 0):
            raise ValueError(f"`distance` must be non-negative; got {distance.min():g}")
        set_(self, "distance", distance)

    @classmethod
    def _trusted(
        cls, i: np.ndarray, j: np.ndarray, offset: np.ndarray, distance: np.ndarray, n: int
    ) -> Neighbours:
        """The structure from arrays find_neighbours built itself (no second check)."""
        nb = object.__new__(cls)
        for name, value in (
            ("i", i),
            ("j", j),
            ("offset", offset),
            ("distance", distance),
            ("n", n),
        ):
            object.__setattr__(nb, name, value)
        return nb

    def count(self) -> np.ndarray:
        """Number of visible neighbours of each boid, shape (n,)."""
        return np.bincount(self.i, minlength=self.n)

    def sum(self, values: npt.ArrayLike) -> np.ndarray:
        """Sum of per-pair values, shape (m,) or (m, c), over each boid's neighbours.

        Returns shape (n,) or (n, c).
        """
        arr = bounded_array("values", values, ndim=(1, 2))
        if arr.shape[0] != self.i.shape[0]:
            raise ValueError(
                f"`values` must have one row per pair ({self.i.shape[0]}); got shape {arr.shape}"
            )
        return _kernel.pair_sum(self, arr)


def check_neighbours(name: str, neighbours: object, n: int) -> Neighbours:
    """Raise unless ``neighbours`` is a :class:`Neighbours` of a flock of n boids; return it."""
    if not isinstance(neighbours, Neighbours):
        raise ValueError(
            f"`{name}` must be a Neighbours (from find_neighbours); got {type(neighbours).__name__}"
        )
    if neighbours.n != n:
        raise ValueError(
            f"`{name}` must belong to a flock of {n} boids; got one built for {neighbours.n}"
        )
    return neighbours


def _pair_bound(p: np.ndarray, radius: float) -> float:
    """An upper bound on the pairs of points of p (n, 3) closer than ``radius``.

    The points are sorted into cells of edge ``radius``, so that every close pair lies in
    two neighbouring cells (of 27); by Cauchy-Schwarz there are at most
    (27 Σ n_c² - n) / 2 such pairs. Cells are hashed into a table of about 2n slots;
    sharing a slot merges cells, which only raises the sum of squares (the bound holds).
    """
    n = p.shape[0]
    if n < 2:
        return 0.0
    # cells a hair wider than the radius, so that rounding cannot put a close pair two apart
    cells = np.floor((p - p.min(axis=0)) * (1.0 / (radius * (1.0 + 1e-9))))
    np.minimum(cells, 2**20 - 1, out=cells)  # merging cells keeps the bound
    c = cells.astype(np.int64)
    key = (c[:, 0] << 42) | (c[:, 1] << 21) | c[:, 2]
    bits = int(n).bit_length() + 1
    slot = (key.view(np.uint64) * np.uint64(0x9E3779B97F4A7C15)) >> np.uint64(64 - bits)
    counts = np.bincount(slot.astype(np.intp), minlength=1 << bits).astype(float)
    return (27.0 * float(counts @ counts) - n) / 2


def _brute_pairs(p: np.ndarray, radius: float) -> tuple[np.ndarray, np.ndarray]:
    """Pairs a < b within ``radius`` by measuring every pair (scipy's cdist, blocks of rows)."""
    n = p.shape[0]
    block = max(1, 4_000_000 // max(n, 1))
    rows, cols = [], []
    for start in range(0, n, block):
        close = cdist(p[start : start + block], p, "sqeuclidean") <= radius * radius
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
    method: str | PairSearch = "kdtree",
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
    method : {"kdtree", "brute"} or callable
        scipy's ``cKDTree.query_pairs`` (about N log N), measuring every pair with scipy's
        ``cdist`` (N^2; a baseline in benchmarks/bench_boids.py), or a pair search of your
        own, ``method(p, radius) -> (a, b)``: index arrays of the pairs a < b within
        ``radius`` (the cone of vision and ``max_neighbours`` are applied after it).

    Returns
    -------
    Neighbours

    Raises
    ------
    ValueError
        Bad shapes, NaN, non-positive radius, fov outside [0, 360], or a radius so large for
        the flock that the pairs would exceed :data:`MAX_PAIRS` (checked before any pair
        is listed).

    Examples
    --------
    >>> nb = find_neighbours([[0, 0, 0], [1, 0, 0], [5, 0, 0]], radius=2.0)
    >>> nb.count().tolist()
    [1, 1, 0]
    """
    p = check_points("p", p)
    n = p.shape[0]
    radius = bounded_positive("radius", radius)
    fov = bounded_in_range("fov", fov, 0.0, 360.0)
    if max_neighbours is not None:
        max_neighbours = check_int("max_neighbours", max_neighbours, low=1)
    if not callable(method):
        check_choice("method", method, ("kdtree", "brute"))
    if v is not None:
        v = check_points("v", v, n)
    elif fov < 360.0:
        raise ValueError("`v` is needed to apply a field of view below 360 degrees")
    a, b = _candidate_pairs(p, radius, method)
    # np.take and np.compress rather than fancy and boolean indexing: faster here
    half = np.take(p, b, axis=0) - np.take(p, a, axis=0)  # p_b - p_a, pairs a < b
    half_distance = row_norms(half)
    if fov < 360.0 and v is not None:  # v is given whenever fov < 360 (checked above)
        i, j, offset, distance = _in_view(a, b, half, half_distance, v, fov)
    else:
        i, j = np.concatenate([a, b]), np.concatenate([b, a])
        offset = np.concatenate([half, -half])
        distance = np.concatenate([half_distance, half_distance])
    if max_neighbours is not None and i.size:
        order = np.lexsort((distance, i))  # by boid, nearest first
        ii = i[order]
        rank = np.arange(ii.size) - np.searchsorted(ii, ii)
        order = order[rank < max_neighbours]
        i, j, offset, distance = i[order], j[order], offset[order], distance[order]
    return Neighbours._trusted(i, j, offset, distance, n)


def _candidate_pairs(
    p: np.ndarray, radius: float, method: str | PairSearch
) -> tuple[np.ndarray, np.ndarray]:
    """Pairs a < b of points within ``radius``, after the :data:`MAX_PAIRS` guard."""
    n = p.shape[0]
    tree = None
    if n * (n - 1) / 2 > MAX_PAIRS and _pair_bound(p, radius) > MAX_PAIRS:
        tree = cKDTree(p, balanced_tree=False, compact_nodes=False)
        pairs = (int(tree.count_neighbors(tree, radius)) - n) // 2
        if pairs > MAX_PAIRS:
            raise ValueError(
                f"`radius` {radius:g} is large for these {n:,} boids: {pairs:,} neighbour "
                f"pairs, above the limit {MAX_PAIRS:,} (lower the radius or raise "
                "sandbox.flocking.neighbours.MAX_PAIRS)"
            )
    if callable(method):
        return _checked_pairs(method(p, radius), n)
    if method != "kdtree":
        return _brute_pairs(p, radius)
    if tree is None:
        # the sliding-midpoint tree without node compaction: it builds faster than the
        # default median tree and answers as fast (benchmarks/bench_boids.py, design notes)
        tree = cKDTree(p, balanced_tree=False, compact_nodes=False)
    found = tree.query_pairs(radius, output_type="ndarray")
    return found[:, 0], found[:, 1]


def _checked_pairs(pairs: object, n: int) -> tuple[np.ndarray, np.ndarray]:
    """A pair search's answer as two index arrays a < b in [0, n) (raises ValueError)."""
    try:
        a, b = (np.asarray(x) for x in pairs)  # type: ignore[attr-defined]
    except (TypeError, ValueError):
        raise ValueError(
            f"`method` must return two index arrays (a, b); got {type(pairs).__name__}"
        ) from None
    if (
        a.shape != b.shape
        or a.ndim != 1
        or not np.issubdtype(a.dtype, np.integer)
        or not np.issubdtype(b.dtype, np.integer)
    ):
        raise ValueError(
            "`method` must return two integer arrays of one shape (m,); "
            f"got {a.dtype} {a.shape} and {b.dtype} {b.shape}"
        )
    if a.size and (a.min() < 0 or b.max() >= n or np.any(a >= b)):
        raise ValueError(f"`method` must return pairs a < b of indices in [0, {n}); got others")
    return a.astype(np.intp, copy=False), b.astype(np.intp, copy=False)


def _in_view(
    a: np.ndarray,
    b: np.ndarray,
    half: np.ndarray,
    half_distance: np.ndarray,
    v: np.ndarray,
    fov: float,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The directed pairs (i, j, offset, distance) of the pairs a < b that see each other.

    ``half`` is p_b - p_a; i sees j when the angle between v_i and p_j - p_i is at most
    fov / 2, and a boid at rest has no heading and sees all round.
    """
    unit = unit_rows(v)
    at_rest = row_norms(unit) < 0.5
    limit = np.cos(np.radians(fov / 2)) * half_distance - EPS
    a_sees_b = np.einsum("mi,mi->m", np.take(unit, a, axis=0), half) >= limit
    b_sees_a = -np.einsum("mi,mi->m", np.take(unit, b, axis=0), half) >= limit
    if at_rest.any():
        a_sees_b |= np.take(at_rest, a)
        b_sees_a |= np.take(at_rest, b)
    i = np.concatenate([np.compress(a_sees_b, a), np.compress(b_sees_a, b)])
    j = np.concatenate([np.compress(a_sees_b, b), np.compress(b_sees_a, a)])
    offset = np.concatenate(
        [np.compress(a_sees_b, half, axis=0), -np.compress(b_sees_a, half, axis=0)]
    )
    distance = np.concatenate(
        [np.compress(a_sees_b, half_distance), np.compress(b_sees_a, half_distance)]
    )
    return i, j, offset, distance


def nearest_neighbour_distances(p: npt.ArrayLike) -> np.ndarray:
    """Distance from each boid to its nearest flock mate, shape (n,) (k-d tree query).

    Boids that share a position are at distance 0 from each other. Many copies of one
    point would make a k-d tree leaf that cannot be split, in which every query scans all
    the copies (n² work); so when copies are frequent, they are set to 0 first and the tree
    is built over the distinct positions.

    Examples
    --------
    >>> nearest_neighbour_distances([[0, 0, 0], [1, 0, 0], [3, 0, 0]]).tolist()
    [1.0, 1.0, 2.0]
    """
    p = check_points("p", p)
    n = p.shape[0]
    if n < 2:
        raise ValueError(f"`p` must hold at least 2 boids; got {n}")
    if _most_copies(p) <= 32:
        d, _ = cKDTree(p).query(p, k=2)
        return d[:, 1]
    q = p + 0.0  # -0.0 and 0.0 are one point
    order = np.lexsort((q[:, 2], q[:, 1], q[:, 0]))
    ranked = q[order]
    new = np.ones(n, bool)
    new[1:] = np.any(ranked[1:] != ranked[:-1], axis=1)  # first row of each position
    group = np.cumsum(new) - 1
    copies = np.bincount(group)
    distinct = ranked[new]
    near = np.zeros(distinct.shape[0])
    if distinct.shape[0] > 1:
        d, _ = cKDTree(distinct).query(distinct, k=2)
        near = np.where(copies > 1, 0.0, d[:, 1])
    out = np.empty(n)
    out[order] = near[group]
    return out


def _most_copies(p: np.ndarray) -> int:
    """An upper bound on how many rows of p (n, 3) are equal (their bits, hashed)."""
    bits = np.ascontiguousarray(p + 0.0).view(np.uint64)  # + 0.0 turns -0.0 into 0.0
    h = bits[:, 0] * np.uint64(0x9E3779B97F4A7C15)
    h ^= bits[:, 1] * np.uint64(0xC2B2AE3D27D4EB4F)
    h ^= bits[:, 2] * np.uint64(0x165667B19E3779F9)
    size = int(p.shape[0]).bit_length() + 1
    return int(np.bincount((h >> np.uint64(64 - size)).astype(np.intp)).max())
