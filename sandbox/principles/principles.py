"""Principles of animation as computations: squash and stretch, a bouncing ball,
follow-through with a damped spring chain, and anticipation / action / follow-through.

The traditional principles (Lasseter 1987; §17.1 of *Fundamentals of Computer
Graphics*) are artists' rules of thumb; several have a mechanical core to switch on and off:

- squash and stretch: a volume-preserving scale along the direction of motion;
- a bouncing ball whose timing follows from gravity and a coefficient of restitution;
- overlapping action: a chain of point masses on damped springs, dragged by a lead
  point, lags behind it and keeps moving after it stops;
- anticipation, action and follow-through as three eased phases of one motion.

Conventions: right-handed, y-up, seconds; positions and velocities (..., 3); rotations as
unit quaternions scalar-first [s, x, y, z] (Hamilton product), active on column vectors.

Taught in: chapters/01_principles.ipynb
"""

from __future__ import annotations

import warnings
from typing import NamedTuple

import numpy as np
import numpy.typing as npt

from ..checks import (
    as_finite_array,
    check_choice,
    check_flag,
    check_in_range,
    check_int,
    check_positive,
)
from ..rotations.quaternion import check_quat
from .easing import EASINGS

__all__ = [
    "MAX_FRAMES",
    "BallTrajectory",
    "StabilityWarning",
    "ThreePhaseMotion",
    "bouncing_ball",
    "deformation_matrix",
    "exaggerate",
    "quat_aligning_y",
    "spring_chain",
    "spring_chain_max_dt",
    "squash_stretch",
    "three_phase_motion",
]

MAX_FRAMES = 1_000_000
"""Most frames a generator here produces; raise it (``sandbox.principles.principles.MAX_FRAMES``) on purpose."""


class StabilityWarning(UserWarning):
    """A time step close to the stability limit of an explicit integrator (chapter 01)."""


def _check_frames(count: float, what: str, advice: str = "use a larger `dt`") -> None:
    count = float(count)
    if not count <= MAX_FRAMES:  # also refuses a count that overflowed to inf
        shown = (
            f"{count:,.0f}"
            if count < 1e15
            else f"about {count:.3g}"
            if np.isfinite(count)
            else "more than can be counted"
        )
        raise ValueError(
            f"{what} would produce {shown} frames, more than the limit "
            f"{MAX_FRAMES:,}; {advice} or raise sandbox.principles.principles.MAX_FRAMES"
        )


def _finite(result: np.ndarray, names: str, what: str) -> np.ndarray:
    """Return ``result``, or raise if it overflowed although the inputs were finite."""
    if not np.isfinite(result).all():
        raise ValueError(f"{names} must be smaller: {what} overflows the floating-point range")
    return result


def _direction(a: np.ndarray) -> np.ndarray:
    """a / |a| along the last axis for non-zero rows, without squaring huge or tiny values."""
    m = np.max(np.abs(a), axis=-1, keepdims=True)
    scaled = a / np.where(m > 0, m, 1.0)
    return scaled / np.linalg.norm(scaled, axis=-1, keepdims=True)


def _length(a: np.ndarray) -> np.ndarray:
    """|a| along the last axis without overflow in the squares (inf only beyond the range)."""
    m = np.max(np.abs(a), axis=-1)
    safe = np.where(m > 0, m, 1.0)
    with np.errstate(over="ignore"):
        return m * np.linalg.norm(a / safe[..., None], axis=-1)


def quat_aligning_y(direction: npt.ArrayLike) -> np.ndarray:
    """Shortest-arc rotations taking the local y axis onto ``direction``.

    For a unit direction a with cos(theta) = a_y, the rotation axis is y x a / |y x a|:

    .. math::

        q = \\left[\\cos\\tfrac{\\theta}{2},\\;
            \\sin\\tfrac{\\theta}{2} \\frac{(a_z, 0, -a_x)}{\\sqrt{a_x^2 + a_z^2}}\\right],
        \\qquad \\cos\\tfrac{\\theta}{2} = \\sqrt{\\tfrac{1 + a_y}{2}},

    computed from whichever half-angle is the larger, so that directions near +y and -y
    stay accurate; for a = -y (no unique axis) it is the half turn about x, [0, 1, 0, 0].

    Parameters
    ----------
    direction : array-like, shape (..., 3)
        Non-zero directions (normalised here).

    Returns
    -------
    ndarray, shape (..., 4)
        Unit quaternions [s, x, y, z].

    Raises
    ------
    ValueError
        Wrong shape, non-finite values or a zero direction.

    Examples
    --------
    >>> quat_aligning_y([1.0, 0.0, 0.0]).round(12).tolist()  # -90 degrees about z
    [0.707106781187, 0.0, 0.0, -0.707106781187]

    Taught in: chapters/01_principles.ipynb
    """
    a = as_finite_array("direction", direction, last_axis=3)
    zero = ~np.any(a != 0, axis=-1)
    if zero.any():
        raise ValueError(
            "`direction` must be non-zero; got a zero vector at index "
            f"{np.argwhere(zero)[0].tolist()}"
        )
    a = _direction(a)  # scaled before squaring: huge and tiny directions stay exact
    ax, ay, az = a[..., 0], a[..., 1], a[..., 2]
    side = np.hypot(ax, az)  # sin(theta)
    cos_half = np.sqrt(np.clip((1 + ay) / 2, 0, 1))
    sin_half = np.sqrt(np.clip((1 - ay) / 2, 0, 1))
    upper = ay >= 0  # use whichever half-angle is >= 1/sqrt(2) and derive the other from it
    w = np.where(upper, cos_half, side / (2 * np.maximum(sin_half, 0.5)))
    # Near -y the axis (a_z, 0, -a_x) / side is taken from the horizontal part scaled to
    # its largest component, so a subnormal a_x or a_z does not overflow the division.
    flat = np.stack([az, -ax], axis=-1)
    has_axis = side > 0
    axis = _direction(np.where(has_axis[..., None], flat, [1.0, 0.0]))  # a = -y: about x
    scale = 1 / (2 * np.maximum(cos_half, 0.5))
    x = np.where(upper, scale * az, sin_half * axis[..., 0])
    z = np.where(upper, -scale * ax, sin_half * axis[..., 1])
    q = np.stack([w, x, np.zeros_like(ax), z], axis=-1)
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def _check_contact(contact: object, shape: tuple[int, ...]) -> np.ndarray:
    """``contact`` as a bool array of the batch shape of ``v``."""
    arr = np.asarray(contact) if not isinstance(contact, (str, bytes)) else np.asarray(None)
    if arr.dtype != bool:
        raise ValueError(f"`contact` must be True, False or an array of bools; got {contact!r}")
    try:
        return np.broadcast_to(arr, shape)
    except ValueError:
        raise ValueError(
            f"`contact` must have the batch shape of `v` {shape}; got shape {arr.shape}"
        ) from None


def _matrix_from_quat(Q: np.ndarray) -> np.ndarray:
    s, x, y, z = np.moveaxis(Q, -1, 0)
    return np.stack(
        [
            np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - s * z), 2 * (x * z + s * y)], -1),
            np.stack([2 * (x * y + s * z), 1 - 2 * (x * x + z * z), 2 * (y * z - s * x)], -1),
            np.stack([2 * (x * z - s * y), 2 * (y * z + s * x), 1 - 2 * (x * x + y * y)], -1),
        ],
        -2,
    )


def squash_stretch(
    v: npt.ArrayLike,
    contact: npt.ArrayLike = False,
    *,
    gain: float = 0.15,
    max_stretch: float = 2.0,
    normal: npt.ArrayLike = (0.0, 1.0, 0.0),
    rigid: bool = False,
) -> tuple[np.ndarray, np.ndarray]:
    """Volume-preserving squash and stretch scales from a velocity.

    In flight the object stretches along its velocity by a factor that grows with the
    speed |v| (slope ``gain`` at rest, saturating at ``max_stretch``); on contact it
    squashes along the contact ``normal`` by the reciprocal factor. The two other axes
    take 1 / sqrt of it, so the volume is kept:

    .. math::

        k = 1 + (k_{max} - 1) \\tanh\\frac{g \\lVert v \\rVert}{k_{max} - 1}, \\qquad
        s_y = k \\text{ (flight) or } 1/k \\text{ (contact)}, \\qquad
        s_x = s_z = s_y^{-1/2}, \\qquad s_x s_y s_z = 1.

    Parameters
    ----------
    v : array-like, shape (..., 3)
        Velocities.
    contact : bool or array-like of bool, shape (...)
        Where the object touches a surface (squash instead of stretch).
    gain : float
        Stretch per unit speed at low speed (s per unit length), >= 0.
    max_stretch : float
        Largest stretch factor k_max >= 1 (1 disables the effect).
    normal : array-like, shape (3,)
        Contact normal, the squash axis (y-up ground by default); also the axis used in
        flight when the speed is 0.
    rigid : bool
        The "rigid" switch: all scales 1 (the frame is still returned).

    Returns
    -------
    scales : ndarray, shape (..., 3)
        [s_x, s_y, s_z] in the local frame whose y axis is the stretch/squash axis.
    Q : ndarray, shape (..., 4)
        Unit quaternions [s, x, y, z] rotating local y onto that axis (shortest arc,
        :func:`quat_aligning_y`); apply the scales first, then Q.

    Raises
    ------
    ValueError
        Bad shapes, non-finite values, ``gain < 0``, ``max_stretch < 1``, a zero normal.

    References
    ----------
    Lasseter, J. (1987). Principles of traditional animation applied to 3D computer
    animation. SIGGRAPH '87, 35-44.

    Examples
    --------
    >>> scales, Q = squash_stretch([0.0, -4.0, 0.0])
    >>> bool(np.isclose(scales.prod(), 1.0)), bool(scales[1] > 1)
    (True, True)

    Taught in: chapters/01_principles.ipynb
    """
    v = as_finite_array("v", v, last_axis=3)
    contact = _check_contact(contact, v.shape[:-1])
    gain = check_positive("gain", gain, strict=False)
    max_stretch = float(
        check_in_range(
            "max_stretch", as_finite_array("max_stretch", max_stretch, ndim=0), 1.0, np.inf
        )
    )
    normal = as_finite_array("normal", normal, ndim=1, last_axis=3)
    if not np.any(normal != 0):
        raise ValueError(f"`normal` must be non-zero; got {normal.tolist()}")
    rigid = check_flag("rigid", rigid)
    speed = _length(v)  # may be inf beyond the float range: the stretch then saturates
    room = max_stretch - 1.0
    if room > 0 and gain > 0:
        with np.errstate(over="ignore"):  # an overflowing rate saturates: tanh(inf) = 1
            k = 1.0 + room * np.tanh(np.where(speed > 0, gain * speed / room, 0.0))
    else:
        k = np.ones_like(speed)
    axis = np.where(((speed > 0) & ~contact)[..., None], v, normal)
    Q = quat_aligning_y(axis)
    sy = np.where(contact, 1.0 / k, k)
    if rigid:
        sy = np.ones_like(sy)
    side = 1.0 / np.sqrt(sy)
    return np.stack([side, sy, side], axis=-1), Q


def deformation_matrix(scales: npt.ArrayLike, Q: npt.ArrayLike) -> np.ndarray:
    """The linear map R diag(scales) R^T of :func:`squash_stretch` (det = product of scales).

    Parameters
    ----------
    scales : array-like, shape (..., 3)
    Q : array-like, shape (..., 4)
        Unit quaternions [s, x, y, z].

    Returns
    -------
    ndarray, shape (..., 3, 3)
        Symmetric matrices to apply to an object's points about its centre.

    Raises
    ------
    ValueError
        Wrong shapes, NaN or infinity, a zero quaternion, or scales so large that the
        matrix overflows.

    Examples
    --------
    >>> M = deformation_matrix(*squash_stretch([3.0, 0.0, 0.0]))
    >>> bool(np.isclose(np.linalg.det(M), 1.0)), bool(M[0, 0] > 1)
    (True, True)

    Taught in: chapters/01_principles.ipynb
    """
    scales = as_finite_array("scales", scales, last_axis=3)
    Q = check_quat("Q", Q, normalize=True)  # refuses a zero quaternion; huge ones are exact
    try:
        np.broadcast_shapes(scales.shape[:-1], Q.shape[:-1])
    except ValueError:
        raise ValueError(
            f"`scales` {scales.shape} and `Q` {Q.shape} must have batch shapes "
            "that broadcast together"
        ) from None
    R = _matrix_from_quat(Q)
    with np.errstate(over="ignore", invalid="ignore"):
        M = (R * scales[..., None, :]) @ np.swapaxes(R, -1, -2)
    return _finite(M, "`scales`", "the deformation matrix")


class BallTrajectory(NamedTuple):
    """Frames of :func:`bouncing_ball`. Taught in: chapters/01_principles.ipynb"""

    t: np.ndarray  #: (n,) frame times (s)
    p: np.ndarray  #: (n, 3) centre positions
    v: np.ndarray  #: (n, 3) velocities (the incoming velocity on a contact frame)
    contact: np.ndarray  #: (n,) bool, the frame nearest each impact
    impact_times: np.ndarray  #: (k,) exact times of the impacts with a frame in the clip (s)
    impact_speeds: np.ndarray  #: (k,) speeds just before each impact


def bouncing_ball(
    height: float = 1.0,
    duration: float = 3.0,
    dt: float = 1 / 30,
    *,
    restitution: float = 0.7,
    gravity: float = 9.81,
    radius: float = 0.1,
    horizontal_speed: float = 0.5,
    rest_speed: float = 0.05,
) -> BallTrajectory:
    """A ball dropped from rest, bouncing on the ground y = 0 with restitution e.

    Each flight is an exact parabola. The first impact is at :math:`T_0 = \\sqrt{2h/g}`
    with speed :math:`w_0 = g T_0`; each bounce returns :math:`w_{k+1} = e\\, w_k`, and the
    next impact follows after the flight time :math:`2 w_{k+1} / g`, so apex heights fall
    as :math:`e^{2k} h`. Once a rebound would be slower than ``rest_speed`` the ball stays
    on the ground (the geometric series of ever shorter bounces is cut there). The ball
    moves along +x at ``horizontal_speed`` all along (no friction).

    Frames are at t = 0, dt, 2 dt, ... up to ``duration``. The frame nearest an impact
    is the contact frame: there the ball is placed on the ground (centre at y = radius)
    with its incoming velocity, the key pose an animator would draw for the squash.

    Parameters
    ----------
    height : float
        Initial height of the ball's bottom above the ground, > 0.
    duration, dt : float
        Length of the clip and frame step (s), > 0.
    restitution : float
        e in [0, 1]: rebound speed over impact speed.
    gravity, radius, horizontal_speed : float
        g > 0 (m/s^2); ball radius >= 0; constant speed along +x.
    rest_speed : float
        Rebound speed below which the ball stops bouncing, > 0.

    Returns
    -------
    BallTrajectory
        ``t`` (n,), ``p`` (n, 3), ``v`` (n, 3), ``contact`` (n,), ``impact_times`` (k,),
        ``impact_speeds`` (k,).

    Raises
    ------
    ValueError
        Non-positive values where positive ones are needed, ``restitution`` outside
        [0, 1], or more than :data:`MAX_FRAMES` frames.

    Examples
    --------
    >>> ball = bouncing_ball(height=1.0, duration=2.0, restitution=0.5)
    >>> round(float(ball.impact_times[0]), 6), int(ball.contact.sum())
    (0.451524, 6)

    Taught in: chapters/01_principles.ipynb
    """
    h = check_positive("height", height)
    duration = check_positive("duration", duration)
    dt = check_positive("dt", dt)
    e = float(
        check_in_range("restitution", as_finite_array("restitution", restitution, ndim=0), 0.0, 1.0)
    )
    g = check_positive("gravity", gravity)
    radius = check_positive("radius", radius, strict=False)
    vx = float(as_finite_array("horizontal_speed", horizontal_speed, ndim=0))
    rest_speed = check_positive("rest_speed", rest_speed)
    with np.errstate(over="ignore"):
        steps = np.floor(duration / dt + 1e-9)
    _check_frames(steps + 1, "bouncing_ball", "use a larger `dt` or a shorter `duration`")
    count = int(steps) + 1
    t = np.arange(count) * dt
    with np.errstate(over="ignore"):
        first_impact, first_speed = np.sqrt(2 * h / g), np.sqrt(2 * g * h)
    if not (np.isfinite(first_impact) and np.isfinite(first_speed)):
        raise ValueError(
            f"`height` = {h:g} and `gravity` = {g:g} are too far apart: the fall "
            "time or the impact speed overflows"
        )

    impacts, speeds = [first_impact], [first_speed]
    while impacts[-1] <= duration and e * speeds[-1] >= rest_speed:
        if len(impacts) > MAX_FRAMES:  # e.g. restitution 1 with a tiny bounce height
            raise ValueError(
                f"bouncing_ball would compute more than {MAX_FRAMES:,} bounces; "
                "raise `rest_speed`, lower `restitution` or raise "
                "sandbox.principles.principles.MAX_FRAMES"
            )
        w = e * speeds[-1]  # rebound speed, also the speed of the next impact
        impacts.append(impacts[-1] + 2 * w / g)
        speeds.append(w)
    impacts, speeds = np.array(impacts), np.array(speeds)
    # launch[k] is the upward speed after impact k; the flight before impact 0 is the drop.
    launch = np.append(speeds[1:], 0.0)  # 0: at rest after the last impact
    k = np.searchsorted(impacts, t, side="right") - 1  # last impact before t, -1 for the drop
    tau = t - np.where(k >= 0, impacts[np.maximum(k, 0)], 0.0)
    w = np.where(k >= 0, launch[np.maximum(k, 0)], 0.0)
    # Each branch is evaluated everywhere and overflows where it is not used (a long rest
    # after the last impact): only the chosen values must be finite.
    with np.errstate(over="ignore", invalid="ignore"):
        y = np.where(k >= 0, w * tau - 0.5 * g * tau**2, h - 0.5 * g * t**2)
        vy = np.where(k >= 0, w - g * tau, -g * t)
    resting = k == impacts.shape[0] - 1  # after the last impact the ball lies still
    y, vy = np.where(resting, 0.0, y), np.where(resting, 0.0, vy)

    contact = np.zeros(count, dtype=bool)
    nearest = np.rint(impacts / dt)  # float: an impact far beyond the clip cannot be an int
    seen = nearest < count  # impacts whose nearest frame lies in the clip
    frame = nearest[seen].astype(int)
    contact[frame] = True
    # The first impact of a frame is the one shown (the largest, since speeds fall).
    first = np.unique(frame, return_index=True)[1]
    y[frame[first]] = 0.0
    vy[frame[first]] = -speeds[seen][first]
    with np.errstate(over="ignore"):
        p = np.stack([vx * t, radius + y, np.zeros(count)], axis=-1)
    p = _finite(p, "`horizontal_speed`, `duration`, `height` and `radius`", "a position")
    v = np.stack([np.full(count, vx), vy, np.zeros(count)], axis=-1)
    return BallTrajectory(t, p, v, contact, impacts[seen], speeds[seen])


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
    :math:`\\mathbf d = \\mathbf p_j - \\mathbf p_{j-1}`, :math:`\\hat{\\mathbf d} = \\mathbf d / |\\mathbf d|`,
    the spring pushes mass j by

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
    check_stability = check_flag("check_stability", check_stability)
    limit = spring_chain_max_dt(n_masses, k, c, m, cd)
    if check_stability and dt >= limit:
        raise ValueError(
            f"`dt` = {dt:g} s is too large: semi-implicit Euler is unstable for this "
            f"chain at dt >= {limit:.4g} s; use a smaller dt, softer springs or "
            "heavier masses"
        )
    if check_stability and dt > 0.8 * limit:
        warnings.warn(
            f"`dt` = {dt:g} s is above 80 % of the stability limit {limit:.4g} s; "
            "large stretches may still diverge",
            StabilityWarning,
            stacklevel=2,
        )
    n = lead.shape[0]
    _check_frames(
        n * (n_masses + 1),
        "spring_chain (steps x points)",
        "use fewer `lead` positions or fewer `n_masses`",
    )
    # Huge values, or a diverging chain when the stability check is off, overflow: the
    # motion is computed quietly and refused at the end if it left the floating-point range.
    with np.errstate(over="ignore", invalid="ignore"):
        out = _integrate_chain(lead, dt, n_masses, L, k, c, m, cd, g, _direction(direction))
    if not np.isfinite(out).all():
        step = int(np.argwhere(~np.isfinite(out))[0][0])
        raise ValueError(
            f"the chain's motion overflows the floating-point range at step {step}: "
            "it diverges (`dt` at or above the stability limit "
            f"{limit:.4g} s) or `lead`, `rest_length`, `mass` or `gravity` is too "
            "large for `stiffness`"
        )
    return out


def _integrate_chain(lead, dt, n_masses, L, k, c, m, cd, g, unit) -> np.ndarray:
    """The semi-implicit Euler loop of :func:`spring_chain` on checked arguments."""
    n = lead.shape[0]
    lead_v = np.gradient(lead, dt, axis=0)
    out = np.empty((n, n_masses + 1, 3))
    out[:, 0] = lead
    spacing = np.full(n_masses, L)
    weight = _length(g)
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


class ThreePhaseMotion(NamedTuple):
    """Result of :func:`three_phase_motion`. Taught in: chapters/01_principles.ipynb"""

    value: np.ndarray  #: x(t)
    velocity: np.ndarray  #: dx/dt
    phase: np.ndarray  #: 0 anticipation, 1 action, 2 follow-through (int)


def three_phase_motion(
    t: npt.ArrayLike,
    start: float,
    target: float,
    *,
    anticipation_time: float = 0.3,
    action_time: float = 0.2,
    settle_time: float = 0.4,
    anticipation: float = 0.15,
    overshoot: float = 0.1,
    easing: str = "sine_in_out",
) -> ThreePhaseMotion:
    """One 1-D motion in three phases: anticipation, action, follow-through.

    With D = target - start the motion passes through four poses, eased between them
    (slow in and slow out at every pose):

    start -> start - a D (wind up, ``anticipation_time``) -> target + o D (the action,
    ``action_time``, overshooting) -> target (follow-through, ``settle_time``).

    Parameters
    ----------
    t : array-like, any shape
        Times (s) from the start of the anticipation; clamped to the motion's span.
    start, target : float
        Start and end values.
    anticipation_time, action_time, settle_time : float
        Phase durations (s), > 0.
    anticipation, overshoot : float
        a, o >= 0: wind-up and overshoot as fractions of D.
    easing : str
        Key of :data:`sandbox.principles.easing.EASINGS` used in each phase.

    Returns
    -------
    ThreePhaseMotion
        ``value`` and ``velocity`` (shaped like ``t``) and ``phase`` (0, 1, 2).

    Examples
    --------
    >>> m = three_phase_motion([0.0, 0.3, 0.5, 0.9], 0.0, 1.0)
    >>> m.value.round(12).tolist(), m.phase.tolist()
    ([0.0, -0.15, 1.1, 1.0], [0, 1, 2, 2])

    Taught in: chapters/01_principles.ipynb
    """
    t = as_finite_array("t", t)
    start = float(as_finite_array("start", start, ndim=0))
    target = float(as_finite_array("target", target, ndim=0))
    spans = np.array(
        [
            check_positive(name, value)
            for name, value in (
                ("anticipation_time", anticipation_time),
                ("action_time", action_time),
                ("settle_time", settle_time),
            )
        ]
    )
    a = check_positive("anticipation", anticipation, strict=False)
    o = check_positive("overshoot", overshoot, strict=False)
    name = easing if isinstance(easing, str) else repr(easing)
    ease = EASINGS[check_choice("easing", name, tuple(EASINGS))]
    with np.errstate(over="ignore", invalid="ignore"):
        D = target - start
        poses = np.array([start, start - a * D, target + o * D, target])
        ends = np.cumsum(spans)
        rates = np.diff(poses) / spans  # the average speed of each phase
    if not (np.isfinite(poses).all() and np.isfinite(ends[-1]) and np.isfinite(rates).all()):
        raise ValueError(
            "`start`, `target`, `anticipation` and `overshoot` are too large for "
            "the phase durations (`anticipation_time`, `action_time`, "
            "`settle_time`): the poses or speeds overflow the floating-point range"
        )
    phase = np.minimum(np.searchsorted(ends, t, side="right"), 2)
    begin = np.where(phase > 0, ends[np.maximum(phase - 1, 0)], 0.0)
    x = (np.clip(t, 0.0, ends[-1]) - begin) / spans[phase]
    jump = poses[phase + 1] - poses[phase]
    value = poses[phase] + jump * ease(x)
    inside = (t >= 0) & (t <= ends[-1])
    with np.errstate(over="ignore"):  # the peak speed is a few times the average one
        velocity = np.where(inside, jump / spans[phase] * ease.derivative(x), 0.0)
    velocity = _finite(velocity, "`start` and `target` (for these phase durations)", "the velocity")
    return ThreePhaseMotion(value, velocity, phase)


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
    return _finite(out, "`x`, `reference` and `gain`", "the exaggerated motion")
