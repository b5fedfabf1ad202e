"""Exaggeration: a motion pushed further from a reference pose by a gain.

Exaggeration makes an action read more clearly by pushing it past what is realistic
(§17.1); as a computation it is a gain on the motion's distance from a reference (a rest
pose, or a smoothed version of the motion itself).

Taught in: chapters/01_principles.ipynb
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from ..checks import as_finite_array, check_positive
from ._guards import finite_or_refused

__all__ = ["exaggerate"]


def exaggerate(x: npt.ArrayLike, reference: npt.ArrayLike, gain: float) -> np.ndarray:
    """Exaggeration as a gain on the motion about a reference pose: r + gain (x - r).

    Parameters: ``x`` (..., d) the motion; ``reference`` broadcastable to it (a rest pose or
    a smoothed motion); ``gain`` >= 0 (1 leaves the motion, above 1 exaggerates it).
    Raises ValueError for shapes that do not broadcast or a result beyond the float range.

    Examples
    --------
    >>> exaggerate([0.0, 1.0, 2.0], 1.0, 1.5).tolist()
    [-0.5, 1.0, 2.5]

    Taught in: chapters/01_principles.ipynb
    """
    x = as_finite_array("x", x)
    reference = as_finite_array("reference", reference)
    gain = check_positive("gain", gain, strict=False)
    try:
        np.broadcast_shapes(x.shape, reference.shape)
    except ValueError:
        raise ValueError(
            f"`reference` {reference.shape} must broadcast to the shape of `x` {x.shape}"
        ) from None
    with np.errstate(over="ignore", invalid="ignore"):
        out = reference + gain * (x - reference)
    return finite_or_refused(out, "`x`, `reference` and `gain`", "the exaggerated motion")
