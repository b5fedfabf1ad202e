"""A keyframed orientation: unit quaternions at key times, played back by slerp, squad,
nlerp or steps, with its derivative and angular velocity at any time.

It plugs into the keyframing chapter's machinery (:class:`sandbox.keyframing.track.KeyedSpan`:
the same ``track(t)``, ``track.derivative(t)``, ``track.keys`` and ``sample`` as
:class:`sandbox.keyframing.track.Track`), so an orientation is keyed like any other parameter.

Conventions: quaternions scalar first [s, x, y, z]; ``t`` time in seconds; angular
velocities rad/s in the world frame.

Taught in: chapters/04_rotations.ipynb
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import numpy.typing as npt

from ..checks import as_finite_array, check_choice, check_strictly_increasing
from ..keyframing.track import KeyedSpan
from .interpolation import _squad_controls, align_keys
from .quaternion import check_quat, quat_conjugate, quat_multiply

__all__ = ["EXTRAPOLATIONS", "INTERPOLATIONS", "QuaternionKeys", "QuaternionTrack"]

INTERPOLATIONS = ("slerp", "squad", "nlerp", "step")
EXTRAPOLATIONS = ("clamp",)

_SMALL_ANGLE = 1e-4  # below this 4D arc angle (rad) the slerp derivative uses its series


def _slerp_and_derivative(a, da, b, db, w, dw):
    """slerp(a, b; w) and its derivative along (da, db, dw), for unit a, b (no flips).

    Differentiates f = α a + β b with α = sin((1-w)θ)/sin θ, β = sin(wθ)/sin θ and
    cos θ = a . b; below _SMALL_ANGLE the weights use their Taylor series in θ.
    """
    theta = np.arccos(np.clip(np.sum(a * b, axis=-1), -1.0, 1.0))
    small = theta < _SMALL_ANGLE
    th = np.where(small, 1.0, theta)
    sin, cos = np.sin(th), np.cos(th)
    dc = np.sum(da * b + a * db, axis=-1)  # d(cos θ)
    f = df = 0.0
    for k, dk, p, dp in ((1.0 - w, -dw, a, da), (w, dw, b, db)):  # weight sin(kθ)/sin θ
        g = np.where(small, k * (1 + (1 - k * k) * theta**2 / 6), np.sin(k * th) / sin)
        g_k = np.where(small, 1 + theta**2 * (1 / 6 - k * k / 2), th * np.cos(k * th) / sin)
        g_c = np.where(
            small, -k * (1 - k * k) / 3, (np.sin(k * th) * cos - k * np.cos(k * th) * sin) / sin**3
        )
        f = f + g[..., None] * p
        df = df + g[..., None] * dp + (g_k * dk + g_c * dc)[..., None] * p
    return f, df


def _shown(value: object) -> object:
    """A choice argument as check_choice can compare it (an array by its repr)."""
    return value if isinstance(value, (str, int, float, type(None))) else repr(value)


def _check_spacing(times: np.ndarray) -> None:
    """Refuse key times whose spans overflow, or so close that dq/dt would (|dq/dt| is at
    most a few times pi over the key spacing)."""
    with np.errstate(over="ignore", divide="ignore"):
        span = times[-1] - times[0]
        rate = 16.0 / np.diff(times)
    if not np.isfinite(span):
        raise ValueError(
            f"`times` must span a finite duration; got {times[0]:g} to "
            f"{times[-1]:g} s, whose difference overflows"
        )
    if not np.isfinite(rate).all():
        k = int(np.argmax(~np.isfinite(rate)))
        raise ValueError(
            "`times` must be far enough apart for the angular velocity to stay "
            f"finite; got keys {times[k + 1] - times[k]:g} s apart at index {k + 1}"
        )


class QuaternionKeys(NamedTuple):
    """The keys of a quaternion track: times (n,) and unit quaternions Q (n, 4) as given."""

    times: np.ndarray
    Q: np.ndarray


class QuaternionTrack(KeyedSpan):
    """A keyframed orientation: unit quaternions at key times, evaluated at any time.

    The quaternion counterpart of :class:`sandbox.keyframing.track.Track` (same calling
    pattern: ``track(t)``, ``track.derivative(t)``, ``track.keys``). Keys are aligned
    for the shortest path first (:func:`align_keys`), so neighbouring keys are never
    more than 180° of rotation apart along the curve.

    Parameters
    ----------
    times : array-like, shape (n,)
        Key times in seconds, strictly increasing, n >= 2.
    Q : array-like, shape (n, 4)
        Key orientations [s, x, y, z] (normalised here; any non-zero norm).
    interpolation : {"slerp", "squad", "nlerp", "step"}
        Between keys: constant angular speed along the arc; Shoemake's squad, C1 in time
        at each key (its control points are adjusted for unequal key spacing); 4D lerp
        projected back (uneven speed); or hold the previous key.
    extrapolation : {"clamp"}
        Outside [t_0, t_{n-1}] hold the end keys (angular velocity zero).

    Examples
    --------
    >>> from sandbox.rotations import quat_from_axis_angle
    >>> Q = quat_from_axis_angle([0, 0, 1], [0, 90, 180], degrees=True)
    >>> track = QuaternionTrack([0.0, 1.0, 2.0], Q)
    >>> np.round(track.angular_velocity(0.5), 12) + 0.0     # rad/s about z
    array([0.        , 0.        , 1.57079633])

    Taught in: chapters/04_rotations.ipynb
    """

    def __init__(
        self,
        times: npt.ArrayLike,
        Q: npt.ArrayLike,
        interpolation: str = "slerp",
        extrapolation: str = "clamp",
    ) -> None:
        times = as_finite_array("times", times, ndim=1)
        keys = check_quat("Q", Q, normalize=True)

        if keys.ndim != 2:
            raise ValueError(f"`Q` must have shape (n, 4); got shape {keys.shape}")
        if times.shape[0] < 2:
            raise ValueError(f"`times` must hold at least 2 keys; got {times.shape[0]}")
        if keys.shape[0] != times.shape[0]:
            raise ValueError(
                f"`Q` must have one quaternion per key time ({times.shape[0]}); got {keys.shape[0]}"
            )
        with np.errstate(over="ignore"):  # a difference of huge times is +inf: still increasing
            check_strictly_increasing("times", times)
        _check_spacing(times)
        self.interpolation = check_choice("interpolation", _shown(interpolation), INTERPOLATIONS)
        self.extrapolation = check_choice("extrapolation", _shown(extrapolation), EXTRAPOLATIONS)
        self._keys = QuaternionKeys(times, keys)
        self._aligned = align_keys(keys)
        if self.interpolation == "squad":
            self._incoming, self._outgoing = _squad_controls(self._aligned, np.diff(times))

    @property
    def keys(self) -> QuaternionKeys:
        """The keys as given (copies, normalised): times and Q."""
        return QuaternionKeys(*(np.array(a) for a in self._keys))

    @property
    def aligned_keys(self) -> np.ndarray:
        """The keys the curve passes through: Q with signs flipped for the shortest path."""
        return self._aligned.copy()

    def __repr__(self) -> str:
        return (
            f"QuaternionTrack({self._keys.times.shape[0]} keys on [{self.start:g}, "
            f"{self.end:g}] s, interpolation={self.interpolation!r}, "
            f"extrapolation={self.extrapolation!r})"
        )

    def _evaluate(self, t: npt.ArrayLike):
        """(q, dq/dt, scalar) at times t; t a scalar or shape (m,)."""
        t = as_finite_array("t", t, ndim=(0, 1))
        scalar = t.ndim == 0
        t = np.atleast_1d(t)
        times, keys = self._keys.times, self._aligned
        local = np.clip(t, times[0], times[-1])
        k = np.clip(np.searchsorted(times, local, side="right") - 1, 0, times.shape[0] - 2)
        h = times[k + 1] - times[k]
        x = ((local - times[k]) / h)[:, None]
        q0, q1, zero = keys[k], keys[k + 1], np.zeros((k.shape[0], 4))
        if self.interpolation == "step":
            q = np.where(local[:, None] >= times[-1], keys[-1], q0)
            dq = zero
        elif self.interpolation == "nlerp":
            p = (1 - x) * q0 + x * q1
            norm = np.linalg.norm(p, axis=-1, keepdims=True)
            q = p / norm
            dp = q1 - q0
            dq = (dp - q * np.sum(q * dp, axis=-1, keepdims=True)) / norm
        elif self.interpolation == "slerp":
            q, dq = _slerp_and_derivative(q0, zero, q1, zero, x[:, 0], 1.0)
        else:  # squad
            a0, a1 = self._outgoing[k], self._incoming[k + 1]
            chord, dchord = _slerp_and_derivative(q0, zero, q1, zero, x[:, 0], 1.0)
            inner, dinner = _slerp_and_derivative(a0, zero, a1, zero, x[:, 0], 1.0)
            w, dw = 2 * x[:, 0] * (1 - x[:, 0]), 2 - 4 * x[:, 0]
            q, dq = _slerp_and_derivative(chord, dchord, inner, dinner, w, dw)
        dq = np.where(((t < times[0]) | (t > times[-1]))[:, None], 0.0, dq / h[:, None])
        return q, dq, scalar

    def __call__(self, t: npt.ArrayLike) -> np.ndarray:
        """Unit quaternion at time(s) t: scalar -> shape (4,); (m,) -> (m, 4)."""
        q, _, scalar = self._evaluate(t)
        return q[0] if scalar else q

    def derivative(self, t: npt.ArrayLike) -> np.ndarray:
        """dq/dt (per second) at time(s) t, shaped like :meth:`__call__`.

        At a key the value from the right is returned, except at the last key; clamped
        extrapolation has zero derivative outside the keys.
        """
        _, dq, scalar = self._evaluate(t)
        return dq[0] if scalar else dq

    def angular_velocity(self, t: npt.ArrayLike) -> np.ndarray:
        """Angular velocity ω (rad/s, world frame) at time(s) t: scalar -> (3,); (m,) -> (m, 3).

        .. math::

            [0; \\boldsymbol{\\omega}] = 2\\, \\dot q\\, q^{-1}

        Its norm is the angular speed: constant within a segment for "slerp", uneven
        for "nlerp", zero for "step".
        """
        q, dq, scalar = self._evaluate(t)
        omega = 2.0 * quat_multiply(dq, quat_conjugate(q))[:, 1:]
        return omega[0] if scalar else omega
