"""A keyframed orientation: unit quaternions at key times, played back by slerp, squad,
nlerp or steps, with its derivative and angular velocity at any time.

It is a :class:`sandbox.keyframing.keyed_curve.KeyedCurve`, like
:class:`sandbox.keyframing.track.Track`: the same key-time checks, span, ``sample``, segment
lookup, ``track(t)`` and ``track.derivative(t)``; only the interpolant between two keys is
its own. So an orientation is keyed like any other parameter, and an
:class:`sandbox.keyframing.keysets.Animation` holds it beside position tracks.

Conventions: quaternions scalar first [s, x, y, z]; ``t`` time in seconds; angular
velocities rad/s in the world frame.

Taught in: chapters/04_rotations.ipynb
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import numpy.typing as npt

from ..checks import check_choice
from ..keyframing.keyed_curve import Interpolant, KeyedCurve, SegmentTimes, check_key_times
from .interpolation import align_keys
from .interpolation import squad_controls as _squad_controls
from .quaternion import check_quat, quat_conjugate, quat_multiply

__all__ = [
    "QUATERNION_EXTRAPOLATIONS",
    "QUATERNION_INTERPOLATIONS",
    "QuaternionKeys",
    "QuaternionTrack",
]

QUATERNION_INTERPOLATIONS = ("slerp", "squad", "nlerp", "step")
"""How a :class:`QuaternionTrack` fills the segments between its keys."""
QUATERNION_EXTRAPOLATIONS = ("clamp",)
"""What a :class:`QuaternionTrack` does outside its keys (hold the end orientations)."""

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


def _check_spacing(times: np.ndarray) -> None:
    """Refuse key times so close that dq/dt would overflow (|dq/dt| is at most a few times
    pi over the key spacing)."""
    with np.errstate(over="ignore", divide="ignore"):
        rate = 16.0 / np.diff(times)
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


class QuaternionTrack(KeyedCurve):
    """A keyframed orientation: unit quaternions at key times, evaluated at any time.

    The quaternion counterpart of :class:`sandbox.keyframing.track.Track`: both are
    :class:`~sandbox.keyframing.keyed_curve.KeyedCurve` objects (same calling pattern:
    ``track(t)``, ``track.derivative(t)``, ``track.keys``, ``track.sample(fps)``) and differ
    only in their interpolant. Keys are aligned for the shortest path first
    (:func:`align_keys`), so neighbouring keys are never more than 180° of rotation apart
    along the curve.

    Parameters
    ----------
    times : array-like, shape (n,)
        Key times in seconds, strictly increasing, n >= 2.
    Q : array-like, shape (n, 4)
        Key orientations [s, x, y, z] (normalised here; any non-zero norm).
    interpolation : {"slerp", "squad", "nlerp", "step"}
        One of :data:`QUATERNION_INTERPOLATIONS`. Between keys: constant angular speed
        along the arc; Shoemake's squad, C1 in time at each key (its control points are
        adjusted for unequal key spacing); 4D lerp projected back (uneven speed); or hold
        the previous key.
    extrapolation : {"clamp"}
        Outside [t_0, t_{n-1}] hold the end keys (angular velocity zero).

    Raises
    ------
    ValueError
        Bad key times (see :func:`~sandbox.keyframing.keyed_curve.check_key_times`), keys so
        close that the angular velocity overflows, a zero or non-finite quaternion, Q not
        of shape (n, 4), or an unknown option.

    Examples
    --------
    >>> from sandbox.rotations import quat_from_axis_angle
    >>> Q = quat_from_axis_angle([0, 0, 1], [0, 90, 180], degrees=True)
    >>> track = QuaternionTrack([0.0, 1.0, 2.0], Q)
    >>> np.round(track.angular_velocity(0.5), 12) + 0.0     # rad/s about z
    array([0.        , 0.        , 1.57079633])

    Taught in: chapters/04_rotations.ipynb
    """

    interpolation: str

    def __init__(
        self,
        times: npt.ArrayLike,
        Q: npt.ArrayLike,
        interpolation: str = "slerp",
        extrapolation: str = "clamp",
    ) -> None:
        keys = check_quat("Q", Q, normalize=True)
        if keys.ndim != 2:
            raise ValueError(f"`Q` must have shape (n, 4); got shape {keys.shape}")
        times = check_key_times(times, keys.shape[0], "Q", "one quaternion")
        _check_spacing(times)
        interpolation = check_choice("interpolation", interpolation, QUATERNION_INTERPOLATIONS)
        extrapolation = check_choice("extrapolation", extrapolation, QUATERNION_EXTRAPOLATIONS)
        aligned = align_keys(keys)
        interpolant: _QuaternionInterpolant
        if interpolation == "squad":
            interpolant = _SquadInterpolant(times, aligned)
        else:
            kinds = {"slerp": _SlerpInterpolant, "nlerp": _NlerpInterpolant}
            interpolant = kinds.get(interpolation, _StepInterpolant)(times, aligned)
        self.interpolation = interpolation
        self._keys = QuaternionKeys(times, keys)
        self._aligned = aligned
        super().__init__(times, interpolant, extrapolation)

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

    def __call__(self, t: npt.ArrayLike) -> np.ndarray:
        """Unit quaternion at time(s) t: scalar -> shape (4,); (m,) -> (m, 4)."""
        return super().__call__(t)

    def derivative(self, t: npt.ArrayLike) -> np.ndarray:
        """dq/dt (per second) at time(s) t, shaped like :meth:`__call__`.

        At a key the value from the right is returned, except at the last key; clamped
        extrapolation has zero derivative outside the keys.
        """
        return super().derivative(t)

    def angular_velocity(self, t: npt.ArrayLike) -> np.ndarray:
        """Angular velocity ω (rad/s, world frame) at time(s) t: scalar -> (3,); (m,) -> (m, 3).

        .. math::

            [0; \\boldsymbol{\\omega}] = 2\\, \\dot q\\, q^{-1}

        Its norm is the angular speed: constant within a segment for "slerp", uneven
        for "nlerp", zero for "step".
        """
        return self._in_blocks(self._angular_velocity, t)

    def _angular_velocity(self, t: np.ndarray) -> np.ndarray:
        at = self._locate(t)
        q, dq = self._interpolant.value_and_derivative(at)
        dq = self._extrapolated_slopes(at, dq)
        return 2.0 * quat_multiply(dq, quat_conjugate(q))[:, 1:]


# -- the interpolants: what a QuaternionTrack does between two keys ---------------------------
class _QuaternionInterpolant(Interpolant):
    """Between aligned unit-quaternion keys: q and dq/dt together, from the fraction
    x = (t - t_k) / (t_{k+1} - t_k) of the segment and dq/dx."""

    row_bytes = 8 * 4 * 12  # the keys, the value, its derivative and the slerp weights

    def __init__(self, times: np.ndarray, keys: np.ndarray) -> None:
        self.times, self.keys = times, keys
        self.spans = np.diff(times)

    def value_and_derivative(self, at: SegmentTimes) -> tuple[np.ndarray, np.ndarray]:
        h = self.spans[at.segment]
        q, dq_dx = self.on_segment(at, at.offset / h)
        return q, dq_dx / h[:, None]

    def on_segment(self, at: SegmentTimes, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """q and dq/dx at the fractions ``x`` (m,) of the segments ``at.segment``."""
        raise NotImplementedError


class _StepInterpolant(_QuaternionInterpolant):
    """Hold each key until the next one (the last key from the last key time on)."""

    def on_segment(self, at: SegmentTimes, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        q = np.take(self.keys, at.segment + (at.local >= self.times[-1]), axis=0)
        return q, np.zeros_like(q)


class _NlerpInterpolant(_QuaternionInterpolant):
    """The 4D straight line between the keys, projected back onto the unit sphere."""

    def on_segment(self, at: SegmentTimes, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        q0, q1 = self.keys[at.segment], self.keys[at.segment + 1]
        x = x[:, None]
        p = (1 - x) * q0 + x * q1
        norm = np.linalg.norm(p, axis=-1, keepdims=True)
        q = p / norm
        dp = q1 - q0
        return q, (dp - q * np.sum(q * dp, axis=-1, keepdims=True)) / norm


class _SlerpInterpolant(_QuaternionInterpolant):
    """The great arc between the keys at constant angular speed."""

    def on_segment(self, at: SegmentTimes, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        q0, q1 = self.keys[at.segment], self.keys[at.segment + 1]
        zero = np.zeros_like(q0)
        return _slerp_and_derivative(q0, zero, q1, zero, x, 1.0)


class _SquadInterpolant(_QuaternionInterpolant):
    """Shoemake's squad with inner control points adjusted for unequal key spacing."""

    row_bytes = 3 * _QuaternionInterpolant.row_bytes  # three slerps

    def __init__(self, times: np.ndarray, keys: np.ndarray) -> None:
        super().__init__(times, keys)
        self.incoming, self.outgoing = _squad_controls(keys, self.spans)

    def on_segment(self, at: SegmentTimes, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        k = at.segment
        q0, q1 = self.keys[k], self.keys[k + 1]
        a0, a1 = self.outgoing[k], self.incoming[k + 1]
        zero = np.zeros_like(q0)
        chord, dchord = _slerp_and_derivative(q0, zero, q1, zero, x, 1.0)
        inner, dinner = _slerp_and_derivative(a0, zero, a1, zero, x, 1.0)
        w, dw = 2 * x * (1 - x), 2 - 4 * x
        return _slerp_and_derivative(chord, dchord, inner, dinner, w, dw)
