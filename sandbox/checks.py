"""Input checks shared by every public entry point of the core.

Each check raises ``ValueError`` with a message that names the parameter, says
what was expected and shows what was received, in the style of scipy:
"`times` must be strictly increasing; got 0.0, 0.5, 0.5 at index 2".
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

__all__ = [
    "as_finite_array",
    "check_broadcast",
    "check_choice",
    "check_flag",
    "check_in_range",
    "check_int",
    "check_positive",
    "check_rng",
    "check_strictly_increasing",
    "per_key",
    "preview",
]


def preview(values: npt.ArrayLike, limit: int = 6) -> str:
    """Short printable form of an array for error messages."""
    flat = np.asarray(values).ravel()
    shown = ", ".join(
        format(v, "g") if np.isscalar(v) and np.isreal(v) else str(v) for v in flat[:limit]
    )
    return shown + (", ..." if flat.size > limit else "")


def as_finite_array(
    name: str,
    values: npt.ArrayLike,
    ndim: int | Sequence[int] | None = None,
    last_axis: int | None = None,
) -> np.ndarray:
    """Return ``values`` as a float array, refusing NaN, infinity and wrong shapes.

    Parameters
    ----------
    name : str
        Parameter name used in the message.
    values : array-like
        The input.
    ndim : int or sequence of int, optional
        Accepted numbers of dimensions.
    last_axis : int, optional
        Required length of the last axis (for example 3 for points, 4 for quaternions).
    """
    if isinstance(values, (str, bytes)):
        raise ValueError(f"`{name}` must be numeric; got {values!r}")
    try:
        raw = np.asarray(values) if not isinstance(values, np.ndarray) else values
    except ValueError as exc:  # ragged nested lists
        raise ValueError(
            f"`{name}` must be a rectangular array of numbers; got {values!r}"[:300]
        ) from exc
    if np.iscomplexobj(raw):
        raise ValueError(
            f"`{name}` must be real; got complex values such as {preview(raw[np.iscomplex(raw)])}"
            if raw.ndim
            else f"`{name}` must be real; got {values!r}"
        )
    if raw.dtype.kind in "USO" and any(isinstance(v, (str, bytes)) for v in raw.ravel()[:1000]):
        raise ValueError(f"`{name}` must be numeric; got text: {preview(raw)}")
    try:
        arr = np.array(raw, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"`{name}` must be numeric; got {values!r}") from exc
    if ndim is not None:
        allowed = (ndim,) if isinstance(ndim, int) else tuple(ndim)
        if arr.ndim not in allowed:
            want = " or ".join(str(a) for a in allowed)
            raise ValueError(f"`{name}` must have {want} dimension(s); got shape {arr.shape}")
    if last_axis is not None and (arr.ndim == 0 or arr.shape[-1] != last_axis):
        raise ValueError(f"`{name}` must have shape (..., {last_axis}); got shape {arr.shape}")
    bad = ~np.isfinite(arr)
    if bad.any():
        if arr.ndim == 0:
            raise ValueError(f"`{name}` must be finite; got {arr}")
        index = np.argwhere(bad)[0]
        where = int(index[0]) if index.size == 1 else tuple(int(i) for i in index)
        raise ValueError(f"`{name}` must be finite; got {arr[tuple(index)]} at index {where}")
    return arr


def check_strictly_increasing(name: str, values: np.ndarray) -> None:
    """Raise unless a 1-D array is strictly increasing."""
    steps = np.diff(values)
    bad = np.flatnonzero(steps <= 0)
    if bad.size:
        i = int(bad[0]) + 1
        lo = max(i - 2, 0)
        raise ValueError(
            f"`{name}` must be strictly increasing; got {preview(values[lo : i + 1])} at index {i}"
        )


def check_choice(name: str, value: str, choices: Sequence[str]) -> str:
    """Raise unless ``value`` is one of ``choices``; return it."""
    try:
        hash(value)  # arrays and lists are not hashable: refused, not compared element-wise
        known = value in choices and not isinstance(value, (bool, np.bool_))
    except TypeError:
        known = False
    if not known:
        options = ", ".join(repr(c) for c in choices)
        raise ValueError(f"`{name}` must be one of {options}; got {value!r}")
    return value


def check_in_range(name: str, values: npt.ArrayLike, low: float, high: float) -> np.ndarray:
    """Raise unless every value lies in the closed interval [low, high]; return the array."""
    arr = as_finite_array(name, values)
    bad = np.flatnonzero((arr < low) | (arr > high))
    if bad.size:
        i = int(bad[0])
        shown = arr.ravel()[i]
        where = f" at index {i}" if arr.ndim else ""
        raise ValueError(f"`{name}` must lie in [{low:g}, {high:g}]; got {shown:g}{where}")
    return arr


def check_positive(name: str, value: float, strict: bool = True) -> float:
    """Raise unless a real scalar is positive (or non-negative when ``strict`` is False)."""
    if isinstance(value, (bool, np.bool_, str, bytes, complex, np.complexfloating)):
        raise ValueError(f"`{name}` must be a real number; got {value!r}")
    try:
        number = float(value)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"`{name}` must be a number; got {value!r}") from exc
    if not np.isfinite(number) or number < 0 or (strict and number == 0):
        want = "positive" if strict else "non-negative"
        raise ValueError(f"`{name}` must be a finite {want} number; got {value!r}")
    return number


def per_key(name: str, value: npt.ArrayLike, n: int) -> np.ndarray:
    """Broadcast a scalar or one-value-per-key parameter to shape (n,)."""
    arr = as_finite_array(name, value, ndim=(0, 1))
    if arr.ndim == 0:
        return np.full(n, float(arr))
    if arr.shape[0] != n:
        raise ValueError(
            f"`{name}` must be a scalar or have one value per key ({n}); got {arr.shape[0]} values"
        )
    return arr


def check_int(
    name: str,
    value: object,
    low: int | None = None,
    high: int | None = None,
    hint: str = "",
) -> int:
    """Raise unless ``value`` is an integer (not a bool, not a float) in [low, high]; return it.

    ``high`` is a resource limit: the message says what the limit is, and ``hint`` how to
    raise it (for example ``"; pass max_frames= to allow more"``).
    """
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        want = "an integer" if low is None else f"an integer >= {low}"
        raise ValueError(f"`{name}` must be {want}; got {value!r}")
    number = int(value)
    if low is not None and number < low:
        raise ValueError(f"`{name}` must be an integer >= {low}; got {number}")
    if high is not None and number > high:
        raise ValueError(f"`{name}` = {number:,} exceeds the limit {high:,}{hint}")
    return number


def check_rng(name: str, rng: object) -> np.random.Generator:
    """Return a Generator from ``rng`` (a Generator or a non-negative integer seed), or raise."""
    if isinstance(rng, np.random.Generator):
        return rng
    if isinstance(rng, (int, np.integer)) and not isinstance(rng, (bool, np.bool_)) and rng >= 0:
        return np.random.default_rng(int(rng))
    raise ValueError(
        f"`{name}` must be a numpy Generator or a non-negative integer seed, for example "
        f"np.random.default_rng(0); got {rng!r}"
    )


def check_flag(name: str, value: object) -> bool:
    """Raise unless ``value`` is True or False (a string such as "no" is truthy); return it."""
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    raise ValueError(f"`{name}` must be True or False; got {value!r}")


def check_broadcast(**shapes: tuple[int, ...]) -> tuple[int, ...]:
    """Broadcast batch shapes given by parameter name; name the parameters when they do not fit."""
    try:
        return np.broadcast_shapes(*shapes.values())
    except ValueError:
        listed = ", ".join(f"`{k}` {v}" for k, v in shapes.items())
        raise ValueError(f"the batch shapes must broadcast together; got {listed}") from None
