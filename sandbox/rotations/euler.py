"""Euler and fixed angles: turns about one coordinate axis, the 12 axis orders, conversions
to and from matrices and quaternions, gimbal lock, the map from angle rates to angular
velocity, and unwrapping keyed angles.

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

from ..checks import as_finite_array, check_flag
from .conversions import quat_from_matrix
from .quaternion import check_quat

__all__ = [
    "EULER_ORDERS",
    "GIMBAL_LOCK_TOL",
    "GimbalLockWarning",
    "euler_from_matrix",
    "euler_from_quat",
    "euler_rates_jacobian",
    "matrix_from_angle",
    "matrix_from_euler",
    "quat_from_euler",
    "unwrap_euler",
]

#: The 12 axis orders: 6 Tait-Bryan, then 6 proper Euler.
EULER_ORDERS = ("XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX", "XYX", "XZX", "YXY", "YZY", "ZXZ", "ZYZ")

#: Radians from the lock within which :func:`euler_from_quat` treats the angles as locked.
GIMBAL_LOCK_TOL = 1e-7

_AXES = np.eye(3)


class GimbalLockWarning(UserWarning):
    """Euler or fixed angles at gimbal lock: the first and third axes coincide."""


def _check_order(order: str) -> tuple[int, int, int]:
    """Axis indices (0, 1, 2 for X, Y, Z) of a valid order."""
    if isinstance(order, str) and order in EULER_ORDERS:
        i, j, k = ("XYZ".index(c) for c in order)
        return i, j, k
    if isinstance(order, str) and order.upper() in EULER_ORDERS:
        raise ValueError(
            f"`order` must be upper case, like {order.upper()!r}; got {order!r} "
            "(rotating versus fixed axes is chosen by `intrinsic`, not by letter case "
            "as in scipy)"
        )
    raise ValueError(f"`order` must be one of {', '.join(EULER_ORDERS)}; got {order!r}")


def _check_angles(angles: npt.ArrayLike, degrees: bool) -> np.ndarray:
    arr = as_finite_array("angles", angles, last_axis=3)
    return np.deg2rad(arr) if check_flag("degrees", degrees) else arr


def _elementary(axis: int, angle: np.ndarray) -> np.ndarray:
    """Matrices (..., 3, 3) of turns by ``angle`` about coordinate axis 0, 1 or 2."""
    c, s = np.cos(angle), np.sin(angle)
    out = np.zeros(np.shape(angle) + (3, 3))
    j, k = (axis + 1) % 3, (axis + 2) % 3
    out[..., axis, axis] = 1.0
    out[..., j, j], out[..., j, k], out[..., k, j], out[..., k, k] = c, -s, s, c
    return out


def matrix_from_angle(axis: str, angle: npt.ArrayLike, degrees: bool = False) -> np.ndarray:
    """Rotation matrix of the turn by ``angle`` about the coordinate axis X, Y or Z.

    The three elementary turns every Euler-angle set is made of (right-hand rule):

    .. math::

        R_x(\\theta) = \\begin{bmatrix} 1 & 0 & 0 \\\\ 0 & c & -s \\\\ 0 & s & c \\end{bmatrix},
        \\quad
        R_y(\\theta) = \\begin{bmatrix} c & 0 & s \\\\ 0 & 1 & 0 \\\\ -s & 0 & c \\end{bmatrix},
        \\quad
        R_z(\\theta) = \\begin{bmatrix} c & -s & 0 \\\\ s & c & 0 \\\\ 0 & 0 & 1 \\end{bmatrix}

    with c = cos θ and s = sin θ.

    Parameters
    ----------
    axis : {"X", "Y", "Z"}
        The coordinate axis, upper case as in :data:`EULER_ORDERS`.
    angle : array-like, shape (...)
        Angles, radians unless ``degrees``.
    degrees : bool
        Read ``angle`` in degrees.

    Returns
    -------
    ndarray, shape angle.shape + (3, 3)

    Raises
    ------
    ValueError
        An axis other than "X", "Y" or "Z", NaN or infinity.

    Examples
    --------
    >>> np.round(matrix_from_angle("Z", 90, degrees=True) @ [1.0, 0.0, 0.0], 12) + 0.0
    array([0., 1., 0.])

    Taught in: chapters/04_rotations.ipynb
    """
    if not isinstance(axis, str) or axis not in ("X", "Y", "Z"):
        upper = isinstance(axis, str) and axis.upper() in ("X", "Y", "Z")
        hint = f" (upper case, like {axis.upper()!r})" if upper else ""
        raise ValueError(f"`axis` must be one of 'X', 'Y', 'Z'{hint}; got {axis!r}")
    theta = as_finite_array("angle", angle)
    if check_flag("degrees", degrees):
        theta = np.deg2rad(theta)
    return _elementary("XYZ".index(axis), theta)


def _turns(angles: npt.ArrayLike, order: str, degrees: bool):
    """Checked order and angles, and the three elementary turns of the angles about the
    order's axes: (axes, theta (..., 3) in radians, [R1, R2, R3] each (..., 3, 3))."""
    axes = _check_order(order)
    theta = _check_angles(angles, degrees)
    return axes, theta, [_elementary(axes[k], theta[..., k]) for k in range(3)]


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
    mats = _turns(angles, order, degrees)[2]
    if not check_flag("intrinsic", intrinsic):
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
    half = 0.5 * theta
    cos, sin = np.cos(half), np.sin(half)
    turns = [(axes[k], cos[..., k], sin[..., k]) for k in range(3)]
    if not check_flag("intrinsic", intrinsic):
        turns = turns[::-1]
    # q_A q_B q_C, each factor [cos(theta/2); sin(theta/2) e_A] multiplied in as it is: the
    # elementary factors need a fraction of a general Hamilton product's work
    axis, c, s = turns[0]
    q = np.zeros((*theta.shape[:-1], 4))
    q[..., 0] = c
    q[..., 1 + axis] = s
    for axis, c, s in turns[1:]:
        q = _times_elementary(q, axis, c, s)
    return q


def _times_elementary(q: np.ndarray, axis: int, c: np.ndarray, s: np.ndarray) -> np.ndarray:
    """The Hamilton product q [c; s e_a] of quaternions q (..., 4) and an elementary turn
    about coordinate axis a: [q0 c - s v_a;  c v + q0 s e_a + s (v x e_a)], written out per
    component (b and d are the axes after a in cyclic order)."""
    b, d = (axis + 1) % 3, (axis + 2) % 3
    out = np.empty_like(q)
    out[..., 0] = q[..., 0] * c - q[..., 1 + axis] * s
    out[..., 1 + axis] = q[..., 1 + axis] * c + q[..., 0] * s
    # v x e_a has component b = v_d and component d = -v_b (e_b x e_a = -e_d, e_d x e_a = e_b)
    out[..., 1 + b] = q[..., 1 + b] * c + q[..., 1 + d] * s
    out[..., 1 + d] = q[..., 1 + d] * c - q[..., 1 + b] * s
    return out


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
    intrinsic, degrees = check_flag("intrinsic", intrinsic), check_flag("degrees", degrees)
    unit = check_quat("q", q, normalize=True)
    angles, locked = _euler_from_unit_quat(unit, axes, intrinsic)
    message = _lock_message(locked, order, intrinsic)
    if message:
        warnings.warn(message, GimbalLockWarning, stacklevel=2)
    return np.rad2deg(angles) if degrees else angles


def euler_from_matrix(
    R: npt.ArrayLike, order: str, intrinsic: bool = True, degrees: bool = False, tol: float = 1e-6
) -> np.ndarray:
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
    intrinsic, degrees = check_flag("intrinsic", intrinsic), check_flag("degrees", degrees)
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
    axes, theta, mats = _turns(angles, order, degrees)
    e = [np.broadcast_to(_AXES[a], theta.shape) for a in axes]
    if check_flag("intrinsic", intrinsic):
        first_two = mats[0] @ mats[1]
        cols = [e[0], (mats[0] @ e[1][..., None])[..., 0], (first_two @ e[2][..., None])[..., 0]]
    else:
        last_two = mats[2] @ mats[1]
        cols = [(last_two @ e[0][..., None])[..., 0], (mats[2] @ e[1][..., None])[..., 0], e[2]]
    return np.stack(cols, axis=-1)


def unwrap_euler(angles: npt.ArrayLike, degrees: bool = False) -> np.ndarray:
    """Keyed Euler or fixed angles made continuous: no angle jumps by more than half a turn.

    Angles read back from orientations (:func:`euler_from_quat`) lie in (-π, π], so a turn
    that passes ±180° jumps by almost 2π between two keys, and interpolating the numbers
    would spin the object the long way round. Each angle is shifted by whole turns, key
    after key, until it differs from the previous key's by at most π (numpy's ``unwrap``
    on every column), as an animator keys them; every key keeps its orientation.

    Parameters
    ----------
    angles : array-like, shape (n, 3)
        (θ1, θ2, θ3) of n consecutive keys, radians unless ``degrees``.
    degrees : bool
        Read and return degrees (whole turns of 360).

    Returns
    -------
    ndarray, shape (n, 3)

    Raises
    ------
    ValueError
        A wrong shape, NaN or infinity.

    Examples
    --------
    >>> unwrap_euler([[170.0, 0.0, -90.0], [-170.0, 10.0, 90.0]], degrees=True)
    array([[170.,   0., -90.],
           [190.,  10.,  90.]])

    Taught in: chapters/04_rotations.ipynb
    """
    arr = as_finite_array("angles", angles, ndim=2, last_axis=3)
    period = 360.0 if check_flag("degrees", degrees) else 2 * np.pi
    return np.unwrap(arr, axis=0, period=period)
