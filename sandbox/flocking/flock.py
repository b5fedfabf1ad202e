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

The parts live in modules of their own, all re-exported by :mod:`sandbox.flocking`:
:mod:`~sandbox.flocking.neighbours` (who sees whom), :mod:`~sandbox.flocking.environment`
(obstacles and goals), :mod:`~sandbox.flocking.urges` (the desired velocities),
:mod:`~sandbox.flocking.allocation` (negotiating them), :mod:`~sandbox.flocking.heading` (an
orientation for the model) and :mod:`~sandbox.flocking.scenes` (ready-made flocks); this
module holds the parameters, the flock that steps them, its clips and its metrics. A step
runs the same math as those public functions, from :mod:`sandbox.flocking._kernel`, on state
the flock checked once.

The simulation contract, shared with :class:`sandbox.particles.ParticleSystem`: the state is
``positions`` and ``velocities`` (n, 3) at time ``t``; ``step(dt)`` advances it and returns
the simulation; ``run(steps, dt, record_every=1, progress=None)`` records a clip whose fields
hold, frame by frame, the attributes of the same name (``positions``, ``velocities``,
``quaternions`` ...); ``rng``, a numpy Generator or an integer seed, is a required argument.

Conventions: positions ``p`` and velocities ``v`` of shape (n, 3), y up, seconds, angles in
degrees only for ``fov``; quaternions scalar-first ``[s, x, y, z]``. Coordinates, lengths,
speeds, times and strengths are finite real numbers of magnitude at most 1e100 (positive
ones at least 1e-100): within that range no square or quotient a step forms overflows, and
the entries refuse what lies outside it. Resource guards, each raised on purpose by
assigning the module constant: :data:`MAX_BOIDS` boids, :data:`MAX_STEPS` steps and
:data:`MAX_BOID_STEPS` boid-steps per run, :data:`MAX_PAIRS` neighbour pairs.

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
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any

import numpy as np
import numpy.typing as npt

from ..checks import check_choice, check_int, check_rng
from ..stepping import check_progress, run_recorded
from ..vectors import (
    MAX_MAGNITUDE,
    bounded_in_range,
    bounded_positive,
    bounded_real,
    check_frames,
    check_points,
    check_vec3,
    row_norms,
    unit_rows,
)
from . import _kernel
from .environment import (
    LeaderGoal,
    MigrationGoal,
    PathGoal,
    PlaneObstacle,
    SphereObstacle,
    check_obstacles,
)
from .heading import quat_from_heading
from .neighbours import (
    Neighbours,
    check_neighbours,
    find_neighbours,
    nearest_neighbour_distances,
)

__all__ = [
    "COMBINERS",
    "MAX_BOIDS",
    "MAX_BOID_STEPS",
    "MAX_STEPS",
    "URGES",
    "Flock",
    "FlockClip",
    "FlockParams",
    "order_parameter",
    "spread",
]

#: Urge names, in the default priority order (most important first).
URGES = (
    "avoidance",
    "separation",
    "alignment",
    "leader",
    "path",
    "cohesion",
    "migration",
    "wander",
)
COMBINERS = ("allocate", "average")
MAX_BOIDS = 200_000
"""Largest flock accepted; raise it (``sandbox.flocking.flock.MAX_BOIDS = ...``) on purpose."""
MAX_STEPS = 100_000
"""Most steps one :meth:`Flock.run` takes; raise it (``sandbox.flocking.flock.MAX_STEPS = ...``) on
purpose."""
MAX_BOID_STEPS = 100_000_000
"""Most boid-steps (steps times boids) one :meth:`Flock.run` takes, a bound on its work;
raise it (``sandbox.flocking.flock.MAX_BOID_STEPS = ...``) on purpose."""
_CLIP_BYTES = 1 << 30


def check_boids(name: str, n: object, low: int = 1, others: int = 0) -> int:
    """A number of boids in [low, MAX_BOIDS - others] (``others`` boids join them); or raise.

    Reads :data:`MAX_BOIDS` at the call, so that raising it on purpose reaches every entry.
    """
    return check_int(
        name,
        n,
        low=low,
        high=MAX_BOIDS - others,
        hint=" (raise sandbox.flocking.flock.MAX_BOIDS on purpose)",
    )


# --------------------------------------------------------------------------- parameters

_DEFAULT_WEIGHTS = {
    "avoidance": 1.0,
    "separation": 1.0,
    "alignment": 1.0,
    "leader": 1.0,
    "path": 1.0,
    "cohesion": 1.0,
    "migration": 1.0,
    "wander": 0.0,
}


@dataclass(frozen=True, eq=False, init=False)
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

    Raises
    ------
    ValueError
        A value out of range or of the wrong kind, named.

    Warns
    -----
    UserWarning
        Obstacles with an avoidance field shorter than a boid's stopping distance
        ``max_speed² / (2 max_accel)``.
    """

    radius: float
    fov: float
    separation_radius: float
    max_neighbours: int | None
    min_speed: float
    cruise_speed: float
    max_speed: float
    max_accel: float
    response_time: float
    combine: str
    weights: Mapping[str, float]
    priorities: tuple[str, ...]
    obstacles: tuple[SphereObstacle | PlaneObstacle, ...]
    avoid_distance: float
    avoid_strength: float
    path: PathGoal | None
    leader: LeaderGoal | None
    migration: MigrationGoal | None
    gravity: np.ndarray
    wind: np.ndarray
    drag: float
    mass: float

    def __init__(
        self,
        radius: float = 3.0,
        fov: float = 270.0,
        separation_radius: float = 1.0,
        max_neighbours: int | None = None,
        min_speed: float = 0.5,
        cruise_speed: float = 2.0,
        max_speed: float = 4.0,
        max_accel: float = 10.0,
        response_time: float = 0.5,
        combine: str = "allocate",
        weights: Mapping[str, float] | None = None,
        priorities: Sequence[str] = URGES,
        obstacles: Sequence[SphereObstacle | PlaneObstacle] = (),
        avoid_distance: float = 2.0,
        avoid_strength: float = 20.0,
        path: PathGoal | None = None,
        leader: LeaderGoal | None = None,
        migration: MigrationGoal | None = None,
        gravity: npt.ArrayLike = (0.0, 0.0, 0.0),
        wind: npt.ArrayLike = (0.0, 0.0, 0.0),
        drag: float = 0.0,
        mass: float = 1.0,
    ) -> None:
        set_ = object.__setattr__  # a frozen dataclass: the fields are set once, here
        for name, value in (
            ("radius", radius),
            ("separation_radius", separation_radius),
            ("cruise_speed", cruise_speed),
            ("max_speed", max_speed),
            ("max_accel", max_accel),
            ("response_time", response_time),
            ("avoid_distance", avoid_distance),
            ("avoid_strength", avoid_strength),
            ("mass", mass),
        ):
            set_(self, name, bounded_positive(name, value))
        set_(self, "drag", bounded_positive("drag", drag, strict=False))
        set_(self, "fov", bounded_in_range("fov", fov, 0.0, 360.0))
        set_(self, "min_speed", self._speeds(min_speed))
        if max_neighbours is not None:
            max_neighbours = check_int("max_neighbours", max_neighbours, low=1)
        set_(self, "max_neighbours", max_neighbours)
        set_(self, "combine", check_choice("combine", combine, COMBINERS))
        set_(self, "weights", _weights({} if weights is None else weights))
        set_(self, "priorities", _priorities(priorities))
        set_(self, "obstacles", check_obstacles("obstacles", obstacles))
        set_(self, "path", _goal("path", path, PathGoal))
        set_(self, "leader", _goal("leader", leader, LeaderGoal))
        set_(self, "migration", _goal("migration", migration, MigrationGoal))
        set_(self, "gravity", check_vec3("gravity", gravity))
        set_(self, "wind", check_vec3("wind", wind))
        if self.obstacles:
            self._warn_if_boids_cannot_stop()

    def _speeds(self, min_speed: float) -> float:
        """The checked ``min_speed``, once ``cruise_speed`` and ``max_speed`` are set."""
        low = bounded_positive("min_speed", min_speed, strict=False)
        if low > self.max_speed:
            raise ValueError(
                f"`min_speed` must lie in [0, `max_speed` = {self.max_speed:g}]; got {low:g}"
            )
        if self.cruise_speed > self.max_speed:
            raise ValueError(
                f"`cruise_speed` must not exceed `max_speed` ({self.max_speed:g}); "
                f"got {self.cruise_speed:g}"
            )
        return low

    def _warn_if_boids_cannot_stop(self) -> None:
        """Warn when a boid at full speed cannot brake within the avoidance field."""
        stopping = self.max_speed**2 / (2 * self.max_accel)
        if stopping > self.avoid_distance:
            warnings.warn(
                f"a boid at max_speed {self.max_speed:g} needs {stopping:.3g} to stop with "
                f"max_accel {self.max_accel:g}, more than avoid_distance "
                f"{self.avoid_distance:g}: boids may enter obstacles",
                stacklevel=3,
            )


def _goal(name: str, goal: object, kind: type) -> Any:
    """``goal`` if it is None or a ``kind``; or raise."""
    if goal is not None and not isinstance(goal, kind):
        raise ValueError(f"`{name}` must be None or a {kind.__name__}; got {type(goal).__name__}")
    return goal


def _weights(weights: object) -> Mapping[str, float]:
    """The urge weights over the defaults, read-only (change them through replace())."""
    if not isinstance(weights, Mapping):
        raise ValueError(
            f"`weights` must be a mapping of urge name to weight; got {type(weights).__name__}"
        )
    out = dict(_DEFAULT_WEIGHTS)
    for name, w in dict(weights).items():
        check_choice("weights key", name, URGES)
        out[name] = bounded_positive(f"weights[{name!r}]", w, strict=False)
    return MappingProxyType(out)


def _priorities(priorities: object) -> tuple[str, ...]:
    """The priority order: the names given, then the other urges in the default order."""
    if isinstance(priorities, str):
        order = [priorities]
    elif isinstance(priorities, (Sequence, set, frozenset)):
        order = list(priorities)
    else:
        raise ValueError(
            f"`priorities` must be a sequence of urge names; got {type(priorities).__name__}"
        )
    for name in order:
        check_choice("priorities entry", name, URGES)
    dupes = sorted({n for n in order if order.count(n) > 1})
    if dupes:
        raise ValueError(f"`priorities` must name each urge once; got {dupes} repeated")
    return tuple(order) + tuple(u for u in URGES if u not in order)


# --------------------------------------------------------------------------- metrics


def order_parameter(v: npt.ArrayLike) -> float:
    """Mean alignment |Σ v̂_i| / n in [0, 1]: 1 when all fly the same way (Vicsek et al. 1995).

    Examples
    --------
    >>> order_parameter([[1.0, 0, 0], [2.0, 0, 0]]), order_parameter([[1.0, 0, 0], [-1.0, 0, 0]])
    (1.0, 0.0)
    """
    v = check_points("v", v)
    return float(row_norms(unit_rows(v).sum(axis=0)) / max(v.shape[0], 1))


def spread(p: npt.ArrayLike) -> float:
    """Root-mean-square distance of the boids from their centroid.

    Examples
    --------
    >>> spread([[1.0, 0, 0], [-1.0, 0, 0]])
    1.0
    """
    p = check_points("p", p)
    if p.shape[0] == 0:
        raise ValueError("`p` must hold at least one boid; got shape (0, 3)")
    return float(np.sqrt(np.mean(np.sum((p - p.mean(axis=0)) ** 2, axis=1))))


# --------------------------------------------------------------------------- the clip


@dataclass(frozen=True, eq=False, init=False)
class FlockClip:
    """A recorded run of n boids: m frames at times ``t``, checked when it is made.

    Each field holds, frame by frame, the flock's attribute of the same name.

    Parameters
    ----------
    t : array-like, shape (m,)
        Times (s), non-decreasing.
    positions, velocities : array-like, shape (m, n, 3)
    quaternions : array-like, shape (m, n, 4)
        Scalar-first headings with bank ([s, x, y, z], unit).
    order : array-like, shape (m,)
        Mean alignment (:func:`order_parameter`) in [0, 1].
    nearest_mean, nearest_min : array-like, shape (m,)
        Mean and smallest nearest-neighbour distance, >= 0; NaN for a flock of one boid.

    Examples
    --------
    >>> clip = FlockClip([0.0], [[[0, 0, 0]]], [[[1, 0, 0]]], [[[1, 0, 0, 0]]], [1.0],
    ...                  [np.nan], [np.nan])
    >>> clip.positions.shape, clip.quaternions.shape
    ((1, 1, 3), (1, 1, 4))
    """

    t: np.ndarray
    positions: np.ndarray
    velocities: np.ndarray
    quaternions: np.ndarray
    order: np.ndarray
    nearest_mean: np.ndarray
    nearest_min: np.ndarray

    def __init__(
        self,
        t: npt.ArrayLike,
        positions: npt.ArrayLike,
        velocities: npt.ArrayLike,
        quaternions: npt.ArrayLike,
        order: npt.ArrayLike,
        nearest_mean: npt.ArrayLike,
        nearest_min: npt.ArrayLike,
    ) -> None:
        times = check_frames("t", t, (None,))
        if times.size == 0 or np.any(np.diff(times) < 0):
            raise ValueError(f"`t` must hold at least one time, non-decreasing; got {times}")
        p = check_frames("positions", positions, (times.size, None, 3))
        m, n = p.shape[:2]
        set_ = object.__setattr__
        set_(self, "t", times)
        set_(self, "positions", p)
        set_(self, "velocities", check_frames("velocities", velocities, (m, n, 3)))
        set_(self, "quaternions", check_frames("quaternions", quaternions, (m, n, 4)))
        set_(self, "order", check_frames("order", order, (m,)))
        for name, value in (("nearest_mean", nearest_mean), ("nearest_min", nearest_min)):
            d = check_frames(name, value, (m,), allow_nan=n == 1)  # one boid: nobody to measure
            if np.any(d < 0):
                raise ValueError(f"`{name}` must be non-negative; got {np.nanmin(d):g}")
            set_(self, name, d)


# --------------------------------------------------------------------------- the flock


class Flock:
    """A flock of boids stepped through time; the spatial index is rebuilt every step.

    Parameters
    ----------
    positions, velocities : array-like, shape (n, 3)
        Initial state (copied).
    params : FlockParams
    rng : numpy.random.Generator or int
        Randomness of the wander urge; the same seed gives the same run.

    Attributes
    ----------
    positions, velocities : ndarray, shape (n, 3)
        Read-only views of the current state.
    t : float
        Time simulated so far.

    Examples
    --------
    >>> from sandbox.flocking import random_flock
    >>> flock = random_flock(np.random.default_rng(1), 50)
    >>> flock.step(1 / 30).positions.shape
    (50, 3)

    Taught in: chapters/14_flocking.ipynb
    """

    def __init__(
        self,
        positions: npt.ArrayLike,
        velocities: npt.ArrayLike,
        params: FlockParams,
        rng: np.random.Generator | int,
    ) -> None:
        shape = np.shape(positions)
        if len(shape) == 2 and shape[0] > MAX_BOIDS:  # before the positions are copied
            raise ValueError(
                f"`positions`: {shape[0]:,} boids exceed the limit {MAX_BOIDS:,} "
                "(raise sandbox.flocking.flock.MAX_BOIDS on purpose)"
            )
        p = check_points("positions", positions)
        n = p.shape[0]
        if n == 0:
            raise ValueError("`positions` must hold at least one boid; got shape (0, 3)")
        self._p = p
        self._v = check_points("velocities", velocities, n)
        self._a = np.zeros_like(p)
        self.params = params
        self._rng = check_rng("rng", rng)
        self._warned_dt = False
        self.t = 0.0

    @property
    def params(self) -> FlockParams:
        return self._params

    @params.setter
    def params(self, value: FlockParams) -> None:
        if not isinstance(value, FlockParams):
            raise ValueError(f"`params` must be a FlockParams; got {type(value).__name__}")
        n = self._p.shape[0]
        if value.leader is not None and value.leader.index >= n:
            raise ValueError(
                f"`leader.index` must be below the flock size {n}; got {value.leader.index}"
            )
        direction = None if value.migration is None else value.migration.direction
        if direction is not None and direction.ndim == 2 and direction.shape[0] != n:
            raise ValueError(
                f"`migration.direction` must have shape (3,) or ({n}, 3); got {direction.shape}"
            )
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
        ``neighbours``, when given, must be this flock's (``neighbours.n == len(flock)``).
        The urges are those of :mod:`sandbox.flocking.urges`, on the flock's own checked
        state and parameters.
        """
        pr, p, v = self._params, self._p, self._v
        if neighbours is None:
            nb = self.neighbours()
        else:
            nb = check_neighbours("neighbours", neighbours, len(self))
        make: dict[str, Callable[[], np.ndarray]] = {
            "separation": lambda: _kernel.separation(v, nb, pr.separation_radius, pr.cruise_speed),
            "alignment": lambda: _kernel.alignment(v, nb),
            "cohesion": lambda: _kernel.cohesion(v, nb, pr.radius, pr.cruise_speed),
            "wander": lambda: _kernel.wander(v, self._rng, pr.cruise_speed),
        }
        if pr.obstacles:
            make["avoidance"] = lambda: _kernel.avoidance(
                p, v, pr.obstacles, pr.avoid_distance, pr.avoid_strength, pr.response_time
            )
        path, leader, migration = pr.path, pr.leader, pr.migration
        if path is not None:
            make["path"] = lambda: _kernel.path(p, path, pr.cruise_speed)
        if leader is not None:
            make["leader"] = lambda: _kernel.leader(p, v, leader, pr.max_speed, pr.response_time)
        if migration is not None:
            make["migration"] = lambda: _kernel.migration(v, migration, pr.cruise_speed)
        return {
            name: make[name]() for name in pr.priorities if name in make and pr.weights[name] > 0
        }

    def steering(self, desired: Mapping[str, npt.ArrayLike] | None = None) -> np.ndarray:
        """The negotiated steering acceleration (n, 3), before external forces.

        ``desired`` maps urge names to desired velocities (n, 3), most important first for
        allocation (as :meth:`desired_velocities` returns them); None computes them.
        """
        pr = self._params
        wanted = self.desired_velocities() if desired is None else self._check_desired(desired)
        if not wanted:
            return np.zeros_like(self._v)
        names = list(wanted)
        requests = np.stack([(wanted[k] - self._v) / pr.response_time for k in names])
        w = np.array([pr.weights[k] for k in names])
        if pr.combine == "allocate":
            return _kernel.allocate_acceleration(requests * w[:, None, None], pr.max_accel)
        if not w.sum() > 0:
            return np.zeros_like(self._v)
        return _kernel.clamp_norm(_kernel.average_urges(requests, w), pr.max_accel)

    def _check_desired(self, desired: object) -> dict[str, np.ndarray]:
        if not isinstance(desired, Mapping):
            raise ValueError(
                f"`desired` must be a mapping of urge name to desired velocities; "
                f"got {type(desired).__name__}"
            )
        out = {}
        for name, value in desired.items():
            check_choice("desired key", name, URGES)
            out[name] = check_points(f"desired[{name!r}]", value, len(self))
        return out

    def step(self, dt: float) -> Flock:
        """Advance by dt: negotiate urges, add external forces, clamp speed, move.

        Semi-implicit Euler: v += a dt, clamped to [min_speed, max_speed], then p += v dt.
        Returns self.
        """
        dt = bounded_positive("dt", dt)
        pr = self._params
        if pr.obstacles and pr.max_speed * dt > pr.avoid_distance and not self._warned_dt:
            self._warned_dt = True
            warnings.warn(
                f"dt {dt:g} lets a boid at max_speed {pr.max_speed:g} cross "
                f"{pr.max_speed * dt:.3g} in one step, more than avoid_distance "
                f"{pr.avoid_distance:g}: it may jump into an obstacle (use a smaller "
                "dt)",
                stacklevel=2,
            )
        a = self.steering() + _kernel.external(self._v, pr.gravity, pr.wind, pr.drag / pr.mass)
        v_new = _kernel.clamp_speed(self._v + a * dt, pr.min_speed, pr.max_speed)
        p_new = self._p + v_new * dt
        reach = float(np.max(np.abs(p_new))) if p_new.size else 0.0
        if not reach <= MAX_MAGNITUDE:
            raise ValueError(
                f"`dt` {dt:g} moves boids to {reach:g}, beyond the coordinates "
                f"±{MAX_MAGNITUDE:g} a flock supports (use a smaller dt)"
            )
        self._a = (v_new - self._v) / dt
        self._v = v_new
        self._p = p_new
        self.t += dt
        return self

    def quaternions(self, bank: float = 1.0, **frame: Any) -> np.ndarray:
        """Heading-and-bank quaternions (n, 4) of the boids now (see :func:`quat_from_heading`)."""
        return quat_from_heading(self._v, self._a, bank=bank, **frame)

    def run(
        self,
        steps: int,
        dt: float,
        record_every: int = 1,
        progress: Callable[[int, int], object] | None = None,
        bank: float = 1.0,
        **frame: Any,
    ) -> FlockClip:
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

        Raises
        ------
        ValueError
            Bad arguments, more than :data:`MAX_STEPS` steps or :data:`MAX_BOID_STEPS`
            boid-steps, or a clip over 1 GiB; all checked before the first step.
        """
        dt = bounded_positive("dt", dt)
        steps, record_every = self._check_run(steps, record_every, progress)
        bank = bounded_real("bank", bank)
        n, m = len(self), steps // record_every + 1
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

        run_recorded(self.step, record, steps, dt, record_every, progress)
        return FlockClip(t, P, V, Q, order, near_mean, near_min)

    def _check_run(self, steps: object, record_every: object, progress: object) -> tuple[int, int]:
        """Checked ``steps`` and ``record_every`` of a run, within its guards."""
        n = len(self)
        steps = check_int(
            "steps",
            steps,
            low=1,
            high=MAX_STEPS,
            hint=" (raise sandbox.flocking.flock.MAX_STEPS on purpose)",
        )
        if steps * n > MAX_BOID_STEPS:
            raise ValueError(
                f"`steps` = {steps:,} of {n:,} boids is {steps * n:,} boid-steps, "
                f"above the limit {MAX_BOID_STEPS:,} (take fewer steps or boids, "
                "or raise sandbox.flocking.flock.MAX_BOID_STEPS on purpose)"
            )
        every = check_int("record_every", record_every, low=1)
        check_progress(progress)
        m = steps // every + 1
        if m * n * 13 * 8 > _CLIP_BYTES:
            raise ValueError(
                f"a clip of {m:,} frames of {n:,} boids needs over 1 GiB; "
                "record fewer frames (record_every) or fewer boids"
            )
        return steps, every
