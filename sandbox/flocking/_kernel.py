"""The flock's per-step math, unchecked: urges, negotiation, clamps and the geometry they use.

A :class:`~sandbox.flocking.flock.Flock` checks its state and its parameters once, when they
are set; each step then runs these functions on arrays it knows to be valid, without checking
them again. Every function here is the body of a public entry of the package, which checks its
arguments, documents the formula and calls it:

=======================  ==================================================================
here                     public entry
=======================  ==================================================================
``clamp_norm`` ...       :mod:`sandbox.flocking.allocation` (``clamp_norm``, ``clamp_speed``,
                         ``allocation_fractions``, ``allocate_acceleration``, ``average_urges``)
``separation`` ...       :mod:`sandbox.flocking.urges` (``separation_velocity`` ...)
``pair_sum``             :meth:`sandbox.flocking.neighbours.Neighbours.sum`
=======================  ==================================================================

The geometry of obstacles and paths they need is in :mod:`sandbox.flocking._geometry`.

so each piece of math has one copy, and the tests hold the step to the public functions.

The only difference a caller sees is the norm. The public entries serve any finite magnitude,
taking norms with every row scaled by its largest component first
(:func:`sandbox.vectors.row_norms_scaled`). A flock's coordinates and parameters lie within
±1e100, where the plain sum of squares (:func:`sandbox.vectors.row_norms`, the default here)
is as accurate and several times faster.

Conventions: positions ``p`` and velocities ``v`` of shape (n, 3); requests (u, n, 3), the most
important urge first; objects (neighbours, obstacles, goals) are read through their public,
already checked fields only.

Taught in: chapters/14_flocking.ipynb
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING

import numpy as np

from ..vectors import EPS, row_norms, unit_rows
from ._geometry import plane_distance, point_on_path, project_on_path, sphere_distance
from .environment import LeaderGoal, MigrationGoal, PathGoal, PlaneObstacle, SphereObstacle

if TYPE_CHECKING:  # for the annotations only: neighbours imports this module
    from .neighbours import Neighbours

__all__ = [
    "alignment",
    "allocate_acceleration",
    "allocation_fractions",
    "average_urges",
    "avoidance",
    "clamp_norm",
    "clamp_speed",
    "cohesion",
    "external",
    "leader",
    "migration",
    "pair_sum",
    "path",
    "separation",
    "wander",
]

NormOf = Callable[[np.ndarray], np.ndarray]


# --------------------------------------------------------------------------- clamps, allocation


def clamp_norm(
    x: np.ndarray, max_norm: float | np.ndarray, norm_of: NormOf = row_norms
) -> np.ndarray:
    """Rows of x longer than ``max_norm`` scaled down to it (see ``allocation.clamp_norm``)."""
    norm = norm_of(x)
    scale = np.minimum(1.0, np.divide(max_norm, norm, out=np.ones_like(norm), where=norm > EPS))
    return x * scale[..., None]


def clamp_speed(
    v: np.ndarray, min_speed: float, max_speed: float, norm_of: NormOf = row_norms
) -> np.ndarray:
    """Velocities rescaled into [min_speed, max_speed]; zero rows stay zero."""
    speed = norm_of(v)
    target = np.clip(speed, min_speed, max_speed)
    scale = np.divide(target, speed, out=np.zeros_like(speed), where=speed > EPS)
    return v * scale[..., None]


def allocation_fractions(m: np.ndarray, budget: np.ndarray | float) -> np.ndarray:
    """Share of its request (magnitudes m, (u, ...)) each urge gets from ``budget``, in order."""
    # Exclusive prefix sums, added up rather than subtracted from the inclusive ones: a tiny
    # request after a large one would otherwise vanish (1.0 + 1e-60 - 1.0 == 0), and the next
    # urge would be served from a budget the first had already taken.
    before = np.zeros_like(m)
    np.cumsum(m[:-1], axis=0, out=before[1:])
    remaining = np.maximum(budget - before, 0.0)
    partly = (m > 0) & (remaining < m)  # remaining / m < 1 here: no overflow
    fractions = np.divide(remaining, m, out=np.ones_like(m), where=partly)
    return np.where(m > 0, fractions, (remaining > 0).astype(float))


def allocate_acceleration(
    r: np.ndarray, budget: np.ndarray | float, norm_of: NormOf = row_norms
) -> np.ndarray:
    """Requests r (u, n, 3) served in priority order from ``budget``: the allocated (n, 3)."""
    f = allocation_fractions(norm_of(r), budget)
    return np.einsum("un,uni->ni", f, r)


def average_urges(r: np.ndarray, w: np.ndarray) -> np.ndarray:
    """Weighted mean of requests r (u, n, 3) with weights w (u,), positive sum."""
    share = w / w.max()  # shares of one: no overflow in the sum
    return np.einsum("u,uni->ni", share / share.sum(), r)


# --------------------------------------------------------------------------- geometry


def pair_sum(nb: Neighbours, values: np.ndarray) -> np.ndarray:
    """Per-pair values (m,) or (m, c) summed over each boid's neighbours: (n,) or (n, c)."""
    if values.ndim == 1:
        return np.bincount(nb.i, weights=values, minlength=nb.n)
    return np.stack(
        [np.bincount(nb.i, weights=values[:, c], minlength=nb.n) for c in range(values.shape[1])],
        axis=-1,
    )


# --------------------------------------------------------------------------- urges


def separation(v: np.ndarray, nb: Neighbours, rs: float, speed: float) -> np.ndarray:
    """v plus a push of ``speed (1 - d / rs)`` away from every mate closer than rs."""
    d = nb.distance
    w = np.divide(np.clip(1.0 - d / rs, 0.0, None), d, out=np.zeros_like(d), where=d > EPS)
    push = -pair_sum(nb, nb.offset * w[:, None])
    return v + speed * push


def alignment(v: np.ndarray, nb: Neighbours) -> np.ndarray:
    """The mean velocity of each boid's neighbours; its own where it sees nobody."""
    count = nb.count()
    total = pair_sum(nb, np.take(v, nb.j, axis=0))
    seen = count > 0
    out = v.copy()
    out[seen] = total[seen] / count[seen, None]
    return out


def cohesion(v: np.ndarray, nb: Neighbours, r: float, speed: float) -> np.ndarray:
    """``speed`` times the offset to the neighbours' centroid over r; v where it sees nobody."""
    count = nb.count()
    seen = count > 0
    mean_offset = pair_sum(nb, nb.offset)
    out = v.copy()
    out[seen] = speed * mean_offset[seen] / (count[seen, None] * r)
    return out


def avoidance(
    p: np.ndarray,
    v: np.ndarray,
    obstacles: Sequence[SphereObstacle | PlaneObstacle],
    D: float,
    k: float,
    tau: float,
) -> np.ndarray:
    """v + τ Σ k (1/d - 1/D) n over the obstacles closer than D (d clipped at D/1000)."""
    accel = np.zeros_like(p)
    for ob in obstacles:
        if isinstance(ob, SphereObstacle):
            d, normal = sphere_distance(ob.center, ob.radius, p)
        else:
            d, normal = plane_distance(ob.point, ob.normal, p)
        near = d < D
        if near.any():
            dn = np.maximum(d[near], D * 1e-3)
            accel[near] += (k * (1.0 / dn - 1.0 / D))[:, None] * normal[near]
    return v + tau * accel


def path(p: np.ndarray, goal: PathGoal, speed: float) -> np.ndarray:
    """Towards the point ``goal.lookahead`` along the path past the nearest one, at ``speed``."""
    s = project_on_path(goal.points, goal.arc_lengths, p) + goal.lookahead
    target = point_on_path(goal.points, goal.arc_lengths, goal.closed, s)
    to_target = target - p
    gap = row_norms(to_target)
    if goal.closed:
        scale = np.full_like(gap, speed)
    else:
        scale = speed * np.minimum(1.0, gap / goal.lookahead)
    return unit_rows(to_target) * scale[:, None]


def leader(
    p: np.ndarray, v: np.ndarray, goal: LeaderGoal, max_speed: float, tau: float
) -> np.ndarray:
    """The leader's velocity plus closing the gap to its slot over τ, clamped to max_speed."""
    vl = v[goal.index]
    slot = p[goal.index] - goal.distance * unit_rows(vl)
    out = clamp_norm(vl + (slot - p) / tau, max_speed)
    out[goal.index] = vl
    return out


def migration(v: np.ndarray, goal: MigrationGoal, speed: float) -> np.ndarray:
    """``speed`` (or the goal's own) along the goal's direction; v where the direction is zero."""
    d = np.broadcast_to(goal.direction, v.shape)
    speed = goal.speed if goal.speed is not None else speed
    out = d * speed
    idle = ~d.any(axis=1)
    out[idle] = v[idle]
    return out


def wander(v: np.ndarray, rng: np.random.Generator, speed: float) -> np.ndarray:
    """v plus ``speed`` times a random unit vector per boid."""
    return v + speed * unit_rows(rng.standard_normal(v.shape))


def external(v: np.ndarray, g: np.ndarray, w: np.ndarray, k: float) -> np.ndarray:
    """g + k (w - v): gravity and linear drag towards the wind, k = drag / mass."""
    return np.broadcast_to(g, v.shape) + k * (w - v)
