"""Interpolating orientations: slerp, nlerp, spherical Bezier (de Casteljau), squad.

Unit quaternions live on the unit sphere in 4D, so in-betweens should stay on it.
*slerp* follows the great arc at constant angular speed; *nlerp* takes the 4D straight
line and projects it back onto the sphere, which is cheaper but runs faster in the
middle than at the ends; *de Casteljau* repeats slerp on a control polygon to get a
spherical Bezier curve; *squad* is Shoemake's cheaper spline through many keys, smooth
(C1) at every key. q and -q are the same rotation, so before interpolating each key is
replaced by whichever of q, -q is nearer its predecessor: the "shortest path".

Keyframed orientations (a track evaluated at times) are in :mod:`sandbox.rotations.quaternion_track`.

Conventions: quaternions (..., 4) scalar first [s, x, y, z]; ``t`` is the blend
parameter in [0, 1] of two-key functions; ``u`` is a curve parameter.

Taught in: chapters/04_rotations.ipynb
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from ..checks import as_finite_array, check_broadcast, check_flag, check_in_range
from .quaternion import ZERO_NORM, check_quat, quat_conjugate, quat_exp, quat_log, quat_multiply

__all__ = [
    "align_keys",
    "quat_de_casteljau",
    "quat_nlerp",
    "quat_slerp",
    "quat_squad",
    "quat_squad_segment",
    "squad_control_points",
]

_BLOCK = 8192  # rows per block in quat_slerp's fast path: its temporaries stay in cache
_FEW = 256  # fewer quaternions than this take the checked path (less overhead per call)
_HUGE_NORM2 = 1e150  # squared norms above this take the checked path (products would overflow)
_UNIT_TOL = 2.0**-48  # squared norms this close to 1 are taken as unit by quat_slerp's fast path
_FAR_BLEND = 1e300  # blends beyond this take the checked path (t θ may overflow there)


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


def _slerp_weights(cos: np.ndarray, u: np.ndarray):
    """sin((1-u)θ)/sin θ and sin(uθ)/sin θ with θ = arccos(cos) (θ = 0 gives 1 - u, u).

    Uses sin((1-u)θ) = sin θ cos(uθ) - cos θ sin(uθ): three transcendentals, not four.
    The ratios stay accurate as θ -> 0; only θ = 0 itself needs its limit, and there a
    blend far outside [0, 1] gives (1, 0): the keys coincide, and 1 - u and u would cancel.
    """
    cos = np.clip(cos, -1.0, 1.0)
    with np.errstate(over="ignore"):
        sin, angle = np.sqrt((1.0 - cos) * (1.0 + cos)), u * np.arccos(cos)  # sin = sin(arccos)
    if not np.isfinite(angle).all():
        raise ValueError(
            "`t` is too far outside [0, 1]: the angle t θ of the blend overflows "
            "the floating-point range"
        )
    zero = sin == 0
    w1 = np.where(zero, np.where(np.abs(u) <= 1, u, 0.0), np.sin(angle) / np.where(zero, 1.0, sin))
    return np.cos(angle) - cos * w1, w1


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
    fast = _slerp_fast(q0, q1, t, shortest)
    if fast is not None:
        return fast
    # Anything unusual (bad input, zero or huge norms, q1 = -q0 without shortest): the
    # checked path, which raises the message or handles the edge case.
    a, b, u, cos, sign = _check_pair(q0, q1, shortest, t)
    w0, w1 = _slerp_weights(cos, u)
    out = w0[..., None] * a
    out += (sign * w1)[..., None] * b  # "+=": one large temporary fewer
    return out


def _as_float_array(x) -> np.ndarray | None:
    """``x`` as a float array, without a copy when it is one already; None if not numeric."""
    try:
        arr = np.asarray(x)
    except (TypeError, ValueError):
        return None
    if arr.dtype.kind not in "fiu":  # complex, text, objects: the checked path explains
        return None
    return arr.astype(float, copy=False)


def _slerp_fast(q0, q1, t, shortest: bool) -> np.ndarray | None:
    """Slerp of valid input in blocks of :data:`_BLOCK` rows, or None to take the checked path.

    Same weights as :func:`_slerp_weights`, rearranged for speed; numpy is slow on short
    last axes, so each block is transposed to shape (4, block) and every step is an
    operation on a contiguous row of ``block`` numbers, written into buffers allocated once:

    - the normalisation is folded into the weights (w0 / |q0| and w1 / |q1|), and skipped
      when every squared norm in the block is within :data:`_UNIT_TOL` of 1, where it
      would change no component by more than about 2e-15;
    - the shortest-path flip is folded into w1 as the sign of q0 . q1;
    - sin(uθ) and cos(uθ) come from one tangent, τ = tan(uθ/2): sin = 2τ/(1 + τ²) and
      cos = 2/(1 + τ²) - 1 (numpy's tan is several times faster than its sin and cos,
      and the half-angle forms are well conditioned for every angle).

    Validation costs no extra pass: a NaN or infinity in a quaternion makes its squared
    norm NaN or infinite, so the min and max of the squared norms in each block catch it
    together with zero quaternions (as ``Track._locate`` checks ``t`` by its min and max).
    """
    if not isinstance(shortest, (bool, np.bool_)):
        return None
    a, b, u = _as_float_array(q0), _as_float_array(q1), _as_float_array(t)
    if a is None or b is None or u is None or a.shape[-1:] != (4,) or b.shape[-1:] != (4,):
        return None
    if max(a.size, b.size, 4 * u.size) < 4 * _FEW:
        return None  # a few quaternions: the checked path has less overhead
    try:
        lead = np.broadcast_shapes(a.shape[:-1], b.shape[:-1], u.shape)
    except ValueError:
        return None
    count = int(np.prod(lead, dtype=np.int64))
    if count == 0 or not (-_FAR_BLEND <= u.min() and u.max() <= _FAR_BLEND):  # NaN too
        return None
    a = np.broadcast_to(a, lead + (4,)).reshape(-1, 4)  # views unless broadcasting copies
    b = np.broadcast_to(b, lead + (4,)).reshape(-1, 4)
    u = np.broadcast_to(u, lead).reshape(-1)
    out = np.empty((count, 4))
    rows = min(_BLOCK, count)
    qa_buf, qb_buf, mix_buf = np.empty((4, rows)), np.empty((4, rows)), np.empty((4, rows))
    work = np.empty((8, rows))
    smallest = ZERO_NORM**2
    for i in range(0, count, _BLOCK):
        j = min(i + _BLOCK, count)
        m = j - i
        qa, qb, mix, h = qa_buf[:, :m], qb_buf[:, :m], mix_buf[:, :m], u[i:j]
        na, nb, dot, cos, sin, angle, g, w1 = work[:, :m]
        np.copyto(qa, a[i:j].T)
        np.copyto(qb, b[i:j].T)
        np.einsum("ij,ij->j", qa, qa, out=na)
        np.einsum("ij,ij->j", qb, qb, out=nb)
        low, high = min(na.min(), nb.min()), max(na.max(), nb.max())
        if not (low >= smallest and high <= _HUGE_NORM2):  # False for NaN too
            return None
        np.einsum("ij,ij->j", qa, qb, out=dot)
        unit = 1.0 - _UNIT_TOL <= low and high <= 1.0 + _UNIT_TOL
        if unit:
            cos = dot  # dot is not needed after the sign below
            if shortest:  # nb := the sign (+-1) applied to q1 (einsum's sums are never -0.0)
                np.copysign(1.0, dot, out=nb)
        else:
            np.sqrt(na, out=na)  # |q0|
            np.sqrt(nb, out=nb)  # |q1|
            np.multiply(na, nb, out=cos)
            np.divide(dot, cos, out=cos)
            if shortest:  # nb := |q1| carrying the sign applied to q1
                np.copysign(nb, dot, out=nb)
        if shortest:
            np.abs(cos, out=cos)
            np.minimum(cos, 1.0, out=cos)
        else:
            if cos.min() < -1 + 1e-12:
                return None  # q1 = -q0: the checked path explains
            np.clip(cos, -1.0, 1.0, out=cos)
        np.subtract(1.0, cos, out=sin)
        np.add(1.0, cos, out=g)
        sin *= g
        np.sqrt(sin, out=sin)  # sin θ = sqrt((1 - cos θ)(1 + cos θ))
        np.arccos(cos, out=angle)
        np.multiply(h, 0.5, out=g)
        angle *= g
        np.tan(angle, out=angle)  # τ = tan(uθ/2)
        np.multiply(angle, angle, out=g)
        g += 1.0
        np.divide(2.0, g, out=g)  # 2 / (1 + τ²)
        np.multiply(angle, g, out=w1)  # sin(uθ)
        g -= 1.0  # cos(uθ)
        if sin.min() > 0:
            w1 /= sin
        else:  # θ = 0 somewhere: the limit of sin(uθ)/sin θ is u (0 far outside [0, 1])
            zero = sin == 0
            w1[...] = np.where(
                zero, np.where(np.abs(h) <= 1, h, 0.0), w1 / np.where(zero, 1.0, sin)
            )
        np.multiply(cos, w1, out=cos)
        g -= cos  # w0 = cos(uθ) - cos θ sin(uθ)/sin θ = sin((1-u)θ)/sin θ
        if unit:
            if shortest:
                w1 *= nb
        else:
            g /= na
            w1 /= nb
        np.multiply(qa, g, out=mix)
        qb *= w1
        mix += qb
        np.copyto(out[i:j], mix.T)
    return out.reshape(lead + (4,))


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


def _squad_controls(keys: np.ndarray, dt: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Incoming and outgoing inner control points of squad for aligned keys and spacings dt.

    With :math:`L^\\pm_k = \\log(q_k^{-1} q_{k\\pm1})`, tangent
    :math:`\\omega_k = (L^+_k - L^-_k) / (\\Delta_{k-1} + \\Delta_k)` per second, the
    outgoing point :math:`q_k \\exp((\\omega_k \\Delta_k - L^+_k)/2)` and the incoming
    :math:`q_k \\exp(-(\\omega_k \\Delta_{k-1} + L^-_k)/2)` make the curve C1 in time; for
    equal spacings both reduce to Shoemake's :math:`q_k \\exp(-(L^+_k + L^-_k)/4)`.
    The end keys are their own control points.
    """
    incoming, outgoing = keys.copy(), keys.copy()
    if keys.shape[0] > 2:
        mid, inverse = keys[1:-1], quat_conjugate(keys[1:-1])
        ahead = quat_log(quat_multiply(inverse, keys[2:]))
        behind = quat_log(quat_multiply(inverse, keys[:-2]))
        ahead[..., 0] = behind[..., 0] = 0.0  # ln|q| of a unit quaternion: rounding only
        before, after = dt[:-1, None], dt[1:, None]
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
    With these, squad's curve is C1 at every key (equal time steps assumed; the
    track :class:`QuaternionTrack` adjusts them for unequal steps).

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
    if keys.shape[0] < 2:
        raise ValueError(f"`Q` must hold at least 2 keys; got {keys.shape[0]}")
    return _squad_controls(keys, np.ones(keys.shape[0] - 1))[1]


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
