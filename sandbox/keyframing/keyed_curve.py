"""Keyed curves: values fixed at key times, filled in between by an interpolant.

Every keyframed parameter, a position or an orientation, shares one machinery: key times
t_0 < t_1 < ... < t_{n-1} and their checks, the keyed span [t_0, t_{n-1}] and its sampling
at a frame rate, the lookup of the segment [t_k, t_{k+1}] that holds each sample time, and
what happens outside the keys (hold the end values, continue along the end slopes, or repeat
the keyed span). :class:`KeyedCurve` owns all of that. What happens *between* two keys is
the business of an :class:`Interpolant`, and that is all a kind of curve changes: a
:class:`sandbox.keyframing.track.Track` fills segments with steps, lines or Hermite cubics,
a :class:`sandbox.rotations.quaternion_track.QuaternionTrack` with slerp, squad, nlerp or
steps on the unit quaternions. (This is the split of three.js's ``KeyframeTrack`` and its
``Interpolant``.)

Conventions: times ``t`` in seconds, key times strictly increasing; a curve evaluated at a
scalar time returns one value, at times of shape (m,) a batch of m values.

Taught in: chapters/02_keyframing.ipynb, chapters/04_rotations.ipynb
"""

from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple

import numpy as np
import numpy.typing as npt

from ..checks import as_finite_array, check_positive, check_strictly_increasing
from ..vectors import BLOCK_BYTES, row_blocks
from .interval_lookup import IntervalLookup

__all__ = [
    "MAX_FRAMES",
    "Interpolant",
    "KeyedCurve",
    "SegmentTimes",
    "check_key_times",
    "frame_times",
]

MAX_FRAMES = 1_000_000
"""Most frames :func:`frame_times` (and so every ``sample``) produces; raise it
(``sandbox.keyframing.keyed_curve.MAX_FRAMES = ...``) on purpose."""
_BLOCK_BUDGET = 4 * BLOCK_BYTES
"""Bytes of temporaries one block of a long evaluation holds (about one core's L2 cache). A
block pays numpy's cost per call once (some thirty calls to look up and interpolate), so it
must hold thousands of samples; see docs/design-notes/keyframing.md."""


def check_key_times(
    times: npt.ArrayLike, count: int, values_name: str = "values", entry: str = "one entry"
) -> np.ndarray:
    """Validate key times for ``count`` key values and return them as a float array.

    Parameters
    ----------
    times : array-like, shape (n,)
        Key times in seconds: finite, strictly increasing, n >= 2, spanning a finite
        duration.
    count : int
        Number of key values the times must match.
    values_name, entry : str
        How the error message names the values and one value ("`Q` must have one
        quaternion per key time").

    Raises
    ------
    ValueError
        Times not 1-D, not finite, fewer than two, not as many as the values, not strictly
        increasing, or so far apart that their span overflows.

    Examples
    --------
    >>> check_key_times([0, 1, 3], 3).tolist()
    [0.0, 1.0, 3.0]
    """
    times = as_finite_array("times", times, ndim=1)
    if times.shape[0] < 2:
        raise ValueError(f"`times` must hold at least 2 keys; got {times.shape[0]}")
    if count != times.shape[0]:
        raise ValueError(
            f"`{values_name}` must have {entry} per key time ({times.shape[0]}); got {count}"
        )
    with np.errstate(over="ignore"):  # a difference of huge times is +inf: still increasing
        check_strictly_increasing("times", times)
        span = times[-1] - times[0]
    if not np.isfinite(span):
        raise ValueError(
            f"`times` must span a finite duration; got {times[0]:g} to "
            f"{times[-1]:g} s, whose difference overflows"
        )
    return times


def frame_times(start: float, end: float, fps: float) -> np.ndarray:
    """Frame times every 1/fps seconds from ``start`` to ``end`` (both ends included).

    The step is rounded so that ``end`` is a frame; at least two frames are returned.

    Raises
    ------
    ValueError
        Non-finite or reversed ends, a non-positive ``fps``, or more than
        :data:`MAX_FRAMES` frames.

    Examples
    --------
    >>> frame_times(0.0, 1.0, 4).tolist()
    [0.0, 0.25, 0.5, 0.75, 1.0]

    Taught in: chapters/02_keyframing.ipynb
    """
    start = float(as_finite_array("start", start, ndim=0))
    end = float(as_finite_array("end", end, ndim=0))
    fps = check_positive("fps", fps)
    if not end > start:
        raise ValueError(f"`end` must be later than `start`; got start={start:g}, end={end:g}")
    with np.errstate(over="ignore"):
        steps = np.ceil((end - start) * fps)  # inf when the span or fps is huge
    if not steps + 1 <= MAX_FRAMES:
        shown = (
            f"{steps + 1:,.0f}"
            if steps < 1e15
            else f"about {steps:.3g}"
            if np.isfinite(steps)
            else "more than can be counted"
        )
        raise ValueError(
            f"`fps` = {fps:g} over [`start`, `end`] = [{start:g}, {end:g}] s gives "
            f"{shown} frames, more than the limit {MAX_FRAMES:,}; lower `fps` or "
            "raise sandbox.keyframing.keyed_curve.MAX_FRAMES"
        )
    return np.linspace(start, end, max(int(steps) + 1, 2))


class SegmentTimes(NamedTuple):
    """Where sample times fall among the keys, as a keyed curve hands them to its interpolant.

    All fields have shape (m,): ``t`` the times asked for (s); ``local`` the same times
    mapped into the keyed span [t_0, t_{n-1}] by the curve's extrapolation; ``segment`` the
    index k of the segment with t_k <= local <= t_{k+1}, in [0, n - 2] (the last key closes
    the last segment); ``offset`` d = local - t_k (s).
    """

    t: np.ndarray
    local: np.ndarray
    segment: np.ndarray
    offset: np.ndarray


class Interpolant:
    """What a keyed curve does between two keys: its value and derivative inside a segment.

    A subclass is built once from the keys (and whatever it precomputes from them: tangents,
    polynomial coefficients, control points) and then evaluated at many
    :class:`SegmentTimes`. It implements :meth:`value` and :meth:`derivative`, or
    :meth:`value_and_derivative` when the two share their work, and sets ``row_bytes``,
    the bytes of temporaries one sample costs it (which sizes the blocks of a long
    evaluation).

    Taught in: chapters/02_keyframing.ipynb
    """

    row_bytes: int = 64

    def value(self, at: SegmentTimes) -> np.ndarray:
        """Values at ``at``, shape (m,) + the shape of one key value."""
        return self.value_and_derivative(at)[0]

    def derivative(self, at: SegmentTimes) -> np.ndarray:
        """Derivatives with respect to time at ``at`` (per second), shaped like :meth:`value`."""
        return self.value_and_derivative(at)[1]

    def value_and_derivative(self, at: SegmentTimes) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`value` and :meth:`derivative` together."""
        if type(self).value is Interpolant.value:
            raise NotImplementedError(f"{type(self).__name__} implements no value")
        return self.value(at), self.derivative(at)

    def end_slopes(self) -> tuple[np.ndarray, np.ndarray]:
        """Slopes leaving the first key backwards and the last key forwards, for linear
        extrapolation (only curves whose values form a vector space have them)."""
        raise NotImplementedError(f"{type(self).__name__} cannot extrapolate linearly")


class KeyedCurve:
    """A curve through keys at strictly increasing times, evaluated at any time.

    The base of :class:`sandbox.keyframing.track.Track` and
    :class:`sandbox.rotations.quaternion_track.QuaternionTrack`: it owns the key times, the
    span and its sampling, the segment lookup (:class:`IntervalLookup`, two gathers per
    sample) and the extrapolation; a subclass validates its key values, builds its
    :class:`Interpolant` and passes both here.

    Parameters
    ----------
    times : ndarray, shape (n,)
        Key times checked by :func:`check_key_times`.
    interpolant : Interpolant
        Fills the segments between the keys.
    extrapolation : {"clamp", "linear", "cycle"}
        Outside [t_0, t_{n-1}]: hold the end values (derivative 0), continue along the
        interpolant's end slopes, or repeat the keyed span. The subclass has checked it
        against the modes its values allow.

    Taught in: chapters/02_keyframing.ipynb
    """

    def __init__(self, times: np.ndarray, interpolant: Interpolant, extrapolation: str) -> None:
        if extrapolation not in ("clamp", "linear", "cycle"):
            raise ValueError(
                f"`extrapolation` must be 'clamp', 'linear' or 'cycle'; got {extrapolation!r}"
            )
        self.extrapolation = extrapolation
        self._times = times
        self._interpolant = interpolant
        self._lookup = IntervalLookup(times)  # segment of a sample: two gathers, no search

    # -- the span -------------------------------------------------------------------------
    @property
    def start(self) -> float:
        """Time of the first key (s)."""
        return float(self._times[0])

    @property
    def end(self) -> float:
        """Time of the last key (s)."""
        return float(self._times[-1])

    @property
    def duration(self) -> float:
        """Keyed time span t_{n-1} - t_0 (s)."""
        return self.end - self.start

    @property
    def key_times(self) -> np.ndarray:
        """The key times (a copy), shape (n,)."""
        return self._times.copy()

    def sample(self, fps: float = 30.0) -> tuple[np.ndarray, np.ndarray]:
        """Times every 1/fps seconds over the keyed span (both ends included), and the values."""
        times = frame_times(self.start, self.end, fps)
        return times, self(times)

    # -- evaluation -----------------------------------------------------------------------
    def __call__(self, t: npt.ArrayLike) -> np.ndarray:
        """Value at time(s) ``t``: a scalar gives one value, shape (m,) gives m values.

        A long batch is evaluated in blocks of a bounded size (about a megabyte of
        temporaries), so that each block's segment indices, offsets and interpolation stay
        in cache; each block gives what a call of its own would.
        """
        return self._in_blocks(self._value, t)

    def derivative(self, t: npt.ArrayLike) -> np.ndarray:
        """Derivative with respect to time at ``t`` (per second), shaped like :meth:`__call__`.

        At a key the value from the right is returned, except at the last key. Clamped
        extrapolation has zero derivative outside the keys, linear extrapolation the end
        slopes.
        """
        return self._in_blocks(self._derivative, t)

    def _value(self, t: np.ndarray) -> np.ndarray:
        at = self._locate(t)
        value = self._interpolant.value(at)
        return self._extend_linearly(at, value) if self.extrapolation == "linear" else value

    def _derivative(self, t: np.ndarray) -> np.ndarray:
        at = self._locate(t)
        return self._extrapolated_slopes(at, self._interpolant.derivative(at))

    def _in_blocks(
        self, evaluate: Callable[[np.ndarray], np.ndarray], t: npt.ArrayLike
    ) -> np.ndarray:
        """``evaluate`` (on times (m,)) over ``t`` validated, in blocks when it is long."""
        times = _as_times(t)
        if times.ndim == 0:
            return evaluate(times[None])[0]
        if times.ndim > 1:
            raise ValueError(f"`t` must be a scalar or have shape (m,); got shape {times.shape}")
        blocks = row_blocks(times.shape[0], self._interpolant.row_bytes, _BLOCK_BUDGET)
        first = next(blocks, None)
        if first is None or first.stop == times.shape[0]:
            return evaluate(times)  # one block
        if not (np.isfinite(times.min()) and np.isfinite(times.max())):
            as_finite_array("t", times)  # raises with the index of the first bad sample
        # the result first, then the blocks: their temporaries reuse the same memory
        shape = evaluate(times[:1]).shape[1:]
        out = np.empty(times.shape + shape)
        out[first] = evaluate(times[first])
        for block in blocks:
            out[block] = evaluate(times[block])
        return out

    def _locate(self, t: np.ndarray) -> SegmentTimes:
        """Segments and offsets of the times ``t`` (m,), mapped into the keyed span."""
        t0, t1 = self._times[0], self._times[-1]
        low, high = (t.min(), t.max()) if t.size else (t0, t0)
        if not (np.isfinite(low) and np.isfinite(high)):
            as_finite_array("t", t)  # raises with the index of the first bad sample
        if self.extrapolation == "cycle" and (low < t0 or high > t1):
            with np.errstate(over="ignore", invalid="ignore"):
                local = t0 + np.mod(t - t0, t1 - t0)
            if not np.isfinite(local).all():
                k = int(np.argmax(~np.isfinite(local)))
                raise ValueError(
                    f"`t` = {t[k]:g} is too far from the keys to repeat them: its "
                    f"distance from t_0 = {t0:g} overflows"
                )
            # A time that lands exactly on a period boundary after the start maps to the end.
            local = np.where((local == t0) & (t > t0), t1, local)
        elif low < t0 or high > t1:
            local = np.clip(t, t0, t1)
        else:
            local = t  # read only below
        segment = self._lookup(local)
        return SegmentTimes(t, local, segment, local - np.take(self._times, segment))

    def _extend_linearly(self, at: SegmentTimes, value: np.ndarray) -> np.ndarray:
        """``value`` (clamped at the ends) continued along the end slopes outside the keys."""
        first, last = self._interpolant.end_slopes()
        before = np.minimum(at.t - self._times[0], 0.0)
        after = np.maximum(at.t - self._times[-1], 0.0)
        if value.ndim == 2:
            before, after = before[:, None], after[:, None]
        with np.errstate(over="ignore", invalid="ignore"):
            out = value + (before * first + after * last)
        if not np.isfinite(out).all():
            k = int(np.argwhere(~np.isfinite(out))[0][0])
            raise ValueError(
                f"`t` = {at.t[k]:g} is too far outside the keys: the linear "
                "extrapolation overflows the floating-point range"
            )
        return out

    def _extrapolated_slopes(self, at: SegmentTimes, slopes: np.ndarray) -> np.ndarray:
        """``slopes`` inside the keys; outside them 0 (clamp) or the end slopes (linear)."""
        if self.extrapolation == "cycle":
            return slopes
        before, after = at.t < self._times[0], at.t > self._times[-1]
        if slopes.ndim == 2:
            before, after = before[:, None], after[:, None]
        if self.extrapolation == "clamp":
            return np.where(before | after, 0.0, slopes)
        first, last = self._interpolant.end_slopes()
        return np.where(before, first, np.where(after, last, slopes))


def _as_times(t: npt.ArrayLike) -> np.ndarray:
    """``t`` as a float array without a copy when it is one; complex, text or other objects
    go through :func:`as_finite_array`, which refuses them by name."""
    try:
        arr = None if isinstance(t, (str, bytes)) else np.asarray(t)
    except (TypeError, ValueError):  # ragged nesting, say
        arr = None
    if arr is None or arr.dtype.kind not in "fiu":
        return as_finite_array("t", t)
    return arr.astype(float, copy=False)
