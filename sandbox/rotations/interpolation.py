"""Interpolating orientations: slerp, nlerp, spherical Bezier (de Casteljau), squad.

Unit quaternions live on the unit sphere in 4D, so in-betweens should stay on it.
*slerp* follows the great arc at constant angular speed; *nlerp* takes the 4D straight
line and projects it back onto the sphere, which is cheaper but runs faster in the
middle than at the ends; *de Casteljau* repeats slerp on a control polygon to get a
spherical Bezier curve; *squad* is Shoemake's cheaper spline through many keys, smooth
(C1) at every key. q and -q are the same rotation, so before interpolating each key is
replaced by whichever of q, -q is nearer its predecessor: the "shortest path".

Keyframed orientations (a track evaluated at times) are in
:mod:`sandbox.rotations.quaternion_track`. Large batches of :func:`quat_slerp` run on the
blocked kernel of :mod:`sandbox.rotations._fast`, which gives the same numbers.

Conventions: quaternions (..., 4) scalar first [s, x, y, z]; ``t`` is the blend
parameter in [0, 1] of two-key functions; ``u`` is a curve parameter.

Taught in: chapters/04_rotations.ipynb
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from ..checks import as_finite_array, check_broadcast, check_flag, check_in_range
from . import _fast
from .quaternion import check_quat, quat_conjugate, quat_exp, quat_log, quat_multiply

__all__ = [
    "align_keys",
    "quat_de_casteljau",
    "quat_nlerp",
    "quat_slerp",
    "quat_squad",
    "quat_squad_segment",
    "squad_control_points",
    "squad_controls",
]


def _check_pair(q0: npt.ArrayLike, q1: npt.ArrayLike, shortest: object, t: npt.ArrayLike):
    """Unit q0, q1, the blend parameters t, q0 . q1 (made >= 0 for ``shortest``) and the
    sign (+-1) to apply to q1."""
    shortest = check_flag("shortest", shortest)
    a = check_quat("q0", q0, normalize=True)
    b = check_quat("q1", q1, normalize=True)
    u = as_finite_array("t", t)
    check_broadcast(q0=a.shape[:-1], q1=b.shape[:-1], t=u.shape)
    cos = np.einsum("...i,...i->...", a, b)
    if shortest:
        return a, b, u, np.abs(cos), np.where(cos < 0, -1.0, 1.0)
    if np.any(cos < -1 + 1e-12):
        index = tuple(int(i) for i in np.argwhere(cos < -1 + 1e-12)[0])
        where = f" at index {index[0] if len(index) == 1 else index}" if index else ""
        raise ValueError(
            "`q1` must not be the exact opposite of `q0` when shortest=False "
            "(q1 = -q0 is the same rotation, joined by no unique great arc); "
            f"got q1 = -q0{where}"
        )
    return a, b, u, cos, 1.0


def _slerp_weights(cos: np.ndarray, u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The weights sin((1-u)θ)/sin θ and sin(uθ)/sin θ of slerp, with θ = arccos(cos).

    As θ -> 0 they tend to 1 - u and u, and only θ = 0 itself needs that limit; there a
    blend far outside [0, 1] gives (1, 0): the keys coincide, and 1 - u and u would cancel.
    """
    cos = np.clip(cos, -1.0, 1.0)
    theta = np.arccos(cos)
    sin = np.sqrt((1.0 - cos) * (1.0 + cos))  # sin θ, exactly 0 for cos θ = ±1
    with np.errstate(over="ignore", invalid="ignore"):
        after = u * theta
        before = theta - after  # (1 - u) θ
    if not np.isfinite(after).all():
        raise ValueError(
            "`t` is too far outside [0, 1]: the angle t θ of the blend overflows "
            "the floating-point range"
        )
    zero = sin == 0
    safe = np.where(zero, 1.0, sin)
    w1 = np.where(zero, np.where(np.abs(u) <= 1, u, 0.0), np.sin(after) / safe)
    w0 = np.where(zero, 1.0 - w1, np.sin(before) / safe)
    return w0, w1


def quat_slerp(
    q0: npt.ArrayLike, q1: npt.ArrayLike, t: npt.ArrayLike, shortest: bool = True
) -> np.ndarray:
    """Spherical linear interpolation: along the great arc from q0 to q1 at constant speed.

    .. math::

        \\mathrm{slerp}(q_0, q_1; t) = \\frac{\\sin((1-t)\\theta)}{\\sin\\theta} q_0
        + \\frac{\\sin(t\\theta)}{\\sin\\theta} q_1, \\qquad
        \\cos\\theta = q_0 \\cdot q_1

    equivalently :math:`q_0 (q_0^{-1} q_1)^t`. The rotation angle grows linearly in t.

    Parameters
    ----------
    q0, q1 : array-like, shape (..., 4)
        Non-zero quaternions [s, x, y, z] (normalised here).
    t : array-like, shape (...)
        Blend parameters; 0 gives q0 and 1 gives q1 (values outside continue the arc).
    shortest : bool
        Use -q1 when q0 . q1 < 0, so the turn is the short way round (at most 180°).

    Returns
    -------
    ndarray, shape broadcast(q0[..., 0], q1[..., 0], t) + (4,)

    Raises
    ------
    ValueError
        Zero quaternions, wrong shapes, NaN or infinity; with ``shortest=False``, q1 = -q0.

    References
    ----------
    Shoemake, K. (1985). Animating rotation with quaternion curves. SIGGRAPH '85, 245-254.

    Examples
    --------
    >>> from sandbox.rotations import quat_from_axis_angle, axis_angle_from_quat
    >>> q1 = quat_from_axis_angle([0, 0, 1], 120, degrees=True)
    >>> _, angle = axis_angle_from_quat(quat_slerp([1, 0, 0, 0], q1, 0.25), degrees=True)
    >>> round(float(angle), 9)
    30.0

    Taught in: chapters/04_rotations.ipynb
    """
    fast = _fast.slerp(q0, q1, t, shortest)  # many quaternions: the same numbers, blocked
    if fast is not None:
        return fast
    a, b, u, cos, sign = _check_pair(q0, q1, shortest, t)
    w0, w1 = _slerp_weights(cos, u)
    return w0[..., None] * a + (sign * w1)[..., None] * b


def quat_nlerp(
    q0: npt.ArrayLike, q1: npt.ArrayLike, t: npt.ArrayLike, shortest: bool = True
) -> np.ndarray:
    """4D linear interpolation projected back onto the unit sphere ("normalised lerp").

    .. math::

        \\mathrm{nlerp}(q_0, q_1; t) = \\frac{(1-t) q_0 + t q_1}{|(1-t) q_0 + t q_1|}

    Same path as :func:`quat_slerp`, different timing: the chord is cut into equal
    pieces, so the arc is crossed faster in the middle than near the keys. From the
    identity to 120° about z, t = 0.25 gives about 27.8° (slerp: 30°).

    Parameters
    ----------
    q0, q1 : array-like, shape (..., 4)
        Non-zero quaternions [s, x, y, z] (normalised here).
    t : array-like, shape (...)
        Blend parameters.
    shortest : bool
        Use -q1 when q0 . q1 < 0.

    Returns
    -------
    ndarray, shape broadcast(q0[..., 0], q1[..., 0], t) + (4,)

    Raises
    ------
    ValueError
        Zero quaternions, wrong shapes, NaN or infinity; with ``shortest=False``, q1 = -q0.

    Examples
    --------
    >>> from sandbox.rotations import quat_from_axis_angle, axis_angle_from_quat
    >>> q1 = quat_from_axis_angle([0, 0, 1], 120, degrees=True)
    >>> _, angle = axis_angle_from_quat(quat_nlerp([1, 0, 0, 0], q1, 0.25), degrees=True)
    >>> round(float(angle), 1)
    27.8

    Taught in: chapters/04_rotations.ipynb
    """
    a, b, u, _, sign = _check_pair(q0, q1, shortest, t)
    w = u[..., None]
    far = np.abs(w) > 1
    with np.errstate(over="ignore", invalid="ignore"):  # rows far outside [0, 1] are redone
        p = (1.0 - w) * a
        p += (sign * u)[..., None] * b
    if far.any():  # there p / t has the direction of p, and neither overflows nor cancels
        inverse = np.divide(1.0, w, out=np.zeros_like(w), where=far)
        p = np.where(far, np.sign(w) * (inverse * a + (np.asarray(sign)[..., None] * b - a)), p)
        p /= np.max(np.abs(p), axis=-1, keepdims=True)
    return p / np.sqrt(np.einsum("...i,...i->...", p, p))[..., None]


def align_keys(Q: npt.ArrayLike) -> np.ndarray:
    """Unit keys (n, 4), each replaced by whichever of q, -q is nearer the previous one.

    Then q_k . q_{k+1} >= 0: neighbours are joined the short way round; each key keeps
    its rotation.

    Parameters
    ----------
    Q : array-like, shape (n, 4)
        Non-zero quaternions [s, x, y, z].

    Returns
    -------
    ndarray, shape (n, 4)

    Examples
    --------
    >>> align_keys([[1, 0, 0, 0], [-1, 0, 0, 0]])
    array([[1., 0., 0., 0.],
           [1., 0., 0., 0.]])

    Taught in: chapters/04_rotations.ipynb
    """
    keys = check_quat("Q", Q, normalize=True)
    if keys.ndim != 2:
        raise ValueError(f"`Q` must have shape (n, 4); got shape {keys.shape}")
    steps = np.sign(np.sum(keys[1:] * keys[:-1], axis=-1))
    flips = np.cumprod(np.concatenate([[1.0], np.where(steps == 0, 1.0, steps)]))
    return keys * flips[:, None] + 0.0


def quat_de_casteljau(
    control_points: npt.ArrayLike, t: npt.ArrayLike, shortest: bool = True
) -> np.ndarray:
    """Spherical Bezier curve: de Casteljau's algorithm with slerp in place of lerp.

    With control points :math:`p^0_0 .. p^0_m`, repeat
    :math:`p^{r+1}_i = \\mathrm{slerp}(p^r_i, p^r_{i+1}; t)` until one point is left.
    The curve starts at the first control point and ends at the last, leaving along
    the first leg and arriving along the last; the inner points shape it but are not
    passed through.

    Parameters
    ----------
    control_points : array-like, shape (m + 1, 4)
        Non-zero quaternions [s, x, y, z], m >= 1 (m = 3: the cubic of Shoemake 1985).
    t : array-like, shape (...)
        Curve parameter in [0, 1].
    shortest : bool
        First align the control points with :func:`align_keys` (no flips afterwards).

    Returns
    -------
    ndarray, shape t.shape + (4,)

    Raises
    ------
    ValueError
        Fewer than 2 control points, zero quaternions, wrong shapes, t outside [0, 1].

    References
    ----------
    Shoemake, K. (1985). Animating rotation with quaternion curves. SIGGRAPH '85, 245-254.

    Examples
    --------
    >>> P = [[1, 0, 0, 0], [0.9, 0.1, 0.3, 0], [0.5, 0.5, 0.5, 0.5]]
    >>> np.round(quat_de_casteljau(P, [0.0, 1.0]), 12)
    array([[1. , 0. , 0. , 0. ],
           [0.5, 0.5, 0.5, 0.5]])

    Taught in: chapters/04_rotations.ipynb
    """
    points = check_quat("control_points", control_points, normalize=True)
    if points.ndim != 2 or points.shape[0] < 2:
        raise ValueError(
            f"`control_points` must have shape (m + 1, 4) with m >= 1; got shape {points.shape}"
        )
    points = align_keys(points) if check_flag("shortest", shortest) else points
    u = check_in_range("t", t, 0.0, 1.0)
    level = np.broadcast_to(points, u.shape + points.shape)
    w = u[..., None]
    while level.shape[-2] > 1:
        a, b = level[..., :-1, :], level[..., 1:, :]
        w0, w1 = _slerp_weights(np.sum(a * b, axis=-1), w)
        level = w0[..., None] * a + w1[..., None] * b
    return level[..., 0, :]


def squad_controls(Q: npt.ArrayLike, dt: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """Incoming and outgoing inner control points of squad for keys ``dt`` seconds apart.

    With :math:`L^\\pm_k = \\log(q_k^{-1} q_{k\\pm1})` and the tangent
    :math:`\\omega_k = (L^+_k - L^-_k) / (\\Delta_{k-1} + \\Delta_k)` per second,

    .. math::

        a^{out}_k = q_k \\exp\\big((\\omega_k \\Delta_k - L^+_k)/2\\big), \\qquad
        a^{in}_k = q_k \\exp\\big(-(\\omega_k \\Delta_{k-1} + L^-_k)/2\\big)

    make the squad curve C1 in time at every key: the segment from key k to key k + 1
    uses :math:`a^{out}_k` and :math:`a^{in}_{k+1}`. For equal spacings both reduce to
    Shoemake's :math:`q_k \\exp(-(L^+_k + L^-_k)/4)` (:func:`squad_control_points`). The
    end keys are their own control points. Keys are aligned first (:func:`align_keys`).
    (The two exponents are in fact equal, :math:`-(\\Delta_k L^-_k + \\Delta_{k-1} L^+_k) /
    (2(\\Delta_{k-1} + \\Delta_k))`; both points are returned so that each segment reads
    the control point of its own end.)

    Parameters
    ----------
    Q : array-like, shape (n, 4)
        Non-zero key quaternions [s, x, y, z], n >= 2.
    dt : array-like, shape (n - 1,)
        Time from each key to the next (seconds), positive.

    Returns
    -------
    incoming, outgoing : ndarray, shape (n, 4)
        Unit quaternions [s, x, y, z].

    Raises
    ------
    ValueError
        Fewer than 2 keys, zero quaternions, wrong shapes, NaN or infinity, spacings that
        are not positive.

    References
    ----------
    Shoemake, K. (1987). Quaternion calculus and fast animation. SIGGRAPH '87 course
    notes 10, 101-121.

    Examples
    --------
    >>> Q = [[1, 0, 0, 0], [0.8, 0.6, 0, 0], [0.8, 0, 0.6, 0]]
    >>> incoming, outgoing = squad_controls(Q, [1.0, 1.0])
    >>> bool(np.allclose(outgoing, squad_control_points(Q)))
    True

    Taught in: chapters/04_rotations.ipynb
    """
    keys = align_keys(Q)
    n = keys.shape[0]
    if n < 2:
        raise ValueError(f"`Q` must hold at least 2 keys; got {n}")
    spacing = as_finite_array("dt", dt, ndim=1)
    if spacing.shape != (n - 1,):
        raise ValueError(
            f"`dt` must have one spacing per pair of keys, shape ({n - 1},); got {spacing.shape}"
        )
    if (spacing <= 0).any():
        k = int(np.argmax(spacing <= 0))
        raise ValueError(f"`dt` must be positive; got {spacing[k]:g} at index {k}")
    incoming, outgoing = keys.copy(), keys.copy()
    if n > 2:
        mid, inverse = keys[1:-1], quat_conjugate(keys[1:-1])
        ahead = quat_log(quat_multiply(inverse, keys[2:]))
        behind = quat_log(quat_multiply(inverse, keys[:-2]))
        ahead[..., 0] = behind[..., 0] = 0.0  # ln|q| of a unit quaternion: rounding only
        before, after = spacing[:-1, None], spacing[1:, None]
        omega = (ahead - behind) / (before + after)
        outgoing[1:-1] = quat_multiply(mid, quat_exp((omega * after - ahead) / 2))
        incoming[1:-1] = quat_multiply(mid, quat_exp(-(omega * before + behind) / 2))
    return incoming, outgoing


def squad_control_points(Q: npt.ArrayLike) -> np.ndarray:
    """Shoemake's inner control points s_k of squad for uniformly spaced keys.

    .. math::

        s_k = q_k \\exp\\!\\left(-\\frac{\\log(q_k^{-1} q_{k+1})
        + \\log(q_k^{-1} q_{k-1})}{4}\\right)

    with s_0 = q_0 and s_{n-1} = q_{n-1}. Keys are aligned first (:func:`align_keys`).
    With these, squad's curve is C1 at every key (equal time steps assumed;
    :func:`squad_controls` adjusts them for unequal steps).

    Parameters
    ----------
    Q : array-like, shape (n, 4)
        Non-zero key quaternions [s, x, y, z], n >= 2.

    Returns
    -------
    ndarray, shape (n, 4)

    Raises
    ------
    ValueError
        Fewer than 2 keys, zero quaternions, wrong shapes.

    References
    ----------
    Shoemake, K. (1987). Quaternion calculus and fast animation. SIGGRAPH '87 course
    notes 10, 101-121.

    Examples
    --------
    >>> Q = [[1, 0, 0, 0], [0.8, 0.6, 0, 0], [0.8, 0, 0.6, 0]]
    >>> squad_control_points(Q).shape
    (3, 4)

    Taught in: chapters/04_rotations.ipynb
    """
    keys = align_keys(Q)
    return squad_controls(keys, np.ones(max(keys.shape[0] - 1, 0)))[1]


def quat_squad_segment(
    q0: npt.ArrayLike,
    q1: npt.ArrayLike,
    a0: npt.ArrayLike,
    a1: npt.ArrayLike,
    u: npt.ArrayLike,
) -> np.ndarray:
    """One squad segment: a slerp between two slerps, blended by 2u(1 - u).

    .. math::

        \\mathrm{squad}(q_0, q_1, a_0, a_1; u) = \\mathrm{slerp}\\big(
        \\mathrm{slerp}(q_0, q_1; u),\\; \\mathrm{slerp}(a_0, a_1; u);\\; 2u(1-u)\\big)

    It starts at q0 and ends at q1; a0 and a1 (from :func:`squad_control_points`) bend
    it. No sign flips are made inside: pass aligned keys.

    Parameters
    ----------
    q0, q1, a0, a1 : array-like, shape (..., 4)
        Non-zero quaternions [s, x, y, z].
    u : array-like, shape (...)
        Segment parameter in [0, 1].

    Returns
    -------
    ndarray, shape broadcast(all inputs) + (4,)

    Raises
    ------
    ValueError
        Zero quaternions, wrong shapes, NaN or infinity, u outside [0, 1].

    References
    ----------
    Shoemake (1987), as in :func:`squad_control_points`.

    Examples
    --------
    >>> q0, q1 = [1, 0, 0, 0], [0.8, 0.6, 0, 0]
    >>> np.round(quat_squad_segment(q0, q1, q0, q1, 1.0), 12)
    array([0.8, 0.6, 0. , 0. ])

    Taught in: chapters/04_rotations.ipynb
    """
    shapes = {
        name: check_quat(name, q, normalize=True).shape[:-1]
        for name, q in (("q0", q0), ("q1", q1), ("a0", a0), ("a1", a1))
    }
    h = check_in_range("u", u, 0.0, 1.0)
    check_broadcast(**shapes, u=h.shape)
    chord = quat_slerp(q0, q1, h, shortest=False)
    inner = quat_slerp(a0, a1, h, shortest=False)
    return quat_slerp(chord, inner, 2 * h * (1 - h), shortest=False)


def quat_squad(Q: npt.ArrayLike, u: npt.ArrayLike) -> np.ndarray:
    """Squad through a sequence of keys, at curve parameter u (key k sits at u = k).

    Aligns the keys, computes :func:`squad_control_points` and evaluates
    :func:`quat_squad_segment` on segment floor(u). For keys at arbitrary times use
    :class:`QuaternionTrack` with ``interpolation="squad"``.

    Parameters
    ----------
    Q : array-like, shape (n, 4)
        Non-zero key quaternions [s, x, y, z], n >= 2.
    u : array-like, shape (...)
        Curve parameter in [0, n - 1].

    Returns
    -------
    ndarray, shape u.shape + (4,)

    Raises
    ------
    ValueError
        Fewer than 2 keys, zero quaternions, wrong shapes, u outside [0, n - 1].

    Examples
    --------
    >>> Q = [[1, 0, 0, 0], [0.8, 0.6, 0, 0], [0.8, 0, 0.6, 0]]
    >>> np.round(quat_squad(Q, [0.0, 1.0, 2.0]), 12)
    array([[1. , 0. , 0. , 0. ],
           [0.8, 0.6, 0. , 0. ],
           [0.8, 0. , 0.6, 0. ]])

    Taught in: chapters/04_rotations.ipynb
    """
    keys, controls = align_keys(Q), squad_control_points(Q)
    n = keys.shape[0]
    h = check_in_range("u", u, 0.0, n - 1.0)
    k = np.minimum(np.floor(h).astype(int), n - 2)
    return quat_squad_segment(keys[k], keys[k + 1], controls[k], controls[k + 1], h - k)
