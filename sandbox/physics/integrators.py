"""Time integrators for y' = f(t, y): explicit, implicit and symplectic Euler, midpoint, RK4.

§17.5 propagates a solution in steps of Δt: an *explicit* scheme computes the new value from
known ones only, an *implicit* scheme solves a system of equations at every step. On the
test problem y' = -λy (λ > 0) explicit Euler multiplies by (1 - λΔt) each step and blows up
once Δt > 2/λ, while backward Euler multiplies by 1/(1 + λΔt) and is stable for every Δt
(that holds for backward Euler on linear problems like these, not for every implicit scheme).
On a spring-mass oscillator explicit Euler gains energy, implicit Euler loses it and
symplectic (semi-implicit) Euler keeps it bounded. The midpoint method (order 2) and the
classical Runge-Kutta method (order 4) go beyond the section.

An unstable run never hands NaN on: :func:`integrate` raises :class:`UnstableStepError`
(naming the step, the time, Δt and, when given, the Δt limit) as soon as a state is
non-finite or the energy grows past a bound.

Conventions: ``times`` (n,) strictly increasing, one step per interval; a state ``y`` has any
shape, ``f(t, y)`` returns the same shape; a Jacobian acts on the flattened state.

Taught in: chapters/10_physics.ipynb
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ..checks import as_finite_array, check_choice, check_positive, check_strictly_increasing

__all__ = [
    "MAX_STATES",
    "METHODS",
    "OdeProblem",
    "UnstableStepError",
    "decay",
    "integrate",
    "oscillator_stability_limit",
    "spring_oscillator",
    "stability_limit",
]

MAX_STATES = 20_000_000
"""Most numbers (len(times) x y0.size) :func:`integrate` returns; raise it
(``sandbox.physics.integrators.MAX_STATES = ...``) on purpose."""

METHODS = ("explicit_euler", "implicit_euler", "symplectic_euler", "midpoint", "rk4")
"""The methods :func:`integrate` knows, in the order the chapter meets them."""

Rhs = Callable[[float, np.ndarray], npt.ArrayLike]
Jacobian = Callable[[float, np.ndarray], npt.ArrayLike]

_NEWTON_ITERATIONS = 50
_NEWTON_TOL = 1e-12


class UnstableStepError(ArithmeticError):
    """A run that blew up: a non-finite state, or energy grown past the allowed bound.

    Attributes: ``step`` (index of the step that failed, 1-based), ``t`` (the time reached),
    ``dt`` (that step's Δt) and ``limit`` (the Δt limit if the caller gave one, else None).
    """

    def __init__(self, message: str, step: int, t: float, dt: float, limit: float | None):
        super().__init__(message)
        self.step, self.t, self.dt, self.limit = step, t, dt, limit


@dataclass(frozen=True)
class OdeProblem:
    """A test problem with a closed form: ``f(t, y)``, its ``jacobian(t, y)``, ``exact(t, y0)``
    (states at the times ``t``, shape (len(t), *y0.shape)) and an ``energy(y)`` or None."""

    f: Rhs
    jacobian: Jacobian
    exact: Callable[[npt.ArrayLike, npt.ArrayLike], np.ndarray]
    energy: Callable[[np.ndarray], float] | None = None


def decay(lam: float) -> OdeProblem:
    """Exponential decay y' = -λy, the linear test problem of stability.

    .. math:: y(t) = y_0 e^{-\\lambda t}

    Parameters
    ----------
    lam : float
        Rate λ > 0 (1/s).

    Returns
    -------
    OdeProblem
        Works on states of any shape; no energy.

    Examples
    --------
    >>> p = decay(2.0)
    >>> p.exact([0.0, 0.5], [1.0]).round(6).tolist()
    [[1.0], [0.367879]]

    Taught in: chapters/10_physics.ipynb
    """
    rate = check_positive("lam", lam)

    def exact(t: npt.ArrayLike, y0: npt.ArrayLike) -> np.ndarray:
        tt = np.asarray(t, dtype=float)
        start = np.asarray(y0, dtype=float)
        return np.exp(-rate * tt).reshape(tt.shape + (1,) * start.ndim) * start

    return OdeProblem(
        f=lambda t, y: -rate * y,
        jacobian=lambda t, y: -rate * np.eye(np.size(y)),
        exact=exact,
    )


def spring_oscillator(k: float, m: float) -> OdeProblem:
    """Undamped spring-mass oscillator x'' = -(k/m) x with state [x, v].

    .. math::

        x(t) = x_0 \\cos \\omega t + \\frac{v_0}{\\omega} \\sin \\omega t, \\quad
        \\omega = \\sqrt{k / m}, \\quad E = \\tfrac12 m v^2 + \\tfrac12 k x^2

    Parameters
    ----------
    k : float
        Spring constant k > 0 (N/m).
    m : float
        Mass m > 0 (kg).

    Returns
    -------
    OdeProblem
        States of shape (2,): position then velocity (the split
        ``symplectic_euler`` expects); ``energy`` is conserved by the exact flow.

    Examples
    --------
    >>> p = spring_oscillator(4.0, 1.0)
    >>> p.exact([0.0, np.pi / 4], [1.0, 0.0]).round(6).tolist()
    [[1.0, 0.0], [0.0, -2.0]]
    >>> p.energy(np.array([1.0, 0.0]))
    2.0

    Taught in: chapters/10_physics.ipynb
    """
    stiffness = check_positive("k", k)
    mass = check_positive("m", m)
    omega = np.sqrt(stiffness / mass)
    matrix = np.array([[0.0, 1.0], [-(omega**2), 0.0]])

    def exact(t: npt.ArrayLike, y0: npt.ArrayLike) -> np.ndarray:
        tt = np.asarray(t, dtype=float)[..., None]
        x0, v0 = as_finite_array("y0", y0, ndim=1, last_axis=2)
        c, s = np.cos(omega * tt), np.sin(omega * tt)
        return np.concatenate([x0 * c + v0 / omega * s, -x0 * omega * s + v0 * c], axis=-1)

    def energy(y: np.ndarray) -> float:
        return float(0.5 * mass * y[1] ** 2 + 0.5 * stiffness * y[0] ** 2)

    return OdeProblem(
        f=lambda t, y: matrix @ y, jacobian=lambda t, y: matrix, exact=exact, energy=energy
    )


def _rk4_real_limit() -> float:
    """Largest z with |1 - z + z²/2 - z³/6 + z⁴/24| <= 1: where RK4's factor returns to 1."""
    roots = np.roots([1 / 24, -1 / 6, 1 / 2, -1])  # (R(z) - 1) / z = 0
    return float(min(r.real for r in roots if abs(r.imag) < 1e-9))


def stability_limit(method: str, lam: float) -> float:
    """Largest stable Δt of ``method`` on y' = -λy: the step's factor R(λΔt) has |R| <= 1.

    explicit Euler R = 1 - z and midpoint R = 1 - z + z²/2: Δt <= 2/λ; RK4: Δt <= 2.7853/λ;
    implicit Euler R = 1/(1 + z): every Δt (returns ``inf``).

    Parameters
    ----------
    method : {"explicit_euler", "implicit_euler", "midpoint", "rk4"}
        ("symplectic_euler" needs a position-velocity state: see
        :func:`oscillator_stability_limit`.)
    lam : float
        Rate λ > 0.

    Returns
    -------
    float
        Δt limit in seconds.

    Examples
    --------
    >>> stability_limit("explicit_euler", 4.0)
    0.5

    Taught in: chapters/10_physics.ipynb
    """
    rate = check_positive("lam", lam)
    check_choice("method", method, ("explicit_euler", "implicit_euler", "midpoint", "rk4"))
    scaled = {"explicit_euler": 2.0, "implicit_euler": np.inf, "midpoint": 2.0}
    return float((scaled[method] if method in scaled else _rk4_real_limit()) / rate)


def oscillator_stability_limit(method: str, omega: float) -> float:
    """Largest Δt at which ``method`` keeps an undamped oscillator of frequency ω bounded.

    symplectic Euler: Δt < 2/ω; RK4: Δt <= 2√2/ω (it still loses a little energy); implicit
    Euler: every Δt (energy decays); explicit Euler and midpoint: none (energy grows at
    every Δt > 0; returns 0).

    Parameters
    ----------
    method : one of :data:`METHODS`
    omega : float
        Angular frequency ω = sqrt(k/m) > 0 (rad/s).

    Returns
    -------
    float
        Δt limit in seconds (0: unstable at every step; inf: stable at every step).

    Examples
    --------
    >>> oscillator_stability_limit("symplectic_euler", 10.0)
    0.2

    Taught in: chapters/10_physics.ipynb
    """
    w = check_positive("omega", omega)
    check_choice("method", method, METHODS)
    scaled = {
        "explicit_euler": 0.0,
        "midpoint": 0.0,
        "implicit_euler": np.inf,
        "symplectic_euler": 2.0,
        "rk4": 2.0 * np.sqrt(2.0),
    }
    return float(scaled[method] / w)


def _newton_jacobian(f: Rhs, t: float, z: np.ndarray, fz: np.ndarray) -> np.ndarray:
    """Forward-difference Jacobian of f at z over the flattened state, one column per entry."""
    flat = z.ravel()
    columns = np.empty((flat.size, flat.size))
    for j in range(flat.size):
        h = np.sqrt(np.finfo(float).eps) * max(1.0, abs(flat[j]))
        moved = flat.copy()
        moved[j] += h
        columns[:, j] = (np.asarray(f(t, moved.reshape(z.shape)), dtype=float) - fz).ravel() / h
    return columns


def _implicit_euler_step(
    f: Rhs, jacobian: Jacobian | None, t: float, y: np.ndarray, dt: float
) -> np.ndarray:
    """Solve z = y + dt f(t + dt, z) by Newton's method, starting from z = y."""
    z = y.copy()
    eye = np.eye(y.size)
    for _ in range(_NEWTON_ITERATIONS):
        fz = np.asarray(f(t + dt, z), dtype=float)
        residual = (z - y - dt * fz).ravel()
        if not np.isfinite(residual).all():
            return residual.reshape(y.shape)  # reported as non-finite by the caller
        J = (
            np.asarray(jacobian(t + dt, z), dtype=float).reshape(y.size, y.size)
            if jacobian is not None
            else _newton_jacobian(f, t + dt, z, fz)
        )
        delta = np.linalg.solve(eye - dt * J, residual).reshape(y.shape)
        z = z - delta
        if np.linalg.norm(delta) <= _NEWTON_TOL * (1.0 + np.linalg.norm(z)):
            return z
    raise UnstableStepError(
        f"implicit Euler: Newton's method did not converge in {_NEWTON_ITERATIONS} iterations "
        f"at t = {t + dt:g} (dt = {dt:g}); use a smaller dt or pass a `jacobian`",
        0,
        t + dt,
        dt,
        None,
    )


def _symplectic_euler_step(f: Rhs, t: float, y: np.ndarray, dt: float) -> np.ndarray:
    """v += dt a(t, x, v), then x += dt x'(t, x, v_new): first half positions, second velocities."""
    half = y.shape[0] // 2
    rate = np.asarray(f(t, y), dtype=float)
    kicked = y.copy()
    kicked[half:] = y[half:] + dt * rate[half:]
    drift = np.asarray(f(t, kicked), dtype=float)
    kicked[:half] = y[:half] + dt * drift[:half]
    return kicked


def _step(
    method: str, f: Rhs, jacobian: Jacobian | None, t: float, y: np.ndarray, dt: float
) -> np.ndarray:
    """One step of ``method`` from (t, y) over dt."""
    if method == "explicit_euler":
        return y + dt * np.asarray(f(t, y), dtype=float)
    if method == "implicit_euler":
        return _implicit_euler_step(f, jacobian, t, y, dt)
    if method == "symplectic_euler":
        return _symplectic_euler_step(f, t, y, dt)
    k1 = np.asarray(f(t, y), dtype=float)
    if method == "midpoint":
        return y + dt * np.asarray(f(t + dt / 2, y + dt / 2 * k1), dtype=float)
    k2 = np.asarray(f(t + dt / 2, y + dt / 2 * k1), dtype=float)
    k3 = np.asarray(f(t + dt / 2, y + dt / 2 * k2), dtype=float)
    k4 = np.asarray(f(t + dt, y + dt * k3), dtype=float)
    return y + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)


def _check_inputs(
    f: object, y0: npt.ArrayLike, times: npt.ArrayLike, method: str, jacobian: object
) -> tuple[np.ndarray, np.ndarray]:
    """Validated (y0, times) for :func:`integrate`."""
    if not callable(f):
        raise ValueError(f"`f` must be a callable f(t, y); got {type(f).__name__}")
    if jacobian is not None and not callable(jacobian):
        raise ValueError(f"`jacobian` must be None or a callable; got {type(jacobian).__name__}")
    check_choice("method", method, METHODS)
    y = as_finite_array("y0", y0)
    t = as_finite_array("times", times, ndim=1)
    if t.size < 1:
        raise ValueError("`times` must hold at least one time; got none")
    check_strictly_increasing("times", t)
    if method == "symplectic_euler" and (y.ndim == 0 or y.shape[0] % 2):
        raise ValueError(
            "`y0` must hold positions then velocities along its first axis (an even length) "
            f"for symplectic_euler; got shape {y.shape}"
        )
    if t.size * max(y.size, 1) > MAX_STATES:
        raise ValueError(
            f"len(times) x y0.size = {t.size * y.size:,} exceeds MAX_STATES = {MAX_STATES:,}; "
            "raise sandbox.physics.integrators.MAX_STATES on purpose"
        )
    return y, t


def integrate(
    f: Rhs,
    y0: npt.ArrayLike,
    times: npt.ArrayLike,
    method: str = "rk4",
    jacobian: Jacobian | None = None,
    *,
    energy: Callable[[np.ndarray], float] | None = None,
    max_energy_growth: float = 10.0,
    dt_limit: float | None = None,
) -> np.ndarray:
    """States of y' = f(t, y) at ``times``, one step of ``method`` per interval.

    ======================  ===============================================  =====
    method                  step from y_n over Δt                             order
    ======================  ===============================================  =====
    ``explicit_euler``      y_n + Δt f(t_n, y_n)                              1
    ``implicit_euler``      solves y = y_n + Δt f(t_n + Δt, y) (Newton)       1
    ``symplectic_euler``    v += Δt a(t_n, x, v); then x += Δt v              1
    ``midpoint``            y_n + Δt f(t_n + Δt/2, y_n + Δt/2 f(t_n, y_n))    2
    ``rk4``                 classical Runge-Kutta, four stages                4
    ======================  ===============================================  =====

    Parameters
    ----------
    f : callable
        ``f(t, y)`` returning dy/dt, the shape of ``y``.
    y0 : array-like, any shape
        State at ``times[0]``. For ``symplectic_euler`` its first axis holds positions then
        velocities (first half x, second half v, so ``[x, v]`` or shape (2, n, 3)), and
        ``f`` returns [x', v'] with x' = v (the velocity part a(t, x, v) is the acceleration).
    times : array-like, shape (n,)
        Strictly increasing; Δt_i = times[i+1] - times[i] > 0.
    method : one of :data:`METHODS`
    jacobian : callable, optional
        ``jacobian(t, y)``: df/dy over the flattened state, shape (y0.size, y0.size), used by
        ``implicit_euler``'s Newton iterations; without it a forward-difference Jacobian.
    energy : callable, optional
        ``energy(y) -> float``; the run stops when it exceeds ``max_energy_growth`` times
        its start (plus a tiny floor for a zero start).
    max_energy_growth : float
        Allowed growth factor of ``energy`` (> 1).
    dt_limit : float, optional
        The known Δt limit (from :func:`stability_limit` say), quoted in the error.

    Returns
    -------
    ndarray, shape (n, *y0.shape)
        ``out[i]`` is the state at ``times[i]``; ``out[0] == y0``.

    Raises
    ------
    ValueError
        ``f`` or ``jacobian`` not callable, unknown ``method``, non-finite ``y0`` or
        ``times``, ``times`` not strictly increasing (a Δt <= 0), an odd first axis for
        ``symplectic_euler``, more than :data:`MAX_STATES` numbers.
    UnstableStepError
        A state became non-finite, the energy grew past its bound, or Newton's method did
        not converge; never a NaN result.

    Examples
    --------
    >>> p = decay(1.0)
    >>> integrate(p.f, [1.0], [0.0, 0.5, 1.0], "explicit_euler").ravel().tolist()
    [1.0, 0.5, 0.25]
    >>> integrate(p.f, [1.0], [0.0, 3.0], "explicit_euler").ravel().tolist()  # past 2 / lam
    [1.0, -2.0]

    Taught in: chapters/10_physics.ipynb
    """
    y, t = _check_inputs(f, y0, times, method, jacobian)
    growth = check_positive("max_energy_growth", max_energy_growth)
    limit = None if dt_limit is None else check_positive("dt_limit", dt_limit)
    if energy is not None and not callable(energy):
        raise ValueError(f"`energy` must be None or a callable; got {type(energy).__name__}")
    bound = None if energy is None else growth * float(energy(y)) + 1e-300
    out = np.empty((t.size, *y.shape))
    out[0] = y
    for i in range(1, t.size):
        dt = float(t[i] - t[i - 1])
        try:
            with np.errstate(all="ignore"):
                y = _step(method, f, jacobian, float(t[i - 1]), y, dt)
        except UnstableStepError as exc:
            exc.step = i
            raise
        if not np.isfinite(y).all():
            _unstable("the state became non-finite", i, t[i], dt, limit)
        if bound is not None and energy is not None and float(energy(y)) > bound:
            _unstable(f"the energy grew past {growth:g} times its start", i, t[i], dt, limit)
        out[i] = y
    return out


def _unstable(what: str, step: int, t: float, dt: float, limit: float | None) -> None:
    """Raise :class:`UnstableStepError` with the step, the time, Δt and the limit if known."""
    hint = f" (the stable limit is dt <= {limit:.4g})" if limit is not None else ""
    raise UnstableStepError(
        f"unstable run: {what} at step {step} (t = {float(t):g}) with dt = {dt:g}{hint}; "
        "use a smaller dt or an implicit method",
        step,
        float(t),
        dt,
        limit,
    )
