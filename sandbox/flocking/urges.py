"""The urges of a boid: each proposes a desired velocity for every boid (§17.7).

Two families. Force-like urges apply Newton's law over a response time τ and propose
``v + τ F/m``: separation (away from mates that crowd in), obstacle avoidance (repulsive
fields of limited extent round the obstacles of :mod:`sandbox.flocking.environment`), wander
(a random nudge). Target-like urges name the velocity outright: alignment (the visible
mates' mean velocity), cohesion (towards their centroid), and the goals: following a path,
following a leader, migrating. External forces (gravity, wind drag) are physics, not
choices: :func:`external_acceleration` gives their acceleration, which acts outside the
budget of :mod:`sandbox.flocking.allocation`.

Each function is pure: arrays and a :class:`~sandbox.flocking.neighbours.Neighbours` in, a new
(n, 3) array of desired velocities out; :class:`sandbox.flocking.flock.Flock` turns them into
requests ``w (v_desired - v) / τ`` and negotiates them. Each checks its arguments and runs
its formula from :mod:`sandbox.flocking._kernel`, the code a flock's step runs on its own
checked state.

Conventions: positions ``p`` and velocities ``v`` of shape (n, 3), y up, seconds; a boid
with nothing to respond to keeps its own velocity (no request). Coordinates and parameters
are finite, of magnitude at most 1e100 (positive ones at least 1e-100); the neighbours must
be those of the same flock (``neighbours.n == len(v)``).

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

from ..checks import check_rng
from ..vectors import bounded_positive, check_points, check_vec3
from . import _kernel
from .environment import (
    LeaderGoal,
    MigrationGoal,
    PathGoal,
    PlaneObstacle,
    SphereObstacle,
    check_obstacles,
)
from .neighbours import Neighbours, check_neighbours

__all__ = [
    "alignment_velocity",
    "avoidance_velocity",
    "cohesion_velocity",
    "external_acceleration",
    "external_velocity",
    "leader_velocity",
    "migration_velocity",
    "path_velocity",
    "separation_velocity",
    "wander_velocity",
]


def _state(p: npt.ArrayLike, v: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """Checked positions and velocities, both (n, 3)."""
    v = check_points("v", v)
    return check_points("p", p, v.shape[0]), v


def _check_kind(name: str, value: object, kind: type | tuple[type, ...]) -> None:
    if not isinstance(value, kind):
        names = " or ".join(k.__name__ for k in (kind if isinstance(kind, tuple) else (kind,)))
        raise ValueError(f"`{name}` must be a {names}; got {type(value).__name__}")


def separation_velocity(
    p: npt.ArrayLike,
    v: npt.ArrayLike,
    neighbours: Neighbours,
    separation_radius: float,
    speed: float,
) -> np.ndarray:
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
        Of this flock (n boids); the offsets p_j - p come from it.
    separation_radius : float, > 0
    speed : float, >= 0

    Returns
    -------
    ndarray, shape (n, 3)

    Examples
    --------
    >>> from sandbox.flocking import find_neighbours
    >>> p = [[0.0, 0, 0], [0.5, 0, 0]]
    >>> v = np.zeros((2, 3))
    >>> separation_velocity(p, v, find_neighbours(p, 2.0), 1.0, 2.0).tolist()
    [[-1.0, 0.0, 0.0], [1.0, 0.0, 0.0]]
    """
    _, v = _state(p, v)
    return _kernel.separation(
        v,
        check_neighbours("neighbours", neighbours, v.shape[0]),
        bounded_positive("separation_radius", separation_radius),
        bounded_positive("speed", speed, strict=False),
    )


def alignment_velocity(v: npt.ArrayLike, neighbours: Neighbours) -> np.ndarray:
    """Desired velocities: the mean velocity of each boid's visible neighbours.

    Boids that see nobody keep their own velocity.

    Parameters
    ----------
    v : array-like, shape (n, 3)
    neighbours : Neighbours
        Of this flock (n boids).

    Returns
    -------
    ndarray, shape (n, 3)

    Examples
    --------
    >>> from sandbox.flocking import find_neighbours
    >>> p = [[0.0, 0, 0], [1.0, 0, 0], [9.0, 0, 0]]
    >>> v = [[1.0, 0, 0], [0, 1.0, 0], [0, 0, 1.0]]
    >>> alignment_velocity(v, find_neighbours(p, 2.0)).tolist()
    [[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]
    """
    v = check_points("v", v)
    return _kernel.alignment(v, check_neighbours("neighbours", neighbours, v.shape[0]))


def cohesion_velocity(
    p: npt.ArrayLike, v: npt.ArrayLike, neighbours: Neighbours, radius: float, speed: float
) -> np.ndarray:
    """Desired velocities towards the centroid of each boid's visible neighbours.

    .. math::

        \\mathbf v_{coh} = c\\, \\frac{\\bar{\\mathbf p} - \\mathbf p}{r}

    with c = ``speed`` and r the perception radius, so the desired speed grows from 0 at the
    centroid to at most c. Boids that see nobody keep their own velocity.

    Parameters
    ----------
    p, v : array-like, shape (n, 3)
    neighbours : Neighbours
        Of this flock (n boids); the offsets to the mates come from it.
    radius : float, > 0
    speed : float, >= 0

    Returns
    -------
    ndarray, shape (n, 3)

    Examples
    --------
    >>> from sandbox.flocking import find_neighbours
    >>> p = [[0.0, 0, 0], [1.0, 0, 0]]
    >>> cohesion_velocity(p, np.zeros((2, 3)), find_neighbours(p, 2.0), 2.0, 3.0).tolist()
    [[1.5, 0.0, 0.0], [-1.5, 0.0, 0.0]]
    """
    _, v = _state(p, v)
    return _kernel.cohesion(
        v,
        check_neighbours("neighbours", neighbours, v.shape[0]),
        bounded_positive("radius", radius),
        bounded_positive("speed", speed, strict=False),
    )


def avoidance_velocity(
    p: npt.ArrayLike,
    v: npt.ArrayLike,
    obstacles: Sequence[SphereObstacle | PlaneObstacle],
    distance: float,
    strength: float,
    response_time: float,
) -> np.ndarray:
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

    Examples
    --------
    >>> wall = PlaneObstacle((0, 0, 0), (0, 1, 0))
    >>> avoidance_velocity([[0.0, 0.5, 0]], [[1.0, 0, 0]], [wall], 1.0, 2.0, 0.5).tolist()
    [[1.0, 1.0, 0.0]]
    """
    p, v = _state(p, v)
    return _kernel.avoidance(
        p,
        v,
        check_obstacles("obstacles", obstacles),
        bounded_positive("distance", distance),
        bounded_positive("strength", strength),
        bounded_positive("response_time", response_time),
    )


def path_velocity(p: npt.ArrayLike, v: npt.ArrayLike, path: PathGoal, speed: float) -> np.ndarray:
    """Desired velocities that follow a path: seek the point ``lookahead`` past the nearest one.

    On an open path the target stops at the end and the desired speed falls off within one
    lookahead of it (arrival). Returns shape (n, 3).

    Examples
    --------
    >>> path = PathGoal([[0, 0, 0], [10, 0, 0]], lookahead=2.0)
    >>> path_velocity([[1.0, 1.0, 0]], [[0.0, 0, 0]], path, 3.0).round(3).tolist()
    [[2.683, -1.342, 0.0]]
    """
    p, v = _state(p, v)
    _check_kind("path", path, PathGoal)
    return _kernel.path(p, path, bounded_positive("speed", speed, strict=False))


def leader_velocity(
    p: npt.ArrayLike, v: npt.ArrayLike, leader: LeaderGoal, max_speed: float, response_time: float
) -> np.ndarray:
    """Desired velocities that follow a leader: its velocity plus closing the gap to a slot.

    .. math::

        \\mathbf v_{lead} = \\mathbf v_L + \\frac{\\mathbf p_L - \\ell\\,\\hat{\\mathbf v}_L
        - \\mathbf p}{\\tau}, \\text{ clamped to max\\_speed}

    with ℓ = ``leader.distance``. The leader itself keeps its velocity. Returns (n, 3).

    Examples
    --------
    >>> p, v = [[0.0, 0, 0], [-3.0, 0, 0]], [[1.0, 0, 0], [1.0, 0, 0]]
    >>> leader_velocity(p, v, LeaderGoal(0, distance=1.0), 4.0, 1.0).tolist()
    [[1.0, 0.0, 0.0], [3.0, 0.0, 0.0]]
    """
    p, v = _state(p, v)
    _check_kind("leader", leader, LeaderGoal)
    n = p.shape[0]
    if leader.index >= n:
        raise ValueError(f"`leader.index` must be below the flock size {n}; got {leader.index}")
    return _kernel.leader(
        p,
        v,
        leader,
        bounded_positive("max_speed", max_speed),
        bounded_positive("response_time", response_time),
    )


def migration_velocity(v: npt.ArrayLike, migration: MigrationGoal, speed: float) -> np.ndarray:
    """Desired velocities of a migratory urge: ``speed`` along the goal's direction.

    ``migration.speed``, when set, overrides ``speed``. Boids whose direction row is zero
    keep their velocity. Returns (n, 3).

    Examples
    --------
    >>> migration_velocity([[1.0, 0, 0]], MigrationGoal((0, 2.0, 0)), 3.0).tolist()
    [[0.0, 3.0, 0.0]]
    """
    v = check_points("v", v)
    _check_kind("migration", migration, MigrationGoal)
    if migration.direction.ndim == 2 and migration.direction.shape[0] != v.shape[0]:
        raise ValueError(
            f"`migration.direction` must have shape (3,) or ({v.shape[0]}, 3); "
            f"got {migration.direction.shape}"
        )
    return _kernel.migration(v, migration, bounded_positive("speed", speed, strict=False))


def wander_velocity(v: npt.ArrayLike, rng: np.random.Generator | int, speed: float) -> np.ndarray:
    """Desired velocities with a random nudge: v + ``speed`` times a uniform random unit vector.

    ``rng`` is a numpy Generator (drawn from) or a non-negative integer seed.

    Examples
    --------
    >>> out = wander_velocity(np.zeros((4, 3)), 0, 2.0)
    >>> np.allclose(np.linalg.norm(out, axis=1), 2.0)
    True
    """
    v = check_points("v", v)
    return _kernel.wander(v, check_rng("rng", rng), bounded_positive("speed", speed, strict=False))


def external_acceleration(
    v: npt.ArrayLike,
    gravity: npt.ArrayLike = (0.0, 0.0, 0.0),
    wind: npt.ArrayLike = (0.0, 0.0, 0.0),
    drag: float = 0.0,
    mass: float = 1.0,
) -> np.ndarray:
    """Acceleration of external forces by Newton's law: g + drag (wind - v) / m; (n, 3).

    Examples
    --------
    >>> external_acceleration([[1.0, 0, 0]], gravity=(0, -10, 0), drag=2.0, mass=2.0).tolist()
    [[-1.0, -10.0, 0.0]]
    """
    v = check_points("v", v)
    g, w = check_vec3("gravity", gravity), check_vec3("wind", wind)
    k = bounded_positive("drag", drag, strict=False) / bounded_positive("mass", mass)
    return _kernel.external(v, g, w, k)


def external_velocity(
    v: npt.ArrayLike,
    dt: float,
    gravity: npt.ArrayLike = (0.0, 0.0, 0.0),
    wind: npt.ArrayLike = (0.0, 0.0, 0.0),
    drag: float = 0.0,
    mass: float = 1.0,
) -> np.ndarray:
    """The textbook's physics velocity v_new = v_old + F Δt / m (§17.7); shape (n, 3).

    Examples
    --------
    >>> external_velocity([[1.0, 0.0, 0.0]], 0.5, gravity=(0, -10, 0)).tolist()
    [[1.0, -5.0, 0.0]]
    """
    v = check_points("v", v)
    return v + bounded_positive("dt", dt) * external_acceleration(v, gravity, wind, drag, mass)
