"""Ready-made particle systems: fountain, fireworks, smoke, Figure 17.29, a tunnelling beam.

Every scene takes ``rng`` first (a numpy Generator, or an integer seed: the same seed gives
the same run) and returns a :class:`~sandbox.particles.system.ParticleSystem` at time 0 with
``capacity`` slots, ready to ``step`` or ``run``:

* :func:`fountain`: a narrow upward cone, gravity, drag, bouncing on the ground;
* :func:`fireworks`: rockets that burst into shells of sparks where they die;
* :func:`smoke`: a slow source, buoyancy, drag and a breeze aloft;
* :func:`figure_17_29`: the chapter's figure, a directional source, an obstacle and a local
  wind;
* :func:`tunnelling`: a beam fired at a small ball, and :func:`tunnelled_fraction`, the
  share of it that ends up behind the ball after 0.3 s in steps of dt.

Conventions: y up, seconds, SI-like units (m, m/s); angles in radians; colours RGB in [0, 1].

References
----------
Reeves, W. T. (1983). Particle systems - a technique for modeling a class of fuzzy
objects. ACM Transactions on Graphics 2(2), 91-108.

Taught in: chapters/15_particles.ipynb
"""

from __future__ import annotations

import math

import numpy as np

from ..vectors import bounded_positive
from .colliders import PlaneCollider, SphereCollider
from .emitters import ConeEmitter, PointEmitter, SphereEmitter
from .forces import Drag, Gravity, Wind
from .system import ParticleSystem, check_capacity, check_steps

__all__ = [
    "figure_17_29",
    "fireworks",
    "fountain",
    "smoke",
    "tunnelled_fraction",
    "tunnelling",
]

#: The ground of the scenes: the plane y = 0, a little bouncy, a little rough.
GROUND = PlaneCollider((0.0, 0.0, 0.0), (0.0, 1.0, 0.0), restitution=0.3, friction=0.2)


def fountain(
    rng: np.random.Generator | int, capacity: int = 20_000, rate: float = 2500.0
) -> ParticleSystem:
    """A water fountain: a narrow upward cone, gravity, drag, bouncing on the ground.

    Blue drops turning white and shrinking; about ``rate`` x 2.2 s alive in steady state.

    Examples
    --------
    >>> ps = fountain(0, capacity=1000)
    >>> ps.step(0.1).n_alive > 0, ps.capacity
    (True, 1000)
    """
    jet = ConeEmitter(
        position=(0.0, 0.2, 0.0),
        direction=(0.0, 1.0, 0.0),
        half_angle=0.12,
        rate=rate,
        speed=8.0,
        speed_sd=0.4,
        lifetime=2.2,
        lifetime_sd=0.2,
        color=((0.25, 0.5, 1.0), (0.6, 0.8, 1.0), (0.95, 0.97, 1.0)),
        size=(0.08, 0.06, 0.03),
    )
    return ParticleSystem([jet], [Gravity(), Drag(0.1)], [GROUND], capacity, rng)


def fireworks(rng: np.random.Generator | int, capacity: int = 20_000) -> ParticleSystem:
    """Fireworks: rockets fly up and burst into shells of sparks where they die.

    Three launchers with their own colours; sparks inherit a little of the rocket's
    velocity, fall under gravity and drag, and fade.

    Examples
    --------
    >>> ps = fireworks(0, capacity=5000)
    >>> len(ps.emitters), len(ps.all_emitters)  # three rockets, each with its sparks
    (3, 6)
    """
    launchers = []
    palette = [
        ((1.0, 0.9, 0.4), (1.0, 0.45, 0.1), (0.3, 0.05, 0.0)),
        ((0.7, 0.9, 1.0), (0.3, 0.5, 1.0), (0.05, 0.05, 0.3)),
        ((1.0, 0.7, 1.0), (0.9, 0.2, 0.7), (0.25, 0.0, 0.2)),
    ]
    for k, (x, colours) in enumerate(zip((-6.0, 0.0, 6.0), palette, strict=True)):
        sparks = PointEmitter(
            burst=350,
            speed=6.0,
            speed_sd=0.8,
            lifetime=1.8,
            lifetime_sd=0.4,
            color=colours,
            size=(0.12, 0.09, 0.0),
            inherit=0.3,
        )
        launchers.append(
            ConeEmitter(
                position=(x, 0.0, 0.0),
                direction=(0.0, 1.0, 0.0),
                half_angle=0.2,
                rate=0.9,
                variance=0.4,
                start=0.3 * k,
                speed=16.0,
                speed_sd=1.5,
                lifetime=1.3,
                lifetime_sd=0.15,
                color=((1.0, 1.0, 0.8), (1.0, 0.8, 0.5)),
                size=(0.08,),
                on_death=sparks,
            )
        )
    return ParticleSystem(launchers, [Gravity(), Drag(0.5)], [GROUND], capacity, rng)


def smoke(rng: np.random.Generator | int, capacity: int = 20_000) -> ParticleSystem:
    """Smoke: a slow source on the ground, buoyancy and drag, a breeze above y = 3.

    Puffs grow and fade from dark grey to the background's light grey.

    Examples
    --------
    >>> ps = smoke(0, capacity=2000).step(0.5)
    >>> bool(ps.velocities[ps.alive, 1].mean() > 0)  # buoyancy: the puffs rise
    True
    """
    source = SphereEmitter(
        center=(0.0, 0.3, 0.0),
        radius=0.3,
        spread=0.6,
        rate=800.0,
        speed=0.6,
        speed_sd=0.2,
        lifetime=5.0,
        lifetime_sd=1.0,
        velocity=(0.0, 0.8, 0.0),
        color=((0.25, 0.25, 0.25), (0.5, 0.5, 0.5), (0.85, 0.85, 0.85)),
        size=(0.2, 0.6, 1.2),
    )
    forces = [
        Gravity((0.0, 0.5, 0.0)),
        Drag(0.6),
        Wind((2.5, 0.0, 0.5), box_min=(-20.0, 3.0, -20.0), box_max=(20.0, 30.0, 20.0), k=0.8),
    ]
    return ParticleSystem([source], forces, [GROUND], capacity, rng)


def figure_17_29(rng: np.random.Generator | int, capacity: int = 20_000) -> ParticleSystem:
    """The chapter's Figure 17.29: a directional source, an obstacle, a local wind past it.

    A cone emitter at (-6, 2, 0) shoots along +x at a ball of radius 1 at (0, 2, 0) (no
    gravity); particles that hit it bounce off; those that clear it enter a box of wind,
    x in [1, 10], whose air moves forward and down, and are blown down to the ground.

    Examples
    --------
    >>> ps = figure_17_29(0, capacity=2000)
    >>> [type(c).__name__ for c in ps.colliders]
    ['SphereCollider', 'PlaneCollider']
    """
    source = ConeEmitter(
        position=(-6.0, 2.0, 0.0),
        direction=(1.0, 0.0, 0.0),
        half_angle=0.3,
        rate=2000.0,
        speed=7.0,
        speed_sd=0.5,
        lifetime=2.2,
        lifetime_sd=0.2,
        color=((1.0, 0.85, 0.3), (0.9, 0.4, 0.2)),
        size=(0.07,),
    )
    wind = Wind((5.0, -9.0, 0.0), box_min=(1.0, -1.0, -6.0), box_max=(10.0, 8.0, 6.0), k=2.5)
    obstacle = SphereCollider((0.0, 2.0, 0.0), 1.0, restitution=0.6)
    return ParticleSystem([source], [wind], [obstacle, GROUND], capacity, rng)


def tunnelling(
    rng: np.random.Generator | int,
    continuous: bool = False,
    speed: float = 40.0,
    radius: float = 0.25,
    n: int = 400,
) -> ParticleSystem:
    """n particles fired straight at a small ball: every one should bounce back.

    They leave (-3, 0, 0) together along +x at ``speed`` ± 15 % (sd; no gravity) towards a
    ball of ``radius`` at the origin with restitution 0.5. With discrete collisions, once
    ``speed * dt`` exceeds the radius R some are caught past the centre and pushed out of the
    far side, and above the diameter 2R some jump the ball outright ("tunnelling");
    ``continuous=True`` tests the path of each step instead and catches them.

    Examples
    --------
    >>> ps = tunnelling(0, n=10)
    >>> ps.capacity, ps.colliders[0].radius
    (10, 0.25)
    """
    n = check_capacity("n", n)
    speed = bounded_positive("speed", speed)
    beam = ConeEmitter(
        position=(-3.0, 0.0, 0.0),
        direction=(1.0, 0.0, 0.0),
        half_angle=0.0,
        burst=n,
        speed=speed,
        speed_sd=0.15 * speed,
        lifetime=10.0,
    )
    ball = SphereCollider((0.0, 0.0, 0.0), radius, restitution=0.5, continuous=continuous)
    return ParticleSystem([beam], [], [ball], n, rng)


def tunnelled_fraction(
    rng: np.random.Generator | int,
    dt: float,
    continuous: bool = False,
    speed: float = 40.0,
    radius: float = 0.25,
    n: int = 400,
) -> float:
    """Share of the :func:`tunnelling` beam that is behind the ball after 0.3 s in steps of dt.

    Every particle should bounce back, so anything above 0 is tunnelling: it appears once a
    step ``speed * dt`` exceeds the radius, not only the diameter.

    Examples
    --------
    >>> tunnelled_fraction(0, 1 / 480), tunnelled_fraction(0, 1 / 30) > 0.3
    (0.0, True)
    """
    dt = bounded_positive("dt", dt)
    n = check_capacity("n", n)
    steps = check_steps("dt", math.ceil(0.3 / dt), n, f" (0.3 s in steps of dt = {dt:g})")
    ps = tunnelling(rng, continuous, speed, radius, n)
    for _ in range(steps):
        ps.step(dt)
    return float(np.mean(ps.positions[ps.alive, 0] > radius))
