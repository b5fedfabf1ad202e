"""The particle step's blocked kernel: forces as a = a0 - K v, motion, and collisions in place.

:class:`~sandbox.particles.system.ParticleSystem` works through its slots in blocks of
component-major rows (3, m), so that a block's rows stay near the CPU while forces, motion and
collisions run on them. This module is that engine; the readable versions, which the tests
hold it to, are the public ones: ``acceleration(p, v)`` of each force in
:mod:`sandbox.particles.forces` and ``signed_distance`` of each collider in
:mod:`sandbox.particles.colliders`.

* **Forces.** Every force the sandbox offers is of the form a = a0 - K v, so any mix of
  gravity, drag and wind costs one fused update (:func:`integrate`). :func:`accumulate` adds a
  force's part into a :class:`Block`; parts that are the same over the whole block are kept
  as numbers, parts that vary as rows, and a wind box is tested against the block's extent
  first, so that a block wholly inside or outside it needs no per-slot test.
* **Motion.** With a held at its start-of-step value, p += v dt + a dt²/2 and v += a dt
  (exact for a constant force).
* **Collisions.** :func:`collide` finds the block's particles inside a collider, puts them
  back outside and reflects their inward normal velocity with restitution e, in place; an
  axis-aligned plane reads one row only, and a block with no particle behind it returns at
  once.

Conventions: blocks of positions P and velocities V of shape (3, m), views of the system's
storage in its dtype (float64 or float32); ``alive`` (m,) masks a block with dead slots (None:
all alive); forces per unit mass; unit normals point to the free side.

Taught in: chapters/15_particles.ipynb
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from ..vectors import EPS
from .colliders import PlaneCollider, SphereCollider
from .forces import Attractor, Drag, Gravity, Wind

__all__ = ["FORCES", "SCRATCH_ROWS", "Block", "accumulate", "collide", "integrate"]

#: The forces the kernel knows; any other force is evaluated on the full arrays.
FORCES = (Gravity, Drag, Wind, Attractor)

SCRATCH_ROWS = 16
"""Rows of scratch a :class:`Block` keeps per slot (a0, vec and vec2 are three each): the
``row_bytes`` of a block are ``SCRATCH_ROWS`` times the storage's item size."""

Term = tuple[np.ndarray, float]


class Block:
    """Scratch for one block of m <= n slots, allocated once per system.

    A step assembles the acceleration of a block as a = a0 - K v: ``const`` (3,) and
    ``k_const`` hold the parts shared by the whole block (gravity, drag, a wind box that
    covers the block); parts that vary are kept as terms ``(x, s)`` meaning x * s with x an
    (m,) row and s a number, in ``terms[c]`` and ``k_terms``, and are summed only when more
    than one meets. Rows a force needs to keep come from :meth:`row`, a pool that grows once
    and is then reused. Component-major, like the system's storage: ``vec`` is (3, n),
    ``scalar`` and ``mask`` (n,); ``prev`` (3, n) keeps the start-of-step positions for a
    continuous collider (None when there is none).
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
        self.terms: list[list[Term]] = [[], [], []]
        self.k_terms: list[Term] = []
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

    def sum_terms(self, terms: list[Term], out: np.ndarray) -> np.ndarray:
        """Σ x * s over ``terms`` (at least one), into ``out`` (m,)."""
        x, s = terms[0]
        np.multiply(x, s, out=out)
        for x, s in terms[1:]:
            out += np.multiply(x, s, out=self.tmp[: self.m])
        return out

    def acceleration(self, V: np.ndarray) -> np.ndarray:
        """a0 - K v as a new (3, m) array (for tests: a step never forms it)."""
        K = self.k_const + sum(x * s for x, s in self.k_terms)
        A = -K * V
        for c in range(3):
            A[c] += self.const[c] + sum(x * s for x, s in self.terms[c])
        return A


# --------------------------------------------------------------------------- forces


def accumulate(force: Gravity | Drag | Wind | Attractor, P: np.ndarray, blk: Block) -> None:
    """Add ``force``'s part of a = a0 - K v for the block of positions P (3, m) into ``blk``."""
    if isinstance(force, Gravity):
        blk.add_const(force.g)
    elif isinstance(force, Drag):
        blk.k_const += force.k
    elif isinstance(force, Wind):
        _accumulate_wind(force, P, blk)
    else:
        _accumulate_attractor(force, P, blk)


Test = tuple[Callable[..., np.ndarray], np.ndarray, float]


def _wind_tests(wind: Wind, P: np.ndarray) -> list[Test] | None:
    """The bound tests a block still needs: [] if it lies inside the box, None if outside.

    A block's extent along an axis (one min and one max) settles most bounds at once.
    """
    tests: list[Test] = []
    for c in range(3):
        lo, hi = float(wind.box_min[c]), float(wind.box_max[c])  # weak scalars: no upcast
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


def _accumulate_wind(wind: Wind, P: np.ndarray, blk: Block) -> None:
    if wind.k == 0:
        return
    tests = _wind_tests(wind, P)
    if tests is None:
        return
    if not tests:
        blk.add_const(wind.k * wind.velocity)
        blk.k_const += wind.k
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
        if wind.velocity[c]:
            blk.add_row(c, share, wind.k * float(wind.velocity[c]))
    blk.add_damping_row(share, wind.k)


def _accumulate_attractor(pull: Attractor, P: np.ndarray, blk: Block) -> None:
    m = blk.m
    d, s = blk.vec[:, :m], blk.scalar[:m]
    for c in range(3):
        np.subtract(float(pull.position[c]), P[c], out=d[c])
    np.einsum("cn,cn->n", d, d, out=s)
    s += pull.softening_squared
    np.power(s, -1.5, out=s)
    s *= pull.strength
    for c in range(3):
        blk.add_row(c, d[c], s)


# --------------------------------------------------------------------------- motion


def integrate(
    P: np.ndarray, V: np.ndarray, blk: Block, dt: float, alive: np.ndarray | None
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
    c1, c2 = _damping(blk, dt, h)
    alive_f = None
    if alive is not None and (any(blk.terms) or any(blk.const)):
        alive_f = blk.alive[:m]
        np.copyto(alive_f, alive)
    for c in range(3):
        terms, const = blk.terms[c], blk.const[c]
        if len(terms) > 1 or (terms and const) or (alive_f is not None and (terms or const)):
            a0 = blk.sum_terms(terms, blk.a0[c, :m]) if terms else blk.a0[c, :m]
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


def _damping(blk: Block, dt: float, h: float) -> tuple[float | np.ndarray, float | np.ndarray]:
    """c1 = 1 - K dt and c2 = dt - K dt²/2: numbers, or rows where K varies slot by slot."""
    kc = blk.k_const
    if not blk.k_terms:
        return 1.0 - kc * dt, dt - kc * h
    m = blk.m
    if len(blk.k_terms) == 1:
        x, s = blk.k_terms[0]
    else:
        x, s = blk.sum_terms(blk.k_terms, blk.k[:m]), 1.0
    c1 = np.multiply(x, -s * dt, out=blk.c1[:m])
    c1 += 1.0 - kc * dt
    c2 = np.multiply(x, -s * h, out=blk.c2[:m])
    c2 += dt - kc * h
    return c1, c2


# --------------------------------------------------------------------------- collisions


def collide(
    collider: PlaneCollider | SphereCollider,
    P: np.ndarray,
    V: np.ndarray,
    prev: np.ndarray | None,
    alive: np.ndarray | None,
    blk: Block,
) -> int:
    """Push the block's particles out of ``collider`` and bounce them; the number of bounces.

    ``prev`` (3, m) holds the positions at the start of the step, for a continuous sphere.
    """
    if isinstance(collider, PlaneCollider):
        return _collide_plane(collider, P, V, alive, blk)
    return _collide_sphere(collider, P, V, prev, alive, blk)


def _bounce(V: np.ndarray, hit: np.ndarray, normal: np.ndarray, e: float, friction: float) -> None:
    """Reflect the inward normal velocity of columns ``hit`` with restitution e; damp the rest.

    V is (3, n); normal is (3, k) for the k hits.
    """
    vh = V[:, hit]
    vn = np.einsum("ck,ck->k", vh, normal)
    inward = vn < 0
    tangential = vh - vn * normal
    V[:, hit] = vh - (1.0 + e) * np.minimum(vn, 0.0) * normal - friction * tangential * inward


def _collide_plane(
    plane: PlaneCollider, P: np.ndarray, V: np.ndarray, alive: np.ndarray | None, blk: Block
) -> int:
    n, e = plane.normal, plane.restitution
    offset = float(plane.point @ n)
    m = blk.m
    axis = np.flatnonzero(n)
    if axis.size == 1 and abs(n[axis[0]]) == 1.0:  # axis-aligned: read one row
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
            _bounce_axis(plane, P, V, hit, a, s, offset)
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
        below = n @ P[:, hit] - offset  # rounding can leave -1e-16
        P[:, hit] -= np.minimum(below, 0.0) * normal
        _bounce(V, hit, np.broadcast_to(normal, (3, hit.size)), e, plane.friction)
    return hit.size


def _bounce_axis(
    plane: PlaneCollider,
    P: np.ndarray,
    V: np.ndarray,
    hit: np.ndarray,
    a: int,
    s: float,
    offset: float,
) -> None:
    """The general fix-up for a normal s e_a (s = ±1), on the rows it changes only."""
    e = plane.restitution
    y = P[a, hit]
    y -= (1.0 + e) * (y * s - P.dtype.type(offset)) * s  # mirror to -e d
    y -= np.minimum(y * s - offset, 0.0) * s  # rounding can leave -1e-16
    P[a, hit] = y
    vy = V[a, hit]
    vn = vy * s
    V[a, hit] = vy - (1.0 + e) * np.minimum(vn, 0.0) * s
    if plane.friction:  # damp the tangential rows
        inward = vn < 0
        for b in range(3):
            if b != a:
                vb = V[b, hit]
                V[b, hit] = vb - plane.friction * vb * inward


def _collide_sphere(
    ball: SphereCollider,
    P: np.ndarray,
    V: np.ndarray,
    prev: np.ndarray | None,
    alive: np.ndarray | None,
    blk: Block,
) -> int:
    c, R, e = ball.center, ball.radius, ball.restitution
    m = blk.m
    rel, r2 = blk.vec[:, :m], blk.scalar[:m]
    for k in range(3):
        np.subtract(P[k], float(c[k]), out=rel[k])
    np.einsum("cn,cn->n", rel, rel, out=r2)
    mask = np.less(r2, R * R, out=blk.mask[:m])
    if alive is not None:
        mask &= alive
    crossed = np.empty(0, np.intp)
    if ball.continuous and prev is not None:  # segments that entered from outside
        crossed = _crossed(ball, P, V, prev, alive, blk)
        mask[crossed] = False
    inside = np.flatnonzero(mask)
    if inside.size:
        rel = P[:, inside] - c[:, None]
        r = np.sqrt(np.einsum("ck,ck->k", rel, rel))
        normal = np.divide(rel, r, out=np.zeros_like(rel), where=r > EPS)
        normal[1, r <= EPS] = 1.0  # at the very centre any way out will do
        P[:, inside] = c[:, None] + normal * (R + e * (R - r))
        _bounce(V, inside, normal, e, ball.friction)
    return inside.size + crossed.size


def _crossed(
    ball: SphereCollider,
    P: np.ndarray,
    V: np.ndarray,
    prev: np.ndarray,
    alive: np.ndarray | None,
    blk: Block,
) -> np.ndarray:
    """Bounce the particles whose segment prev -> P entered the ball from outside."""
    c, R, e = ball.center, ball.radius, ball.restitution
    m = blk.m
    step, start = blk.vec2[:, :m], blk.vec[:, :m]
    np.subtract(P, prev, out=step)  # d = p - prev
    for k in range(3):
        np.subtract(prev[k], float(c[k]), out=start[k])  # s = prev - c
    a = np.einsum("cn,cn->n", step, step)
    b = np.einsum("cn,cn->n", start, step)  # half of the usual b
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
        q = prev[:, idx] + tau * seg  # first contact
        normal = (q - c[:, None]) / R
        _bounce(V, idx, normal, e, ball.friction)
        rest = (1.0 - tau) * seg  # remaining travel, reflected
        rn = np.einsum("ck,ck->k", rest, normal)
        P[:, idx] = q + rest - (1.0 + e) * np.minimum(rn, 0.0) * normal
    return idx
