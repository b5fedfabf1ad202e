"""Small triangle meshes for the local deformations of chapter 05: a flat grid, a folded strip
and a pair of closed lips.

The folded strip and the lips are built to show why a local pull should spread by the
distance *over the surface* and not by the straight-line distance (§17.3): each has two
sheets that lie close together in space but far apart along the mesh, so a falloff measured
in a straight line drags the far sheet along while a falloff measured over the surface
leaves it in place.

Every builder returns a :class:`SheetMesh`: vertices (n, 3), triangles (m, 3) of vertex
indices, counter-clockwise seen from the side their normal points to, and a sheet label per
vertex (0 the near or lower sheet, 1 the far or upper sheet, -1 the part that joins them).
Lengths are in scene units; y is up.

Taught in: chapters/05_deformations.ipynb
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from ..checks import check_int
from ..vectors import bounded_positive

__all__ = ["MAX_MESH_VERTICES", "SheetMesh", "closed_lips", "folded_strip", "grid_mesh"]

MAX_MESH_VERTICES = 1_000_000
"""Largest mesh a builder makes; raise it (``sandbox.deformation.meshes.MAX_MESH_VERTICES``)
on purpose."""


class SheetMesh(NamedTuple):
    """A triangle mesh with a sheet label per vertex.

    Attributes
    ----------
    vertices : ndarray, shape (n, 3)
        Vertex positions (x, y, z), y up.
    faces : ndarray of int, shape (m, 3)
        Vertex indices of each triangle, counter-clockwise seen from the front.
    sheet : ndarray of int, shape (n,)
        0 for the near (lower) sheet, 1 for the far (upper) sheet, -1 for the vertices that
        join the two (the fold of a strip, the corners of a mouth); all 0 for a plain grid.
    """

    vertices: np.ndarray
    faces: np.ndarray
    sheet: np.ndarray


def _check_size(n_vertices: int) -> None:
    if n_vertices > MAX_MESH_VERTICES:
        raise ValueError(
            f"the mesh would have {n_vertices:,} vertices, more than the limit "
            f"{MAX_MESH_VERTICES:,}; use fewer cells or raise "
            "sandbox.deformation.meshes.MAX_MESH_VERTICES"
        )


def _grid_faces(rows: int, cols: int) -> np.ndarray:
    """Two triangles per cell of a rows x cols vertex grid numbered row by row.

    The cell with lower-left corner (r, c) is cut along its diagonal from (r, c) to
    (r + 1, c + 1); both triangles are counter-clockwise when columns run along +x and rows
    along +y.
    """
    r, c = np.meshgrid(np.arange(rows - 1), np.arange(cols - 1), indexing="ij")
    v00 = (r * cols + c).ravel()
    v01, v10, v11 = v00 + 1, v00 + cols, v00 + cols + 1
    first = np.stack([v00, v01, v11], axis=1)
    second = np.stack([v00, v11, v10], axis=1)
    return np.stack([first, second], axis=1).reshape(-1, 3)


def grid_mesh(shape: tuple[int, int], spacing: tuple[float, float] = (1.0, 1.0)) -> SheetMesh:
    """A flat rectangular grid in the plane z = 0, two triangles per cell.

    Vertex ``r * cols + c`` (row r, column c) sits at ``(c * dx, r * dy, 0)``; every cell is
    cut along the diagonal that runs from its corner (r, c) to (r + 1, c + 1). Along a grid
    line the shortest path over the edges is the straight segment, and between vertices
    (0, 0) and (r, c) it is ``min(r, c)`` diagonals plus ``|r - c|`` straight steps.

    Parameters
    ----------
    shape : (int, int)
        Vertices per column and per row, (rows, cols), each at least 2.
    spacing : (float, float), optional
        Cell size (dx, dy), both positive.

    Returns
    -------
    SheetMesh
        rows * cols vertices, 2 (rows - 1)(cols - 1) triangles, every sheet label 0.

    Raises
    ------
    ValueError
        Fewer than 2 vertices along a side, a spacing that is not positive and finite, or a
        mesh larger than ``MAX_MESH_VERTICES``.

    Examples
    --------
    >>> mesh = grid_mesh((2, 3))
    >>> mesh.vertices.shape, mesh.faces.tolist()
    ((6, 3), [[0, 1, 4], [0, 4, 3], [1, 2, 5], [1, 5, 4]])

    Taught in: chapters/05_deformations.ipynb
    """
    if len(shape) != 2:
        raise ValueError(f"`shape` must be (rows, cols); got {shape!r}")
    rows = check_int("shape[0]", shape[0], low=2)
    cols = check_int("shape[1]", shape[1], low=2)
    if len(spacing) != 2:
        raise ValueError(f"`spacing` must be (dx, dy); got {spacing!r}")
    dx = bounded_positive("spacing[0]", spacing[0])
    dy = bounded_positive("spacing[1]", spacing[1])
    _check_size(rows * cols)
    r, c = np.meshgrid(np.arange(rows), np.arange(cols), indexing="ij")
    vertices = np.stack([c.ravel() * dx, r.ravel() * dy, np.zeros(rows * cols)], axis=1)
    return SheetMesh(vertices, _grid_faces(rows, cols), np.zeros(rows * cols, dtype=int))


def folded_strip(
    length: float = 2.0, width: float = 0.5, gap: float = 0.1, cells: int = 40
) -> SheetMesh:
    """A strip folded back over itself: two horizontal sheets ``gap`` apart, joined by a
    half-cylinder fold at x = ``length``.

    The lower sheet lies in y = 0 for x in [0, length], the fold is a half circle of radius
    ``gap / 2`` about the line x = length, y = gap / 2, and the upper sheet runs back over
    the lower one in y = gap. The strip spans z in [0, width]. A point of the lower sheet
    and the point just above it are ``gap`` apart in space but, over the surface, the way
    between them goes round the fold.

    Parameters
    ----------
    length : float, optional
        Length of each sheet (positive).
    width : float, optional
        Width of the strip along z (positive).
    gap : float, optional
        Distance between the two sheets (positive), the diameter of the fold.
    cells : int, optional
        Cells along each sheet (at least 1); the fold and the width get cells of about the
        same size.

    Returns
    -------
    SheetMesh
        Sheet 0 the lower sheet, 1 the upper sheet, -1 the vertices inside the fold.

    Raises
    ------
    ValueError
        A size that is not positive and finite, ``cells`` < 1, or a mesh larger than
        ``MAX_MESH_VERTICES``.

    Examples
    --------
    >>> strip = folded_strip(length=1.0, width=0.2, gap=0.1, cells=4)
    >>> [int((strip.sheet == k).sum()) for k in (0, 1, -1)]
    [10, 10, 2]

    Taught in: chapters/05_deformations.ipynb
    """
    length = bounded_positive("length", length)
    width = bounded_positive("width", width)
    gap = bounded_positive("gap", gap)
    cells = check_int("cells", cells, low=1, high=MAX_MESH_VERTICES)
    step = length / cells
    radius = gap / 2
    fold_cells = max(2, math.ceil(math.pi * radius / step))
    across = max(1, math.ceil(width / step))
    _check_size((2 * cells + fold_cells + 1) * (across + 1))
    along = np.linspace(0.0, length, cells + 1)
    angle = np.linspace(0.0, math.pi, fold_cells + 1)[1:-1]
    x = np.concatenate([along, length + radius * np.sin(angle), along[::-1]])
    y = np.concatenate([np.zeros(cells + 1), radius * (1 - np.cos(angle)), np.full(cells + 1, gap)])
    label = np.concatenate(
        [np.zeros(cells + 1, int), -np.ones(angle.size, int), np.ones(cells + 1, int)]
    )
    z = np.linspace(0.0, width, across + 1)
    # grid columns run along the strip, rows across it (+z): the triangles then face out of
    # the fold, -y on the lower sheet and +y on the upper one
    vertices = np.stack([np.tile(x, z.size), np.tile(y, z.size), np.repeat(z, x.size)], axis=1)
    return SheetMesh(vertices, _grid_faces(z.size, x.size), np.tile(label, z.size))


def closed_lips(
    half_width: float = 1.0,
    half_height: float = 0.6,
    mouth: float = 0.6,
    gap: float = 0.02,
    pout: float = 0.15,
    cells: int = 20,
) -> SheetMesh:
    """A patch of face with a closed mouth: a slit along y = 0 whose two lips nearly touch.

    The patch spans x in [-half_width, half_width] and y in [-half_height, half_height];
    the mouth is the slit |x| < ``mouth`` on the line y = 0. Each vertex strictly inside the
    slit is doubled: the lower lip's copy, at y = -gap / 2, belongs to the triangles below,
    the upper lip's copy, at y = +gap / 2, to the triangles above. The lips meet only at the
    two corners of the mouth, x = ±mouth, so over the surface the way from one lip to the
    other goes round a corner. The patch pouts towards +z around the mouth by up to ``pout``.

    Parameters
    ----------
    half_width, half_height : float, optional
        Half the size of the patch (positive).
    mouth : float, optional
        Half the width of the mouth, in (0, half_width); rounded to the grid.
    gap : float, optional
        Distance between the closed lips (non-negative; 0 puts them on top of each other).
    pout : float, optional
        Height of the bulge round the mouth towards the viewer (non-negative).
    cells : int, optional
        Cells across ``half_width`` (at least 2); cells are square, about
        ``half_width / cells`` wide.

    Returns
    -------
    SheetMesh
        Sheet 0 the lower half (lower lip and chin), 1 the upper half (upper lip), -1 the
        vertices of the line y = 0 outside the mouth, corners included.

    Raises
    ------
    ValueError
        A size out of range, a mouth that leaves no cell of lip or no cell of cheek, or a
        mesh larger than ``MAX_MESH_VERTICES``.

    Examples
    --------
    >>> lips = closed_lips(cells=4, mouth=0.5, half_height=0.5)
    >>> lips.vertices.shape[0] - 9 * 5  # 3 vertices of the slit are doubled
    3

    Taught in: chapters/05_deformations.ipynb
    """
    half_width = bounded_positive("half_width", half_width)
    half_height = bounded_positive("half_height", half_height)
    mouth = bounded_positive("mouth", mouth)
    gap = bounded_positive("gap", gap, strict=False)
    pout = bounded_positive("pout", pout, strict=False)
    cells = check_int("cells", cells, low=2, high=MAX_MESH_VERTICES)
    step = half_width / cells
    corner = round(mouth / step)  # the corners of the mouth are vertices: columns ± corner
    if not 1 <= corner < cells:
        raise ValueError(
            f"`mouth` must leave lip and cheek on the grid, in [{step:g}, {half_width - step:g}] "
            f"for half_width={half_width:g} and cells={cells}; got {mouth:g}"
        )
    rows_half = max(1, round(half_height / step))
    rows, cols = 2 * rows_half + 1, 2 * cells + 1
    _check_size(rows * cols + 2 * corner - 1)
    x = np.linspace(-half_width, half_width, cols)
    y = np.linspace(-half_height, half_height, rows)
    grid = np.stack([np.tile(x, rows), np.repeat(y, cols), np.zeros(rows * cols)], axis=1)
    label = (grid[:, 1] > 0).astype(int)
    label[rows_half * cols : (rows_half + 1) * cols] = -1  # the line y = 0
    middle = rows_half * cols + cells  # the vertex at the centre of the mouth
    slit = np.arange(middle - corner + 1, middle + corner)
    upper = np.arange(rows * cols, rows * cols + slit.size)  # the upper lip's copies
    faces = _grid_faces(rows, cols)
    above = np.repeat(np.arange(rows - 1) >= rows_half, 2 * (cols - 1))
    remap = np.arange(rows * cols + slit.size)
    remap[slit] = upper
    faces[above] = remap[faces[above]]
    vertices = np.concatenate([grid, grid[slit]])
    vertices[slit, 1] = -gap / 2
    vertices[upper, 1] = gap / 2
    label = np.concatenate([label, np.ones(slit.size, int)])
    label[slit] = 0
    spread_x = np.clip(1 - (vertices[:, 0] / (1.5 * mouth)) ** 2, 0.0, None)
    vertices[:, 2] = pout * spread_x * np.exp(-((vertices[:, 1] / (0.5 * half_height)) ** 2))
    return SheetMesh(vertices, faces, label)
