"""Rotation matrices, Euler and fixed angles, and conversions between them and quaternions.

Euler angles turn about the axes of a frame that moves with the object ("intrinsic",
rotating axes); fixed angles turn about the axes of the world ("extrinsic"). Both come
in 12 orders: 6 Tait-Bryan ("XYZ", ...: three different axes) and 6 proper Euler
("ZXZ", ...: the first axis repeated last). Intrinsic "XYZ" with angles (a, b, c) is
the matrix Rx(a) Ry(b) Rz(c); extrinsic "XYZ" is Rz(c) Ry(b) Rx(a), the same matrix
as intrinsic "ZYX" with the angles reversed.

When the middle angle puts the third rotation axis on top of the first (±90° for
Tait-Bryan, 0° or 180° for proper Euler) only the sum or difference of the outer
angles matters: one degree of freedom is gone (gimbal lock).
:func:`euler_from_quat` then warns with :class:`GimbalLockWarning` and
:func:`euler_rates_jacobian` loses rank.

Conventions: active rotations of column vectors, right-handed axes; quaternions
[s, x, y, z] scalar first; angles in radians unless ``degrees=True``. ``order`` is
always upper case; ``intrinsic`` (not the letter case, as in scipy) picks rotating
or fixed axes.

Taught in: chapters/04_rotations.ipynb
"""

from __future__ import annotations

import warnings

import numpy as np
import numpy.typing as npt

from ._validation import as_finite_array
from .quaternion import ZERO_NORM, check_quat, quat_from_axis_angle, quat_multiply

__all__ = [
    "EULER_ORDERS", "GIMBAL_LOCK_TOL", "GimbalLockWarning", "check_rotation_matrix",
    "euler_from_matrix", "euler_from_quat", "euler_rates_jacobian", "matrix_from_euler",
    "matrix_from_quat", "matrix_lerp", "quat_from_euler", "quat_from_matrix",
]

#: The 12 axis orders: 6 Tait-Bryan, then 6 proper Euler.
EULER_ORDERS = ("XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX", "XYX", "XZX", "YXY", "YZY", "ZXZ", "ZYZ")

#: Radians from the lock within which :func:`euler_from_quat` treats the angles as locked.
GIMBAL_LOCK_TOL = 1e-7

_AXES = np.eye(3)
_BLOCK = 8192  # quaternions per block in matrix_from_quat: temporaries stay in cache
_FEW = 256  # fewer quaternions than this take the checked path (less overhead per call)


class GimbalLockWarning(UserWarning):
    """Euler or fixed angles at gimbal lock: the first and third axes coincide."""


def _check_order(order: str) -> tuple[int, int, int]:
    """Axis indices (0, 1, 2 for X, Y, Z) of a valid order."""
    if isinstance(order, str) and order in EULER_ORDERS:
        return tuple("XYZ".index(c) for c in order)
    if isinstance(order, str) and order.upper() in EULER_ORDERS:
        raise ValueError(
            f"`order` must be upper case, like {order.upper()!r}; got {order!r} "
            "(rotating versus fixed axes is chosen by `intrinsic`, not by letter case "
            "as in scipy)"
        )
    raise ValueError(f"`order` must be one of {', '.join(EULER_ORDERS)}; got {order!r}")


def _check_angles(angles: npt.ArrayLike, degrees: bool) -> np.ndarray:
    arr = as_finite_array("angles", angles, last_axis=3)
    return np.deg2rad(arr) if degrees else arr


def _elementary(axis: int, angle: np.ndarray) -> np.ndarray:
    """Matrices (..., 3, 3) of turns by ``angle`` about coordinate axis 0, 1 or 2."""
    c, s = np.cos(angle), np.sin(angle)
    out = np.zeros(np.shape(angle) + (3, 3))
    j, k = (axis + 1) % 3, (axis + 2) % 3
    out[..., axis, axis] = 1.0
    out[..., j, j], out[..., j, k], out[..., k, j], out[..., k, k] = c, -s, s, c
    return out


def check_rotation_matrix(
    name: str, R: npt.ArrayLike, tol: float = 1e-6, dims: tuple[int, ...] = (3,)
) -> np.ndarray:
    """Validate rotation matrices (..., d, d) and return them as a float array.

    A rotation matrix has orthonormal columns (R^T R = I) and determinant +1; an
    orthonormal matrix with determinant -1 is a reflection (a mirror image).

    Parameters
    ----------
    name : str
        Parameter name used in error messages.
    R : array-like, shape (..., d, d)
        Matrices acting on column vectors.
    tol : float
        Largest accepted entry of |R^T R - I| (raise it for hand-typed matrices).
    dims : tuple of int
        Accepted sizes d (3, or (2, 3) to allow 2D rotations too).

    Raises
    ------
    ValueError
        Wrong shape, NaN or infinity, columns not orthonormal (the error and where),
        or a reflection (det = -1).

    Examples
    --------
    >>> check_rotation_matrix("R", np.diag([1.0, 1.0, -1.0]))
    Traceback (most recent call last):
    ...
    ValueError: `R` must be a rotation matrix; got a reflection: det = -1
    """
    arr = as_finite_array(name, R)
    if arr.ndim < 2 or arr.shape[-1] != arr.shape[-2] or arr.shape[-1] not in dims:
        want = " or ".join(f"(..., {d}, {d})" for d in dims)
        raise ValueError(f"`{name}` must have shape {want}; got shape {arr.shape}")
    gram = np.swapaxes(arr, -1, -2) @ arr
    error = np.abs(gram - np.eye(arr.shape[-1])).max(axis=(-1, -2))
    det = np.linalg.det(arr)
    tolerance = f" (tolerance {tol:g})"
    checks = ((error, error > tol, "columns not orthonormal: max error {:.3g}{}" + tolerance),
              (det, det < 0, "a reflection: det = {:.3g}{}"))
    for value, bad, reason in checks:
        if bad.any():
            index = tuple(int(i) for i in np.argwhere(bad)[0])
            where = f" at index {index[0] if len(index) == 1 else index}" if index else ""
            raise ValueError(
                f"`{name}` must be a rotation matrix; got " + reason.format(value[index], where)
            )
    return arr


def matrix_from_quat(q: npt.ArrayLike) -> np.ndarray:
    """Rotation matrix of a quaternion (normalised first).

    .. math::

        R = \\begin{bmatrix}
        1 - 2(y^2 + z^2) & 2(xy - sz) & 2(xz + sy) \\\\
        2(xy + sz) & 1 - 2(x^2 + z^2) & 2(yz - sx) \\\\
        2(xz - sy) & 2(yz + sx) & 1 - 2(x^2 + y^2) \\end{bmatrix}

    so that ``R @ p`` equals ``quat_rotate(q, p)``; q and -q give the same R.

    Parameters
    ----------
    q : array-like, shape (..., 4)
        Non-zero quaternions [s, x, y, z].

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Raises
    ------
    ValueError
        A zero quaternion, a wrong shape, NaN or infinity.

    References
    ----------
    Shoemake, K. (1985). Animating rotation with quaternion curves. SIGGRAPH '85, 245-254.

    Examples
    --------
    >>> np.round(matrix_from_quat([np.sqrt(0.5), 0, 0, np.sqrt(0.5)]), 12) + 0.0
    array([[ 0., -1.,  0.],
           [ 1.,  0.,  0.],
           [ 0.,  0.,  1.]])

    Taught in: chapters/04_rotations.ipynb
    """
    fast = _matrix_from_quat_fast(q)
    if fast is not None:
        return fast
    # Bad input, or norms so large that their squares overflow: the checked path.
    unit = check_quat("q", q, normalize=True)
    s, x, y, z = np.ascontiguousarray(np.moveaxis(unit, -1, 0))  # contiguous: 2x faster
    x2, y2, z2 = 2 * x, 2 * y, 2 * z
    xx, yy, zz, xy, xz, yz = x * x2, y * y2, z * z2, x * y2, x * z2, y * z2
    sx, sy, sz = s * x2, s * y2, s * z2
    out = np.empty((3, 3) + unit.shape[:-1])
    out[0, 0], out[0, 1], out[0, 2] = 1 - (yy + zz), xy - sz, xz + sy
    out[1, 0], out[1, 1], out[1, 2] = xy + sz, 1 - (xx + zz), yz - sx
    out[2, 0], out[2, 1], out[2, 2] = xz - sy, yz + sx, 1 - (xx + yy)
    return np.ascontiguousarray(np.moveaxis(out, (0, 1), (-2, -1)))


def _matrix_from_quat_fast(q: npt.ArrayLike) -> np.ndarray | None:
    """:func:`matrix_from_quat` of valid input in blocks, or None to take the checked path.

    numpy is slow on short last axes, so each block of :data:`_BLOCK` quaternions is
    transposed to shape (4, block), the nine entries are computed as contiguous rows of a
    (9, block) buffer allocated once, and one transposed copy writes them into the
    (..., 3, 3) result. The normalisation is folded into the factor k = 2 / |q|^2 (the
    formula above with 2 replaced by k), so q is neither copied whole nor normalised. A
    NaN or infinity makes |q|^2 NaN or infinite, so the min and max of |q|^2 per block
    validate the input at no extra pass.
    """
    try:
        arr = np.asarray(q, dtype=float)
    except (TypeError, ValueError):
        return None
    if arr.shape[-1:] != (4,) or arr.size < 4 * _FEW:
        return None  # bad input, or a few quaternions: the checked path has less overhead
    flat = arr.reshape(-1, 4)
    count = flat.shape[0]
    out = np.empty((count, 3, 3))
    entries = out.reshape(count, 9)
    rows = min(_BLOCK, count)
    q_buf, r_buf, p_buf, k_buf = (np.empty((4, rows)), np.empty((9, rows)),
                                  np.empty((8, rows)), np.empty(rows))
    smallest = ZERO_NORM**2
    for i in range(0, count, _BLOCK):
        j = min(i + _BLOCK, count)
        m = j - i
        qt, r, k = q_buf[:, :m], r_buf[:, :m], k_buf[:m]
        np.copyto(qt, flat[i:j].T)
        np.einsum("ij,ij->j", qt, qt, out=k)
        if not (k.min() >= smallest and k.max() <= 1e300):  # False for NaN too
            return None
        np.divide(2.0, k, out=k)
        s, x, y, z = qt
        xk, yk, zk, xx, yy, zz, a, b = p_buf[:, :m]
        np.multiply(x, k, out=xk)
        np.multiply(y, k, out=yk)
        np.multiply(z, k, out=zk)
        np.multiply(x, xk, out=xx)
        np.multiply(y, yk, out=yy)
        np.multiply(z, zk, out=zz)
        np.subtract(1.0, yy, out=r[0])
        r[0] -= zz
        np.subtract(1.0, xx, out=r[4])
        r[4] -= zz
        np.subtract(1.0, xx, out=r[8])
        r[8] -= yy
        for p, f, g, e, e_t in ((x, yk, zk, 1, 3), (x, zk, yk, 6, 2), (y, zk, xk, 5, 7)):
            np.multiply(p, f, out=a)
            np.multiply(s, g, out=b)
            np.subtract(a, b, out=r[e])  # e.g. R01 = k(xy - sz) and R10 = k(xy + sz)
            np.add(a, b, out=r[e_t])
        np.copyto(entries[i:j], r.T)
    return out.reshape(arr.shape[:-1] + (3, 3))


def quat_from_matrix(R: npt.ArrayLike, tol: float = 1e-6) -> np.ndarray:
    """Unit quaternion (s >= 0) of a rotation matrix, by Shepperd's method.

    Four vectors built from R's entries equal q scaled by 4s, 4x, 4y and 4z, e.g.

    .. math::

        4s\\,q = [1 + \\mathrm{tr} R;\\; R_{21} - R_{12},\\; R_{02} - R_{20},\\; R_{10} - R_{01}]

    Shepperd normalises the one with the largest scale (the largest of tr R, R_00, R_11,
    R_22, in Markley's form), so no precision is lost to a small divisor.

    Parameters
    ----------
    R : array-like, shape (..., 3, 3)
        Rotation matrices acting on column vectors.
    tol : float
        Largest accepted entry of |R^T R - I|.

    Returns
    -------
    ndarray, shape (..., 4)
        [s, x, y, z] with s >= 0.

    Raises
    ------
    ValueError
        Wrong shape, NaN or infinity, columns not orthonormal, or a reflection (det = -1).

    References
    ----------
    Shepperd, S. W. (1978). Quaternion from rotation matrix. J. Guidance and Control 1(3).
    Markley, F. L. (2008). Unit quaternion from rotation matrix. J. Guidance, Control,
    and Dynamics 31(2), 440-442.

    Examples
    --------
    >>> np.round(quat_from_matrix(np.diag([-1.0, -1.0, 1.0])), 12) + 0.0
    array([0., 0., 0., 1.])

    Taught in: chapters/04_rotations.ipynb
    """
    m = check_rotation_matrix("R", R, tol)
    m00, m11, m22 = m[..., 0, 0], m[..., 1, 1], m[..., 2, 2]
    trace = m00 + m11 + m22
    a, b, c = m[..., 2, 1] - m[..., 1, 2], m[..., 0, 2] - m[..., 2, 0], m[..., 1, 0] - m[..., 0, 1]
    xy, xz, yz = m[..., 0, 1] + m[..., 1, 0], m[..., 0, 2] + m[..., 2, 0], m[..., 1, 2] + m[..., 2, 1]
    candidates = np.stack([np.stack([1 + trace, a, b, c], axis=-1),  # 4s q, 4x q, 4y q, 4z q
                           np.stack([a, 1 + 2 * m00 - trace, xy, xz], axis=-1),
                           np.stack([b, xy, 1 + 2 * m11 - trace, yz], axis=-1),
                           np.stack([c, xz, yz, 1 + 2 * m22 - trace], axis=-1)], axis=-2)
    pick = np.argmax(np.stack([trace, m00, m11, m22], axis=-1), axis=-1)
    q = np.take_along_axis(candidates, pick[..., None, None], axis=-2)[..., 0, :]
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    return np.where(q[..., :1] < 0, -q, q) + 0.0


def matrix_lerp(R0: npt.ArrayLike, R1: npt.ArrayLike, t: npt.ArrayLike) -> np.ndarray:
    """Element-wise linear interpolation (1 - t) R0 + t R1: the naive way, for contrast.

    The result is in general *not* a rotation: it shrinks and shears the object. In 2D,
    halfway between the turns by +90° and -90° is the null matrix; in 3D, halfway
    between Rz(+90°) and Rz(-90°) is diag(0, 0, 1), which squashes the object onto the
    z axis. (The 3D null matrix cannot occur: it would need R1 = -R0, a reflection.)

    Parameters
    ----------
    R0, R1 : array-like, shape (..., d, d) with d = 2 or 3
        Rotation matrices (validated: orthonormal, det +1).
    t : array-like, shape (...)
        Blend parameters (not limited to [0, 1]), broadcast against the matrices.

    Returns
    -------
    ndarray, shape broadcast(R0[..., 0, 0], R1[..., 0, 0], t) + (d, d)

    Raises
    ------
    ValueError
        Inputs that are not rotation matrices, or of different sizes.

    Examples
    --------
    >>> matrix_lerp([[0, 1], [-1, 0]], [[0, -1], [1, 0]], 0.5)
    array([[0., 0.],
           [0., 0.]])

    Taught in: chapters/04_rotations.ipynb
    """
    a = check_rotation_matrix("R0", R0, dims=(2, 3))
    b = check_rotation_matrix("R1", R1, dims=(2, 3))
    if a.shape[-1] != b.shape[-1]:
        raise ValueError(
            f"`R1` must be the same size as `R0` ({a.shape[-1]}x{a.shape[-1]}); "
            f"got shape {b.shape}"
        )
    u = as_finite_array("t", t)[..., None, None]
    return (1.0 - u) * a + u * b


def matrix_from_euler(
    angles: npt.ArrayLike, order: str, intrinsic: bool = True, degrees: bool = False
) -> np.ndarray:
    """Rotation matrix of Euler (intrinsic) or fixed (extrinsic) angles.

    With axes A, B, C = ``order`` and angles (θ1, θ2, θ3):

    .. math::

        \\text{intrinsic: } R = R_A(\\theta_1) R_B(\\theta_2) R_C(\\theta_3), \\qquad
        \\text{extrinsic: } R = R_C(\\theta_3) R_B(\\theta_2) R_A(\\theta_1)

    Intrinsic: turn about A, then about the *moved* B, then the twice-moved C.
    Extrinsic: turn about the world's A, then the world's B, then the world's C.

    Parameters
    ----------
    angles : array-like, shape (..., 3)
        (θ1, θ2, θ3), radians unless ``degrees``.
    order : str
        One of :data:`EULER_ORDERS`, upper case (e.g. "ZYX", "ZXZ").
    intrinsic : bool
        Rotating axes (True, Euler angles) or fixed axes (False, fixed angles).
    degrees : bool
        Read ``angles`` in degrees.

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Raises
    ------
    ValueError
        An unknown or lower-case order, a wrong shape, NaN or infinity.

    Examples
    --------
    >>> R = matrix_from_euler([90, 0, 0], "ZYX", degrees=True)
    >>> np.round(R @ [1.0, 0.0, 0.0], 12) + 0.0
    array([0., 1., 0.])

    Taught in: chapters/04_rotations.ipynb
    """
    axes = _check_order(order)
    theta = _check_angles(angles, degrees)
    mats = [_elementary(axes[k], theta[..., k]) for k in range(3)]
    if not intrinsic:
        mats = mats[::-1]
    return mats[0] @ mats[1] @ mats[2]


def quat_from_euler(
    angles: npt.ArrayLike, order: str, intrinsic: bool = True, degrees: bool = False
) -> np.ndarray:
    """Unit quaternion of Euler (intrinsic) or fixed (extrinsic) angles.

    .. math::

        \\text{intrinsic: } q = q_A(\\theta_1)\\, q_B(\\theta_2)\\, q_C(\\theta_3), \\qquad
        \\text{extrinsic: } q = q_C(\\theta_3)\\, q_B(\\theta_2)\\, q_A(\\theta_1)

    with :math:`q_A(\\theta) = [\\cos(\\theta/2); \\sin(\\theta/2)\\,\\mathbf{e}_A]`.

    Parameters
    ----------
    angles : array-like, shape (..., 3)
        (θ1, θ2, θ3), radians unless ``degrees``.
    order : str
        One of :data:`EULER_ORDERS`, upper case.
    intrinsic : bool
        Rotating axes (True) or fixed axes (False).
    degrees : bool
        Read ``angles`` in degrees.

    Returns
    -------
    ndarray, shape (..., 4)
        [s, x, y, z] (not canonicalised: s may be negative).

    Raises
    ------
    ValueError
        An unknown or lower-case order, a wrong shape, NaN or infinity.

    Examples
    --------
    >>> np.round(quat_from_euler([0, 0, 180], "XYZ", degrees=True), 12) + 0.0
    array([0., 0., 0., 1.])

    Taught in: chapters/04_rotations.ipynb
    """
    axes = _check_order(order)
    theta = _check_angles(angles, degrees)
    quats = [quat_from_axis_angle(_AXES[axes[k]], theta[..., k]) for k in range(3)]
    if not intrinsic:
        quats = quats[::-1]
    return quat_multiply(quat_multiply(quats[0], quats[1]), quats[2])


def _euler_from_unit_quat(
    q: np.ndarray, axes: tuple[int, int, int], intrinsic: bool
) -> tuple[np.ndarray, np.ndarray]:
    """Angles (..., 3) and the lock mask (...), by Bernardes & Viollet's direct method.

    Works in the extrinsic order; intrinsic ABC is extrinsic CBA with the angles reversed.
    A Tait-Bryan order is first turned into a proper one by a fixed 90° change of frame.
    """
    i, j, k = axes[::-1] if intrinsic else axes
    proper = i == k
    if proper:
        k = 3 - i - j
    sign = (i - j) * (j - k) * (k - i) / 2  # +1 for a cyclic (i, j, k), -1 otherwise
    s, qi, qj, qk = q[..., 0], q[..., i + 1], q[..., j + 1], q[..., k + 1] * sign
    if proper:
        a, b, c, d = s, qi, qj, qk
    else:
        a, b, c, d = s - qj, qi + qk, qj + s, qk - qi
    middle = 2.0 * np.arctan2(np.hypot(c, d), np.hypot(a, b))  # in [0, π]
    half_sum, half_diff = np.arctan2(b, a), np.arctan2(d, c)
    first, third = half_sum - half_diff, half_sum + half_diff
    at_zero = middle <= GIMBAL_LOCK_TOL
    at_pi = middle >= np.pi - GIMBAL_LOCK_TOL
    # At the lock only the sum (middle 0) or difference (middle π) of the outer angles is
    # known: set the user's third angle to 0 and give the whole turn to the first.
    if intrinsic:  # the user's third angle is the extrinsic first one
        third = np.where(at_zero, 2 * half_sum, np.where(at_pi, 2 * half_diff, third))
        first = np.where(at_zero | at_pi, 0.0, first)
    else:
        first = np.where(at_zero, 2 * half_sum, np.where(at_pi, -2 * half_diff, first))
        third = np.where(at_zero | at_pi, 0.0, third)
    if not proper:
        third = third * sign
        middle = middle - np.pi / 2
    wrap = lambda x: np.pi - np.mod(np.pi - x, 2 * np.pi)  # noqa: E731 - into (-π, π]
    angles = np.stack([wrap(first), middle, wrap(third)], axis=-1)
    return (angles[..., ::-1] if intrinsic else angles) + 0.0, at_zero | at_pi


def _lock_message(locked: np.ndarray, order: str, intrinsic: bool) -> str | None:
    """The GimbalLockWarning text, or None when nothing is locked."""
    if not locked.any():
        return None
    middle = "±90°" if order[0] != order[2] else "0° or 180°"
    count = f" ({int(locked.sum())} of {locked.size} rotations)" if locked.ndim else ""
    return (
        f"gimbal lock{count}: for {'intrinsic' if intrinsic else 'extrinsic'} {order!r} "
        f"the middle angle is {middle}, so the first and third axes coincide and only "
        "their combined turn is determined; the third angle was set to 0 (the returned "
        "angles still reproduce the rotation)"
    )


def euler_from_quat(
    q: npt.ArrayLike, order: str, intrinsic: bool = True, degrees: bool = False
) -> np.ndarray:
    """Euler (intrinsic) or fixed (extrinsic) angles of quaternions, any of the 12 orders.

    The inverse of :func:`quat_from_euler`, read directly off the quaternion with the
    general method of Bernardes & Viollet (as in scipy). Ranges: θ1, θ3 in (-π, π];
    θ2 in [-π/2, π/2] for Tait-Bryan orders and [0, π] for proper Euler orders.
    q and -q give the same angles.

    At gimbal lock (θ2 within :data:`GIMBAL_LOCK_TOL` of ±π/2, or of 0 or π for proper
    orders) the first and third axes coincide and only θ1 + θ3 (or θ1 - θ3) is fixed by
    the rotation. Then a :class:`GimbalLockWarning` is issued, θ3 is set to 0 and θ1
    carries the whole turn, so the angles still reproduce the rotation.

    Parameters
    ----------
    q : array-like, shape (..., 4)
        Non-zero quaternions [s, x, y, z] (normalised here).
    order : str
        One of :data:`EULER_ORDERS`, upper case.
    intrinsic : bool
        Rotating axes (True) or fixed axes (False).
    degrees : bool
        Return degrees.

    Returns
    -------
    ndarray, shape (..., 3)

    Warns
    -----
    GimbalLockWarning
        When any input is at gimbal lock for this order.

    Raises
    ------
    ValueError
        A zero quaternion, an unknown or lower-case order, a wrong shape, NaN or infinity.

    References
    ----------
    Bernardes, E. and Viollet, S. (2022). Quaternion to Euler angles conversion: a direct,
    general and computationally efficient method. PLoS ONE 17(11): e0276302.

    Examples
    --------
    >>> q = quat_from_euler([10, 20, 30], "ZXZ", degrees=True)
    >>> np.round(euler_from_quat(q, "ZXZ", degrees=True), 9)
    array([10., 20., 30.])

    Taught in: chapters/04_rotations.ipynb
    """
    axes = _check_order(order)
    unit = check_quat("q", q, normalize=True)
    angles, locked = _euler_from_unit_quat(unit, axes, intrinsic)
    message = _lock_message(locked, order, intrinsic)
    if message:
        warnings.warn(message, GimbalLockWarning, stacklevel=2)
    return np.rad2deg(angles) if degrees else angles


def euler_from_matrix(R: npt.ArrayLike, order: str, intrinsic: bool = True, degrees: bool = False,
                      tol: float = 1e-6) -> np.ndarray:
    """Euler or fixed angles of rotation matrices: :func:`euler_from_quat` of the matrix.

    Parameters
    ----------
    R : array-like, shape (..., 3, 3)
        Rotation matrices.
    order, intrinsic, degrees
        As in :func:`euler_from_quat`.
    tol : float
        Orthonormality tolerance, as in :func:`quat_from_matrix`.

    Returns
    -------
    ndarray, shape (..., 3)

    Warns
    -----
    GimbalLockWarning
        When any input is at gimbal lock for this order.

    Raises
    ------
    ValueError
        Not a rotation matrix (with the reason), an unknown or lower-case order.

    Examples
    --------
    >>> R = matrix_from_euler([0.1, 0.2, 0.3], "YXZ", intrinsic=False)
    >>> np.round(euler_from_matrix(R, "YXZ", intrinsic=False), 12)
    array([0.1, 0.2, 0.3])

    Taught in: chapters/04_rotations.ipynb
    """
    axes = _check_order(order)
    angles, locked = _euler_from_unit_quat(quat_from_matrix(R, tol), axes, intrinsic)
    message = _lock_message(locked, order, intrinsic)
    if message:
        warnings.warn(message, GimbalLockWarning, stacklevel=2)
    return np.rad2deg(angles) if degrees else angles


def euler_rates_jacobian(
    angles: npt.ArrayLike, order: str, intrinsic: bool = True, degrees: bool = False
) -> np.ndarray:
    """The 3x3 matrix J taking angle rates to angular velocity: ω = J dθ/dt.

    Column k is the world-frame axis about which angle k turns at these angles:

    .. math::

        \\text{intrinsic: } J = [\\mathbf{e}_A,\\; R_A \\mathbf{e}_B,\\;
        R_A R_B \\mathbf{e}_C], \\qquad
        \\text{extrinsic: } J = [R_C R_B \\mathbf{e}_A,\\; R_C \\mathbf{e}_B,\\;
        \\mathbf{e}_C]

    At gimbal lock the first and third columns are parallel and J has rank 2: no choice
    of angle rates turns the object about the missing direction. Its smallest singular
    value is sqrt(1 - |sin θ2|) for Tait-Bryan orders and sqrt(1 - |cos θ2|) for proper
    Euler orders, falling to 0 at the lock. (ω in the body frame is R^T ω: same singular
    values.)

    Parameters
    ----------
    angles : array-like, shape (..., 3)
        (θ1, θ2, θ3), radians unless ``degrees``.
    order : str
        One of :data:`EULER_ORDERS`, upper case.
    intrinsic : bool
        Rotating axes (True) or fixed axes (False).
    degrees : bool
        Read ``angles`` in degrees. J itself always maps rad/s to rad/s.

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Raises
    ------
    ValueError
        An unknown or lower-case order, a wrong shape, NaN or infinity.

    Examples
    --------
    >>> J = euler_rates_jacobian([0, 90, 0], "XYZ", degrees=True)
    >>> round(float(np.linalg.svd(J, compute_uv=False)[-1]), 6)
    0.0

    Taught in: chapters/04_rotations.ipynb
    """
    axes = _check_order(order)
    theta = _check_angles(angles, degrees)
    mats = [_elementary(axes[k], theta[..., k]) for k in range(3)]
    e = [np.broadcast_to(_AXES[a], theta.shape) for a in axes]
    if intrinsic:
        first_two = mats[0] @ mats[1]
        cols = [e[0], (mats[0] @ e[1][..., None])[..., 0], (first_two @ e[2][..., None])[..., 0]]
    else:
        last_two = mats[2] @ mats[1]
        cols = [(last_two @ e[0][..., None])[..., 0], (mats[2] @ e[1][..., None])[..., 0], e[2]]
    return np.stack(cols, axis=-1)
