"""Follow-through and overlapping action: a damped spring chain dragged by a lead point.

Point masses joined by damped springs hang off a lead point (a head, a hand): they lag
behind it while it moves and keep moving after it stops (§17.1). The chain is integrated by
semi-implicit Euler, whose stable time step is known in closed form for the linearised
chain.

Conventions: right-handed, y-up, seconds; positions (..., 3).

Taught in: chapters/01_principles.ipynb
"""

from __future__ import annotations

import warnings

import numpy as np
import numpy.typing as npt

from ..checks import as_finite_array, check_flag, check_int, check_positive
from ._guards import check_frame_count, row_lengths_scaled, unit_rows_scaled

__all__ = ["MAX_FRAMES", "StabilityWarning", "spring_chain", "spring_chain_max_dt"]

MAX_FRAMES = 1_000_000
"""Most positions (steps x points) :func:`spring_chain` produces; raise it
(``sandbox.principles.follow_through.MAX_FRAMES = ...``) on purpose."""


class StabilityWarning(UserWarning):
    """A time step close to the stability limit of an explicit integrator (chapter 01)."""


def spring_chain_max_dt(
    n_masses: int, stiffness: float, damping: float, mass: float, drag: float = 0.0
) -> float:
    """Largest stable step of semi-implicit Euler for :func:`spring_chain`, linearised at rest.

    Along its axis the chain (one end driven, one free) has the stiffness matrix
    (k/m) A with A = tridiag(-1, 2, -1) except A_NN = 1, whose eigenvalues are
    :math:`\\lambda_j = 4 \\sin^2 \\frac{(2j - 1)\\pi}{2(2N + 1)}`. A mode with
    :math:`\\omega^2 = \\lambda k / m` and damping rate :math:`\\gamma = (\\lambda c + c_d) / m`
    stays bounded under v += dt a(x, v); x += dt v exactly when
    :math:`\\omega^2 dt^2 + 2 \\gamma\\, dt < 4`; the highest mode binds:

    .. math::

        dt_{max} = \\frac{4}{\\gamma + \\sqrt{\\gamma^2 + 4 \\omega^2}}.

    Parameters
    ----------
    n_masses : int
        Number of point masses N >= 1.
    stiffness, damping, mass, drag : float
        Spring constant k > 0, spring damping c >= 0, mass per point m > 0, air drag
        c_d >= 0, as in :func:`spring_chain`.

    Returns
    -------
    float
        dt_max in seconds (the undamped limit is 2 / omega_max).

    Examples
    --------
    >>> round(spring_chain_max_dt(1, 100.0, 0.0, 1.0), 12)  # 2 / sqrt(k / m)
    0.2

    Taught in: chapters/01_principles.ipynb
    """
    n_masses = check_int("n_masses", n_masses, low=1)
    k = check_positive("stiffness", stiffness)
    c = check_positive("damping", damping, strict=False)
    m = check_positive("mass", mass)
    cd = check_positive("drag", drag, strict=False)
    lam = 4 * np.sin((2 * n_masses - 1) * np.pi / (2 * (2 * n_masses + 1))) ** 2
    # 4 / (gamma + sqrt(gamma^2 + 4 omega^2)) written with hypot and sqrt(k / m), so that
    # extreme values give 0 (no stable step) instead of overflowing in the squares
    with np.errstate(over="ignore"):
        omega = np.sqrt(lam) * (np.sqrt(k) / np.sqrt(m))
        gamma = (lam * c + cd) / m
        return float(4.0 / (gamma + np.hypot(gamma, 2 * omega)))


def spring_chain(
    lead: npt.ArrayLike,
    dt: float,
    *,
    n_masses: int = 6,
    rest_length: float = 0.1,
    stiffness: float = 80.0,
    damping: float = 0.1,
    mass: float = 0.05,
    drag: float = 0.05,
    gravity: npt.ArrayLike = (0.0, -9.81, 0.0),
    direction: npt.ArrayLike = (0.0, -1.0, 0.0),
    check_stability: bool = True,
) -> np.ndarray:
    """A damped spring chain dragged by a lead point: follow-through and overlapping action.

    Point masses 1..N hang off the lead point 0 (a head, say), each joined to the one
    before by a spring of rest length L with stiffness k and damping c on the relative
    velocity along it; each feels gravity and an air drag -c_d v. With
    :math:`\\mathbf d = \\mathbf p_j - \\mathbf p_{j-1}`,
    :math:`\\hat{\\mathbf d} = \\mathbf d / |\\mathbf d|`, the spring pushes mass j by

    .. math::

        \\mathbf f = -\\left[k(|\\mathbf d| - L) + c\\,(\\mathbf v_j - \\mathbf v_{j-1}) \\cdot
        \\hat{\\mathbf d}\\right] \\hat{\\mathbf d}

    and mass j-1 by -f. The lead follows its trajectory exactly (its velocity by finite
    differences); the masses are integrated by semi-implicit (symplectic) Euler with
    the explicit step dt: v += dt f / m, then p += dt v. The chain starts straight along
    ``direction``, at rest: in its static sag when ``direction`` is along gravity (each
    spring stretched by the weight it carries, so a still lead leaves it still), at rest
    length otherwise. Stiff springs need small steps (see :func:`spring_chain_max_dt`):
    sample the lead finely and keep every few frames.

    Parameters
    ----------
    lead : array-like, shape (n, 3)
        Positions of the lead point at t = 0, dt, ..., (n - 1) dt; n >= 2.
    dt : float
        Time step (s), > 0.
    n_masses : int
        Number of point masses N >= 1.
    rest_length, stiffness, damping, mass, drag : float
        L > 0, k > 0, c >= 0, m > 0 (per mass), c_d >= 0.
    gravity : array-like, shape (3,)
        Acceleration of gravity (y-up); zero for a chain with no preferred direction.
    direction : array-like, shape (3,)
        Direction from the lead along which the chain starts.
    check_stability : bool
        Compare dt with :func:`spring_chain_max_dt`: raise at or above it, warn above
        80 % of it. False skips the check (to show the blow-up).

    Returns
    -------
    ndarray, shape (n, N + 1, 3)
        Positions per step; index 0 along the second axis is the lead.

    Raises
    ------
    ValueError
        Bad shapes or values; dt at or above the stability limit; too many frames.

    Warns
    -----
    StabilityWarning
        (stacklevel=2) dt above 80 % of the limit, where large stretches may still diverge.

    Examples
    --------
    >>> lead = np.zeros((50, 3))  # a still head: the hair stays as it hangs
    >>> out = spring_chain(lead, 1 / 60, gravity=(0, 0, 0))
    >>> bool(np.allclose(out[-1, 1:, 1], -0.1 * np.arange(1, 7)))
    True

    Taught in: chapters/01_principles.ipynb
    """
    lead = as_finite_array("lead", lead, ndim=2, last_axis=3)
    if lead.shape[0] < 2:
        raise ValueError(f"`lead` must hold at least 2 positions; got {lead.shape[0]}")
    dt = check_positive("dt", dt)
    L = check_positive("rest_length", rest_length)
    k, m = check_positive("stiffness", stiffness), check_positive("mass", mass)
    c = check_positive("damping", damping, strict=False)
    cd = check_positive("drag", drag, strict=False)
    g = as_finite_array("gravity", gravity, ndim=1, last_axis=3)
    direction = as_finite_array("direction", direction, ndim=1, last_axis=3)
    if not np.any(direction != 0):
        raise ValueError(f"`direction` must be non-zero; got {direction.tolist()}")
    limit = spring_chain_max_dt(n_masses, k, c, m, cd)
    if check_flag("check_stability", check_stability):
        _check_step(dt, limit)
    n = lead.shape[0]
    check_frame_count(
        n * (n_masses + 1),
        MAX_FRAMES,
        "spring_chain (steps x points)",
        "use fewer `lead` positions or fewer `n_masses`",
        "sandbox.principles.follow_through.MAX_FRAMES",
    )
    # Huge values, or a diverging chain when the stability check is off, overflow: the
    # motion is computed quietly and refused at the end if it left the floating-point range.
    with np.errstate(over="ignore", invalid="ignore"):
        out = _integrate_chain(lead, dt, n_masses, L, k, c, m, cd, g, unit_rows_scaled(direction))
    if not np.isfinite(out).all():
        step = int(np.argwhere(~np.isfinite(out))[0][0])
        raise ValueError(
            f"the chain's motion overflows the floating-point range at step {step}: "
            "it diverges (`dt` at or above the stability limit "
            f"{limit:.4g} s) or `lead`, `rest_length`, `mass` or `gravity` is too "
            "large for `stiffness`"
        )
    return out


def _check_step(dt: float, limit: float) -> None:
    """Refuse a step at or above the stability limit; warn above 80 % of it (for the caller
    of :func:`spring_chain`, hence stacklevel=3)."""
    if dt >= limit:
        raise ValueError(
            f"`dt` = {dt:g} s is too large: semi-implicit Euler is unstable for this "
            f"chain at dt >= {limit:.4g} s; use a smaller dt, softer springs or "
            "heavier masses"
        )
    if dt > 0.8 * limit:
        warnings.warn(
            f"`dt` = {dt:g} s is above 80 % of the stability limit {limit:.4g} s; "
            "large stretches may still diverge",
            StabilityWarning,
            stacklevel=3,
        )


def _integrate_chain(lead, dt, n_masses, L, k, c, m, cd, g, unit) -> np.ndarray:
    """The semi-implicit Euler loop of :func:`spring_chain` on checked arguments."""
    n = lead.shape[0]
    lead_v = np.gradient(lead, dt, axis=0)
    out = np.empty((n, n_masses + 1, 3))
    out[:, 0] = lead
    spacing = np.full(n_masses, L)
    weight = row_lengths_scaled(g)
    if weight > 0 and np.isclose(unit @ g, weight, rtol=1e-12, atol=0):
        spacing += m * weight * np.arange(n_masses, 0, -1) / k  # the static sag
    p = lead[0] + np.cumsum(spacing)[:, None] * unit
    v = np.zeros_like(p)
    out[0, 1:] = p
    for i in range(n - 1):
        prev_p = np.concatenate([lead[i][None], p[:-1]])
        prev_v = np.concatenate([lead_v[i][None], v[:-1]])
        d = p - prev_p
        length = np.linalg.norm(d, axis=1, keepdims=True)  # NaN once diverged: refused after
        unit = d / np.where(length > 0, length, 1.0)
        along = np.sum((v - prev_v) * unit, axis=1, keepdims=True)
        f = -(k * (length - L) + c * along) * unit  # on mass j from spring j
        force = f + m * g - cd * v
        force[:-1] -= f[1:]  # spring j + 1 pulls mass j the other way
        v = v + dt * force / m
        p = p + dt * v
        out[i + 1, 1:] = p
    return out
