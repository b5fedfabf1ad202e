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

The parts live in modules of their own, re-exported here so that ``sandbox.flocking.flock``
stays the one import: :mod:`sandbox.flocking.neighbours` (who sees whom),
:mod:`sandbox.flocking.environment` (obstacles and goals), :mod:`sandbox.flocking.urges`
(the desired velocities), :mod:`sandbox.flocking.allocation` (negotiating them) and
:mod:`sandbox.flocking.heading` (an orientation for the model); this module holds the
parameters, the flock that steps them, its metrics and the scenes.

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
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

import numpy as np
import numpy.typing as npt

from ..checks import check_choice, check_int
from ..vectors import (
    MAX_MAGNITUDE,
    bounded_in_range,
    bounded_positive,
    bounded_real,
    check_points,
    check_rng_arg,
    check_unit,
    check_vec3,
    row_norms,
    unit_rows,
)
from .allocation import (
    _allocate_acceleration,
    _average_urges,
    _clamp_norm,
    _clamp_speed,
)
from .environment import LeaderGoal, MigrationGoal, PathGoal, PlaneObstacle, SphereObstacle
from .heading import quat_from_heading
from .neighbours import (
    Neighbours,
    check_neighbours,
    find_neighbours,
    nearest_neighbour_distances,
)
from .urges import (
    _alignment,
    _avoidance,
    _cohesion,
    _external,
    _leader,
    _migration,
    _path,
    _separation,
    _wander,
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
    "obstacle_course",
    "order_parameter",
    "random_flock",
    "spread",
    "turnback_scene",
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
        for name in (
            "radius",
            "separation_radius",
            "cruise_speed",
            "max_speed",
            "max_accel",
            "response_time",
            "avoid_distance",
            "avoid_strength",
            "mass",
        ):
            set_(self, name, bounded_positive(name, getattr(self, name)))
        set_(self, "drag", bounded_positive("drag", self.drag, strict=False))
        set_(self, "fov", bounded_in_range("fov", self.fov, 0.0, 360.0))
        set_(self, "min_speed", bounded_positive("min_speed", self.min_speed, strict=False))
        if self.min_speed > self.max_speed:
            raise ValueError(
                f"`min_speed` must lie in [0, `max_speed` = {self.max_speed:g}]; "
                f"got {self.min_speed:g}"
            )
        if self.cruise_speed > self.max_speed:
            raise ValueError(
                f"`cruise_speed` must not exceed `max_speed` ({self.max_speed:g}); "
                f"got {self.cruise_speed:g}"
            )
        if self.max_neighbours is not None:
            set_(self, "max_neighbours", check_int("max_neighbours", self.max_neighbours, low=1))
        check_choice("combine", self.combine, COMBINERS)
        if not isinstance(self.weights, Mapping):
            raise ValueError(
                f"`weights` must be a mapping of urge name to weight; got "
                f"{type(self.weights).__name__}"
            )
        weights = dict(_DEFAULT_WEIGHTS)
        for name, w in dict(self.weights).items():
            check_choice("weights key", name, URGES)
            weights[name] = bounded_positive(f"weights[{name!r}]", w, strict=False)
        set_(self, "weights", MappingProxyType(weights))  # read-only: change via replace()
        if isinstance(self.priorities, str):
            order = [self.priorities]
        elif isinstance(self.priorities, (Sequence, set, frozenset)):
            order = list(self.priorities)
        else:
            raise ValueError(
                f"`priorities` must be a sequence of urge names; got "
                f"{type(self.priorities).__name__}"
            )
        for name in order:
            check_choice("priorities entry", name, URGES)
        dupes = sorted({n for n in order if order.count(n) > 1})
        if dupes:
            raise ValueError(f"`priorities` must name each urge once; got {dupes} repeated")
        set_(self, "priorities", tuple(order) + tuple(u for u in URGES if u not in order))
        if isinstance(self.obstacles, (str, bytes)) or not isinstance(
            self.obstacles, (Sequence, set, frozenset)
        ):
            raise ValueError(
                f"`obstacles` must be a sequence of SphereObstacle or PlaneObstacle; "
                f"got {type(self.obstacles).__name__}"
            )
        for k, ob in enumerate(self.obstacles):
            if not isinstance(ob, (SphereObstacle, PlaneObstacle)):
                raise ValueError(
                    f"`obstacles[{k}]` must be a SphereObstacle or PlaneObstacle; "
                    f"got {type(ob).__name__}"
                )
        set_(self, "obstacles", tuple(self.obstacles))
        for name, kind in (
            ("path", PathGoal),
            ("leader", LeaderGoal),
            ("migration", MigrationGoal),
        ):
            value = getattr(self, name)
            if value is not None and not isinstance(value, kind):
                raise ValueError(
                    f"`{name}` must be None or a {kind.__name__}; got {type(value).__name__}"
                )
        set_(self, "gravity", check_vec3("gravity", self.gravity))
        set_(self, "wind", check_vec3("wind", self.wind))
        stopping = self.max_speed**2 / (2 * self.max_accel)
        if self.obstacles and stopping > self.avoid_distance:
            warnings.warn(
                f"a boid at max_speed {self.max_speed:g} needs {stopping:.3g} to stop with "
                f"max_accel {self.max_accel:g}, more than avoid_distance "
                f"{self.avoid_distance:g}: boids may enter obstacles",
                stacklevel=3,
            )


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

    def __init__(
        self,
        positions: npt.ArrayLike,
        velocities: npt.ArrayLike,
        params: FlockParams,
        rng: np.random.Generator | int,
    ) -> None:
        shape = np.shape(positions)
        if len(shape) == 2 and shape[0] > MAX_BOIDS:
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
        self._rng = check_rng_arg(rng)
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
            raise ValueError(
                f"`leader.index` must be below the flock size {self._p.shape[0]}; "
                f"got {value.leader.index}"
            )
        if (
            value.migration is not None
            and value.migration.direction.ndim == 2
            and value.migration.direction.shape[0] != self._p.shape[0]
        ):
            raise ValueError(
                f"`migration.direction` must have shape (3,) or "
                f"({self._p.shape[0]}, 3); got {value.migration.direction.shape}"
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
        The urges are those of :mod:`sandbox.flocking.urges`, called on the flock's own
        checked state and parameters.
        """
        pr = self._params
        p, v = self._p, self._v
        nb = self.neighbours() if neighbours is None else check_neighbours(neighbours, len(self))
        make: dict[str, Callable[[], np.ndarray]] = {
            "separation": lambda: _separation(v, nb, pr.separation_radius, pr.cruise_speed),
            "alignment": lambda: _alignment(v, nb),
            "cohesion": lambda: _cohesion(v, nb, pr.radius, pr.cruise_speed),
            "wander": lambda: _wander(v, self._rng, pr.cruise_speed),
        }
        if pr.obstacles:
            make["avoidance"] = lambda: _avoidance(
                p, v, pr.obstacles, pr.avoid_distance, pr.avoid_strength, pr.response_time
            )
        if pr.path is not None:
            make["path"] = lambda: _path(p, pr.path, pr.cruise_speed)
        if pr.leader is not None:
            make["leader"] = lambda: _leader(p, v, pr.leader, pr.max_speed, pr.response_time)
        if pr.migration is not None:
            make["migration"] = lambda: _migration(v, pr.migration, pr.cruise_speed)
        return {
            name: make[name]() for name in pr.priorities if name in make and pr.weights[name] > 0
        }

    def steering(self, desired: Mapping[str, npt.ArrayLike] | None = None) -> np.ndarray:
        """The negotiated steering acceleration (n, 3), before external forces.

        ``desired`` maps urge names to desired velocities (n, 3), most important first for
        allocation (as :meth:`desired_velocities` returns them); None computes them.
        """
        pr = self._params
        desired = self.desired_velocities() if desired is None else self._check_desired(desired)
        if not desired:
            return np.zeros_like(self._v)
        names = list(desired)
        requests = np.stack([(desired[k] - self._v) / pr.response_time for k in names])
        w = np.array([pr.weights[k] for k in names])
        if pr.combine == "allocate":
            return _allocate_acceleration(requests * w[:, None, None], pr.max_accel)
        if not w.sum() > 0:
            return np.zeros_like(self._v)
        return _clamp_norm(_average_urges(requests, w), pr.max_accel)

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
        a = self.steering() + _external(self._v, pr.gravity, pr.wind, pr.drag / pr.mass)
        v_new = _clamp_speed(self._v + a * dt, pr.min_speed, pr.max_speed)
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
        record_every = check_int("record_every", record_every, low=1)
        if progress is not None and not callable(progress):
            raise ValueError(
                f"`progress` must be None or a callable(done, total); got {type(progress).__name__}"
            )
        bank = bounded_real("bank", bank)
        m = steps // record_every + 1
        if m * n * 13 * 8 > 1 << 30:
            raise ValueError(
                f"a clip of {m:,} frames of {n:,} boids needs over 1 GiB; "
                "record fewer frames (record_every) or fewer boids"
            )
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


def random_flock(
    n: int,
    rng: np.random.Generator | int,
    params: FlockParams | None = None,
    center: npt.ArrayLike = (0.0, 0.0, 0.0),
    size: float = 5.0,
    heading: npt.ArrayLike = (1.0, 0.0, 0.0),
    jitter: float = 0.5,
    speed: float | None = None,
) -> Flock:
    """A flock of n boids uniform in a cube of edge ``size``, flying roughly along ``heading``.

    Velocities are ``speed`` (default cruise speed) along heading plus Gaussian jitter of
    that relative size.
    """
    n = check_int(
        "n", n, low=1, high=MAX_BOIDS, hint=" (raise sandbox.flocking.flock.MAX_BOIDS on purpose)"
    )
    gen = check_rng_arg(rng)
    params = FlockParams() if params is None else params
    if not isinstance(params, FlockParams):
        raise ValueError(f"`params` must be None or a FlockParams; got {type(params).__name__}")
    c = check_vec3("center", center)
    size = bounded_positive("size", size)
    speed = params.cruise_speed if speed is None else bounded_positive("speed", speed)
    h = check_unit("heading", heading)
    jitter = bounded_positive("jitter", jitter, strict=False)
    p = c + gen.uniform(-size / 2, size / 2, (n, 3))
    v = speed * (h + jitter * gen.standard_normal((n, 3)))
    return Flock(p, v, params, gen)


def obstacle_course(
    n: int, rng: np.random.Generator | int, combine: str = "allocate", **overrides: Any
) -> Flock:
    """A flock migrating along +x through a row of spheres above a ground plane (y = 0).

    The flock starts round (-14, 4, 0); spheres of radius 1.5-2.5 stand between x = -4 and
    x = 10. ``overrides`` replace fields of the scene's :class:`FlockParams`.
    """
    n = check_int(
        "n", n, low=1, high=MAX_BOIDS, hint=" (raise sandbox.flocking.flock.MAX_BOIDS on purpose)"
    )
    obstacles = (
        SphereObstacle((-4.0, 4.0, 1.5), 2.0),
        SphereObstacle((1.0, 3.0, -2.5), 2.5),
        SphereObstacle((2.0, 5.5, 3.5), 1.5),
        SphereObstacle((7.0, 4.0, 0.0), 2.0),
        PlaneObstacle((0.0, 0.0, 0.0), (0.0, 1.0, 0.0)),
    )
    base = dict(
        radius=2.5,
        fov=270.0,
        separation_radius=0.9,
        min_speed=1.0,
        cruise_speed=3.0,
        max_speed=4.0,
        max_accel=12.0,
        response_time=0.4,
        combine=combine,
        obstacles=obstacles,
        avoid_distance=1.5,
        avoid_strength=30.0,
        migration=MigrationGoal((1.0, 0.0, 0.0)),
        weights={"cohesion": 0.5, "migration": 0.6, "wander": 0.3},
    )
    base.update(overrides)
    params = FlockParams(**base)
    gen = check_rng_arg(rng)
    flock = random_flock(
        n,
        gen,
        params,
        center=(-14.0, 4.0, 0.0),
        size=max(3.0, n ** (1 / 3)),
        heading=(1.0, 0.0, 0.0),
        jitter=0.3,
    )
    return flock


def turnback_scene(
    combine: str = "allocate", n_followers: int = 12, rng: np.random.Generator | int = 0
) -> Flock:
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
    n_followers = check_int(
        "n_followers",
        n_followers,
        low=0,
        high=MAX_BOIDS - 1,
        hint=" (raise sandbox.flocking.flock.MAX_BOIDS on purpose)",
    )
    gen = check_rng_arg(rng)
    n = n_followers + 1
    direction = np.tile([1.0, 0.0, 0.0], (n, 1))
    direction[0] = (-1.0, 0.0, 0.0)
    params = FlockParams(
        radius=2.0,
        fov=360.0,
        separation_radius=0.8,
        min_speed=0.0,
        cruise_speed=3.0,
        max_speed=3.0,
        max_accel=6.0,
        response_time=0.5,
        combine=combine,
        leader=LeaderGoal(0, distance=1.5),
        migration=MigrationGoal(direction),
        weights={"alignment": 0.0, "cohesion": 0.0},
        priorities=("separation", "leader", "migration"),
    )
    p = np.empty((n, 3))
    p[0] = (4.0, 5.0, 0.0)
    p[1:] = (0.0, 5.0, 0.0) + gen.uniform(-1.5, 1.5, (n_followers, 3))
    v = np.zeros((n, 3))
    v[:, 0] = 3.0
    return Flock(p, v, params, gen)
