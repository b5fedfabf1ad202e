"""Keyframe tracks: curves through keys (t_k, f_k), with step, linear, Catmull-Rom and
Kochanek-Bartels (TCB) interpolation.

A key fixes the value of one animated parameter at one moment. Between keys a track
fills in the value with a piecewise cubic Hermite curve whose tangents come from the
neighbouring keys (see §17.2 of *Fundamentals of Computer Graphics*).

Conventions: times ``t`` in seconds, strictly increasing; values of shape (n,) for a
scalar parameter or (n, d) for a vector parameter (a position key is (n, 3)); tangents
are derivatives with respect to time (value per second).

Taught in: chapters/02_keyframing.ipynb
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import numpy.typing as npt

from ..checks import (
    as_finite_array,
    check_choice,
    check_in_range,
    check_positive,
    check_strictly_increasing,
    per_key,
)
from .interval_lookup import IntervalLookup

__all__ = [
    "END_CONDITIONS",
    "EXTRAPOLATIONS",
    "INTERPOLATIONS",
    "MAX_FRAMES",
    "Keys",
    "Track",
    "KeyedSpan",
    "check_keys",
    "frame_times",
    "hermite_segment",
    "printed_tcb_tangents",
    "tcb_tangents",
]

INTERPOLATIONS = ("step", "linear", "catmull-rom", "tcb")
EXTRAPOLATIONS = ("clamp", "linear", "cycle")
END_CONDITIONS = ("natural", "chord", "zero", "cyclic")
MAX_FRAMES = 1_000_000
"""Most frames :func:`frame_times` (and so ``sample``) produces; raise it
(``sandbox.keyframing.track.MAX_FRAMES = ...``) on purpose."""
_BLOCK = 16384
"""Samples a long evaluation handles at a time, so that a block's segment indices, offsets
and Horner temporaries stay in cache (at 10^6 samples 1.3x faster than one pass over all
for a scalar track, 2x for a 3-vector track, here)."""


class Keys(NamedTuple):
    """The keys of a track as given: times (n,), values (n,) or (n, d), TCB per key (n,)."""

    times: np.ndarray
    values: np.ndarray
    tension: np.ndarray
    continuity: np.ndarray
    bias: np.ndarray


def check_keys(times: npt.ArrayLike, values: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """Validate a key set and return it as float arrays.

    Parameters
    ----------
    times : array-like, shape (n,)
        Key times in seconds, strictly increasing, n >= 2.
    values : array-like, shape (n,) or (n, d)
        Key values.

    Raises
    ------
    ValueError
        Fewer than two keys, times not strictly increasing, NaN or infinite entries,
        mismatched lengths, or times or values so far apart that their differences
        overflow.
    """
    times = as_finite_array("times", times, ndim=1)
    values = as_finite_array("values", values, ndim=(1, 2))
    if times.shape[0] < 2:
        raise ValueError(f"`times` must hold at least 2 keys; got {times.shape[0]}")
    if values.shape[0] != times.shape[0]:
        raise ValueError(
            f"`values` must have one entry per key time ({times.shape[0]}); got {values.shape[0]}"
        )
    with np.errstate(over="ignore"):  # a difference of huge times is +inf: still increasing
        check_strictly_increasing("times", times)
    with np.errstate(over="ignore", invalid="ignore"):
        span, jumps = times[-1] - times[0], np.diff(values, axis=0)
    if not np.isfinite(span):
        raise ValueError(
            f"`times` must span a finite duration; got {times[0]:g} to "
            f"{times[-1]:g} s, whose difference overflows"
        )
    if not np.isfinite(jumps).all():
        k = int(np.argwhere(~np.isfinite(jumps))[0][0])
        raise ValueError(
            f"`values` of neighbouring keys must differ by a finite amount; the "
            f"difference between keys {k} and {k + 1} overflows"
        )
    return times, values


def _shown(value: object) -> object:
    """A choice argument as check_choice can compare it (an array by its repr)."""
    return value if isinstance(value, (str, int, float, type(None))) else repr(value)


def _check_finite_curve(times: np.ndarray, per_segment: np.ndarray) -> None:
    """Refuse a curve whose tangents or coefficients overflowed or underflowed (a bool
    per segment): keys too close together, or too far apart, for their values."""
    if per_segment.any():
        k = int(np.argmax(per_segment))
        raise ValueError(
            f"`times` and `values` give a curve that floating point cannot represent between "
            f"keys {k} and {k + 1} (t = {times[k]:g} to {times[k + 1]:g} s, "
            f"{times[k + 1] - times[k]:g} s apart): the keys are too close together (the "
            "slopes overflow) or too far apart for their values, or the values are too "
            "large; rescale the times or the values"
        )


def _bad_keys(times: np.ndarray, *tangents: np.ndarray) -> np.ndarray:
    """Per segment: True where a key at either end has a non-finite tangent."""
    bad = np.zeros(times.shape[0], dtype=bool)
    for arr in tangents:
        bad |= ~np.isfinite(arr.reshape(arr.shape[0], -1)).all(axis=1)
    return bad[:-1] | bad[1:]


def _tcb_parameters(n: int, tension, continuity, bias) -> tuple[np.ndarray, ...]:
    out = []
    for name, value in (("tension", tension), ("continuity", continuity), ("bias", bias)):
        arr = per_key(name, value, n)
        check_in_range(name, arr, -1.0, 1.0)
        out.append(arr)
    return tuple(out)


def _neighbours(times: np.ndarray, values: np.ndarray, ends: str):
    """Times and values of the left and right neighbour of every key.

    End keys get phantom neighbours: reflected for "chord", wrapped for "cyclic";
    other end conditions overwrite the end tangents afterwards, so any finite
    phantom (here the chord reflection) will do.
    """
    if ends == "cyclic":
        if not np.allclose(values[0], values[-1]):
            raise ValueError(
                "`ends`='cyclic' needs the last key value to equal the first; got "
                f"{values[0]} and {values[-1]}"
            )
        period = times[-1] - times[0]
        t_left = np.concatenate([[times[-2] - period], times[:-1]])
        t_right = np.concatenate([times[1:], [times[1] + period]])
        f_left = np.concatenate([values[-2:-1], values[:-1]])
        f_right = np.concatenate([values[1:], values[1:2]])
    else:
        t_left = np.concatenate([[2 * times[0] - times[1]], times[:-1]])
        t_right = np.concatenate([times[1:], [2 * times[-1] - times[-2]]])
        f_left = np.concatenate([(2 * values[0] - values[1])[None], values[:-1]])
        f_right = np.concatenate([values[1:], (2 * values[-1] - values[-2])[None]])
    return t_left, t_right, f_left, f_right


def _tcb_core(times, values, tension, continuity, bias, ends, printed=False):
    n = times.shape[0]
    tension, continuity, bias = _tcb_parameters(n, tension, continuity, bias)
    if ends == "cyclic":  # the last key is the first key again
        for arr in (tension, continuity, bias):
            arr[-1] = arr[0]
    # Keys very close together for their values make the slopes overflow: computed
    # quietly here, then refused with the keys named.
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        t_left, t_right, f_left, f_right = _neighbours(times, values, ends)
        left = values - f_left  # chord arriving at the key, f_k - f_{k-1}
        right = f_right - values  # chord leaving the key, f_{k+1} - f_k
        if printed:  # the chapter's printed pairing: (1 + b) goes with the right chord
            left, right = right, left
        # Kochanek & Bartels (1984), eqs. 8-10, written as derivatives per second.
        # Their tangents are per unit segment parameter; rescaling each by its segment's
        # length (the non-uniform spacing adjustment) gives the common factor
        # 2 / (dt_in + dt_out).
        scale = 2.0 / (t_right - t_left)
        one_t = 1.0 - tension
        a_in = one_t * (1 - continuity) * (1 + bias) / 2 * scale
        b_in = one_t * (1 + continuity) * (1 - bias) / 2 * scale
        a_out = one_t * (1 + continuity) * (1 + bias) / 2 * scale
        b_out = one_t * (1 - continuity) * (1 - bias) / 2 * scale
        if values.ndim == 2:
            a_in, b_in, a_out, b_out = (c[:, None] for c in (a_in, b_in, a_out, b_out))
        incoming = a_in * left + b_in * right
        outgoing = a_out * left + b_out * right
        if ends in ("natural", "zero"):
            _set_end_tangents(times, values, incoming, outgoing, ends)
    _check_finite_curve(times, _bad_keys(times, incoming, outgoing))
    return incoming, outgoing


def _set_end_tangents(times, values, incoming, outgoing, ends):
    """Overwrite the end tangents in place for the "natural" and "zero" end conditions."""
    if ends == "zero":
        incoming[0] = outgoing[0] = 0.0
        incoming[-1] = outgoing[-1] = 0.0
        return
    h0 = times[1] - times[0]
    h1 = times[-1] - times[-2]
    slope0 = (values[1] - values[0]) / h0
    slope1 = (values[-1] - values[-2]) / h1
    if times.shape[0] == 2:  # both ends free: the natural cubic is the straight line
        start, end = slope0, slope1
    else:
        # Zero second derivative at the end of the Hermite segment next to it.
        start = (3 * slope0 - incoming[1]) / 2
        end = (3 * slope1 - outgoing[-2]) / 2
    incoming[0] = outgoing[0] = start
    incoming[-1] = outgoing[-1] = end


def tcb_tangents(
    times: npt.ArrayLike,
    values: npt.ArrayLike,
    tension: npt.ArrayLike = 0.0,
    continuity: npt.ArrayLike = 0.0,
    bias: npt.ArrayLike = 0.0,
    ends: str = "natural",
) -> tuple[np.ndarray, np.ndarray]:
    """Incoming and outgoing Kochanek-Bartels tangents at every key.

    With chords :math:`L_k = f_k - f_{k-1}` and :math:`R_k = f_{k+1} - f_k`, and
    :math:`\\Delta^-_k = t_k - t_{k-1}`, :math:`\\Delta^+_k = t_{k+1} - t_k`:

    .. math::

        T^{in}_k  = \\frac{(1-t)(1-c)(1+b) L_k + (1-t)(1+c)(1-b) R_k}{\\Delta^-_k + \\Delta^+_k}

        T^{out}_k = \\frac{(1-t)(1+c)(1+b) L_k + (1-t)(1-c)(1-b) R_k}{\\Delta^-_k + \\Delta^+_k}

    This is the paper's formula with its adjustment for non-uniform key spacing, so
    the speed df/dt matches on both sides of a key when c = 0. With uniform spacing
    Δt and t = c = b = 0 it is Catmull-Rom, :math:`(f_{k+1} - f_{k-1}) / (2 Δt)`.
    Bias near +1 weights the arriving chord (overshoot), near -1 the leaving chord.

    Parameters
    ----------
    times : array-like, shape (n,)
        Key times in seconds, strictly increasing.
    values : array-like, shape (n,) or (n, d)
        Key values.
    tension, continuity, bias : float or array-like, shape (n,)
        TCB parameters in [-1, 1], one value for all keys or one per key.
    ends : {"natural", "chord", "zero", "cyclic"}
        End condition. "natural": zero second derivative at the first and last key
        (the end keys' TCB values are not used); "chord": the TCB formula with a phantom
        key that continues the end chord; "zero": zero end tangents (the curve eases in
        and out of its ends); "cyclic": the keys wrap around (last value must equal the
        first; the first key's TCB values are used for both).

    Returns
    -------
    incoming, outgoing : ndarray, shape like ``values``
        df/dt just before and just after each key.

    Raises
    ------
    ValueError
        Bad keys (see :func:`check_keys`), TCB values outside [-1, 1] or of the wrong
        length, an unknown end condition, "cyclic" ends whose last value differs, or keys
        so close together for their values that the tangents overflow.

    References
    ----------
    Kochanek, D. H. U. and Bartels, R. H. (1984). Interpolating splines with local
    tension, continuity, and bias control. SIGGRAPH '84, 33-41.

    Examples
    --------
    >>> incoming, outgoing = tcb_tangents([0, 1, 2], [0.0, 1.0, 4.0])
    >>> float(outgoing[1])
    2.0

    Taught in: chapters/02_keyframing.ipynb
    """
    times, values = check_keys(times, values)
    check_choice("ends", _shown(ends), END_CONDITIONS)
    return _tcb_core(times, values, tension, continuity, bias, ends)


def printed_tcb_tangents(
    times: npt.ArrayLike,
    values: npt.ArrayLike,
    tension: npt.ArrayLike = 0.0,
    continuity: npt.ArrayLike = 0.0,
    bias: npt.ArrayLike = 0.0,
) -> tuple[np.ndarray, np.ndarray]:
    """The TCB tangents as printed in §17.2 of the textbook: a known misprint, for teaching.

    The printed formulas attach (1 + b) to the leaving chord f_{k+1} - f_k and (1 - b)
    to the arriving one, the reverse of Kochanek and Bartels (1984). The chapter's own
    prose (bias near 1 overshoots, leaning on the left neighbour) matches the paper and
    :func:`tcb_tangents`, not this function. Interior keys only matter here; the ends use
    the "chord" condition. Returns (incoming, outgoing) like :func:`tcb_tangents`.

    Taught in: chapters/02_keyframing.ipynb
    """
    times, values = check_keys(times, values)
    return _tcb_core(times, values, tension, continuity, bias, "chord", printed=True)


def hermite_segment(
    p0: npt.ArrayLike, p1: npt.ArrayLike, m0: npt.ArrayLike, m1: npt.ArrayLike, x: npt.ArrayLike
) -> np.ndarray:
    """One cubic Hermite segment in its basis form, for teaching and checking.

    .. math::

        f(x) = (2x^3 - 3x^2 + 1) p_0 + (x^3 - 2x^2 + x) m_0 + (-2x^3 + 3x^2) p_1 + (x^3 - x^2) m_1

    Parameters
    ----------
    p0, p1 : float or array-like, shape (d,)
        Values at the start (x = 0) and end (x = 1).
    m0, m1 : float or array-like, shape (d,)
        Tangents per unit of x (a time tangent times the segment's duration).
    x : array-like, shape (m,)
        Segment parameter in [0, 1].

    Returns
    -------
    ndarray, shape (m,) or (m, d)

    Raises
    ------
    ValueError
        NaN or infinity, ends and tangents of different shapes, or values too large for
        floating point (x far outside [0, 1], say).

    Examples
    --------
    >>> float(hermite_segment(0.0, 1.0, 0.0, 0.0, 0.5))
    0.5

    Taught in: chapters/02_keyframing.ipynb
    """
    x = as_finite_array("x", x)
    ends = {
        n: as_finite_array(n, v, ndim=(0, 1))
        for n, v in (("p0", p0), ("p1", p1), ("m0", m0), ("m1", m1))
    }
    try:
        shape = np.broadcast_shapes(*(v.shape for v in ends.values()))
    except ValueError:
        listed = ", ".join(f"`{n}` {v.shape}" for n, v in ends.items())
        raise ValueError(
            f"the ends and tangents must be scalars or of one shape (d,); got {listed}"
        ) from None
    p0, p1, m0, m1 = ends.values()
    if shape:
        x = x[..., None]
    with np.errstate(over="ignore", invalid="ignore"):
        x2, x3 = x * x, x * x * x
        out = (
            (2 * x3 - 3 * x2 + 1) * p0
            + (x3 - 2 * x2 + x) * m0
            + (-2 * x3 + 3 * x2) * p1
            + (x3 - x2) * m1
        )
    if not np.isfinite(out).all():
        raise ValueError(
            "`x`, `p0`, `p1`, `m0` and `m1` are too large: the segment's value "
            "overflows the floating-point range"
        )
    return out


def frame_times(start: float, end: float, fps: float) -> np.ndarray:
    """Frame times every 1/fps seconds from ``start`` to ``end`` (s), both ends included.

    Raises ValueError for ``end <= start``, a non-positive ``fps``, or more than
    :data:`MAX_FRAMES` frames (lower ``fps``, or raise ``sandbox.keyframing.track.MAX_FRAMES``).

    Examples
    --------
    >>> frame_times(0.0, 1.0, 4).tolist()
    [0.0, 0.25, 0.5, 0.75, 1.0]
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
            "raise sandbox.keyframing.track.MAX_FRAMES"
        )
    return np.linspace(start, end, max(int(steps) + 1, 2))


class KeyedSpan:
    """The time span of a keyed curve (keys in ``self._keys.times``) and its sampling;
    shared by :class:`Track` and :class:`sandbox.rotations.quaternion_track.QuaternionTrack`."""

    @property
    def start(self) -> float:
        """Time of the first key (s)."""
        return float(self._keys.times[0])

    @property
    def end(self) -> float:
        """Time of the last key (s)."""
        return float(self._keys.times[-1])

    @property
    def duration(self) -> float:
        """Keyed time span t_{n-1} - t_0 (s)."""
        return self.end - self.start

    def sample(self, fps: float = 30.0) -> tuple[np.ndarray, np.ndarray]:
        """Times every 1/fps seconds over the keyed span (both ends included) and the values there."""
        times = frame_times(self.start, self.end, fps)
        return times, self(times)


class Track(KeyedSpan):
    """A keyframed parameter: a curve through keys, evaluated at any time.

    Between keys the curve is a cubic Hermite segment using the tangents of
    :func:`tcb_tangents` ("tcb"; "catmull-rom" is the case t = c = b = 0), a straight
    line ("linear"), or the previous key's value ("step").

    Parameters
    ----------
    times : array-like, shape (n,)
        Key times in seconds, strictly increasing, n >= 2.
    values : array-like, shape (n,) or (n, d)
        Key values; (n, 3) for a position key.
    interpolation : {"step", "linear", "catmull-rom", "tcb"}
    tension, continuity, bias : float or array-like, shape (n,)
        TCB parameters in [-1, 1]; only used by "tcb".
    extrapolation : {"clamp", "linear", "cycle"}
        Outside [t_0, t_{n-1}]: hold the end values, continue along the end tangents,
        or repeat the keyed interval.
    ends : {"natural", "chord", "zero", "cyclic"}
        End condition of the cubic interpolants (see :func:`tcb_tangents`).

    Raises
    ------
    ValueError
        Bad keys (see :func:`check_keys`), an unknown option, TCB values outside [-1, 1],
        or keys so close together (or far apart) for their values that the curve's
        coefficients cannot be represented in floating point; evaluating at a time whose
        linear or cyclic extrapolation overflows.

    Examples
    --------
    >>> track = Track([0.0, 1.0, 2.0, 3.0], [0.0, 1.0, 0.0, 1.0], interpolation="catmull-rom")
    >>> float(track(1.5))
    0.5

    Taught in: chapters/02_keyframing.ipynb
    """

    def __init__(
        self,
        times: npt.ArrayLike,
        values: npt.ArrayLike,
        interpolation: str = "tcb",
        tension: npt.ArrayLike = 0.0,
        continuity: npt.ArrayLike = 0.0,
        bias: npt.ArrayLike = 0.0,
        extrapolation: str = "clamp",
        ends: str = "natural",
    ) -> None:
        times, values = check_keys(times, values)
        self.interpolation = check_choice("interpolation", _shown(interpolation), INTERPOLATIONS)
        self.extrapolation = check_choice("extrapolation", _shown(extrapolation), EXTRAPOLATIONS)
        self.ends = check_choice("ends", _shown(ends), END_CONDITIONS)
        interpolation, ends = self.interpolation, self.ends
        n = times.shape[0]
        tcb = _tcb_parameters(n, tension, continuity, bias)
        self._keys = Keys(times, values, *tcb)
        if interpolation in ("catmull-rom", "tcb"):
            used = tcb if interpolation == "tcb" else (0.0, 0.0, 0.0)
            incoming, outgoing = _tcb_core(times, values, *used, ends)
        elif interpolation == "linear":
            with np.errstate(over="ignore"):
                slopes = np.diff(values, axis=0) / _column(np.diff(times), values)
            _check_finite_curve(times, ~np.isfinite(slopes.reshape(n - 1, -1)).all(axis=1))
            incoming = np.concatenate([slopes[:1], slopes])
            outgoing = np.concatenate([slopes, slopes[-1:]])
        else:  # step: flat between keys
            incoming = np.zeros_like(values)
            outgoing = np.zeros_like(values)
        self._incoming, self._outgoing = incoming, outgoing
        self._coefficients = self._segment_coefficients()
        self._lookup = IntervalLookup(times)  # segment of a sample: two gathers, no search

    @classmethod
    def from_tangents(
        cls,
        times: npt.ArrayLike,
        values: npt.ArrayLike,
        incoming: npt.ArrayLike,
        outgoing: npt.ArrayLike,
        extrapolation: str = "clamp",
    ) -> "Track":
        """A cubic Hermite track with tangents set by hand (df/dt per key, shape like ``values``).

        Animation systems let an animator edit the computed tangents directly; this is
        that curve. Its ``interpolation`` is "hermite" and its TCB values are zero.
        """
        track = cls(times, values, "step", extrapolation=extrapolation)
        shape = track._keys.values.shape
        incoming = as_finite_array("incoming", incoming)
        outgoing = as_finite_array("outgoing", outgoing)
        for name, arr in (("incoming", incoming), ("outgoing", outgoing)):
            if arr.shape != shape:
                raise ValueError(
                    f"`{name}` must have the shape of `values` {shape}; got {arr.shape}"
                )
        track.interpolation = "hermite"
        track._incoming, track._outgoing = incoming, outgoing
        track._coefficients = track._segment_coefficients()
        return track

    # -- public read-only views -------------------------------------------------------
    @property
    def keys(self) -> Keys:
        """The keys as given (copies): times, values, tension, continuity, bias."""
        return Keys(*(np.array(a) for a in self._keys))

    @property
    def tangents(self) -> tuple[np.ndarray, np.ndarray]:
        """(incoming, outgoing) df/dt at each key, shape like the values."""
        return self._incoming.copy(), self._outgoing.copy()

    @property
    def dim(self) -> int | None:
        """Number of components d, or None for a scalar track."""
        return None if self._keys.values.ndim == 1 else self._keys.values.shape[1]

    def __repr__(self) -> str:
        n = self._keys.times.shape[0]
        return (
            f"Track({n} keys on [{self.start:g}, {self.end:g}] s, "
            f"interpolation={self.interpolation!r}, extrapolation={self.extrapolation!r})"
        )

    # -- evaluation -----------------------------------------------------------------
    def _segment_coefficients(self) -> np.ndarray:
        """Coefficients per segment in time units, shape (4, n-1[, d]):
        f(t) = a0 + a1 d + a2 d^2 + a3 d^3 with d = t - t_k on segment [t_k, t_{k+1}]."""
        times, values = self._keys.times, self._keys.values
        h = _column(np.diff(times), values)
        p0, p1 = values[:-1], values[1:]
        zeros = np.zeros_like(p0)
        if self.interpolation == "step":
            return np.stack([p0, zeros, zeros, zeros])
        with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
            jump = p1 - p0
            if self.interpolation == "linear":  # f stays between the two key values
                out = np.stack([p0, jump / h, zeros, zeros])
                unit = [jump]  # what a_i h^i must give back: the coefficients per unit of d/h
            else:
                m0, m1 = self._outgoing[:-1], self._incoming[1:]  # cubic Hermite in power form
                chord = jump / h
                a2 = (3 * chord - 2 * m0 - m1) / h
                a3 = (m0 + m1 - 2 * chord) / h / h  # not h**2, which overflows for h > 1e154
                out = np.stack([p0, m0, a2, a3])
                unit = [m0 * h, 3 * jump - (2 * m0 + m1) * h, (m0 + m1) * h - 2 * jump]
            # The power form is exact when each a_i h^i gives back its coefficient per unit
            # of d/h, b_i (a_i underflows when keys are very far apart), and safe when the
            # bound sum |b_i| >= |f| on the segment is finite (very close keys overflow it).
            bound = np.abs(p0) + sum(np.abs(b) for b in unit)
            if self.interpolation == "linear":
                bound = np.abs(p0)
            scale = np.maximum(np.abs(p0), np.abs(p1))
            lost = np.zeros(scale.shape, dtype=bool)
            for i, (a, b) in enumerate(zip(out[1:], unit, strict=False), start=1):
                scale = np.maximum(scale, np.abs(b))
                back = a
                for _ in range(i):
                    back = back * h
                lost |= np.abs(back - b) > 1e-9 * scale
        bad = ~(np.isfinite(out).all(axis=0) & np.isfinite(bound)) | lost
        _check_finite_curve(times, bad.reshape(bad.shape[0], -1).any(axis=1))
        return out

    def _segment_index(self, local: np.ndarray) -> np.ndarray:
        """Index k of the segment [t_k, t_{k+1}) holding each time in the keyed span, in [0, n-2]."""
        return self._lookup(local)

    def _locate(self, t: npt.ArrayLike):
        """Validate ``t``; return it (m,), the time mapped into the keyed span, the
        segment index and the offset d = t - t_k into the segment."""
        t = _as_times(t)
        if t.ndim > 1:
            raise ValueError(f"`t` must be a scalar or have shape (m,); got shape {t.shape}")
        scalar = t.ndim == 0
        t = np.atleast_1d(t)
        low, high = (t.min(), t.max()) if t.size else (self.start, self.start)
        if not (np.isfinite(low) and np.isfinite(high)):
            as_finite_array("t", t)  # raises with the index of the first bad sample
        t0, t1 = self._keys.times[0], self._keys.times[-1]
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
        index = self._segment_index(local)
        offset = local - np.take(self._keys.times, index)
        if self._keys.values.ndim == 2:
            offset = offset[:, None]
        return t, local, index, offset, scalar

    def __call__(self, t: npt.ArrayLike) -> np.ndarray:
        """Value at time(s) ``t``: scalar -> shape () or (d,); (m,) -> (m,) or (m, d)."""
        times = _as_times(t)
        if times.ndim != 1 or times.shape[0] <= _BLOCK:
            return self._value(times)
        if not (np.isfinite(times.min()) and np.isfinite(times.max())):
            as_finite_array("t", times)  # raises with the index of the first bad sample
        out = np.empty(times.shape + self._keys.values.shape[1:])
        for start in range(0, times.shape[0], _BLOCK):
            out[start : start + _BLOCK] = self._value(times[start : start + _BLOCK])
        return out

    def _value(self, t: npt.ArrayLike) -> np.ndarray:
        """:meth:`__call__` in one pass over ``t``."""
        t, local, index, d, scalar = self._locate(t)
        a0, a1, a2, a3 = self._coefficients
        f = np.take(a3, index, axis=0)  # Horner's rule, in place
        f *= d
        f += np.take(a2, index, axis=0)
        f *= d
        f += np.take(a1, index, axis=0)
        f *= d
        f += np.take(a0, index, axis=0)
        if self.interpolation == "step":
            f = np.where(_column(local >= self.end, f), self._keys.values[-1], f)
        if self.extrapolation == "linear":
            with np.errstate(over="ignore", invalid="ignore"):
                f = f + self._linear_extension(t)
            if not np.isfinite(f).all():
                k = int(np.argwhere(~np.isfinite(f))[0][0])
                raise ValueError(
                    f"`t` = {t[k]:g} is too far outside the keys: the linear "
                    "extrapolation overflows the floating-point range"
                )
        return f[0] if scalar else f

    def derivative(self, t: npt.ArrayLike) -> np.ndarray:
        """df/dt at time(s) ``t`` (per second), shaped like :meth:`__call__`.

        At a key the value from the right (the outgoing tangent) is returned, except at
        the last key. Clamped extrapolation has zero derivative outside the keys.
        """
        t, local, index, d, scalar = self._locate(t)
        a1, a2, a3 = (np.take(c, index, axis=0) for c in self._coefficients[1:])
        df = (3 * a3 * d + 2 * a2) * d + a1
        outside = (t < self.start) | (t > self.end)
        if self.extrapolation == "clamp":
            df = np.where(_column(outside, df), 0.0, df)
        elif self.extrapolation == "linear":
            before = _column(t < self.start, df)
            after = _column(t > self.end, df)
            df = np.where(before, self._outgoing[0], np.where(after, self._incoming[-1], df))
        return df[0] if scalar else df

    def _linear_extension(self, t: np.ndarray) -> np.ndarray:
        """Offset added to the clamped value so the curve continues along its end tangents."""
        values = self._keys.values
        before = np.minimum(t - self.start, 0.0)
        after = np.maximum(t - self.end, 0.0)
        if values.ndim == 2:
            before, after = before[:, None], after[:, None]
        return before * self._outgoing[0] + after * self._incoming[-1]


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


def _column(arr: np.ndarray, like: np.ndarray) -> np.ndarray:
    """Give a per-key or per-sample array a trailing axis when ``like`` is (n, d)."""
    return arr[:, None] if like.ndim == 2 else arr
