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

The parts live in modules of their own, re-exported here so that
``sandbox.particles.system`` stays the one import: :mod:`sandbox.particles.emitters` (births),
:mod:`sandbox.particles.forces` (forces and the blocked a = a0 - K v update) and
:mod:`sandbox.particles.colliders` (bounces and tunnelling bounds); this module holds
the system that steps them, its clips and the scenes.

Conventions: y up, seconds, SI-like units (m, m/s); forces are given per unit mass
(accelerations); angles in radians; colours RGB in [0, 1]. Coordinates, speeds, rates,
times and strengths are finite real numbers of magnitude at most 1e100 (positive ones at
least 1e-100). Resource guards, each raised on purpose by assigning the module constant:
:data:`MAX_CAPACITY` slots, :data:`MAX_STEPS` steps and :data:`MAX_SLOT_STEPS` slot-steps
per run (and per :func:`tunnelling_demo`), :data:`MAX_CLIP_BYTES` of clip, and
:data:`MAX_BURST` particles per burst (read where it is defined,
``sandbox.particles.emitters``).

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

from ..checks import check_int
from ..vectors import bounded_positive, check_rng_arg, row_norms
from .colliders import PlaneCollider, SphereCollider
from .emitters import ConeEmitter, Emitter, PointEmitter, SphereEmitter
from .forces import Drag, Gravity, Wind, _Block, _Force, _integrate

__all__ = [
    "MAX_CAPACITY",
    "MAX_CLIP_BYTES",
    "MAX_SLOT_STEPS",
    "MAX_STEPS",
    "ParticleClip",
    "ParticleSystem",
    "figure_17_29",
    "fireworks",
    "fountain",
    "smoke",
    "tunnelling_demo",
]

MAX_CAPACITY = 20_000_000
"""Largest capacity accepted; raise it (``sandbox.particles.system.MAX_CAPACITY = ...``) on purpose."""
MAX_CLIP_BYTES = 1 << 30
"""Largest clip :meth:`ParticleSystem.run` records; raise it on purpose."""
MAX_STEPS = 1_000_000
"""Most steps one :meth:`ParticleSystem.run` or :func:`tunnelling_demo` takes; raise it
(``sandbox.particles.system.MAX_STEPS = ...``) on purpose."""
MAX_SLOT_STEPS = 10_000_000_000
"""Most slot-steps (steps times capacity) one run takes, a bound on its work; raise it
(``sandbox.particles.system.MAX_SLOT_STEPS = ...``) on purpose."""


def _check_steps(name: str, steps: object, slots: int, what: str = "") -> int:
    """Steps of a run over ``slots`` slots, within :data:`MAX_STEPS` and :data:`MAX_SLOT_STEPS`."""
    steps = check_int(
        name,
        steps,
        low=1,
        high=MAX_STEPS,
        hint=f"{what} (raise sandbox.particles.system.MAX_STEPS on purpose)",
    )
    if steps * slots > MAX_SLOT_STEPS:
        raise ValueError(
            f"`{name}` = {steps:,} steps of {slots:,} slots{what} is "
            f"{steps * slots:,} slot-steps, above the limit {MAX_SLOT_STEPS:,} "
            "(take fewer steps or a smaller capacity, or raise "
            "sandbox.particles.system.MAX_SLOT_STEPS on purpose)"
        )
    return steps


def _sequence(name: str, value: object) -> tuple:
    if isinstance(value, (str, bytes)) or not isinstance(value, (Sequence, set, frozenset)):
        raise ValueError(
            f"`{name}` must be a sequence (a list or a tuple); got {type(value).__name__}"
        )
    return tuple(value)


_BLOCK_BYTES = 1 << 17
"""Bytes of one component row of the block a step processes at a time (16,384 float64
slots): small enough that a block's rows and scratch stay in a core's cache, large enough
that numpy's per-call cost is small beside the work."""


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

    def __init__(
        self,
        emitters: Sequence[Emitter],
        forces: Sequence[Any] = (),
        colliders: Sequence[PlaneCollider | SphereCollider] = (),
        capacity: int = 10_000,
        rng: np.random.Generator | int | None = None,
        dtype: npt.DTypeLike = np.float64,
    ) -> None:
        self._rng = check_rng_arg(rng)
        capacity = check_int(
            "capacity",
            capacity,
            low=1,
            high=MAX_CAPACITY,
            hint=" (raise sandbox.particles.system.MAX_CAPACITY on purpose)",
        )
        try:
            self.dtype = np.dtype(dtype) if dtype is not None else None
        except TypeError:
            self.dtype = None
        if self.dtype not in (np.float32, np.float64):
            raise ValueError(f"`dtype` must be float32 or float64; got {dtype!r}")
        self.emitters = _sequence("emitters", emitters)
        self.all_emitters: list[Emitter] = []
        for k, em in enumerate(self.emitters):
            if not isinstance(em, Emitter):
                raise ValueError(f"`emitters[{k}]` must be an Emitter; got {type(em).__name__}")
            while em is not None and all(em is not known for known in self.all_emitters):
                self.all_emitters.append(em)
                em = em.on_death
        self._index = {id(em): k for k, em in enumerate(self.all_emitters)}
        self.forces = _sequence("forces", forces)
        for k, f in enumerate(self.forces):
            if not (isinstance(f, _Force) or callable(f)):
                raise ValueError(
                    f"`forces[{k}]` must be a force or a callable f(p, v); got {type(f).__name__}"
                )
        self.colliders = _sequence("colliders", colliders)
        for k, c in enumerate(self.colliders):
            if not isinstance(c, (PlaneCollider, SphereCollider)):
                raise ValueError(
                    f"`colliders[{k}]` must be a PlaneCollider or SphereCollider; "
                    f"got {type(c).__name__}"
                )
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
    def _spawn(
        self,
        em: Emitter,
        k: int,
        parents: np.ndarray | None = None,
        parent_velocity: np.ndarray | None = None,
    ) -> None:
        """Give birth to k particles of ``em``; with ``parents`` (q, 3), ``em.burst`` at each
        parent in turn (k = q * burst), inheriting ``parent_velocity`` (q, 3).

        Births beyond the free slots are dropped before anything is drawn or allocated, so
        that a huge count costs no more than the capacity.
        """
        if k <= 0:
            return
        if k > self._n_free:
            lost = k - self._n_free
            if self.dropped == 0:
                warnings.warn(
                    f"capacity {self.capacity:,} is full: {lost:,} births dropped "
                    "(raise `capacity`; further drops are only counted in `dropped`)",
                    stacklevel=3,
                )
            self.dropped += lost
            k = self._n_free
            if k == 0:
                return
        origins = base_velocity = None
        if parents is not None:
            which = np.arange(k) // em.burst  # parent of each birth, in turn
            origins = parents[which]
            base_velocity = parent_velocity[which]
        p, v, life = em._sample(self._rng, k, origins)
        if base_velocity is not None:
            v += base_velocity
        slots = self._free[self._n_free - k : self._n_free][::-1]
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
            k = em._count(self._rng, dt) if em.start <= t0 < em.stop else 0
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
            due = np.greater_equal(self.age[lo:hi], self.lifetime[lo:hi], out=self._dead[: hi - lo])
            if alive is not None:
                due &= alive
            if due.any():
                found.append(np.flatnonzero(due) + lo)
        if not found:
            return
        dead = np.concatenate(found)
        spawning = [
            (k, em.on_death)
            for k, em in enumerate(self.all_emitters)
            if em.on_death is not None and em.on_death.burst > 0
        ]
        parents = [(dead[self.source[dead] == k], child) for k, child in spawning]
        bursts = [
            (
                child,
                self.position[mine].astype(float),
                child.inherit * self.velocity[mine].astype(float),
            )
            for mine, child in parents
            if mine.size
        ]
        self.alive[dead] = False
        self._block_live -= np.bincount(dead // self._rows, minlength=self._block_live.size)
        self.velocity[dead] = 0.0
        self._free[self._n_free : self._n_free + dead.size] = dead
        self._n_free += dead.size
        self.died += dead.size
        for child, where, inherited in bursts:
            self._spawn(child, where.shape[0] * child.burst, where, inherited)

    # ------------------------------------------------------------------ one step
    def step(self, dt: float) -> ParticleSystem:
        """Advance by dt: births, deaths, forces and motion, collisions, ageing. Returns self.

        ``dt`` is a finite positive time in [1e-100, 1e100] s.
        """
        dt = bounded_positive("dt", dt)
        self._births(dt)
        self._deaths()
        A = self._A
        if A is not None:  # your own forces see every slot
            A.fill(0.0)
            for f in self._custom:
                A += self._custom_acceleration(f).T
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
                prev = blk.prev[:, : hi - lo]
                np.copyto(prev, P)
            _integrate(P, V, blk, dt, alive)
            for c in self.colliders:
                self.collisions += c._collide(P, V, prev, alive, blk)
            self.age[lo:hi] += dt  # a dead slot's age means nothing
        self.t += dt
        return self

    def _custom_acceleration(self, f: Callable) -> np.ndarray:
        """What a force of your own returns, checked: real numbers of shape (capacity, 3)."""
        a = np.asarray(f(self.position, self.velocity))
        if a.dtype.kind not in "iuf" or a.shape != (self.capacity, 3):
            k = self.forces.index(f)
            raise ValueError(
                f"`forces[{k}]` must return real accelerations of shape "
                f"({self.capacity}, 3); got {a.dtype} of shape {a.shape}"
            )
        return a.astype(self.dtype, copy=False)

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
        top = float(np.max(row_norms(self.velocity[self.alive].astype(float))))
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
    def run(
        self,
        steps: int,
        dt: float,
        record_every: int = 1,
        progress: Callable[[int, int], object] | None = None,
        fields: Sequence[str] = ("position", "alive", "color", "size"),
    ) -> ParticleClip:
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
            Bad counts or fields, more than :data:`MAX_STEPS` steps or :data:`MAX_SLOT_STEPS`
            slot-steps, or a clip larger than :data:`MAX_CLIP_BYTES`; all checked before the
            first step.
        """
        dt = bounded_positive("dt", dt)
        steps = _check_steps("steps", steps, self.capacity)
        record_every = check_int("record_every", record_every, low=1)
        if progress is not None and not callable(progress):
            raise ValueError(
                f"`progress` must be None or a callable(done, total); got {type(progress).__name__}"
            )
        widths = {"position": 12, "alive": 1, "color": 12, "size": 4}
        fields = _sequence("fields", fields) if not isinstance(fields, str) else (fields,)
        for name in fields:
            if name not in widths:
                raise ValueError(f"`fields` entries must be among {sorted(widths)}; got {name!r}")
        m = steps // record_every + 1
        need = m * self.capacity * sum(widths[f] for f in fields)
        if need > MAX_CLIP_BYTES:
            raise ValueError(
                f"a clip of {m:,} frames x {self.capacity:,} slots needs "
                f"{need / 2**20:,.0f} MiB, above the limit "
                f"{MAX_CLIP_BYTES / 2**20:,.0f} MiB (record fewer frames with "
                "record_every, fewer fields, or a smaller capacity)"
            )
        shapes = {"position": (3,), "alive": (), "color": (3,), "size": ()}
        store = {
            f: np.empty((m, self.capacity) + shapes[f], bool if f == "alive" else np.float32)
            for f in fields
        }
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


def fountain(
    rng: np.random.Generator | int, capacity: int = 20_000, rate: float = 2500.0
) -> ParticleSystem:
    """A water fountain: a narrow upward cone, gravity, drag, bouncing on the ground.

    Blue drops turning white and shrinking; about ``rate`` x 2.2 s alive in steady state.
    """
    capacity = check_int(
        "capacity",
        capacity,
        low=1,
        high=MAX_CAPACITY,
        hint=" (raise sandbox.particles.system.MAX_CAPACITY on purpose)",
    )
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
    return ParticleSystem([jet], [Gravity(), Drag(0.1)], [_GROUND], capacity, rng)


def fireworks(rng: np.random.Generator | int, capacity: int = 20_000) -> ParticleSystem:
    """Fireworks: rockets fly up and burst into shells of sparks where they die.

    Three launchers with their own colours; sparks inherit a little of the rocket's
    velocity, fall under gravity and drag, and fade.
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
    return ParticleSystem(launchers, [Gravity(), Drag(0.5)], [_GROUND], capacity, rng)


def smoke(rng: np.random.Generator | int, capacity: int = 20_000) -> ParticleSystem:
    """Smoke: a slow source on the ground, buoyancy and drag, a breeze above y = 3.

    Puffs grow and fade from dark grey to the background's light grey.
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
    return ParticleSystem([source], forces, [_GROUND], capacity, rng)


def figure_17_29(rng: np.random.Generator | int, capacity: int = 20_000) -> ParticleSystem:
    """The chapter's Figure 17.29: a directional source, an obstacle, a local wind past it.

    A cone emitter at (-6, 2, 0) shoots along +x at a ball of radius 1 at (0, 2, 0) (no
    gravity); particles that hit it bounce off; those that clear it enter a box of wind,
    x in [1, 10], whose air moves forward and down, and are blown down to the ground.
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
    return ParticleSystem([source], [wind], [obstacle, _GROUND], capacity, rng)


def tunnelling_demo(
    dt: float,
    continuous: bool = False,
    speed: float = 40.0,
    radius: float = 0.25,
    n: int = 400,
    rng: np.random.Generator | int = 0,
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
    dt = bounded_positive("dt", dt)
    n = check_int(
        "n",
        n,
        low=1,
        high=MAX_CAPACITY,
        hint=" (raise sandbox.particles.system.MAX_CAPACITY on purpose)",
    )
    steps = _check_steps("dt", math.ceil(0.3 / dt), n, f" (0.3 s in steps of dt = {dt:g})")
    beam = ConeEmitter(
        position=(-3.0, 0.0, 0.0),
        direction=(1.0, 0.0, 0.0),
        half_angle=0.0,
        burst=n,
        speed=bounded_positive("speed", speed),
        speed_sd=0.15 * speed,
        lifetime=10.0,
    )
    ball = SphereCollider((0.0, 0.0, 0.0), radius, restitution=0.5, continuous=continuous)
    ps = ParticleSystem([beam], [], [ball], n, rng)
    for _ in range(steps):
        ps.step(dt)
    return float(np.mean(ps.position[ps.alive, 0] > radius))
