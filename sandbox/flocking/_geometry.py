"""Unchecked geometry of obstacles and paths, shared by the environment and the flock's kernel.

:mod:`sandbox.flocking.environment` checks its arguments and calls these for the public
``signed_distance``, ``project`` and ``point_at``; :mod:`sandbox.flocking._kernel` calls them in
every step on positions the flock has already checked. The formulas and examples are with the
public methods.

Conventions: points ``p`` of shape (n, 3); a polyline of k segments as its vertices (k + 1, 3)
and the arc length at each vertex (k + 1,); unit normals.

Taught in: chapters/14_flocking.ipynb
"""

from __future__ import annotations

import numpy as np

from ..vectors import EPS, row_blocks, row_norms, unit_rows

__all__ = ["plane_distance", "point_on_path", "project_on_path", "sphere_distance"]


def sphere_distance(
    center: np.ndarray, radius: float, p: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Signed distance (n,) of points p to a ball's surface, and outward normals (n, 3)."""
    rel = p - center
    r = row_norms(rel)
    normal = unit_rows(rel)
    normal[r <= EPS] = (0.0, 1.0, 0.0)  # at the very centre any way out will do
    return r - radius, normal


def plane_distance(
    point: np.ndarray, normal: np.ndarray, p: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Signed distance (n,) of points p to a plane (negative behind it), and normals (n, 3)."""
    return (p - point) @ normal, np.broadcast_to(normal, p.shape)


def project_on_path(points: np.ndarray, arc_lengths: np.ndarray, p: np.ndarray) -> np.ndarray:
    """Arc length (n,) of the point of the polyline ``points`` (k + 1, 3) nearest each of p.

    Every point is measured against every segment, in blocks of points that keep the
    temporaries, about 12 numbers per point and segment, within the shared budget.
    """
    k = points.shape[0] - 1
    blocks = list(row_blocks(p.shape[0], row_bytes=12 * 8 * k))
    if len(blocks) == 1:
        return _project_block(points, arc_lengths, p)
    return np.concatenate([_project_block(points, arc_lengths, p[b]) for b in blocks])


def _project_block(points: np.ndarray, arc_lengths: np.ndarray, p: np.ndarray) -> np.ndarray:
    a, b = points[:-1], points[1:]
    ab = b - a
    rel = p[:, None, :] - a[None]  # (n, k, 3)
    frac = np.clip(np.einsum("nki,ki->nk", rel, ab) / np.einsum("ki,ki->k", ab, ab), 0, 1)
    gap = rel - frac[..., None] * ab
    best = np.argmin(np.einsum("nki,nki->nk", gap, gap), axis=1)
    rows = np.arange(p.shape[0])
    s = arc_lengths
    return s[best] + frac[rows, best] * (s[best + 1] - s[best])


def point_on_path(
    points: np.ndarray, arc_lengths: np.ndarray, closed: bool, s: np.ndarray
) -> np.ndarray:
    """Points at arc lengths s (any shape): wrapped on a closed path, clamped on an open one."""
    length = arc_lengths[-1]
    s = np.mod(s, length) if closed else np.clip(s, 0.0, length)
    return np.stack([np.interp(s, arc_lengths, points[:, c]) for c in range(3)], axis=-1)
