"""What a boid steers round or towards: obstacles and goals (§17.7).

Obstacles are solids the flock must keep out of: a ball (:class:`SphereObstacle`) and the
half-space behind a plane such as the ground (:class:`PlaneObstacle`). Each reports a
signed distance (negative inside) and the outward normal, from which
:func:`sandbox.flocking.urges.avoidance_velocity` builds a repulsive field of limited extent.

Goals give the target-like urges something to aim for: a polyline to follow with a
lookahead along its arc length (:class:`PathGoal`), a flock member to trail
(:class:`LeaderGoal`), a migratory heading (:class:`MigrationGoal`). All are frozen
dataclasses that validate and normalise their fields once, at construction.

Conventions: positions of shape (n, 3), y up, lengths in the flock's units, arc length
``s`` along a path; normals and directions are stored as unit vectors. Coordinates and
lengths are finite, of magnitude at most 1e100 (positive lengths at least 1e-100).

References
----------
Reynolds, C. W. (1999). Steering behaviors for autonomous characters. Game Developers
Conference (path following, leader following, obstacle avoidance).

Taught in: chapters/14_flocking.ipynb
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ..checks import check_int
from ..vectors import (
    EPS,
    bounded_array,
    bounded_positive,
    check_points,
    check_unit,
    check_vec3,
    row_norms,
    unit_rows,
)

__all__ = ["LeaderGoal", "MigrationGoal", "PathGoal", "PlaneObstacle", "SphereObstacle"]

_PROJECT_BLOCK = 1 << 18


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
        object.__setattr__(self, "center", check_vec3("center", self.center))
        object.__setattr__(self, "radius", bounded_positive("radius", self.radius))

    def signed_distance(self, p: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """Distance to the surface (negative inside), shape (n,), and outward normals (n, 3).

        Examples
        --------
        >>> d, normal = SphereObstacle((0, 0, 0), 1.0).signed_distance([[3.0, 0, 0]])
        >>> d.tolist(), normal.tolist()
        ([2.0], [[1.0, 0.0, 0.0]])
        """
        return self._signed_distance(check_points("p", p))

    def _signed_distance(self, p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        rel = p - self.center
        r = row_norms(rel)
        normal = unit_rows(rel)
        normal[r <= EPS] = (0.0, 1.0, 0.0)  # at the very centre any way out will do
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
        object.__setattr__(self, "point", check_vec3("point", self.point))
        object.__setattr__(self, "normal", check_unit("normal", self.normal))

    def signed_distance(self, p: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """Distance to the plane (negative behind it), shape (n,), and normals (n, 3).

        Examples
        --------
        >>> d, normal = PlaneObstacle((0, 0, 0), (0, 2, 0)).signed_distance([[1.0, -3.0, 0]])
        >>> d.tolist(), normal.tolist()
        ([-3.0], [[0.0, 1.0, 0.0]])
        """
        return self._signed_distance(check_points("p", p))

    def _signed_distance(self, p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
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
        if not isinstance(self.closed, (bool, np.bool_)):
            raise ValueError(f"`closed` must be True or False; got {self.closed!r}")
        object.__setattr__(self, "closed", bool(self.closed))
        pts = check_points("points", self.points)
        if pts.shape[0] < 2:
            raise ValueError(f"`points` must hold at least 2 vertices; got {pts.shape[0]}")
        if self.closed:
            pts = np.vstack([pts, pts[:1]])
        seg = np.diff(pts, axis=0)
        length = row_norms(seg)
        if np.any(length <= EPS):
            raise ValueError(
                f"`points` must not repeat a vertex; segment {int(np.argmin(length))}"
                " has zero length"
            )
        object.__setattr__(self, "points", pts)
        object.__setattr__(self, "lookahead", bounded_positive("lookahead", self.lookahead))
        object.__setattr__(self, "_s", np.concatenate([[0.0], np.cumsum(length)]))

    @property
    def length(self) -> float:
        """Total arc length of the path."""
        return float(self._s[-1])

    def project(self, p: npt.ArrayLike) -> np.ndarray:
        """Arc length s of the nearest point of the path to each of p (n, 3); shape (n,).

        Examples
        --------
        >>> PathGoal([[0, 0, 0], [4, 0, 0]]).project([[1.0, 2.0, 0.0]]).tolist()
        [1.0]
        """
        return self._project(check_points("p", p))

    def _project(self, p: np.ndarray) -> np.ndarray:
        # every point against every segment, in blocks of points so that the (rows, k, 3)
        # temporaries stay near a million numbers however many points and vertices
        k = self.points.shape[0] - 1
        rows = max(1, _PROJECT_BLOCK // k)
        if p.shape[0] <= rows:
            return self._project_block(p)
        return np.concatenate(
            [self._project_block(p[i : i + rows]) for i in range(0, p.shape[0], rows)]
        )

    def _project_block(self, p: np.ndarray) -> np.ndarray:
        a, b = self.points[:-1], self.points[1:]
        ab = b - a
        rel = p[:, None, :] - a[None]  # (n, k, 3)
        frac = np.clip(np.einsum("nki,ki->nk", rel, ab) / np.einsum("ki,ki->k", ab, ab), 0, 1)
        gap = rel - frac[..., None] * ab
        best = np.argmin(np.einsum("nki,nki->nk", gap, gap), axis=1)
        rows = np.arange(p.shape[0])
        return self._s[best] + frac[rows, best] * (self._s[best + 1] - self._s[best])

    def point_at(self, s: npt.ArrayLike) -> np.ndarray:
        """Points at arc lengths s (wrapped on a closed path, clamped on an open one).

        ``s`` of any shape gives points of shape ``s.shape + (3,)``.

        Examples
        --------
        >>> PathGoal([[0, 0, 0], [4, 0, 0]]).point_at([1.0, 9.0]).tolist()
        [[1.0, 0.0, 0.0], [4.0, 0.0, 0.0]]
        """
        return self._point_at(bounded_array("s", s))

    def _point_at(self, s: np.ndarray) -> np.ndarray:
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
        object.__setattr__(self, "index", check_int("index", self.index, low=0))
        object.__setattr__(
            self, "distance", bounded_positive("distance", self.distance, strict=False)
        )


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
        d = bounded_array("direction", self.direction, ndim=(1, 2), last_axis=3)
        object.__setattr__(self, "direction", unit_rows(d))
        if self.speed is not None:
            object.__setattr__(self, "speed", bounded_positive("speed", self.speed))
