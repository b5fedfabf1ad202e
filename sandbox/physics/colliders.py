"""Collision detection for cloth: close particle pairs by a uniform grid, and what it saves (§17.5).

Most of the forces on a cloth or a pile of rigid bodies come from collisions, and finding
them is a purely geometric problem that has to be solved at every step (§17.5). Tested
naively, n particles make n(n - 1)/2 self-collision pairs per step, and each of them meets
each collider once more. A uniform grid of cells of side r (the contact distance) only
pairs a particle with those in its own cell and the 26 around it, so the work follows the
number of particles that are actually near each other instead of n².

:func:`close_pairs` finds every pair closer than r with the grid; :func:`collision_tests`
counts the tests either way. The colliders themselves (a ground plane, a sphere) are
chapter 15's :class:`sandbox.particles.PlaneCollider` and
:class:`sandbox.particles.SphereCollider`; :class:`sandbox.physics.Cloth` takes them.

Conventions: positions (n, 3), any unit of length; pairs (i, j) with i < j, sorted.
Resource guard: :data:`MAX_CANDIDATE_PAIRS`.

Taught in: chapters/10_physics.ipynb
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ..particles.colliders import PlaneCollider, SphereCollider
from ..vectors import bounded_positive, check_points

__all__ = [
    "MAX_CANDIDATE_PAIRS",
    "CollisionTests",
    "check_colliders",
    "close_pairs",
    "collision_tests",
]

MAX_CANDIDATE_PAIRS = 50_000_000
"""Most candidate pairs one grid query examines (a contact distance as large as the cloth
makes every pair a candidate); raise it (``sandbox.physics.colliders.MAX_CANDIDATE_PAIRS =
...``) on purpose."""

# the cell itself and the 13 neighbouring cells that come after it in (x, y, z) order: each
# unordered pair of neighbouring cells is visited once
_FORWARD = np.array(
    [(a, b, c) for a in (-1, 0, 1) for b in (-1, 0, 1) for c in (-1, 0, 1) if (a, b, c) > (0, 0, 0)]
)


def check_colliders(
    colliders: Sequence[PlaneCollider | SphereCollider],
) -> tuple[PlaneCollider | SphereCollider, ...]:
    """``colliders`` as a tuple, if it is a sequence of planes and spheres; a ValueError otherwise.

    Examples
    --------
    >>> len(check_colliders([SphereCollider()]))
    1
    """
    if isinstance(colliders, (str, bytes)) or not isinstance(colliders, Sequence):
        raise ValueError(f"`colliders` must be a sequence; got {type(colliders).__name__}")
    for c in colliders:
        if not isinstance(c, (PlaneCollider, SphereCollider)):
            raise ValueError(
                f"`colliders` must hold PlaneCollider or SphereCollider; got {type(c).__name__}"
            )
    return tuple(colliders)


def _candidates(p: np.ndarray, radius: float) -> tuple[np.ndarray, np.ndarray]:
    """Indices (i, j) of every pair sharing a cell or lying in neighbouring cells of side r."""
    cells = np.floor(p / radius).astype(np.int64)
    cells -= cells.min(axis=0) - 1  # a border of empty cells: neighbours never wrap
    dims = cells.max(axis=0) + 2
    keys = (cells[:, 0] * dims[1] + cells[:, 1]) * dims[2] + cells[:, 2]
    order = np.argsort(keys, kind="stable")
    sorted_keys = keys[order]
    rank = np.empty_like(order)
    rank[order] = np.arange(order.size)
    firsts, counts = [], []
    # the own cell: the particles after this one in the sorted order
    end = np.searchsorted(sorted_keys, keys, side="right")
    firsts.append(rank + 1)
    counts.append(end - rank - 1)
    for offset in _FORWARD:
        shifted = keys + (offset[0] * dims[1] + offset[1]) * dims[2] + offset[2]
        first = np.searchsorted(sorted_keys, shifted, side="left")
        firsts.append(first)
        counts.append(np.searchsorted(sorted_keys, shifted, side="right") - first)
    first_all, count_all = np.concatenate(firsts), np.concatenate(counts)
    total = int(count_all.sum())
    if total > MAX_CANDIDATE_PAIRS:
        raise ValueError(
            f"`radius` = {radius:g} makes {total:,} candidate pairs, above the limit "
            f"{MAX_CANDIDATE_PAIRS:,} (take a smaller radius, or raise "
            "sandbox.physics.colliders.MAX_CANDIDATE_PAIRS on purpose)"
        )
    owner = np.tile(np.arange(p.shape[0]), len(firsts))
    i = np.repeat(owner, count_all)
    starts = np.repeat(first_all - np.cumsum(count_all) + count_all, count_all)
    j = order[starts + np.arange(total)]
    return i, j


def close_pairs(p: npt.ArrayLike, radius: float) -> np.ndarray:
    """Every pair of points closer than ``radius``, found with a uniform grid of cells of that side.

    A pair closer than r lies in one cell or in two neighbouring ones, so only those
    candidates are measured: the cell itself and 13 of its 26 neighbours per particle.

    Parameters
    ----------
    p : array-like, shape (n, 3)
        Positions.
    radius : float
        Contact distance r > 0; a pair counts when :math:`|p_i - p_j| < r`.

    Returns
    -------
    ndarray of int, shape (k, 2)
        Pairs (i, j), i < j, sorted by i then j.

    Raises
    ------
    ValueError
        Non-finite points, r <= 0, more than :data:`MAX_CANDIDATE_PAIRS` candidates.

    Examples
    --------
    >>> close_pairs([[0, 0, 0], [0.5, 0, 0], [3, 0, 0]], 1.0).tolist()
    [[0, 1]]
    """
    points = check_points("p", p)
    r = bounded_positive("radius", radius)
    i, j = _candidates(points, r)
    d = points[i] - points[j]
    near = np.einsum("ij,ij->i", d, d) < r * r
    pairs = np.sort(np.c_[i[near], j[near]], axis=1)
    return pairs[np.lexsort((pairs[:, 1], pairs[:, 0]))].astype(np.int64)


@dataclass(frozen=True)
class CollisionTests:
    """How many tests one collision pass makes, naively and with a uniform grid.

    Attributes
    ----------
    particles : int
        n.
    brute_force_pairs : int
        Self-collision pairs tested naively, n(n - 1)/2.
    grid_pairs : int
        Candidate pairs the grid measures (same cell or neighbouring cells).
    close_pairs : int
        Pairs closer than the contact distance (found by both).
    collider_tests : int
        Particle-collider tests, n per collider (a handful of colliders needs no grid).
    """

    particles: int
    brute_force_pairs: int
    grid_pairs: int
    close_pairs: int
    collider_tests: int


def collision_tests(
    p: npt.ArrayLike,
    radius: float,
    colliders: Sequence[PlaneCollider | SphereCollider] = (),
) -> CollisionTests:
    """Count the tests of one collision pass: every pair against the grid's candidates.

    Parameters
    ----------
    p : array-like, shape (n, 3)
        Positions (a cloth's ``positions``).
    radius : float
        Contact distance r > 0, also the grid's cell side.
    colliders : sequence of PlaneCollider or SphereCollider
        Each is tested against every particle.

    Returns
    -------
    CollisionTests

    Examples
    --------
    >>> counts = collision_tests([[0, 0, 0], [0.5, 0, 0], [3, 0, 0]], 1.0)
    >>> counts.brute_force_pairs, counts.grid_pairs, counts.close_pairs
    (3, 1, 1)
    """
    points = check_points("p", p)
    r = bounded_positive("radius", radius)
    n = points.shape[0]
    i, _ = _candidates(points, r)
    return CollisionTests(
        particles=n,
        brute_force_pairs=n * (n - 1) // 2,
        grid_pairs=int(i.size),
        close_pairs=int(close_pairs(points, r).shape[0]),
        collider_tests=n * len(check_colliders(colliders)),
    )
