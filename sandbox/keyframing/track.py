"""Keyframe tracks: curves through keys (t_k, f_k), with step, linear, Catmull-Rom and
Kochanek-Bartels (TCB) interpolation.

A key fixes the value of one animated parameter at one moment. Between keys a track
fills in the value with a piecewise cubic Hermite curve whose tangents come from the
neighbouring keys (see §17.2 of *Fundamentals of Computer Graphics*), with straight lines or
with steps. A :class:`Track` is a :class:`~sandbox.keyframing.keyed_curve.KeyedCurve`: the
key times, span, segment lookup and extrapolation are shared with every keyed curve; the
interpolants here are what a track adds.

Conventions: times ``t`` in seconds, strictly increasing; values of shape (n,) for a
scalar parameter or (n, d) for a vector parameter (a position key is (n, 3)); tangents
are derivatives with respect to time (value per second).

Taught in: chapters/02_keyframing.ipynb
"""

from __future__ import annotations

from typing import NamedTuple, cast

import numpy as np
import numpy.typing as npt

from ..checks import as_finite_array, check_choice, check_in_range, per_key
from .keyed_curve import Interpolant, KeyedCurve, SegmentTimes, check_key_times

__all__ = [
    "END_CONDITIONS",
    "TRACK_EXTRAPOLATIONS",
    "TRACK_INTERPOLATIONS",
    "Keys",
    "Track",
    "check_keys",
    "hermite_segment",
    "printed_tcb_tangents",
    "tcb_tangents",
]

TRACK_INTERPOLATIONS = ("step", "linear", "catmull-rom", "tcb")
"""How a :class:`Track` fills the segments between its keys."""
TRACK_EXTRAPOLATIONS = ("clamp", "linear", "cycle")
"""What a :class:`Track` does outside its keys."""
END_CONDITIONS = ("natural", "chord", "zero", "cyclic")
"""End conditions of the tangents of :func:`tcb_tangents` (and of cubic Tracks)."""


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
    values = as_finite_array("values", values, ndim=(1, 2))
    times = check_key_times(times, values.shape[0])
    with np.errstate(over="ignore", invalid="ignore"):
        jumps = np.diff(values, axis=0)
    if not np.isfinite(jumps).all():
        k = int(np.argwhere(~np.isfinite(jumps))[0][0])
        raise ValueError(
            f"`values` of neighbouring keys must differ by a finite amount; the "
            f"difference between keys {k} and {k + 1} overflows"
        )
    return times, values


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
    check_choice("ends", ends, END_CONDITIONS)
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


class Track(KeyedCurve):
    """A keyframed parameter: a curve through keys, evaluated at any time.

    Between keys the curve is a cubic Hermite segment using the tangents of
    :func:`tcb_tangents` ("tcb"; "catmull-rom" is the case t = c = b = 0), a straight
    line ("linear"), or the previous key's value ("step"). The times, span, segment lookup
    and extrapolation are those of every :class:`~sandbox.keyframing.keyed_curve.KeyedCurve`;
    a Track only chooses how to fill the segments.

    Parameters
    ----------
    times : array-like, shape (n,)
        Key times in seconds, strictly increasing, n >= 2.
    values : array-like, shape (n,) or (n, d)
        Key values; (n, 3) for a position key.
    interpolation : {"step", "linear", "catmull-rom", "tcb"}
        One of :data:`TRACK_INTERPOLATIONS`.
    tension, continuity, bias : float or array-like, shape (n,)
        TCB parameters in [-1, 1]; only used by "tcb".
    extrapolation : {"clamp", "linear", "cycle"}
        Outside [t_0, t_{n-1}]: hold the end values, continue along the end tangents,
        or repeat the keyed interval (:data:`TRACK_EXTRAPOLATIONS`).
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

    interpolation: str
    ends: str | None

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
        interpolation = check_choice("interpolation", interpolation, TRACK_INTERPOLATIONS)
        extrapolation = check_choice("extrapolation", extrapolation, TRACK_EXTRAPOLATIONS)
        ends = check_choice("ends", ends, END_CONDITIONS)
        tcb = _tcb_parameters(times.shape[0], tension, continuity, bias)
        interpolant: _TrackInterpolant
        if interpolation == "step":
            interpolant = _StepInterpolant(times, values)
        elif interpolation == "linear":
            interpolant = _LinearInterpolant(times, values)
        else:
            tension, continuity, bias = tcb if interpolation == "tcb" else (0.0, 0.0, 0.0)
            incoming, outgoing = _tcb_core(times, values, tension, continuity, bias, ends)
            interpolant = _HermiteInterpolant(times, values, incoming, outgoing)
        self._setup(Keys(times, values, *tcb), interpolation, ends, interpolant, extrapolation)

    @classmethod
    def from_tangents(
        cls,
        times: npt.ArrayLike,
        values: npt.ArrayLike,
        incoming: npt.ArrayLike,
        outgoing: npt.ArrayLike,
        extrapolation: str = "clamp",
    ) -> Track:
        """A cubic Hermite track with tangents set by hand (df/dt per key, shape like ``values``).

        Animation systems let an animator edit the computed tangents directly; this is
        that curve. Its ``interpolation`` is "hermite", its ``ends`` None (the end tangents
        are given) and its TCB values are zero.

        Examples
        --------
        >>> track = Track.from_tangents([0.0, 1.0], [0.0, 1.0], [0.0, 0.0], [0.0, 0.0])
        >>> float(track(0.5)), track.interpolation
        (0.5, 'hermite')
        """
        times, values = check_keys(times, values)
        extrapolation = check_choice("extrapolation", extrapolation, TRACK_EXTRAPOLATIONS)
        tangents = []
        for name, given in (("incoming", incoming), ("outgoing", outgoing)):
            arr = as_finite_array(name, given)
            if arr.shape != values.shape:
                raise ValueError(
                    f"`{name}` must have the shape of `values` {values.shape}; got {arr.shape}"
                )
            tangents.append(arr)
        interpolant = _HermiteInterpolant(times, values, *tangents)
        zero = np.zeros(times.shape[0])
        keys = Keys(times, values, zero, zero.copy(), zero.copy())
        track = cls.__new__(cls)
        track._setup(keys, "hermite", None, interpolant, extrapolation)
        return track

    def _setup(
        self,
        keys: Keys,
        interpolation: str,
        ends: str | None,
        interpolant: _TrackInterpolant,
        extrapolation: str,
    ) -> None:
        """What every way of building a Track ends with: checked keys and their interpolant."""
        self._keys = keys
        self.interpolation = interpolation
        self.ends = ends
        super().__init__(keys.times, interpolant, extrapolation)

    # -- public read-only views -------------------------------------------------------
    @property
    def keys(self) -> Keys:
        """The keys as given (copies): times, values, tension, continuity, bias."""
        return Keys(*(np.array(a) for a in self._keys))

    @property
    def tangents(self) -> tuple[np.ndarray, np.ndarray]:
        """(incoming, outgoing) df/dt at each key, shape like the values."""
        interpolant = cast(_TrackInterpolant, self._interpolant)
        return interpolant.incoming.copy(), interpolant.outgoing.copy()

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


# -- the interpolants: what a Track does between two keys -------------------------------------
class _TrackInterpolant(Interpolant):
    """A piecewise polynomial through the keys with its tangents at each key (per second)."""

    def __init__(
        self, times: np.ndarray, values: np.ndarray, incoming: np.ndarray, outgoing: np.ndarray
    ) -> None:
        self.times, self.values = times, values
        self.incoming, self.outgoing = incoming, outgoing
        width = 1 if values.ndim == 1 else values.shape[1]
        # index, offset and the lookup's temporaries, the value and one gathered coefficient
        self.row_bytes = 8 * (5 + 2 * width)

    def end_slopes(self) -> tuple[np.ndarray, np.ndarray]:
        return self.outgoing[0], self.incoming[-1]

    def _offset(self, at: SegmentTimes) -> np.ndarray:
        """d = t - t_k, with a trailing axis for a vector track."""
        return at.offset[:, None] if self.values.ndim == 2 else at.offset


class _StepInterpolant(_TrackInterpolant):
    """Hold each key's value until the next key (the last key's value from the last key on)."""

    def __init__(self, times: np.ndarray, values: np.ndarray) -> None:
        super().__init__(times, values, np.zeros_like(values), np.zeros_like(values))

    def value(self, at: SegmentTimes) -> np.ndarray:
        return np.take(self.values, at.segment + (at.local >= self.times[-1]), axis=0)

    def derivative(self, at: SegmentTimes) -> np.ndarray:
        return np.zeros(at.segment.shape + self.values.shape[1:])


class _LinearInterpolant(_TrackInterpolant):
    """Straight lines between the keys: f = f_k + d (f_{k+1} - f_k) / (t_{k+1} - t_k)."""

    def __init__(self, times: np.ndarray, values: np.ndarray) -> None:
        n = times.shape[0]
        h = _column(np.diff(times), values)
        with np.errstate(over="ignore", invalid="ignore"):
            jump = np.diff(values, axis=0)
            slopes = jump / h
        _check_finite_curve(times, ~np.isfinite(slopes.reshape(n - 1, -1)).all(axis=1))
        # f stays between the two key values; slope * h must give the jump back (a slope
        # underflows when keys are very far apart for their values)
        scale = np.maximum(np.maximum(np.abs(values[:-1]), np.abs(values[1:])), np.abs(jump))
        with np.errstate(over="ignore", invalid="ignore"):
            lost = np.abs(slopes * h - jump) > 1e-9 * scale
        _check_finite_curve(times, lost.reshape(n - 1, -1).any(axis=1))
        incoming = np.concatenate([slopes[:1], slopes])
        outgoing = np.concatenate([slopes, slopes[-1:]])
        super().__init__(times, values, incoming, outgoing)
        self.slopes = slopes

    def value(self, at: SegmentTimes) -> np.ndarray:
        f = np.take(self.slopes, at.segment, axis=0)
        f *= self._offset(at)
        f += np.take(self.values, at.segment, axis=0)
        return f

    def derivative(self, at: SegmentTimes) -> np.ndarray:
        return np.take(self.slopes, at.segment, axis=0)


class _HermiteInterpolant(_TrackInterpolant):
    """Cubic Hermite segments from the key tangents, kept in power form in time units:
    f(t) = a0 + a1 d + a2 d^2 + a3 d^3 with d = t - t_k on [t_k, t_{k+1}], by Horner's rule."""

    def __init__(
        self, times: np.ndarray, values: np.ndarray, incoming: np.ndarray, outgoing: np.ndarray
    ) -> None:
        super().__init__(times, values, incoming, outgoing)
        self.coefficients = _hermite_coefficients(times, values, incoming, outgoing)

    def value(self, at: SegmentTimes) -> np.ndarray:
        d, index = self._offset(at), at.segment
        a0, a1, a2, a3 = self.coefficients
        f = np.take(a3, index, axis=0)  # Horner's rule, in place
        f *= d
        f += np.take(a2, index, axis=0)
        f *= d
        f += np.take(a1, index, axis=0)
        f *= d
        f += np.take(a0, index, axis=0)
        return f

    def derivative(self, at: SegmentTimes) -> np.ndarray:
        d = self._offset(at)
        a1, a2, a3 = (np.take(c, at.segment, axis=0) for c in self.coefficients[1:])
        return (3 * a3 * d + 2 * a2) * d + a1


def _hermite_coefficients(
    times: np.ndarray, values: np.ndarray, incoming: np.ndarray, outgoing: np.ndarray
) -> np.ndarray:
    """Power-form coefficients (a0, a1, a2, a3) of each Hermite segment, shape (4, n-1[, d]),
    refused when floating point cannot represent them (see :func:`_check_power_form`)."""
    h = _column(np.diff(times), values)
    p0, p1 = values[:-1], values[1:]
    m0, m1 = outgoing[:-1], incoming[1:]
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        jump = p1 - p0
        chord = jump / h
        a2 = (3 * chord - 2 * m0 - m1) / h
        a3 = (m0 + m1 - 2 * chord) / h / h  # not h**2, which overflows for h > 1e154
        # what a_i h^i must give back: the coefficients per unit of the fraction d / h
        unit = [m0 * h, 3 * jump - (2 * m0 + m1) * h, (m0 + m1) * h - 2 * jump]
    coefficients = np.stack([p0, m0, a2, a3])
    _check_power_form(times, h, coefficients, unit, p1)
    return coefficients


def _check_power_form(
    times: np.ndarray,
    h: np.ndarray,
    coefficients: np.ndarray,
    unit: list[np.ndarray],
    p1: np.ndarray,
) -> None:
    """Refuse power-form coefficients that lose the curve.

    The power form is exact when each a_i h^i gives back its coefficient per unit of d/h,
    b_i (a_i underflows when keys are very far apart), and safe when the bound
    sum |b_i| >= |f| on the segment is finite (very close keys overflow it).
    """
    p0 = coefficients[0]
    with np.errstate(over="ignore", invalid="ignore"):
        bound = np.abs(p0) + sum(np.abs(b) for b in unit)
        scale = np.maximum(np.abs(p0), np.abs(p1))
        lost = np.zeros(scale.shape, dtype=bool)
        for i, (a, b) in enumerate(zip(coefficients[1:], unit, strict=True), start=1):
            scale = np.maximum(scale, np.abs(b))
            back = a
            for _ in range(i):
                back = back * h
            lost |= np.abs(back - b) > 1e-9 * scale
    bad = ~(np.isfinite(coefficients).all(axis=0) & np.isfinite(bound)) | lost
    _check_finite_curve(times, bad.reshape(bad.shape[0], -1).any(axis=1))


def _column(arr: np.ndarray, like: np.ndarray) -> np.ndarray:
    """Give a per-key or per-sample array a trailing axis when ``like`` is (n, d)."""
    return arr[:, None] if like.ndim == 2 else arr
