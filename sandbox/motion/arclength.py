"""Arc length s(u) of a parametric curve p(u), and its inverse u(s).

A curve fitted through keys has a parameter ``u`` whose steps are not steps of equal
distance: moving u at a constant rate makes the object speed up and slow down. The arc
length

.. math::

    s(u) = \\int_{u_0}^{u} \\lVert \\mathbf{p}'(v) \\rVert \\, dv

measures distance along the curve; its inverse u(s) turns a wanted distance into the
parameter value to evaluate (§17.2.1 of *Fundamentals of Computer Graphics*). Here s(u) is
computed by adaptive quadrature (:func:`arc_length`) or tabulated once at equally spaced
parameter values (:class:`ArcLengthTable`), either from chord lengths (the textbook's
polyline table) or by Gauss-Legendre quadrature over each table interval. u(s) searches
the table and interpolates linearly, and can refine that guess by Newton-Raphson on
s(u) - s = 0, whose derivative is the speed ||p'(u)||.

The curve protocol: ``curve(u)`` takes an array of shape (m,) and returns shape (m,) or
(m, d); ``curve.derivative(u)`` returns dp/du of the same shape. A keyframe
:class:`sandbox.keyframing.track.Track` qualifies, with u its time parameter.

Symbols: ``u`` the curve parameter, ``s`` arc length (same units as p).

Taught in: chapters/03_motion_control.ipynb
"""

from __future__ import annotations

import warnings
from functools import lru_cache
from typing import Any

import numpy as np
import numpy.typing as npt
from scipy import integrate

from ..checks import (
    as_finite_array,
    check_choice,
    check_flag,
    check_in_range,
    check_int,
    check_positive,
)
from ..keyframing.interval_lookup import IntervalLookup, search_interval
from ..vectors import BLOCK_BYTES, row_blocks

__all__ = [
    "MAX_SAMPLES",
    "METHODS",
    "ArcLengthTable",
    "ConvergenceWarning",
    "arc_length",
]

METHODS = ("quadrature", "chord")
MAX_SAMPLES = 2_000_000
"""Largest table size accepted; raise it (``sandbox.motion.arclength.MAX_SAMPLES = ...``) on
purpose."""
_BLOCK_BUDGET = 4 * BLOCK_BYTES
"""Bytes of temporaries one block of quadrature intervals holds (about one core's L2 cache);
see docs/design-notes/keyframing.md for why not less."""
_NODE_BYTES = 8 * (2 + 4 * 3)
"""Temporaries per quadrature node: the node, its speed, and about four float arrays the
size of p'(u) for a 3-D curve (the derivative, the curve's own intermediates, the squares)."""
_FINEST_EPSREL = 50 * np.finfo(float).eps  # quad refuses to aim any finer


class ConvergenceWarning(UserWarning):
    """Newton refinement of u(s) stopped at ``max_iter`` before reaching ``tol``."""


@lru_cache(maxsize=16)
def _gauss_legendre(order: int) -> tuple[np.ndarray, np.ndarray]:
    return np.polynomial.legendre.leggauss(order)


def _check_interval(u0: float, u1: float) -> tuple[float, float]:
    u0 = float(as_finite_array("u0", u0, ndim=0))
    u1 = float(as_finite_array("u1", u1, ndim=0))
    if not u1 > u0:
        raise ValueError(f"`u1` must be greater than `u0`; got u0={u0:g}, u1={u1:g}")
    with np.errstate(over="ignore"):
        if not np.isfinite(u1 - u0):
            raise ValueError(
                f"`u1` - `u0` must be finite; got u0={u0:g}, u1={u1:g}, whose difference overflows"
            )
    return u0, u1


def _check_count(name: str, value: Any, low: int, high: int, hint: str = "") -> int:
    return check_int(name, value, low=low, high=high, hint=hint)


def _check_length(total: float, u0: float, u1: float) -> None:
    if not np.isfinite(total):
        raise ValueError(
            f"`curve` is too long on [u0, u1] = [{u0:g}, {u1:g}]: its arc length "
            "overflows the floating-point range"
        )


def _check_curve(curve: Any, need_derivative: bool) -> None:
    if not callable(curve):
        raise TypeError(f"`curve` must be callable as curve(u); got {type(curve).__name__}")
    if need_derivative and not callable(getattr(curve, "derivative", None)):
        raise TypeError(
            "`curve` must have a method derivative(u) returning dp/du; "
            f"{type(curve).__name__} has none (method='chord' builds a table without it)"
        )


def _evaluate(fn: Any, name: str, u: np.ndarray) -> np.ndarray:
    """Call ``fn`` on u of shape (m,) and return shape (m, d), checked."""
    raw = np.asarray(fn(u))
    if raw.dtype.kind not in "fiub":
        raise ValueError(f"`{name}` must return real numbers; got values of type {raw.dtype}")
    out = raw.astype(float, copy=False)
    m = u.shape[0]
    if out.shape == (m,):
        out = out[:, None]
    elif out.ndim != 2 or out.shape[0] != m:
        raise ValueError(
            f"`{name}` must return shape ({m},) or ({m}, d) for u of shape ({m},); got {out.shape}"
        )
    bad = ~np.isfinite(out).all(axis=1)
    if bad.any():
        raise ValueError(
            f"`{name}` must be finite; got {out[np.argmax(bad)]} at u = {u[np.argmax(bad)]:g}"
        )
    return out


def _speed(curve: Any, u: np.ndarray) -> np.ndarray:
    dp = _evaluate(curve.derivative, "curve.derivative", u)
    with np.errstate(over="ignore"):
        speed = np.linalg.norm(dp, axis=1)
    if not np.isfinite(speed).all():  # squares of components above about 1e154 overflow
        m = np.max(np.abs(dp), axis=1)
        scaled = dp / np.where(m > 0, m, 1.0)[:, None]
        with np.errstate(over="ignore"):
            speed = m * np.linalg.norm(scaled, axis=1)
    return speed


def _integrate_speed(curve: Any, a: np.ndarray, b: np.ndarray, order: int) -> np.ndarray:
    """Gauss-Legendre estimate of the arc length over each [a_j, b_j], shape (m,)."""
    x, w = _gauss_legendre(order)
    out = np.empty(a.shape)
    for sl in row_blocks(a.shape[0], order * _NODE_BYTES, _BLOCK_BUDGET):
        half = 0.5 * (b[sl] - a[sl])
        nodes = (0.5 * (b[sl] + a[sl]))[:, None] + half[:, None] * x
        out[sl] = half * (_speed(curve, nodes.ravel()).reshape(nodes.shape) @ w)
    return out


def arc_length(
    curve: Any,
    u0: float,
    u1: float,
    *,
    breakpoints: npt.ArrayLike | None = None,
    epsrel: float = 1e-12,
    limit: int = 200,
) -> float:
    """Length of ``curve`` between ``u0`` and ``u1`` by adaptive quadrature of its speed.

    .. math::

        s = \\int_{u_0}^{u_1} \\lVert \\mathbf{p}'(u) \\rVert \\, du

    evaluated with :func:`scipy.integrate.quad` (QUADPACK's adaptive Gauss-Kronrod rule).

    Parameters
    ----------
    curve : callable with ``derivative``
        The curve protocol of this module: ``curve.derivative(u)`` for u of shape (m,)
        returns dp/du of shape (m,) or (m, d).
    u0, u1 : float
        Parameter interval, ``u0 < u1``.
    breakpoints : array-like, optional
        Parameter values where p' may jump (the keys of a piecewise curve); passed to
        ``quad`` as ``points`` so no sub-interval straddles one.
    epsrel : float
        Relative accuracy asked of ``quad``.
    limit : int
        Largest number of sub-intervals ``quad`` may use.

    Returns
    -------
    float
        The arc length (units of p).

    Raises
    ------
    ValueError
        ``u0 >= u1``, non-finite values, or a derivative of the wrong shape.
    TypeError
        ``curve`` has no ``derivative`` method.

    Warns
    -----
    scipy.integrate.IntegrationWarning
        (stacklevel=2) when ``quad`` reports that it did not reach ``epsrel``.

    Examples
    --------
    >>> class Line:
    ...     def __call__(self, u): return np.stack([3 * u, 4 * u], axis=-1)
    ...     def derivative(self, u): return np.stack([3 + 0 * u, 4 + 0 * u], axis=-1)
    >>> round(arc_length(Line(), 0.0, 2.0), 12)
    10.0

    Taught in: chapters/03_motion_control.ipynb
    """
    u0, u1 = _check_interval(u0, u1)
    _check_curve(curve, need_derivative=True)
    epsrel = check_positive("epsrel", epsrel)
    if epsrel < _FINEST_EPSREL:
        raise ValueError(
            f"`epsrel` must be at least {_FINEST_EPSREL:.3g} (50 machine epsilons, "
            f"the most quad can be asked for); got {epsrel:g}"
        )
    limit = _check_count("limit", limit, 1, 100_000)
    points = None
    if breakpoints is not None:
        bp = as_finite_array("breakpoints", breakpoints, ndim=(0, 1)).ravel()
        points = np.unique(bp[(bp > u0) & (bp < u1)]) if bp.size else None

    def speed(u: float) -> float:
        return float(_speed(curve, np.array([u]))[0])

    with np.errstate(over="ignore", invalid="ignore"):
        result = integrate.quad(
            speed, u0, u1, epsabs=0.0, epsrel=epsrel, limit=limit, points=points, full_output=1
        )
    _check_length(result[0], u0, u1)
    if len(result) > 3:  # quad appends a message when it did not converge
        warnings.warn(
            f"arc_length: quad did not reach epsrel={epsrel:g}: {result[3]}",
            integrate.IntegrationWarning,
            stacklevel=2,
        )
    return float(result[0])


class ArcLengthTable:
    """A table of arc length at equally spaced parameter values, for fast s(u) and u(s).

    The table holds nodes :math:`u_i = u_0 + i (u_1 - u_0)/(N-1)`, i = 0..N-1, and the
    arc length :math:`s_i` from u_0 to each node. With ``method="chord"`` the lengths are
    those of the inscribed polyline, :math:`s_i = s_{i-1} + \\lVert p(u_i) - p(u_{i-1})
    \\rVert`, which are too short by O(h^2) for a table step h. With
    ``method="quadrature"`` (the default) each interval's length is a Gauss-Legendre sum
    of ``order`` speed samples, exact to rounding for a smooth curve and a fine table.

    Between nodes, :meth:`s` and :meth:`u` interpolate linearly (the two are exact
    inverses of each other); ``s(u, exact=True)`` and ``u(s, newton=True)`` use the
    quadrature lengths instead, and Newton-Raphson on s(u) - s = 0 from a guess within
    the bracketing table interval (see ``start`` in :meth:`u`):

    .. math::

        u_{k+1} = u_k - \\frac{s(u_k) - s}{\\lVert \\mathbf{p}'(u_k) \\rVert},

    kept inside the table interval that brackets the root (a step that leaves it, or a
    point where the speed vanishes, is replaced by bisection). The table search is
    np.searchsorted's binary search, or, where the table allows it, equal-width buckets
    holding one node each (two gathers per value, the same answer).

    Parameters
    ----------
    curve : callable
        The curve protocol (see the module docstring); ``derivative`` is needed for
        ``method="quadrature"``, for ``exact=True`` and for Newton refinement.
    u0, u1 : float
        Parameter interval, ``u0 < u1``.
    samples : int
        Number of table entries N (both ends included), 2 <= N <= :data:`MAX_SAMPLES`.
    method : {"quadrature", "chord"}
        How the table's lengths are computed.
    order : int
        Gauss-Legendre points per interval (1 to 64).
    breakpoints : array-like, optional
        Parameter values added to the table as extra nodes (where p' may jump, such as
        the keys of a piecewise curve), so that no quadrature interval straddles one.

    Attributes
    ----------
    u_nodes, s_nodes : ndarray, shape (N,) (read-only)
        The table.
    length : float
        ``s_nodes[-1]``, the curve's length according to the table.

    Raises
    ------
    ValueError
        ``u0 >= u1``; ``samples`` not an integer in [2, MAX_SAMPLES]; an unknown
        ``method``; a curve of zero length on [u0, u1]; curve values of the wrong shape
        or not finite.
    TypeError
        ``curve`` not callable, or no ``derivative`` where one is needed.

    References
    ----------
    Guenter, B. and Parent, R. (1990). Computing the arc length of parametric curves.
    IEEE Computer Graphics and Applications 10(3), 72-78.

    Examples
    --------
    >>> class Circle:  # radius 2, u in radians
    ...     def __call__(self, u): return 2 * np.stack([np.cos(u), np.sin(u)], axis=-1)
    ...     def derivative(self, u): return 2 * np.stack([-np.sin(u), np.cos(u)], axis=-1)
    >>> table = ArcLengthTable(Circle(), 0.0, np.pi, samples=100)
    >>> round(table.length, 12) == round(2 * np.pi, 12)
    True
    >>> round(float(table.u(np.pi, newton=True)), 12) == round(np.pi / 2, 12)
    True

    Taught in: chapters/03_motion_control.ipynb
    """

    def __init__(
        self,
        curve: Any,
        u0: float = 0.0,
        u1: float = 1.0,
        samples: int = 1000,
        *,
        method: str = "quadrature",
        order: int = 8,
        breakpoints: npt.ArrayLike | None = None,
    ) -> None:
        self.u0, self.u1 = _check_interval(u0, u1)
        self.samples = _check_count(
            "samples",
            samples,
            2,
            MAX_SAMPLES,
            "; raise sandbox.motion.arclength.MAX_SAMPLES to allow more",
        )
        self.method = check_choice(
            "method", method if isinstance(method, str) else repr(method), METHODS
        )
        self.order = _check_count("order", order, 1, 64)
        _check_curve(curve, need_derivative=self.method == "quadrature")
        self.curve = curve
        nodes = np.linspace(self.u0, self.u1, self.samples)
        if breakpoints is not None:
            bp = as_finite_array("breakpoints", breakpoints, ndim=(0, 1)).ravel()
            nodes = np.union1d(nodes, bp[(bp > self.u0) & (bp < self.u1)])
        with np.errstate(over="ignore", invalid="ignore"):
            if self.method == "chord":
                ds = np.linalg.norm(np.diff(_evaluate(curve, "curve", nodes), axis=0), axis=1)
            else:
                ds = _integrate_speed(curve, nodes[:-1], nodes[1:], self.order)
            s_nodes = np.concatenate([[0.0], np.cumsum(ds)])
        _check_length(s_nodes[-1], self.u0, self.u1)
        if not s_nodes[-1] > 0:
            raise ValueError(
                f"`curve` has zero length on [u0, u1] = [{self.u0:g}, {self.u1:g}]; "
                "a curve that does not move cannot be parameterized by arc length"
            )
        nodes.flags.writeable = False
        s_nodes.flags.writeable = False
        self.u_nodes, self.s_nodes = nodes, s_nodes
        self.length = float(s_nodes[-1])
        self._exact_nodes = s_nodes if self.method == "quadrature" else None
        self._node_speed: np.ndarray | None = None  # |p'(u_i)|, on the first Newton call
        du, ds = np.diff(nodes), np.diff(s_nodes)
        self._ds_du = ds / du
        self._du_ds = np.divide(du, ds, out=np.zeros_like(du), where=ds > 0)
        self._u_lookup, self._s_lookup = IntervalLookup(nodes), IntervalLookup(s_nodes)

    def __repr__(self) -> str:
        return (
            f"ArcLengthTable({self.u_nodes.shape[0]} entries on u in [{self.u0:g}, "
            f"{self.u1:g}], method={self.method!r}, length={self.length:.6g})"
        )

    def _quadrature_nodes(self) -> np.ndarray:
        """Arc length at the nodes by quadrature (the table itself unless method='chord')."""
        if self._exact_nodes is None:
            _check_curve(self.curve, need_derivative=True)
            ds = _integrate_speed(self.curve, self.u_nodes[:-1], self.u_nodes[1:], self.order)
            self._exact_nodes = np.concatenate([[0.0], np.cumsum(ds)])
        return self._exact_nodes

    def s(self, u: npt.ArrayLike, exact: bool = False) -> np.ndarray:
        """Arc length from u0 to ``u``.

        Parameters
        ----------
        u : array-like, any shape
            Parameter values in [u0, u1].
        exact : bool
            False: linear interpolation in the table (the inverse of ``u(s)``). True: the
            quadrature length at the node below plus Gauss-Legendre over the remainder.

        Returns
        -------
        ndarray, shape like ``u``

        Raises
        ------
        ValueError
            ``u`` outside [u0, u1] or not finite.
        """
        u = check_in_range("u", u, self.u0, self.u1)
        flat = u.ravel()
        i = self._u_lookup(flat)
        if check_flag("exact", exact):
            nodes = self._quadrature_nodes()
            out = nodes[i] + _integrate_speed(self.curve, self.u_nodes[i], flat, self.order)
        else:
            out = self.s_nodes[i] + (flat - self.u_nodes[i]) * self._ds_du[i]
        return out.reshape(u.shape)

    def u(
        self,
        s: npt.ArrayLike,
        newton: bool = False,
        tol: float = 1e-12,
        max_iter: int = 4,
        return_iterations: bool = False,
        start: str = "quadratic",
    ) -> np.ndarray | tuple[np.ndarray, np.ndarray]:
        """Parameter value at arc length ``s``: table search, linear interpolation, Newton.

        Parameters
        ----------
        s : array-like, any shape
            Arc lengths in [0, length].
        newton : bool
            Refine the table guess by Newton-Raphson on the quadrature arc length.
        tol : float
            Stop once |s(u) - s| <= tol * length (relative to the curve's length).
        max_iter : int
            Most Newton updates per value (>= 0).
        return_iterations : bool
            Also return the number of Newton updates used for each value.
        start : {"quadratic", "linear"}
            Newton's starting point. "linear": the table's linear interpolation (the
            textbook's). "quadratic" (default): the inverse of the quadratic
            s_i + a (u - u_i) + b (u - u_i)^2 with a the speed at the interval's left node
            and b matching the interval's length. It is exact where a curve starts or
            stops at rest (a keyframe track with zero end tangents), where Newton from
            the linear guess only halves its error per step because the speed vanishes.
            Either way a value within ``tol`` of a table node returns that node.

        Returns
        -------
        u : ndarray, shape like ``s``
        iterations : ndarray of int, shape like ``s``
            Only with ``return_iterations``; all zero without ``newton``.

        Raises
        ------
        ValueError
            ``s`` below 0 or beyond the curve's length, or not finite; bad ``tol``,
            ``max_iter`` or ``start``.

        Warns
        -----
        ConvergenceWarning
            (stacklevel=2) some values did not reach ``tol`` within ``max_iter`` updates.
        """
        s = as_finite_array("s", s)
        newton = check_flag("newton", newton)
        return_iterations = check_flag("return_iterations", return_iterations)
        tol = check_positive("tol", tol)  # checked even without Newton: NaN is never right
        max_iter = _check_count("max_iter", max_iter, 0, 1000)
        check_choice(
            "start", start if isinstance(start, str) else repr(start), ("quadratic", "linear")
        )
        flat = s.ravel()
        if flat.size and (flat.min() < 0 or flat.max() > self.length):
            k = int(np.flatnonzero((flat < 0) | (flat > self.length))[0])
            where = f" at index {k}" if s.ndim else ""
            raise ValueError(
                f"`s` must lie in [0, length] = [0, {self.length:.17g}]; got {flat[k]:.17g}"
                f"{where} ({'negative' if flat[k] < 0 else 'beyond the curve length'})"
            )
        i = self._s_lookup(flat)
        u = self.u_nodes[i] + (flat - self.s_nodes[i]) * self._du_ds[i]
        iterations = np.zeros(flat.shape, dtype=int)
        if newton:
            u, iterations, residual = self._newton(flat, u, i, tol, max_iter, start == "quadratic")
            failed = np.abs(residual) > tol * self.length
            if failed.any():
                warnings.warn(
                    f"Newton refinement reached tol={tol:g} for {flat.size - failed.sum()} of "
                    f"{flat.size} values in max_iter={max_iter}; largest residual "
                    f"{np.abs(residual).max() / self.length:.3g} of the length (raise "
                    "max_iter or use a larger table)",
                    ConvergenceWarning,
                    stacklevel=2,
                )
        u = u.reshape(s.shape)
        return (u, iterations.reshape(s.shape)) if return_iterations else u

    def _newton(
        self,
        s: np.ndarray,
        guess: np.ndarray,
        i: np.ndarray,
        tol: float,
        max_iter: int,
        quadratic: bool,
    ):
        """Safeguarded Newton on s(u) - s inside each value's bracketing interval."""
        exact = self._quadrature_nodes()
        j = i if exact is self.s_nodes else search_interval(exact, s)
        start = self.u_nodes[j]
        lo, hi = start.copy(), self.u_nodes[j + 1].copy()
        if quadratic:
            guess = self._quadratic_guess(s, j, exact)
        atol = tol * self.length
        # a value within tol of a node is that node (Newton is slow where the speed vanishes)
        guess = np.where(s - exact[j] <= atol, lo, np.where(exact[j + 1] - s <= atol, hi, guess))
        u = np.clip(guess, lo, hi)
        iterations = np.zeros(s.shape, dtype=int)
        residual = np.zeros(s.shape)
        active = np.arange(s.shape[0])
        for k in range(max_iter + 1):
            ua = u[active]
            r = exact[j[active]] + _integrate_speed(self.curve, start[active], ua, self.order)
            r -= s[active]
            residual[active] = r
            lo[active] = np.where(r < 0, ua, lo[active])
            hi[active] = np.where(r > 0, ua, hi[active])
            keep = np.abs(r) > atol
            active, ua, r = active[keep], ua[keep], r[keep]
            if k == max_iter or active.size == 0:
                break
            speed = _speed(self.curve, ua)
            with np.errstate(divide="ignore", invalid="ignore"):
                step = ua - r / speed
            a_lo, a_hi = lo[active], hi[active]
            ok = (speed > 0) & (step >= a_lo) & (step <= a_hi)
            u[active] = np.where(ok, step, 0.5 * (a_lo + a_hi))
            iterations[active] += 1
        return u, iterations, residual

    def _quadratic_guess(self, s: np.ndarray, j: np.ndarray, exact: np.ndarray) -> np.ndarray:
        """The inverse of s_j + a (u - u_j) + b (u - u_j)^2 on table interval j, with a the
        speed at u_j and b matching the interval's length: exact where a curve starts or
        stops at rest (see ``start`` in :meth:`u`)."""
        if self._node_speed is None:
            self._node_speed = _speed(self.curve, self.u_nodes)
        lo, hi = self.u_nodes[j], self.u_nodes[j + 1]
        h, ds, a = hi - lo, exact[j + 1] - exact[j], self._node_speed[j]
        # The root x in [0, h] of a x + b x^2 = r with b = (ds - a h) / h^2, written in
        # the fraction y = x / h of the interval so that no h^2 can over- or underflow:
        # alpha y + (1 - alpha) y^2 = rho with alpha = a h / ds and rho = r / ds.
        positive = ds > 0
        safe = np.where(positive, ds, 1.0)
        alpha = np.where(positive, a * h / safe, 1.0)
        rho = np.where(positive, (s - exact[j]) / safe, 0.0)
        # the discriminant is >= 0 for rho in [0, 1]
        root = np.sqrt(np.maximum(alpha * alpha + 4 * (1 - alpha) * rho, 0.0))
        y = np.divide(2 * rho, alpha + root, out=np.zeros_like(rho), where=alpha + root > 0)
        return lo + h * y
