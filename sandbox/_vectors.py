"""Private helpers shared by the flock and particle modules: checked 3-vectors and rows.

Nothing here is public API. The helpers validate at the public entries of
:mod:`sandbox.boids`, :mod:`sandbox.particles` and the modules they are split into, and do
the few row-wise vector operations those modules share.

Conventions: a point array ``p`` has shape (n, 3), a vector shape (3,), the last axis holds
the components x, y, z (y up); a row whose norm is at most ``_EPS`` counts as zero and has
no direction.

Taught in: chapters/14_flocking.ipynb, chapters/15_particles.ipynb
"""

from __future__ import annotations

from typing import Any

import numpy as np
import numpy.typing as npt

from ._validation import as_finite_array, check_positive

__all__: list[str] = []

_EPS = 1e-12


def _check_rng(rng: Any) -> np.random.Generator:
    if not isinstance(rng, (np.random.Generator, int, np.integer)) or isinstance(rng, bool):
        raise ValueError("`rng` must be a numpy Generator or an integer seed, for example "
                         f"np.random.default_rng(0); got {rng!r}")
    return np.random.default_rng(rng)


def _check_dt(dt: Any) -> float:
    return check_positive("dt", dt)


def _points(name: str, values: npt.ArrayLike, n: int | None = None) -> np.ndarray:
    arr = as_finite_array(name, values, ndim=2, last_axis=3)
    if n is not None and arr.shape[0] != n:
        raise ValueError(f"`{name}` must have shape ({n}, 3); got {arr.shape}")
    return arr


def _vec3(name: str, value: npt.ArrayLike) -> np.ndarray:
    arr = as_finite_array(name, value, ndim=1, last_axis=3)
    return arr


def _norm(x: np.ndarray) -> np.ndarray:
    return np.sqrt(np.einsum("...i,...i->...", x, x))


def _unit_rows(x: np.ndarray) -> np.ndarray:
    """x / |x| row by row; zero rows stay zero."""
    norm = _norm(x)
    return np.divide(x, norm[..., None], out=np.zeros_like(x), where=norm[..., None] > _EPS)


def _unit(name: str, value: npt.ArrayLike) -> np.ndarray:
    vec = _vec3(name, value)
    length = float(np.linalg.norm(vec))
    if length < 1e-12:
        raise ValueError(f"`{name}` must be a non-zero vector; got {vec.tolist()}")
    return vec / length

