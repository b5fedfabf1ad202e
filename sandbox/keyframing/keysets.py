"""Key sets: editing the keys of a track, and animations made of several keyed curves that
are each keyed on their own times (a position keyed every second, a colour keyed twice, an
orientation keyed as quaternions).

Edits are pure functions: they take :class:`sandbox.keyframing.track.Keys` and return new ones,
so an editor can rebuild a :class:`~sandbox.keyframing.track.Track` after every change and an
invalid edit never damages the keys a student already has.

Taught in: chapters/02_keyframing.ipynb
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import numpy.typing as npt

from ..checks import as_finite_array, check_int, check_positive, per_key
from .keyed_curve import KeyedCurve, frame_times
from .track import Keys, check_keys

__all__ = ["Animation", "delete_key", "insert_key", "move_key", "nearest_key"]

MIN_KEY_GAP = 1e-3  # seconds kept between neighbouring keys when a key is dragged


def _check_keys(keys: object) -> Keys:
    """``keys`` validated: a :class:`Keys` with valid times, values and one TCB value each."""
    if not isinstance(keys, Keys):
        raise ValueError(
            f"`keys` must be the Keys of a track (track.keys); got {type(keys).__name__}"
        )
    times, values = check_keys(keys.times, keys.values)
    n = times.shape[0]
    tcb = (
        per_key(f"keys.{name}", getattr(keys, name), n)
        for name in ("tension", "continuity", "bias")
    )
    return Keys(times, values, *tcb)


def _check_index(keys: Keys, index: int) -> int:
    n = keys.times.shape[0]
    if (
        isinstance(index, (bool, np.bool_))
        or not isinstance(index, (int, np.integer))
        or not -n <= index < n
    ):
        raise ValueError(f"`index` must be a key index in [0, {n - 1}]; got {index!r}")
    return int(index) % n


def insert_key(keys: Keys, t: float, value: npt.ArrayLike) -> Keys:
    """Add a key at time ``t`` with ``value``; TCB parameters of the new key are 0.

    Parameters
    ----------
    keys : Keys
        The current keys.
    t : float
        Time of the new key (s); must not coincide with an existing key.
    value : float or array-like, shape (d,)
        Value of the new key (use ``track(t)`` to insert a key on the curve).
    """
    keys = _check_keys(keys)
    t = float(as_finite_array("t", t, ndim=0))
    value = as_finite_array("value", value, ndim=keys.values.ndim - 1)
    if value.shape != keys.values.shape[1:]:
        raise ValueError(f"`value` must have shape {keys.values.shape[1:]}; got {value.shape}")
    if np.min(np.abs(keys.times - t)) < MIN_KEY_GAP:
        raise ValueError(f"`t` must not coincide with an existing key; got {t:g}")
    i = int(np.searchsorted(keys.times, t))
    return Keys(
        np.insert(keys.times, i, t),
        np.insert(keys.values, i, value, axis=0),
        *(np.insert(p, i, 0.0) for p in keys[2:]),
    )


def move_key(
    keys: Keys, index: int, t: float | None = None, value: npt.ArrayLike | None = None
) -> Keys:
    """Move key ``index`` to a new time and/or value.

    A new time is clamped between the neighbouring keys (keeping a small gap), so a
    drag can never reorder keys. Returns new keys; the input is not changed.
    """
    keys = _check_keys(keys)
    index = _check_index(keys, index)
    times, values = keys.times.copy(), keys.values.copy()
    if t is not None:
        t = float(as_finite_array("t", t, ndim=0))
        low = times[index - 1] + MIN_KEY_GAP if index > 0 else -np.inf
        high = times[index + 1] - MIN_KEY_GAP if index < times.shape[0] - 1 else np.inf
        times[index] = min(max(t, low), high)
    if value is not None:
        value = as_finite_array("value", value, ndim=values.ndim - 1)
        if value.shape != values.shape[1:]:
            raise ValueError(f"`value` must have shape {values.shape[1:]}; got {value.shape}")
        values[index] = value
    return Keys(times, values, *(p.copy() for p in keys[2:]))


def delete_key(keys: Keys, index: int) -> Keys:
    """Remove key ``index``; a track keeps at least two keys."""
    keys = _check_keys(keys)
    index = _check_index(keys, index)
    if keys.times.shape[0] <= 2:
        raise ValueError("a track needs at least 2 keys; cannot delete one of the last 2")
    return Keys(*(np.delete(a, index, axis=0) for a in keys))


def nearest_key(
    keys: Keys,
    t: float,
    value: float,
    t_scale: float = 1.0,
    value_scale: float = 1.0,
    component: int | None = None,
) -> tuple[int, float]:
    """Index of the key closest to the point (t, value) and its distance, with each axis
    divided by its scale (so a distance in screen units can be used).

    ``component`` picks the coordinate of a vector track (required there; None for a
    scalar track). ``t_scale`` and ``value_scale`` are positive.

    Raises ValueError for keys that are not a track's :class:`Keys`, non-finite points,
    non-positive scales, a missing or out-of-range ``component``, or scales so small that
    the distance overflows.

    Examples
    --------
    >>> from sandbox.keyframing import Track
    >>> keys = Track([0.0, 1.0, 2.0], [0.0, 1.0, 0.0]).keys
    >>> nearest_key(keys, 1.5, 1.0, value_scale=0.5)  # key 1: 0.5 s away at the same value
    (1, 0.5)
    """
    keys = _check_keys(keys)
    t = float(as_finite_array("t", t, ndim=0))
    value = float(as_finite_array("value", value, ndim=0))
    t_scale = check_positive("t_scale", t_scale)
    value_scale = check_positive("value_scale", value_scale)
    if keys.values.ndim == 1:
        if component is not None:
            raise ValueError(f"`component` must be None for a scalar track; got {component!r}")
        vals = keys.values
    else:
        d = keys.values.shape[1]
        if component is None:
            raise ValueError(
                f"`component` must pick a coordinate of this {d}-vector track, "
                f"an integer in [0, {d - 1}]; got None"
            )
        vals = keys.values[
            :, check_int("component", component, low=0, high=d - 1, hint=" (the last coordinate)")
        ]
    with np.errstate(over="ignore"):
        dist = np.hypot((keys.times - t) / t_scale, (vals - value) / value_scale)
    i = int(np.argmin(dist))
    if not np.isfinite(dist[i]):
        raise ValueError(
            f"`t_scale` = {t_scale:g} and `value_scale` = {value_scale:g} are too "
            "small: every scaled distance overflows"
        )
    return i, float(dist[i])


class Animation:
    """Several named keyed curves, each keyed on its own times, sampled together.

    Parameters
    ----------
    tracks : mapping of str to KeyedCurve
        Any keyed curves: :class:`~sandbox.keyframing.track.Track` for positions, colours
        or scales, :class:`~sandbox.rotations.quaternion_track.QuaternionTrack` for
        orientations; for example ``{"position": Track(t_p, P), "turn": QuaternionTrack(t_q, Q)}``.

    Examples
    --------
    >>> from sandbox.keyframing import Track
    >>> anim = Animation({"x": Track([0, 2], [0.0, 1.0]), "y": Track([1, 3], [5.0, 6.0])})
    >>> anim.start, anim.end
    (0.0, 3.0)
    >>> {k: float(v) for k, v in anim(2.0).items()}
    {'x': 1.0, 'y': 5.5}

    Taught in: chapters/02_keyframing.ipynb
    """

    def __init__(self, tracks: Mapping[str, KeyedCurve]) -> None:
        if not isinstance(tracks, Mapping) or not tracks:
            raise ValueError(
                "`tracks` must be a non-empty mapping of names to keyed curves (Track, "
                f"QuaternionTrack); got {tracks!r}"
            )
        for name, track in tracks.items():
            if not isinstance(track, KeyedCurve):
                raise ValueError(
                    f"`tracks[{name!r}]` must be a Track, a QuaternionTrack or another "
                    f"KeyedCurve; got {type(track).__name__}"
                )
        self.tracks = dict(tracks)

    @property
    def start(self) -> float:
        """Earliest key time over all tracks (s)."""
        return min(tr.start for tr in self.tracks.values())

    @property
    def end(self) -> float:
        """Latest key time over all tracks (s)."""
        return max(tr.end for tr in self.tracks.values())

    def key_times(self) -> dict[str, np.ndarray]:
        """The key times of every track, by name."""
        return {name: tr.key_times for name, tr in self.tracks.items()}

    def __call__(self, t: npt.ArrayLike) -> dict[str, np.ndarray]:
        """Every track evaluated at ``t``, by name."""
        return {name: tr(t) for name, tr in self.tracks.items()}

    def sample(self, fps: float = 30.0) -> tuple[np.ndarray, dict[str, np.ndarray]]:
        """Common frame times every 1/fps s over [start, end] and every track's values there."""
        times = frame_times(self.start, self.end, fps)
        return times, self(times)
