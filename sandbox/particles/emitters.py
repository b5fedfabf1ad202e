"""Particle emitters: where, how many, how fast and for how long particles are born (§17.7).

An emitter (Reeves 1983) is a stochastic source. Each step it draws how many particles are
born (:meth:`Emitter.count`: a mean rate with a chosen variance, exact Poisson or negative
binomial laws where they exist), plus an optional burst at its start time or, for an
``on_death`` emitter, where each of its parent's particles dies. Each newborn gets a random
initial position and direction from the emitter's shape (a point, a cone, a sphere's or a
box's surface), a random speed and a random lifetime (:meth:`Emitter.sample`), and the
emitter carries the colour and size keys its particles follow over their normalised age.

Directions are sampled uniformly over the solid angle: normalised Gaussians for the whole
sphere, cos θ uniform on [cos α, 1] for a cone of half angle α.

Conventions: y up, seconds, SI-like units (m, m/s); angles (``half_angle``, ``spread``) in
radians; colours RGB in [0, 1]; positions and velocities of shape (k, 3). Coordinates,
speeds, rates and times are finite, of magnitude at most 1e100 (positive ones at least
1e-100); a burst or a sample holds at most :data:`MAX_BURST` particles.

References
----------
Reeves, W. T. (1983). Particle systems - a technique for modeling a class of fuzzy
objects. ACM Transactions on Graphics 2(2), 91-108.

Taught in: chapters/15_particles.ipynb
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from ..checks import check_int, check_rng
from ..vectors import (
    bounded_array,
    bounded_in_range,
    bounded_positive,
    bounded_real,
    check_points,
    check_unit,
    check_vec3,
    unit_rows,
)

__all__ = ["MAX_BURST", "BoxEmitter", "ConeEmitter", "Emitter", "PointEmitter", "SphereEmitter"]

_MIN_LIFETIME = 1e-3
MAX_BURST = 20_000_000
"""Most particles one burst (or one :meth:`Emitter.sample`) may ask for, the largest
capacity a system accepts; raise it (``sandbox.particles.emitters.MAX_BURST = ...``) on
purpose."""
_NORMAL_LAW_ABOVE = 1e12
"""Mean births per step above which the count is drawn from the normal law with the same
mean and variance (the Poisson and negative binomial laws are normal to within 1e-6 there,
and numpy's samplers refuse means near 1e19)."""


def _color_keys(color: npt.ArrayLike) -> np.ndarray:
    """RGB keys (k, 3), k >= 1, in [0, 1]."""
    keys = bounded_array("color", color, ndim=2, last_axis=3)
    if keys.shape[0] == 0:
        raise ValueError("`color` must hold at least one RGB key; got shape (0, 3)")
    bad = np.flatnonzero((keys < 0) | (keys > 1))
    if bad.size:
        raise ValueError(
            f"`color` must lie in [0, 1]; got {keys.ravel()[bad[0]]:g} at index {int(bad[0])}"
        )
    return keys


def _random_directions(rng: np.random.Generator, k: int) -> np.ndarray:
    """k directions uniform on the unit sphere (normalised Gaussians)."""
    d = rng.standard_normal((k, 3))
    d /= np.maximum(np.linalg.norm(d, axis=1, keepdims=True), 1e-300)
    return d


def _cone_directions(
    rng: np.random.Generator, axis: np.ndarray, half_angle: float | np.ndarray, k: int
) -> np.ndarray:
    """k directions uniform over the solid angle of a cone round ``axis`` (rows (k, 3) or (3,)).

    cos θ is uniform on [cos α, 1] (equal areas on the sphere), φ uniform on [0, 2π).
    """
    axis = np.broadcast_to(axis, (k, 3))
    cos_t = 1.0 - rng.random(k) * (1.0 - np.cos(half_angle))
    sin_t = np.sqrt(np.maximum(0.0, 1.0 - cos_t**2))
    phi = rng.uniform(0.0, 2 * np.pi, k)
    helper = np.where(np.abs(axis[:, :1]) < 0.9, [[1.0, 0.0, 0.0]], [[0.0, 1.0, 0.0]])
    e1 = unit_rows(np.cross(axis, helper))
    e2 = np.cross(axis, e1)
    return (
        cos_t[:, None] * axis
        + (sin_t * np.cos(phi))[:, None] * e1
        + (sin_t * np.sin(phi))[:, None] * e2
    )


# --------------------------------------------------------------------------- emitters


@dataclass(frozen=True, eq=False, init=False)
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

    rate: float
    variance: float | None
    burst: int
    start: float
    stop: float
    lifetime: float
    lifetime_sd: float
    speed: float
    speed_sd: float
    velocity: np.ndarray
    color: np.ndarray
    size: np.ndarray
    on_death: Emitter | None
    inherit: float

    def __init__(
        self,
        *,
        rate: float = 0.0,
        variance: float | None = None,
        burst: int = 0,
        start: float = 0.0,
        stop: float = math.inf,
        lifetime: float = 2.0,
        lifetime_sd: float = 0.0,
        speed: float = 1.0,
        speed_sd: float = 0.0,
        velocity: npt.ArrayLike = (0.0, 0.0, 0.0),
        color: npt.ArrayLike = ((1.0, 1.0, 1.0),),
        size: npt.ArrayLike = (0.1,),
        on_death: Emitter | None = None,
        inherit: float = 0.0,
    ) -> None:
        set_ = object.__setattr__  # a frozen dataclass: the fields are set once, here
        for name, value in (
            ("rate", rate),
            ("lifetime_sd", lifetime_sd),
            ("speed", speed),
            ("speed_sd", speed_sd),
            ("inherit", inherit),
        ):
            set_(self, name, bounded_positive(name, value, strict=False))
        set_(self, "lifetime", bounded_positive("lifetime", lifetime))
        if variance is not None:
            variance = bounded_positive("variance", variance, strict=False)
        set_(self, "variance", variance)
        hint = " (raise sandbox.particles.emitters.MAX_BURST on purpose)"
        set_(self, "burst", check_int("burst", burst, low=0, high=MAX_BURST, hint=hint))
        start = bounded_positive("start", start, strict=False)
        stop = bounded_real("stop", stop, allow_inf=True)
        if not stop > start:
            raise ValueError(f"`stop` must be later than `start` ({start:g}); got {stop:g}")
        set_(self, "start", start)
        set_(self, "stop", stop)
        set_(self, "velocity", check_vec3("velocity", velocity))
        set_(self, "color", _color_keys(color))
        size = bounded_array("size", size, ndim=1)
        if size.shape[0] == 0 or np.any(size < 0):
            raise ValueError(f"`size` must hold at least one non-negative key; got {size.tolist()}")
        set_(self, "size", size)
        if on_death is not None and not isinstance(on_death, Emitter):
            raise ValueError(
                f"`on_death` must be None or an Emitter; got {type(on_death).__name__}"
            )
        set_(self, "on_death", on_death)

    def count(self, rng: np.random.Generator | int, dt: float) -> int:
        """Number born in one step of dt from the rate (the burst is separate).

        ``rng`` is a numpy Generator (drawn from) or a non-negative integer seed.

        Examples
        --------
        >>> PointEmitter(rate=0.0).count(0, 0.1), PointEmitter(rate=50.0).count(0, 0.1) >= 0
        (0, True)
        """
        return self._count(check_rng("rng", rng), bounded_positive("dt", dt))

    def _count(self, rng: np.random.Generator, dt: float) -> int:
        mean = self.rate * dt
        var = (self.rate if self.variance is None else self.variance) * dt
        if mean <= 0:
            return 0
        if mean > _NORMAL_LAW_ABOVE:
            return int(max(0.0, rng.normal(mean, math.sqrt(var))))
        if var == mean:
            return int(rng.poisson(mean))
        if var > mean:
            # the negative binomial law as numpy draws it, a Poisson count of a gamma mean,
            # so that a rare huge mean of a very wide law takes the normal law instead
            q = mean / var
            lam = rng.gamma(mean * mean / (var - mean), (1 - q) / q)
            return (
                int(rng.poisson(lam))
                if lam <= _NORMAL_LAW_ABOVE
                else int(max(0.0, rng.normal(lam, math.sqrt(lam))))
            )
        x = max(0.0, rng.normal(mean, math.sqrt(var)))
        base = math.floor(x)
        return int(base + (rng.random() < x - base))

    def sample(
        self, rng: np.random.Generator | int, k: int, origins: npt.ArrayLike | None = None
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Positions (k, 3), velocities (k, 3) and lifetimes (k,) of k newborns.

        ``rng`` is a numpy Generator or a non-negative integer seed; ``origins`` (k, 3),
        when given, replaces the emitter's own origin newborn by newborn.

        Examples
        --------
        >>> p, v, life = PointEmitter(position=(0, 1, 0), speed=2.0).sample(0, 4)
        >>> p.shape, bool(np.allclose(np.linalg.norm(v, axis=1), 2.0)), life.tolist()
        ((4, 3), True, [2.0, 2.0, 2.0, 2.0])
        """
        rng = check_rng("rng", rng)
        k = check_int(
            "k",
            k,
            low=0,
            high=MAX_BURST,
            hint=" (raise sandbox.particles.emitters.MAX_BURST on purpose)",
        )
        if origins is not None:
            origins = check_points("origins", origins, k)
        return self._sample(rng, k, origins)

    def _sample(
        self, rng: np.random.Generator, k: int, origins: np.ndarray | None = None
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        offset, direction = self._shape(rng, k)
        p = offset + (self._origin() if origins is None else origins)
        speed = (
            np.maximum(0.0, rng.normal(self.speed, self.speed_sd, k))
            if self.speed_sd
            else np.full(k, self.speed)
        )
        v = direction * speed[:, None] + self.velocity
        life = (
            rng.normal(self.lifetime, self.lifetime_sd, k)
            if self.lifetime_sd
            else np.full(k, self.lifetime)
        )
        return p, v, np.maximum(life, _MIN_LIFETIME)

    def _origin(self) -> np.ndarray:
        return np.zeros(3)

    def _shape(self, rng: np.random.Generator, k: int) -> tuple[np.ndarray, np.ndarray]:
        """Offsets from the origin and unit directions of k newborns."""
        return np.zeros((k, 3)), _random_directions(rng, k)


@dataclass(frozen=True, eq=False, init=False)
class PointEmitter(Emitter):
    """Births at one point, directions uniform over the sphere (a burst, a spark).

    ``position`` (array-like, shape (3,)) is the point; the other parameters are the
    :class:`Emitter`'s, by keyword.
    """

    position: np.ndarray

    def __init__(self, *, position: npt.ArrayLike = (0.0, 0.0, 0.0), **common: Any) -> None:
        super().__init__(**common)
        object.__setattr__(self, "position", check_vec3("position", position))

    def _origin(self) -> np.ndarray:
        return self.position


@dataclass(frozen=True, eq=False, init=False)
class ConeEmitter(PointEmitter):
    """A directional source: directions uniform in a cone of ``half_angle`` (rad, in [0, π])
    round ``direction`` (array-like, shape (3,), non-zero; stored as a unit vector); the
    other parameters are the :class:`PointEmitter`'s, by keyword."""

    direction: np.ndarray
    half_angle: float

    def __init__(
        self,
        *,
        direction: npt.ArrayLike = (0.0, 1.0, 0.0),
        half_angle: float = 0.2,
        **common: Any,
    ) -> None:
        super().__init__(**common)
        object.__setattr__(self, "direction", check_unit("direction", direction))
        object.__setattr__(
            self, "half_angle", bounded_in_range("half_angle", half_angle, 0.0, np.pi)
        )

    def _shape(self, rng: np.random.Generator, k: int) -> tuple[np.ndarray, np.ndarray]:
        return np.zeros((k, 3)), _cone_directions(rng, self.direction, self.half_angle, k)


@dataclass(frozen=True, eq=False, init=False)
class SphereEmitter(Emitter):
    """Births uniform over a sphere's surface, moving out along the normal.

    ``center`` (array-like, shape (3,)) and ``radius`` (> 0) place the sphere; ``spread``
    (rad, in [0, π]) tilts each direction at random within a cone round the normal. The
    other parameters are the :class:`Emitter`'s, by keyword.
    """

    center: np.ndarray
    radius: float
    spread: float

    def __init__(
        self,
        *,
        center: npt.ArrayLike = (0.0, 0.0, 0.0),
        radius: float = 1.0,
        spread: float = 0.0,
        **common: Any,
    ) -> None:
        super().__init__(**common)
        object.__setattr__(self, "center", check_vec3("center", center))
        object.__setattr__(self, "radius", bounded_positive("radius", radius))
        object.__setattr__(self, "spread", bounded_in_range("spread", spread, 0.0, np.pi))

    def _origin(self) -> np.ndarray:
        return self.center

    def _shape(self, rng: np.random.Generator, k: int) -> tuple[np.ndarray, np.ndarray]:
        normal = _random_directions(rng, k)
        direction = _cone_directions(rng, normal, self.spread, k) if self.spread else normal
        return self.radius * normal, direction


@dataclass(frozen=True, eq=False, init=False)
class BoxEmitter(Emitter):
    """Births uniform over an axis-aligned box's surface (faces chosen by area), moving out
    along the face normal (tilted at random within ``spread``, rad).

    ``center`` and ``half_extents`` (array-like, shape (3,); at least two extents positive)
    place the box; the other parameters are the :class:`Emitter`'s, by keyword.
    """

    center: np.ndarray
    half_extents: np.ndarray
    spread: float

    def __init__(
        self,
        *,
        center: npt.ArrayLike = (0.0, 0.0, 0.0),
        half_extents: npt.ArrayLike = (0.5, 0.5, 0.5),
        spread: float = 0.0,
        **common: Any,
    ) -> None:
        super().__init__(**common)
        object.__setattr__(self, "center", check_vec3("center", center))
        h = check_vec3("half_extents", half_extents)
        if np.any(h < 0) or np.count_nonzero(h) < 2:
            raise ValueError(
                f"`half_extents` must be non-negative with at least two positive; got {h.tolist()}"
            )
        object.__setattr__(self, "half_extents", h)
        object.__setattr__(self, "spread", bounded_in_range("spread", spread, 0.0, np.pi))

    def _origin(self) -> np.ndarray:
        return self.center

    def _shape(self, rng: np.random.Generator, k: int) -> tuple[np.ndarray, np.ndarray]:
        h = self.half_extents
        area = np.array([h[1] * h[2], h[0] * h[2], h[0] * h[1]])  # faces normal to x, y, z
        axis = rng.choice(3, size=k, p=area / area.sum())
        sign = rng.choice([-1.0, 1.0], size=k)
        offset = rng.uniform(-1.0, 1.0, (k, 3)) * h
        rows = np.arange(k)
        offset[rows, axis] = sign * h[axis]
        normal = np.zeros((k, 3))
        normal[rows, axis] = sign
        direction = _cone_directions(rng, normal, self.spread, k) if self.spread else normal
        return offset, direction
