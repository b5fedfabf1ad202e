"""Forces on particles, and the blocked accumulation a step moves them with (§17.7).

Forces are given per unit mass (as accelerations): uniform gravity (:class:`Gravity`),
linear air drag (:class:`Drag`), a wind field confined to an axis-aligned box that drags
particles towards the air's velocity (:class:`Wind`), and a softened centre of attraction
or repulsion (:class:`Attractor`). ``force.acceleration(p, v)`` evaluates one on arrays,
for plots and tests.

For stepping, every force is written in the form a = a0 - K v and added into a
:class:`_Block`, the scratch of one cache-sized block of slots, so that any mix of
gravity, drag and wind costs one fused update (:func:`_integrate`: p += v dt + a dt²/2,
v += a dt with a held at its start-of-step value, exact for a constant force). Parts that
are the same over the whole block are kept as numbers, parts that vary as rows; a wind box
is tested against the block's extent first, so a block wholly inside or outside it needs
no per-slot test.

Conventions: y up, seconds, SI-like units; the block works on component-major arrays
(3, m), like the particle system's storage; the public ``acceleration`` takes and returns
(n, 3). Coordinates and parameters are finite, of magnitude at most 1e100; a wind box may
be open (infinite bounds).

References
----------
Reeves, W. T. (1983). Particle systems - a technique for modeling a class of fuzzy
objects. ACM Transactions on Graphics 2(2), 91-108.

Taught in: chapters/15_particles.ipynb
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ..vectors import bounded_positive, bounded_real, check_points, check_vec3

__all__ = ["Attractor", "Drag", "Gravity", "Wind"]

_MIN_SOFTENING = 1e-100
_MAX_SOFTENING = 1e100


def _bound(name: str, value: npt.ArrayLike) -> np.ndarray:
    """A box bound, shape (3,): real numbers, infinite to leave an axis open, never NaN."""
    if isinstance(value, (str, bytes)):
        raise ValueError(f"`{name}` must be 3 real numbers; got {value!r}")
    raw = np.asarray(value)
    if raw.dtype.kind not in "iuf" or raw.shape != (3,):
        raise ValueError(
            f"`{name}` must be 3 real numbers (infinite to leave an axis open); got {value!r}"
        )
    arr = raw.astype(float)
    if np.isnan(arr).any():
        raise ValueError(f"`{name}` must not be NaN; got {arr.tolist()}")
    return arr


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
        return self._pool[self._used - 1][: self.m]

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
            out += np.multiply(x, s, out=self.tmp[: self.m])
        return out

    def acceleration(self, V: np.ndarray) -> np.ndarray:
        """a0 - K v as a new (3, m) array (for plots and tests, not for stepping)."""
        K = self.k_const + sum(x * s for x, s in self.k_terms)
        A = -K * V
        for c in range(3):
            A[c] += self.const[c] + sum(x * s for x, s in self.terms[c])
        return A


def _integrate(
    P: np.ndarray, V: np.ndarray, blk: _Block, dt: float, alive: np.ndarray | None
) -> None:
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
    if blk.k_terms:  # c1 = 1 - K dt, c2 = dt - K dt²/2 slot by slot
        x, s = blk.k_terms[0] if len(blk.k_terms) == 1 else (blk._sum(blk.k_terms, blk.k[:m]), 1.0)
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
        p = check_points("p", p)
        v = check_points("v", v, p.shape[0])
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
        object.__setattr__(self, "g", check_vec3("g", self.g))

    def _accumulate(self, P, blk):
        blk.add_const(self.g)


@dataclass(frozen=True, eq=False)
class Drag(_Force):
    """Linear air resistance: a = -k v."""

    k: float = 0.5

    def __post_init__(self) -> None:
        object.__setattr__(self, "k", bounded_positive("k", self.k, strict=False))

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
        object.__setattr__(self, "velocity", check_vec3("velocity", self.velocity))
        lo, hi = _bound("box_min", self.box_min), _bound("box_max", self.box_max)
        if np.any(lo >= hi):
            raise ValueError(
                f"`box_min` must be below `box_max` on every axis; got "
                f"{lo.tolist()} and {hi.tolist()}"
            )
        object.__setattr__(self, "box_min", lo)
        object.__setattr__(self, "box_max", hi)
        object.__setattr__(self, "k", bounded_positive("k", self.k, strict=False))

    def inside(self, p: npt.ArrayLike) -> np.ndarray:
        """Which of the points p (n, 3) are inside the box, shape (n,).

        Examples
        --------
        >>> Wind((1, 0, 0), box_min=(0, 0, 0), box_max=(1, 1, 1)).inside([[0.5, 0.5, 0.5],
        ...                                                            [2.0, 0.5, 0.5]]).tolist()
        [True, False]
        """
        p = check_points("p", p)
        return np.all((p >= self.box_min) & (p <= self.box_max), axis=1)

    def _tests(self, P) -> list | None:
        """The bound tests a block still needs: [] if it lies inside, None if outside.

        A block's extent along an axis (one min and one max) settles most bounds at once.
        """
        tests = []
        for c in range(3):
            lo, hi = float(self.box_min[c]), float(self.box_max[c])  # weak scalars: no upcast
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
        share = blk.row()  # 1.0 inside, 0.0 outside
        np.copyto(share, inside)
        for c in range(3):
            if self.velocity[c]:
                blk.add_row(c, share, self.k * float(self.velocity[c]))
        blk.add_damping_row(share, self.k)


@dataclass(frozen=True, eq=False)
class Attractor(_Force):
    """A centre of attraction: a = s (c - p) / (|c - p|² + ε²)^{3/2}; s < 0 repels.

    The softening ε keeps the pull finite at the centre: its largest magnitude, at distance
    ε/√2, is about 0.385 |s| / ε². A softening below 1e-100 acts as 1e-100 (ε² would
    underflow otherwise, and the pull at the centre become 0/0); the pair (s, ε) is refused
    when |s| / ε³ would overflow.

    Examples
    --------
    >>> Attractor((0, 0, 0), strength=2.0, softening=1e-200).acceleration(
    ...     [[0.0, 0, 0], [1.0, 0, 0]], np.zeros((2, 3))).tolist()
    [[0.0, 0.0, 0.0], [-2.0, 0.0, 0.0]]
    """

    position: npt.ArrayLike
    strength: float = 10.0
    softening: float = 0.1

    def __post_init__(self) -> None:
        object.__setattr__(self, "position", check_vec3("position", self.position))
        strength = bounded_real("strength", self.strength)
        softening = bounded_positive("softening", self.softening, bounded=False)
        if softening > _MAX_SOFTENING:
            raise ValueError(f"`softening` must be at most {_MAX_SOFTENING:g}; got {softening!r}")
        eps = max(softening, _MIN_SOFTENING)
        if strength and math.log10(abs(strength)) - 3 * math.log10(eps) >= 307:
            raise ValueError(
                f"`strength` {strength:g} with `softening` {softening:g} gives a "
                f"pull |strength| / softening³ that overflows; raise the softening "
                f"to at least {(abs(strength) / 1e307) ** (1 / 3):.3g}"
            )
        object.__setattr__(self, "strength", strength)
        object.__setattr__(self, "softening", softening)
        object.__setattr__(self, "_eps2", eps * eps)

    def _accumulate(self, P, blk):
        m = blk.m
        d, s = blk.vec[:, :m], blk.scalar[:m]
        for c in range(3):
            np.subtract(float(self.position[c]), P[c], out=d[c])
        np.einsum("cn,cn->n", d, d, out=s)
        s += self._eps2
        np.power(s, -1.5, out=s)
        s *= self.strength
        for c in range(3):
            blk.add_row(c, d[c], s)
