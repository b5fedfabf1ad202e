"""Quaternions as numpy arrays: products, inverses, rotating points, axis-angle, log and exp.

A quaternion ``q = [s; v] = [s, x, y, z]`` joins a scalar ``s`` and a vector
``v = (x, y, z)``. Unit quaternions stand for rotations: the turn by angle φ about the unit
axis n is ``[cos(φ/2); sin(φ/2) n]``, and ``q`` and ``-q`` are the same turn (the double
cover). Sum and scaling need no function: they are numpy's ``q1 + q2`` and ``a * q``.

Conventions (the project's, decided once): arrays of shape (..., 4) with the scalar
*first*, ``[s, x, y, z]`` as in the chapter (scipy and three.js put it last); the
Hamilton product (i j = k); active rotations of column vectors in a right-handed frame;
angles in radians unless a function says ``degrees=True``.

Taught in: chapters/04_rotations.ipynb
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from ..checks import as_finite_array, check_broadcast, check_flag, check_int, check_rng

__all__ = [
    "MAX_BATCH",
    "ZERO_NORM",
    "axis_angle_from_quat",
    "check_quat",
    "quat_angle_between",
    "quat_canonical",
    "quat_conjugate",
    "quat_distance",
    "quat_exp",
    "quat_from_axis_angle",
    "quat_identity",
    "quat_inverse",
    "quat_log",
    "quat_multiply",
    "quat_norm",
    "quat_normalize",
    "quat_rotate",
    "random_quat",
]

#: Quaternions (and axes) with a norm below this are refused as "zero": they have no direction.
ZERO_NORM = 1e-12

MAX_BATCH = 50_000_000
"""Most quaternions :func:`quat_identity` and :func:`random_quat` make in one call; raise it
(``sandbox.rotations.quaternion.MAX_BATCH = ...``) on purpose."""

# Squared norms in this range are summed directly; outside it (where the squares of the
# components overflow or lose their digits to underflow) the rows are scaled first.
_SQUARES_LOW, _SQUARES_HIGH = 1e-290, 1e290


def _where(index: tuple[int, ...]) -> str:
    return "" if not index else f" at index {index[0] if len(index) == 1 else index}"


def _scaled(arr: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(m, scaled, r) with m = max |component| per row (1 for a zero row), scaled = arr / m
    and r = |scaled|, so that |arr| = m r without squaring a huge or tiny number."""
    m = np.max(np.abs(arr), axis=-1)
    m = np.where(m > 0, m, 1.0)
    scaled = arr / m[..., None]
    return m, scaled, np.sqrt(np.einsum("...i,...i->...", scaled, scaled))


def _squares_safe(squares: np.ndarray) -> bool:
    """Whether a squared norm of every row is accurate (no overflow, no underflow)."""
    return not squares.size or (squares.min() >= _SQUARES_LOW and squares.max() <= _SQUARES_HIGH)


def _norm(arr: np.ndarray) -> np.ndarray:
    """|arr| along the last axis, accurate for huge and tiny components (inf only when the
    norm itself exceeds the largest float)."""
    squares = np.einsum("...i,...i->...", arr, arr)  # 3x faster than np.linalg.norm
    if _squares_safe(squares):
        return np.sqrt(squares)
    m, _, r = _scaled(arr)
    with np.errstate(over="ignore"):
        return m * r


def _unit(name: str, arr: np.ndarray, what: str) -> np.ndarray:
    """arr / |arr| along the last axis, refusing (near-)zero rows with a message.

    Rows whose squared norm would overflow (components above about 1e154) are divided by
    their largest component first, so they are normalised exactly as their scaled copies.
    """
    squares = np.einsum("...i,...i->...", arr, arr)
    safe = _squares_safe(squares)
    if safe:
        norm = np.sqrt(squares)
    else:
        m, scaled, r = _scaled(arr)
        with np.errstate(over="ignore"):
            norm = m * r
    bad = norm < ZERO_NORM
    if bad.any():
        index = tuple(int(i) for i in np.argwhere(bad)[0])
        raise ValueError(
            f"`{name}` must be {what}; got norm {float(norm[bad].ravel()[0]):g}{_where(index)}"
        )
    if not safe:
        return scaled / r[..., None]
    arr /= norm[..., None]  # in place: every caller passes a fresh array
    return arr


def _direction(arr: np.ndarray) -> np.ndarray:
    """arr / |arr| for rows known to be non-zero, however small or large their components."""
    _, scaled, r = _scaled(arr)
    return scaled / r[..., None]


def _finite(result: np.ndarray, names: str, what: str) -> np.ndarray:
    """Return ``result``, or raise if it overflowed although the inputs were finite."""
    if not np.isfinite(result).all():
        raise ValueError(f"{names} must be smaller: {what} overflows the floating-point range")
    return result


def _check_batch(name: str, shape: object) -> tuple[int, ...]:
    """A batch shape: an int or a tuple of ints >= 0, with at most MAX_BATCH entries."""
    dims = (shape,) if isinstance(shape, (int, np.integer, bool, np.bool_)) else shape
    if not isinstance(dims, (tuple, list)):
        raise ValueError(f"`{name}` must be an integer or a tuple of integers; got {shape!r}")
    dims = tuple(check_int(name, d, low=0) for d in dims)
    count = int(np.prod(dims, dtype=object)) if dims else 1
    if count > MAX_BATCH:
        raise ValueError(
            f"`{name}` = {shape!r} asks for {count:,} quaternions, more than the "
            f"limit {MAX_BATCH:,}; raise sandbox.rotations.quaternion.MAX_BATCH to allow more"
        )
    return dims


def check_quat(name: str, q: npt.ArrayLike, normalize: bool = False) -> np.ndarray:
    """Validate quaternions of shape (..., 4) and return them as a float array.

    Parameters
    ----------
    name : str
        Parameter name used in error messages.
    q : array-like, shape (..., 4)
        Quaternions [s, x, y, z].
    normalize : bool
        If True, refuse zero quaternions (norm below :data:`ZERO_NORM`) and return unit ones.

    Raises
    ------
    ValueError
        Not numeric, NaN or infinity, a last axis other than 4, or (with ``normalize``)
        a zero quaternion.

    Examples
    --------
    >>> check_quat("q", [2.0, 0, 0, 0], normalize=True)
    array([1., 0., 0., 0.])
    """
    if not isinstance(name, str):
        raise ValueError(f"`name` must be the parameter's name, a str; got {name!r}")
    arr = as_finite_array(name, q, last_axis=4)
    if not check_flag("normalize", normalize):
        return arr
    return _unit(name, arr, "a non-zero quaternion (a zero one gives no rotation)")


def quat_identity(shape: int | tuple[int, ...] = ()) -> np.ndarray:
    """The identity rotation [1, 0, 0, 0], repeated over ``shape``.

    Parameters
    ----------
    shape : int or tuple of int
        Batch shape; ``()`` gives one quaternion of shape (4,).

    Returns
    -------
    ndarray, shape shape + (4,)

    Examples
    --------
    >>> quat_identity(2)
    array([[1., 0., 0., 0.],
           [1., 0., 0., 0.]])

    Taught in: chapters/04_rotations.ipynb
    """
    shape = _check_batch("shape", shape)
    return np.concatenate([np.ones(shape + (1,)), np.zeros(shape + (3,))], axis=-1)


def quat_multiply(q1: npt.ArrayLike, q2: npt.ArrayLike) -> np.ndarray:
    """Hamilton product q1 q2, broadcast over leading axes.

    .. math::

        [s_1; \\mathbf{v}_1] [s_2; \\mathbf{v}_2] =
        [s_1 s_2 - \\mathbf{v}_1 \\cdot \\mathbf{v}_2;\\;
         s_1 \\mathbf{v}_2 + s_2 \\mathbf{v}_1 + \\mathbf{v}_1 \\times \\mathbf{v}_2]

    For unit quaternions, q1 q2 is the rotation q2 followed by q1 (as the matrix
    product R1 R2 acting on column vectors). The product is associative, not commutative.

    Parameters
    ----------
    q1, q2 : array-like, shape (..., 4)
        Quaternions [s, x, y, z] (any norm).

    Returns
    -------
    ndarray, shape broadcast(q1, q2)

    Raises
    ------
    ValueError
        Wrong last axis, NaN or infinite entries, batch shapes that do not broadcast, or
        a product too large for floating point.

    References
    ----------
    Shoemake, K. (1985). Animating rotation with quaternion curves. SIGGRAPH '85, 245-254.

    Examples
    --------
    >>> i, j = [0, 1, 0, 0], [0, 0, 1, 0]
    >>> quat_multiply(i, j)           # i j = k
    array([0., 0., 0., 1.])

    Taught in: chapters/04_rotations.ipynb
    """
    a, b = check_quat("q1", q1), check_quat("q2", q2)
    check_broadcast(q1=a.shape[:-1], q2=b.shape[:-1])
    s1, x1, y1, z1 = np.moveaxis(a, -1, 0)
    s2, x2, y2, z2 = np.moveaxis(b, -1, 0)
    with np.errstate(over="ignore", invalid="ignore"):
        out = np.stack(
            [
                s1 * s2 - x1 * x2 - y1 * y2 - z1 * z2,
                s1 * x2 + x1 * s2 + y1 * z2 - z1 * y2,
                s1 * y2 - x1 * z2 + y1 * s2 + z1 * x2,
                s1 * z2 + x1 * y2 - y1 * x2 + z1 * s2,
            ],
            axis=-1,
        )
    return _finite(out, "`q1` and `q2`", "their product")


def quat_conjugate(q: npt.ArrayLike) -> np.ndarray:
    """Conjugate [s; -v]: the inverse rotation for a unit quaternion.

    Parameters
    ----------
    q : array-like, shape (..., 4)
        Quaternions [s, x, y, z].

    Returns
    -------
    ndarray, shape (..., 4)

    Examples
    --------
    >>> quat_conjugate([1.0, 2.0, 3.0, 4.0])
    array([ 1., -2., -3., -4.])

    Taught in: chapters/04_rotations.ipynb
    """
    out = check_quat("q", q).copy()
    out[..., 1:] = 0.0 - out[..., 1:]  # "0.0 -" avoids printing -0.
    return out


def quat_norm(q: npt.ArrayLike) -> np.ndarray:
    """Norm |q| = sqrt(s^2 + x^2 + y^2 + z^2).

    Parameters
    ----------
    q : array-like, shape (..., 4)
        Quaternions [s, x, y, z].

    Computed without overflow or underflow: rows with huge or tiny components are divided
    by their largest component before squaring.

    Returns
    -------
    ndarray, shape (...)

    Raises
    ------
    ValueError
        A wrong shape, NaN or infinity, or a norm above the largest float.

    Examples
    --------
    >>> float(quat_norm([1.0, 1.0, 1.0, 1.0]))
    2.0

    Taught in: chapters/04_rotations.ipynb
    """
    return _finite(_norm(check_quat("q", q)), "`q`", "its norm")


def quat_normalize(q: npt.ArrayLike) -> np.ndarray:
    """Unit quaternion q / |q| (same rotation).

    Parameters
    ----------
    q : array-like, shape (..., 4)
        Non-zero quaternions [s, x, y, z].

    Rows with huge components (whose squares would overflow) are divided by their largest
    component first, so any finite non-zero quaternion is normalised to rounding.

    Returns
    -------
    ndarray, shape (..., 4)

    Raises
    ------
    ValueError
        A zero quaternion (norm below :data:`ZERO_NORM`), a wrong shape, NaN or infinity.

    Examples
    --------
    >>> quat_normalize([0.0, 0.0, 3.0, 4.0])
    array([0. , 0. , 0.6, 0.8])

    Taught in: chapters/04_rotations.ipynb
    """
    return check_quat("q", q, normalize=True)


def quat_inverse(q: npt.ArrayLike) -> np.ndarray:
    """Multiplicative inverse q^{-1} = [s; -v] / |q|^2, so that q q^{-1} = [1; 0].

    Note the square: the chapter prints 1/|q|, which agrees only for unit quaternions.

    Parameters
    ----------
    q : array-like, shape (..., 4)
        Non-zero quaternions [s, x, y, z].

    Returns
    -------
    ndarray, shape (..., 4)

    Raises
    ------
    ValueError
        A zero quaternion, a wrong shape, NaN or infinity.

    Examples
    --------
    >>> quat_inverse([2.0, 0.0, 0.0, 0.0])
    array([0.5, 0. , 0. , 0. ])

    Taught in: chapters/04_rotations.ipynb
    """
    arr = check_quat("q", q)
    unit = _unit("q", arr.copy(), "a non-zero quaternion (a zero one has no inverse)")
    m, _, r = _scaled(arr)  # 1/|q| = (1/m) / r without forming |q|, which may overflow
    out = unit / m[..., None] / r[..., None]
    out[..., 1:] = 0.0 - out[..., 1:]
    return out


def quat_rotate(q: npt.ArrayLike, p: npt.ArrayLike) -> np.ndarray:
    """Rotate points p by q: the vector part of q [0; p] q^{-1}.

    Computed without the two full products, with w = 2 v × p:

    .. math::

        \\mathbf{p}' = \\mathbf{p} + s\\,\\mathbf{w} + \\mathbf{v} \\times \\mathbf{w}

    equal to the vector part of :math:`q\\,[0; \\mathbf{p}]\\,q^{-1}` (q is normalised first).

    Parameters
    ----------
    q : array-like, shape (..., 4)
        Non-zero quaternions [s, x, y, z].
    p : array-like, shape (..., 3)
        Points or vectors; broadcast against q's leading axes.

    Returns
    -------
    ndarray, shape broadcast(q[..., 0], p[..., 0]) + (3,)

    Raises
    ------
    ValueError
        A zero quaternion, wrong shapes, batch shapes that do not broadcast, or points
        too large for floating point.

    Examples
    --------
    >>> q = quat_from_axis_angle([0, 0, 1], 90, degrees=True)
    >>> np.round(quat_rotate(q, [1.0, 0.0, 0.0]), 12) + 0.0   # x goes to y
    array([0., 1., 0.])

    Taught in: chapters/04_rotations.ipynb
    """
    unit = check_quat("q", q, normalize=True)
    points = as_finite_array("p", p, last_axis=3)
    check_broadcast(q=unit.shape[:-1], p=points.shape[:-1])
    s, v = unit[..., :1], unit[..., 1:]
    v, points = np.broadcast_arrays(v, points)
    with np.errstate(over="ignore", invalid="ignore"):
        w = 2.0 * np.cross(v, points)
        out = points + s * w + np.cross(v, w)
    return _finite(out, "`p`", "the rotated point")


def quat_from_axis_angle(
    axis: npt.ArrayLike, angle: npt.ArrayLike, degrees: bool = False
) -> np.ndarray:
    """Unit quaternion of the rotation by ``angle`` about ``axis`` (right-hand rule).

    .. math::

        q = [\\cos(\\phi/2);\\; \\sin(\\phi/2)\\,\\mathbf{n}], \\qquad
        \\mathbf{n} = \\text{axis} / |\\text{axis}|

    Parameters
    ----------
    axis : array-like, shape (..., 3)
        Rotation axes (normalised here; must be non-zero).
    angle : array-like, shape (...)
        Angles, broadcast against axis's leading axes; radians unless ``degrees``.
    degrees : bool
        Read ``angle`` in degrees.

    Returns
    -------
    ndarray, shape broadcast(axis[..., 0], angle) + (4,)

    Raises
    ------
    ValueError
        A zero axis, wrong shapes, NaN or infinity.

    Examples
    --------
    >>> np.round(quat_from_axis_angle([0, 0, 2], 180, degrees=True), 12) + 0.0
    array([0., 0., 0., 1.])

    Taught in: chapters/04_rotations.ipynb
    """
    n = _unit("axis", as_finite_array("axis", axis, last_axis=3), "a non-zero vector")
    phi = as_finite_array("angle", angle)
    check_broadcast(axis=n.shape[:-1], angle=phi.shape)
    if check_flag("degrees", degrees):
        phi = np.deg2rad(phi)
    v = np.sin(0.5 * phi)[..., None] * n
    s = np.broadcast_to(np.cos(0.5 * phi), v.shape[:-1])
    return np.concatenate([s[..., None], v], axis=-1)


def axis_angle_from_quat(q: npt.ArrayLike, degrees: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """Unit axis and angle in [0, π] of the rotation q (q and -q give the same answer).

    .. math::

        \\phi = 2\\,\\mathrm{atan2}(|\\mathbf{v}|, |s|), \\qquad
        \\mathbf{n} = \\mathrm{sign}(s)\\,\\mathbf{v} / |\\mathbf{v}|

    ``atan2`` keeps small and near-π angles accurate, where ``2 arccos(s)`` does not.
    For the identity (φ = 0) every axis is valid; [1, 0, 0] is returned.

    Parameters
    ----------
    q : array-like, shape (..., 4)
        Non-zero quaternions [s, x, y, z] (normalised here).
    degrees : bool
        Return the angle in degrees.

    Returns
    -------
    axis : ndarray, shape (..., 3)
        Unit axes.
    angle : ndarray, shape (...)
        Angles in [0, π] (or [0, 180]).

    Raises
    ------
    ValueError
        A zero quaternion, a wrong shape, NaN or infinity.

    Examples
    --------
    >>> axis, angle = axis_angle_from_quat([0.0, 0.0, 0.0, -1.0], degrees=True)
    >>> axis, float(angle)
    (array([0., 0., 1.]), 180.0)

    Taught in: chapters/04_rotations.ipynb
    """
    degrees = check_flag("degrees", degrees)
    unit = quat_canonical(check_quat("q", q, normalize=True))
    v = unit[..., 1:]
    sin_half = _norm(v)  # a vector part below about 1e-154 would square to a subnormal
    angle = 2.0 * np.arctan2(sin_half, unit[..., 0])
    safe = sin_half > 0
    axis = np.where(safe[..., None], _direction(np.where(safe[..., None], v, 1.0)), [1.0, 0.0, 0.0])
    return axis, (np.rad2deg(angle) if degrees else angle)


def quat_canonical(q: npt.ArrayLike) -> np.ndarray:
    """Pick, of q and -q, the one with s >= 0 (ties broken by the first non-zero of x, y, z).

    Both stand for the same rotation; the canonical one makes outputs comparable.

    Parameters
    ----------
    q : array-like, shape (..., 4)
        Quaternions [s, x, y, z].

    Returns
    -------
    ndarray, shape (..., 4)

    Examples
    --------
    >>> quat_canonical([-1.0, 0.0, 0.0, 0.0])
    array([1., 0., 0., 0.])
    >>> quat_canonical([0.0, 0.0, -1.0, 0.0])
    array([0., 0., 1., 0.])

    Taught in: chapters/04_rotations.ipynb
    """
    arr = check_quat("q", q)
    sign = np.sign(arr[..., 0])
    for k in (1, 2, 3):
        sign = np.where(sign == 0, np.sign(arr[..., k]), sign)
    sign = np.where(sign == 0, 1.0, sign)
    return arr * sign[..., None] + 0.0  # "+ 0.0" turns -0. into 0.


def quat_angle_between(q0: npt.ArrayLike, q1: npt.ArrayLike, degrees: bool = False) -> np.ndarray:
    """Angle in [0, π] of the rotation that takes q0 to q1 (geodesic distance on SO(3)).

    .. math::

        r = q_0^{-1} q_1, \\qquad \\theta = 2\\,\\mathrm{atan2}(|\\mathbf{v}_r|, |s_r|)

    The absolute value makes it domain-aware: q1 and -q1 give the same angle.

    Parameters
    ----------
    q0, q1 : array-like, shape (..., 4)
        Non-zero quaternions [s, x, y, z] (normalised here), broadcast together.
    degrees : bool
        Return degrees.

    Returns
    -------
    ndarray, shape broadcast(q0[..., 0], q1[..., 0])

    Raises
    ------
    ValueError
        A zero quaternion, wrong shapes, NaN or infinity.

    Examples
    --------
    >>> q = quat_from_axis_angle([1, 0, 0], 30, degrees=True)
    >>> round(float(quat_angle_between(q, -q, degrees=True)), 9)
    0.0

    Taught in: chapters/04_rotations.ipynb
    """
    degrees = check_flag("degrees", degrees)
    a, b = check_quat("q0", q0, normalize=True), check_quat("q1", q1, normalize=True)
    check_broadcast(q0=a.shape[:-1], q1=b.shape[:-1])
    r = quat_multiply(quat_conjugate(a), b)
    angle = 2.0 * np.arctan2(_norm(r[..., 1:]), np.abs(r[..., 0]))
    return np.rad2deg(angle) if degrees else angle


def quat_distance(q0: npt.ArrayLike, q1: npt.ArrayLike) -> np.ndarray:
    """Chordal distance min(|q0 - q1|, |q0 + q1|) between unit quaternions, in [0, sqrt 2].

    The 4D distance to the nearer of q1 and -q1, so it is zero exactly when the two
    stand for the same rotation; it equals 2 sin(θ/4) for the angle θ between them.

    Parameters
    ----------
    q0, q1 : array-like, shape (..., 4)
        Non-zero quaternions [s, x, y, z] (normalised here), broadcast together.

    Returns
    -------
    ndarray, shape broadcast(q0[..., 0], q1[..., 0])

    Raises
    ------
    ValueError
        A zero quaternion, wrong shapes, NaN or infinity.

    Examples
    --------
    >>> float(quat_distance([1, 0, 0, 0], [-1, 0, 0, 0]))
    0.0

    Taught in: chapters/04_rotations.ipynb
    """
    a = check_quat("q0", q0, normalize=True)
    b = check_quat("q1", q1, normalize=True)
    check_broadcast(q0=a.shape[:-1], q1=b.shape[:-1])
    return np.minimum(np.linalg.norm(a - b, axis=-1), np.linalg.norm(a + b, axis=-1))


def quat_exp(w: npt.ArrayLike) -> np.ndarray:
    """Quaternion exponential exp([a; u]) = e^a [cos|u|; sin|u| u / |u|].

    For a pure quaternion [0; (φ/2) n] this is the unit quaternion of the turn φ about n,
    so ``quat_exp(u * quat_log(q))`` is q to the power u.

    Parameters
    ----------
    w : array-like, shape (..., 4)
        Quaternions [a, ux, uy, uz] (usually a = 0).

    Returns
    -------
    ndarray, shape (..., 4)

    Raises
    ------
    ValueError
        A wrong shape, NaN or infinity, or a scalar part so large that e^a overflows.

    Examples
    --------
    >>> np.round(quat_exp([0.0, 0.0, 0.0, np.pi / 4]), 6)
    array([0.707107, 0.      , 0.      , 0.707107])

    Taught in: chapters/04_rotations.ipynb
    """
    arr = check_quat("w", w)
    length = _finite(_norm(arr[..., 1:]), "the vector parts of `w`", "their length")
    with np.errstate(over="ignore", invalid="ignore"):
        scale = np.exp(arr[..., 0])
        sinc = np.sinc(length / np.pi)  # sin(x)/x without 0/0: np.sinc(y) = sin(πy)/(πy)
        out = np.concatenate(
            [(scale * np.cos(length))[..., None], (scale * sinc)[..., None] * arr[..., 1:]], axis=-1
        )
    return _finite(out, "the scalar parts of `w`", "e^a")


def quat_log(q: npt.ArrayLike) -> np.ndarray:
    """Quaternion logarithm log q = [ln|q|; θ v/|v|] with θ = atan2(|v|, s) in [0, π].

    For a unit quaternion of the turn φ about n this is the pure quaternion
    [0; (φ/2) n] (half the rotation vector). The branch follows q as given: q and -q
    have different logarithms (-q is the turn 2π - φ); make s >= 0 first for the short one.
    A negative real q (the turn by 2π) has log [ln|q|; π n] for any n; n = x is returned.

    Parameters
    ----------
    q : array-like, shape (..., 4)
        Non-zero quaternions [s, x, y, z].

    Returns
    -------
    ndarray, shape (..., 4)

    Raises
    ------
    ValueError
        A zero quaternion, a wrong shape, NaN or infinity.

    Examples
    --------
    >>> q = quat_from_axis_angle([0, 1, 0], np.pi / 2)
    >>> np.round(quat_log(q), 6) + 0.0
    array([0.      , 0.      , 0.785398, 0.      ])

    Taught in: chapters/04_rotations.ipynb
    """
    arr = check_quat("q", q)
    unit = _unit("q", arr.copy(), "a non-zero quaternion (a zero one has no logarithm)")
    m, _, r = _scaled(arr)
    log_norm = np.log(m) + np.log(r)  # ln|q| without forming |q|, which may overflow
    # the angle and the axis depend on the direction of q only: read them off the unit one
    v = unit[..., 1:]
    sin_part = _norm(v)
    theta = np.arctan2(sin_part, unit[..., 0])
    safe = sin_part > 0
    axis = np.where(safe[..., None], _direction(np.where(safe[..., None], v, 1.0)), 0.0)
    vector = theta[..., None] * axis
    vector[..., 0] += np.where(~safe & (arr[..., 0] < 0), np.pi, 0.0)  # log(-1) = [0; π, 0, 0]
    return np.concatenate([log_norm[..., None], vector], axis=-1)


def random_quat(
    rng: np.random.Generator | int, size: int | tuple[int, ...] | None = None
) -> np.ndarray:
    """Unit quaternions of uniformly distributed random rotations.

    Normalised 4D Gaussian samples are uniform on the unit sphere: uniform rotations.

    Parameters
    ----------
    rng : numpy.random.Generator or int
        The generator (or a seed for a new one). Required: no hidden global state.
    size : int or tuple of int, optional
        Batch shape; None gives one quaternion of shape (4,).

    Returns
    -------
    ndarray, shape size + (4,)

    Raises
    ------
    ValueError
        ``rng`` is None or not a generator or non-negative integer seed; ``size`` not a
        batch shape, or more than :data:`MAX_BATCH` quaternions.

    References
    ----------
    Shoemake, K. (1992). Uniform random rotations. Graphics Gems III, 124-132.

    Examples
    --------
    >>> q = random_quat(np.random.default_rng(0), 3)
    >>> q.shape, bool(np.allclose(quat_norm(q), 1.0))
    ((3, 4), True)

    Taught in: chapters/04_rotations.ipynb
    """
    generator = check_rng("rng", rng)
    shape = () if size is None else _check_batch("size", size)
    sample = generator.standard_normal(shape + (4,))  # an all-zero draw has probability 0
    return sample / np.linalg.norm(sample, axis=-1, keepdims=True)
