"""Particle systems: emitters, lifetimes, forces, collisions and attributes over life (§17.7).

A particle system (Reeves 1983) keeps many independent particles that interact only with
the environment, never with each other. Each step, in the chapter's order:

1. every emitter gives birth to a random number of particles with random initial
   positions, velocities and lifetimes;
2. particles whose age reached their lifetime die (an emitter can fire a burst where its
   particles die: a firework's shell);
3. forces (gravity, a wind field inside a box, attractors, drag) give accelerations and
   Newton's law moves the live particles;
4. colliders (planes, spheres) push particles out and reflect the normal velocity with a
   coefficient of restitution e (the normal speed after a bounce is e times the speed
   before, so the kinetic energy of the normal motion drops by e²).

The state lives in arrays of fixed ``capacity`` with a ``alive`` mask: births fill free
slots taken from a preallocated free list, deaths return them, and every per-step
computation writes into preallocated scratch buffers. So a step allocates nothing that
grows with the capacity, and ``system.position`` is the same array object for the whole
run (a renderer can keep a view of it).

Motion: with the acceleration a at the start of a step, p += v dt + a dt²/2 and
v += a dt, which is exact for a constant force (the ballistic parabola).

Tunnelling: collisions are detected at the end of each step (discrete), and a particle
found inside a sphere of radius R is pushed out to the nearest surface point. A particle
aimed at the centre that moves more than R in one step can be found past the centre and
is then pushed out of the far side; one that moves more than the diameter 2R can jump the
ball with no end position inside. So the safe step is R / v, not 2R / v
(:meth:`ParticleSystem.max_safe_dt`); :func:`tunnelling_demo` shows both, and
``SphereCollider(continuous=True)`` tests the whole segment of each step instead.
A plane collider bounds a half-space, which has no far side: no step tunnels through it.

Speed: a step runs through the slots in cache-sized blocks (forces, motion and collisions
on one block before the next), with every force written as a = a0 - K v so that gravity,
drag and wind cost one fused update; empty blocks are skipped and a block with no
particle behind a plane skips the collision fix-up.

Conventions: y up, seconds, SI-like units (m, m/s); forces are given per unit mass
(accelerations); angles in radians; colours RGB in [0, 1].

References
----------
Reeves, W. T. (1983). Particle systems - a technique for modeling a class of fuzzy
objects. ACM Transactions on Graphics 2(2), 91-108.

Taught in: chapters/15_particles.ipynb
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from ._validation import as_finite_array, check_in_range, check_positive

__all__ = [
    "MAX_CAPACITY", "Attractor", "BoxEmitter", "ConeEmitter", "Drag", "Emitter", "Gravity",
    "ParticleClip", "ParticleSystem", "PlaneCollider", "PointEmitter", "SphereCollider",
    "SphereEmitter", "Wind", "figure_17_29", "fireworks", "fountain", "smoke",
    "tunnelling_demo",
]

MAX_CAPACITY = 20_000_000
"""Largest capacity accepted; raise it (``sandbox.particles.MAX_CAPACITY = ...``) on purpose."""
MAX_CLIP_BYTES = 1 << 30
"""Largest clip :meth:`ParticleSystem.run` records; raise it on purpose."""
_MIN_LIFETIME = 1e-3


def _check_rng(rng: Any) -> np.random.Generator:
    if not isinstance(rng, (np.random.Generator, int, np.integer)) or isinstance(rng, bool):
        raise ValueError("`rng` must be a numpy Generator or an integer seed, for example "
                         f"np.random.default_rng(0); got {rng!r}")
    return np.random.default_rng(rng)


def _vec3(name: str, value: npt.ArrayLike) -> np.ndarray:
    return as_finite_array(name, value, ndim=1, last_axis=3)


def _unit(name: str, value: npt.ArrayLike) -> np.ndarray:
    vec = _vec3(name, value)
    length = float(np.linalg.norm(vec))
    if length < 1e-12:
        raise ValueError(f"`{name}` must be a non-zero vector; got {vec.tolist()}")
    return vec / length


def _unit_rows(x: np.ndarray) -> np.ndarray:
    norm = np.sqrt(np.einsum("ni,ni->n", x, x))[:, None]
    return np.divide(x, norm, out=np.zeros_like(x), where=norm > 1e-12)


def _random_directions(rng: np.random.Generator, k: int) -> np.ndarray:
    """k directions uniform on the unit sphere (normalised Gaussians)."""
    d = rng.standard_normal((k, 3))
    d /= np.maximum(np.linalg.norm(d, axis=1, keepdims=True), 1e-300)
    return d


def _cone_directions(rng: np.random.Generator, axis: np.ndarray, half_angle: float | np.ndarray,
                     k: int) -> np.ndarray:
    """k directions uniform over the solid angle of a cone round ``axis`` (rows (k, 3) or (3,)).

    cos θ is uniform on [cos α, 1] (equal areas on the sphere), φ uniform on [0, 2π).
    """
    axis = np.broadcast_to(axis, (k, 3))
    cos_t = 1.0 - rng.random(k) * (1.0 - np.cos(half_angle))
    sin_t = np.sqrt(np.maximum(0.0, 1.0 - cos_t**2))
    phi = rng.uniform(0.0, 2 * np.pi, k)
    helper = np.where(np.abs(axis[:, :1]) < 0.9, [[1.0, 0.0, 0.0]], [[0.0, 1.0, 0.0]])
    e1 = _unit_rows(np.cross(axis, helper))
    e2 = np.cross(axis, e1)
    return (cos_t[:, None] * axis + (sin_t * np.cos(phi))[:, None] * e1
            + (sin_t * np.sin(phi))[:, None] * e2)


# --------------------------------------------------------------------------- emitters

@dataclass(frozen=True, kw_only=True, eq=False)
class Emitter:
    """What every emitter shares: how many are born, how long they live, how they look.

    Parameters
    ----------
    rate : float, >= 0
        Mean births per second; a step of dt has mean ``rate * dt``.
    variance : float, optional
        Variance of the number born in one second (a step's variance is ``variance * dt``).
        None means Poisson births (variance = rate). The count is drawn exactly from a
        Poisson or negative binomial law when variance >= rate; below that, from a normal
        law rounded at random, which adds between 0 and 1/4 to the variance (about 1/6).
    burst : int, >= 0
        Particles born at once in the step that reaches ``start``; for an emitter used as
        another's ``on_death``, the number born where each of those particles dies.
    start, stop : float
        Emission window (s), start >= 0: the rate applies while start <= t < stop.
    lifetime, lifetime_sd : float
        Normal law of lifetimes (s), clipped below at 1 ms.
    speed, speed_sd : float
        Normal law of the initial speed, clipped at 0; the direction depends on the kind.
    velocity : array-like, shape (3,)
        Added to every newborn's velocity (the emitter's own motion or a drift).
    color : array-like, shape (k, 3)
        RGB keys at equal steps of normalised age (0 at birth, 1 at death).
    size : array-like, shape (k,)
        Size keys, likewise.
    on_death : Emitter, optional
        Fires its ``burst`` (at the dying particle's position, adding its velocity times
        ``inherit``) whenever one of this emitter's particles dies.
    inherit : float
        Share of the dying particle's velocity that an on-death burst inherits.
    """

    rate: float = 0.0
    variance: float | None = None
    burst: int = 0
    start: float = 0.0
    stop: float = math.inf
    lifetime: float = 2.0
    lifetime_sd: float = 0.0
    speed: float = 1.0
    speed_sd: float = 0.0
    velocity: npt.ArrayLike = (0.0, 0.0, 0.0)
    color: npt.ArrayLike = ((1.0, 1.0, 1.0),)
    size: npt.ArrayLike = (0.1,)
    on_death: Emitter | None = None
    inherit: float = 0.0

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        for name in ("rate", "lifetime_sd", "speed", "speed_sd", "inherit"):
            set_(self, name, check_positive(name, getattr(self, name), strict=False))
        set_(self, "lifetime", check_positive("lifetime", self.lifetime))
        if self.variance is not None:
            set_(self, "variance", check_positive("variance", self.variance, strict=False))
        if isinstance(self.burst, bool) or not isinstance(self.burst, (int, np.integer)) \
                or self.burst < 0:
            raise ValueError(f"`burst` must be an integer >= 0; got {self.burst!r}")
        start = check_positive("start", self.start, strict=False)
        stop = float(self.stop)
        if not stop > start:
            raise ValueError(f"`stop` must be later than `start` ({start:g}); got {stop:g}")
        set_(self, "start", start)
        set_(self, "stop", stop)
        set_(self, "velocity", _vec3("velocity", self.velocity))
        color = as_finite_array("color", self.color, ndim=2, last_axis=3)
        if color.shape[0] == 0:
            raise ValueError("`color` must hold at least one RGB key; got shape (0, 3)")
        set_(self, "color", check_in_range("color", color, 0.0, 1.0))
        size = as_finite_array("size", self.size, ndim=1)
        if size.shape[0] == 0 or np.any(size < 0):
            raise ValueError(f"`size` must hold at least one non-negative key; got {size.tolist()}")
        set_(self, "size", size)
        if self.on_death is not None and not isinstance(self.on_death, Emitter):
            raise ValueError(f"`on_death` must be None or an Emitter; got "
                             f"{type(self.on_death).__name__}")

    def count(self, rng: np.random.Generator, dt: float) -> int:
        """Number born in one step of dt from the rate (the burst is separate)."""
        mean = self.rate * dt
        var = (self.rate if self.variance is None else self.variance) * dt
        if mean <= 0:
            return 0
        if var == mean:
            return int(rng.poisson(mean))
        if var > mean:
            return int(rng.negative_binomial(mean * mean / (var - mean), mean / var))
        x = max(0.0, rng.normal(mean, math.sqrt(var)))
        base = math.floor(x)
        return int(base + (rng.random() < x - base))

    def sample(self, rng: np.random.Generator, k: int,
               origins: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Positions (k, 3), velocities (k, 3) and lifetimes (k,) of k newborns."""
        offset, direction = self._shape(rng, k)
        p = offset + (self._origin() if origins is None else origins)
        speed = np.maximum(0.0, rng.normal(self.speed, self.speed_sd, k)) if self.speed_sd \
            else np.full(k, self.speed)
        v = direction * speed[:, None] + self.velocity
        life = rng.normal(self.lifetime, self.lifetime_sd, k) if self.lifetime_sd \
            else np.full(k, self.lifetime)
        return p, v, np.maximum(life, _MIN_LIFETIME)

    def _origin(self) -> np.ndarray:
        return np.zeros(3)

    def _shape(self, rng: np.random.Generator, k: int) -> tuple[np.ndarray, np.ndarray]:
        """Offsets from the origin and unit directions of k newborns."""
        return np.zeros((k, 3)), _random_directions(rng, k)


@dataclass(frozen=True, kw_only=True, eq=False)
class PointEmitter(Emitter):
    """Births at one point, directions uniform over the sphere (a burst, a spark)."""

    position: npt.ArrayLike = (0.0, 0.0, 0.0)

    def __post_init__(self) -> None:
        super().__post_init__()
        object.__setattr__(self, "position", _vec3("position", self.position))

    def _origin(self) -> np.ndarray:
        return self.position


@dataclass(frozen=True, kw_only=True, eq=False)
class ConeEmitter(PointEmitter):
    """A directional source: directions uniform in a cone of ``half_angle`` (rad) round
    ``direction``."""

    direction: npt.ArrayLike = (0.0, 1.0, 0.0)
    half_angle: float = 0.2

    def __post_init__(self) -> None:
        super().__post_init__()
        object.__setattr__(self, "direction", _unit("direction", self.direction))
        object.__setattr__(self, "half_angle",
                           float(check_in_range("half_angle", self.half_angle, 0.0, np.pi)))

    def _shape(self, rng: np.random.Generator, k: int) -> tuple[np.ndarray, np.ndarray]:
        return np.zeros((k, 3)), _cone_directions(rng, self.direction, self.half_angle, k)


@dataclass(frozen=True, kw_only=True, eq=False)
class SphereEmitter(Emitter):
    """Births uniform over a sphere's surface, moving out along the normal.

    ``spread`` (rad) tilts each direction at random within a cone round the normal.
    """

    center: npt.ArrayLike = (0.0, 0.0, 0.0)
    radius: float = 1.0
    spread: float = 0.0

    def __post_init__(self) -> None:
        super().__post_init__()
        object.__setattr__(self, "center", _vec3("center", self.center))
        object.__setattr__(self, "radius", check_positive("radius", self.radius))
        object.__setattr__(self, "spread", float(check_in_range("spread", self.spread, 0, np.pi)))

    def _origin(self) -> np.ndarray:
        return self.center

    def _shape(self, rng: np.random.Generator, k: int) -> tuple[np.ndarray, np.ndarray]:
        normal = _random_directions(rng, k)
        direction = _cone_directions(rng, normal, self.spread, k) if self.spread else normal
        return self.radius * normal, direction


@dataclass(frozen=True, kw_only=True, eq=False)
class BoxEmitter(Emitter):
    """Births uniform over an axis-aligned box's surface (faces chosen by area), moving out
    along the face normal (tilted at random within ``spread``)."""

    center: npt.ArrayLike = (0.0, 0.0, 0.0)
    half_extents: npt.ArrayLike = (0.5, 0.5, 0.5)
    spread: float = 0.0

    def __post_init__(self) -> None:
        super().__post_init__()
        object.__setattr__(self, "center", _vec3("center", self.center))
        h = _vec3("half_extents", self.half_extents)
        if np.any(h < 0) or np.count_nonzero(h) < 2:
            raise ValueError(f"`half_extents` must be non-negative with at least two positive; "
                             f"got {h.tolist()}")
        object.__setattr__(self, "half_extents", h)
        object.__setattr__(self, "spread", float(check_in_range("spread", self.spread, 0, np.pi)))

    def _origin(self) -> np.ndarray:
        return self.center

    def _shape(self, rng: np.random.Generator, k: int) -> tuple[np.ndarray, np.ndarray]:
        h = self.half_extents
        area = np.array([h[1] * h[2], h[0] * h[2], h[0] * h[1]])        # faces normal to x, y, z
        axis = rng.choice(3, size=k, p=area / area.sum())
        sign = rng.choice([-1.0, 1.0], size=k)
        offset = rng.uniform(-1.0, 1.0, (k, 3)) * h
        rows = np.arange(k)
        offset[rows, axis] = sign * h[axis]
        normal = np.zeros((k, 3))
        normal[rows, axis] = sign
        direction = _cone_directions(rng, normal, self.spread, k) if self.spread else normal
        return offset, direction


# --------------------------------------------------------------------------- forces

_BLOCK_BYTES = 1 << 17
"""Bytes of one component row of the block a step processes at a time (16,384 float64
slots): small enough that a block's rows and scratch stay in a core's cache, large enough
that numpy's per-call cost is small beside the work."""


class _Block:
    """Scratch for one block of m <= n slots, allocated once per system.

    A step assembles the acceleration of a block as a = a0 - K v, every force the sandbox
    offers being of this form, so that one fused update moves the block whatever the mix
    of gravity, drag and wind. Parts shared by the whole block (gravity, drag, a wind box
    that covers the block) are numbers: ``const`` (3,) and ``k_const``; parts that vary are
    kept as terms ``(x, s)`` meaning x * s with x an (m,) row and s a number, in
    ``terms[c]`` and ``k_terms``, and are summed only when more than one meets. Rows a
    force needs to keep come from ``row()``, a pool that grows once and is then reused.
    Component-major, like the system's storage: ``vec`` is (3, n), ``scalar`` and ``mask`` (n,).
    """

    def __init__(self, n: int, dtype: np.dtype) -> None:
        self.n, self.dtype = n, dtype
        self.a0 = np.zeros((3, n), dtype)
        self.k = np.zeros(n, dtype)
        self.c1 = np.zeros(n, dtype)
        self.c2 = np.zeros(n, dtype)
        self.tmp = np.zeros(n, dtype)
        self.alive = np.zeros(n, dtype)
        self.vec = np.zeros((3, n), dtype)
        self.vec2 = np.zeros((3, n), dtype)
        self.scalar = np.zeros(n, dtype)
        self.mask = np.zeros(n, bool)
        self.mask2 = np.zeros(n, bool)
        self.prev: np.ndarray | None = None
        self._pool: list[np.ndarray] = []
        self.start(n)

    def start(self, m: int) -> None:
        """Begin a block of m slots with a = 0."""
        self.m = m
        self.const = [0.0, 0.0, 0.0]
        self.k_const = 0.0
        self.terms: list[list[tuple[np.ndarray, float]]] = [[], [], []]
        self.k_terms: list[tuple[np.ndarray, float]] = []
        self._used = 0

    def row(self) -> np.ndarray:
        """A free (m,) row of the pool for this block."""
        if self._used == len(self._pool):
            self._pool.append(np.zeros(self.n, self.dtype))
        self._used += 1
        return self._pool[self._used - 1][:self.m]

    def add_const(self, a: np.ndarray) -> None:
        """a0 += a for every slot, a shape (3,)."""
        for c in range(3):
            self.const[c] += float(a[c])

    def add_row(self, c: int, x: np.ndarray, s: float | np.ndarray = 1.0) -> None:
        """a0[c] += x * s slot by slot (x an (m,) row that stays valid for the block)."""
        if isinstance(s, np.ndarray):
            x, s = np.multiply(x, s, out=self.row()), 1.0
        self.terms[c].append((x, float(s)))

    def add_damping_row(self, x: np.ndarray, s: float) -> None:
        """K += x * s slot by slot."""
        self.k_terms.append((x, float(s)))

    def _sum(self, terms: list, out: np.ndarray) -> np.ndarray:
        x, s = terms[0]
        np.multiply(x, s, out=out)
        for x, s in terms[1:]:
            out += np.multiply(x, s, out=self.tmp[:self.m])
        return out

    def acceleration(self, V: np.ndarray) -> np.ndarray:
        """a0 - K v as a new (3, m) array (for plots and tests, not for stepping)."""
        K = self.k_const + sum(x * s for x, s in self.k_terms)
        A = -K * V
        for c in range(3):
            A[c] += self.const[c] + sum(x * s for x, s in self.terms[c])
        return A


def _integrate(P: np.ndarray, V: np.ndarray, blk: _Block, dt: float,
               alive: np.ndarray | None) -> None:
    """Move one block (3, m) with a = a0 - K v held at its start-of-step value.

    p += v dt + a dt²/2 and v += a dt, regrouped as p += v (dt - K dt²/2) + a0 dt²/2 and
    v = v (1 - K dt) + a0 dt, so that gravity, drag and wind together cost a few passes
    per component. ``alive`` (m,) masks a0 in a block with dead slots (None: all alive);
    dead slots have v = 0, so they stay where they died.
    """
    h = 0.5 * dt * dt
    m = blk.m
    tmp = blk.tmp[:m]
    kc = blk.k_const
    c1: float | np.ndarray = 1.0 - kc * dt
    c2: float | np.ndarray = dt - kc * h
    if blk.k_terms:                        # c1 = 1 - K dt, c2 = dt - K dt²/2 slot by slot
        x, s = blk.k_terms[0] if len(blk.k_terms) == 1 else (blk._sum(blk.k_terms, blk.k[:m]),
                                                            1.0)
        c1 = np.multiply(x, -s * dt, out=blk.c1[:m])
        c1 += 1.0 - kc * dt
        c2 = np.multiply(x, -s * h, out=blk.c2[:m])
        c2 += dt - kc * h
    alive_f = None
    if alive is not None and (any(blk.terms) or any(blk.const)):
        alive_f = blk.alive[:m]
        np.copyto(alive_f, alive)
    for c in range(3):
        terms, const = blk.terms[c], blk.const[c]
        if len(terms) > 1 or (terms and const) or (alive_f is not None and (terms or const)):
            a0 = blk._sum(terms, blk.a0[c, :m]) if terms else blk.a0[c, :m]
            if not terms:
                a0.fill(const)
            elif const:
                a0 += const
            if alive_f is not None:
                a0 *= alive_f
            terms, const = [(a0, 1.0)], 0.0
        Pc, Vc = P[c], V[c]
        Pc += np.multiply(Vc, c2, out=tmp)
        if terms:
            x, s = terms[0]
            Pc += np.multiply(x, s * h, out=tmp)
        elif const:
            Pc += const * h
        if not isinstance(c1, float) or c1 != 1.0:
            Vc *= c1
        if terms:
            Vc += np.multiply(x, s * dt, out=tmp)
        elif const:
            Vc += const * dt


class _Force:
    """Base of the forces: ``acceleration(p, v)`` for plots and tests, ``_accumulate`` for
    stepping.

    ``_accumulate(P, blk)`` adds the force's part of a = a0 - K v for the block of
    component-major positions P (3, m) into ``blk`` (a :class:`_Block`).
    """

    def acceleration(self, p: npt.ArrayLike, v: npt.ArrayLike) -> np.ndarray:
        """Acceleration (force per unit mass) at positions p with velocities v, shape (n, 3)."""
        p = as_finite_array("p", p, ndim=2, last_axis=3)
        v = as_finite_array("v", v, ndim=2, last_axis=3)
        if v.shape != p.shape:
            raise ValueError(f"`v` must have the shape of `p` {p.shape}; got {v.shape}")
        blk = _Block(p.shape[0], np.dtype(float))
        self._accumulate(np.ascontiguousarray(p.T), blk)
        return blk.acceleration(v.T).T.copy()

    def _accumulate(self, P: np.ndarray, blk: _Block) -> None:
        raise NotImplementedError


@dataclass(frozen=True, eq=False)
class Gravity(_Force):
    """A uniform field: a = g."""

    g: npt.ArrayLike = (0.0, -9.81, 0.0)

    def __post_init__(self) -> None:
        object.__setattr__(self, "g", _vec3("g", self.g))

    def _accumulate(self, P, blk):
        blk.add_const(self.g)


@dataclass(frozen=True, eq=False)
class Drag(_Force):
    """Linear air resistance: a = -k v."""

    k: float = 0.5

    def __post_init__(self) -> None:
        object.__setattr__(self, "k", check_positive("k", self.k, strict=False))

    def _accumulate(self, P, blk):
        blk.k_const += self.k


@dataclass(frozen=True, eq=False)
class Wind(_Force):
    """A wind field inside an axis-aligned box: a = k (w - v) inside, nothing outside.

    Particles are dragged towards the air's velocity w with rate k (1/s). Infinite bounds
    leave an axis open.
    """

    velocity: npt.ArrayLike
    box_min: npt.ArrayLike = (-np.inf, -np.inf, -np.inf)
    box_max: npt.ArrayLike = (np.inf, np.inf, np.inf)
    k: float = 1.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "velocity", _vec3("velocity", self.velocity))
        lo = np.array(self.box_min, dtype=float)
        hi = np.array(self.box_max, dtype=float)
        if lo.shape != (3,) or hi.shape != (3,) or np.isnan(lo).any() or np.isnan(hi).any() \
                or np.any(lo >= hi):
            raise ValueError(f"`box_min` must be below `box_max` on every axis; got "
                             f"{lo.tolist()} and {hi.tolist()}")
        object.__setattr__(self, "box_min", lo)
        object.__setattr__(self, "box_max", hi)
        object.__setattr__(self, "k", check_positive("k", self.k, strict=False))

    def inside(self, p: npt.ArrayLike) -> np.ndarray:
        """Which of the points p (n, 3) are inside the box, shape (n,)."""
        p = np.asarray(p, dtype=float)
        return np.all((p >= self.box_min) & (p <= self.box_max), axis=1)

    def _tests(self, P) -> list | None:
        """The bound tests a block still needs: [] if it lies inside, None if outside.

        A block's extent along an axis (one min and one max) settles most bounds at once.
        """
        tests = []
        for c in range(3):
            lo, hi = float(self.box_min[c]), float(self.box_max[c])   # weak scalars: no upcast
            if lo == -math.inf and hi == math.inf:
                continue
            row = P[c]
            low, high = row.min(), row.max()
            if high < lo or low > hi:
                return None
            if low < lo:
                tests.append((np.greater_equal, row, lo))
            if high > hi:
                tests.append((np.less_equal, row, hi))
        return tests

    def _accumulate(self, P, blk):
        if self.k == 0:
            return
        tests = self._tests(P)
        if tests is None:
            return
        if not tests:
            blk.add_const(self.k * self.velocity)
            blk.k_const += self.k
            return
        m = blk.m
        inside = blk.mask[:m]
        for j, (test, row, bound) in enumerate(tests):
            if j == 0:
                test(row, bound, out=inside)
            else:
                inside &= test(row, bound, out=blk.mask2[:m])
        share = blk.row()                                 # 1.0 inside, 0.0 outside
        np.copyto(share, inside)
        for c in range(3):
            if self.velocity[c]:
                blk.add_row(c, share, self.k * float(self.velocity[c]))
        blk.add_damping_row(share, self.k)


@dataclass(frozen=True, eq=False)
class Attractor(_Force):
    """A centre of attraction: a = s (c - p) / (|c - p|² + ε²)^{3/2}; s < 0 repels.

    The softening ε keeps the pull finite at the centre.
    """

    position: npt.ArrayLike
    strength: float = 10.0
    softening: float = 0.1

    def __post_init__(self) -> None:
        object.__setattr__(self, "position", _vec3("position", self.position))
        object.__setattr__(self, "strength", float(as_finite_array("strength", self.strength,
                                                                   ndim=0)))
        object.__setattr__(self, "softening", check_positive("softening", self.softening))

    def _accumulate(self, P, blk):
        m = blk.m
        d, s = blk.vec[:, :m], blk.scalar[:m]
        for c in range(3):
            np.subtract(float(self.position[c]), P[c], out=d[c])
        np.einsum("cn,cn->n", d, d, out=s)
        s += self.softening**2
        np.power(s, -1.5, out=s)
        s *= self.strength
        for c in range(3):
            blk.add_row(c, d[c], s)


# --------------------------------------------------------------------------- colliders

def _bounce(V: np.ndarray, hit: np.ndarray, normal: np.ndarray, e: float, friction: float) -> None:
    """Reflect the inward normal velocity of columns ``hit`` with restitution e; damp the rest.

    V is (3, n); normal is (3, k) for the k hits.
    """
    vh = V[:, hit]
    vn = np.einsum("ck,ck->k", vh, normal)
    inward = vn < 0
    tangential = vh - vn * normal
    V[:, hit] = vh - (1.0 + e) * np.minimum(vn, 0.0) * normal - friction * tangential * inward


@dataclass(frozen=True, eq=False)
class PlaneCollider:
    """A solid half-space behind a plane (the ground): particles bounce off its face.

    A particle found at signed distance d < 0 is mirrored to -e d and its normal velocity
    v_n < 0 becomes -e v_n; the tangential velocity of a bouncing particle is scaled by
    (1 - friction). A half-space has no far side to come out of, so no step is too long
    for it: ``thickness`` and ``max_step`` are infinite.
    """

    point: npt.ArrayLike = (0.0, 0.0, 0.0)
    normal: npt.ArrayLike = (0.0, 1.0, 0.0)
    restitution: float = 0.5
    friction: float = 0.0

    thickness = math.inf  # a half-space cannot be tunnelled through
    max_step = math.inf

    def __post_init__(self) -> None:
        object.__setattr__(self, "point", _vec3("point", self.point))
        object.__setattr__(self, "normal", _unit("normal", self.normal))
        object.__setattr__(self, "restitution",
                           float(check_in_range("restitution", self.restitution, 0.0, 1.0)))
        object.__setattr__(self, "friction",
                           float(check_in_range("friction", self.friction, 0.0, 1.0)))

    def signed_distance(self, p: npt.ArrayLike) -> np.ndarray:
        """Distance of points p (n, 3) from the plane, negative behind it; shape (n,)."""
        return (np.asarray(p, dtype=float) - self.point) @ self.normal

    def _collide(self, P, V, prev, alive, blk) -> int:
        n, e = self.normal, self.restitution
        offset = float(self.point @ n)
        m = blk.m
        axis = np.flatnonzero(n)
        if axis.size == 1 and abs(n[axis[0]]) == 1.0:      # axis-aligned: read one row
            a, s = int(axis[0]), float(n[axis[0]])
            row, bound = P[a], P.dtype.type(s * offset)
            # d = s row - offset < 0, in the storage precision; most blocks have no hit
            if (row.min() >= bound) if s > 0 else (row.max() <= bound):
                return 0
            hit_mask = (np.less if s > 0 else np.greater)(row, bound, out=blk.mask[:m])
            if alive is not None:
                hit_mask &= alive
            hit = np.flatnonzero(hit_mask)
            if hit.size:
                self._bounce_axis(P, V, hit, a, s, offset)
            return hit.size
        d = np.dot(n.astype(P.dtype), P, out=blk.scalar[:m])
        d -= offset
        hit_mask = np.less(d, 0.0, out=blk.mask[:m])
        if alive is not None:
            hit_mask &= alive
        hit = np.flatnonzero(hit_mask)
        if hit.size:
            normal = n[:, None]
            dh = d[hit]
            P[:, hit] -= (1.0 + e) * dh * normal
            below = n @ P[:, hit] - offset                 # rounding can leave -1e-16
            P[:, hit] -= np.minimum(below, 0.0) * normal
            _bounce(V, hit, np.broadcast_to(normal, (3, hit.size)), e, self.friction)
        return hit.size

    def _bounce_axis(self, P, V, hit, a, s, offset) -> None:
        """The general fix-up for a normal s e_a (s = ±1), on the rows it changes only."""
        e = self.restitution
        y = P[a, hit]
        y -= (1.0 + e) * (y * s - P.dtype.type(offset)) * s   # mirror to -e d
        y -= np.minimum(y * s - offset, 0.0) * s              # rounding can leave -1e-16
        P[a, hit] = y
        vy = V[a, hit]
        vn = vy * s
        V[a, hit] = vy - (1.0 + e) * np.minimum(vn, 0.0) * s
        if self.friction:                                     # damp the tangential rows
            inward = vn < 0
            for b in range(3):
                if b != a:
                    vb = V[b, hit]
                    V[b, hit] = vb - self.friction * vb * inward


@dataclass(frozen=True, eq=False)
class SphereCollider:
    """A solid ball that particles bounce off.

    Discrete (default): a particle found inside at depth δ = R - |p - c| is put back at
    R + e δ along its radius and its inward normal velocity reflected with restitution e.
    The push goes to the *nearest* surface point, so a particle that went past the centre
    in one step comes out of the far side: a step longer than the radius R (``max_step``)
    can already let a particle fired at the centre through, and one longer than the
    diameter 2R (``thickness``) can jump the ball with no end point inside.
    ``continuous=True`` tests the straight path of each step instead, so a particle that
    crossed the ball between two steps still bounces where it first touched (no
    tunnelling; it costs a few more array passes).
    """

    center: npt.ArrayLike = (0.0, 0.0, 0.0)
    radius: float = 1.0
    restitution: float = 0.5
    friction: float = 0.0
    continuous: bool = False

    def __post_init__(self) -> None:
        object.__setattr__(self, "center", _vec3("center", self.center))
        object.__setattr__(self, "radius", check_positive("radius", self.radius))
        object.__setattr__(self, "restitution",
                           float(check_in_range("restitution", self.restitution, 0.0, 1.0)))
        object.__setattr__(self, "friction",
                           float(check_in_range("friction", self.friction, 0.0, 1.0)))

    @property
    def thickness(self) -> float:
        """The ball's diameter 2R: a longer step can jump it without ending inside."""
        return 2 * self.radius

    @property
    def max_step(self) -> float:
        """Longest move per step that a particle aimed at the centre survives: R (infinite
        for a continuous collider).

        A particle caught inside is pushed to the nearest surface point, which is on the
        side it came from only while it has not passed the centre. A particle entering at
        an angle θ from the inward normal passes the midpoint of its chord after R cos θ,
        so a grazing one can slip out of the far side at any step size, but only sideways.
        """
        return math.inf if self.continuous else self.radius

    def signed_distance(self, p: npt.ArrayLike) -> np.ndarray:
        """Distance of points p (n, 3) from the surface, negative inside; shape (n,)."""
        return np.linalg.norm(np.asarray(p, dtype=float) - self.center, axis=-1) - self.radius

    def _collide(self, P, V, prev, alive, blk) -> int:
        c, R, e = self.center, self.radius, self.restitution
        m = blk.m
        rel, r2 = blk.vec[:, :m], blk.scalar[:m]
        for k in range(3):
            np.subtract(P[k], float(c[k]), out=rel[k])
        np.einsum("cn,cn->n", rel, rel, out=r2)
        mask = np.less(r2, R * R, out=blk.mask[:m])
        if alive is not None:
            mask &= alive
        crossed = np.empty(0, np.intp)
        if self.continuous:                       # segments that entered from outside
            crossed = self._crossed(P, V, prev, alive, blk)
            mask[crossed] = False
        inside = np.flatnonzero(mask)
        if inside.size:
            rel = P[:, inside] - c[:, None]
            r = np.sqrt(np.einsum("ck,ck->k", rel, rel))
            normal = np.divide(rel, r, out=np.zeros_like(rel), where=r > 1e-12)
            normal[1, r <= 1e-12] = 1.0           # at the very centre any way out will do
            P[:, inside] = c[:, None] + normal * (R + e * (R - r))
            _bounce(V, inside, normal, e, self.friction)
        return inside.size + crossed.size

    def _crossed(self, P, V, prev, alive, blk) -> np.ndarray:
        """Bounce the particles whose segment prev -> P entered the ball from outside."""
        c, R, e = self.center, self.radius, self.restitution
        m = blk.m
        step, start = blk.vec2[:, :m], blk.vec[:, :m]
        np.subtract(P, prev, out=step)                            # d = p - prev
        for k in range(3):
            np.subtract(prev[k], float(c[k]), out=start[k])       # s = prev - c
        a = np.einsum("cn,cn->n", step, step)
        b = np.einsum("cn,cn->n", start, step)                    # half of the usual b
        cc = np.einsum("cn,cn->n", start, start) - R * R
        disc = b * b - a * cc
        candidates = (cc > 0) & (disc >= 0) & (b < 0) & (a > 0)
        if alive is not None:
            candidates &= alive
        idx = np.flatnonzero(candidates)
        if idx.size == 0:
            return idx
        tau = (-b[idx] - np.sqrt(disc[idx])) / a[idx]
        hit = tau <= 1.0
        idx, tau = idx[hit], tau[hit]
        if idx.size:
            seg = step[:, idx]
            q = prev[:, idx] + tau * seg                          # first contact
            normal = (q - c[:, None]) / R
            _bounce(V, idx, normal, e, self.friction)
            rest = (1.0 - tau) * seg                              # remaining travel, reflected
            rn = np.einsum("ck,ck->k", rest, normal)
            P[:, idx] = q + rest - (1.0 + e) * np.minimum(rn, 0.0) * normal
        return idx


# --------------------------------------------------------------------------- the system

@dataclass(frozen=True, eq=False)
class ParticleClip:
    """A precomputed run: ``t`` (m,), and per frame ``position`` (m, capacity, 3), ``alive``
    (m, capacity), ``color`` (m, capacity, 3) and ``size`` (m, capacity), float32, for the
    fields recorded (others None). Dead slots have size 0."""

    t: np.ndarray
    position: np.ndarray | None = None
    alive: np.ndarray | None = None
    color: np.ndarray | None = None
    size: np.ndarray | None = None


class ParticleSystem:
    """Particles in fixed-capacity arrays: born by emitters, moved by forces, bounced by colliders.

    Parameters
    ----------
    emitters : sequence of Emitter
    forces : sequence of Gravity, Wind, Attractor, Drag, or callables f(p, v) -> (n, 3)
        Accelerations; a callable of your own is called on the full arrays each step.
    colliders : sequence of PlaneCollider or SphereCollider
    capacity : int, > 0
        Most particles alive at once; births beyond it are dropped (counted in
        ``dropped``, with one warning).
    rng : numpy.random.Generator or int
        All randomness (counts, positions, velocities, lifetimes); same seed, same run.
    dtype : numpy dtype
        float64 (default) or float32 (half the memory traffic, for very large systems).

    Attributes
    ----------
    position, velocity : ndarray, shape (capacity, 3)
        Views of component-major storage (3, capacity), the same objects for the whole run;
        not C-contiguous (``np.ascontiguousarray(ps.position, np.float32)`` for a buffer).
    age, lifetime : ndarray, shape (capacity,)
    alive : ndarray of bool, shape (capacity,)
    source : ndarray of int, shape (capacity,)
        Index of each slot's emitter in ``all_emitters`` (on-death emitters included).
    t : float
        Time simulated so far.

    Examples
    --------
    >>> ps = ParticleSystem([PointEmitter(rate=100.0)], [Gravity()], [], 1000, rng=0)
    >>> _ = ps.step(0.1)
    >>> 0 < ps.n_alive < 40
    True

    Taught in: chapters/15_particles.ipynb
    """

    def __init__(self, emitters: Sequence[Emitter], forces: Sequence[Any] = (),
                 colliders: Sequence[PlaneCollider | SphereCollider] = (),
                 capacity: int = 10_000, rng: np.random.Generator | int | None = None,
                 dtype: npt.DTypeLike = np.float64) -> None:
        if rng is None:
            raise ValueError("`rng` must be a numpy Generator or an integer seed, for example "
                             "np.random.default_rng(0); got None")
        self._rng = _check_rng(rng)
        if isinstance(capacity, bool) or not isinstance(capacity, (int, np.integer)) \
                or capacity < 1:
            raise ValueError(f"`capacity` must be an integer >= 1; got {capacity!r}")
        if capacity > MAX_CAPACITY:
            raise ValueError(f"`capacity` {capacity:,} exceeds the limit {MAX_CAPACITY:,} (raise "
                             "sandbox.particles.MAX_CAPACITY on purpose)")
        self.dtype = np.dtype(dtype)
        if self.dtype not in (np.float32, np.float64):
            raise ValueError(f"`dtype` must be float32 or float64; got {self.dtype}")
        self.emitters = tuple(emitters)
        self.all_emitters: list[Emitter] = []
        for k, em in enumerate(self.emitters):
            if not isinstance(em, Emitter):
                raise ValueError(f"`emitters[{k}]` must be an Emitter; got {type(em).__name__}")
            while em is not None and all(em is not known for known in self.all_emitters):
                self.all_emitters.append(em)
                em = em.on_death
        self._index = {id(em): k for k, em in enumerate(self.all_emitters)}
        self.forces = tuple(forces)
        for k, f in enumerate(self.forces):
            if not (isinstance(f, _Force) or callable(f)):
                raise ValueError(f"`forces[{k}]` must be a force or a callable f(p, v); got "
                                 f"{type(f).__name__}")
        self.colliders = tuple(colliders)
        for k, c in enumerate(self.colliders):
            if not isinstance(c, (PlaneCollider, SphereCollider)):
                raise ValueError(f"`colliders[{k}]` must be a PlaneCollider or SphereCollider; "
                                 f"got {type(c).__name__}")
        self.capacity = int(capacity)
        # component-major storage (3, capacity): every array pass runs along a long row;
        # position and velocity are (capacity, 3) views of it, fixed for the system's life
        self._P = np.zeros((3, capacity), self.dtype)
        self._V = np.zeros((3, capacity), self.dtype)
        self.position = self._P.T
        self.velocity = self._V.T
        self.age = np.zeros(capacity, self.dtype)
        self.lifetime = np.ones(capacity, self.dtype)
        self.alive = np.zeros(capacity, bool)
        self.source = np.zeros(capacity, np.int16 if len(self.all_emitters) < 2**15 else np.int64)
        # a step works through the slots in blocks of _BLOCK_BYTES per row (each block's rows stay in
        # cache while forces, motion and collisions run on them); it skips empty blocks and
        # masks only blocks with dead slots, so it keeps a count of live slots per block
        self._rows = _BLOCK_BYTES // self.dtype.itemsize
        self._block = _Block(min(self._rows, capacity), self.dtype)
        if any(getattr(c, "continuous", False) for c in self.colliders):
            self._block.prev = np.zeros((3, self._block.a0.shape[1]), self.dtype)
        self._block_live = np.zeros(-(-capacity // self._rows), np.int64)
        self._custom = [f for f in self.forces if not isinstance(f, _Force)]
        self._A = np.zeros((3, capacity), self.dtype) if self._custom else None
        self._dead = np.zeros(min(self._rows, capacity), bool)
        self._free = np.arange(capacity - 1, -1, -1, dtype=np.intp)  # a stack of free slots
        self._n_free = capacity
        self._color = np.zeros((capacity, 3), np.float32)
        self._size = np.zeros(capacity, np.float32)
        self.t = 0.0
        self.dropped = 0
        self.born = 0
        self.died = 0
        self.collisions = 0

    @property
    def n_alive(self) -> int:
        """Number of live particles."""
        return self.capacity - self._n_free

    # ------------------------------------------------------------------ births and deaths
    def _spawn(self, em: Emitter, k: int, origins: np.ndarray | None = None,
               base_velocity: np.ndarray | None = None) -> None:
        if k <= 0:
            return
        if k > self._n_free:
            lost = k - self._n_free
            if self.dropped == 0:
                warnings.warn(f"capacity {self.capacity:,} is full: {lost:,} births dropped "
                              "(raise `capacity`; further drops are only counted in `dropped`)",
                              stacklevel=3)
            self.dropped += lost
            k = self._n_free
            if origins is not None:
                origins = origins[:k]
                base_velocity = base_velocity[:k] if base_velocity is not None else None
            if k == 0:
                return
        p, v, life = em.sample(self._rng, k, origins)
        if base_velocity is not None:
            v += base_velocity
        slots = self._free[self._n_free - k:self._n_free][::-1]
        self._n_free -= k
        self.position[slots] = p
        self.velocity[slots] = v
        self.lifetime[slots] = life
        self.age[slots] = 0.0
        self.alive[slots] = True
        self._block_live += np.bincount(slots // self._rows, minlength=self._block_live.size)
        self.source[slots] = self._index[id(em)]
        self.born += k

    def _births(self, dt: float) -> None:
        t0, t1 = self.t, self.t + dt
        for em in self.emitters:
            k = em.count(self._rng, dt) if em.start <= t0 < em.stop else 0
            if em.burst and t0 <= em.start < t1:
                k += em.burst
            self._spawn(em, k)

    def _blocks(self):
        """(lo, hi, alive or None) of the blocks holding live slots; None when all are alive."""
        out = []
        for b, live in enumerate(self._block_live.tolist()):
            if live:
                lo = b * self._rows
                hi = min(lo + self._rows, self.capacity)
                out.append((lo, hi, None if live == hi - lo else self.alive[lo:hi]))
        return out

    def _deaths(self) -> None:
        found = []
        for lo, hi, alive in self._blocks():
            due = np.greater_equal(self.age[lo:hi], self.lifetime[lo:hi], out=self._dead[:hi - lo])
            if alive is not None:
                due &= alive
            if due.any():
                found.append(np.flatnonzero(due) + lo)
        if not found:
            return
        dead = np.concatenate(found)
        spawning = [(k, em.on_death) for k, em in enumerate(self.all_emitters)
                    if em.on_death is not None and em.on_death.burst > 0]
        parents = [(dead[self.source[dead] == k], child) for k, child in spawning]
        bursts = [(child, self.position[mine].astype(float), child.inherit
                   * self.velocity[mine].astype(float)) for mine, child in parents if mine.size]
        self.alive[dead] = False
        self._block_live -= np.bincount(dead // self._rows, minlength=self._block_live.size)
        self.velocity[dead] = 0.0
        self._free[self._n_free:self._n_free + dead.size] = dead
        self._n_free += dead.size
        self.died += dead.size
        for child, where, inherited in bursts:
            self._spawn(child, where.shape[0] * child.burst, np.repeat(where, child.burst, axis=0),
                        np.repeat(inherited, child.burst, axis=0))

    # ------------------------------------------------------------------ one step
    def step(self, dt: float) -> ParticleSystem:
        """Advance by dt: births, deaths, forces and motion, collisions, ageing. Returns self."""
        dt = check_positive("dt", dt)
        self._births(dt)
        self._deaths()
        A = self._A
        if A is not None:                                 # your own forces see every slot
            A.fill(0.0)
            for f in self._custom:
                A += np.asarray(f(self.position, self.velocity), dtype=self.dtype).T
        blk, forces = self._block, [f for f in self.forces if isinstance(f, _Force)]
        for lo, hi, alive in self._blocks():
            P, V = self._P[:, lo:hi], self._V[:, lo:hi]
            blk.start(hi - lo)
            for f in forces:
                f._accumulate(P, blk)
            if A is not None:
                for c in range(3):
                    blk.add_row(c, A[c, lo:hi])
            prev = None
            if blk.prev is not None:
                prev = blk.prev[:, :hi - lo]
                np.copyto(prev, P)
            _integrate(P, V, blk, dt, alive)
            for c in self.colliders:
                self.collisions += c._collide(P, V, prev, alive, blk)
            self.age[lo:hi] += dt                         # a dead slot's age means nothing
        self.t += dt
        return self

    def max_safe_dt(self) -> float:
        """Largest dt with which no particle fired at a discrete collider's centre gets through.

        A discrete sphere collider pushes a particle it finds inside to the nearest surface
        point, so a particle must not pass the centre in one step: the step bound is the
        radius R (``max_step``), not the diameter 2R. Returns the smallest R over the
        fastest live particle's speed; infinity when no collider can be tunnelled through
        (planes, continuous spheres) or nothing moves. Particles that enter at a grazing
        angle θ can still slip out sideways once a step exceeds R cos θ.
        """
        reach = min((c.max_step for c in self.colliders), default=math.inf)
        if not np.isfinite(reach) or self.n_alive == 0:
            return math.inf
        v = self.velocity[self.alive]
        top = float(np.sqrt(np.max(np.einsum("ni,ni->n", v, v))))
        return math.inf if top == 0 else reach / top

    # ------------------------------------------------------------------ attributes over life
    def colors(self) -> np.ndarray:
        """RGB of every slot by its emitter's colour keys at its normalised age; dead slots 0.

        Returns the system's own float32 buffer (capacity, 3), overwritten on each call.
        """
        out = self._color
        out.fill(0.0)
        u = self._life_fraction()
        for k, em in enumerate(self.all_emitters):
            rows = np.flatnonzero(self.alive & (self.source == k))
            if rows.size:
                keys = np.linspace(0.0, 1.0, em.color.shape[0])
                for c in range(3):
                    out[rows, c] = np.interp(u[rows], keys, em.color[:, c])
        return out

    def sizes(self) -> np.ndarray:
        """Size of every slot by its emitter's size keys; dead slots 0 (float32 buffer)."""
        out = self._size
        out.fill(0.0)
        u = self._life_fraction()
        for k, em in enumerate(self.all_emitters):
            rows = np.flatnonzero(self.alive & (self.source == k))
            if rows.size:
                out[rows] = np.interp(u[rows], np.linspace(0.0, 1.0, em.size.shape[0]), em.size)
        return out

    def _life_fraction(self) -> np.ndarray:
        return np.clip(self.age / self.lifetime, 0.0, 1.0)

    # ------------------------------------------------------------------ clips
    def run(self, steps: int, dt: float, record_every: int = 1,
            progress: Callable[[int, int], object] | None = None,
            fields: Sequence[str] = ("position", "alive", "color", "size")) -> ParticleClip:
        """Step ``steps`` times and record a clip (the first frame is the current state).

        Parameters
        ----------
        steps : int, >= 1
        dt : float, > 0
        record_every : int, >= 1
        progress : callable(done, total), optional
            Called after each step.
        fields : sequence of {"position", "alive", "color", "size"}

        Returns
        -------
        ParticleClip
            float32 arrays (alive bool).

        Raises
        ------
        ValueError
            Bad counts or fields, or a clip larger than :data:`MAX_CLIP_BYTES`.
        """
        dt = check_positive("dt", dt)
        for name, value in (("steps", steps), ("record_every", record_every)):
            if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
                raise ValueError(f"`{name}` must be an integer >= 1; got {value!r}")
        widths = {"position": 12, "alive": 1, "color": 12, "size": 4}
        for name in fields:
            if name not in widths:
                raise ValueError(f"`fields` entries must be among {sorted(widths)}; got {name!r}")
        m = steps // record_every + 1
        need = m * self.capacity * sum(widths[f] for f in fields)
        if need > MAX_CLIP_BYTES:
            raise ValueError(f"a clip of {m:,} frames x {self.capacity:,} slots needs "
                             f"{need / 2**20:,.0f} MiB, above the limit "
                             f"{MAX_CLIP_BYTES / 2**20:,.0f} MiB (record fewer frames with "
                             "record_every, fewer fields, or a smaller capacity)")
        shapes = {"position": (3,), "alive": (), "color": (3,), "size": ()}
        store = {f: np.empty((m, self.capacity) + shapes[f], bool if f == "alive" else np.float32)
                 for f in fields}
        t = np.empty(m)

        def record(k: int) -> None:
            t[k] = self.t
            if "position" in store:
                store["position"][k] = self.position
            if "alive" in store:
                store["alive"][k] = self.alive
            if "color" in store:
                store["color"][k] = self.colors()
            if "size" in store:
                store["size"][k] = self.sizes()

        record(0)
        for k in range(1, steps + 1):
            self.step(dt)
            if k % record_every == 0:
                record(k // record_every)
            if progress is not None:
                progress(k, steps)
        return ParticleClip(t, **store)


# --------------------------------------------------------------------------- scenes

_GROUND = PlaneCollider((0.0, 0.0, 0.0), (0.0, 1.0, 0.0), restitution=0.3, friction=0.2)


def fountain(rng: np.random.Generator | int, capacity: int = 20_000,
             rate: float = 2500.0) -> ParticleSystem:
    """A water fountain: a narrow upward cone, gravity, drag, bouncing on the ground.

    Blue drops turning white and shrinking; about ``rate`` x 2.2 s alive in steady state.
    """
    jet = ConeEmitter(position=(0.0, 0.2, 0.0), direction=(0.0, 1.0, 0.0), half_angle=0.12,
                      rate=rate, speed=8.0, speed_sd=0.4, lifetime=2.2, lifetime_sd=0.2,
                      color=((0.25, 0.5, 1.0), (0.6, 0.8, 1.0), (0.95, 0.97, 1.0)),
                      size=(0.08, 0.06, 0.03))
    return ParticleSystem([jet], [Gravity(), Drag(0.1)], [_GROUND], capacity, rng)


def fireworks(rng: np.random.Generator | int, capacity: int = 20_000) -> ParticleSystem:
    """Fireworks: rockets fly up and burst into shells of sparks where they die.

    Three launchers with their own colours; sparks inherit a little of the rocket's
    velocity, fall under gravity and drag, and fade.
    """
    launchers = []
    palette = [((1.0, 0.9, 0.4), (1.0, 0.45, 0.1), (0.3, 0.05, 0.0)),
               ((0.7, 0.9, 1.0), (0.3, 0.5, 1.0), (0.05, 0.05, 0.3)),
               ((1.0, 0.7, 1.0), (0.9, 0.2, 0.7), (0.25, 0.0, 0.2))]
    for k, (x, colours) in enumerate(zip((-6.0, 0.0, 6.0), palette)):
        sparks = PointEmitter(burst=350, speed=6.0, speed_sd=0.8, lifetime=1.8, lifetime_sd=0.4,
                              color=colours, size=(0.12, 0.09, 0.0), inherit=0.3)
        launchers.append(ConeEmitter(
            position=(x, 0.0, 0.0), direction=(0.0, 1.0, 0.0), half_angle=0.2, rate=0.9,
            variance=0.4, start=0.3 * k, speed=16.0, speed_sd=1.5, lifetime=1.3,
            lifetime_sd=0.15, color=((1.0, 1.0, 0.8), (1.0, 0.8, 0.5)), size=(0.08,),
            on_death=sparks))
    return ParticleSystem(launchers, [Gravity(), Drag(0.5)], [_GROUND], capacity, rng)


def smoke(rng: np.random.Generator | int, capacity: int = 20_000) -> ParticleSystem:
    """Smoke: a slow source on the ground, buoyancy and drag, a breeze above y = 3.

    Puffs grow and fade from dark grey to the background's light grey.
    """
    source = SphereEmitter(center=(0.0, 0.3, 0.0), radius=0.3, spread=0.6, rate=800.0,
                           speed=0.6, speed_sd=0.2, lifetime=5.0, lifetime_sd=1.0,
                           velocity=(0.0, 0.8, 0.0),
                           color=((0.25, 0.25, 0.25), (0.5, 0.5, 0.5), (0.85, 0.85, 0.85)),
                           size=(0.2, 0.6, 1.2))
    forces = [Gravity((0.0, 0.5, 0.0)), Drag(0.6),
              Wind((2.5, 0.0, 0.5), box_min=(-20.0, 3.0, -20.0), box_max=(20.0, 30.0, 20.0), k=0.8)]
    return ParticleSystem([source], forces, [_GROUND], capacity, rng)


def figure_17_29(rng: np.random.Generator | int, capacity: int = 20_000) -> ParticleSystem:
    """The chapter's Figure 17.29: a directional source, an obstacle, a local wind past it.

    A cone emitter at (-6, 2, 0) shoots along +x at a ball of radius 1 at (0, 2, 0) (no
    gravity); particles that hit it bounce off; those that clear it enter a box of wind,
    x in [1, 10], whose air moves forward and down, and are blown down to the ground.
    """
    source = ConeEmitter(position=(-6.0, 2.0, 0.0), direction=(1.0, 0.0, 0.0), half_angle=0.3,
                         rate=2000.0, speed=7.0, speed_sd=0.5, lifetime=2.2, lifetime_sd=0.2,
                         color=((1.0, 0.85, 0.3), (0.9, 0.4, 0.2)), size=(0.07,))
    wind = Wind((5.0, -9.0, 0.0), box_min=(1.0, -1.0, -6.0), box_max=(10.0, 8.0, 6.0), k=2.5)
    obstacle = SphereCollider((0.0, 2.0, 0.0), 1.0, restitution=0.6)
    return ParticleSystem([source], [wind], [obstacle, _GROUND], capacity, rng)


def tunnelling_demo(dt: float, continuous: bool = False, speed: float = 40.0,
                    radius: float = 0.25, n: int = 400, rng: np.random.Generator | int = 0
                    ) -> float:
    """Fraction of particles fired straight at a small ball that end up behind it.

    n particles leave (-3, 0, 0) along +x at ``speed`` ± 15 % (sd; no gravity) towards a ball
    of ``radius`` at the origin with restitution 0.5, and fly for 0.3 s in steps of dt.
    Every one should bounce back. With discrete collisions, once ``speed * dt`` exceeds the
    radius R some are caught past the centre and pushed out of the far side, and above the
    diameter 2R some jump the ball outright ("tunnelling"). ``continuous=True`` catches them.

    Examples
    --------
    >>> tunnelling_demo(1 / 480), tunnelling_demo(1 / 30) > 0.3
    (0.0, True)
    """
    dt = check_positive("dt", dt)
    beam = ConeEmitter(position=(-3.0, 0.0, 0.0), direction=(1.0, 0.0, 0.0), half_angle=0.0,
                       burst=n, speed=speed, speed_sd=0.15 * speed, lifetime=10.0)
    ball = SphereCollider((0.0, 0.0, 0.0), radius, restitution=0.5, continuous=continuous)
    ps = ParticleSystem([beam], [], [ball], n, rng)
    for _ in range(int(math.ceil(0.3 / dt))):
        ps.step(dt)
    return float(np.mean(ps.position[ps.alive, 0] > radius))
