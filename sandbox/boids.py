"""Flocking: boids that see a small neighbourhood and negotiate their urges (§17.7).

Each boid (Reynolds 1987) knows only the flock mates inside its neighbourhood: a ball of
``radius`` around it, cut to a cone of vision ``fov`` (full angle, degrees) around its
heading. Every urge proposes a *desired velocity* for every boid; the urges are then
negotiated into one acceleration. Two families:

* force-like urges apply Newton's law over the response time τ, ``v + τ F/m``:
  separation (away from crowding mates), obstacle avoidance (limited-extent repulsive
  fields round spheres and planes), wander (a random nudge);
* target-like urges name a velocity outright: alignment (the neighbours' mean velocity),
  cohesion (towards the neighbours' centroid), and the goals: following a path, following
  a leader, a migratory urge.

An urge becomes an acceleration request :math:`\\mathbf a_i = w_i(\\mathbf v_i -
\\mathbf v)/\\tau`. *Plain averaging* returns the weighted mean of the requests; opposing
urges cancel and the boid can end up "moving nowhere". *Acceleration allocation* hands a
fixed budget (``max_accel``) to the requests in priority order, each getting its full
magnitude while budget remains, the one that exhausts it a share, and the rest nothing
(:func:`allocate_acceleration`). External forces (gravity, wind drag) are physics, not
choices: they act through Newton's law outside the budget. Speed is clamped to
``[min_speed, max_speed]``, and a heading-and-bank quaternion turns the velocity into an
orientation for a model (:func:`quat_from_heading`).

Neighbours come from a k-d tree (scipy's ``cKDTree.query_pairs``), so a step costs about
N log N for a flock of bounded density instead of the N^2 of comparing every pair.

Conventions: positions ``p`` and velocities ``v`` of shape (n, 3), y up, seconds, angles in
degrees only for ``fov``; quaternions scalar-first ``[s, x, y, z]``.

References
----------
Reynolds, C. W. (1987). Flocks, herds and schools: a distributed behavioral model.
SIGGRAPH '87, Computer Graphics 21(4), 25-34.
Reynolds, C. W. (1999). Steering behaviors for autonomous characters. Game Developers
Conference.
Vicsek, T. et al. (1995). Novel type of phase transition in a system of self-driven
particles. Phys. Rev. Lett. 75, 1226 (the order parameter).

Taught in: chapters/14_flocking.ipynb
"""

from __future__ import annotations

import warnings
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

import numpy as np
import numpy.typing as npt
from scipy.spatial import cKDTree
from scipy.spatial.distance import cdist

from ._validation import as_finite_array, check_choice, check_in_range, check_positive
from .rotation_conversions import quat_from_matrix

__all__ = [
    "COMBINERS", "MAX_BOIDS", "MAX_PAIRS", "URGES", "Flock", "FlockClip", "FlockParams",
    "LeaderGoal", "MigrationGoal", "Neighbours", "PathGoal", "PlaneObstacle", "SphereObstacle",
    "alignment_velocity", "allocate_acceleration", "allocation_fractions", "average_urges",
    "avoidance_velocity", "clamp_norm", "clamp_speed", "cohesion_velocity",
    "external_acceleration", "external_velocity", "find_neighbours", "leader_velocity",
    "migration_velocity", "nearest_neighbour_distances", "obstacle_course", "order_parameter",
    "path_velocity", "quat_from_heading", "random_flock", "separation_velocity", "spread",
    "turnback_scene", "wander_velocity",
]

#: Urge names, in the default priority order (most important first).
URGES = ("avoidance", "separation", "alignment", "leader", "path", "cohesion", "migration",
         "wander")
COMBINERS = ("allocate", "average")
MAX_BOIDS = 200_000
"""Largest flock accepted; raise it (``sandbox.boids.MAX_BOIDS = ...``) on purpose."""
MAX_PAIRS = 20_000_000
"""Largest expected number of neighbour pairs (memory guard); raise it on purpose."""
_EPS = 1e-12


def _check_rng(rng: Any) -> np.random.Generator:
    if not isinstance(rng, (np.random.Generator, int, np.integer)) or isinstance(rng, bool):
        raise ValueError("`rng` must be a numpy Generator or an integer seed, for example "
                         f"np.random.default_rng(0); got {rng!r}")
    return np.random.default_rng(rng)


def _check_dt(dt: Any) -> float:
    return check_positive("dt", dt)


def _points(name: str, values: npt.ArrayLike, n: int | None = None) -> np.ndarray:
    arr = as_finite_array(name, values, ndim=2, last_axis=3)
    if n is not None and arr.shape[0] != n:
        raise ValueError(f"`{name}` must have shape ({n}, 3); got {arr.shape}")
    return arr


def _vec3(name: str, value: npt.ArrayLike) -> np.ndarray:
    arr = as_finite_array(name, value, ndim=1, last_axis=3)
    return arr


def _norm(x: np.ndarray) -> np.ndarray:
    return np.sqrt(np.einsum("...i,...i->...", x, x))


def _unit_rows(x: np.ndarray) -> np.ndarray:
    """x / |x| row by row; zero rows stay zero."""
    norm = _norm(x)
    return np.divide(x, norm[..., None], out=np.zeros_like(x), where=norm[..., None] > _EPS)


# --------------------------------------------------------------------------- obstacles, goals

@dataclass(frozen=True, eq=False)
class SphereObstacle:
    """A solid ball the boids must stay out of.

    Parameters
    ----------
    center : array-like, shape (3,)
    radius : float, > 0
    """

    center: npt.ArrayLike
    radius: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "center", _vec3("center", self.center))
        object.__setattr__(self, "radius", check_positive("radius", self.radius))

    def signed_distance(self, p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Distance to the surface (negative inside), shape (n,), and outward normals (n, 3)."""
        rel = p - self.center
        r = _norm(rel)
        normal = _unit_rows(rel)
        normal[r <= _EPS] = (0.0, 1.0, 0.0)  # at the very centre any way out will do
        return r - self.radius, normal


@dataclass(frozen=True, eq=False)
class PlaneObstacle:
    """The half-space behind a plane (the ground, a wall): boids keep to the normal's side.

    Parameters
    ----------
    point : array-like, shape (3,)
        A point on the plane.
    normal : array-like, shape (3,)
        Points to the free side; normalised here.
    """

    point: npt.ArrayLike
    normal: npt.ArrayLike

    def __post_init__(self) -> None:
        object.__setattr__(self, "point", _vec3("point", self.point))
        normal = _vec3("normal", self.normal)
        length = float(np.linalg.norm(normal))
        if length <= _EPS:
            raise ValueError(f"`normal` must be a non-zero vector; got {normal.tolist()}")
        object.__setattr__(self, "normal", normal / length)

    def signed_distance(self, p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Distance to the plane (negative behind it), shape (n,), and normals (n, 3)."""
        return (p - self.point) @ self.normal, np.broadcast_to(self.normal, p.shape)


@dataclass(frozen=True, eq=False)
class PathGoal:
    """Follow a polyline: seek the point ``lookahead`` further along it than the nearest one.

    Parameters
    ----------
    points : array-like, shape (k, 3), k >= 2
        The path's vertices.
    closed : bool
        Join the last vertex back to the first (a circuit).
    lookahead : float, > 0
        Arc length ahead of the boid's projection onto the path that it steers for.
    """

    points: npt.ArrayLike
    closed: bool = False
    lookahead: float = 2.0

    def __post_init__(self) -> None:
        pts = _points("points", self.points)
        if pts.shape[0] < 2:
            raise ValueError(f"`points` must hold at least 2 vertices; got {pts.shape[0]}")
        if self.closed:
            pts = np.vstack([pts, pts[:1]])
        seg = np.diff(pts, axis=0)
        length = _norm(seg)
        if np.any(length <= _EPS):
            raise ValueError(f"`points` must not repeat a vertex; segment {int(np.argmin(length))}"
                             " has zero length")
        object.__setattr__(self, "points", pts)
        object.__setattr__(self, "lookahead", check_positive("lookahead", self.lookahead))
        object.__setattr__(self, "_s", np.concatenate([[0.0], np.cumsum(length)]))

    @property
    def length(self) -> float:
        """Total arc length of the path."""
        return float(self._s[-1])

    def project(self, p: np.ndarray) -> np.ndarray:
        """Arc length s of the nearest point of the path to each of p (n, 3); shape (n,)."""
        a, b = self.points[:-1], self.points[1:]
        ab = b - a
        rel = p[:, None, :] - a[None]                               # (n, k, 3)
        frac = np.clip(np.einsum("nki,ki->nk", rel, ab) / np.einsum("ki,ki->k", ab, ab), 0, 1)
        gap = rel - frac[..., None] * ab
        best = np.argmin(np.einsum("nki,nki->nk", gap, gap), axis=1)
        rows = np.arange(p.shape[0])
        return self._s[best] + frac[rows, best] * (self._s[best + 1] - self._s[best])

    def point_at(self, s: np.ndarray) -> np.ndarray:
        """Points at arc lengths s (wrapped on a closed path, clamped on an open one)."""
        s = np.mod(s, self.length) if self.closed else np.clip(s, 0.0, self.length)
        return np.stack([np.interp(s, self._s, self.points[:, c]) for c in range(3)], axis=-1)


@dataclass(frozen=True, eq=False)
class LeaderGoal:
    """Follow flock member ``index``, aiming at a slot ``distance`` behind it.

    The leader itself does not feel this urge (give it a path or a migratory urge).
    """

    index: int
    distance: float = 2.0

    def __post_init__(self) -> None:
        if isinstance(self.index, bool) or not isinstance(self.index, (int, np.integer)) \
                or self.index < 0:
            raise ValueError(f"`index` must be a non-negative integer; got {self.index!r}")
        object.__setattr__(self, "distance", check_positive("distance", self.distance,
                                                            strict=False))


@dataclass(frozen=True, eq=False)
class MigrationGoal:
    """A migratory urge: fly in ``direction`` at ``speed``.

    Parameters
    ----------
    direction : array-like, shape (3,) or (n, 3)
        One heading for the whole flock, or one per boid; a zero row means no urge.
    speed : float, optional
        Desired speed; defaults to the flock's ``cruise_speed``.
    """

    direction: npt.ArrayLike
    speed: float | None = None

    def __post_init__(self) -> None:
        d = as_finite_array("direction", self.direction, ndim=(1, 2), last_axis=3)
        object.__setattr__(self, "direction", _unit_rows(d))
        if self.speed is not None:
            object.__setattr__(self, "speed", check_positive("speed", self.speed))


# --------------------------------------------------------------------------- parameters

_DEFAULT_WEIGHTS = {"avoidance": 1.0, "separation": 1.0, "alignment": 1.0, "leader": 1.0,
                    "path": 1.0, "cohesion": 1.0, "migration": 1.0, "wander": 0.0}


@dataclass(frozen=True, eq=False)
class FlockParams:
    """Everything a flock's behaviour depends on, validated once.

    Change a value with ``dataclasses.replace(params, radius=...)``; a flock takes new
    parameters through ``flock.params = ...``.

    Parameters
    ----------
    radius : float, > 0
        Perception radius: the neighbourhood is the ball of this radius...
    fov : float in [0, 360]
        ...cut to a cone of this full angle (degrees) round the heading; 360 sees all round.
    separation_radius : float, > 0
        Mates closer than this push the boid away (linearly stronger as they get closer).
    max_neighbours : int, optional
        Keep only this many nearest visible mates ("a few of the closest").
    min_speed, cruise_speed, max_speed : float
        Speed clamp ``[min_speed, max_speed]``; target-like urges fly at ``cruise_speed``.
    max_accel : float, > 0
        The acceleration budget handed out by allocation, and the clamp on the negotiated
        acceleration in both combiners.
    response_time : float, > 0
        τ in the request a = w (v_desired - v) / τ: how quickly a boid wants its way.
    combine : {"allocate", "average"}
        Priority allocation or plain weighted averaging.
    weights : mapping of urge name to float >= 0
        Strength of each urge; missing names keep their defaults (wander 0, others 1).
    priorities : sequence of urge names
        Order for allocation, most important first; names left out follow in the default
        order :data:`URGES`.
    obstacles : sequence of SphereObstacle or PlaneObstacle
    avoid_distance : float, > 0
        Extent of each repulsive field beyond the obstacle's surface.
    avoid_strength : float, > 0
        k in the field's acceleration k (1/d - 1/D) at surface distance d < D.
    path, leader, migration : PathGoal, LeaderGoal, MigrationGoal, optional
        Goals; None switches the urge off.
    gravity, wind : array-like, shape (3,)
        External acceleration and the air's velocity.
    drag : float, >= 0
        Linear drag coefficient: force drag (wind - v).
    mass : float, > 0
    """

    radius: float = 3.0
    fov: float = 270.0
    separation_radius: float = 1.0
    max_neighbours: int | None = None
    min_speed: float = 0.5
    cruise_speed: float = 2.0
    max_speed: float = 4.0
    max_accel: float = 10.0
    response_time: float = 0.5
    combine: str = "allocate"
    weights: Mapping[str, float] = field(default_factory=dict)
    priorities: Sequence[str] = URGES
    obstacles: Sequence[SphereObstacle | PlaneObstacle] = ()
    avoid_distance: float = 2.0
    avoid_strength: float = 20.0
    path: PathGoal | None = None
    leader: LeaderGoal | None = None
    migration: MigrationGoal | None = None
    gravity: npt.ArrayLike = (0.0, 0.0, 0.0)
    wind: npt.ArrayLike = (0.0, 0.0, 0.0)
    drag: float = 0.0
    mass: float = 1.0

    def __post_init__(self) -> None:
        set_ = object.__setattr__  # frozen dataclass: normalise fields once here
        for name in ("radius", "separation_radius", "cruise_speed", "max_speed", "max_accel",
                     "response_time", "avoid_distance", "avoid_strength", "mass"):
            set_(self, name, check_positive(name, getattr(self, name)))
        set_(self, "drag", check_positive("drag", self.drag, strict=False))
        set_(self, "fov", float(check_in_range("fov", self.fov, 0.0, 360.0)))
        set_(self, "min_speed", float(check_in_range("min_speed", self.min_speed, 0.0,
                                                     self.max_speed)))
        if self.cruise_speed > self.max_speed:
            raise ValueError(f"`cruise_speed` must not exceed `max_speed` ({self.max_speed:g}); "
                             f"got {self.cruise_speed:g}")
        if self.max_neighbours is not None and (
                isinstance(self.max_neighbours, bool)
                or not isinstance(self.max_neighbours, (int, np.integer))
                or self.max_neighbours < 1):
            raise ValueError(f"`max_neighbours` must be None or an integer >= 1; "
                             f"got {self.max_neighbours!r}")
        check_choice("combine", self.combine, COMBINERS)
        weights = dict(_DEFAULT_WEIGHTS)
        for name, w in dict(self.weights).items():
            check_choice("weights key", name, URGES)
            weights[name] = check_positive(f"weights[{name!r}]", w, strict=False)
        set_(self, "weights", MappingProxyType(weights))  # read-only: change via replace()
        order = list(self.priorities) if not isinstance(self.priorities, str) else [self.priorities]
        for name in order:
            check_choice("priorities entry", name, URGES)
        dupes = sorted({n for n in order if order.count(n) > 1})
        if dupes:
            raise ValueError(f"`priorities` must name each urge once; got {dupes} repeated")
        set_(self, "priorities", tuple(order) + tuple(u for u in URGES if u not in order))
        for k, ob in enumerate(self.obstacles):
            if not isinstance(ob, (SphereObstacle, PlaneObstacle)):
                raise ValueError(f"`obstacles[{k}]` must be a SphereObstacle or PlaneObstacle; "
                                 f"got {type(ob).__name__}")
        set_(self, "obstacles", tuple(self.obstacles))
        for name, kind in (("path", PathGoal), ("leader", LeaderGoal),
                           ("migration", MigrationGoal)):
            value = getattr(self, name)
            if value is not None and not isinstance(value, kind):
                raise ValueError(f"`{name}` must be None or a {kind.__name__}; "
                                 f"got {type(value).__name__}")
        set_(self, "gravity", _vec3("gravity", self.gravity))
        set_(self, "wind", _vec3("wind", self.wind))
        stopping = self.max_speed**2 / (2 * self.max_accel)
        if self.obstacles and stopping > self.avoid_distance:
            warnings.warn(
                f"a boid at max_speed {self.max_speed:g} needs {stopping:.3g} to stop with "
                f"max_accel {self.max_accel:g}, more than avoid_distance "
                f"{self.avoid_distance:g}: boids may enter obstacles", stacklevel=3)


# --------------------------------------------------------------------------- neighbours

@dataclass(frozen=True, eq=False)
class Neighbours:
    """Directed neighbour pairs: boid ``i[k]`` sees boid ``j[k]``.

    Attributes
    ----------
    i, j : ndarray of int, shape (m,)
    offset : ndarray, shape (m, 3)
        p[j] - p[i].
    distance : ndarray, shape (m,)
    n : int
        Number of boids.
    """

    i: np.ndarray
    j: np.ndarray
    offset: np.ndarray
    distance: np.ndarray
    n: int

    def count(self) -> np.ndarray:
        """Number of visible neighbours of each boid, shape (n,)."""
        return np.bincount(self.i, minlength=self.n)

    def sum(self, values: np.ndarray) -> np.ndarray:
        """Sum of per-pair values (m,) or (m, 3) over each boid's neighbours."""
        if values.ndim == 1:
            return np.bincount(self.i, weights=values, minlength=self.n)
        return np.stack([np.bincount(self.i, weights=values[:, c], minlength=self.n)
                         for c in range(values.shape[1])], axis=-1)


def _brute_pairs(p: np.ndarray, radius: float) -> tuple[np.ndarray, np.ndarray]:
    """Pairs a < b within ``radius`` by measuring every pair (scipy's cdist, blocks of rows)."""
    n = p.shape[0]
    block = max(1, 4_000_000 // max(n, 1))
    rows, cols = [], []
    for start in range(0, n, block):
        close = cdist(p[start:start + block], p, "sqeuclidean") <= radius * radius
        a, b = np.nonzero(close)
        keep = b > a + start
        rows.append(a[keep] + start)
        cols.append(b[keep])
    if not rows:
        return np.empty(0, np.intp), np.empty(0, np.intp)
    return np.concatenate(rows), np.concatenate(cols)


def find_neighbours(
    p: npt.ArrayLike,
    radius: float,
    v: npt.ArrayLike | None = None,
    fov: float = 360.0,
    max_neighbours: int | None = None,
    method: str = "kdtree",
) -> Neighbours:
    """Each boid's visible neighbours: within ``radius`` and inside its cone of vision.

    Boid j is visible to boid i when |p_j - p_i| <= radius and the angle between v_i and
    p_j - p_i is at most fov/2. A boid at rest has no heading and sees all round.

    Parameters
    ----------
    p : array-like, shape (n, 3)
        Positions.
    radius : float, > 0
    v : array-like, shape (n, 3), optional
        Velocities (headings); needed when fov < 360.
    fov : float in [0, 360]
        Full angle of the cone of vision, degrees.
    max_neighbours : int, optional
        Keep only the nearest this many visible mates of each boid.
    method : {"kdtree", "brute"}
        scipy's ``cKDTree.query_pairs`` (about N log N) or measuring every pair with scipy's
        ``cdist`` (N^2; a baseline in benchmarks/bench_boids.py).

    Returns
    -------
    Neighbours

    Raises
    ------
    ValueError
        Bad shapes, NaN, non-positive radius, fov outside [0, 360], or a radius so large for
        the flock's extent that the pairs would exceed :data:`MAX_PAIRS`.

    Examples
    --------
    >>> nb = find_neighbours([[0, 0, 0], [1, 0, 0], [5, 0, 0]], radius=2.0)
    >>> nb.count().tolist()
    [1, 1, 0]
    """
    p = _points("p", p)
    n = p.shape[0]
    radius = check_positive("radius", radius)
    fov = float(check_in_range("fov", fov, 0.0, 360.0))
    check_choice("method", method, ("kdtree", "brute"))
    if n > 1:
        extent = np.maximum(p.max(axis=0) - p.min(axis=0), radius)
        expected = 0.5 * n * n * min(1.0, (4 / 3 * np.pi * radius**3) / float(np.prod(extent)))
        if expected > MAX_PAIRS:
            raise ValueError(
                f"`radius` {radius:g} is large for {n:,} boids spread over {extent.round(3)}: "
                f"about {expected:,.0f} neighbour pairs expected, above the limit "
                f"{MAX_PAIRS:,} (lower the radius or raise sandbox.boids.MAX_PAIRS)")
    if method == "kdtree":
        # the sliding-midpoint tree without node compaction builds in about half the time
        # of the default median tree and answers as fast (benchmarks/bench_boids.py)
        pairs = cKDTree(p, balanced_tree=False, compact_nodes=False).query_pairs(
            radius, output_type="ndarray")
        a, b = pairs[:, 0], pairs[:, 1]
    else:
        a, b = _brute_pairs(p, radius)
    # np.take and np.compress: several times faster than fancy and boolean indexing here
    half = np.take(p, b, axis=0) - np.take(p, a, axis=0)        # p_b - p_a, pairs a < b
    half_distance = _norm(half)
    if fov < 360.0:
        if v is None:
            raise ValueError("`v` is needed to apply a field of view below 360 degrees")
        unit = _unit_rows(_points("v", v, n))
        at_rest = _norm(unit) < 0.5                                # no heading: sees all round
        limit = np.cos(np.radians(fov / 2)) * half_distance - 1e-12
        a_sees_b = np.einsum("mi,mi->m", np.take(unit, a, axis=0), half) >= limit
        b_sees_a = -np.einsum("mi,mi->m", np.take(unit, b, axis=0), half) >= limit
        if at_rest.any():
            a_sees_b |= np.take(at_rest, a)
            b_sees_a |= np.take(at_rest, b)
        i = np.concatenate([np.compress(a_sees_b, a), np.compress(b_sees_a, b)])
        j = np.concatenate([np.compress(a_sees_b, b), np.compress(b_sees_a, a)])
        offset = np.concatenate([np.compress(a_sees_b, half, axis=0),
                                 -np.compress(b_sees_a, half, axis=0)])
        distance = np.concatenate([np.compress(a_sees_b, half_distance),
                                   np.compress(b_sees_a, half_distance)])
    else:
        i, j = np.concatenate([a, b]), np.concatenate([b, a])
        offset = np.concatenate([half, -half])
        distance = np.concatenate([half_distance, half_distance])
    if max_neighbours is not None and i.size:
        order = np.lexsort((distance, i))             # by boid, nearest first
        ii = i[order]
        rank = np.arange(ii.size) - np.searchsorted(ii, ii)
        order = order[rank < max_neighbours]
        i, j, offset, distance = i[order], j[order], offset[order], distance[order]
    return Neighbours(i, j, offset, distance, n)


# --------------------------------------------------------------------------- urges

def separation_velocity(p: npt.ArrayLike, v: npt.ArrayLike, neighbours: Neighbours,
                        separation_radius: float, speed: float) -> np.ndarray:
    """Desired velocities that move each boid away from mates crowding it.

    .. math::

        \\mathbf v_{sep} = \\mathbf v + c \\sum_{d_j < r_s} \\Big(1 - \\frac{d_j}{r_s}\\Big)
        \\frac{\\mathbf p - \\mathbf p_j}{d_j}

    with c = ``speed``: a unit push from each mate closer than r_s, fading linearly to zero
    at r_s. Boids with no mate that close keep v (no request).

    Parameters
    ----------
    p, v : array-like, shape (n, 3)
    neighbours : Neighbours
    separation_radius : float, > 0
    speed : float, >= 0

    Returns
    -------
    ndarray, shape (n, 3)
    """
    v = _points("v", v)
    rs = check_positive("separation_radius", separation_radius)
    d = neighbours.distance
    w = np.divide(np.clip(1.0 - d / rs, 0.0, None), d, out=np.zeros_like(d), where=d > _EPS)
    push = -neighbours.sum(neighbours.offset * w[:, None])
    return v + check_positive("speed", speed, strict=False) * push


def alignment_velocity(v: npt.ArrayLike, neighbours: Neighbours) -> np.ndarray:
    """Desired velocities: the mean velocity of each boid's visible neighbours.

    Boids that see nobody keep their own velocity.

    Parameters
    ----------
    v : array-like, shape (n, 3)
    neighbours : Neighbours

    Returns
    -------
    ndarray, shape (n, 3)
    """
    v = _points("v", v)
    count = neighbours.count()
    total = neighbours.sum(np.take(v, neighbours.j, axis=0))
    seen = count > 0
    out = v.copy()
    out[seen] = total[seen] / count[seen, None]
    return out


def cohesion_velocity(p: npt.ArrayLike, v: npt.ArrayLike, neighbours: Neighbours,
                      radius: float, speed: float) -> np.ndarray:
    """Desired velocities towards the centroid of each boid's visible neighbours.

    .. math::

        \\mathbf v_{coh} = c\\, \\frac{\\bar{\\mathbf p} - \\mathbf p}{r}

    with c = ``speed`` and r the perception radius, so the desired speed grows from 0 at the
    centroid to at most c. Boids that see nobody keep their own velocity.

    Returns
    -------
    ndarray, shape (n, 3)
    """
    v = _points("v", v)
    r = check_positive("radius", radius)
    count = neighbours.count()
    seen = count > 0
    mean_offset = neighbours.sum(neighbours.offset)
    out = v.copy()
    out[seen] = check_positive("speed", speed, strict=False) * mean_offset[seen] / \
        (count[seen, None] * r)
    return out


def avoidance_velocity(p: npt.ArrayLike, v: npt.ArrayLike,
                       obstacles: Sequence[SphereObstacle | PlaneObstacle],
                       distance: float, strength: float, response_time: float) -> np.ndarray:
    """Desired velocities from limited-extent repulsive fields round the obstacles.

    Each obstacle pushes along its outward normal with

    .. math::

        \\mathbf a = k \\Big(\\frac{1}{d} - \\frac{1}{D}\\Big) \\mathbf n, \\quad 0 < d < D,

    (zero beyond D, and d clipped to D/1000 at or inside the surface), and the urge proposes
    Newton's update over the response time, ``v + τ Σ a``. The 1/d growth makes the request
    exceed any budget close to the surface, so a boid that can brake within D stays out.

    Parameters
    ----------
    p, v : array-like, shape (n, 3)
    obstacles : sequence of SphereObstacle or PlaneObstacle
    distance : float
        D, the field's extent beyond the surface.
    strength : float
        k (acceleration times length).
    response_time : float
        τ (s).

    Returns
    -------
    ndarray, shape (n, 3)
    """
    p, v = _points("p", p), _points("v", v)
    D = check_positive("distance", distance)
    k = check_positive("strength", strength)
    tau = check_positive("response_time", response_time)
    accel = np.zeros_like(p)
    for ob in obstacles:
        d, normal = ob.signed_distance(p)
        near = d < D
        if near.any():
            dn = np.maximum(d[near], D * 1e-3)
            accel[near] += (k * (1.0 / dn - 1.0 / D))[:, None] * normal[near]
    return v + tau * accel


def path_velocity(p: npt.ArrayLike, v: npt.ArrayLike, path: PathGoal, speed: float) -> np.ndarray:
    """Desired velocities that follow a path: seek the point ``lookahead`` past the nearest one.

    On an open path the target stops at the end and the desired speed falls off within one
    lookahead of it (arrival). Returns shape (n, 3).
    """
    p = _points("p", p)
    speed = check_positive("speed", speed, strict=False)
    s = path.project(p) + path.lookahead
    target = path.point_at(s)
    to_target = target - p
    gap = _norm(to_target)
    if path.closed:
        scale = np.full_like(gap, speed)
    else:
        scale = speed * np.minimum(1.0, gap / path.lookahead)
    return _unit_rows(to_target) * scale[:, None]


def leader_velocity(p: npt.ArrayLike, v: npt.ArrayLike, leader: LeaderGoal, max_speed: float,
                    response_time: float) -> np.ndarray:
    """Desired velocities that follow a leader: its velocity plus closing the gap to a slot.

    .. math::

        \\mathbf v_{lead} = \\mathbf v_L + \\frac{\\mathbf p_L - \\ell\\,\\hat{\\mathbf v}_L
        - \\mathbf p}{\\tau}, \\text{ clamped to max\\_speed}

    with ℓ = ``leader.distance``. The leader itself keeps its velocity. Returns (n, 3).
    """
    p, v = _points("p", p), _points("v", v)
    n = p.shape[0]
    if leader.index >= n:
        raise ValueError(f"`leader.index` must be below the flock size {n}; got {leader.index}")
    tau = check_positive("response_time", response_time)
    vl = v[leader.index]
    slot = p[leader.index] - leader.distance * _unit_rows(vl)
    out = clamp_norm(vl + (slot - p) / tau, check_positive("max_speed", max_speed))
    out[leader.index] = vl
    return out


def migration_velocity(v: npt.ArrayLike, migration: MigrationGoal, speed: float) -> np.ndarray:
    """Desired velocities of a migratory urge: ``speed`` along the goal's direction.

    Boids whose direction row is zero keep their velocity. Returns (n, 3).
    """
    v = _points("v", v)
    d = np.broadcast_to(migration.direction, v.shape)
    if migration.direction.ndim == 2 and migration.direction.shape[0] != v.shape[0]:
        raise ValueError(f"`migration.direction` must have shape (3,) or ({v.shape[0]}, 3); "
                         f"got {migration.direction.shape}")
    speed = migration.speed if migration.speed is not None else speed
    out = d * speed
    idle = ~d.any(axis=1)
    out[idle] = v[idle]
    return out


def wander_velocity(v: npt.ArrayLike, rng: np.random.Generator, speed: float) -> np.ndarray:
    """Desired velocities with a random nudge: v + ``speed`` times a uniform random unit vector."""
    v = _points("v", v)
    rng = _check_rng(rng)
    return v + check_positive("speed", speed, strict=False) * _unit_rows(
        rng.standard_normal(v.shape))


def external_acceleration(v: npt.ArrayLike, gravity: npt.ArrayLike = (0.0, 0.0, 0.0),
                          wind: npt.ArrayLike = (0.0, 0.0, 0.0), drag: float = 0.0,
                          mass: float = 1.0) -> np.ndarray:
    """Acceleration of external forces by Newton's law: g + drag (wind - v) / m; (n, 3)."""
    v = _points("v", v)
    g, w = _vec3("gravity", gravity), _vec3("wind", wind)
    k = check_positive("drag", drag, strict=False) / check_positive("mass", mass)
    return np.broadcast_to(g, v.shape) + k * (w - v)


def external_velocity(v: npt.ArrayLike, dt: float, gravity: npt.ArrayLike = (0.0, 0.0, 0.0),
                      wind: npt.ArrayLike = (0.0, 0.0, 0.0), drag: float = 0.0,
                      mass: float = 1.0) -> np.ndarray:
    """The textbook's physics velocity v_new = v_old + F Δt / m (§17.7); shape (n, 3).

    Examples
    --------
    >>> external_velocity([[1.0, 0.0, 0.0]], 0.5, gravity=(0, -10, 0)).tolist()
    [[1.0, -5.0, 0.0]]
    """
    v = _points("v", v)
    return v + _check_dt(dt) * external_acceleration(v, gravity, wind, drag, mass)


# --------------------------------------------------------------------------- negotiation

def clamp_norm(x: npt.ArrayLike, max_norm: float | npt.ArrayLike) -> np.ndarray:
    """Scale down rows of x longer than ``max_norm``; shorter rows pass unchanged."""
    x = as_finite_array("x", x, last_axis=3)
    norm = _norm(x)
    scale = np.minimum(1.0, np.divide(max_norm, norm, out=np.ones_like(norm),
                                      where=norm > _EPS))
    return x * scale[..., None]


def clamp_speed(v: npt.ArrayLike, min_speed: float, max_speed: float) -> np.ndarray:
    """Rescale velocities into [min_speed, max_speed]; a zero velocity has no direction and stays 0.

    Examples
    --------
    >>> clamp_speed([[3.0, 0, 0], [0, 0.1, 0], [0, 0, 0]], 1.0, 2.0).tolist()
    [[2.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 0.0]]
    """
    v = as_finite_array("v", v, last_axis=3)
    speed = _norm(v)
    target = np.clip(speed, min_speed, max_speed)
    scale = np.divide(target, speed, out=np.zeros_like(speed), where=speed > _EPS)
    return v * scale[..., None]


def allocation_fractions(magnitudes: npt.ArrayLike, budget: float | npt.ArrayLike) -> np.ndarray:
    """Share of its request that each urge gets when a budget is handed out in priority order.

    Urge k (row k, most important first) is granted
    ``clip((budget - sum of magnitudes before k) / magnitude_k, 0, 1)``: full requests while
    the budget lasts, a part for the one that exhausts it, nothing after.

    Parameters
    ----------
    magnitudes : array-like, shape (u, ...)
        |request| of each urge, >= 0.
    budget : float or array-like broadcastable to magnitudes.shape[1:]

    Returns
    -------
    ndarray, shape (u, ...)
        Fractions in [0, 1]; non-increasing down the priority order wherever requests are
        non-zero (a zero request gets fraction 1 while budget remains, 0 after).

    Examples
    --------
    >>> allocation_fractions([3.0, 4.0, 5.0], 5.0).tolist()
    [1.0, 0.5, 0.0]
    """
    m = as_finite_array("magnitudes", magnitudes)
    if np.any(m < 0):
        raise ValueError(f"`magnitudes` must be non-negative; got {m.min():g}")
    budget = as_finite_array("budget", budget)
    if np.any(budget < 0):
        raise ValueError(f"`budget` must be non-negative; got {budget.min():g}")
    before = np.cumsum(m, axis=0) - m
    remaining = np.maximum(budget - before, 0.0)
    return np.where(m > 0, np.minimum(1.0, np.divide(remaining, m, out=np.ones_like(m),
                                                     where=m > 0)),
                    (remaining > 0).astype(float))


def allocate_acceleration(requests: npt.ArrayLike, budget: float | npt.ArrayLike) -> np.ndarray:
    """Prioritised acceleration allocation (Reynolds 1987): a fixed budget, urges in order.

    .. math::

        \\mathbf a = \\sum_k f_k \\mathbf a_k, \\qquad
        f_k = \\mathrm{clip}\\Big(\\frac{B - \\sum_{l<k} |\\mathbf a_l|}{|\\mathbf a_k|}, 0, 1\\Big)

    so that :math:`|\\mathbf a| \\le \\sum_k f_k |\\mathbf a_k| = \\min(B, \\sum_k
    |\\mathbf a_k|) \\le B`: the budget is never exceeded, and an urge is served only after
    every more important one got all it asked for.

    Parameters
    ----------
    requests : array-like, shape (u, n, 3)
        Acceleration requests, most important urge first.
    budget : float or array-like, shape (n,)
        B, the acceleration available to each boid.

    Returns
    -------
    ndarray, shape (n, 3)

    Examples
    --------
    >>> allocate_acceleration([[[3.0, 0, 0]], [[-4.0, 0, 0]]], 5.0).tolist()
    [[1.0, 0.0, 0.0]]
    """
    r = as_finite_array("requests", requests, ndim=3, last_axis=3)
    f = allocation_fractions(_norm(r), budget)
    return np.einsum("un,uni->ni", f, r)


def average_urges(requests: npt.ArrayLike, weights: npt.ArrayLike) -> np.ndarray:
    """Plain weighted averaging of acceleration requests: Σ w_k a_k / Σ w_k.

    Opposing requests cancel: two equal and opposite urges give zero, however urgent.

    Parameters
    ----------
    requests : array-like, shape (u, n, 3)
    weights : array-like, shape (u,), >= 0 with a positive sum

    Returns
    -------
    ndarray, shape (n, 3)

    Examples
    --------
    >>> average_urges([[[3.0, 0, 0]], [[-3.0, 0, 0]]], [1.0, 1.0]).tolist()
    [[0.0, 0.0, 0.0]]
    """
    r = as_finite_array("requests", requests, ndim=3, last_axis=3)
    w = as_finite_array("weights", weights, ndim=1)
    if w.shape[0] != r.shape[0] or np.any(w < 0) or not w.sum() > 0:
        raise ValueError(f"`weights` must be {r.shape[0]} non-negative numbers with a positive "
                         f"sum; got {w.tolist()}")
    return np.einsum("u,uni->ni", w, r) / w.sum()


# --------------------------------------------------------------------------- heading, metrics

def quat_from_heading(
    v: npt.ArrayLike,
    acceleration: npt.ArrayLike | None = None,
    bank: float = 1.0,
    gravity: float = 9.81,
    up: npt.ArrayLike = (0.0, 1.0, 0.0),
    forward: npt.ArrayLike = (0.0, 0.0, 1.0),
    body_up: npt.ArrayLike = (0.0, 1.0, 0.0),
) -> np.ndarray:
    """Orientation quaternions that point a model along its velocity and bank it into turns.

    The model's ``forward`` axis is turned onto v̂ and its ``body_up`` axis onto the world
    ``up`` tilted by the bank angle φ about v̂, as in a coordinated turn:

    .. math::

        \\tan\\varphi = \\frac{\\text{bank}\\; \\mathbf a \\cdot \\hat{\\mathbf r}}{g}, \\qquad
        \\hat{\\mathbf r} = \\frac{\\hat{\\mathbf v} \\times \\mathbf{up}}{|\\hat{\\mathbf v}
        \\times \\mathbf{up}|}

    so a boid accelerating to its right rolls its up axis towards the right (into the turn).

    Parameters
    ----------
    v : array-like, shape (n, 3)
        Velocities. A zero velocity has no heading: that boid gets the identity.
    acceleration : array-like, shape (n, 3), optional
        Accelerations for banking; None gives no bank.
    bank : float
        Gain on the bank angle (0 switches banking off).
    gravity : float, > 0
        g in the bank formula.
    up : array-like, shape (3,)
        World up. Velocities parallel to it use the world x axis as a stand-in.
    forward, body_up : array-like, shape (3,)
        The model's nose and top axes in its own frame (orthogonal). A three.js cone points
        along +y: use forward=(0, 1, 0), body_up=(0, 0, 1).

    Returns
    -------
    ndarray, shape (n, 4)
        Unit quaternions [s, x, y, z] (active rotation, body to world).

    Examples
    --------
    >>> q = quat_from_heading([[1.0, 0.0, 0.0]])  # nose +z turned onto +x: +90 deg about y
    >>> np.round(q, 6).tolist()
    [[0.707107, 0.0, 0.707107, 0.0]]
    """
    v = _points("v", v)
    up = _unit_rows(_vec3("up", up))
    fb, ub = _unit_rows(_vec3("forward", forward)), _unit_rows(_vec3("body_up", body_up))
    if abs(float(fb @ ub)) > 1e-9 or not fb.any() or not ub.any():
        raise ValueError(f"`forward` and `body_up` must be orthogonal non-zero vectors; got "
                         f"{fb.tolist()} and {ub.tolist()}")
    f = _unit_rows(v)
    moving = f.any(axis=1)
    right = np.cross(f, up)
    parallel = _norm(right) < 1e-9
    right[parallel] = np.cross(f[parallel], (1.0, 0.0, 0.0))
    right = _unit_rows(right)
    top = np.cross(right, f)
    if acceleration is not None and bank != 0:
        a = _points("acceleration", acceleration, v.shape[0])
        phi = np.arctan2(bank * np.einsum("ni,ni->n", a, right), check_positive("gravity", gravity))
        c, s = np.cos(phi)[:, None], np.sin(phi)[:, None]
        top, right = c * top + s * right, c * right - s * top
    world = np.stack([f, top, np.cross(f, top)], axis=-1)          # columns: images of axes
    body = np.stack([fb, ub, np.cross(fb, ub)], axis=-1)
    R = world @ body.T
    R[~moving] = np.eye(3)
    return quat_from_matrix(R)


def order_parameter(v: npt.ArrayLike) -> float:
    """Mean alignment |Σ v̂_i| / n in [0, 1]: 1 when all fly the same way (Vicsek et al. 1995).

    Examples
    --------
    >>> order_parameter([[1.0, 0, 0], [2.0, 0, 0]]), order_parameter([[1.0, 0, 0], [-1.0, 0, 0]])
    (1.0, 0.0)
    """
    v = _points("v", v)
    return float(_norm(_unit_rows(v).sum(axis=0)) / max(v.shape[0], 1))


def nearest_neighbour_distances(p: npt.ArrayLike) -> np.ndarray:
    """Distance from each boid to its nearest flock mate, shape (n,) (k-d tree query)."""
    p = _points("p", p)
    if p.shape[0] < 2:
        raise ValueError(f"`p` must hold at least 2 boids; got {p.shape[0]}")
    d, _ = cKDTree(p).query(p, k=2)
    return d[:, 1]


def spread(p: npt.ArrayLike) -> float:
    """Root-mean-square distance of the boids from their centroid."""
    p = _points("p", p)
    return float(np.sqrt(np.mean(np.sum((p - p.mean(axis=0)) ** 2, axis=1))))


# --------------------------------------------------------------------------- the flock

@dataclass(frozen=True, eq=False)
class FlockClip:
    """A precomputed run: frames at times ``t`` (m,) of n boids.

    Attributes: ``t`` (m,), ``position`` and ``velocity`` (m, n, 3), ``quaternion``
    (m, n, 4) scalar-first headings with bank, ``order`` (m,) mean alignment,
    ``nearest_mean`` and ``nearest_min`` (m,) nearest-neighbour distances.
    """

    t: np.ndarray
    position: np.ndarray
    velocity: np.ndarray
    quaternion: np.ndarray
    order: np.ndarray
    nearest_mean: np.ndarray
    nearest_min: np.ndarray


class Flock:
    """A flock of boids stepped through time; the spatial index is rebuilt every step.

    Parameters
    ----------
    positions, velocities : array-like, shape (n, 3)
        Initial state (copied).
    params : FlockParams
    rng : numpy.random.Generator or int
        Randomness of the wander urge; the same seed gives the same run.

    Examples
    --------
    >>> flock = random_flock(50, np.random.default_rng(1))
    >>> flock.step(1 / 30).positions.shape
    (50, 3)

    Taught in: chapters/14_flocking.ipynb
    """

    def __init__(self, positions: npt.ArrayLike, velocities: npt.ArrayLike,
                 params: FlockParams, rng: np.random.Generator | int) -> None:
        p = _points("positions", positions)
        n = p.shape[0]
        if n == 0:
            raise ValueError("`positions` must hold at least one boid; got shape (0, 3)")
        if n > MAX_BOIDS:
            raise ValueError(f"{n:,} boids exceed the limit {MAX_BOIDS:,} (raise "
                             "sandbox.boids.MAX_BOIDS on purpose)")
        self._p = p
        self._v = _points("velocities", velocities, n)
        self._a = np.zeros_like(p)
        self.params = params
        self._rng = _check_rng(rng)
        self._warned_dt = False
        self.t = 0.0

    @property
    def params(self) -> FlockParams:
        return self._params

    @params.setter
    def params(self, value: FlockParams) -> None:
        if not isinstance(value, FlockParams):
            raise ValueError(f"`params` must be a FlockParams; got {type(value).__name__}")
        if value.leader is not None and value.leader.index >= self._p.shape[0]:
            raise ValueError(f"`leader.index` must be below the flock size {self._p.shape[0]}; "
                             f"got {value.leader.index}")
        if value.migration is not None and value.migration.direction.ndim == 2 and \
                value.migration.direction.shape[0] != self._p.shape[0]:
            raise ValueError(f"`migration.direction` must have shape (3,) or "
                             f"({self._p.shape[0]}, 3); got {value.migration.direction.shape}")
        self._params = value

    @property
    def positions(self) -> np.ndarray:
        """Current positions (n, 3), a read-only view."""
        view = self._p.view()
        view.flags.writeable = False
        return view

    @property
    def velocities(self) -> np.ndarray:
        """Current velocities (n, 3), a read-only view."""
        view = self._v.view()
        view.flags.writeable = False
        return view

    @property
    def accelerations(self) -> np.ndarray:
        """Accelerations of the last step (n, 3), steering plus external."""
        return self._a.copy()

    def __len__(self) -> int:
        return self._p.shape[0]

    def neighbours(self) -> Neighbours:
        """Each boid's visible neighbours now."""
        pr = self._params
        return find_neighbours(self._p, pr.radius, self._v, pr.fov, pr.max_neighbours)

    def desired_velocities(self, neighbours: Neighbours | None = None) -> dict[str, np.ndarray]:
        """Every active urge's desired velocities (n, 3), keyed by urge name in priority order.

        Urges with weight 0 or no goal set are left out. Wander draws from the flock's rng.
        """
        pr = self._params
        p, v = self._p, self._v
        nb = self.neighbours() if neighbours is None else neighbours
        make: dict[str, Callable[[], np.ndarray]] = {
            "separation": lambda: separation_velocity(p, v, nb, pr.separation_radius,
                                                      pr.cruise_speed),
            "alignment": lambda: alignment_velocity(v, nb),
            "cohesion": lambda: cohesion_velocity(p, v, nb, pr.radius, pr.cruise_speed),
            "wander": lambda: wander_velocity(v, self._rng, pr.cruise_speed),
        }
        if pr.obstacles:
            make["avoidance"] = lambda: avoidance_velocity(
                p, v, pr.obstacles, pr.avoid_distance, pr.avoid_strength, pr.response_time)
        if pr.path is not None:
            make["path"] = lambda: path_velocity(p, v, pr.path, pr.cruise_speed)
        if pr.leader is not None:
            make["leader"] = lambda: leader_velocity(p, v, pr.leader, pr.max_speed,
                                                     pr.response_time)
        if pr.migration is not None:
            make["migration"] = lambda: migration_velocity(v, pr.migration, pr.cruise_speed)
        return {name: make[name]() for name in pr.priorities
                if name in make and pr.weights[name] > 0}

    def steering(self, desired: Mapping[str, np.ndarray] | None = None) -> np.ndarray:
        """The negotiated steering acceleration (n, 3), before external forces."""
        pr = self._params
        desired = self.desired_velocities() if desired is None else desired
        if not desired:
            return np.zeros_like(self._v)
        names = list(desired)
        requests = np.stack([(desired[k] - self._v) / pr.response_time for k in names])
        w = np.array([pr.weights[k] for k in names])
        if pr.combine == "allocate":
            return allocate_acceleration(requests * w[:, None, None], pr.max_accel)
        return clamp_norm(average_urges(requests, w), pr.max_accel)

    def step(self, dt: float) -> Flock:
        """Advance by dt: negotiate urges, add external forces, clamp speed, move.

        Semi-implicit Euler: v += a dt, clamped to [min_speed, max_speed], then p += v dt.
        Returns self.
        """
        dt = _check_dt(dt)
        pr = self._params
        if pr.obstacles and pr.max_speed * dt > pr.avoid_distance and not self._warned_dt:
            self._warned_dt = True
            warnings.warn(f"dt {dt:g} lets a boid at max_speed {pr.max_speed:g} cross "
                          f"{pr.max_speed * dt:.3g} in one step, more than avoid_distance "
                          f"{pr.avoid_distance:g}: it may jump into an obstacle (use a smaller "
                          "dt)", stacklevel=2)
        a = self.steering() + external_acceleration(self._v, pr.gravity, pr.wind, pr.drag,
                                                    pr.mass)
        v_new = clamp_speed(self._v + a * dt, pr.min_speed, pr.max_speed)
        self._a = (v_new - self._v) / dt
        self._v = v_new
        self._p = self._p + v_new * dt
        self.t += dt
        return self

    def quaternions(self, bank: float = 1.0, **frame: Any) -> np.ndarray:
        """Heading-and-bank quaternions (n, 4) of the boids now (see :func:`quat_from_heading`)."""
        return quat_from_heading(self._v, self._a, bank=bank, **frame)

    def run(self, steps: int, dt: float, record_every: int = 1,
            progress: Callable[[int, int], object] | None = None,
            bank: float = 1.0, **frame: Any) -> FlockClip:
        """Step ``steps`` times and record a clip (the first frame is the current state).

        Parameters
        ----------
        steps : int, >= 1
        dt : float, > 0
        record_every : int, >= 1
            Keep every k-th step.
        progress : callable(done, total), optional
            Called after each step, for a progress bar.
        bank, **frame
            Passed to :func:`quat_from_heading` (``forward``, ``body_up``, ``up``).

        Returns
        -------
        FlockClip
        """
        dt = _check_dt(dt)
        for name, value in (("steps", steps), ("record_every", record_every)):
            if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
                raise ValueError(f"`{name}` must be an integer >= 1; got {value!r}")
        m = steps // record_every + 1
        n = len(self)
        if m * n * 13 * 8 > 1 << 30:
            raise ValueError(f"a clip of {m:,} frames of {n:,} boids needs over 1 GiB; "
                             "record fewer frames (record_every) or fewer boids")
        t = np.empty(m)
        P, V, Q = np.empty((m, n, 3)), np.empty((m, n, 3)), np.empty((m, n, 4))
        order, near_mean, near_min = np.empty(m), np.empty(m), np.empty(m)

        def record(k: int) -> None:
            t[k], P[k], V[k] = self.t, self._p, self._v
            Q[k] = self.quaternions(bank, **frame)
            order[k] = order_parameter(self._v)
            if n > 1:
                d = nearest_neighbour_distances(self._p)
                near_mean[k], near_min[k] = d.mean(), d.min()
            else:
                near_mean[k] = near_min[k] = np.nan

        record(0)
        for k in range(1, steps + 1):
            self.step(dt)
            if k % record_every == 0:
                record(k // record_every)
            if progress is not None:
                progress(k, steps)
        return FlockClip(t, P, V, Q, order, near_mean, near_min)


# --------------------------------------------------------------------------- scenes

def random_flock(n: int, rng: np.random.Generator | int, params: FlockParams | None = None,
                 center: npt.ArrayLike = (0.0, 0.0, 0.0), size: float = 5.0,
                 heading: npt.ArrayLike = (1.0, 0.0, 0.0), jitter: float = 0.5,
                 speed: float | None = None) -> Flock:
    """A flock of n boids uniform in a cube of edge ``size``, flying roughly along ``heading``.

    Velocities are ``speed`` (default cruise speed) along heading plus Gaussian jitter of
    that relative size.
    """
    gen = _check_rng(rng)
    params = FlockParams() if params is None else params
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
        raise ValueError(f"`n` must be an integer >= 1; got {n!r}")
    c = _vec3("center", center)
    size = check_positive("size", size)
    speed = params.cruise_speed if speed is None else check_positive("speed", speed)
    h = _unit_rows(_vec3("heading", heading))
    p = c + gen.uniform(-size / 2, size / 2, (n, 3))
    v = speed * (h + check_positive("jitter", jitter, strict=False) * gen.standard_normal((n, 3)))
    return Flock(p, v, params, gen)


def obstacle_course(n: int, rng: np.random.Generator | int, combine: str = "allocate",
                    **overrides: Any) -> Flock:
    """A flock migrating along +x through a row of spheres above a ground plane (y = 0).

    The flock starts round (-14, 4, 0); spheres of radius 1.5-2.5 stand between x = -4 and
    x = 10. ``overrides`` replace fields of the scene's :class:`FlockParams`.
    """
    obstacles = (
        SphereObstacle((-4.0, 4.0, 1.5), 2.0), SphereObstacle((1.0, 3.0, -2.5), 2.5),
        SphereObstacle((2.0, 5.5, 3.5), 1.5), SphereObstacle((7.0, 4.0, 0.0), 2.0),
        PlaneObstacle((0.0, 0.0, 0.0), (0.0, 1.0, 0.0)),
    )
    base = dict(radius=2.5, fov=270.0, separation_radius=0.9, min_speed=1.0, cruise_speed=3.0,
                max_speed=4.0, max_accel=12.0, response_time=0.4, combine=combine,
                obstacles=obstacles, avoid_distance=1.5, avoid_strength=30.0,
                migration=MigrationGoal((1.0, 0.0, 0.0)),
                weights={"cohesion": 0.5, "migration": 0.6, "wander": 0.3})
    base.update(overrides)
    params = FlockParams(**base)
    gen = _check_rng(rng)
    flock = random_flock(n, gen, params, center=(-14.0, 4.0, 0.0), size=max(3.0, n ** (1 / 3)),
                         heading=(1.0, 0.0, 0.0), jitter=0.3)
    return flock


def turnback_scene(combine: str = "allocate", n_followers: int = 12,
                   rng: np.random.Generator | int = 0) -> Flock:
    """Opposing urges: the leader turns back west while the followers' migration says east.

    Everyone starts flying east. Boid 0, the leader, 4 ahead of the followers (spread round
    (0, 5, 0)), migrates along -x and so turns back. The followers feel a leader urge and a
    migratory urge along +x of the same weight and the same speed (both saturate at
    ``max_speed``). Plain averaging cancels the two: the followers slow down and hover,
    "moving nowhere", while the leader flies off. Allocation (leader before migration)
    serves the leader urge first, and they turn and follow; the budget left over still goes
    to migration, so they trail the leader at about half its speed.
    """
    check_choice("combine", combine, COMBINERS)
    gen = _check_rng(rng)
    n = n_followers + 1
    direction = np.tile([1.0, 0.0, 0.0], (n, 1))
    direction[0] = (-1.0, 0.0, 0.0)
    params = FlockParams(
        radius=2.0, fov=360.0, separation_radius=0.8, min_speed=0.0, cruise_speed=3.0,
        max_speed=3.0, max_accel=6.0, response_time=0.5, combine=combine,
        leader=LeaderGoal(0, distance=1.5), migration=MigrationGoal(direction),
        weights={"alignment": 0.0, "cohesion": 0.0},
        priorities=("separation", "leader", "migration"))
    p = np.empty((n, 3))
    p[0] = (4.0, 5.0, 0.0)
    p[1:] = (0.0, 5.0, 0.0) + gen.uniform(-1.5, 1.5, (n_followers, 3))
    v = np.zeros((n, 3))
    v[:, 0] = 3.0
    return Flock(p, v, params, gen)
