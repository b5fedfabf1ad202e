"""Conversions at the boundary between the core's arrays and pythreejs.

The core stores quaternions scalar-first ``[s, x, y, z]`` (the chapter's notation); three.js,
and so pythreejs, stores them scalar-last ``(x, y, z, w)``. This module is the only place in
the project where that order changes: every widget that hands a rotation to the browser goes
through :func:`threejs_quat_from_quat`, and back through :func:`quat_from_threejs_quat`.

WebGL has no 64-bit floats; keyframe times and values go to the browser as C-contiguous
``float32`` arrays (:func:`float32_array`), and single vectors as plain tuples of Python
floats (:func:`vector_tuple`), which is what pythreejs' ``position``/``scale``/``quaternion``
traits expect.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

from sandbox.checks import as_finite_array

__all__ = [
    "float32_array",
    "quat_from_threejs_quat",
    "threejs_quat_from_quat",
    "threejs_quat_tuple",
    "vector_tuple",
]


def threejs_quat_from_quat(Q: npt.ArrayLike) -> np.ndarray:
    """Reorder scalar-first quaternions into three.js' scalar-last order.

    Parameters
    ----------
    Q : array-like, shape (..., 4)
        Quaternions ``[s, x, y, z]`` (scalar first, the core's convention). Leading axes are
        a batch. They are not normalised or sign-fixed: the same rotation comes out.

    Returns
    -------
    ndarray, shape (..., 4)
        The same quaternions as ``(x, y, z, w)``, the order of ``THREE.Quaternion`` and of
        ``scipy.spatial.transform.Rotation.as_quat()``; a new float array.

    Raises
    ------
    ValueError
        If the last axis is not 4 long or a value is NaN or infinite.

    Examples
    --------
    >>> threejs_quat_from_quat([1.0, 0.0, 0.0, 0.0])  # identity
    array([0., 0., 0., 1.])
    """
    Q = as_finite_array("Q", Q, last_axis=4)
    return np.concatenate([Q[..., 1:], Q[..., :1]], axis=-1)


def quat_from_threejs_quat(Q_threejs: npt.ArrayLike) -> np.ndarray:
    """Reorder three.js scalar-last quaternions into the core's scalar-first order.

    Parameters
    ----------
    Q_threejs : array-like, shape (..., 4)
        Quaternions ``(x, y, z, w)`` as three.js (and pythreejs' ``quaternion`` trait) store
        them.

    Returns
    -------
    ndarray, shape (..., 4)
        The same quaternions as ``[s, x, y, z]``; a new float array.

    Raises
    ------
    ValueError
        If the last axis is not 4 long or a value is NaN or infinite.

    Examples
    --------
    >>> quat_from_threejs_quat([0.0, 0.0, 0.0, 1.0])
    array([1., 0., 0., 0.])
    """
    Q = as_finite_array("Q_threejs", Q_threejs, last_axis=4)
    return np.concatenate([Q[..., 3:], Q[..., :3]], axis=-1)


def threejs_quat_tuple(q: npt.ArrayLike) -> tuple[float, float, float, float]:
    """One scalar-first quaternion as the tuple a pythreejs ``quaternion`` trait takes.

    Parameters
    ----------
    q : array-like, shape (4,)
        One quaternion ``[s, x, y, z]``.

    Returns
    -------
    tuple of 4 float
        ``(x, y, z, w)``, ready for ``mesh.quaternion = ...``.

    Examples
    --------
    >>> threejs_quat_tuple([1, 0, 0, 0])
    (0.0, 0.0, 0.0, 1.0)
    """
    arr = as_finite_array("q", q, ndim=1, last_axis=4)
    return tuple(float(v) for v in threejs_quat_from_quat(arr))  # type: ignore[return-value]


def vector_tuple(name: str, v: npt.ArrayLike, length: int = 3) -> tuple[float, ...]:
    """A finite vector as a tuple of Python floats (pythreejs ``Vector3``-style traits).

    Parameters
    ----------
    name : str
        Parameter name used in error messages.
    v : array-like, shape (length,)
        The vector, for example a position ``(x, y, z)`` in scene units (y up).
    length : int, optional
        Required number of components (3 by default).

    Returns
    -------
    tuple of float

    Raises
    ------
    ValueError
        If ``v`` has the wrong shape or a NaN or infinite component.

    Examples
    --------
    >>> vector_tuple("position", [0, 1, 2])
    (0.0, 1.0, 2.0)
    """
    arr = as_finite_array(name, v, ndim=1, last_axis=length)
    return tuple(float(x) for x in arr)


def float32_array(
    name: str,
    values: npt.ArrayLike,
    ndim: int | Sequence[int] | None = None,
    last_axis: int | None = None,
) -> np.ndarray:
    """Validate an array and return it as C-contiguous ``float32`` for a WebGL buffer.

    pythreejs refuses 64-bit data for keyframe tracks and buffer attributes (it casts with
    a warning); converting here keeps that cast explicit and silent.

    Parameters
    ----------
    name : str
        Parameter name used in error messages.
    values : array-like
        The data.
    ndim : int or sequence of int, optional
        Accepted numbers of dimensions.
    last_axis : int, optional
        Required length of the last axis.

    Returns
    -------
    ndarray of float32
        A new array (the input is never modified).

    Raises
    ------
    ValueError
        On a wrong shape, NaN or infinity, or a value outside the float32 range.

    Examples
    --------
    >>> float32_array("times", [0, 0.5, 1]).dtype
    dtype('float32')
    """
    arr = as_finite_array(name, values, ndim=ndim, last_axis=last_axis)
    limit = float(np.finfo(np.float32).max)
    too_big = np.flatnonzero(np.abs(arr.ravel()) > limit)
    if too_big.size:
        i = int(too_big[0])
        raise ValueError(
            f"`{name}` must fit in 32-bit floats (|value| <= {limit:.3g}); "
            f"got {arr.ravel()[i]:g} at flat index {i}"
        )
    return np.ascontiguousarray(arr, dtype=np.float32)
