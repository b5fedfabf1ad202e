"""Negotiating urges into one acceleration: priority allocation or plain averaging (§17.7).

Every urge asks for an acceleration; the requests of one boid have to be turned into the
single acceleration it can actually achieve. *Acceleration allocation* (Reynolds 1987)
hands a fixed budget to the requests in priority order: each is granted in full while the
budget lasts, the one that exhausts it gets a share, the rest nothing
(:func:`allocation_fractions`, :func:`allocate_acceleration`). *Plain averaging*
(:func:`average_urges`) takes the weighted mean instead, so opposing requests cancel and a
boid torn between two urges can end up going nowhere. :func:`clamp_norm` and
:func:`clamp_speed` bound the results row by row.

Conventions: requests of shape (u, n, 3), the most important urge first; accelerations and
velocities (n, 3); budgets and weights non-negative. Any finite magnitude is served: norms
are taken with each row scaled by its largest component, so that neither huge nor tiny
requests overflow or vanish.

Each function checks its arguments and runs its formula from :mod:`sandbox.flocking._kernel`,
the code a flock's step runs (there with the plain norms, exact within a flock's ±1e100).

References
----------
Reynolds, C. W. (1987). Flocks, herds and schools: a distributed behavioral model.
SIGGRAPH '87, Computer Graphics 21(4), 25-34.

Taught in: chapters/14_flocking.ipynb
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from ..vectors import bounded_array, bounded_positive, row_norms_scaled
from . import _kernel

__all__ = [
    "allocate_acceleration",
    "allocation_fractions",
    "average_urges",
    "clamp_norm",
    "clamp_speed",
]


def clamp_norm(x: npt.ArrayLike, max_norm: float | npt.ArrayLike) -> np.ndarray:
    """Scale down rows of x longer than ``max_norm``; shorter rows pass unchanged.

    Parameters
    ----------
    x : array-like, shape (..., 3)
    max_norm : float or array-like broadcastable to x.shape[:-1], >= 0

    Returns
    -------
    ndarray, shape (..., 3)

    Examples
    --------
    >>> clamp_norm([[3.0, 4.0, 0.0], [0.3, 0.4, 0.0]], 1.0).tolist()
    [[0.6000000000000001, 0.8, 0.0], [0.3, 0.4, 0.0]]
    """
    x = bounded_array("x", x, last_axis=3, bounded=False)
    limit = bounded_array("max_norm", max_norm, bounded=False)
    if limit.size and limit.min() < 0:
        raise ValueError(f"`max_norm` must be non-negative; got {limit.min():g}")
    _check_broadcast("max_norm", limit, x.shape[:-1])
    return _kernel.clamp_norm(x, limit, row_norms_scaled)


def _check_broadcast(name: str, value: np.ndarray, shape: tuple[int, ...]) -> None:
    try:
        fits = np.broadcast_shapes(value.shape, shape) == shape
    except ValueError:
        fits = False
    if not fits:
        raise ValueError(
            f"`{name}` must be a scalar or broadcast to shape {shape}; got shape {value.shape}"
        )


def clamp_speed(v: npt.ArrayLike, min_speed: float, max_speed: float) -> np.ndarray:
    """Rescale velocities into [min_speed, max_speed]; a zero velocity has no direction and stays 0.

    Parameters
    ----------
    v : array-like, shape (..., 3)
    min_speed, max_speed : float, 0 <= min_speed <= max_speed

    Returns
    -------
    ndarray, shape (..., 3)

    Examples
    --------
    >>> clamp_speed([[3.0, 0, 0], [0, 0.1, 0], [0, 0, 0]], 1.0, 2.0).tolist()
    [[2.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 0.0]]
    """
    v = bounded_array("v", v, last_axis=3, bounded=False)
    low = bounded_positive("min_speed", min_speed, strict=False, bounded=False)
    high = bounded_positive("max_speed", max_speed, strict=False, bounded=False)
    if low > high:
        raise ValueError(f"`min_speed` must not exceed `max_speed` ({high:g}); got {low:g}")
    return _kernel.clamp_speed(v, low, high, row_norms_scaled)


def allocation_fractions(magnitudes: npt.ArrayLike, budget: float | npt.ArrayLike) -> np.ndarray:
    """Share of its request that each urge gets when a budget is handed out in priority order.

    Urge k (row k, most important first) is granted
    ``clip((budget - sum of magnitudes before k) / magnitude_k, 0, 1)``: full requests while
    the budget lasts, a part for the one that exhausts it, nothing after.

    Parameters
    ----------
    magnitudes : array-like, shape (u, ...)
        |request| of each urge, >= 0.
    budget : float or array-like broadcastable to magnitudes.shape[1:], >= 0

    Returns
    -------
    ndarray, shape (u, ...)
        Fractions in [0, 1]; non-increasing down the priority order wherever requests are
        non-zero (a zero request gets fraction 1 while budget remains, 0 after).

    Examples
    --------
    >>> allocation_fractions([3.0, 4.0, 5.0], 5.0).tolist()
    [1.0, 0.5, 0.0]
    """
    m = bounded_array("magnitudes", magnitudes, bounded=False)
    if m.ndim == 0:
        raise ValueError(
            "`magnitudes` must have a leading axis of urges, shape (u, ...); got a scalar"
        )
    if np.any(m < 0):
        raise ValueError(f"`magnitudes` must be non-negative; got {m.min():g}")
    return _kernel.allocation_fractions(m, _budget(budget, m.shape[1:]))


def _budget(budget: npt.ArrayLike, shape: tuple[int, ...]) -> np.ndarray:
    b = bounded_array("budget", budget, bounded=False)
    if b.size and b.min() < 0:
        raise ValueError(f"`budget` must be non-negative; got {b.min():g}")
    _check_broadcast("budget", b, shape)
    return b


def allocate_acceleration(requests: npt.ArrayLike, budget: float | npt.ArrayLike) -> np.ndarray:
    """Prioritised acceleration allocation (Reynolds 1987): a fixed budget, urges in order.

    .. math::

        \\mathbf a = \\sum_k f_k \\mathbf a_k, \\qquad
        f_k = \\mathrm{clip}\\Big(\\frac{B - \\sum_{l<k} |\\mathbf a_l|}{|\\mathbf a_k|}, 0, 1\\Big)

    so that :math:`|\\mathbf a| \\le \\sum_k f_k |\\mathbf a_k| = \\min(B, \\sum_k
    |\\mathbf a_k|) \\le B`: the budget is never exceeded, and an urge is served only after
    every more important one got all it asked for.

    Parameters
    ----------
    requests : array-like, shape (u, n, 3)
        Acceleration requests, most important urge first.
    budget : float or array-like, shape (n,)
        B, the acceleration available to each boid.

    Returns
    -------
    ndarray, shape (n, 3)

    Examples
    --------
    >>> allocate_acceleration([[[3.0, 0, 0]], [[-4.0, 0, 0]]], 5.0).tolist()
    [[1.0, 0.0, 0.0]]
    """
    r = bounded_array("requests", requests, ndim=3, last_axis=3, bounded=False)
    return _kernel.allocate_acceleration(r, _budget(budget, r.shape[1:2]), row_norms_scaled)


def average_urges(requests: npt.ArrayLike, weights: npt.ArrayLike) -> np.ndarray:
    """Plain weighted averaging of acceleration requests: Σ w_k a_k / Σ w_k.

    Opposing requests cancel: two equal and opposite urges give zero, however urgent.

    Parameters
    ----------
    requests : array-like, shape (u, n, 3)
    weights : array-like, shape (u,), >= 0 with a positive sum

    Returns
    -------
    ndarray, shape (n, 3)

    Examples
    --------
    >>> average_urges([[[3.0, 0, 0]], [[-3.0, 0, 0]]], [1.0, 1.0]).tolist()
    [[0.0, 0.0, 0.0]]
    """
    r = bounded_array("requests", requests, ndim=3, last_axis=3, bounded=False)
    w = bounded_array("weights", weights, ndim=1, bounded=False)
    if w.shape[0] != r.shape[0]:
        raise ValueError(
            f"`weights` must hold one weight per urge ({r.shape[0]}, the first "
            f"axis of `requests`); got {w.shape[0]}"
        )
    if np.any(w < 0) or not w.max(initial=0.0) > 0:  # the max: a sum could overflow
        raise ValueError(f"`weights` must be non-negative with a positive sum; got {w.tolist()}")
    return _kernel.average_urges(r, w)
