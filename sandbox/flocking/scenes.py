"""Ready-made flocks: a random one, the obstacle course and the turn-back scene (§17.7).

Every scene takes ``rng`` first (a numpy Generator, or an integer seed: the same seed gives
the same flock) and returns a :class:`~sandbox.flocking.flock.Flock` at time 0, ready to
``step`` or ``run``. Sizes are checked against :data:`sandbox.flocking.flock.MAX_BOIDS`
before anything is drawn.

* :func:`random_flock`: boids uniform in a cube, flying roughly one way;
* :func:`obstacle_course`: a flock migrating east through spheres above the ground, the
  chapter's lab;
* :func:`turnback`: a leader turning back against its followers' migration, where plain
  averaging "moves nowhere" and allocation follows.

Conventions: y up, seconds, scene units; velocities in units per second.

References
----------
Reynolds, C. W. (1987). Flocks, herds and schools: a distributed behavioral model.
SIGGRAPH '87, Computer Graphics 21(4), 25-34.

Taught in: chapters/14_flocking.ipynb
"""

from __future__ import annotations

from typing import Any

import numpy as np
import numpy.typing as npt

from ..checks import check_choice, check_rng
from ..vectors import bounded_positive, check_unit, check_vec3
from .environment import LeaderGoal, MigrationGoal, PlaneObstacle, SphereObstacle
from .flock import COMBINERS, Flock, FlockParams, check_boids

__all__ = ["obstacle_course", "random_flock", "turnback"]


def random_flock(
    rng: np.random.Generator | int,
    n: int,
    params: FlockParams | None = None,
    center: npt.ArrayLike = (0.0, 0.0, 0.0),
    size: float = 5.0,
    heading: npt.ArrayLike = (1.0, 0.0, 0.0),
    jitter: float = 0.5,
    speed: float | None = None,
) -> Flock:
    """A flock of n boids uniform in a cube of edge ``size``, flying roughly along ``heading``.

    Velocities are ``speed`` (default: the cruise speed) along the unit heading plus Gaussian
    jitter of that relative size: v = speed (ĥ + jitter N(0, I)).

    Parameters
    ----------
    rng : numpy.random.Generator or int
    n : int, in [1, MAX_BOIDS]
    params : FlockParams, optional
        Default ``FlockParams()``.
    center : array-like, shape (3,)
        Centre of the cube.
    size : float, > 0
    heading : array-like, shape (3,), non-zero
    jitter : float, >= 0
    speed : float, > 0, optional

    Examples
    --------
    >>> flock = random_flock(0, 20, size=2.0, jitter=0.0)
    >>> len(flock), bool(np.all(np.abs(flock.positions) <= 1.0))
    (20, True)
    >>> np.unique(flock.velocities, axis=0).tolist()  # cruise speed 2 along +x
    [[2.0, 0.0, 0.0]]
    """
    n = check_boids("n", n)
    gen = check_rng("rng", rng)
    params = FlockParams() if params is None else params
    if not isinstance(params, FlockParams):
        raise ValueError(f"`params` must be None or a FlockParams; got {type(params).__name__}")
    c = check_vec3("center", center)
    size = bounded_positive("size", size)
    speed = params.cruise_speed if speed is None else bounded_positive("speed", speed)
    h = check_unit("heading", heading)
    jitter = bounded_positive("jitter", jitter, strict=False)
    p = c + gen.uniform(-size / 2, size / 2, (n, 3))
    v = speed * (h + jitter * gen.standard_normal((n, 3)))
    return Flock(p, v, params, gen)


def obstacle_course(
    rng: np.random.Generator | int, n: int, combine: str = "allocate", **overrides: Any
) -> Flock:
    """A flock migrating along +x through a row of spheres above a ground plane (y = 0).

    The flock starts round (-14, 4, 0) in a cube of edge max(3, n^(1/3)); spheres of radius
    1.5 to 2.5 stand between x = -4 and x = 10. ``overrides`` replace fields of the scene's
    :class:`~sandbox.flocking.flock.FlockParams` (weights, max_accel, priorities ...).

    Examples
    --------
    >>> flock = obstacle_course(0, 30)
    >>> len(flock), len(flock.params.obstacles), flock.params.combine
    (30, 5, 'allocate')
    """
    n = check_boids("n", n)
    obstacles = (
        SphereObstacle((-4.0, 4.0, 1.5), 2.0),
        SphereObstacle((1.0, 3.0, -2.5), 2.5),
        SphereObstacle((2.0, 5.5, 3.5), 1.5),
        SphereObstacle((7.0, 4.0, 0.0), 2.0),
        PlaneObstacle((0.0, 0.0, 0.0), (0.0, 1.0, 0.0)),
    )
    base: dict[str, Any] = dict(
        radius=2.5,
        fov=270.0,
        separation_radius=0.9,
        min_speed=1.0,
        cruise_speed=3.0,
        max_speed=4.0,
        max_accel=12.0,
        response_time=0.4,
        combine=combine,
        obstacles=obstacles,
        avoid_distance=1.5,
        avoid_strength=30.0,
        migration=MigrationGoal((1.0, 0.0, 0.0)),
        weights={"cohesion": 0.5, "migration": 0.6, "wander": 0.3},
    )
    base.update(overrides)
    params = FlockParams(**base)
    return random_flock(
        check_rng("rng", rng),
        n,
        params,
        center=(-14.0, 4.0, 0.0),
        size=max(3.0, n ** (1 / 3)),
        heading=(1.0, 0.0, 0.0),
        jitter=0.3,
    )


def turnback(
    rng: np.random.Generator | int, combine: str = "allocate", n_followers: int = 12
) -> Flock:
    """Opposing urges: the leader turns back west while the followers' migration says east.

    Everyone starts flying east. Boid 0, the leader, 4 ahead of the followers (spread round
    (0, 5, 0)), migrates along -x and so turns back. The followers feel a leader urge and a
    migratory urge along +x of the same weight and the same speed (both saturate at
    ``max_speed``). Plain averaging cancels the two: the followers slow down and hover,
    "moving nowhere", while the leader flies off. Allocation (leader before migration)
    serves the leader urge first, and they turn and follow; the budget left over still goes
    to migration, so they trail the leader at about half its speed.

    Examples
    --------
    >>> flock = turnback(0, "average", n_followers=3)
    >>> len(flock), flock.params.priorities[:3]
    (4, ('separation', 'leader', 'migration'))
    """
    gen = check_rng("rng", rng)
    check_choice("combine", combine, COMBINERS)
    n_followers = check_boids("n_followers", n_followers, low=0, others=1)
    n = n_followers + 1
    direction = np.tile([1.0, 0.0, 0.0], (n, 1))
    direction[0] = (-1.0, 0.0, 0.0)
    params = FlockParams(
        radius=2.0,
        fov=360.0,
        separation_radius=0.8,
        min_speed=0.0,
        cruise_speed=3.0,
        max_speed=3.0,
        max_accel=6.0,
        response_time=0.5,
        combine=combine,
        leader=LeaderGoal(0, distance=1.5),
        migration=MigrationGoal(direction),
        weights={"alignment": 0.0, "cohesion": 0.0},
        priorities=("separation", "leader", "migration"),
    )
    p = np.empty((n, 3))
    p[0] = (4.0, 5.0, 0.0)
    p[1:] = (0.0, 5.0, 0.0) + gen.uniform(-1.5, 1.5, (n_followers, 3))
    v = np.zeros((n, 3))
    v[:, 0] = 3.0
    return Flock(p, v, params, gen)
