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

The state lives in arrays of fixed ``capacity`` with an ``alive`` mask: births fill free
slots taken from a preallocated free list, deaths return them, and every per-step
computation writes into preallocated scratch buffers. So a step allocates nothing that
grows with the capacity, and ``system.positions`` is the same array object for the whole
run (a renderer can keep a view of it).

Motion: with the acceleration a at the start of a step, p += v dt + a dt²/2 and
v += a dt, which is exact for a constant force (the ballistic parabola).

Tunnelling: collisions are detected at the end of each step (discrete), and a particle
found inside a sphere of radius R is pushed out to the nearest surface point. A particle
aimed at the centre that moves more than R in one step can be found past the centre and
is then pushed out of the far side; one that moves more than the diameter 2R can jump the
ball with no end position inside. So the safe step is R / v, not 2R / v
(:meth:`ParticleSystem.max_safe_dt`); :func:`sandbox.particles.scenes.tunnelled_fraction`
shows both, and ``SphereCollider(continuous=True)`` tests the whole segment of each step
instead. A plane collider bounds a half-space, which has no far side: no step tunnels
through it.

Speed: a step runs through the slots in blocks (forces, motion and collisions on one block
before the next; :func:`sandbox.vectors.row_blocks` with :data:`STEP_BUDGET`), with every
force written as a = a0 - K v so that gravity, drag and wind cost one fused update; empty
blocks are skipped and a block with no particle behind a plane skips the collision fix-up.
That engine is :mod:`sandbox.particles._kernel`.

The parts live in modules of their own, all re-exported by :mod:`sandbox.particles`:
:mod:`~sandbox.particles.emitters` (births), :mod:`~sandbox.particles.forces` (forces),
:mod:`~sandbox.particles.colliders` (bounces and tunnelling bounds) and
:mod:`~sandbox.particles.scenes` (fountain, fireworks, smoke ...); this module holds the
system that steps them and its clips.

The simulation contract, shared with :class:`sandbox.flocking.Flock`: the state is
``positions`` and ``velocities`` (capacity, 3) at time ``t``; ``step(dt)`` advances it and
returns the system; ``run(steps, dt, record_every=1, progress=None)`` records a clip whose
fields hold, frame by frame, the attributes of the same name (``positions``, ``alive``,
``colors()``, ``sizes()``); ``rng``, a numpy Generator or an integer seed, is a required
argument.

Conventions: y up, seconds, SI-like units (m, m/s); forces are given per unit mass
(accelerations); angles in radians; colours RGB in [0, 1]. Coordinates, speeds, rates,
times and strengths are finite real numbers of magnitude at most 1e100 (positive ones at
least 1e-100). Resource guards, each raised on purpose by assigning the module constant:
:data:`MAX_CAPACITY` slots, :data:`MAX_STEPS` steps and :data:`MAX_SLOT_STEPS` slot-steps
per run (and per tunnelling experiment), :data:`MAX_CLIP_BYTES` of clip, and
:data:`~sandbox.particles.emitters.MAX_BURST` particles per burst (read where it is
defined, ``sandbox.particles.emitters``).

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

from ..checks import check_int, check_rng
from ..stepping import check_progress, run_recorded
from ..vectors import bounded_positive, check_frames, row_blocks, row_norms
from . import _kernel
from .colliders import PlaneCollider, SphereCollider
from .emitters import Emitter

__all__ = [
    "MAX_CAPACITY",
    "MAX_CLIP_BYTES",
    "MAX_SLOT_STEPS",
    "MAX_STEPS",
    "ParticleClip",
    "ParticleSystem",
]

MAX_CAPACITY = 20_000_000
"""Largest capacity accepted; raise it (``sandbox.particles.system.MAX_CAPACITY = ...``) on
purpose."""
MAX_CLIP_BYTES = 1 << 30
"""Largest clip :meth:`ParticleSystem.run` records; raise it on purpose."""
MAX_STEPS = 1_000_000
"""Most steps one :meth:`ParticleSystem.run` or tunnelling experiment takes; raise it
(``sandbox.particles.system.MAX_STEPS = ...``) on purpose."""
MAX_SLOT_STEPS = 10_000_000_000
"""Most slot-steps (steps times capacity) one run takes, a bound on its work; raise it
(``sandbox.particles.system.MAX_SLOT_STEPS = ...``) on purpose."""
STEP_BUDGET = 1 << 21
"""Bytes of scratch one block of a step holds (2 MiB: 16,384 float64 or 32,768 float32 slots
of :data:`sandbox.particles._kernel.SCRATCH_ROWS` rows). Eight times the shared
:data:`sandbox.vectors.BLOCK_BYTES`: a step makes a few dozen numpy calls per block, and
smaller blocks pay that cost more often than the cache repays it."""

#: Bytes per slot of each field a clip can record.
_FIELD_BYTES = {"positions": 12, "alive": 1, "colors": 12, "sizes": 4}


def check_capacity(name: str, value: object) -> int:
    """A number of slots in [1, :data:`MAX_CAPACITY`] (read at the call); or raise."""
    return check_int(
        name,
        value,
        low=1,
        high=MAX_CAPACITY,
        hint=" (raise sandbox.particles.system.MAX_CAPACITY on purpose)",
    )


def check_steps(name: str, steps: object, slots: int, what: str = "") -> int:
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


# --------------------------------------------------------------------------- the clip


@dataclass(frozen=True, eq=False, init=False)
class ParticleClip:
    """A recorded run: m frames at times ``t`` of a system's slots, checked when it is made.

    Each field holds, frame by frame, the system's attribute of the same name, for the
    fields recorded (the others are None).

    Parameters
    ----------
    t : array-like, shape (m,)
        Times (s), non-decreasing.
    positions : array-like, shape (m, capacity, 3), optional
        float32; a dead slot keeps the position where it died.
    alive : array-like of bool, shape (m, capacity), optional
    colors : array-like, shape (m, capacity, 3), optional
        float32 RGB in [0, 1]; dead slots 0.
    sizes : array-like, shape (m, capacity), optional
        float32, >= 0; dead slots 0.

    Examples
    --------
    >>> clip = ParticleClip([0.0, 0.1], alive=[[True, False], [True, True]])
    >>> clip.alive.sum(axis=1).tolist(), clip.positions is None
    ([1, 2], True)
    """

    t: np.ndarray
    positions: np.ndarray | None
    alive: np.ndarray | None
    colors: np.ndarray | None
    sizes: np.ndarray | None

    def __init__(
        self,
        t: npt.ArrayLike,
        positions: npt.ArrayLike | None = None,
        alive: npt.ArrayLike | None = None,
        colors: npt.ArrayLike | None = None,
        sizes: npt.ArrayLike | None = None,
    ) -> None:
        times = check_frames("t", t, (None,))
        if times.size == 0 or np.any(np.diff(times) < 0):
            raise ValueError(f"`t` must hold at least one time, non-decreasing; got {times}")
        m, slots = times.size, None
        set_ = object.__setattr__
        set_(self, "t", times)
        for name, value, tail, dtype in (
            ("positions", positions, (3,), np.float32),
            ("alive", alive, (), bool),
            ("colors", colors, (3,), np.float32),
            ("sizes", sizes, (), np.float32),
        ):
            arr = None if value is None else check_frames(name, value, (m, slots, *tail), dtype)
            if arr is not None:
                slots = arr.shape[1]
            set_(self, name, arr)
        colors, sizes = self.colors, self.sizes
        if colors is not None and colors.size and not 0 <= colors.min() <= colors.max() <= 1:
            raise ValueError(
                f"`colors` must lie in [0, 1]; got {colors.min():g} to {colors.max():g}"
            )
        if sizes is not None and sizes.size and sizes.min() < 0:
            raise ValueError(f"`sizes` must be non-negative; got {sizes.min():g}")


# --------------------------------------------------------------------------- the system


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
    positions, velocities : ndarray, shape (capacity, 3)
        Views of component-major storage (3, capacity), the same objects for the whole run;
        not C-contiguous (``np.ascontiguousarray(ps.positions, np.float32)`` for a buffer).
    age, lifetime : ndarray, shape (capacity,)
    alive : ndarray of bool, shape (capacity,)
    source : ndarray of int, shape (capacity,)
        Index of each slot's emitter in ``all_emitters`` (on-death emitters included).
    t : float
        Time simulated so far.
    born, died, dropped, collisions : int
        Counts since the start.

    Examples
    --------
    >>> from sandbox.particles import Gravity, PointEmitter
    >>> ps = ParticleSystem([PointEmitter(rate=100.0)], [Gravity()], [], 1000, rng=0)
    >>> _ = ps.step(0.1)
    >>> 0 < ps.n_alive < 40
    True

    Taught in: chapters/15_particles.ipynb
    """

    def __init__(
        self,
        emitters: Sequence[Emitter],
        forces: Sequence[Any],
        colliders: Sequence[PlaneCollider | SphereCollider],
        capacity: int,
        rng: np.random.Generator | int,
        dtype: npt.DTypeLike = np.float64,
    ) -> None:
        self._rng = check_rng("rng", rng)
        capacity = check_capacity("capacity", capacity)
        self.dtype = self._check_dtype(dtype)
        self._check_parts(emitters, forces, colliders)
        self.capacity = capacity
        self._allocate(capacity)
        self.t = 0.0
        self.dropped = 0
        self.born = 0
        self.died = 0
        self.collisions = 0

    @staticmethod
    def _check_dtype(dtype: Any) -> np.dtype:
        try:
            checked = None if dtype is None else np.dtype(dtype)
        except TypeError:
            checked = None
        if checked is None or checked not in (np.float32, np.float64):
            raise ValueError(f"`dtype` must be float32 or float64; got {dtype!r}")
        return checked

    def _check_parts(self, emitters: object, forces: object, colliders: object) -> None:
        """Check and keep the emitters (with their on-death chains), forces and colliders."""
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
            if not (isinstance(f, _kernel.FORCES) or callable(f)):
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

    def _allocate(self, capacity: int) -> None:
        """The state, the free list and the step's scratch, once for the system's life."""
        dtype = self.dtype
        # component-major storage (3, capacity): every array pass runs along a long row;
        # positions and velocities are (capacity, 3) views of it, fixed for the system's life
        self._P = np.zeros((3, capacity), dtype)
        self._V = np.zeros((3, capacity), dtype)
        self.positions = self._P.T
        self.velocities = self._V.T
        self.age = np.zeros(capacity, dtype)
        self.lifetime = np.ones(capacity, dtype)
        self.alive = np.zeros(capacity, bool)
        self.source = np.zeros(capacity, np.int16 if len(self.all_emitters) < 2**15 else np.int64)
        # a step works through the slots in blocks (each block's rows stay near the CPU
        # while forces, motion and collisions run on them); it skips empty blocks and masks
        # only blocks with dead slots, so it keeps a count of live slots per block
        row_bytes = _kernel.SCRATCH_ROWS * dtype.itemsize
        self._slices = list(row_blocks(capacity, row_bytes, STEP_BUDGET))
        self._rows = self._slices[0].stop
        self._block = _kernel.Block(self._rows, dtype)
        if any(getattr(c, "continuous", False) for c in self.colliders):
            self._block.prev = np.zeros((3, self._rows), dtype)
        self._block_live = np.zeros(len(self._slices), np.int64)
        self._builtin = [f for f in self.forces if isinstance(f, _kernel.FORCES)]
        self._custom = [f for f in self.forces if not isinstance(f, _kernel.FORCES)]
        self._A = np.zeros((3, capacity), dtype) if self._custom else None
        self._dead = np.zeros(self._rows, bool)
        self._free = np.arange(capacity - 1, -1, -1, dtype=np.intp)  # a stack of free slots
        self._n_free = capacity
        self._color = np.zeros((capacity, 3), np.float32)
        self._size = np.zeros(capacity, np.float32)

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
        if parents is not None and parent_velocity is not None:
            which = np.arange(k) // em.burst  # parent of each birth, in turn
            origins = parents[which]
            base_velocity = parent_velocity[which]
        p, v, life = em.sample(self._rng, k, origins)
        if base_velocity is not None:
            v += base_velocity
        slots = self._free[self._n_free - k : self._n_free][::-1]
        self._n_free -= k
        self.positions[slots] = p
        self.velocities[slots] = v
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

    def _blocks(self) -> list[tuple[int, int, np.ndarray | None]]:
        """(lo, hi, alive or None) of the blocks holding live slots; None when all are alive."""
        out = []
        for b, live in enumerate(self._block_live.tolist()):
            if live:
                lo, hi = self._slices[b].start, self._slices[b].stop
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
                self.positions[mine].astype(float),
                child.inherit * self.velocities[mine].astype(float),
            )
            for mine, child in parents
            if mine.size
        ]
        self.alive[dead] = False
        self._block_live -= np.bincount(dead // self._rows, minlength=self._block_live.size)
        self.velocities[dead] = 0.0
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
        blk = self._block
        for lo, hi, alive in self._blocks():
            P, V = self._P[:, lo:hi], self._V[:, lo:hi]
            blk.start(hi - lo)
            for f in self._builtin:
                _kernel.accumulate(f, P, blk)
            if A is not None:
                for c in range(3):
                    blk.add_row(c, A[c, lo:hi])
            prev = None
            if blk.prev is not None:
                prev = blk.prev[:, : hi - lo]
                np.copyto(prev, P)
            _kernel.integrate(P, V, blk, dt, alive)
            for c in self.colliders:
                self.collisions += _kernel.collide(c, P, V, prev, alive, blk)
            self.age[lo:hi] += dt  # a dead slot's age means nothing
        self.t += dt
        return self

    def _custom_acceleration(self, f: Callable) -> np.ndarray:
        """What a force of your own returns, checked: real numbers of shape (capacity, 3)."""
        a = np.asarray(f(self.positions, self.velocities))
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
        top = float(np.max(row_norms(self.velocities[self.alive].astype(float))))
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
        fields: Sequence[str] = ("positions", "alive", "colors", "sizes"),
    ) -> ParticleClip:
        """Step ``steps`` times and record a clip (the first frame is the current state).

        Parameters
        ----------
        steps : int, >= 1
        dt : float, > 0
        record_every : int, >= 1
        progress : callable(done, total), optional
            Called after each step.
        fields : sequence of {"positions", "alive", "colors", "sizes"}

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
        steps = check_steps("steps", steps, self.capacity)
        record_every = check_int("record_every", record_every, low=1)
        check_progress(progress)
        m = steps // record_every + 1
        store = self._clip_store(m, fields)
        t = np.empty(m)
        read: dict[str, Callable[[], np.ndarray]] = {
            "positions": lambda: self.positions,
            "alive": lambda: self.alive,
            "colors": self.colors,
            "sizes": self.sizes,
        }

        def record(k: int) -> None:
            t[k] = self.t
            for name, frames in store.items():
                frames[k] = read[name]()

        run_recorded(self.step, record, steps, dt, record_every, progress)
        return ParticleClip(t, **store)

    def _clip_store(self, m: int, fields: object) -> dict[str, np.ndarray]:
        """Empty frames (m, capacity, ...) for the fields asked for, within the memory guard."""
        names = (fields,) if isinstance(fields, str) else _sequence("fields", fields)
        for name in names:
            if name not in _FIELD_BYTES:
                raise ValueError(
                    f"`fields` entries must be among {sorted(_FIELD_BYTES)}; got {name!r}"
                )
        need = m * self.capacity * sum(_FIELD_BYTES[f] for f in names)
        if need > MAX_CLIP_BYTES:
            raise ValueError(
                f"a clip of {m:,} frames x {self.capacity:,} slots needs "
                f"{need / 2**20:,.0f} MiB, above the limit "
                f"{MAX_CLIP_BYTES / 2**20:,.0f} MiB (record fewer frames with "
                "record_every, fewer fields, or a smaller capacity)"
            )
        tail = {"positions": (3,), "alive": (), "colors": (3,), "sizes": ()}
        return {
            f: np.empty((m, self.capacity, *tail[f]), bool if f == "alive" else np.float32)
            for f in names
        }
