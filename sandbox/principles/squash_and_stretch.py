"""Squash and stretch: a volume-preserving scale along the direction of motion.

A fast object stretches along its velocity and squashes against what it hits, and keeps its
volume while doing so (Lasseter 1987; §17.1 of *Fundamentals of Computer Graphics*). The
scales here are functions of a velocity; a frame rotates the object's local y axis onto the
stretch (or squash) axis.

Conventions: right-handed, y-up; velocities (..., 3); rotations as unit quaternions
scalar-first [s, x, y, z] (Hamilton product), active on column vectors.

Taught in: chapters/01_principles.ipynb
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from ..checks import as_finite_array, check_flag, check_in_range, check_positive
from ..rotations.conversions import matrix_from_quat
from ..rotations.quaternion import check_quat
from ._guards import finite_or_refused, row_lengths_scaled, unit_rows_scaled

__all__ = ["deformation_matrix", "quat_aligning_y", "squash_stretch"]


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
    a = unit_rows_scaled(a)  # scaled before squaring: huge and tiny directions stay exact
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
    axis = unit_rows_scaled(np.where(has_axis[..., None], flat, [1.0, 0.0]))  # a = -y: about x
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
    speed = row_lengths_scaled(v)  # may be inf beyond the float range: the stretch then saturates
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
    R = matrix_from_quat(Q)
    with np.errstate(over="ignore", invalid="ignore"):
        M = (R * scales[..., None, :]) @ np.swapaxes(R, -1, -2)
    return finite_or_refused(M, "`scales`", "the deformation matrix")
