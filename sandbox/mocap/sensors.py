"""Sensor models of a capture stage: electromagnetic trackers and optical cameras.

The two kinds of capture of §17.4.2 fail in different ways, and these models make the
failures something a student can switch on and measure.

*Electromagnetic* sensors report 3D positions directly (and never lose a sensor behind the
body), with noise and a distortion where metal bends the field: near a centre c the reading
is pushed by a displacement that grows smoothly towards c,

.. math::

    \\tilde x = x + s \\, w(|x - c| / \\rho) \\, \\mathbf{e} + \\varepsilon, \\qquad
    w(r) = (1 - r^2)^2 \\text{ for } r < 1, \\; 0 \\text{ beyond},

with strength s (length), radius rho, direction e and Gaussian noise epsilon.

*Optical* capture films markers with pinhole cameras (:mod:`sandbox.mocap.cameras`): pixels
with Gaussian noise, a marker hidden from a camera when the line of sight passes through the
body (modelled as capsules: segments with radii), and labels that swap when two markers
pass close, as a tracker that guesses the wrong one would do. The line-of-sight test is the
closest distance between two segments (Ericson, *Real-Time Collision Detection*, 2005,
§5.1.9), vectorised over cameras, frames, markers and capsules.

Conventions: y up, the scene's length unit, pixels as in :class:`~sandbox.mocap.Camera`;
positions (F, M, 3) for F frames of M markers; every random draw comes from ``rng`` (a
``numpy.random.Generator`` or an integer seed).

Taught in: chapters/09_motion_capture.ipynb
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import NamedTuple

import numpy as np
import numpy.typing as npt

from ..checks import as_finite_array, check_positive, check_rng
from ..vectors import row_blocks
from .cameras import Camera

__all__ = [
    "MAX_OPTICAL_SAMPLES",
    "OpticalReadings",
    "electromagnetic_readings",
    "optical_readings",
    "segment_distance",
]

MAX_OPTICAL_SAMPLES = 20_000_000
"""Most camera x frame x marker samples one :func:`optical_readings` call makes; raise it
(``sandbox.mocap.sensors.MAX_OPTICAL_SAMPLES``) on purpose."""


def _check_positions(positions: npt.ArrayLike) -> np.ndarray:
    p = as_finite_array("positions", positions)
    if p.ndim != 3 or p.shape[2] != 3 or p.shape[0] == 0 or p.shape[1] == 0:
        raise ValueError(f"`positions` must have shape (F, M, 3), F, M >= 1; got {p.shape}")
    return p


def electromagnetic_readings(
    positions: npt.ArrayLike,
    noise: float,
    rng: np.random.Generator | int,
    distortion_center: npt.ArrayLike = (0.0, 0.0, 0.0),
    distortion_radius: float = 1.0,
    distortion_strength: float = 0.0,
    distortion_direction: npt.ArrayLike = (1.0, 0.0, 0.0),
) -> np.ndarray:
    """What electromagnetic sensors report for true positions: noise plus a distortion region.

    Parameters
    ----------
    positions : array-like, shape (F, M, 3)
        True sensor positions.
    noise : float
        Standard deviation of the Gaussian noise per coordinate (>= 0, length).
    rng : numpy.random.Generator or int
        Source of the noise (a seed gives a fresh ``default_rng(seed)``).
    distortion_center : array-like, shape (3,)
        Where the field is bent (metal near the stage).
    distortion_radius : float
        Radius of the distorted region (> 0).
    distortion_strength : float
        Displacement at the centre (length; 0 for none); it falls to 0 at the radius.
    distortion_direction : array-like, shape (3,)
        Direction of the displacement (normalised here).

    Returns
    -------
    ndarray, shape (F, M, 3)
        The readings (every sensor is always read: no mask).

    Raises
    ------
    ValueError
        A wrong shape, NaN, a negative noise, a radius <= 0, a zero direction, a bad rng.

    Examples
    --------
    >>> x = np.zeros((1, 1, 3))
    >>> electromagnetic_readings(x, 0.0, rng=0, distortion_strength=0.1).tolist()
    [[[0.1, 0.0, 0.0]]]

    Taught in: chapters/09_motion_capture.ipynb
    """
    p = _check_positions(positions)
    sigma = check_positive("noise", noise, strict=False)
    gen = check_rng("rng", rng)
    centre = as_finite_array("distortion_center", distortion_center)
    if centre.shape != (3,):
        raise ValueError(f"`distortion_center` must have shape (3,); got {centre.shape}")
    rho = check_positive("distortion_radius", distortion_radius)
    strength = float(as_finite_array("distortion_strength", distortion_strength, ndim=0))
    e = as_finite_array("distortion_direction", distortion_direction)
    if e.shape != (3,) or not np.linalg.norm(e) > 0:
        raise ValueError(f"`distortion_direction` must be a non-zero 3-vector; got {e.tolist()}")
    e = e / np.linalg.norm(e)
    r2 = np.sum((p - centre) ** 2, axis=-1) / rho**2
    weight = np.where(r2 < 1.0, (1.0 - r2) ** 2, 0.0)
    return p + strength * weight[..., None] * e + gen.normal(0.0, sigma, p.shape)


def segment_distance(
    p1: npt.ArrayLike, q1: npt.ArrayLike, p2: npt.ArrayLike, q2: npt.ArrayLike
) -> np.ndarray:
    """Closest distance between segments p1-q1 and p2-q2, broadcast over leading axes.

    Minimises |(p1 + s d1) - (p2 + u d2)| over s, u in [0, 1] (d1 = q1 - p1, d2 = q2 - p2):
    the unconstrained s of the two lines, clamped, then u for that s, clamped, then s
    again for the clamped u (Ericson 2005, §5.1.9). A segment of length 0 is a point.

    Parameters
    ----------
    p1, q1, p2, q2 : array-like, shape (..., 3)
        End points; the shapes broadcast.

    Returns
    -------
    ndarray, shape (...)

    Examples
    --------
    >>> float(segment_distance([0, 0, 0], [2, 0, 0], [1, 1, -1], [1, 1, 1]))
    1.0

    Taught in: chapters/09_motion_capture.ipynb
    """
    a0 = as_finite_array("p1", p1, last_axis=3)
    b0 = as_finite_array("p2", p2, last_axis=3)
    d1 = as_finite_array("q1", q1, last_axis=3) - a0
    d2 = as_finite_array("q2", q2, last_axis=3) - b0
    return _segment_distance(a0, d1, b0, d2)


def _segment_distance(a0: np.ndarray, d1: np.ndarray, b0: np.ndarray, d2: np.ndarray) -> np.ndarray:
    """segment_distance for checked arrays, segments given by a start and a direction."""
    r = a0 - b0
    aa = np.einsum("...k,...k->...", d1, d1)
    ee = np.einsum("...k,...k->...", d2, d2)
    bb = np.einsum("...k,...k->...", d1, d2)
    cc = np.einsum("...k,...k->...", d1, r)
    ff = np.einsum("...k,...k->...", d2, r)
    tiny = 1e-300
    denom = aa * ee - bb * bb
    line_s = np.where(denom > 1e-12 * aa * ee, (bb * ff - cc * ee) / np.maximum(denom, tiny), 0.0)
    s = np.clip(line_s, 0.0, 1.0)
    u = np.clip((bb * s + ff) / np.maximum(ee, tiny), 0.0, 1.0)
    u = np.where(ee > 0, u, 0.0)
    s = np.clip((bb * u - cc) / np.maximum(aa, tiny), 0.0, 1.0)
    s = np.where(aa > 0, s, 0.0)
    gap = r + s[..., None] * d1 - u[..., None] * d2
    return np.sqrt(np.einsum("...k,...k->...", gap, gap))


class OpticalReadings(NamedTuple):
    """What the cameras of an optical stage report.

    Attributes
    ----------
    pixels : ndarray, shape (C, F, M, 2)
        Pixel of reported marker m at frame f in camera c; 0 where not ``visible``.
    visible : ndarray of bool, shape (C, F, M)
        True where camera c sees reported marker m at frame f (in front, inside the image,
        not hidden by an occluder).
    labels : ndarray of int, shape (F, M)
        The true marker in each reported slot: slot m of frame f holds marker
        ``labels[f, m]`` (the identity until a swap).
    swaps : ndarray of int, shape (S, 3)
        The swaps in frame order: (frame, marker i, marker j), true marker indices, i < j.
    """

    pixels: np.ndarray
    visible: np.ndarray
    labels: np.ndarray
    swaps: np.ndarray


def _check_occluders(
    occluders: tuple[npt.ArrayLike, npt.ArrayLike] | None, n_frames: int
) -> tuple[np.ndarray, np.ndarray] | None:
    """Capsule segments (F, K, 2, 3) and radii (K,), or None."""
    if occluders is None:
        return None
    if not isinstance(occluders, (tuple, list)) or len(occluders) != 2:
        raise ValueError(
            "`occluders` must be a pair (segments (K, 2, 3) or (F, K, 2, 3), radii (K,)); "
            f"got {type(occluders).__name__}"
        )
    seg = as_finite_array("occluders segments", occluders[0])
    if seg.ndim == 3:
        seg = np.broadcast_to(seg, (n_frames, *seg.shape))
    if seg.ndim != 4 or seg.shape[0] != n_frames or seg.shape[2:] != (2, 3):
        raise ValueError(
            f"`occluders` segments must have shape (K, 2, 3) or ({n_frames}, K, 2, 3); "
            f"got {np.shape(occluders[0])}"
        )
    radii = as_finite_array("occluders radii", occluders[1], ndim=(0, 1))
    radii = np.broadcast_to(radii, (seg.shape[1],)) if radii.ndim == 0 else radii
    if radii.shape != (seg.shape[1],) or (radii < 0).any():
        raise ValueError(
            f"`occluders` radii must be {seg.shape[1]} non-negative numbers (one per segment); "
            f"got {radii.tolist()[:6]}"
        )
    return seg, radii


def _hidden(
    centre: np.ndarray, positions: np.ndarray, segments: np.ndarray, radii: np.ndarray
) -> np.ndarray:
    """True where the sight line from ``centre`` to a marker (F, M) meets a capsule."""
    F, M, _ = positions.shape
    K = segments.shape[1]
    hidden = np.zeros((F, M), dtype=bool)
    for block in row_blocks(F, row_bytes=M * K * 8 * 40):
        p = positions[block][:, :, None, :]  # (f, M, 1, 3)
        s0 = segments[block, None, :, 0, :]  # (f, 1, K, 3)
        s1 = segments[block, None, :, 1, :]
        dist = _segment_distance(np.broadcast_to(centre, p.shape), p - centre, s0, s1 - s0)
        hidden[block] = (dist < radii).any(axis=-1)
    return hidden


def _label_swaps(positions: np.ndarray, swap_distance: float) -> tuple[np.ndarray, np.ndarray]:
    """Labels (F, M) and swaps (S, 3): a pair swaps at the frame it comes within the distance."""
    F, M, _ = positions.shape
    labels = np.tile(np.arange(M), (F, 1))
    if swap_distance <= 0 or M < 2 or F < 2:
        return labels, np.zeros((0, 3), dtype=int)
    i, j = np.triu_indices(M, 1)
    close = np.linalg.norm(positions[:, i] - positions[:, j], axis=-1) < swap_distance  # (F, P)
    starts = close[1:] & ~close[:-1]
    frames, pairs = np.nonzero(starts)
    swaps = np.stack([frames + 1, i[pairs], j[pairs]], axis=1)
    slot_of = np.arange(M)  # slot that holds each true marker
    for f, a, b in swaps:  # few: one per close encounter
        slot_of[[a, b]] = slot_of[[b, a]]
        labels[f:, slot_of] = np.arange(M)
    return labels, swaps.astype(int)


def optical_readings(
    cameras: Sequence[Camera],
    positions: npt.ArrayLike,
    pixel_noise: float,
    rng: np.random.Generator | int,
    occluders: tuple[npt.ArrayLike, npt.ArrayLike] | None = None,
    swap_distance: float = 0.0,
) -> OpticalReadings:
    """What calibrated cameras report for moving markers: noisy pixels, occlusion, swaps.

    A marker is visible to a camera when it is in front of it, inside its image (when the
    camera has an ``image_size``) and the segment from the camera's centre to the marker
    stays at least a capsule's radius from every capsule's segment. Each pair of markers
    whose 3D distance drops below ``swap_distance`` (having been at least that far apart
    the frame before) exchanges labels from that frame on. Pixels get Gaussian noise of
    ``pixel_noise`` pixels per coordinate.

    Parameters
    ----------
    cameras : sequence of Camera, length C >= 1
    positions : array-like, shape (F, M, 3)
        True marker positions.
    pixel_noise : float
        Standard deviation of the pixel noise (>= 0, pixels).
    rng : numpy.random.Generator or int
        Source of the noise.
    occluders : (segments, radii), optional
        The body as capsules: segments (K, 2, 3) fixed or (F, K, 2, 3) moving (the
        performer's bones), radii (K,) or one radius. A marker inside a capsule is hidden
        from every camera, so markers sit on the skin outside their bones' capsules.
    swap_distance : float
        Distance below which two markers swap labels (>= 0; 0 for no swaps).

    Returns
    -------
    OpticalReadings
        ``pixels`` (C, F, M, 2) and ``visible`` (C, F, M) in the reported (swapped) order,
        ``labels`` (F, M) and ``swaps`` (S, 3).

    Raises
    ------
    ValueError
        Bad cameras, shapes or NaN, negative noise, radius or distance, more than
        :data:`MAX_OPTICAL_SAMPLES` samples.

    Examples
    --------
    >>> from sandbox.mocap import ring_of_cameras
    >>> cams = ring_of_cameras(2, radius=3.0, height=1.0)
    >>> x = np.array([[[0.0, 1.0, 0.0], [0.5, 1.0, 0.0]]])
    >>> pole = ([[[0.25, 0.0, 0.0], [0.25, 2.0, 0.0]]], 0.1)
    >>> seen = optical_readings(cams, x, 0.0, rng=0, occluders=pole)
    >>> seen.visible.tolist()
    [[[True, True]], [[True, True]]]

    Taught in: chapters/09_motion_capture.ipynb
    """
    cams = list(cameras) if not isinstance(cameras, Camera) else [cameras]
    if not cams or not all(isinstance(c, Camera) for c in cams):
        raise ValueError("`cameras` must be a non-empty sequence of Camera")
    p = _check_positions(positions)
    F, M, _ = p.shape
    samples = len(cams) * F * M
    if samples > MAX_OPTICAL_SAMPLES:
        raise ValueError(
            f"{len(cams)} cameras x {F} frames x {M} markers = {samples:,} samples exceed "
            f"MAX_OPTICAL_SAMPLES = {MAX_OPTICAL_SAMPLES:,}; raise it to allow more"
        )
    sigma = check_positive("pixel_noise", pixel_noise, strict=False)
    gen = check_rng("rng", rng)
    capsules = _check_occluders(occluders, F)
    labels, swaps = _label_swaps(p, check_positive("swap_distance", swap_distance, strict=False))
    reported = np.take_along_axis(p, labels[:, :, None], axis=1)
    pixels = np.zeros((len(cams), F, M, 2))
    visible = np.zeros((len(cams), F, M), dtype=bool)
    for c, cam in enumerate(cams):
        seen = cam.in_image(reported)
        if capsules is not None:
            seen &= ~_hidden(cam.center, reported, *capsules)
        ahead = np.where(seen[..., None], reported, cam.center + cam.R[2])  # depth 1 if unseen
        pixels[c] = np.where(seen[..., None], cam.project(ahead), 0.0)
        visible[c] = seen
    pixels += np.where(visible[..., None], gen.normal(0.0, sigma, pixels.shape), 0.0)
    return OpticalReadings(pixels, visible, labels, swaps)
