"""Pinhole cameras for optical capture: projection, calibration by DLT, triangulation.

An optical capture stage films reflective markers with several calibrated cameras and
recovers each marker's 3D position from the pixels where the cameras see it (§17.4.2). A
:class:`Camera` is the pinhole model: a world point X goes to the pixel

.. math::

    \\lambda \\begin{bmatrix} u \\\\ v \\\\ 1 \\end{bmatrix} = K [R \\mid t]
    \\begin{bmatrix} X \\\\ 1 \\end{bmatrix},
    \\qquad K = \\begin{bmatrix} f_x & s & c_x \\\\ 0 & f_y & c_y \\\\ 0 & 0 & 1 \\end{bmatrix},

with the depth :math:`\\lambda > 0` for a point in front of the camera. Calibration
(:func:`calibrate_dlt`) recovers K, R and t from the pixels of known points by the direct
linear transform of Abdel-Aziz & Karara (1971), with the normalisation and RQ decomposition
of Hartley & Zisserman; triangulation (:func:`triangulate`) intersects the viewing rays of
two or more cameras by linear least squares, for all points at once.

Conventions: world y up (as everywhere in the sandbox), lengths in the scene's unit, pixels
(u, v) with u to the right and v down from the image's top-left corner; camera coordinates
x right, y down, z forward (the viewing direction), R and t mapping world to camera
coordinates, X_cam = R X + t; the camera's centre is -R^T t.

References: Y. I. Abdel-Aziz and H. M. Karara, "Direct linear transformation from
comparator coordinates into object space coordinates in close-range photogrammetry" (1971);
R. Hartley and A. Zisserman, *Multiple View Geometry in Computer Vision*, 2nd ed. (2004),
§4.4 (normalisation), §7.1 (DLT for P), §6.2.4 (RQ decomposition), §12.2 (linear
triangulation).

Taught in: chapters/09_motion_capture.ipynb
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from typing import NamedTuple

import numpy as np
import numpy.typing as npt
import scipy.linalg

from ..checks import as_finite_array, check_int, check_positive, preview
from ..rotations import check_rotation_matrix
from ..vectors import row_blocks

__all__ = [
    "MAX_CAMERAS",
    "MAX_TRIANGULATION_POINTS",
    "Camera",
    "ParallaxWarning",
    "Triangulation",
    "calibrate_dlt",
    "look_at_camera",
    "ring_of_cameras",
    "triangulate",
]

MAX_CAMERAS = 64
"""Most cameras one call accepts; raise it (``sandbox.mocap.cameras.MAX_CAMERAS``) on purpose."""

MAX_TRIANGULATION_POINTS = 10_000_000
"""Most points one :func:`triangulate` call solves (about 200 bytes of temporaries each);
raise it (``sandbox.mocap.cameras.MAX_TRIANGULATION_POINTS``) on purpose."""

_BYTES_PER_VIEW = 320
"""Bytes of temporaries per point and camera in :func:`triangulate` (about 40 floats)."""
_BLOCK_BUDGET = 1 << 21
"""Temporaries of one block of points (2 MiB): blocks stay in cache, numpy's cost per call
is spread over a few thousand points."""

_SAME_RAY = 1e-9
"""Ray angle (rad) below which two views give no depth at all: the point is not valid."""


class ParallaxWarning(UserWarning):
    """Viewing rays that are nearly parallel: the depth along them is poorly determined."""


class Camera:
    """A calibrated pinhole camera: intrinsics K and the pose (R, t) from world to camera.

    Parameters
    ----------
    K : array-like, shape (3, 3)
        Intrinsic matrix, upper triangular, focal lengths K[0, 0] and K[1, 1] > 0 (pixels);
        it is scaled so that K[2, 2] = 1 (K[2, 2] must be positive).
    R : array-like, shape (3, 3)
        Rotation from world to camera coordinates (camera x right, y down, z forward).
    t : array-like, shape (3,)
        Translation: X_cam = R X + t.
    image_size : (int, int), optional
        (width, height) in pixels; when given, :meth:`in_image` also asks that a pixel lie
        inside the image.

    Attributes
    ----------
    K, R, t : ndarray
        As given (K scaled), read-only.
    image_size : tuple of int or None

    Raises
    ------
    ValueError
        Wrong shapes, NaN, K not upper triangular or with a focal length <= 0, R not a
        rotation (see :func:`~sandbox.rotations.check_rotation_matrix`), a bad image size.

    Examples
    --------
    >>> cam = Camera(np.diag([100.0, 100.0, 1.0]), np.eye(3), [0.0, 0.0, 2.0])
    >>> cam.project([0.5, 0.0, 0.0]).tolist()
    [25.0, 0.0]
    >>> cam.center.tolist()
    [0.0, 0.0, -2.0]

    Taught in: chapters/09_motion_capture.ipynb
    """

    def __init__(
        self,
        K: npt.ArrayLike,
        R: npt.ArrayLike,
        t: npt.ArrayLike,
        image_size: Sequence[int] | None = None,
    ) -> None:
        k = as_finite_array("K", K)
        if k.shape != (3, 3):
            raise ValueError(f"`K` must have shape (3, 3); got {k.shape}")
        below = np.abs(k[np.tril_indices(3, -1)])
        if below.max() > 1e-12 * max(np.abs(k).max(), 1.0):
            raise ValueError(f"`K` must be upper triangular; got {k[1, 0]}, {k[2, 0]}, {k[2, 1]}")
        if not k[2, 2] > 0:
            raise ValueError(f"`K[2, 2]` must be positive; got {k[2, 2]}")
        k = np.triu(k) / k[2, 2]
        if not (k[0, 0] > 0 and k[1, 1] > 0):
            raise ValueError(f"`K` must have positive focal lengths; got {k[0, 0]}, {k[1, 1]}")
        self.K = k
        self.R = np.array(check_rotation_matrix("R", R))
        if self.R.shape != (3, 3):
            raise ValueError(f"`R` must have shape (3, 3); got {self.R.shape}")
        self.t = as_finite_array("t", t)
        if self.t.shape != (3,):
            raise ValueError(f"`t` must have shape (3,); got {self.t.shape}")
        self.image_size: tuple[int, int] | None = None
        if image_size is not None:
            if len(image_size) != 2:
                raise ValueError(f"`image_size` must be (width, height); got {image_size!r}")
            w, h = (check_int("image_size", s, low=1) for s in image_size)
            self.image_size = (w, h)
        for arr in (self.K, self.R, self.t):
            arr.flags.writeable = False

    @property
    def projection_matrix(self) -> np.ndarray:
        """P = K [R | t], shape (3, 4)."""
        return self.K @ np.hstack([self.R, self.t[:, None]])

    @property
    def center(self) -> np.ndarray:
        """The camera's centre in world coordinates, -R^T t, shape (3,)."""
        return -self.R.T @ self.t

    def depth(self, points: npt.ArrayLike) -> np.ndarray:
        """Depth of each point along the viewing direction (z of R X + t), shape (...)."""
        p = as_finite_array("points", points, last_axis=3)
        return p @ self.R[2] + self.t[2]

    def in_front(self, points: npt.ArrayLike) -> np.ndarray:
        """True where a point (..., 3) lies in front of the camera (depth > 0), shape (...)."""
        return self.depth(points) > 0

    def in_image(self, points: npt.ArrayLike) -> np.ndarray:
        """True where a point (..., 3) is in front and (with an image size) inside the image."""
        p = as_finite_array("points", points, last_axis=3)
        ahead = self.in_front(p)
        if self.image_size is None:
            return ahead
        uv = self._pixels(p, np.where(ahead, self.depth(p), 1.0))
        w, h = self.image_size
        return ahead & (uv[..., 0] >= 0) & (uv[..., 0] <= w) & (uv[..., 1] >= 0) & (uv[..., 1] <= h)

    def project(self, points: npt.ArrayLike) -> np.ndarray:
        """Pixels (u, v) of world points.

        Parameters
        ----------
        points : array-like, shape (..., 3)

        Returns
        -------
        ndarray, shape (..., 2)
            A point behind the camera is projected through the centre all the same (its
            pixel is where the pinhole sends it); use :meth:`in_front` to mask such points.

        Raises
        ------
        ValueError
            NaN, a wrong shape, or a point in the camera's own plane (depth 0: no pixel).
        """
        p = as_finite_array("points", points, last_axis=3)
        z = self.depth(p)
        flat = np.abs(z) <= 1e-12 * np.maximum(1.0, np.abs(p).max(axis=-1, initial=0.0))
        if flat.any():
            where = tuple(int(i) for i in np.argwhere(flat)[0])
            raise ValueError(
                f"`points` at index {where} lies in the camera's plane (depth 0): it has no pixel"
            )
        return self._pixels(p, z)

    def _pixels(self, p: np.ndarray, z: np.ndarray) -> np.ndarray:
        cam = p @ self.R.T + self.t
        xy = cam[..., :2] / z[..., None]
        k = self.K
        return np.stack(
            [k[0, 0] * xy[..., 0] + k[0, 1] * xy[..., 1] + k[0, 2], k[1, 1] * xy[..., 1] + k[1, 2]],
            axis=-1,
        )

    def rays(self, pixels: npt.ArrayLike) -> np.ndarray:
        """Unit directions (world) of the viewing rays through pixels (..., 2), shape (..., 3)."""
        uv = as_finite_array("pixels", pixels, last_axis=2)
        d = self._normalised(uv) @ self.R  # R^T applied to each row
        return d / np.linalg.norm(d, axis=-1, keepdims=True)

    def _normalised(self, uv: np.ndarray) -> np.ndarray:
        """K^-1 [u, v, 1]: the point on the ray at depth 1, in camera coordinates."""
        k = self.K
        y = (uv[..., 1] - k[1, 2]) / k[1, 1]
        x = (uv[..., 0] - k[0, 2] - k[0, 1] * y) / k[0, 0]
        return np.stack([x, y, np.ones_like(x)], axis=-1)

    def __repr__(self) -> str:
        c = ", ".join(f"{v:.3g}" for v in self.center)
        return f"Camera(focal {self.K[0, 0]:.4g} px, centre ({c}))"


def look_at_camera(
    position: npt.ArrayLike,
    target: npt.ArrayLike,
    focal: float = 800.0,
    image_size: Sequence[int] = (640, 480),
    up: npt.ArrayLike = (0.0, 1.0, 0.0),
) -> Camera:
    """A camera at ``position`` looking at ``target``, the image's up towards ``up``.

    The principal point is the image centre and the pixels are square (f_x = f_y =
    ``focal``, no skew).

    Parameters
    ----------
    position, target : array-like, shape (3,)
        Where the camera is and the point it looks at (different points).
    focal : float
        Focal length in pixels (> 0).
    image_size : (int, int)
        (width, height) in pixels.
    up : array-like, shape (3,)
        World direction that appears up in the image (default +y); when it is parallel to
        the viewing direction, the world z axis is used instead.

    Examples
    --------
    >>> cam = look_at_camera([0, 1, 5], [0, 1, 0])
    >>> cam.project([0, 1, 0]).tolist()
    [320.0, 240.0]

    Taught in: chapters/09_motion_capture.ipynb
    """
    eye = as_finite_array("position", position)
    aim = as_finite_array("target", target)
    if eye.shape != (3,) or aim.shape != (3,):
        raise ValueError(
            f"`position` and `target` must have shape (3,); got {eye.shape}, {aim.shape}"
        )
    forward = aim - eye
    dist = np.linalg.norm(forward)
    if dist <= 1e-12 * max(1.0, np.abs(eye).max()):
        raise ValueError(f"`target` must differ from `position`; both are {eye.tolist()}")
    forward /= dist
    world_up = as_finite_array("up", up)
    if world_up.shape != (3,) or not np.linalg.norm(world_up) > 0:
        raise ValueError(f"`up` must be a non-zero 3-vector; got {world_up.tolist()}")
    right = np.cross(forward, world_up)
    if np.linalg.norm(right) < 1e-9 * np.linalg.norm(world_up):
        right = np.cross(forward, [0.0, 0.0, 1.0])
    right /= np.linalg.norm(right)
    down = np.cross(forward, right)
    R = np.stack([right, down, forward])
    f = check_positive("focal", focal)
    if len(image_size) != 2:
        raise ValueError(f"`image_size` must be (width, height); got {image_size!r}")
    w, h = (check_int("image_size", s, low=1) for s in image_size)
    K = np.array([[f, 0.0, w / 2], [0.0, f, h / 2], [0.0, 0.0, 1.0]])
    return Camera(K, R, -R @ eye, image_size=(w, h))


def ring_of_cameras(
    n: int,
    radius: float = 4.0,
    height: float = 2.5,
    target: npt.ArrayLike = (0.0, 1.0, 0.0),
    focal: float = 800.0,
    image_size: Sequence[int] = (640, 480),
    start_angle: float = 0.0,
) -> list[Camera]:
    """``n`` cameras evenly spaced on a horizontal circle round a capture volume.

    Camera k stands at angle a_k = start_angle + 2 pi k / n round the vertical axis through
    ``target``, at (target_x + radius sin a_k, height, target_z + radius cos a_k), and
    looks at ``target``.

    Parameters
    ----------
    n : int
        Number of cameras, 2 to :data:`MAX_CAMERAS`.
    radius, height : float
        Circle radius (> 0) and the cameras' height (world y).
    target : array-like, shape (3,)
        The point every camera looks at (the middle of the capture volume).
    focal, image_size
        As in :func:`look_at_camera`.
    start_angle : float
        Angle of the first camera (rad); 0 puts it on the +z side.

    Examples
    --------
    >>> [c.center.round(6).tolist() for c in ring_of_cameras(2, radius=3.0, height=1.0)]
    [[0.0, 1.0, 3.0], [0.0, 1.0, -3.0]]

    Taught in: chapters/09_motion_capture.ipynb
    """
    count = check_int("n", n, low=2, high=MAX_CAMERAS, hint="; raise MAX_CAMERAS to allow more")
    r = check_positive("radius", radius)
    aim = as_finite_array("target", target)
    if aim.shape != (3,):
        raise ValueError(f"`target` must have shape (3,); got {aim.shape}")
    y = float(as_finite_array("height", height, ndim=0))
    a0 = float(as_finite_array("start_angle", start_angle, ndim=0))
    angles = a0 + 2 * np.pi * np.arange(count) / count
    return [
        look_at_camera([aim[0] + r * np.sin(a), y, aim[2] + r * np.cos(a)], aim, focal, image_size)
        for a in angles
    ]


def _normalising_transform(x: np.ndarray) -> np.ndarray:
    """Hartley's similarity: centroid to the origin, mean distance sqrt(d) (x is (N, d))."""
    d = x.shape[1]
    centre = x.mean(axis=0)
    spread = np.linalg.norm(x - centre, axis=1).mean()
    scale = np.sqrt(d) / spread
    T = np.eye(d + 1)
    T[:d, :d] *= scale
    T[:d, d] = -scale * centre
    return T


def calibrate_dlt(points: npt.ArrayLike, pixels: npt.ArrayLike) -> Camera:
    """Calibrate a camera from N >= 6 known points and their pixels (direct linear transform).

    Each correspondence X_i <-> (u_i, v_i) gives two linear equations in the 12 entries of
    P = K [R | t] (Abdel-Aziz & Karara 1971):

    .. math::

        \\begin{bmatrix} X_i^T & 0^T & -u_i X_i^T \\\\ 0^T & X_i^T & -v_i X_i^T \\end{bmatrix}
        \\begin{bmatrix} p_1 \\\\ p_2 \\\\ p_3 \\end{bmatrix} = 0,

    with X_i homogeneous and p_k the rows of P. P is the right singular vector of the
    2N x 12 system with the smallest singular value, after Hartley's normalisation of the
    points and the pixels (centroid at the origin, mean distance sqrt(3) and sqrt(2)). Its
    left 3 x 3 block M = K R is split by an RQ decomposition; signs are fixed so that the
    focal lengths are positive and det R = +1, and t = K^-1 p_4.

    Parameters
    ----------
    points : array-like, shape (N, 3)
        World points of the calibration object, N >= 6, not all on one plane.
    pixels : array-like, shape (N, 2)
        Their pixels (u, v) in the camera to calibrate.

    Returns
    -------
    Camera
        With K[2, 2] = 1 (the skew K[0, 1] is whatever the data give).

    Raises
    ------
    ValueError
        Wrong shapes, NaN, fewer than 6 points, points on one plane (or a line), data no
        camera explains (a degenerate P), calibration points behind the recovered camera.

    References
    ----------
    Abdel-Aziz & Karara (1971); Hartley & Zisserman (2004), §4.4, §6.2.4 and §7.1.

    Examples
    --------
    >>> cam = look_at_camera([3.0, 2.0, 4.0], [0.0, 1.0, 0.0])
    >>> X = np.random.default_rng(0).uniform(-1, 1, (8, 3))
    >>> found = calibrate_dlt(X, cam.project(X))
    >>> bool(np.allclose(found.K, cam.K) and np.allclose(found.R, cam.R))
    True

    Taught in: chapters/09_motion_capture.ipynb
    """
    X = as_finite_array("points", points, ndim=2, last_axis=3)
    uv = as_finite_array("pixels", pixels, ndim=2, last_axis=2)
    n = X.shape[0]
    if uv.shape[0] != n:
        raise ValueError(f"`pixels` must have shape ({n}, 2), one per point; got {uv.shape}")
    if n < 6:
        raise ValueError(f"`points` must hold at least 6 calibration points; got {n}")
    spread = np.linalg.svd(X - X.mean(axis=0), compute_uv=False)
    if spread[2] <= 1e-9 * spread[0]:
        raise ValueError(
            "`points` must not all lie on one plane: the DLT needs a 3D calibration object "
            f"(singular values of the centred points {preview(spread)})"
        )
    U = _normalising_transform(X)
    T = _normalising_transform(uv)
    Xh = np.hstack([X, np.ones((n, 1))]) @ U.T
    xh = np.hstack([uv, np.ones((n, 1))]) @ T.T
    A = np.zeros((2 * n, 12))
    A[0::2, 0:4] = Xh
    A[0::2, 8:12] = -xh[:, :1] * Xh
    A[1::2, 4:8] = Xh
    A[1::2, 8:12] = -xh[:, 1:2] * Xh
    s = np.linalg.svd(A)
    P = np.linalg.solve(T, s.Vh[-1].reshape(3, 4) @ U)
    M = P[:, :3]
    det = np.linalg.det(M)
    if abs(det) <= 1e-12 * np.linalg.norm(M) ** 3:
        raise ValueError("`pixels` are explained by no camera: the DLT gave a singular P")
    if det < 0:
        P, M = -P, -M
    K, R = scipy.linalg.rq(M)
    signs = np.sign(np.diag(K))
    K, R = K * signs, signs[:, None] * R
    t = np.linalg.solve(K, P[:, 3])
    behind = np.flatnonzero(X @ R[2] + t[2] <= 0)
    if behind.size:
        raise ValueError(
            f"calibration `points` must lie in front of the camera; point {int(behind[0])} "
            f"({behind.size} in all) is behind the camera the pixels give"
        )
    return Camera(K / K[2, 2], R, t)


class Triangulation(NamedTuple):
    """Points recovered from two or more views.

    Attributes
    ----------
    points : ndarray, shape (..., 3)
        The least-squares points; zero where ``valid`` is False (never NaN).
    valid : ndarray of bool, shape (...)
        True where at least two cameras saw the point from distinct directions.
    parallax : ndarray, shape (...)
        The largest angle (rad) between two viewing rays that see the point; 0 where
        fewer than two cameras see it. Small angles mean a poorly determined depth.
    """

    points: np.ndarray
    valid: np.ndarray
    parallax: np.ndarray


def _check_cameras(cameras: Sequence[Camera]) -> list[Camera]:
    if isinstance(cameras, Camera):
        raise ValueError("`cameras` must be a sequence of Camera; got a single Camera")
    cams = list(cameras)
    if not all(isinstance(c, Camera) for c in cams):
        kinds = sorted({type(c).__name__ for c in cams if not isinstance(c, Camera)})
        raise ValueError(f"`cameras` must all be Camera; got {', '.join(kinds)}")
    if len(cams) < 2:
        raise ValueError(
            f"`cameras` must hold at least two cameras to triangulate; got {len(cams)}"
        )
    check_int("cameras", len(cams), high=MAX_CAMERAS, hint="; raise MAX_CAMERAS to allow more")
    return cams


def _check_views(
    n_cameras: int, pixels: npt.ArrayLike, visible: npt.ArrayLike | None
) -> tuple[np.ndarray, np.ndarray]:
    """Pixels (C, ..., 2) with anything where not visible set to 0, and the mask (C, ...)."""
    raw = np.asarray(pixels, dtype=float) if not isinstance(pixels, np.ndarray) else pixels
    if raw.ndim < 2 or raw.shape[0] != n_cameras or raw.shape[-1] != 2:
        raise ValueError(
            f"`pixels` must have shape ({n_cameras}, ..., 2), one image per camera; "
            f"got {np.shape(raw)}"
        )
    if visible is None:
        seen = np.ones(raw.shape[:-1], dtype=bool)
        uv = as_finite_array("pixels", raw)
    else:
        seen = np.asarray(visible)
        if seen.dtype != bool or seen.shape != raw.shape[:-1]:
            raise ValueError(
                f"`visible` must be booleans of shape {raw.shape[:-1]}; "
                f"got {seen.dtype} {seen.shape}"
            )
        uv = as_finite_array("pixels where visible", np.where(seen[..., None], raw, 0.0))
    return uv, seen


def triangulate(
    cameras: Sequence[Camera],
    pixels: npt.ArrayLike,
    visible: npt.ArrayLike | None = None,
    min_parallax: float = 0.02,
) -> Triangulation:
    """Points from their pixels in two or more calibrated cameras (linear triangulation).

    A pixel x = (u, v) of camera c gives two linear equations in the point X: with
    :math:`\\hat x = K^{-1} [u, v, 1]^T` and r_k, t_k the rows of R and entries of t,

    .. math::

        (\\hat x_1 r_3 - r_1) \\cdot X = t_1 - \\hat x_1 t_3, \\qquad
        (\\hat x_2 r_3 - r_2) \\cdot X = t_2 - \\hat x_2 t_3,

    the DLT equations of Hartley & Zisserman §12.2 written in normalised image coordinates
    (so that every row has a size of order one). The equations of the cameras that see a
    point are solved in the least-squares sense through their 3 x 3 normal equations, for
    all points at once. Noise-free pixels give the point exactly.

    Parameters
    ----------
    cameras : sequence of Camera, length C >= 2
    pixels : array-like, shape (C, ..., 2)
        Pixel (u, v) of every point in every camera; any value (even NaN) where
        ``visible`` is False.
    visible : array-like of bool, shape (C, ...), optional
        Which camera sees which point; default all.
    min_parallax : float
        Angle (rad, default 0.02, about 1.1 degrees) below which the rays of a point count
        as nearly parallel and a :class:`ParallaxWarning` is given.

    Returns
    -------
    Triangulation
        ``points`` (..., 3), ``valid`` (...) and ``parallax`` (...). A point seen by fewer
        than two cameras, or only along one direction, is not valid and comes back as zeros.

    Raises
    ------
    ValueError
        Fewer than two cameras, shapes that disagree, NaN in a visible pixel, all cameras
        at one centre, more than :data:`MAX_TRIANGULATION_POINTS` points.

    Warns
    -----
    ParallaxWarning
        When valid points are seen along rays less than ``min_parallax`` apart (the
        message gives how many and the smallest angle): their depth is poorly determined.

    Examples
    --------
    >>> cams = ring_of_cameras(3)
    >>> X = np.array([[0.1, 1.2, -0.3], [0.0, 0.5, 0.2]])
    >>> found = triangulate(cams, np.stack([c.project(X) for c in cams]))
    >>> bool(np.allclose(found.points, X)), found.valid.tolist()
    (True, [True, True])

    Taught in: chapters/09_motion_capture.ipynb
    """
    cams = _check_cameras(cameras)
    threshold = check_positive("min_parallax", min_parallax, strict=False)
    centres = np.array([c.center for c in cams])
    if np.ptp(centres, axis=0).max() <= 1e-12 * max(1.0, np.abs(centres).max()):
        raise ValueError(
            "`cameras` all stand at one centre: they see every point along one ray, "
            "which gives no depth"
        )
    uv, seen = _check_views(len(cams), pixels, visible)
    shape = seen.shape[1:]
    n = int(np.prod(shape))
    check_int(
        "points",
        n,
        high=MAX_TRIANGULATION_POINTS,
        hint="; raise MAX_TRIANGULATION_POINTS to allow more",
    )
    C = len(cams)
    uv = uv.reshape(C, n, 2)
    seen = seen.reshape(C, n)
    K = np.array([c.K for c in cams])
    R = np.array([c.R for c in cams])
    t = np.array([c.t for c in cams])
    points = np.empty((3, n))
    parallax = np.empty(n)
    for block in row_blocks(n, row_bytes=C * _BYTES_PER_VIEW, budget=_BLOCK_BUDGET):
        points[:, block], parallax[block] = _triangulate_block(
            K, R, t, uv[:, block], seen[:, block]
        )
    valid = parallax > _SAME_RAY
    points = np.where(valid, points, 0.0).T
    weak = valid & (parallax < threshold)
    if weak.any():
        warnings.warn(
            f"{int(weak.sum())} of {n} points are seen along rays less than "
            f"{threshold:g} rad apart (smallest {parallax[weak].min():.3g} rad): "
            "the cameras' baseline is too small for a well-determined depth",
            ParallaxWarning,
            stacklevel=2,
        )
    return Triangulation(points.reshape(*shape, 3), valid.reshape(shape), parallax.reshape(shape))


def _triangulate_block(
    K: np.ndarray, R: np.ndarray, t: np.ndarray, uv: np.ndarray, seen: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Points (3, n) and parallax (n,) of a block of n points from C views.

    K, R, t: (C, 3, 3), (C, 3, 3), (C, 3); uv (C, n, 2); seen (C, n). A point without two
    distinct rays gets the parallax 0 (and the point 0)."""
    # normalised image coordinates (x^, y^) of every pixel, components first: (C, 2, n)
    y = (uv[:, :, 1] - K[:, 1, 2, None]) / K[:, 1, 1, None]
    x = (uv[:, :, 0] - K[:, 0, 2, None] - K[:, 0, 1, None] * y) / K[:, 0, 0, None]
    xy = np.stack([x, y], axis=1)
    # two equations a . X = b per camera: a (C, 2, 3, n), b (C, 2, n); unseen rows weigh 0
    a = xy[:, :, None, :] * R[:, 2, None, :, None] - R[:, :2, :, None]
    b = t[:, :2, None] - xy * t[:, 2, None, None]
    wa = a * seen[:, None, None, :]
    normal = np.einsum("crin,crjn->ijn", wa, a)
    rhs = np.einsum("crin,crn->in", wa, b)
    # world directions of the rays, R^T [x^, y^, 1]: (C, 3, n)
    rays = np.einsum("cki,ckn->cin", R[:, :2], xy) + R[:, 2, :, None]
    rays /= np.sqrt(np.einsum("cin,cin->cn", rays, rays))[:, None, :]
    parallax = _parallax(rays, seen)
    lost = parallax <= _SAME_RAY
    normal += lost * np.eye(3)[:, :, None]  # an unsolvable point: X = 0, not valid
    return _solve_symmetric3(normal, rhs * ~lost), parallax


def _solve_symmetric3(A: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Solve A X = b for many symmetric positive definite 3 x 3 systems, components first
    (A (3, 3, n), b (3, n) -> X (3, n)), by the adjugate: X = adj(A) b / det(A)."""
    a00, a01, a02, a11, a12, a22 = A[0, 0], A[0, 1], A[0, 2], A[1, 1], A[1, 2], A[2, 2]
    c00 = a11 * a22 - a12 * a12
    c01 = a02 * a12 - a01 * a22
    c02 = a01 * a12 - a02 * a11
    c11 = a00 * a22 - a02 * a02
    c12 = a01 * a02 - a00 * a12
    c22 = a00 * a11 - a01 * a01
    det = a00 * c00 + a01 * c01 + a02 * c02
    return (
        np.stack(
            [
                c00 * b[0] + c01 * b[1] + c02 * b[2],
                c01 * b[0] + c11 * b[1] + c12 * b[2],
                c02 * b[0] + c12 * b[1] + c22 * b[2],
            ]
        )
        / det
    )


def _parallax(rays: np.ndarray, seen: np.ndarray) -> np.ndarray:
    """Largest angle between two visible rays of each point (rays (C, 3, n) unit, seen (C, n))."""
    cos = np.einsum("ikn,jkn->ijn", rays, rays)
    # pairs of two different cameras that both see the point (a ray with itself is no pair:
    # its cosine may round below 1 and look like a tiny parallax)
    both = seen[:, None, :] & seen[None, :, :] & ~np.eye(len(rays), dtype=bool)[:, :, None]
    smallest = np.where(both, cos, 1.0).min(axis=(0, 1))
    return np.arccos(np.clip(smallest, -1.0, 1.0))
