"""Forces on particles (§17.7): gravity, drag, a wind field in a box, an attractor.

Forces are given per unit mass (as accelerations): uniform gravity (:class:`Gravity`),
linear air drag (:class:`Drag`), a wind field confined to an axis-aligned box that drags
particles towards the air's velocity (:class:`Wind`), and a softened centre of attraction
or repulsion (:class:`Attractor`). ``force.acceleration(p, v)`` evaluates one on arrays: the
readable version, for plots and tests. A step does not call it: every one of these forces
has the form a = a0 - K v, and the particle system's kernel
(:mod:`sandbox.particles._kernel`) adds them up in that form, block by block, so that any
mix of gravity, drag and wind costs one fused update; the tests hold the two to each other.

Conventions: y up, seconds, SI-like units; positions and velocities of shape (n, 3).
Coordinates and parameters are finite, of magnitude at most 1e100; a wind box may be open
(infinite bounds).

References
----------
Reeves, W. T. (1983). Particle systems - a technique for modeling a class of fuzzy
objects. ACM Transactions on Graphics 2(2), 91-108.

Taught in: chapters/15_particles.ipynb
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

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


def _state(p: npt.ArrayLike, v: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """Checked positions and velocities, both (n, 3)."""
    p = check_points("p", p)
    return p, check_points("v", v, p.shape[0])


@dataclass(frozen=True, eq=False, init=False)
class Gravity:
    """A uniform field: a = g.

    Examples
    --------
    >>> Gravity().acceleration([[0.0, 5.0, 0.0]], [[1.0, 0.0, 0.0]]).tolist()
    [[0.0, -9.81, 0.0]]
    """

    g: np.ndarray

    def __init__(self, g: npt.ArrayLike = (0.0, -9.81, 0.0)) -> None:
        object.__setattr__(self, "g", check_vec3("g", g))

    def acceleration(self, p: npt.ArrayLike, v: npt.ArrayLike) -> np.ndarray:
        """Acceleration (force per unit mass) at positions p with velocities v, shape (n, 3)."""
        p, v = _state(p, v)
        return np.broadcast_to(self.g, p.shape).copy()


@dataclass(frozen=True, eq=False)
class Drag:
    """Linear air resistance: a = -k v.

    Examples
    --------
    >>> Drag(0.5).acceleration([[0.0, 0, 0]], [[2.0, 0.0, -4.0]]).tolist()
    [[-1.0, -0.0, 2.0]]
    """

    k: float = 0.5

    def __post_init__(self) -> None:
        object.__setattr__(self, "k", bounded_positive("k", self.k, strict=False))

    def acceleration(self, p: npt.ArrayLike, v: npt.ArrayLike) -> np.ndarray:
        """Acceleration (force per unit mass) at positions p with velocities v, shape (n, 3)."""
        p, v = _state(p, v)
        return -self.k * v


@dataclass(frozen=True, eq=False, init=False)
class Wind:
    """A wind field inside an axis-aligned box: a = k (w - v) inside, nothing outside.

    Particles are dragged towards the air's velocity w with rate k (1/s). Infinite bounds
    leave an axis open; a point on the box's surface is inside.

    Examples
    --------
    >>> wind = Wind((5.0, 0, 0), box_min=(0, 0, 0), box_max=(1, 1, 1), k=2.0)
    >>> wind.acceleration([[0.5, 0.5, 0.5], [2.0, 0.5, 0.5]], [[1.0, 0, 0]] * 2).tolist()
    [[8.0, 0.0, 0.0], [0.0, 0.0, 0.0]]
    """

    velocity: np.ndarray
    box_min: np.ndarray
    box_max: np.ndarray
    k: float

    def __init__(
        self,
        velocity: npt.ArrayLike,
        box_min: npt.ArrayLike = (-np.inf, -np.inf, -np.inf),
        box_max: npt.ArrayLike = (np.inf, np.inf, np.inf),
        k: float = 1.0,
    ) -> None:
        object.__setattr__(self, "velocity", check_vec3("velocity", velocity))
        lo, hi = _bound("box_min", box_min), _bound("box_max", box_max)
        if np.any(lo >= hi):
            raise ValueError(
                f"`box_min` must be below `box_max` on every axis; got "
                f"{lo.tolist()} and {hi.tolist()}"
            )
        object.__setattr__(self, "box_min", lo)
        object.__setattr__(self, "box_max", hi)
        object.__setattr__(self, "k", bounded_positive("k", k, strict=False))

    def acceleration(self, p: npt.ArrayLike, v: npt.ArrayLike) -> np.ndarray:
        """Acceleration (force per unit mass) at positions p with velocities v, shape (n, 3)."""
        p, v = _state(p, v)
        return self._inside(p)[:, None] * self.k * (self.velocity - v)

    def inside(self, p: npt.ArrayLike) -> np.ndarray:
        """Which of the points p (n, 3) are inside the box, shape (n,).

        Examples
        --------
        >>> Wind((1, 0, 0), box_min=(0, 0, 0), box_max=(1, 1, 1)).inside([[0.5, 0.5, 0.5],
        ...                                                            [2.0, 0.5, 0.5]]).tolist()
        [True, False]
        """
        return self._inside(check_points("p", p))

    def _inside(self, p: np.ndarray) -> np.ndarray:
        return np.all((p >= self.box_min) & (p <= self.box_max), axis=1)


@dataclass(frozen=True, eq=False, init=False)
class Attractor:
    """A centre of attraction: a = s (c - p) / (|c - p|² + ε²)^{3/2}; s < 0 repels.

    The softening ε keeps the pull finite at the centre: its largest magnitude, at distance
    ε/√2, is about 0.385 |s| / ε². A softening below 1e-100 acts as 1e-100 (ε² would
    underflow otherwise, and the pull at the centre become 0/0); the pair (s, ε) is refused
    when |s| / ε³ would overflow. ``softening_squared`` is the ε² in use.

    Examples
    --------
    >>> Attractor((0, 0, 0), strength=2.0, softening=1e-200).acceleration(
    ...     [[0.0, 0, 0], [1.0, 0, 0]], np.zeros((2, 3))).tolist()
    [[0.0, 0.0, 0.0], [-2.0, 0.0, 0.0]]
    """

    position: np.ndarray
    strength: float
    softening: float
    softening_squared: float = field(init=False, repr=False)

    def __init__(
        self, position: npt.ArrayLike, strength: float = 10.0, softening: float = 0.1
    ) -> None:
        object.__setattr__(self, "position", check_vec3("position", position))
        strength = bounded_real("strength", strength)
        softening = bounded_positive("softening", softening, bounded=False)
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
        object.__setattr__(self, "softening_squared", eps * eps)

    def acceleration(self, p: npt.ArrayLike, v: npt.ArrayLike) -> np.ndarray:
        """Acceleration (force per unit mass) at positions p with velocities v, shape (n, 3)."""
        p, v = _state(p, v)
        d = self.position - p
        r2 = np.einsum("ni,ni->n", d, d) + self.softening_squared
        return (self.strength * r2**-1.5)[:, None] * d
