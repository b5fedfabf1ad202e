"""The urges of a boid: each proposes a desired velocity for every boid (§17.7).

Two families. Force-like urges apply Newton's law over a response time τ and propose
``v + τ F/m``: separation (away from mates that crowd in), obstacle avoidance (repulsive
fields of limited extent round the obstacles of :mod:`sandbox.flock_environment`), wander
(a random nudge). Target-like urges name the velocity outright: alignment (the visible
mates' mean velocity), cohesion (towards their centroid), and the goals: following a path,
following a leader, migrating. External forces (gravity, wind drag) are physics, not
choices: :func:`external_acceleration` gives their acceleration, which acts outside the
budget of :mod:`sandbox.acceleration_allocation`.

Each function is pure: arrays and a :class:`~sandbox.neighbour_search.Neighbours` in, a new
(n, 3) array of desired velocities out; :class:`sandbox.boids.Flock` turns them into
requests ``w (v_desired - v) / τ`` and negotiates them.

Conventions: positions ``p`` and velocities ``v`` of shape (n, 3), y up, seconds; a boid
with nothing to respond to keeps its own velocity (no request).

References
----------
Reynolds, C. W. (1987). Flocks, herds and schools: a distributed behavioral model.
SIGGRAPH '87, Computer Graphics 21(4), 25-34 (separation, alignment, cohesion).
Reynolds, C. W. (1999). Steering behaviors for autonomous characters. Game Developers
Conference (obstacle avoidance, path and leader following, wander).

Taught in: chapters/14_flocking.ipynb
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

from ._validation import check_positive
from ._vectors import _EPS, _check_dt, _check_rng, _norm, _points, _unit_rows, _vec3
from .acceleration_allocation import clamp_norm
from .flock_environment import LeaderGoal, MigrationGoal, PathGoal, PlaneObstacle, SphereObstacle
from .neighbour_search import Neighbours

__all__ = [
    "alignment_velocity", "avoidance_velocity", "cohesion_velocity", "external_acceleration",
    "external_velocity", "leader_velocity", "migration_velocity", "path_velocity",
    "separation_velocity", "wander_velocity",
]


def separation_velocity(p: npt.ArrayLike, v: npt.ArrayLike, neighbours: Neighbours,
                        separation_radius: float, speed: float) -> np.ndarray:
    """Desired velocities that move each boid away from mates crowding it.

    .. math::

        \\mathbf v_{sep} = \\mathbf v + c \\sum_{d_j < r_s} \\Big(1 - \\frac{d_j}{r_s}\\Big)
        \\frac{\\mathbf p - \\mathbf p_j}{d_j}

    with c = ``speed``: a unit push from each mate closer than r_s, fading linearly to zero
    at r_s. Boids with no mate that close keep v (no request).

    Parameters
    ----------
    p, v : array-like, shape (n, 3)
    neighbours : Neighbours
    separation_radius : float, > 0
    speed : float, >= 0

    Returns
    -------
    ndarray, shape (n, 3)
    """
    v = _points("v", v)
    rs = check_positive("separation_radius", separation_radius)
    d = neighbours.distance
    w = np.divide(np.clip(1.0 - d / rs, 0.0, None), d, out=np.zeros_like(d), where=d > _EPS)
    push = -neighbours.sum(neighbours.offset * w[:, None])
    return v + check_positive("speed", speed, strict=False) * push


def alignment_velocity(v: npt.ArrayLike, neighbours: Neighbours) -> np.ndarray:
    """Desired velocities: the mean velocity of each boid's visible neighbours.

    Boids that see nobody keep their own velocity.

    Parameters
    ----------
    v : array-like, shape (n, 3)
    neighbours : Neighbours

    Returns
    -------
    ndarray, shape (n, 3)
    """
    v = _points("v", v)
    count = neighbours.count()
    total = neighbours.sum(np.take(v, neighbours.j, axis=0))
    seen = count > 0
    out = v.copy()
    out[seen] = total[seen] / count[seen, None]
    return out


def cohesion_velocity(p: npt.ArrayLike, v: npt.ArrayLike, neighbours: Neighbours,
                      radius: float, speed: float) -> np.ndarray:
    """Desired velocities towards the centroid of each boid's visible neighbours.

    .. math::

        \\mathbf v_{coh} = c\\, \\frac{\\bar{\\mathbf p} - \\mathbf p}{r}

    with c = ``speed`` and r the perception radius, so the desired speed grows from 0 at the
    centroid to at most c. Boids that see nobody keep their own velocity.

    Returns
    -------
    ndarray, shape (n, 3)
    """
    v = _points("v", v)
    r = check_positive("radius", radius)
    count = neighbours.count()
    seen = count > 0
    mean_offset = neighbours.sum(neighbours.offset)
    out = v.copy()
    out[seen] = check_positive("speed", speed, strict=False) * mean_offset[seen] / \
        (count[seen, None] * r)
    return out


def avoidance_velocity(p: npt.ArrayLike, v: npt.ArrayLike,
                       obstacles: Sequence[SphereObstacle | PlaneObstacle],
                       distance: float, strength: float, response_time: float) -> np.ndarray:
    """Desired velocities from limited-extent repulsive fields round the obstacles.

    Each obstacle pushes along its outward normal with

    .. math::

        \\mathbf a = k \\Big(\\frac{1}{d} - \\frac{1}{D}\\Big) \\mathbf n, \\quad 0 < d < D,

    (zero beyond D, and d clipped to D/1000 at or inside the surface), and the urge proposes
    Newton's update over the response time, ``v + τ Σ a``. The 1/d growth makes the request
    exceed any budget close to the surface, so a boid that can brake within D stays out.

    Parameters
    ----------
    p, v : array-like, shape (n, 3)
    obstacles : sequence of SphereObstacle or PlaneObstacle
    distance : float
        D, the field's extent beyond the surface.
    strength : float
        k (acceleration times length).
    response_time : float
        τ (s).

    Returns
    -------
    ndarray, shape (n, 3)
    """
    p, v = _points("p", p), _points("v", v)
    D = check_positive("distance", distance)
    k = check_positive("strength", strength)
    tau = check_positive("response_time", response_time)
    accel = np.zeros_like(p)
    for ob in obstacles:
        d, normal = ob.signed_distance(p)
        near = d < D
        if near.any():
            dn = np.maximum(d[near], D * 1e-3)
            accel[near] += (k * (1.0 / dn - 1.0 / D))[:, None] * normal[near]
    return v + tau * accel


def path_velocity(p: npt.ArrayLike, v: npt.ArrayLike, path: PathGoal, speed: float) -> np.ndarray:
    """Desired velocities that follow a path: seek the point ``lookahead`` past the nearest one.

    On an open path the target stops at the end and the desired speed falls off within one
    lookahead of it (arrival). Returns shape (n, 3).
    """
    p = _points("p", p)
    speed = check_positive("speed", speed, strict=False)
    s = path.project(p) + path.lookahead
    target = path.point_at(s)
    to_target = target - p
    gap = _norm(to_target)
    if path.closed:
        scale = np.full_like(gap, speed)
    else:
        scale = speed * np.minimum(1.0, gap / path.lookahead)
    return _unit_rows(to_target) * scale[:, None]


def leader_velocity(p: npt.ArrayLike, v: npt.ArrayLike, leader: LeaderGoal, max_speed: float,
                    response_time: float) -> np.ndarray:
    """Desired velocities that follow a leader: its velocity plus closing the gap to a slot.

    .. math::

        \\mathbf v_{lead} = \\mathbf v_L + \\frac{\\mathbf p_L - \\ell\\,\\hat{\\mathbf v}_L
        - \\mathbf p}{\\tau}, \\text{ clamped to max\\_speed}

    with ℓ = ``leader.distance``. The leader itself keeps its velocity. Returns (n, 3).
    """
    p, v = _points("p", p), _points("v", v)
    n = p.shape[0]
    if leader.index >= n:
        raise ValueError(f"`leader.index` must be below the flock size {n}; got {leader.index}")
    tau = check_positive("response_time", response_time)
    vl = v[leader.index]
    slot = p[leader.index] - leader.distance * _unit_rows(vl)
    out = clamp_norm(vl + (slot - p) / tau, check_positive("max_speed", max_speed))
    out[leader.index] = vl
    return out


def migration_velocity(v: npt.ArrayLike, migration: MigrationGoal, speed: float) -> np.ndarray:
    """Desired velocities of a migratory urge: ``speed`` along the goal's direction.

    Boids whose direction row is zero keep their velocity. Returns (n, 3).
    """
    v = _points("v", v)
    d = np.broadcast_to(migration.direction, v.shape)
    if migration.direction.ndim == 2 and migration.direction.shape[0] != v.shape[0]:
        raise ValueError(f"`migration.direction` must have shape (3,) or ({v.shape[0]}, 3); "
                         f"got {migration.direction.shape}")
    speed = migration.speed if migration.speed is not None else speed
    out = d * speed
    idle = ~d.any(axis=1)
    out[idle] = v[idle]
    return out


def wander_velocity(v: npt.ArrayLike, rng: np.random.Generator, speed: float) -> np.ndarray:
    """Desired velocities with a random nudge: v + ``speed`` times a uniform random unit vector."""
    v = _points("v", v)
    rng = _check_rng(rng)
    return v + check_positive("speed", speed, strict=False) * _unit_rows(
        rng.standard_normal(v.shape))


def external_acceleration(v: npt.ArrayLike, gravity: npt.ArrayLike = (0.0, 0.0, 0.0),
                          wind: npt.ArrayLike = (0.0, 0.0, 0.0), drag: float = 0.0,
                          mass: float = 1.0) -> np.ndarray:
    """Acceleration of external forces by Newton's law: g + drag (wind - v) / m; (n, 3)."""
    v = _points("v", v)
    g, w = _vec3("gravity", gravity), _vec3("wind", wind)
    k = check_positive("drag", drag, strict=False) / check_positive("mass", mass)
    return np.broadcast_to(g, v.shape) + k * (w - v)


def external_velocity(v: npt.ArrayLike, dt: float, gravity: npt.ArrayLike = (0.0, 0.0, 0.0),
                      wind: npt.ArrayLike = (0.0, 0.0, 0.0), drag: float = 0.0,
                      mass: float = 1.0) -> np.ndarray:
    """The textbook's physics velocity v_new = v_old + F Δt / m (§17.7); shape (n, 3).

    Examples
    --------
    >>> external_velocity([[1.0, 0.0, 0.0]], 0.5, gravity=(0, -10, 0)).tolist()
    [[1.0, -5.0, 0.0]]
    """
    v = _points("v", v)
    return v + _check_dt(dt) * external_acceleration(v, gravity, wind, drag, mass)
