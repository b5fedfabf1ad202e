"""Easing functions: slow in and slow out as maps of normalised time onto progress.

An easing function ``f`` takes the fraction ``x`` of an action's duration that has
elapsed (``x = (t - t_start) / duration``, in [0, 1]) and returns the fraction of the
action that is done, with f(0) = 0 and f(1) = 1. Its derivative ``f'(x)`` is the speed
relative to the average speed of the action: a value of 0 at an end means the motion
starts or stops at rest (slow in / slow out, §17.1 of *Fundamentals of Computer
Graphics*); linear timing starts and stops abruptly at full speed.

Conventions: inputs outside [0, 1] are clamped, so values there are 0 or 1 and the
derivative is 0; at x = 0 and x = 1 exactly the derivative is the one-sided value from
inside the interval. All functions are vectorised and return arrays shaped like ``x``
(a numpy scalar for a scalar ``x``, as numpy's own functions do).

Taught in: chapters/01_principles.ipynb
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from types import MappingProxyType

import numpy as np
import numpy.typing as npt

from ..checks import as_finite_array, check_choice, check_in_range

__all__ = [
    "EASINGS",
    "CubicBezierEasing",
    "Easing",
    "cubic_bezier",
    "ease",
    "ease_derivative",
    "smoothstep",
]

_ArrayFn = Callable[[np.ndarray], np.ndarray]


class Easing:
    """One easing function with its derivative, both clamped to [0, 1].

    Parameters
    ----------
    name : str
        Name shown in plots and used as the key in :data:`EASINGS`.
    value : callable
        ``value(x)`` for x already clamped to [0, 1].
    slope : callable
        ``slope(x)`` = d value / dx on [0, 1].

    Attributes
    ----------
    starts_at_rest, ends_at_rest : bool
        Whether the derivative is exactly 0 at x = 0 (slow in) and at x = 1 (slow out).

    Examples
    --------
    >>> smooth = EASINGS["smoothstep"]
    >>> float(smooth(0.5)), float(smooth.derivative(0.0))
    (0.5, 0.0)

    Taught in: chapters/01_principles.ipynb
    """

    def __init__(self, name: str, value: _ArrayFn, slope: _ArrayFn) -> None:
        if not isinstance(name, str):
            raise ValueError(f"`name` must be a str; got {name!r}")
        for label, fn in (("value", value), ("slope", slope)):
            if not callable(fn):
                raise TypeError(
                    f"`{label}` must be callable as {label}(x); got {type(fn).__name__}"
                )
        self.name = name
        self._value = value
        self._slope = slope

    def __repr__(self) -> str:
        return f"Easing({self.name!r})"

    def __call__(self, x: npt.ArrayLike) -> np.ndarray:
        """Progress f(x) in [0, 1] (may overshoot for a Bezier ease), shaped like ``x``."""
        x = as_finite_array("x", x)
        return np.asarray(self._value(np.clip(x, 0.0, 1.0)))[()]

    def derivative(self, x: npt.ArrayLike) -> np.ndarray:
        """df/dx, shaped like ``x``; 0 outside [0, 1], one-sided at the ends."""
        x = as_finite_array("x", x)
        inside = (x >= 0.0) & (x <= 1.0)
        return np.where(inside, self._slope(np.clip(x, 0.0, 1.0)), 0.0)[()]

    @property
    def starts_at_rest(self) -> bool:
        return bool(self.derivative(0.0) == 0.0)

    @property
    def ends_at_rest(self) -> bool:
        return bool(self.derivative(1.0) == 0.0)


def _in_out(f_in: _ArrayFn, df_in: _ArrayFn) -> tuple[_ArrayFn, _ArrayFn]:
    """Glue an ease-in to its mirror image: f(x) = f_in(2x)/2 below 1/2, 1 - f_in(2-2x)/2 above."""

    def value(x):
        return np.where(x < 0.5, 0.5 * f_in(2 * x), 1.0 - 0.5 * f_in(2 - 2 * x))

    def slope(x):
        return np.where(x < 0.5, df_in(2 * x), df_in(2 - 2 * x))

    return value, slope


def smoothstep(x: npt.ArrayLike) -> np.ndarray:
    """The smoothstep easing, clamped: 0 below 0, 1 above 1, and in between

    .. math::

        f(x) = 3x^2 - 2x^3, \\qquad f'(0) = f'(1) = 0.

    The one home of this cubic: skinning weights and the face's smooth ramps use it too.

    Parameters
    ----------
    x : array-like, any shape
        Normalised time (or any parameter to ease).

    Returns
    -------
    numpy.ndarray, the shape of ``x``
        Eased values in [0, 1].

    Examples
    --------
    >>> smoothstep([-1.0, 0.25, 0.5, 2.0]).tolist()
    [0.0, 0.15625, 0.5, 1.0]

    Taught in: chapters/01_principles.ipynb
    """
    x = np.clip(np.asarray(x, dtype=float), 0.0, 1.0)
    return x * x * (3.0 - 2.0 * x)


def _make_registry() -> Mapping[str, Easing]:
    half_pi = 0.5 * np.pi
    table = {
        "linear": (lambda x: x * 1.0, lambda x: np.ones_like(x)),
        "quad_in": (lambda x: x * x, lambda x: 2 * x),
        "quad_out": (lambda x: x * (2 - x), lambda x: 2 * (1 - x)),
        "quad_in_out": _in_out(lambda x: x * x, lambda x: 2 * x),
        "cubic_in": (lambda x: x**3, lambda x: 3 * x * x),
        "cubic_out": (lambda x: 1 - (1 - x) ** 3, lambda x: 3 * (1 - x) ** 2),
        "cubic_in_out": _in_out(lambda x: x**3, lambda x: 3 * x * x),
        # 0.5 - 0.5 cos(pi x) written with a sine square so that the ends are exact.
        "sine_in_out": (
            lambda x: np.sin(half_pi * x) ** 2,
            lambda x: half_pi * np.sin(np.pi * np.minimum(x, 1 - x)),  # exact 0 at both ends
        ),
        "smoothstep": (smoothstep, lambda x: 6 * x * (1 - x)),
    }
    return MappingProxyType({name: Easing(name, *fns) for name, fns in table.items()})


EASINGS: Mapping[str, Easing] = _make_registry()
"""The named easings (read-only): ``linear``, ``quad_in``, ``quad_out``, ``quad_in_out``,
``cubic_in``, ``cubic_out``, ``cubic_in_out``, ``sine_in_out``, ``smoothstep``.

.. math::

    \\text{quad\\_in}: x^2, \\quad \\text{cubic\\_out}: 1 - (1-x)^3, \\quad
    \\text{sine\\_in\\_out}: \\tfrac12 (1 - \\cos \\pi x), \\quad
    \\text{smoothstep}: 3x^2 - 2x^3

An ``*_in_out`` easing runs the ``*_in`` curve over the first half at double speed and
its point reflection over the second half, so it is C1 at x = 1/2.
"""


def _lookup(name: str | Easing) -> Easing:
    if isinstance(name, Easing):
        return name
    shown = name if isinstance(name, str) else repr(name)  # an array cannot be looked up
    return EASINGS[check_choice("name", shown, tuple(EASINGS))]


def ease(name: str | Easing, x: npt.ArrayLike) -> np.ndarray:
    """Progress of the easing ``name`` at normalised time(s) ``x``.

    Parameters
    ----------
    name : str or Easing
        A key of :data:`EASINGS`, or an :class:`Easing` (e.g. from :func:`cubic_bezier`).
    x : array-like, any shape
        Elapsed fraction of the action's duration; clamped to [0, 1].

    Returns
    -------
    ndarray, shape like ``x``
        Fraction of the action completed.

    Raises
    ------
    ValueError
        Unknown ``name`` or non-finite ``x``.

    Examples
    --------
    >>> ease("quad_in", [0.0, 0.5, 1.0, 2.0]).tolist()
    [0.0, 0.25, 1.0, 1.0]

    Taught in: chapters/01_principles.ipynb
    """
    return _lookup(name)(x)


def ease_derivative(name: str | Easing, x: npt.ArrayLike) -> np.ndarray:
    """Derivative d(progress)/dx of the easing ``name``: the speed relative to the average.

    Parameters and errors as :func:`ease`; the result is 0 outside [0, 1].

    Examples
    --------
    >>> ease_derivative("smoothstep", [0.0, 0.5, 1.0]).tolist()
    [0.0, 1.5, 0.0]

    Taught in: chapters/01_principles.ipynb
    """
    return _lookup(name).derivative(x)


class CubicBezierEasing(Easing):
    """A custom easing: the CSS ``cubic-bezier(x1, y1, x2, y2)`` timing function.

    The curve is the planar cubic Bezier with control points (0, 0), (x1, y1),
    (x2, y2), (1, 1), in its own parameter tau in [0, 1]:

    .. math::

        X(\\tau) = 3(1-\\tau)^2\\tau\\,x_1 + 3(1-\\tau)\\tau^2 x_2 + \\tau^3, \\qquad
        Y(\\tau) \\text{ likewise with } y_1, y_2,

    and the easing is f(x) = Y(tau(x)) where X(tau(x)) = x. With x1 and x2 in [0, 1]
    X is non-decreasing, so tau(x) is found per element by Newton's method safeguarded
    with bisection on the bracket [0, 1] (vectorised, to |X(tau) - x| <= 1e-14).
    The derivative is f'(x) = Y'(tau) / X'(tau); where X' vanishes (x1 = 0 at the start,
    x2 = 1 at the end) the tangent direction of the curve is used, and the slope is
    infinite when the curve leaves vertically (for example x1 = 0, y1 > 0 at x = 0).
    y1 and y2 may lie outside [0, 1]: the ease then overshoots (anticipation or a bounce).

    Parameters
    ----------
    x1, y1, x2, y2 : float
        Inner control points; ``x1`` and ``x2`` in [0, 1], ``y1`` and ``y2`` any finite value.

    Raises
    ------
    ValueError
        ``x1`` or ``x2`` outside [0, 1], a non-finite value, or ``y1`` and ``y2`` so large
        (|y1| + |y2| above about 1e295) that the curve's slope would overflow.

    References
    ----------
    W3C, CSS Easing Functions Level 1, section "Cubic Bezier easing functions".

    Examples
    --------
    >>> smooth = cubic_bezier(1 / 3, 0.0, 2 / 3, 1.0)  # this one is exactly smoothstep
    >>> round(float(smooth(0.25)), 12)
    0.15625

    Taught in: chapters/01_principles.ipynb
    """

    def __init__(self, x1: float, y1: float, x2: float, y2: float) -> None:
        self.x1 = float(check_in_range("x1", as_finite_array("x1", x1, ndim=0), 0.0, 1.0))
        self.x2 = float(check_in_range("x2", as_finite_array("x2", x2, ndim=0), 0.0, 1.0))
        self.y1 = float(as_finite_array("y1", y1, ndim=0))
        self.y2 = float(as_finite_array("y2", y2, ndim=0))
        # |Y| and its derivatives are below 18 (|y1| + |y2|) + 6, and slopes are taken where
        # |X'| > 1e-12: both must stay finite.
        if not np.isfinite(1e12 * (18 * (abs(self.y1) + abs(self.y2)) + 6)):
            raise ValueError(
                f"`y1` and `y2` are too large for the curve's slope to be finite; "
                f"got y1={self.y1:g}, y2={self.y2:g}"
            )
        name = f"cubic_bezier({self.x1:g}, {self.y1:g}, {self.x2:g}, {self.y2:g})"
        super().__init__(name, self._bezier_value, self._bezier_slope)

    @staticmethod
    def _curve(tau, a, b):
        """Bernstein form (exact 0 and 1 at the ends) and its first three derivatives."""
        v = 1.0 - tau
        f = 3 * v * v * tau * a + 3 * v * tau * tau * b + tau**3
        d1 = 3 * (v * v * a + 2 * v * tau * (b - a) + tau * tau * (1 - b))
        d2 = 6 * (v * (b - 2 * a) + tau * (1 - 2 * b + a))
        d3 = 6 * (1 - 3 * b + 3 * a) + 0 * tau
        return f, d1, d2, d3

    def solve(self, x: npt.ArrayLike) -> np.ndarray:
        """Bezier parameter tau with X(tau) = x, for x in [0, 1] (clamped)."""
        x = np.clip(as_finite_array("x", x), 0.0, 1.0)
        flat = x.ravel()
        tau = flat.copy()
        lo, hi = np.zeros_like(flat), np.ones_like(flat)
        active = np.arange(flat.size)
        for _ in range(100):  # bisection alone would need about 50
            ta = tau[active]
            f, d1, _, _ = self._curve(ta, self.x1, self.x2)
            r = f - flat[active]
            done = (np.abs(r) <= 1e-14) | (hi[active] - lo[active] <= 1e-15)
            lo[active] = np.where(r < 0, ta, lo[active])
            hi[active] = np.where(r > 0, ta, hi[active])
            active, ta, r, d1 = active[~done], ta[~done], r[~done], d1[~done]
            if active.size == 0:
                break
            with np.errstate(divide="ignore", invalid="ignore"):
                step = ta - r / d1
            a_lo, a_hi = lo[active], hi[active]
            ok = (d1 > 0) & (step > a_lo) & (step < a_hi)
            tau[active] = np.where(ok, step, 0.5 * (a_lo + a_hi))
        return tau.reshape(x.shape)

    def _bezier_value(self, x: np.ndarray) -> np.ndarray:
        y = self._curve(self.solve(x), self.y1, self.y2)[0]
        return np.where(x <= 0.0, 0.0, np.where(x >= 1.0, 1.0, y))

    def _bezier_slope(self, x: np.ndarray) -> np.ndarray:
        tau = self.solve(x)
        xs = self._curve(tau, self.x1, self.x2)[1:]
        ys = self._curve(tau, self.y1, self.y2)[1:]
        # Slope from the lowest-order derivative pair with a non-zero X part: at a point
        # where the curve's velocity vanishes its tangent follows the next derivative.
        slope = np.full(np.shape(tau), np.nan)
        pending = np.ones(np.shape(tau), dtype=bool)
        for dx, dy in zip(xs, ys, strict=True):
            use = pending & (np.abs(dx) > 1e-12)
            with np.errstate(divide="ignore", invalid="ignore"):
                slope = np.where(use, dy / dx, slope)
            vertical = pending & ~use & (np.abs(dy) > 1e-12)
            slope = np.where(vertical, np.copysign(np.inf, dy), slope)
            pending &= ~(use | vertical)
        # X''' = Y''' = 0 with everything else zero cannot happen: X''' = 6 when x1 = x2 = 0.
        return slope


def cubic_bezier(x1: float, y1: float, x2: float, y2: float) -> CubicBezierEasing:
    """A custom ease from CSS-style control points; see :class:`CubicBezierEasing`.

    Examples
    --------
    >>> ease_in_out = cubic_bezier(0.42, 0.0, 0.58, 1.0)  # the CSS "ease-in-out"
    >>> float(ease_in_out(0.5)), float(ease_in_out.derivative(0.0))
    (0.5, 0.0)

    Taught in: chapters/01_principles.ipynb
    """
    return CubicBezierEasing(x1, y1, x2, y2)
