"""Closed solids for the global deformations of chapter 05: a subdivided bar, a cylinder and
an arm.

A taper, twist or bend moves each vertex by a function of its coordinate along an axis, so
the shape must have vertices all along that axis: a box of 8 corners twisted stays a box
with straight edges. These builders subdivide the surface evenly along every direction.

All three stand on the floor with their axis the y axis through the origin: the bar spans
x in [-w/2, w/2], y in [0, h], z in [-d/2, d/2]; the cylinder has radius r about the y axis
and spans y in [0, h]; the arm, a character part, is chapter 07's tube over an upper arm, a
forearm and a hand (:func:`sandbox.kinematics.tube_arm`) stood up with its shoulder on the
floor and its hand, flattened, at the top. That is the frame the deformers of
:mod:`sandbox.deformation.global_deform` act in (about the axis through the origin), with
the base slice at y = 0 left in place by a twist or a bend centred there.

Every builder returns a :class:`SolidMesh`: vertices (n, 3) and triangles (m, 3) of vertex
indices, counter-clockwise seen from outside (their normals point out), every vertex shared
by the triangles that meet there (the surface is closed: each edge belongs to exactly two
triangles). Lengths are in scene units; y is up.

Taught in: chapters/05_deformations.ipynb
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import NamedTuple

import numpy as np

from ..checks import check_int
from ..kinematics.skinning import tube_arm
from ..principles.easing import smoothstep
from ..vectors import bounded_positive
from . import meshes
from .meshes import grid_mesh

__all__ = ["SolidMesh", "arm_mesh", "bar_mesh", "cylinder_mesh"]


class SolidMesh(NamedTuple):
    """A closed triangle mesh: the surface of a solid.

    Attributes
    ----------
    vertices : ndarray, shape (n, 3)
        Vertex positions (x, y, z), y up.
    faces : ndarray of int, shape (m, 3)
        Vertex indices of each triangle, counter-clockwise seen from outside.
    """

    vertices: np.ndarray
    faces: np.ndarray


def _check_vertices(n_vertices: int, name: str) -> None:
    """Refuse a solid of more than ``meshes.MAX_MESH_VERTICES`` vertices, naming ``name``."""
    limit = meshes.MAX_MESH_VERTICES
    if n_vertices > limit:
        raise ValueError(
            f"`{name}` would give {n_vertices:,} vertices, more than the limit {limit:,}; "
            "use fewer or raise sandbox.deformation.meshes.MAX_MESH_VERTICES"
        )


def _three(name: str, values: Sequence[float]) -> tuple[object, object, object]:
    """The three entries of a per-axis argument (x, y, z)."""
    if isinstance(values, (str, bytes)) or len(values) != 3:
        raise ValueError(f"`{name}` must hold three values (x, y, z); got {values!r}")
    return values[0], values[1], values[2]


def _box_side(counts: np.ndarray, axis: int, high: bool) -> tuple[np.ndarray, np.ndarray]:
    """One side of the box on the integer lattice: its grid points and triangles.

    The side lies at coordinate 0 (``high`` False) or ``counts[axis]`` along ``axis``; its
    grid runs along the two other axes, ordered so that the triangles of
    :func:`~sandbox.deformation.meshes.grid_mesh` (counter-clockwise about +z of the grid)
    face out of the box.
    """
    b, c = (axis + 1) % 3, (axis + 2) % 3  # e_b x e_c = e_axis
    along, up = (b, c) if high else (c, b)
    grid = grid_mesh((int(counts[up]) + 1, int(counts[along]) + 1))
    cells = np.rint(grid.vertices[:, :2]).astype(int)  # (column, row) with unit spacing
    points = np.zeros((cells.shape[0], 3), dtype=int)
    points[:, along] = cells[:, 0]
    points[:, up] = cells[:, 1]
    points[:, axis] = counts[axis] if high else 0
    return points, grid.faces


def bar_mesh(
    size: Sequence[float] = (0.4, 1.6, 0.4), cells: Sequence[int] = (4, 16, 4)
) -> SolidMesh:
    """The surface of a box cut into equal cells along each axis: a bar to bend and twist.

    The box spans x in [-w/2, w/2], y in [0, h], z in [-d/2, d/2] for ``size`` (w, h, d);
    each side is a grid of the cells it touches, two triangles per cell, and the sides share
    their edge vertices. With (a, b, c) cells it has 2(ab + bc + ca) + 2 vertices and
    4(ab + bc + ca) triangles.

    Parameters
    ----------
    size : (float, float, float), optional
        Width, height and depth (w, h, d), each positive.
    cells : (int, int, int), optional
        Cells along x, y and z, each at least 1.

    Returns
    -------
    SolidMesh
        A closed surface whose triangles face outwards.

    Raises
    ------
    ValueError
        A size that is not positive and finite, a cell count below 1, or more vertices than
        ``sandbox.deformation.meshes.MAX_MESH_VERTICES``.

    Examples
    --------
    >>> bar = bar_mesh((1.0, 2.0, 1.0), cells=(1, 2, 1))
    >>> bar.vertices.shape, bar.faces.shape
    ((12, 3), (20, 3))
    >>> bar.vertices.min(axis=0).tolist(), bar.vertices.max(axis=0).tolist()
    ([-0.5, 0.0, -0.5], [0.5, 2.0, 0.5])

    Taught in: chapters/05_deformations.ipynb
    """
    dims = np.array([bounded_positive(f"size[{i}]", v) for i, v in enumerate(_three("size", size))])
    counts = np.array(
        [check_int(f"cells[{i}]", v, low=1) for i, v in enumerate(_three("cells", cells))]
    )
    a, b, c = (int(n) for n in counts)
    _check_vertices(2 * (a * b + b * c + c * a) + 2, "cells")
    points, faces, offset = [], [], 0
    for axis in range(3):
        for high in (False, True):
            side_points, side_faces = _box_side(counts, axis, high)
            points.append(side_points)
            faces.append(side_faces + offset)
            offset += side_points.shape[0]
    lattice, shared = np.unique(np.concatenate(points), axis=0, return_inverse=True)
    vertices = lattice / counts * dims - [0.5 * dims[0], 0.0, 0.5 * dims[2]]
    return SolidMesh(vertices, shared.reshape(-1)[np.concatenate(faces)])


def cylinder_mesh(
    radius: float = 0.25, height: float = 1.6, segments: int = 24, rings: int = 16
) -> SolidMesh:
    """A closed cylinder about the y axis: a side cut into rings and two capped ends.

    Vertex ``r * segments + k`` of the side sits at angle φ_k = 2πk / ``segments`` on ring r,
    at ``(radius cos φ_k, r h / rings, -radius sin φ_k)`` (φ turns counter-clockwise seen from
    above, from +x towards -z); the last two vertices are the centres of the bottom and the
    top cap, each cap a fan of triangles round its centre.

    Parameters
    ----------
    radius, height : float, optional
        Radius and height (positive).
    segments : int, optional
        Vertices round each ring (at least 3).
    rings : int, optional
        Cells along the height (at least 1); the side has ``rings + 1`` rings of vertices.

    Returns
    -------
    SolidMesh
        ``segments (rings + 1) + 2`` vertices and ``2 segments (rings + 1)`` triangles,
        facing outwards.

    Raises
    ------
    ValueError
        A size that is not positive and finite, too few segments or rings, or more vertices
        than ``sandbox.deformation.meshes.MAX_MESH_VERTICES``.

    Examples
    --------
    >>> tube = cylinder_mesh(radius=1.0, height=2.0, segments=4, rings=1)
    >>> tube.vertices.round(12).tolist()[:2], tube.faces.shape
    ([[1.0, 0.0, -0.0], [0.0, 0.0, -1.0]], (16, 3))

    Taught in: chapters/05_deformations.ipynb
    """
    radius = bounded_positive("radius", radius)
    height = bounded_positive("height", height)
    segments = check_int("segments", segments, low=3)
    rings = check_int("rings", rings, low=1)
    _check_vertices(segments * (rings + 1) + 2, "segments and rings")
    phi = 2.0 * math.pi * np.arange(segments) / segments
    y = np.linspace(0.0, height, rings + 1)
    side = np.stack(
        [
            np.tile(radius * np.cos(phi), rings + 1),
            np.repeat(y, segments),
            np.tile(-radius * np.sin(phi), rings + 1),
        ],
        axis=1,
    )
    # columns of the grid run round the ring (one more than segments: the seam), rows up y;
    # welding the seam column onto the first one closes the side
    grid = grid_mesh((rings + 1, segments + 1)).faces
    row, column = np.divmod(grid, segments + 1)
    side_faces = row * segments + column % segments
    bottom, top = side.shape[0], side.shape[0] + 1
    k = np.arange(segments)
    around = (k + 1) % segments
    last = rings * segments
    caps = np.concatenate(
        [
            np.stack([np.full(segments, bottom), around, k], axis=1),
            np.stack([np.full(segments, top), last + k, last + around], axis=1),
        ]
    )
    vertices = np.concatenate([side, [[0.0, 0.0, 0.0], [0.0, height, 0.0]]])
    return SolidMesh(vertices, np.concatenate([side_faces, caps]))


def arm_mesh(
    lengths: Sequence[float] = (0.72, 0.64, 0.24),
    radius: float = 0.12,
    sides: int = 24,
    spacing: float = 0.04,
    hand_depth: float = 0.4,
) -> SolidMesh:
    """Chapter 07's arm stood up along y, a capped tube over an upper arm, a forearm and a hand.

    :func:`sandbox.kinematics.tube_arm` builds the tube along +x from the shoulder; here it
    is turned a quarter turn about z, :math:`(x, y, z) \\mapsto (-y, x, z)`, so that the
    shoulder's cap sits on the floor at the origin and the arm rises along +y: a bend curls
    the arm, a twist about y turns the forearm about its length. A round tube looks the same
    however far it is turned, so the hand is flattened across z to ``hand_depth`` of its
    width, easing in from the wrist to the middle of the hand (smoothstep): it is the hand
    turning that shows the twist. Its z coordinates are scaled by

    .. math::

        \\sigma(y) = 1 - (1 - d)\\,
        \\mathrm{smoothstep}\\!\\left(\\frac{y - y_w}{l_h / 2}\\right),

    with d = ``hand_depth``, :math:`y_w` the wrist's height and :math:`l_h` the hand's
    length. The turn and a positive scale keep the tube's outward triangles outward. The
    defaults keep chapter 07's proportions (its arm is 0.30, 0.27 and 0.10 long with radius
    0.05) at the height of the other solids, 1.6.

    Parameters
    ----------
    lengths : (float, float, float), optional
        Upper arm, forearm and hand, bottom to top; the elbow is at y = lengths[0] and the
        wrist at lengths[0] + lengths[1].
    radius : float, optional
        The tube's radius (positive).
    sides : int, optional
        Vertices round each ring (at least 3).
    spacing : float, optional
        Largest distance between rings along the arm (positive); rings fall on the elbow and
        the wrist.
    hand_depth : float, optional
        The hand's thickness across z as a fraction of its width, in (0, 1]; 1 keeps
        chapter 07's round hand.

    Returns
    -------
    SolidMesh
        Rings of ``sides`` vertices about the y axis, from y = 0 up to y = sum(lengths)
        (at distance ``radius`` from it up to the wrist), then the centres of the bottom and
        the top cap; a closed surface whose triangles face outwards.

    Raises
    ------
    ValueError
        Lengths, radius or spacing that are not positive and finite, ``sides`` not an
        integer >= 3, ``hand_depth`` outside (0, 1], or more vertices than
        ``sandbox.deformation.meshes.MAX_MESH_VERTICES`` (or than the tube's own limit,
        checked before anything is built).

    Examples
    --------
    >>> arm = arm_mesh()
    >>> arm.vertices.shape, arm.faces.shape
    ((986, 3), (1968, 3))
    >>> arm.vertices.min(axis=0).round(12).tolist(), arm.vertices.max(axis=0).round(12).tolist()
    ([-0.12, 0.0, -0.12], [0.12, 1.6, 0.12])
    >>> hand = arm.vertices[:, 1] > 1.5
    >>> np.abs(arm.vertices[hand]).max(axis=0).round(3).tolist()  # wide in x, thin in z
    [0.12, 1.6, 0.048]

    Taught in: chapters/05_deformations.ipynb
    """
    depth = bounded_positive("hand_depth", hand_depth)
    if depth > 1.0:
        raise ValueError(f"`hand_depth` must lie in (0, 1]; got {depth:g}")
    tube = tube_arm(lengths=lengths, radius=radius, sides=sides, spacing=spacing)
    _check_vertices(tube.rest_vertices.shape[0], "spacing and sides")
    upper, forearm, hand = tube.skeleton.offsets[1:, 0]
    x, y, z = tube.rest_vertices.T
    flattening = 1.0 - (1.0 - depth) * smoothstep((x - (upper + forearm)) / (0.5 * hand))
    return SolidMesh(np.stack([-y, x, z * flattening], axis=1), tube.faces)
