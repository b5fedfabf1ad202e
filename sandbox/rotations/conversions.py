"""Rotation matrices and their conversions to and from quaternions; element-wise matrix
blending, the naive interpolation that fails.

A rotation matrix is orthonormal with determinant +1 (a reflection has -1). Euler and
fixed angles are in :mod:`sandbox.rotations.euler`.

Conventions: active rotations of column vectors (p' = R p), right-handed axes;
quaternions [s, x, y, z] scalar first.

Taught in: chapters/04_rotations.ipynb
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from ..checks import as_finite_array, check_int, check_positive
from .quaternion import ZERO_NORM, check_quat

__all__ = ["check_rotation_matrix", "matrix_from_quat", "matrix_lerp", "quat_from_matrix"]

_BLOCK = 8192  # quaternions per block in matrix_from_quat: temporaries stay in cache
_FEW = 256  # fewer quaternions than this take the checked path (less overhead per call)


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
        arr = np.asarray(q)
    except (TypeError, ValueError):
        return None
    if arr.dtype.kind not in "fiu":  # complex, text, objects: the checked path explains
        return None
    arr = arr.astype(float, copy=False)
    if arr.shape[-1:] != (4,) or arr.size < 4 * _FEW:
        return None  # bad input, or a few quaternions: the checked path has less overhead
    flat = arr.reshape(-1, 4)
    count = flat.shape[0]
    out = np.empty((count, 3, 3))
    entries = out.reshape(count, 9)
    rows = min(_BLOCK, count)
    q_buf, r_buf, p_buf, k_buf = (
        np.empty((4, rows)),
        np.empty((9, rows)),
        np.empty((8, rows)),
        np.empty(rows),
    )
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
