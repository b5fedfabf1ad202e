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

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from ..checks import check_flag, check_int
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
from . import _geometry

__all__ = ["LeaderGoal", "MigrationGoal", "PathGoal", "PlaneObstacle", "SphereObstacle"]


@dataclass(frozen=True, eq=False, init=False)
class SphereObstacle:
    """A solid ball the boids must stay out of.

    Parameters
    ----------
    center : array-like, shape (3,)
    radius : float, > 0
    """

    center: np.ndarray
    radius: float

    def __init__(self, center: npt.ArrayLike, radius: float) -> None:
        object.__setattr__(self, "center", check_vec3("center", center))
        object.__setattr__(self, "radius", bounded_positive("radius", radius))

    def signed_distance(self, p: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """Distance to the surface (negative inside), shape (n,), and outward normals (n, 3).

        Examples
        --------
        >>> d, normal = SphereObstacle((0, 0, 0), 1.0).signed_distance([[3.0, 0, 0]])
        >>> d.tolist(), normal.tolist()
        ([2.0], [[1.0, 0.0, 0.0]])
        """
        return _geometry.sphere_distance(self.center, self.radius, check_points("p", p))


@dataclass(frozen=True, eq=False, init=False)
class PlaneObstacle:
    """The half-space behind a plane (the ground, a wall): boids keep to the normal's side.

    Parameters
    ----------
    point : array-like, shape (3,)
        A point on the plane.
    normal : array-like, shape (3,)
        Points to the free side; normalised here.
    """

    point: np.ndarray
    normal: np.ndarray

    def __init__(self, point: npt.ArrayLike, normal: npt.ArrayLike) -> None:
        object.__setattr__(self, "point", check_vec3("point", point))
        object.__setattr__(self, "normal", check_unit("normal", normal))

    def signed_distance(self, p: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """Distance to the plane (negative behind it), shape (n,), and normals (n, 3).

        Examples
        --------
        >>> d, normal = PlaneObstacle((0, 0, 0), (0, 2, 0)).signed_distance([[1.0, -3.0, 0]])
        >>> d.tolist(), normal.tolist()
        ([-3.0], [[0.0, 1.0, 0.0]])
        """
        return _geometry.plane_distance(self.point, self.normal, check_points("p", p))


@dataclass(frozen=True, eq=False, init=False)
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

    Attributes
    ----------
    points : ndarray, shape (k + 1, 3)
        The vertices of the k segments (a closed path repeats the first at the end).
    arc_lengths : ndarray, shape (k + 1,)
        Arc length s at each vertex, from 0 to :attr:`length`.
    """

    points: np.ndarray
    closed: bool
    lookahead: float
    arc_lengths: np.ndarray = field(init=False, repr=False)

    def __init__(self, points: npt.ArrayLike, closed: bool = False, lookahead: float = 2.0) -> None:
        closed = check_flag("closed", closed)
        object.__setattr__(self, "closed", closed)
        pts = check_points("points", points)
        if pts.shape[0] < 2:
            raise ValueError(f"`points` must hold at least 2 vertices; got {pts.shape[0]}")
        if closed:
            pts = np.vstack([pts, pts[:1]])
        seg = np.diff(pts, axis=0)
        length = row_norms(seg)
        if np.any(length <= EPS):
            raise ValueError(
                f"`points` must not repeat a vertex; segment {int(np.argmin(length))}"
                " has zero length"
            )
        object.__setattr__(self, "points", pts)
        object.__setattr__(self, "lookahead", bounded_positive("lookahead", lookahead))
        object.__setattr__(self, "arc_lengths", np.concatenate([[0.0], np.cumsum(length)]))

    @property
    def length(self) -> float:
        """Total arc length of the path."""
        return float(self.arc_lengths[-1])

    def project(self, p: npt.ArrayLike) -> np.ndarray:
        """Arc length s of the nearest point of the path to each of p (n, 3); shape (n,).

        Examples
        --------
        >>> PathGoal([[0, 0, 0], [4, 0, 0]]).project([[1.0, 2.0, 0.0]]).tolist()
        [1.0]
        """
        return _geometry.project_on_path(self.points, self.arc_lengths, check_points("p", p))

    def point_at(self, s: npt.ArrayLike) -> np.ndarray:
        """Points at arc lengths s (wrapped on a closed path, clamped on an open one).

        ``s`` of any shape gives points of shape ``s.shape + (3,)``.

        Examples
        --------
        >>> PathGoal([[0, 0, 0], [4, 0, 0]]).point_at([1.0, 9.0]).tolist()
        [[1.0, 0.0, 0.0], [4.0, 0.0, 0.0]]
        """
        s = bounded_array("s", s)
        return _geometry.point_on_path(self.points, self.arc_lengths, self.closed, s)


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


@dataclass(frozen=True, eq=False, init=False)
class MigrationGoal:
    """A migratory urge: fly in ``direction`` at ``speed``.

    Parameters
    ----------
    direction : array-like, shape (3,) or (n, 3)
        One heading for the whole flock, or one per boid; a zero row means no urge.
    speed : float, optional
        Desired speed; defaults to the flock's ``cruise_speed``.
    """

    direction: np.ndarray
    speed: float | None

    def __init__(self, direction: npt.ArrayLike, speed: float | None = None) -> None:
        d = bounded_array("direction", direction, ndim=(1, 2), last_axis=3)
        object.__setattr__(self, "direction", unit_rows(d))
        object.__setattr__(
            self, "speed", None if speed is None else bounded_positive("speed", speed)
        )


def check_obstacles(name: str, obstacles: object) -> tuple[SphereObstacle | PlaneObstacle, ...]:
    """Raise unless ``obstacles`` is a sequence of SphereObstacle or PlaneObstacle; a tuple."""
    if isinstance(obstacles, (str, bytes)) or not isinstance(obstacles, (Sequence, set, frozenset)):
        raise ValueError(
            f"`{name}` must be a sequence of SphereObstacle or PlaneObstacle; "
            f"got {type(obstacles).__name__}"
        )
    for k, ob in enumerate(obstacles):
        if not isinstance(ob, (SphereObstacle, PlaneObstacle)):
            raise ValueError(
                f"`{name}[{k}]` must be a SphereObstacle or PlaneObstacle; got {type(ob).__name__}"
            )
    return tuple(obstacles)
