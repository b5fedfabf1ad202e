"""An optical capture stage end to end: cameras see the performer's markers, the body hides
some of them, and triangulation recovers the rest, scored against the ground truth.

§17.4.2 names what makes optical capture fragile: markers hidden from a camera, markers
confused with one another, and noise in the images, and says that more cameras help both
accuracy and robustness. :func:`capture` runs that experiment once: ``n_cameras`` calibrated
cameras round the stage (:func:`stage_cameras`) report the markers' pixels with
Gaussian noise, the body, modelled as one capsule round every bone (:func:`body_capsules`),
hides the markers behind it (:func:`~sandbox.mocap.optical_readings`), and the markers are
triangulated (:func:`~sandbox.mocap.triangulate`) from the cameras that still see them.
:func:`error_by_cameras` repeats it for 2 to 8 cameras, the curve the chapter plots.

Conventions: metres, y up; markers (F, M, 3) in the true order (labels are not swapped
here: the tracking lesson does that); errors are distances between the recovered and the
true marker, over the marker-frames recovered.

Taught in: chapters/09_motion_capture.ipynb
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import NamedTuple

import numpy as np
import numpy.typing as npt

from ..checks import as_finite_array, check_int, check_positive
from .cameras import Camera, look_at_camera, triangulate
from .performer import Performance
from .sensors import optical_readings

__all__ = [
    "BONE_RADIUS",
    "STAGE_ANGLES",
    "Capture",
    "body_capsules",
    "capture",
    "error_by_cameras",
    "frustum",
    "identity_kept",
    "stage_cameras",
]

BONE_RADIUS = 0.025
"""Radius of the capsule round a bone (m), inside the skin markers' smallest radius (0.03 m)
so that a marker hides only behind another part of the body, never inside its own limb."""

STAGE_ANGLES = (0.0, 90.0, 180.0, 270.0, 45.0, 135.0, 225.0, 315.0)
"""Where camera k stands round the stage (degrees about y, from +z): the first n of these,
so that adding a camera keeps the others where they were and two cameras are 90° apart (two
opposite cameras would see the middle of the stage along one line)."""


class Capture(NamedTuple):
    """One take of the stage and how well it was recovered.

    Attributes
    ----------
    cameras : list of Camera
    points : ndarray, shape (F, M, 3)
        Recovered markers; 0 where not ``valid`` (never NaN).
    valid : ndarray of bool, shape (F, M)
        Marker-frames seen by at least two cameras from distinct directions.
    seen_by : ndarray of int, shape (F, M)
        How many cameras saw each marker-frame.
    error : ndarray, shape (F, M)
        Distance from the true marker where valid, 0 elsewhere.
    rms : float
        Root-mean-square error over the valid marker-frames (m); NaN-free: 0 if none.
    recovered : float
        Fraction of marker-frames recovered (valid).
    """

    cameras: list[Camera]
    points: np.ndarray
    valid: np.ndarray
    seen_by: np.ndarray
    error: np.ndarray
    rms: float
    recovered: float


def body_capsules(
    performance: Performance, radius: float = BONE_RADIUS
) -> tuple[np.ndarray, np.ndarray]:
    """The performer's body as capsules, one round every bone: segments (F, B, 2, 3) from
    each bone's parent joint to its child joint, and radii (B,), the form
    :func:`~sandbox.mocap.optical_readings` takes as ``occluders``."""
    if not isinstance(performance, Performance):
        raise ValueError(f"`performance` must be a Performance; got {type(performance).__name__}")
    r = check_positive("radius", radius)
    P = performance.joint_positions()
    bones = performance.skeleton.bones
    segments = np.stack([P[:, bones[:, 0]], P[:, bones[:, 1]]], axis=2)
    return segments, np.full(bones.shape[0], r)


def stage_cameras(
    n_cameras: int,
    target: npt.ArrayLike = (0.0, 1.0, 0.0),
    radius: float = 5.0,
    height: float = 2.2,
    focal: float = 600.0,
) -> list[Camera]:
    """``n_cameras`` (2 to 8) cameras round the stage at the first angles of
    :data:`STAGE_ANGLES`, ``radius`` from ``target`` at ``height``, looking at ``target``
    (640 x 480 images, focal length in pixels)."""
    n = check_int("n_cameras", n_cameras, low=2, high=len(STAGE_ANGLES))
    middle = as_finite_array("target", target)
    r = check_positive("radius", radius)
    cams = []
    for angle in np.deg2rad(STAGE_ANGLES[:n]):
        position = middle + np.array([r * np.sin(angle), 0.0, r * np.cos(angle)])
        position[1] = float(height)
        cams.append(look_at_camera(position, middle, focal=focal))
    return cams


def capture(
    markers: npt.ArrayLike,
    n_cameras: int = 4,
    pixel_noise: float = 0.5,
    rng: np.random.Generator | int = 0,
    occluders: tuple[npt.ArrayLike, npt.ArrayLike] | None = None,
    cameras: Sequence[Camera] | None = None,
    **ring: float,
) -> Capture:
    """Film the markers with a ring of cameras and triangulate them back.

    Parameters
    ----------
    markers : array-like, shape (F, M, 3)
        True marker positions (m).
    n_cameras : int
        Cameras on the ring, 2 to 8 (ignored when ``cameras`` is given).
    pixel_noise : float
        Standard deviation of the pixel noise (pixels, >= 0).
    rng : numpy Generator or int
        The noise's random source (an int seeds one).
    occluders : (segments, radii), optional
        Capsules that hide markers (:func:`body_capsules`); None: nothing hides.
    cameras : sequence of Camera, optional
        Other cameras than the ring.
    **ring
        Options of :func:`stage_cameras` (``radius``, ``height``, ``focal``).

    Returns
    -------
    Capture
    """
    X = as_finite_array("markers", markers)
    if X.ndim != 3 or X.shape[-1] != 3:
        raise ValueError(f"`markers` must have shape (F, M, 3); got {X.shape}")
    if cameras is None:
        target = X.reshape(-1, 3).mean(axis=0)
        cams = stage_cameras(n_cameras, target, **ring)
    else:
        cams = list(cameras)
    seen = optical_readings(cams, X, pixel_noise, rng, occluders=occluders)
    result = triangulate(cams, seen.pixels, seen.visible)
    error = np.where(result.valid, np.linalg.norm(result.points - X, axis=-1), 0.0)
    count = int(result.valid.sum())
    rms = float(np.sqrt((error[result.valid] ** 2).mean())) if count else 0.0
    return Capture(
        cams,
        result.points,
        result.valid,
        seen.visible.sum(axis=0),
        error,
        rms,
        count / result.valid.size,
    )


def error_by_cameras(
    markers: npt.ArrayLike,
    counts: Sequence[int] = (2, 3, 4, 5, 6, 7, 8),
    pixel_noise: float = 0.5,
    seed: int = 0,
    occluders: tuple[npt.ArrayLike, npt.ArrayLike] | None = None,
    **ring: float,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """RMS reconstruction error and fraction recovered for each number of cameras.

    Returns
    -------
    counts : ndarray of int, shape (K,)
    rms : ndarray, shape (K,)
        Metres.
    recovered : ndarray, shape (K,)
        Fraction of marker-frames seen by two or more cameras.
    """
    numbers = np.array([check_int("counts", c, low=2, high=8) for c in counts], dtype=int)
    X = as_finite_array("markers", markers)
    target = X.reshape(-1, 3).mean(axis=0)
    takes = [
        capture(
            X,
            int(n),
            pixel_noise,
            np.random.default_rng(seed),
            occluders,
            cameras=stage_cameras(int(n), target, **ring),
        )
        for n in numbers
    ]
    return (numbers, np.array([t.rms for t in takes]), np.array([t.recovered for t in takes]))


def frustum(camera: Camera, depth: float = 0.6) -> np.ndarray:
    """The camera's viewing pyramid for drawing: its centre and the four corners of its image
    seen at ``depth`` metres in front of it, shape (5, 3) (centre first, then the corners
    (0, 0), (w, 0), (w, h), (0, h) of the image)."""
    if not isinstance(camera, Camera) or camera.image_size is None:
        raise ValueError("`camera` must be a Camera with an image_size")
    d = check_positive("depth", depth)
    w, h = camera.image_size
    pixels = np.array([[0.0, 0.0, 1.0], [w, 0.0, 1.0], [w, h, 1.0], [0.0, h, 1.0]])
    rays = pixels @ np.linalg.inv(camera.K).T  # camera coordinates, z = 1
    corners = (d * rays - camera.t) @ camera.R  # X = R^T (X_cam - t)
    return np.vstack([camera.center, corners])


def identity_kept(labels: npt.ArrayLike, source: npt.ArrayLike | None = None) -> float:
    """Share of (frame, track) pairs that still hold the marker they started with.

    ``labels`` (F, M) is :attr:`~sandbox.mocap.OpticalReadings.labels`, the true marker in
    each reported slot. Without ``source`` the tracks are the reported slots; with the
    ``source`` (F, M) of :func:`~sandbox.mocap.relabel` (the slot each track took, -1 where
    it had none) they are the relabelled tracks, and a frame without a point counts as kept.
    """
    slots = np.asarray(labels)
    if slots.ndim != 2 or not np.issubdtype(slots.dtype, np.integer):
        raise ValueError(
            f"`labels` must be integers of shape (F, M); got {slots.dtype} {slots.shape}"
        )
    if source is None:
        return float((slots == slots[0]).mean())
    took = np.asarray(source)
    if took.shape != slots.shape or not np.issubdtype(took.dtype, np.integer):
        raise ValueError(f"`source` must be integers of shape {slots.shape}; got {took.shape}")
    held = np.take_along_axis(slots, np.maximum(took, 0), axis=1)
    return float(((held == held[0]) | (took < 0)).mean())
