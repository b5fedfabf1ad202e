"""Finite differences: a derivative replaced by a difference quotient, and its measured order.

§17.5 replaces every derivative of a differential equation by a difference of values on a
grid (equation 17.2): the forward difference (f(t + h) - f(t)) / h, the backward difference
(f(t) - f(t - h)) / h and the central difference (f(t + h) - f(t - h)) / (2h). Their errors
shrink like h, h and h²; :func:`difference_errors` measures the error against the step and
:func:`fit_order` reads the order off the log-log slope, so that a chapter can show slopes 1
and 2 as numbers rather than by eye.

Conventions: ``h`` > 0 is the step (of time or space); a sampled function is a 1-D array of
values at equal spacing ``h``.

Taught in: chapters/10_physics.ipynb
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import numpy.typing as npt

from ..checks import as_finite_array, check_choice, check_positive

__all__ = [
    "SCHEMES",
    "backward_difference",
    "central_difference",
    "difference",
    "difference_errors",
    "fit_order",
    "forward_difference",
    "sampled_difference",
]

SCHEMES = ("forward", "backward", "central")
"""The difference schemes :func:`difference` knows."""

Function = Callable[[np.ndarray], npt.ArrayLike]


def forward_difference(f: Function, x: npt.ArrayLike, h: float) -> np.ndarray:
    """Forward difference quotient, first order.

    .. math:: f'(x) \\approx \\frac{f(x + h) - f(x)}{h}

    Parameters
    ----------
    f : callable
        Vectorised function, ``f(x)`` of an array ``x`` of any shape.
    x : array-like, any shape
        Where the derivative is wanted.
    h : float
        Step h > 0.

    Returns
    -------
    ndarray, shape of ``f(x)``

    Examples
    --------
    >>> float(forward_difference(lambda x: x**2, 1.0, 0.5))  # 2x + h
    2.5

    Taught in: chapters/10_physics.ipynb
    """
    return difference(f, x, h, "forward")


def backward_difference(f: Function, x: npt.ArrayLike, h: float) -> np.ndarray:
    """Backward difference quotient, first order.

    .. math:: f'(x) \\approx \\frac{f(x) - f(x - h)}{h}

    Parameters and returns as in :func:`forward_difference`.

    Examples
    --------
    >>> float(backward_difference(lambda x: x**2, 1.0, 0.5))  # 2x - h
    1.5

    Taught in: chapters/10_physics.ipynb
    """
    return difference(f, x, h, "backward")


def central_difference(f: Function, x: npt.ArrayLike, h: float) -> np.ndarray:
    """Central difference quotient, second order.

    .. math:: f'(x) \\approx \\frac{f(x + h) - f(x - h)}{2h}

    Parameters and returns as in :func:`forward_difference`.

    Examples
    --------
    >>> float(central_difference(lambda x: x**2, 1.0, 0.5))  # exact for a parabola
    2.0

    Taught in: chapters/10_physics.ipynb
    """
    return difference(f, x, h, "central")


def difference(f: Function, x: npt.ArrayLike, h: float, scheme: str = "central") -> np.ndarray:
    """Difference quotient of a callable ``f`` at ``x`` with step ``h`` by ``scheme``.

    Parameters
    ----------
    f : callable
        Vectorised function of an array.
    x : array-like, any shape
        Evaluation points.
    h : float
        Step h > 0.
    scheme : {"forward", "backward", "central"}

    Returns
    -------
    ndarray, shape of ``f(x)``

    Raises
    ------
    ValueError
        ``f`` not callable, non-finite ``x``, ``h`` <= 0, unknown ``scheme``, or ``f``
        returning non-finite values.

    Examples
    --------
    >>> difference(np.sin, [0.0], 1e-3).round(6).tolist()
    [1.0]

    Taught in: chapters/10_physics.ipynb
    """
    if not callable(f):
        raise ValueError(f"`f` must be a callable f(x); got {type(f).__name__}")
    at = as_finite_array("x", x)
    step = check_positive("h", h)
    check_choice("scheme", scheme, SCHEMES)
    ahead = at + step if scheme != "backward" else at
    behind = at - step if scheme != "forward" else at
    width = 2 * step if scheme == "central" else step
    out = (np.asarray(f(ahead), dtype=float) - np.asarray(f(behind), dtype=float)) / width
    if not np.isfinite(out).all():
        raise ValueError(f"`f` returned non-finite values near `x` = {at.ravel()[:3]}")
    return out


def sampled_difference(values: npt.ArrayLike, h: float, scheme: str = "central") -> np.ndarray:
    """Difference quotients of samples taken at equal spacing ``h``.

    Only the quotients the samples define are returned: the forward one at samples
    0 .. n-2, the backward one at 1 .. n-1 (both n - 1 values, the same numbers, placed
    at the left or the right sample), the central one at 1 .. n-2 (n - 2 values).

    Parameters
    ----------
    values : array-like, shape (n,)
        f at x_0, x_0 + h, ..., n >= 2 (n >= 3 for "central").
    h : float
        Spacing h > 0.
    scheme : {"forward", "backward", "central"}

    Returns
    -------
    ndarray, shape (n - 1,) or (n - 2,)

    Raises
    ------
    ValueError
        Non-finite or too few ``values``, ``h`` <= 0, unknown ``scheme``.

    Examples
    --------
    >>> sampled_difference([0.0, 1.0, 4.0, 9.0], 1.0, "central").tolist()
    [2.0, 4.0]

    Taught in: chapters/10_physics.ipynb
    """
    f = as_finite_array("values", values, ndim=1)
    step = check_positive("h", h)
    check_choice("scheme", scheme, SCHEMES)
    need = 3 if scheme == "central" else 2
    if f.size < need:
        raise ValueError(
            f"`values` must hold at least {need} samples for the {scheme} stencil; got {f.size}"
        )
    if scheme == "central":
        return (f[2:] - f[:-2]) / (2 * step)
    return np.diff(f) / step


def difference_errors(
    f: Function,
    derivative: Function,
    x: float,
    steps: npt.ArrayLike,
    scheme: str = "central",
) -> np.ndarray:
    """Absolute error of the difference quotient at ``x`` for each step in ``steps``.

    Parameters
    ----------
    f, derivative : callable
        The function and its exact derivative.
    x : float
        The evaluation point.
    steps : array-like, shape (k,)
        Steps h > 0.
    scheme : {"forward", "backward", "central"}

    Returns
    -------
    ndarray, shape (k,)
        :math:`|D_h f(x) - f'(x)|`; feed it with ``steps`` to :func:`fit_order`.

    Examples
    --------
    >>> errors = difference_errors(np.exp, np.exp, 0.0, [1e-2, 1e-3], "forward")
    >>> round(fit_order([1e-2, 1e-3], errors), 2)
    1.0

    Taught in: chapters/10_physics.ipynb
    """
    h = as_finite_array("steps", steps, ndim=1)
    if not (h > 0).all():
        raise ValueError(f"`steps` must all be positive; got {h[h <= 0][0]:g}")
    if not callable(derivative):
        raise ValueError(f"`derivative` must be a callable; got {type(derivative).__name__}")
    exact = float(np.asarray(derivative(np.asarray(float(x)))))
    return np.array([abs(float(difference(f, x, float(s), scheme)) - exact) for s in h])


def fit_order(steps: npt.ArrayLike, errors: npt.ArrayLike) -> float:
    """Order p of a method whose error behaves like C h^p: the least-squares log-log slope.

    .. math:: \\log e = \\log C + p \\log h

    Parameters
    ----------
    steps, errors : array-like, shape (k,)
        Steps and the errors measured at them, k >= 2, all positive.

    Returns
    -------
    float
        The slope p (1 for a first-order method, 2 for a second-order one ...).

    Raises
    ------
    ValueError
        Mismatched lengths, fewer than two points, or a step or error <= 0 (an error
        of exactly 0 has no logarithm: choose steps where the error is measurable).

    Examples
    --------
    >>> fit_order([0.1, 0.01], [0.02, 0.0002])
    2.0

    Taught in: chapters/10_physics.ipynb
    """
    h = as_finite_array("steps", steps, ndim=1)
    e = as_finite_array("errors", errors, ndim=1)
    if h.shape != e.shape or h.size < 2:
        raise ValueError(
            f"`steps` and `errors` must have the same length >= 2; got {h.size} and {e.size}"
        )
    for name, arr in (("steps", h), ("errors", e)):
        if not (arr > 0).all():
            raise ValueError(f"`{name}` must all be positive; got {arr[arr <= 0][0]:g}")
    slope = np.polyfit(np.log(h), np.log(e), 1)[0]
    return float(round(slope, 12))
