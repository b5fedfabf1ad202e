"""Checked numbers, 3-vectors and rows shared by several packages of the core.

These are the helpers the packages share (the flock and particle systems above all): checked
real numbers and 3-vectors, row norms and unit rows, one ``EPS``, the one blocking helper
the fast kernels use to bound their temporaries, and the check of recorded frames that the
simulations' clips make. They are public names of a shared module,
not part of any chapter's API (``__all__`` is empty).

Conventions: a point array ``p`` has shape (n, 3), a vector shape (3,), the last axis holds
the components x, y, z (y up); a row whose norm is at most ``EPS`` counts as zero and has
no direction.

Magnitudes: coordinates, vector components and the lengths, speeds, times and strengths of
the parameters are finite real numbers of magnitude at most ``MAX_MAGNITUDE`` (1e100), and
strictly positive ones are at least ``MIN_MAGNITUDE`` (1e-100). Inside that range the
squares, products and quotients a step forms stay finite floats; beyond it they would
overflow or underflow, so the entries refuse such input with a clear message. Booleans and
complex numbers are refused wherever a real number is expected.

Taught in: chapters/14_flocking.ipynb, chapters/15_particles.ipynb"""

from __future__ import annotations

import math
import numbers
import sys
from collections.abc import Iterator
from typing import Any

import numpy as np
import numpy.typing as npt

from .checks import as_finite_array, check_positive

__all__: list[str] = []

EPS = 1e-12
MAX_MAGNITUDE = 1e100
MIN_MAGNITUDE = 1e-100

BLOCK_BYTES = 1 << 18
"""Bytes of temporaries a blocked kernel keeps alive at once (256 KiB): small enough to stay
in a core's cache, large enough that numpy's cost per call is spread over many rows."""


def row_blocks(n_rows: int, row_bytes: int, budget: int = BLOCK_BYTES) -> Iterator[slice]:
    """Slices that cover ``range(n_rows)`` in blocks of about ``budget`` bytes of temporaries.

    A block holds ``max(1, budget // row_bytes)`` rows, so a kernel whose temporaries take
    ``row_bytes`` per row stays within ``budget`` whatever the batch size.

    Parameters
    ----------
    n_rows : int
        Rows to cover.
    row_bytes : int
        Bytes of temporaries the kernel keeps per row (for example 10 float64 arrays of
        4 columns: ``10 * 4 * 8``).
    budget : int, optional
        Bytes per block; default :data:`BLOCK_BYTES`.

    Examples
    --------
    >>> [(b.start, b.stop) for b in row_blocks(10, row_bytes=8, budget=32)]
    [(0, 4), (4, 8), (8, 10)]
    """
    step = max(1, int(budget) // max(1, int(row_bytes)))
    for start in range(0, int(n_rows), step):
        yield slice(start, min(start + step, int(n_rows)))


def bounded_real(
    name: str, value: Any, allow_inf: bool = False, bound: float | None = MAX_MAGNITUDE
) -> float:
    """A real scalar (not a bool, complex, string or array), finite unless ``allow_inf``."""
    if type(value) is float and math.isfinite(value) and (bound is None or abs(value) <= bound):
        return value  # the common case, without the slower checks below
    if isinstance(value, np.ndarray) and value.ndim == 0:
        value = value[()]
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        raise ValueError(f"`{name}` must be a real number; got {value!r}")
    try:
        number = float(value)
    except OverflowError:
        raise ValueError(f"`{name}` must be a finite real number; got {value!r}") from None
    if math.isnan(number) or (math.isinf(number) and not allow_inf):
        raise ValueError(f"`{name}` must be a finite real number; got {value!r}")
    if bound is not None and math.isfinite(number) and abs(number) > bound:
        raise ValueError(f"`{name}` must have a magnitude of at most {bound:g}; got {value!r}")
    return number


def bounded_positive(name: str, value: Any, strict: bool = True, bounded: bool = True) -> float:
    """A positive (or, with ``strict=False``, non-negative) number; with ``bounded``, in the
    supported range [MIN_MAGNITUDE, MAX_MAGNITUDE] (0 allowed when not strict)."""
    if type(value) is float and _accepted_float(value, strict, bounded):
        return value  # the common case, without the slower checks below
    if isinstance(value, np.ndarray) and value.ndim == 0:
        value = value[()]
    if not _is_real_scalar(value):
        raise ValueError(f"`{name}` must be a real number; got {value!r}")
    try:
        number = check_positive(name, value, strict)
    except OverflowError:
        raise ValueError(f"`{name}` must be a finite real number; got {value!r}") from None
    if not bounded:
        return number
    if number > MAX_MAGNITUDE:
        raise ValueError(f"`{name}` must be at most {MAX_MAGNITUDE:g}; got {value!r}")
    if strict and number < MIN_MAGNITUDE:
        raise ValueError(f"`{name}` must be at least {MIN_MAGNITUDE:g}; got {value!r}")
    return number


def _accepted_float(value: float, strict: bool, bounded: bool) -> bool:
    """Whether a float passes :func:`bounded_positive` (anything else takes the full checks)."""
    low = (MIN_MAGNITUDE if bounded else 0.0) if strict else 0.0
    high = MAX_MAGNITUDE if bounded else sys.float_info.max  # finite either way
    return (value > 0.0 if strict else value >= 0.0) and low <= value <= high


def _is_real_scalar(value: Any) -> bool:
    """A real number that is not an array (bools pass here: the callers refuse them)."""
    return isinstance(value, numbers.Real) and not isinstance(value, np.ndarray)


def bounded_in_range(name: str, value: Any, low: float, high: float) -> float:
    """A real scalar in the closed interval [low, high]."""
    number = bounded_real(name, value)
    if not low <= number <= high:
        raise ValueError(f"`{name}` must lie in [{low:g}, {high:g}]; got {number:g}")
    return number


def bounded_array(
    name: str,
    values: npt.ArrayLike,
    ndim: Any = None,
    last_axis: int | None = None,
    bounded: bool = True,
) -> np.ndarray:
    """A finite real array (booleans and complex numbers refused); with ``bounded``, within
    ±MAX_MAGNITUDE."""
    if isinstance(values, (bool, np.bool_)) or (
        isinstance(values, np.ndarray) and values.dtype == bool
    ):
        raise ValueError(f"`{name}` must hold real numbers; got booleans")
    arr = as_finite_array(name, values, ndim=ndim, last_axis=last_axis)
    if arr.size and not isinstance(values, np.ndarray) and np.asarray(values).dtype == bool:
        raise ValueError(f"`{name}` must hold real numbers; got booleans")
    if bounded and arr.size:
        top = float(np.max(np.abs(arr)))
        if top > MAX_MAGNITUDE:
            index = np.unravel_index(int(np.argmax(np.abs(arr))), arr.shape)
            where = index[0] if len(index) == 1 else tuple(int(i) for i in index)
            raise ValueError(
                f"`{name}` must lie within ±{MAX_MAGNITUDE:g}; got {arr[index]:g} at index {where}"
            )
    return arr


def check_frames(
    name: str,
    values: npt.ArrayLike,
    shape: tuple[int | None, ...],
    dtype: npt.DTypeLike = np.float64,
    allow_nan: bool = False,
) -> np.ndarray:
    """``values`` as an array of ``dtype`` and ``shape`` (None: any length), for recorded frames.

    Real numbers for a float ``dtype`` (booleans, complex numbers and text refused), finite
    unless ``allow_nan`` lets NaN through; booleans for ``dtype=bool``. An array that is already
    of that dtype is not copied, so a large clip is checked in place.

    Examples
    --------
    >>> check_frames("t", [0.0, 0.5], (None,)).tolist()
    [0.0, 0.5]
    """
    raw = np.asarray(values)
    want = np.dtype(dtype)
    kinds = "b" if want.kind == "b" else "iuf"
    if raw.dtype.kind not in kinds:
        what = "booleans" if want.kind == "b" else "real numbers"
        raise ValueError(f"`{name}` must hold {what}; got {raw.dtype}")
    fits = raw.ndim == len(shape) and all(
        s is None or s == k for s, k in zip(shape, raw.shape, strict=True)
    )
    if not fits:
        wanted = "(" + ", ".join("any" if s is None else str(s) for s in shape) + ")"
        raise ValueError(f"`{name}` must have shape {wanted}; got {raw.shape}")
    arr = raw.astype(want, copy=False)
    if want.kind == "f":
        bad = ~np.isfinite(arr)
        if allow_nan:
            bad &= ~np.isnan(arr)
        if bad.any():
            index = tuple(int(i) for i in np.argwhere(bad)[0])
            raise ValueError(f"`{name}` must be finite; got {arr[index]} at index {index}")
    return arr


def check_points(name: str, values: npt.ArrayLike, n: int | None = None) -> np.ndarray:
    arr = bounded_array(name, values, ndim=2, last_axis=3)
    if n is not None and arr.shape[0] != n:
        raise ValueError(f"`{name}` must have shape ({n}, 3); got {arr.shape}")
    return arr


def check_vec3(name: str, value: npt.ArrayLike) -> np.ndarray:
    return bounded_array(name, value, ndim=1, last_axis=3)


def row_norms(x: np.ndarray) -> np.ndarray:
    """Euclidean norms of the rows of x, without overflow where a square would overflow.

    The plain sum of squares serves every row it can; rows whose squares overflow are
    scaled by their largest component first (|x| = m |x / m|).
    """
    # einsum raises no floating-point warning: a row whose squares overflow comes out inf
    # and is redone below (the tests run with RuntimeWarnings of sandbox as errors)
    norm = np.sqrt(np.einsum("...i,...i->...", x, x))
    if x.ndim == 1:
        if np.isinf(norm):
            scale = np.max(np.abs(x))
            norm = scale * np.sqrt(np.sum((x / scale) ** 2))
        return np.asarray(norm)
    if norm.size and math.isinf(norm.max()):  # one pass finds an overflowed row, if any
        big = np.isinf(norm)
        rows = x[big]
        scale = np.max(np.abs(rows), axis=-1, keepdims=True)
        unit = rows / scale
        norm[big] = scale[..., 0] * np.sqrt(np.einsum("...i,...i->...", unit, unit))
    return norm


def row_norms_scaled(x: np.ndarray) -> np.ndarray:
    """Norms of the rows of x with every row scaled by its largest component first.

    Neither overflows nor underflows, however large or small the components (a row of
    1e-200 has norm 1e-200, not 0); slower than :func:`row_norms`.
    """
    scale = np.max(np.abs(x), axis=-1)
    safe = np.where(scale > 0, scale, 1.0)
    unit = x / safe[..., None]
    return scale * np.sqrt(np.einsum("...i,...i->...", unit, unit))


def unit_rows(x: np.ndarray) -> np.ndarray:
    """x / |x| row by row; zero rows stay zero."""
    norm = row_norms(x)[..., None]
    return np.divide(x, norm, out=np.zeros_like(x), where=norm > EPS)


def check_unit(name: str, value: npt.ArrayLike) -> np.ndarray:
    vec = check_vec3(name, value)
    length = float(row_norms(vec))
    if length <= EPS:
        raise ValueError(
            f"`{name}` must be a non-zero vector (length above {EPS:g}); got {vec.tolist()}"
        )
    return vec / length
