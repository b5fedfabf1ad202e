"""Guards shared by the modules of the principles package: results that left the
floating-point range, limits on the work a generator does, and the directions and lengths
of rows computed without squaring huge or tiny components.

These are public names of a private module: the package's modules share them, the
chapter's API does not (``__all__`` is empty).
"""

from __future__ import annotations

import numpy as np

__all__: list[str] = []


def check_frame_count(count: float, limit: int, what: str, advice: str, setting: str) -> None:
    """Refuse ``count`` frames (a float: it may have overflowed to inf) beyond ``limit``.

    The message names ``what`` produces them, ``advice`` on a smaller request, and the
    module constant ``setting`` a teacher may raise on purpose.
    """
    count = float(count)
    if not count <= limit:  # also refuses a count that overflowed to inf
        shown = (
            f"{count:,.0f}"
            if count < 1e15
            else f"about {count:.3g}"
            if np.isfinite(count)
            else "more than can be counted"
        )
        raise ValueError(
            f"{what} would produce {shown} frames, more than the limit "
            f"{limit:,}; {advice} or raise {setting}"
        )


def finite_or_refused(result: np.ndarray, names: str, what: str) -> np.ndarray:
    """Return ``result``, or raise if it overflowed although the inputs were finite."""
    if not np.isfinite(result).all():
        raise ValueError(f"{names} must be smaller: {what} overflows the floating-point range")
    return result


def unit_rows_scaled(a: np.ndarray) -> np.ndarray:
    """a / |a| along the last axis for non-zero rows, without squaring huge or tiny values."""
    m = np.max(np.abs(a), axis=-1, keepdims=True)
    scaled = a / np.where(m > 0, m, 1.0)
    return scaled / np.linalg.norm(scaled, axis=-1, keepdims=True)


def row_lengths_scaled(a: np.ndarray) -> np.ndarray:
    """|a| along the last axis without overflow in the squares (inf only beyond the range)."""
    m = np.max(np.abs(a), axis=-1)
    safe = np.where(m > 0, m, 1.0)
    with np.errstate(over="ignore"):
        return m * np.linalg.norm(a / safe[..., None], axis=-1)
