"""Cleaning reconstructed markers: consistent labels, filled gaps, filtered noise.

Raw optical capture is a cloud of points per frame: labels that swap, markers missing for a
few frames behind the body, and jitter from the pixel noise (§17.4.2). Three steps make it
usable:

- *relabelling*: each track predicts where its marker goes next (constant velocity,
  :math:`\\hat x_f = 2 x_{f-1} - x_{f-2}`) and the frame's points are matched to the
  predictions by the assignment of least total distance (the Hungarian method, Kuhn 1955,
  through ``scipy.optimize.linear_sum_assignment``), gated by a largest jump;
- *gap filling*: a missing stretch is filled by chapter 02's Catmull-Rom
  :class:`~sandbox.keyframing.Track` through the marker's valid samples;
- *filtering*: a Butterworth low-pass filter (``scipy.signal``), run forwards and backwards
  for zero phase (offline cleanup) or forwards only (causal, as live capture must, at the
  price of a lag about the filter's group delay).

Conventions: points (F, M, 3) for F frames of M markers with a boolean ``valid`` (F, M)
beside them; a missing point may hold anything (NaN included) on input and is 0 on output,
never NaN; times in seconds, frequencies in Hz.

Taught in: chapters/09_motion_capture.ipynb
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import numpy.typing as npt
import scipy.optimize
import scipy.signal

from ..checks import (
    as_finite_array,
    check_flag,
    check_int,
    check_positive,
    check_strictly_increasing,
)
from ..keyframing import Track

__all__ = [
    "FilterEffect",
    "Markers",
    "Relabelled",
    "filter_effect",
    "fill_gaps",
    "relabel",
    "smooth",
]


class Markers(NamedTuple):
    """Marker points (F, M, 3), 0 where not ``valid``, and the mask ``valid`` (F, M)."""

    points: np.ndarray
    valid: np.ndarray


class Relabelled(NamedTuple):
    """Points in consistent tracks.

    Attributes
    ----------
    points : ndarray, shape (F, M, 3)
        Track k's point at each frame; 0 where not valid.
    valid : ndarray of bool, shape (F, M)
    source : ndarray of int, shape (F, M)
        The input slot each track took at each frame, -1 where the track has no point.
    """

    points: np.ndarray
    valid: np.ndarray
    source: np.ndarray


def _check_markers(points: npt.ArrayLike, valid: npt.ArrayLike) -> Markers:
    mask = np.asarray(valid)
    raw = np.asarray(points, dtype=float) if not isinstance(points, np.ndarray) else points
    if raw.ndim != 3 or raw.shape[2] != 3 or 0 in raw.shape:
        raise ValueError(f"`points` must have shape (F, M, 3), F, M >= 1; got {raw.shape}")
    if mask.dtype != bool or mask.shape != raw.shape[:2]:
        raise ValueError(
            f"`valid` must be booleans of shape {raw.shape[:2]}; got {mask.dtype} {mask.shape}"
        )
    p = as_finite_array("points where valid", np.where(mask[..., None], raw, 0.0))
    return Markers(p, mask.copy())


def relabel(points: npt.ArrayLike, valid: npt.ArrayLike, max_jump: float) -> Relabelled:
    """Give each marker one slot across frames: predict with constant velocity and match.

    Track k starts as slot k of the first frame. At each later frame every track that has
    been seen predicts its point, :math:`\\hat x = x_{last} + (f - f_{last}) v` with v the
    velocity of its last two consecutive sightings (0 if none), and the frame's valid
    points are assigned to the predictions by least total distance; a pair farther apart
    than ``max_jump`` is not matched. A point no prediction claims takes a track with no
    match in the frame (one never seen first, then the nearest last position): the tracker
    re-acquires a lost marker rather than drop data.

    Parameters
    ----------
    points : array-like, shape (F, M, 3)
        Points per frame in any order; anything (NaN included) where not ``valid``.
    valid : array-like of bool, shape (F, M)
    max_jump : float
        Largest distance between a prediction and the point matched to it (> 0, length).

    Returns
    -------
    Relabelled
        ``points``, ``valid`` and ``source`` (F, M) in track order.

    Raises
    ------
    ValueError
        Shapes, NaN in a valid point, ``max_jump`` <= 0.

    Examples
    --------
    >>> x = np.array([[[0.0, 0, 0], [1, 0, 0]], [[1.1, 0, 0], [0.1, 0, 0]]])
    >>> relabel(x, np.ones((2, 2), bool), max_jump=0.5).source.tolist()
    [[0, 1], [1, 0]]

    Taught in: chapters/09_motion_capture.ipynb
    """
    p, mask = _check_markers(points, valid)
    gate = check_positive("max_jump", max_jump)
    F, M, _ = p.shape
    source = np.full((F, M), -1)
    source[0, mask[0]] = np.flatnonzero(mask[0])
    last = p[0].copy()  # last position of each track
    last_frame = np.where(mask[0], 0, -1)
    velocity = np.zeros((M, 3))
    for f in range(1, F):
        slots = np.flatnonzero(mask[f])
        seen = np.flatnonzero(last_frame >= 0)
        taken = np.zeros(M, dtype=bool)
        claimed = np.zeros(slots.size, dtype=bool)
        if seen.size and slots.size:
            guess = last[seen] + (f - last_frame[seen])[:, None] * velocity[seen]
            cost = np.linalg.norm(guess[:, None] - p[f, slots][None], axis=-1)
            rows, cols = scipy.optimize.linear_sum_assignment(np.minimum(cost, 2 * gate))
            ok = cost[rows, cols] <= gate
            source[f, seen[rows[ok]]] = slots[cols[ok]]
            taken[seen[rows[ok]]] = True
            claimed[cols[ok]] = True
        rest = slots[~claimed]
        if rest.size:
            free = np.flatnonzero(~taken)
            cost = np.where(
                (last_frame[free] < 0)[:, None],
                0.0,
                1.0 + np.linalg.norm(last[free][:, None] - p[f, rest][None], axis=-1),
            )
            rows, cols = scipy.optimize.linear_sum_assignment(cost)
            source[f, free[rows]] = rest[cols]
        now = np.flatnonzero(source[f] >= 0)
        step = (last_frame[now] == f - 1)[:, None]
        new = p[f, source[f, now]]
        velocity[now] = np.where(step, new - last[now], 0.0)
        last[now] = new
        last_frame[now] = f
    found = source >= 0
    picked = np.take_along_axis(p, np.maximum(source, 0)[:, :, None], axis=1)
    return Relabelled(np.where(found[..., None], picked, 0.0), found, source)


def _gaps(seen: np.ndarray) -> list[tuple[int, int]]:
    """Runs [start, stop) of False in a 1-D mask that have True on both sides."""
    change = np.diff(seen.astype(int))
    starts = np.flatnonzero(change == -1) + 1
    stops = np.flatnonzero(change == 1) + 1
    if seen.size == 0 or not seen.any():
        return []
    stops = stops[stops > starts[0]] if starts.size else stops
    return [(int(a), int(b)) for a, b in zip(starts, stops, strict=False)]


def fill_gaps(
    points: npt.ArrayLike, valid: npt.ArrayLike, times: npt.ArrayLike, max_gap: int
) -> Markers:
    """Fill short runs of missing frames with a Catmull-Rom curve through the valid samples.

    For each marker, a chapter 02 :class:`~sandbox.keyframing.Track` (Catmull-Rom, keys at
    the marker's valid frames) is evaluated at the frames of every gap of at most
    ``max_gap`` consecutive missing frames that has valid samples on both sides. Longer
    gaps, and missing frames before the first or after the last sample, stay missing (a
    curve would only guess there). Valid samples are returned unchanged.

    Parameters
    ----------
    points : array-like, shape (F, M, 3)
        Anything (NaN included) where not ``valid``.
    valid : array-like of bool, shape (F, M)
    times : array-like, shape (F,)
        Frame times (s), strictly increasing.
    max_gap : int
        Most consecutive missing frames that are filled (>= 1).

    Returns
    -------
    Markers
        The filled points (0 where still missing) and the new mask.

    Raises
    ------
    ValueError
        Shapes, NaN in a valid point or a time, times not increasing, ``max_gap`` < 1.

    Examples
    --------
    >>> x = np.array([[[0.0, 0, 0]], [[9, 9, 9]], [[2, 0, 0]]])
    >>> filled = fill_gaps(x, np.array([[True], [False], [True]]), [0.0, 1.0, 2.0], max_gap=1)
    >>> filled.points[1].tolist(), filled.valid[:, 0].tolist()
    ([[1.0, 0.0, 0.0]], [True, True, True])

    Taught in: chapters/09_motion_capture.ipynb
    """
    p, mask = _check_markers(points, valid)
    F, M, _ = p.shape
    t = as_finite_array("times", times, ndim=1)
    if t.shape != (F,):
        raise ValueError(f"`times` must have shape ({F},), one per frame; got {t.shape}")
    check_strictly_increasing("times", t)
    longest = check_int("max_gap", max_gap, low=1)
    out, filled = p.copy(), mask.copy()
    for m in range(M):
        holes = [(a, b) for a, b in _gaps(mask[:, m]) if b - a <= longest]
        if not holes:
            continue
        keys = np.flatnonzero(mask[:, m])
        curve = Track(t[keys], p[keys, m], interpolation="catmull-rom")
        frames = np.concatenate([np.arange(a, b) for a, b in holes])
        out[frames, m] = curve(t[frames])
        filled[frames, m] = True
    return Markers(out, filled)


def _butterworth(cutoff_hz: float, frame_time: float, order: int) -> tuple[np.ndarray, np.ndarray]:
    dt = check_positive("frame_time", frame_time)
    fc = check_positive("cutoff_hz", cutoff_hz)
    n = check_int("order", order, low=1, high=12)
    nyquist = 0.5 / dt
    if fc >= nyquist:
        raise ValueError(
            f"`cutoff_hz` must be below the Nyquist frequency 1 / (2 frame_time) = {nyquist:g} Hz; "
            f"got {fc:g}"
        )
    b, a = scipy.signal.butter(n, fc, fs=1.0 / dt)
    return np.asarray(b), np.asarray(a)


def smooth(
    points: npt.ArrayLike,
    cutoff_hz: float,
    frame_time: float,
    order: int = 2,
    zero_phase: bool = True,
) -> np.ndarray:
    """Low-pass filter samples along time with a Butterworth filter.

    The filter of ``order`` n has the gain :math:`|H(f)|^2 = 1 / (1 + (f / f_c)^{2n})`.
    With ``zero_phase`` it runs forwards and backwards (``scipy.signal.filtfilt``): no lag,
    the gain squared, for offline cleanup. Otherwise it runs forwards only
    (``scipy.signal.lfilter``, started at rest on the first sample): what a live system can
    do, delayed by about the filter's group delay.

    Parameters
    ----------
    points : array-like, shape (F, ...)
        Samples, time on the first axis (fill the gaps first: NaN is refused).
    cutoff_hz : float
        Cutoff frequency f_c (Hz), below the Nyquist frequency 1 / (2 frame_time).
    frame_time : float
        Seconds between samples.
    order : int
        Filter order, 1 to 12.
    zero_phase : bool

    Returns
    -------
    ndarray, shape like ``points``

    Raises
    ------
    ValueError
        NaN, a cutoff at or above Nyquist, a bad order, too few frames for ``filtfilt``.

    Examples
    --------
    >>> smooth(np.ones(20), cutoff_hz=2.0, frame_time=0.01).round(12).tolist() == [1.0] * 20
    True

    Taught in: chapters/09_motion_capture.ipynb
    """
    x = as_finite_array("points", points)
    if x.ndim == 0 or x.shape[0] < 2:
        raise ValueError(f"`points` must have at least 2 frames on its first axis; got {x.shape}")
    b, a = _butterworth(cutoff_hz, frame_time, order)
    if check_flag("zero_phase", zero_phase):
        pad = 3 * max(len(a), len(b))
        if x.shape[0] <= pad:
            raise ValueError(
                f"`points` must have more than {pad} frames for a zero-phase filter of order "
                f"{order}; got {x.shape[0]}"
            )
        return np.asarray(scipy.signal.filtfilt(b, a, x, axis=0))
    zi = scipy.signal.lfilter_zi(b, a).reshape(-1, *([1] * (x.ndim - 1))) * x[0]
    return np.asarray(scipy.signal.lfilter(b, a, x, axis=0, zi=zi)[0])


class FilterEffect(NamedTuple):
    """How a filter changed a signal: its ``lag`` (s, > 0 means late) and the ``residual``
    RMS difference from the clean signal once the lag is taken out."""

    lag: float
    residual: float


def filter_effect(
    clean: npt.ArrayLike, filtered: npt.ArrayLike, frame_time: float, max_lag: float = 1.0
) -> FilterEffect:
    """Measure the lag and the residual noise of a filtered signal against the clean one.

    The lag is the shift that best aligns the two (the least mean squared difference over
    shifts of whole frames up to ``max_lag``, refined between frames by a parabola through
    the best shift and its neighbours); the residual is the RMS of
    filtered(t) - clean(t - lag) over the frames where clean(t - lag) is known. Lag against
    residual, as the cutoff changes, is
    the trade-off between a smooth and a prompt filter.

    Parameters
    ----------
    clean, filtered : array-like, shape (F,) or (F, d)
        The noise-free signal and the filtered noisy one, time on the first axis.
    frame_time : float
        Seconds between samples.
    max_lag : float
        Largest shift searched (s, > 0).

    Returns
    -------
    FilterEffect

    Examples
    --------
    >>> t = np.arange(200) * 0.01
    >>> effect = filter_effect(np.sin(t), np.sin(t - 0.05), frame_time=0.01)
    >>> round(effect.lag, 3), round(effect.residual, 4)
    (0.05, 0.0)

    Taught in: chapters/09_motion_capture.ipynb
    """
    x = as_finite_array("clean", clean, ndim=(1, 2))
    y = as_finite_array("filtered", filtered, ndim=(1, 2))
    if x.shape != y.shape:
        raise ValueError(f"`filtered` must have the shape of `clean` {x.shape}; got {y.shape}")
    x, y = x.reshape(x.shape[0], -1), y.reshape(y.shape[0], -1)
    dt = check_positive("frame_time", frame_time)
    F = x.shape[0]
    shifts = min(int(check_positive("max_lag", max_lag) / dt), F // 2)
    if shifts < 1:
        raise ValueError(f"`max_lag` must span at least one frame and `clean` 3 frames; got {F}")
    lags = np.arange(-shifts, shifts + 1)
    misfit = np.array(
        [
            np.mean((y[max(k, 0) : F + min(k, 0)] - x[max(-k, 0) : F - max(k, 0)]) ** 2)
            for k in lags.tolist()
        ]
    )
    i = int(np.clip(np.argmin(misfit), 1, len(lags) - 2))
    left, mid, right = misfit[i - 1 : i + 2]
    curve = left - 2 * mid + right
    offset = 0.5 * (left - right) / curve if curve > 0 else 0.0
    lag = (lags[i] + offset) * dt
    t = np.arange(F) * dt
    inside = (t - lag >= 0) & (t - lag <= t[-1])
    shifted = np.stack([np.interp(t[inside] - lag, t, x[:, k]) for k in range(x.shape[1])], axis=1)
    residual = float(np.sqrt(np.mean((y[inside] - shifted) ** 2)))
    return FilterEffect(float(lag), residual)
