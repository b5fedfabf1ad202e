"""Rotation matrices and their conversions to and from quaternions and rotation vectors; a
camera's look-at rotation; element-wise matrix blending, the naive interpolation that fails.

A rotation matrix is orthonormal with determinant +1 (a reflection has -1). Euler and
fixed angles, and the turns about one coordinate axis, are in :mod:`sandbox.rotations.euler`.
Large batches of :func:`matrix_from_quat` run on the blocked kernel of
:mod:`sandbox.rotations._fast`, which gives the same numbers.

Conventions: active rotations of column vectors (p' = R p), right-handed axes;
quaternions [s, x, y, z] scalar first.

Taught in: chapters/04_rotations.ipynb
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from ..checks import as_finite_array, check_broadcast, check_flag, check_int, check_positive
from ..vectors import row_norms_scaled
from . import _fast
from .quaternion import ZERO_NORM, axis_angle_from_quat, check_quat

__all__ = [
    "check_rotation_matrix",
    "matrix_from_axis_angle",
    "matrix_from_quat",
    "matrix_lerp",
    "quat_from_matrix",
    "quat_look_at",
    "rotvec_from_matrix",
]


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
        a reflection (det = -1), or a ``tol`` that is negative or not finite.

    Examples
    --------
    >>> check_rotation_matrix("R", np.diag([1.0, 1.0, -1.0]))
    Traceback (most recent call last):
    ...
    ValueError: `R` must be a rotation matrix; got a reflection: det = -1
    """
    if not isinstance(name, str):
        raise ValueError(f"`name` must be the parameter's name, a str; got {name!r}")
    tol = check_positive("tol", tol, strict=False)  # NaN would switch the check off
    sizes = (dims,) if isinstance(dims, (int, np.integer, bool, np.bool_)) else dims
    if not isinstance(sizes, (tuple, list)) or not sizes:
        raise ValueError(f"`dims` must be a tuple of matrix sizes such as (2, 3); got {dims!r}")
    dims = tuple(check_int("dims", d, low=1) for d in sizes)
    arr = as_finite_array(name, R)
    if arr.ndim < 2 or arr.shape[-1] != arr.shape[-2] or arr.shape[-1] not in dims:
        want = " or ".join(f"(..., {d}, {d})" for d in dims)
        raise ValueError(f"`{name}` must have shape {want}; got shape {arr.shape}")
    with np.errstate(over="ignore", invalid="ignore"):  # huge entries: an infinite error
        gram = np.swapaxes(arr, -1, -2) @ arr
        gram = np.where(np.isfinite(gram), gram, np.inf)
    error = np.abs(gram - np.eye(arr.shape[-1])).max(axis=(-1, -2))
    with np.errstate(over="ignore", invalid="ignore"):
        det = np.linalg.det(arr)
    tolerance = f" (tolerance {tol:g})"
    checks = (
        (error, error > tol, "columns not orthonormal: max error {:.3g}{}" + tolerance),
        (det, det < 0, "a reflection: det = {:.3g}{}"),
    )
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
    fast = _fast.matrix_from_quat(q)  # many quaternions: the same numbers, blocked
    if fast is not None:
        return fast
    s, x, y, z = np.moveaxis(check_quat("q", q, normalize=True), -1, 0)
    xx, yy, zz, xy, xz, yz = x * x, y * y, z * z, x * y, x * z, y * z
    sx, sy, sz = s * x, s * y, s * z
    R = np.empty(np.shape(s) + (3, 3))
    R[..., 0, 0], R[..., 0, 1], R[..., 0, 2] = 1 - 2 * (yy + zz), 2 * (xy - sz), 2 * (xz + sy)
    R[..., 1, 0], R[..., 1, 1], R[..., 1, 2] = 2 * (xy + sz), 1 - 2 * (xx + zz), 2 * (yz - sx)
    R[..., 2, 0], R[..., 2, 1], R[..., 2, 2] = 2 * (xz - sy), 2 * (yz + sx), 1 - 2 * (xx + yy)
    return R


def matrix_from_axis_angle(
    axis: npt.ArrayLike, angle: npt.ArrayLike, degrees: bool = False
) -> np.ndarray:
    """Rotation matrix of the turn by ``angle`` about ``axis`` (right-hand rule), by Rodrigues.

    .. math::

        R = I + \\sin\\phi\\, K + (1 - \\cos\\phi)\\, K^2, \\qquad
        K = \\begin{bmatrix} 0 & -n_z & n_y \\\\ n_z & 0 & -n_x \\\\ -n_y & n_x & 0
        \\end{bmatrix}, \\qquad \\mathbf{n} = \\text{axis} / |\\text{axis}|

    (K p = n × p): the same matrix as ``matrix_from_quat(quat_from_axis_angle(axis, angle))``,
    without the quaternion.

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
    ndarray, shape broadcast(axis[..., 0], angle) + (3, 3)

    Raises
    ------
    ValueError
        A zero axis, wrong shapes, shapes that do not broadcast, NaN or infinity.

    References
    ----------
    Rodrigues, O. (1840). Des lois géométriques qui régissent les déplacements d'un système
    solide dans l'espace. J. Math. Pures Appl. 5, 380-440.

    Examples
    --------
    >>> np.round(matrix_from_axis_angle([0, 0, 2], 90, degrees=True), 12) + 0.0
    array([[ 0., -1.,  0.],
           [ 1.,  0.,  0.],
           [ 0.,  0.,  1.]])

    Taught in: chapters/06_skeletons_ik.ipynb
    """
    n = as_finite_array("axis", axis, last_axis=3)
    length = row_norms_scaled(n)
    if (length < ZERO_NORM).any():
        raise ValueError(f"`axis` must be a non-zero vector; got norm {float(length.min()):g}")
    phi = as_finite_array("angle", angle)
    check_broadcast(axis=n.shape[:-1], angle=phi.shape)
    if check_flag("degrees", degrees):
        phi = np.deg2rad(phi)
    x, y, z = np.moveaxis(n / length[..., None], -1, 0)
    o = np.zeros_like(x)
    K = np.stack([o, -z, y, z, o, -x, -y, x, o], axis=-1).reshape(x.shape + (3, 3))
    sin, versine = np.sin(phi)[..., None, None], (1.0 - np.cos(phi))[..., None, None]
    return np.eye(3) + sin * K + versine * (K @ K)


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
        Largest accepted entry of |R^T R - I|, finite and >= 0.

    Returns
    -------
    ndarray, shape (..., 4)
        [s, x, y, z] with s >= 0.

    Raises
    ------
    ValueError
        Wrong shape, NaN or infinity, columns not orthonormal, a reflection (det = -1),
        or a negative or non-finite ``tol``.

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
    xy, xz, yz = (
        m[..., 0, 1] + m[..., 1, 0],
        m[..., 0, 2] + m[..., 2, 0],
        m[..., 1, 2] + m[..., 2, 1],
    )
    candidates = np.stack(
        [
            np.stack([1 + trace, a, b, c], axis=-1),  # 4s q, 4x q, 4y q, 4z q
            np.stack([a, 1 + 2 * m00 - trace, xy, xz], axis=-1),
            np.stack([b, xy, 1 + 2 * m11 - trace, yz], axis=-1),
            np.stack([c, xz, yz, 1 + 2 * m22 - trace], axis=-1),
        ],
        axis=-2,
    )
    pick = np.argmax(np.stack([trace, m00, m11, m22], axis=-1), axis=-1)
    q = np.take_along_axis(candidates, pick[..., None, None], axis=-2)[..., 0, :]
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    return np.where(q[..., :1] < 0, -q, q) + 0.0


def rotvec_from_matrix(R: npt.ArrayLike, tol: float = 1e-6) -> np.ndarray:
    """Rotation vector φ n (the angle φ in [0, π] times the unit axis n) of rotation matrices.

    Read off the quaternion of R (:func:`quat_from_matrix`, Shepperd's method, accurate
    near half turns) by :func:`sandbox.rotations.axis_angle_from_quat`:

    .. math::

        q = [s; \\mathbf{v}], \\qquad
        \\phi = 2\\,\\mathrm{atan2}(|\\mathbf{v}|, s), \\qquad
        \\mathbf{n} = \\mathbf{v} / |\\mathbf{v}|

    so that R is the turn by |φ n| about φ n / |φ n| (right-hand rule); the identity gives
    the zero vector. At φ = π both n and -n are right; the one with s >= 0 is returned.

    Parameters
    ----------
    R : array-like, shape (..., 3, 3)
        Rotation matrices acting on column vectors.
    tol : float
        Largest accepted entry of |R^T R - I|, finite and >= 0.

    Returns
    -------
    ndarray, shape (..., 3)
        Radians times unit axes.

    Raises
    ------
    ValueError
        Wrong shape, NaN or infinity, columns not orthonormal, a reflection (det = -1), or
        a negative or non-finite ``tol``.

    Examples
    --------
    >>> np.round(rotvec_from_matrix([[0, -1, 0], [1, 0, 0], [0, 0, 1]]), 6) + 0.0
    array([0.      , 0.      , 1.570796])

    Taught in: chapters/06_skeletons_ik.ipynb
    """
    axis, angle = axis_angle_from_quat(quat_from_matrix(R, tol))
    return axis * angle[..., None]


def _coordinate_axis_across(back: np.ndarray) -> np.ndarray:
    """Unit vectors across ``back`` (..., 3): the coordinate axis least along it (the first
    of ties), made perpendicular to it."""
    e = np.eye(3)[np.argmin(np.abs(back), axis=-1)]
    across = e - np.sum(e * back, axis=-1, keepdims=True) * back
    return across / row_norms_scaled(across)[..., None]


def quat_look_at(
    eye: npt.ArrayLike, target: npt.ArrayLike, up: npt.ArrayLike = (0.0, 1.0, 0.0)
) -> np.ndarray:
    """Orientation of a camera at ``eye`` looking at ``target``, its top towards ``up``.

    The camera convention of three.js (and OpenGL): a camera looks down its local -z axis,
    with local +y up on the screen and +x to the right; the scene is y-up. The camera's
    rotation has its local axes, seen in the world, as columns:

    .. math::

        \\mathbf{b} = \\frac{\\text{eye} - \\text{target}}{|\\text{eye} - \\text{target}|},
        \\quad
        \\mathbf{r} = \\frac{\\text{up} \\times \\mathbf{b}}{|\\text{up} \\times \\mathbf{b}|},
        \\quad
        \\mathbf{u} = \\mathbf{b} \\times \\mathbf{r}, \\qquad
        R = [\\mathbf{r}\\; \\mathbf{u}\\; \\mathbf{b}]

    so R maps -z onto the viewing direction and the camera does not roll: its x axis stays
    perpendicular to ``up``. Looking straight along ``up`` (from above or below), up × b
    vanishes; then r is the coordinate axis least along b (x for a camera straight above
    the target), made perpendicular to b.

    Parameters
    ----------
    eye : array-like, shape (..., 3)
        Camera positions (scene units).
    target : array-like, shape (..., 3)
        Points looked at; broadcast against ``eye``.
    up : array-like, shape (..., 3)
        The world's up direction (any non-zero length); y by default, as in three.js.

    Returns
    -------
    ndarray, shape broadcast(eye, target, up)[:-1] + (4,)
        Unit quaternions [s, x, y, z] with s >= 0 (three.js stores (x, y, z, w): convert
        with ``widgets.base.convert``).

    Raises
    ------
    ValueError
        Wrong shapes, NaN or infinity, shapes that do not broadcast, ``target`` equal to
        ``eye``, or a zero ``up``.

    References
    ----------
    three.js, ``Matrix4.lookAt`` and ``Object3D.lookAt`` (cameras look down their -z).

    Examples
    --------
    >>> np.round(quat_look_at([0, 0, 5], [0, 0, 0]), 12) + 0.0   # already looking down -z
    array([1., 0., 0., 0.])
    >>> np.round(quat_look_at([5, 0, 0], [0, 0, 0]), 6) + 0.0    # a quarter turn about y
    array([0.707107, 0.      , 0.707107, 0.      ])

    Taught in: chapters/04_rotations.ipynb
    """
    p = as_finite_array("eye", eye, last_axis=3)
    o = as_finite_array("target", target, last_axis=3)
    u = as_finite_array("up", up, last_axis=3)
    check_broadcast(eye=p.shape[:-1], target=o.shape[:-1], up=u.shape[:-1])
    back = p - o
    distance = row_norms_scaled(back)
    if (distance <= 0).any():
        raise ValueError(
            "`target` must differ from `eye` (the camera needs a direction); got both at "
            f"{o.tolist()}"
        )
    length = row_norms_scaled(u)
    if (length < ZERO_NORM).any():
        raise ValueError(f"`up` must be a non-zero vector; got {u.tolist()}")
    back = back / distance[..., None]
    back, u = np.broadcast_arrays(back, u / length[..., None])
    right = np.cross(u, back)
    size = row_norms_scaled(right)
    along_up = size < 1e-12
    right = np.where(
        along_up[..., None],
        _coordinate_axis_across(back),
        right / np.where(along_up, 1.0, size)[..., None],
    )
    frame = np.stack([right, np.cross(back, right), back], axis=-1)
    return quat_from_matrix(frame)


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
            f"`R1` must be the same size as `R0` ({a.shape[-1]}x{a.shape[-1]}); got shape {b.shape}"
        )
    u = as_finite_array("t", t)
    try:
        np.broadcast_shapes(a.shape[:-2], b.shape[:-2], u.shape)
    except ValueError:
        raise ValueError(
            f"the batch shapes must broadcast together; got `R0` {a.shape[:-2]}, "
            f"`R1` {b.shape[:-2]}, `t` {u.shape}"
        ) from None
    u = u[..., None, None]
    with np.errstate(over="ignore", invalid="ignore"):
        out = (1.0 - u) * a + u * b
        far = np.abs(u) > 1  # there R0 + t (R1 - R0), where the two terms do not cancel
        if far.any():
            out = np.where(far, a + u * (b - a), out)
    if not np.isfinite(out).all():
        raise ValueError(
            "`t` is too far outside [0, 1]: the blend overflows the floating-point range"
        )
    return out
