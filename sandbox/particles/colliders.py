"""Colliders: solids that particles bounce off, and how far a step may go (§17.7).

A collider finds the particles that ended a step inside it, puts them back outside and
reflects their inward normal velocity with a coefficient of restitution e (the normal speed
after the bounce is e times the speed before), damping the tangential velocity by
``friction``. :class:`PlaneCollider` bounds a half-space (the ground); :class:`SphereCollider`
a ball.

Tunnelling bounds: detection is discrete, at the end of each step, and a particle found
inside a ball is pushed to the *nearest* surface point. One aimed at the centre that moves
more than the radius R in a step can be found past the centre and leave by the far side
(``max_step`` = R); one that moves more than the diameter 2R can jump the ball with no end
position inside (``thickness`` = 2R). ``SphereCollider(continuous=True)`` tests each step's
whole segment instead. A half-space has no far side: both bounds are infinite for a plane.

Conventions: y up, seconds; unit normals point to the free side; restitution and friction
in [0, 1]; coordinates and radii finite, of magnitude at most 1e100; the collision pass
works on component-major blocks (3, m) of the particle system's storage, in place.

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

from ..vectors import (
    bounded_in_range,
    bounded_positive,
    check_points,
    check_unit,
    check_vec3,
    row_norms,
)

__all__ = ["PlaneCollider", "SphereCollider"]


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
        object.__setattr__(self, "point", check_vec3("point", self.point))
        object.__setattr__(self, "normal", check_unit("normal", self.normal))
        object.__setattr__(
            self, "restitution", bounded_in_range("restitution", self.restitution, 0, 1)
        )
        object.__setattr__(self, "friction", bounded_in_range("friction", self.friction, 0, 1))

    def signed_distance(self, p: npt.ArrayLike) -> np.ndarray:
        """Distance of points p (n, 3) from the plane, negative behind it; shape (n,).

        Examples
        --------
        >>> PlaneCollider((0, 1, 0), (0, 1, 0)).signed_distance([[0.0, 3.0, 0.0]]).tolist()
        [2.0]
        """
        return (check_points("p", p) - self.point) @ self.normal

    def _collide(self, P, V, prev, alive, blk) -> int:
        n, e = self.normal, self.restitution
        offset = float(self.point @ n)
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
            below = n @ P[:, hit] - offset  # rounding can leave -1e-16
            P[:, hit] -= np.minimum(below, 0.0) * normal
            _bounce(V, hit, np.broadcast_to(normal, (3, hit.size)), e, self.friction)
        return hit.size

    def _bounce_axis(self, P, V, hit, a, s, offset) -> None:
        """The general fix-up for a normal s e_a (s = ±1), on the rows it changes only."""
        e = self.restitution
        y = P[a, hit]
        y -= (1.0 + e) * (y * s - P.dtype.type(offset)) * s  # mirror to -e d
        y -= np.minimum(y * s - offset, 0.0) * s  # rounding can leave -1e-16
        P[a, hit] = y
        vy = V[a, hit]
        vn = vy * s
        V[a, hit] = vy - (1.0 + e) * np.minimum(vn, 0.0) * s
        if self.friction:  # damp the tangential rows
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
        object.__setattr__(self, "center", check_vec3("center", self.center))
        object.__setattr__(self, "radius", bounded_positive("radius", self.radius))
        if not isinstance(self.continuous, (bool, np.bool_)):
            raise ValueError(f"`continuous` must be True or False; got {self.continuous!r}")
        object.__setattr__(self, "continuous", bool(self.continuous))
        object.__setattr__(
            self, "restitution", bounded_in_range("restitution", self.restitution, 0, 1)
        )
        object.__setattr__(self, "friction", bounded_in_range("friction", self.friction, 0, 1))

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
        """Distance of points p (n, 3) from the surface, negative inside; shape (n,).

        Examples
        --------
        >>> SphereCollider((0, 0, 0), 1.0).signed_distance([[0.0, 3.0, 0.0]]).tolist()
        [2.0]
        """
        return row_norms(check_points("p", p) - self.center) - self.radius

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
        if self.continuous:  # segments that entered from outside
            crossed = self._crossed(P, V, prev, alive, blk)
            mask[crossed] = False
        inside = np.flatnonzero(mask)
        if inside.size:
            rel = P[:, inside] - c[:, None]
            r = np.sqrt(np.einsum("ck,ck->k", rel, rel))
            normal = np.divide(rel, r, out=np.zeros_like(rel), where=r > 1e-12)
            normal[1, r <= 1e-12] = 1.0  # at the very centre any way out will do
            P[:, inside] = c[:, None] + normal * (R + e * (R - r))
            _bounce(V, inside, normal, e, self.friction)
        return inside.size + crossed.size

    def _crossed(self, P, V, prev, alive, blk) -> np.ndarray:
        """Bounce the particles whose segment prev -> P entered the ball from outside."""
        c, R, e = self.center, self.radius, self.restitution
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
            _bounce(V, idx, normal, e, self.friction)
            rest = (1.0 - tau) * seg  # remaining travel, reflected
            rn = np.einsum("ck,ck->k", rest, normal)
            P[:, idx] = q + rest - (1.0 + e) * np.minimum(rn, 0.0) * normal
        return idx
