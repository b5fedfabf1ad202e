"""Motion control along a path: distance-time functions s(t) and p(t) = p(u(s(t))).

Keys fix where an object is at some moments, not how fast it travels in between. So
(§17.2.1 of *Fundamentals of Computer Graphics*) the path p(u) gives the geometry, a
distance-time function s(t) how far along it the object is at time t (``t`` time in s,
``u`` curve parameter, ``s`` arc length, never mixed), and an arc-length table u(s):

.. math::

    \\mathbf{p}(t) = \\mathbf{p}(u(s(t))), \\qquad
    \\dot{\\mathbf{p}}(t) = \\frac{\\mathbf{p}'(u)}{\\lVert \\mathbf{p}'(u) \\rVert}\\, \\dot s(t).

Each distance-time object has ``__call__(t)`` for s (units of the path),
``derivative(t, order=1)`` for ds/dt (order 2: the acceleration), and ``start``, ``end``,
``duration`` in seconds; outside [start, end] it holds its end values (derivatives 0).
All model forward progress: s(t) is non-decreasing, and a control that would make it
decrease is refused with the time where it turns. (The textbook also allows negative
slopes, moving backwards; a callable of your own can give that to :func:`reparameterize`.)

Taught in: chapters/03_motion_control.ipynb
"""

from __future__ import annotations

import warnings
from collections.abc import Callable
from typing import Any, cast

import numpy as np
import numpy.typing as npt
from scipy.interpolate import PchipInterpolator
from scipy.optimize import brentq

from ..checks import (
    as_finite_array,
    check_choice,
    check_in_range,
    check_int,
    check_positive,
    check_strictly_increasing,
)
from .arclength import ArcLengthTable

__all__ = [
    "PROFILES",
    "ConstantAcceleration",
    "ConstantSpeed",
    "DistanceCurve",
    "DistanceTime",
    "EaseInOut",
    "IntegratedDistance",
    "Reparameterized",
    "from_acceleration",
    "from_velocity",
    "reparameterize",
]

PROFILES = ("trapezoid", "sine")


class DistanceTime:
    """Base of the distance-time functions: s(t) on [start, end], held constant outside.

    Subclasses implement ``_eval(t, order)``. Taught in: chapters/03_motion_control.ipynb
    """

    start: float = 0.0
    end: float = 1.0

    @property
    def duration(self) -> float:
        return self.end - self.start

    @property
    def distance(self) -> float:  # s(end) - s(start): how far the object travels
        return float(self(self.end) - self(self.start))

    def __call__(self, t: npt.ArrayLike) -> np.ndarray:
        """Distance along the path at time(s) ``t``, shaped like ``t``."""
        t = as_finite_array("t", t)
        return self._eval(np.clip(t, self.start, self.end), 0)

    def derivative(self, t: npt.ArrayLike, order: int = 1) -> np.ndarray:
        """Speed ds/dt (order 1) or acceleration (order 2) at ``t``; 0 outside [start, end]."""
        t = as_finite_array("t", t)
        order = check_int("order", order)
        if order not in (1, 2):
            raise ValueError(f"`order` must be one of 1, 2; got {order!r}")
        inside = (t >= self.start) & (t <= self.end)
        return np.where(inside, self._eval(np.clip(t, self.start, self.end), order), 0.0)

    def __repr__(self) -> str:
        span = f"t in [{self.start:g}, {self.end:g}] s"
        return f"{type(self).__name__}({span}, distance={self.distance:.6g})"

    def _eval(self, t: np.ndarray, order: int) -> np.ndarray:
        """s, ds/dt or d2s/dt2 (order 0, 1, 2) at times already clamped to [start, end]."""
        raise NotImplementedError


def _check_time_span(duration: float, start: float) -> tuple[float, float]:
    duration = check_positive("duration", duration)
    start = float(as_finite_array("start", start, ndim=0))
    end = start + duration
    if not (np.isfinite(end) and end - start > 0.5 * duration):
        raise ValueError(
            f"`duration` = {duration:g} s is lost in rounding next to `start` = "
            f"{start:g} s (or the end overflows); move `start` nearer 0"
        )
    return start, end


def _check_finite(names: str, *values: float) -> None:
    """Refuse a motion whose distances or speeds overflowed although its inputs were finite."""
    if not np.isfinite(values).all():
        raise ValueError(
            f"{names} are too large: the motion's distance, speed or acceleration "
            "overflows the floating-point range"
        )


class ConstantAcceleration(DistanceTime):
    """Motion with constant acceleration, s(t) = s0 + v0 tau + a tau^2 / 2, tau = t - start.

    Parameters
    ----------
    v0 : float
        Initial speed, >= 0.
    acceleration : float
        a; negative values brake, as long as the speed stays >= 0 up to the end.
    duration, s0, start : float
        Length of the motion (s, > 0), distance at ``start``, start time (s).

    Raises
    ------
    ValueError
        ``v0 < 0``, or a braking ``acceleration`` that would turn s(t) back before the
        end (the message gives the time it would turn).

    Examples
    --------
    >>> motion = ConstantAcceleration(0.0, 2.0, 3.0)
    >>> float(motion(3.0)), float(motion.derivative(3.0))
    (9.0, 6.0)

    Taught in: chapters/03_motion_control.ipynb
    """

    def __init__(
        self, v0: float, acceleration: float, duration: float, s0: float = 0.0, start: float = 0.0
    ) -> None:
        self.v0 = check_positive("v0", v0, strict=False)
        self.acceleration = float(as_finite_array("acceleration", acceleration, ndim=0))
        self.s0 = float(as_finite_array("s0", s0, ndim=0))
        self.start, self.end = _check_time_span(duration, start)
        T, a = self.end - self.start, self.acceleration
        with np.errstate(over="ignore", invalid="ignore"):
            reach = (
                self.v0 + abs(a) * T,
                self.s0 + self.v0 * T + 0.5 * abs(a) * T * T,
                self.s0 - 0.5 * abs(a) * T * T,
            )
        _check_finite("`v0`, `acceleration`, `s0` and `duration`", *reach)
        if self.v0 + self.acceleration * self.duration < 0:
            turn = self.start - self.v0 / self.acceleration
            raise ValueError(
                f"s(t) must be non-decreasing, but with v0={self.v0:g} and "
                f"`acceleration`={self.acceleration:g} it turns back at t = {turn:g} s, "
                f"before the end at {self.end:g} s; shorten `duration` or brake less"
            )

    def _eval(self, t, order):
        tau, a = t - self.start, self.acceleration
        return (
            self.s0 + self.v0 * tau + 0.5 * a * tau * tau,
            self.v0 + a * tau,
            np.full(np.shape(t), a),
        )[order]


class ConstantSpeed(ConstantAcceleration):
    """Uniform motion, s(t) = s0 + v (t - start), the chapter's simplest timing.

    Parameters
    ----------
    speed : float
        v >= 0 (units of the path per second).
    duration, s0, start : float
        Length of the motion (s, > 0), distance at ``start``, start time (s).

    Examples
    --------
    >>> float(ConstantSpeed(2.0, 10.0)(10.0))  # the 0 to 20 m in 10 s keys, uniformly
    20.0

    Taught in: chapters/03_motion_control.ipynb
    """

    def __init__(self, speed: float, duration: float, s0: float = 0.0, start: float = 0.0) -> None:
        self.speed = check_positive("speed", speed, strict=False)
        super().__init__(self.speed, 0.0, duration, s0, start)


class EaseInOut(DistanceTime):
    """Accelerate from rest, cruise, decelerate to rest: the classic ease-in/ease-out.

    The speed rises over the first ``accel_fraction`` of the duration (t_a), cruises at
    v_max, and falls to zero over the last ``decel_fraction`` (t_d). "trapezoid" ramps
    it linearly (Parent's constant-acceleration ease: parabolic s); "sine" as a raised
    cosine, v = v_max (1 - cos(pi tau / t_a)) / 2, so the acceleration is continuous too
    (a variant of Parent's sinusoidal ease, whose quarter-sine ramps leave an
    acceleration jump at t = 0). Both ramps cover v_max t_a / 2, so for either profile

    .. math::

        v_{max} = \\frac{D}{T (1 - f_a / 2 - f_d / 2)}.

    Parameters
    ----------
    distance : float
        D >= 0, the distance covered (for example a table's ``length``).
    duration : float
        T > 0 in seconds.
    accel_fraction, decel_fraction : float
        f_a, f_d in [0, 1] with f_a + f_d <= 1; 0 and 0 is constant speed.
    profile : {"trapezoid", "sine"}
    s0, start : float
        Distance at ``start`` and start time (s).

    References
    ----------
    Parent, R. (2012). Computer Animation: Algorithms and Techniques, 3rd ed., §3.2.

    Examples
    --------
    >>> motion = EaseInOut(10.0, 4.0, 0.25, 0.25)
    >>> float(motion(4.0)), float(motion.derivative(2.0)), motion.peak_speed
    (10.0, 3.3333333333333335, 3.3333333333333335)

    Taught in: chapters/03_motion_control.ipynb
    """

    def __init__(
        self,
        distance: float,
        duration: float,
        accel_fraction: float = 0.25,
        decel_fraction: float = 0.25,
        *,
        profile: str = "trapezoid",
        s0: float = 0.0,
        start: float = 0.0,
    ) -> None:
        self.total = check_positive("distance", distance, strict=False)
        self.start, self.end = _check_time_span(duration, start)
        fa, fd = (
            float(check_in_range(name, as_finite_array(name, value, ndim=0), 0.0, 1.0))
            for name, value in (
                ("accel_fraction", accel_fraction),
                ("decel_fraction", decel_fraction),
            )
        )
        if fa + fd > 1.0:
            raise ValueError(
                "`accel_fraction` + `decel_fraction` must be <= 1; got "
                f"{fa:g} + {fd:g} = {fa + fd:g}"
            )
        self.profile = check_choice("profile", profile, PROFILES)
        self.s0 = float(as_finite_array("s0", s0, ndim=0))
        self.accel_fraction, self.decel_fraction = fa, fd
        self.t_accel, self.t_decel = fa * self.duration, fd * self.duration
        with np.errstate(over="ignore", divide="ignore", invalid="ignore"):
            self.peak_speed = self.total / (self.duration * (1 - fa / 2 - fd / 2))
            # the largest acceleration: v_max / t_a (trapezoid) or pi v_max / (2 t_a) (sine)
            ramps = [span for span in (self.t_accel, self.t_decel) if span > 0]
            steepest = max(
                (np.pi * max(self.peak_speed, 1.0) / span for span in ramps), default=0.0
            )
            far = self.s0 + self.total
        _check_finite(
            "`distance` and `s0` (for this `duration` and these fractions)",
            self.peak_speed,
            steepest,
            far,
        )

    def _eval(self, t: np.ndarray, which: int) -> np.ndarray:
        """which = 0, 1, 2 for s, v, a; the ramp time r runs from 0 at rest."""
        tau = t - self.start
        ta, td, vm = self.t_accel, self.t_decel, self.peak_speed
        up, down = tau < ta, tau > self.duration - td
        out = np.empty(np.shape(tau))
        cruise = ~(up | down)
        out[cruise] = (vm * (ta / 2 + tau[cruise] - ta), vm, 0.0)[which]
        for mask, r, span, sign in ((up, tau, ta, 1.0), (down, self.duration - tau, td, -1.0)):
            if not mask.any():
                continue
            r = r[mask]
            if self.profile == "trapezoid":
                ramp = (vm * r * r / (2 * span), vm * r / span, vm / span + 0 * r)[which]
            else:
                w = np.pi / span
                ramp = (
                    vm / 2 * (r - np.sin(w * r) / w),
                    vm / 2 * (1 - np.cos(w * r)),
                    vm / 2 * w * np.sin(w * r),
                )[which]
            if which == 0 and sign < 0:
                ramp = self.total - ramp
            out[mask] = ramp * (sign if which == 2 else 1.0)
        return out + (self.s0 if which == 0 else 0.0)


class DistanceCurve(DistanceTime):
    """An editable s(t) through keys (t_k, s_k), by monotone cubic (PCHIP) interpolation.

    The Fritsch-Carlson / PCHIP interpolant is C1 and never overshoots its keys, so
    non-decreasing keys give a non-decreasing s(t): the object never runs backwards
    between keys. To edit a key, build a new curve from the edited :attr:`keys`.

    Parameters
    ----------
    times : array-like, shape (n,)
        Key times in seconds, strictly increasing, n >= 2.
    distances : array-like, shape (n,)
        Distances at the keys, non-decreasing.

    Raises
    ------
    ValueError
        Fewer than two keys, lengths that differ, times not strictly increasing, or
        decreasing distances (the message names the index and time).

    References
    ----------
    Fritsch, F. N. and Carlson, R. E. (1980). Monotone piecewise cubic interpolation.
    SIAM J. Numer. Anal. 17(2), 238-246.

    Examples
    --------
    >>> curve = DistanceCurve([0.0, 1.0, 3.0], [0.0, 5.0, 6.0])
    >>> float(curve(1.0)), bool(np.all(curve.derivative(np.linspace(0, 3, 50)) >= 0))
    (5.0, True)

    Taught in: chapters/03_motion_control.ipynb
    """

    def __init__(self, times: npt.ArrayLike, distances: npt.ArrayLike) -> None:
        times = as_finite_array("times", times, ndim=1)
        distances = as_finite_array("distances", distances, ndim=1)
        if times.shape[0] < 2 or distances.shape != times.shape:
            raise ValueError(
                f"`times` and `distances` must have the same length >= 2; got "
                f"{times.shape[0]} and {distances.shape[0]}"
            )
        with np.errstate(over="ignore"):  # a difference of huge times is +inf: still increasing
            check_strictly_increasing("times", times)
        bad = np.flatnonzero(np.diff(distances) < 0)
        if bad.size:
            i = int(bad[0]) + 1
            raise ValueError(
                f"`distances` must be non-decreasing so that s(t) is monotone; got "
                f"{distances[i - 1]:g} then {distances[i]:g} at index {i} "
                f"(t = {times[i]:g} s)"
            )
        self._times, self._distances = times, distances
        self.start, self.end = float(times[0]), float(times[-1])
        try:
            with np.errstate(over="ignore", divide="ignore", invalid="ignore"):
                # tiny slopes: PCHIP takes 1/slope
                spline = PchipInterpolator(times, distances)
                splines = (spline, spline.derivative(1), spline.derivative(2))
            finite = all(np.isfinite(sp.c).all() for sp in splines)
        except ValueError:  # scipy refuses slopes that overflowed
            finite = False
        if not finite:
            raise ValueError(
                "`times` and `distances` give a curve that floating point cannot "
                "represent: keys too close together for their distances (the "
                "slopes overflow), or distances too large"
            )
        self._splines = splines

    @property
    def keys(self) -> tuple[np.ndarray, np.ndarray]:
        """(times, distances) of the keys (copies)."""
        return self._times.copy(), self._distances.copy()

    def _eval(self, t, order):
        return self._splines[order](t)


def _call_scalar_fn(fn: Callable, name: str, t: np.ndarray) -> np.ndarray:
    raw = np.asarray(fn(t))
    if raw.dtype.kind not in "fiub":
        raise ValueError(f"`{name}` must return real numbers; got values of type {raw.dtype}")
    out = raw.astype(float)
    out = np.broadcast_to(out, t.shape) if out.ndim == 0 else out
    if out.shape != t.shape:
        raise ValueError(
            f"`{name}` must return one value per time, shape {t.shape}; got {out.shape}"
        )
    bad = ~np.isfinite(out)
    if bad.any():
        k = int(np.argmax(bad))
        raise ValueError(f"`{name}` must be finite; got {out[k]} at t = {t[k]:g} s")
    return out


class _PiecewiseLinear:
    """Samples joined by straight lines (how sampled controls are read), with the slope."""

    def __init__(self, times: np.ndarray, values: np.ndarray) -> None:
        self.times, self.values = times, values

    def __call__(self, t: np.ndarray) -> np.ndarray:
        return np.interp(t, self.times, self.values)

    def derivative(self, t: np.ndarray) -> np.ndarray:
        i = np.clip(np.searchsorted(self.times, t, side="right") - 1, 0, self.times.shape[0] - 2)
        return (np.diff(self.values) / np.diff(self.times))[i]


class IntegratedDistance(DistanceTime):
    """s(t) recovered by integrating a velocity or an acceleration control.

    Made by :func:`from_velocity` and :func:`from_acceleration`. The control (a callable,
    or samples joined by straight lines) is integrated over each node interval by
    Gauss-Legendre quadrature with ``order`` points: exactly for samples (order >= 2),
    to rounding error for a smooth callable. Node values are accumulated once.

    Taught in: chapters/03_motion_control.ipynb
    """

    def __init__(
        self, kind: str, control: Callable, times: np.ndarray, v0: float, s0: float, order: int
    ) -> None:
        self.kind, self.control, self.order = kind, control, order
        self._t, self._gl = times, np.polynomial.legendre.leggauss(order)
        self.start, self.end = float(times[0]), float(times[-1])
        ds, dv = self._increments(times[1:], np.arange(times.shape[0] - 1), from_rest=True)
        self._V = v0 + np.concatenate([[0.0], np.cumsum(dv)])  # node velocities (acceleration)
        self._S = s0 + np.concatenate([[0.0], np.cumsum(ds + self._V[:-1] * np.diff(times))])
        # The velocity must stay >= 0: checked at the nodes and the quadrature points, and
        # the first crossing located by Brent's method.
        half = 0.5 * np.diff(times)
        inner = (times[:-1] + half)[:, None] + half[:, None] * self._gl[0]
        where = np.sort(np.concatenate([times, inner.ravel()]))
        v = self._eval(where, 1)
        if (v < 0).any():
            k = int(np.argmax(v < 0))
            speed = lambda x: float(self._eval(np.array([x]), 1)[0])  # noqa: E731
            turn = where[0] if k == 0 else brentq(speed, where[k - 1], where[k], xtol=1e-12)
            raise ValueError(
                f"s(t) must be non-decreasing, but the `{kind}` control gives a "
                f"negative velocity after t = {turn:.6g} s ({v[k]:.3g} at "
                f"{where[k]:.6g} s)"
            )

    def _increments(self, t: np.ndarray, i: np.ndarray, from_rest: bool = False):
        """Increments of s and v from node i to t (in interval i); ``from_rest`` leaves out
        an acceleration control's V_i (t - t_i) term (while the V_i are accumulated)."""
        x, w = self._gl
        ti = self._t[i]
        half = 0.5 * (t - ti)
        nodes = (ti + half)[:, None] + half[:, None] * x
        f = _call_scalar_fn(self.control, self.kind, nodes.ravel()).reshape(nodes.shape)
        first = half * (f @ w)
        if self.kind == "velocity":
            return first, np.zeros_like(first)
        drift = 0.0 if from_rest else self._V[i] * (t - ti)
        # Cauchy's formula: the double integral of a is one integral with weight (t - sigma).
        return drift + half * (((t[:, None] - nodes) * f) @ w), first

    def _eval(self, t, order):
        flat = np.ravel(t)
        if (self.kind, order) in (("velocity", 1), ("acceleration", 2)):
            out = _call_scalar_fn(self.control, self.kind, flat)
        elif order == 2:  # acceleration of a velocity control
            if not callable(getattr(self.control, "derivative", None)):
                raise ValueError(
                    "the acceleration (order=2) of a callable `velocity` needs its "
                    "derivative: give the callable a derivative(t) method"
                )
            out = _call_scalar_fn(self.control.derivative, "velocity.derivative", flat)
        else:
            i = np.clip(np.searchsorted(self._t, flat, side="right") - 1, 0, self._t.shape[0] - 2)
            out = (self._S, self._V)[order][i] + self._increments(flat, i)[order]
        return out.reshape(np.shape(t))


def _integrated(
    kind: str, control: Any, times: npt.ArrayLike, v0: float, s0: float, order: int
) -> IntegratedDistance:
    times = as_finite_array("times", times, ndim=1)
    if times.shape[0] < 2:
        raise ValueError(f"`times` must hold at least 2 values; got {times.shape[0]}")
    with np.errstate(over="ignore"):  # a difference of huge times is +inf: still increasing
        check_strictly_increasing("times", times)
    if not callable(control):
        control = as_finite_array(kind, control, ndim=1)
        if control.shape != times.shape:
            raise ValueError(
                f"`{kind}` samples must match `times` ({times.shape[0]}); got "
                f"{control.shape[0]} values"
            )
        if kind == "velocity" and (control < 0).any():
            k = int(np.argmax(control < 0))
            raise ValueError(
                f"`velocity` samples must be >= 0 so that s(t) is non-decreasing; "
                f"got {control[k]:g} at index {k} (t = {times[k]:g} s)"
            )
        control = _PiecewiseLinear(times, control)
    order = check_int("order", order, low=1, high=64, hint=" (Gauss-Legendre points)")
    v0 = check_positive("v0", v0, strict=False)
    s0 = float(as_finite_array("s0", s0, ndim=0))
    with np.errstate(over="ignore", invalid="ignore"):
        motion = IntegratedDistance(kind, control, times, v0, s0, order)
    _check_finite(f"`{kind}` and `s0` (over these `times`)", *motion._S, *motion._V)
    return motion


def from_velocity(
    velocity: Callable | npt.ArrayLike, times: npt.ArrayLike, *, s0: float = 0.0, order: int = 8
) -> IntegratedDistance:
    """Distance-time function from a velocity control, s(t) = s0 + integral of v.

    .. math::

        s(t) = s_0 + \\int_{t_0}^{t} v(\\tau)\\, d\\tau

    Parameters
    ----------
    velocity : callable or array-like, shape (n,)
        v(t) >= 0 as a vectorised callable, or samples at ``times`` joined by straight
        lines (s is then the trapezoid rule at the nodes, O(h^2) from a smooth v's).
    times : array-like, shape (n,)
        Sample times, or a callable's integration nodes (put one at each jump of v);
        strictly increasing, n >= 2; they set ``start`` and ``end``.
    s0, order : float, int
        Distance at the first time; Gauss-Legendre points per interval.

    Raises
    ------
    ValueError
        Times not strictly increasing, samples of another length, non-finite values, or
        a negative velocity (s(t) would decrease; the message gives the time).

    Examples
    --------
    >>> jerky = from_velocity(lambda t: np.where(t < 1.0, 11.0, 1.0), np.arange(11.0))
    >>> float(jerky(1.0)), float(jerky(10.0))  # the chapter's 0 to 20 m in 10 s example
    (11.0, 20.0)

    Taught in: chapters/03_motion_control.ipynb
    """
    return _integrated("velocity", velocity, times, 0.0, s0, order)


def from_acceleration(
    acceleration: Callable | npt.ArrayLike,
    times: npt.ArrayLike,
    *,
    v0: float = 0.0,
    s0: float = 0.0,
    order: int = 8,
) -> IntegratedDistance:
    """Distance-time function from an acceleration control, integrated twice.

    .. math::

        v(t) = v_0 + \\int_{t_0}^{t} a, \\qquad
        s(t) = s_0 + v_0 (t - t_0) + \\int_{t_0}^{t} (t - \\sigma)\\, a(\\sigma)\\, d\\sigma

    Parameters as :func:`from_velocity`, with ``v0`` >= 0 the speed at the first time
    (samples: a piecewise linear, v quadratic, s cubic). Raises ValueError as
    :func:`from_velocity`; v is checked at the nodes and quadrature points.

    Examples
    --------
    >>> motion = from_acceleration([2.0, 2.0], [0.0, 3.0])
    >>> round(float(motion(3.0)), 12), round(float(motion.derivative(3.0)), 12)
    (9.0, 6.0)

    Taught in: chapters/03_motion_control.ipynb
    """
    return _integrated("acceleration", acceleration, times, v0, s0, order)


def _real(values: Any, name: str, shape: tuple[int, ...] | None = None) -> np.ndarray:
    """What a user's callable returned, as a float array (of ``shape`` when given)."""
    arr = np.asarray(values)
    if arr.dtype.kind not in "fiub":
        raise ValueError(f"`{name}` must return real numbers; got values of type {arr.dtype}")
    arr = arr.astype(float)
    if shape is not None:
        if arr.size != int(np.prod(shape)):
            raise ValueError(
                f"`{name}` must return one value per time, shape {shape}; got shape {arr.shape}"
            )
        arr = arr.reshape(shape)
    return arr


class Reparameterized:
    """The path ``curve`` on the timing ``s_of_t``, p(t) = p(u(s(t))), by :func:`reparameterize`.

    Times of any shape give positions of shape ``t.shape + (d,)`` (``t.shape`` for a
    scalar curve); :meth:`derivative` gives the velocity, unit tangent times ds/dt.
    Taught in: chapters/03_motion_control.ipynb"""

    def __init__(self, curve: Any, s_of_t: Callable, table: ArcLengthTable, newton: bool) -> None:
        self.curve, self.s_of_t, self.table, self.newton = curve, s_of_t, table, newton

    def _u(self, t: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        t = as_finite_array("t", t)
        flat = t.ravel()
        s = _real(self.s_of_t(flat), "s_of_t", flat.shape)
        length = self.table.length
        slack = 1e-9 * length  # rounding between a quadrature length and the table's
        bad = np.flatnonzero(~np.isfinite(s) | (s < -slack) | (s > length + slack))
        if bad.size:
            k = int(bad[0])
            raise ValueError(
                f"`s_of_t` leaves the path: s(t) = {s[k]:.10g} at t = {flat[k]:g} s "
                f"lies outside the path [0, {length:.10g}] (beyond the curve's "
                "length)"
            )
        return t, cast(np.ndarray, self.table.u(np.clip(s, 0.0, length), newton=self.newton))

    def __call__(self, t: npt.ArrayLike) -> np.ndarray:
        t, u = self._u(t)
        out = _real(self.curve(u), "curve")
        return out.reshape(t.shape + out.shape[1:])

    def u(self, t: npt.ArrayLike) -> np.ndarray:
        """Curve parameter u(s(t)) at time(s) ``t``."""
        t, u = self._u(t)
        return u.reshape(t.shape)

    def derivative(self, t: npt.ArrayLike) -> np.ndarray:
        """Velocity dp/dt = p'(u) / |p'(u)| * ds/dt, shaped like :meth:`__call__`.

        Where the path's speed |p'(u)| is exactly 0 its direction is undefined: a
        ``RuntimeWarning`` (stacklevel=2) is issued and zeros are returned there.
        """
        speed = getattr(self.s_of_t, "derivative", None)
        if not callable(speed):
            raise TypeError(
                "`s_of_t` has no derivative(t); give a DistanceTime object or a "
                "callable with a derivative method"
            )
        t, u = self._u(t)
        dp = _real(self.curve.derivative(u), "curve.derivative")
        norm = np.linalg.norm(dp.reshape(dp.shape[0], dp[0].size if dp.shape[0] else 1), axis=1)
        if (norm == 0).any():
            warnings.warn(
                "the path is stationary (|dp/du| = 0) at u = "
                f"{u[np.argmax(norm == 0)]:g}; velocity set to 0 there",
                RuntimeWarning,
                stacklevel=2,
            )
        ds = _real(speed(t.ravel()), "s_of_t.derivative", u.shape)
        scale = np.divide(ds, norm, out=np.zeros_like(norm), where=norm > 0)
        out = dp * (scale[:, None] if dp.ndim == 2 else scale)
        return out.reshape(t.shape + out.shape[1:])


def reparameterize(
    curve: Any,
    s_of_t: Callable,
    table: ArcLengthTable | None = None,
    *,
    u0: float | None = None,
    u1: float | None = None,
    samples: int = 1000,
    newton: bool = True,
) -> Reparameterized:
    """Compose a path with a timing: p(t) = p(u(s(t))).

    Parameters
    ----------
    curve : callable with ``derivative``
        The path, in the curve protocol of :mod:`sandbox.motion.arclength` (a keyframe Track).
    s_of_t : callable
        Distance along the path at time t, vectorised; a :class:`DistanceTime` or any
        callable with ``derivative(t)`` (needed for the velocity only).
    table : ArcLengthTable, optional
        A prebuilt table of ``curve``; otherwise one is built with ``samples`` entries on
        [u0, u1] (default: ``curve.start`` and ``curve.end`` when it has them, as a Track).
    u0, u1 : float, optional
        Parameter interval when no table is given.
    samples : int
        Table size when no table is given.
    newton : bool
        Refine u(s) by Newton-Raphson (default) instead of linear interpolation only.

    Returns
    -------
    Reparameterized
        Callable p(t) with ``derivative(t)`` and ``u(t)``.

    Raises
    ------
    ValueError
        No parameter interval; a table of another curve; ``s_of_t`` reaching outside
        [0, length] over its [start, end] (checked here when it has ``start`` and
        ``end``, otherwise on each evaluation).

    Examples
    --------
    >>> class Line:  # 5 units long on u in [0, 1]
    ...     def __call__(self, u): return np.stack([3 * u, 4 * u], axis=-1)
    ...     def derivative(self, u): return np.stack([3 + 0 * u, 4 + 0 * u], axis=-1)
    >>> p = reparameterize(Line(), ConstantSpeed(1.0, 5.0), u0=0.0, u1=1.0)
    >>> p(2.0).round(12).tolist(), p.derivative(2.0).round(12).tolist()
    ([1.2, 1.6], [0.6, 0.8])

    Taught in: chapters/03_motion_control.ipynb
    """
    if table is None:
        if u0 is None and u1 is None and hasattr(curve, "start") and hasattr(curve, "end"):
            u0, u1 = curve.start, curve.end
        if u0 is None or u1 is None:
            raise ValueError(
                "give the curve's parameter interval `u0` and `u1`, or a prebuilt "
                "`table`; got neither"
            )
        table = ArcLengthTable(curve, u0, u1, samples)
    elif not isinstance(table, ArcLengthTable):
        raise TypeError(f"`table` must be an ArcLengthTable; got {type(table).__name__}")
    elif table.curve is not curve:
        raise ValueError("`table` was built for another curve; pass the same `curve` object")
    if not callable(s_of_t):
        raise TypeError(f"`s_of_t` must be callable as s_of_t(t); got {type(s_of_t).__name__}")
    if not isinstance(newton, (bool, np.bool_)):
        raise ValueError(f"`newton` must be True or False; got {newton!r}")
    result = Reparameterized(curve, s_of_t, table, bool(newton))
    if hasattr(s_of_t, "start") and hasattr(s_of_t, "end"):
        grid = np.linspace(float(s_of_t.start), float(s_of_t.end), 257)
        result._u(grid)  # raises if s(t) leaves the path anywhere on the grid
    return result
