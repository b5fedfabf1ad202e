"""Vertex normals of a triangle mesh, shared by the chapters that draw or pull a surface.

A vertex's normal is the direction the surface faces there: the sum of the normals of the
triangles round it, each weighted by the triangle's area, made unit length. Chapter 05 pulls
a vertex along it; chapter 08 shades the face with it and moves skin along it.

Conventions: vertices (n, 3) in any units, faces (m, 3) of integer vertex indices; a
triangle's normal points to the side from which its corners a, b, c are seen
counter-clockwise (the right-hand rule, as in three.js), so reversing every face's winding
flips every normal. Directions do not depend on the mesh's size: it is divided by its
largest coordinate (:func:`mesh_scale`) before any product is formed, so the normals of
huge and tiny meshes are exact. A vertex with no direction (in no triangle, only in
triangles of no area, or where the triangles' normals cancel) gets (0, 0, 0).

Here too are the two checks the normals make, public because the face package's mesh
report makes them as well: :func:`check_faces` (an integer triangle array that indexes the
vertices) and :func:`mesh_scale`.

Taught in: chapters/05_deformations.ipynb, chapters/08_facial_animation.ipynb
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from .checks import as_finite_array
from .vectors import unit_rows

__all__ = ["check_faces", "mesh_scale", "vertex_normals"]


def check_faces(faces: npt.ArrayLike, n_vertices: int) -> np.ndarray:
    """The triangles ``faces`` as an integer array (F, 3) whose entries index ``n_vertices``.

    Raises
    ------
    ValueError
        ``faces`` that is not an integer array of shape (F, 3), or an index outside
        0 ... n_vertices - 1.

    Examples
    --------
    >>> check_faces([[0, 1, 2]], 3).tolist()
    [[0, 1, 2]]
    """
    tri = np.asarray(faces)
    if tri.ndim != 2 or tri.shape[1] != 3 or not np.issubdtype(tri.dtype, np.integer):
        raise ValueError(
            f"`faces` must be an integer array of shape (F, 3); got "
            f"{tri.dtype} with shape {tri.shape}"
        )
    if tri.size and (tri.min() < 0 or tri.max() >= n_vertices):
        raise ValueError(
            f"`faces` must index vertices 0..{n_vertices - 1}; got indices {tri.min()}..{tri.max()}"
        )
    return tri


def mesh_scale(p: np.ndarray) -> float:
    """The largest absolute coordinate of ``p`` (1 for an empty or all-zero array): what a
    mesh is divided by so that its products neither overflow nor underflow.

    Examples
    --------
    >>> mesh_scale(np.array([[1.0, -4.0, 2.0]])), mesh_scale(np.zeros((0, 3)))
    (4.0, 1.0)
    """
    big = float(np.abs(p).max(initial=0.0))
    return big if big > 0 else 1.0


def vertex_normals(vertices: npt.ArrayLike, faces: npt.ArrayLike) -> np.ndarray:
    """Area-weighted unit vertex normals of a triangle mesh.

    .. math::

        \\mathbf{n}_i = \\frac{\\mathbf{m}_i}{\\lVert \\mathbf{m}_i \\rVert}, \\qquad
        \\mathbf{m}_i = \\sum_{(a, b, c) \\ni i} (\\mathbf{p}_b - \\mathbf{p}_a)
        \\times (\\mathbf{p}_c - \\mathbf{p}_a)

    over the triangles (a, b, c) that use vertex i. Each cross product is twice the
    triangle's area times its unit normal, so a large triangle counts for more than a
    sliver; on a closed sphere-like mesh the normals point outwards when the faces are
    counter-clockwise seen from outside.

    Parameters
    ----------
    vertices : array-like, shape (V, 3)
        Vertex positions (finite, real).
    faces : array-like of int, shape (F, 3)
        Vertex indices of each triangle, counter-clockwise seen from the side the normals
        should point to.

    Returns
    -------
    ndarray, shape (V, 3)
        Unit normals. A degenerate vertex, one used by no triangle, only by triangles of no
        area, or whose triangles' normals cancel, gets (0, 0, 0): a sum of cross products
        at most :data:`sandbox.vectors.EPS` times the largest one counts as zero.

    Raises
    ------
    ValueError
        ``vertices`` not of shape (V, 3) or not finite and real; ``faces`` not an integer
        (F, 3) array of indices of the vertices.

    References
    ----------
    Gouraud, H. (1971). Continuous shading of curved surfaces. IEEE Transactions on
    Computers C-20(6), 623-629. Max, N. (1999). Weights for computing vertex normals from
    facet normals. Journal of Graphics Tools 4(2), 1-6.

    Examples
    --------
    >>> v = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]
    >>> vertex_normals(v, [[0, 1, 2]])[0]
    array([0., 0., 1.])
    >>> vertex_normals(v, [[0, 2, 1]])[0]  # the other winding: the other side
    array([ 0.,  0., -1.])

    Taught in: chapters/05_deformations.ipynb, chapters/08_facial_animation.ipynb
    """
    p = as_finite_array("vertices", vertices, ndim=2, last_axis=3)
    tri = check_faces(faces, p.shape[0])
    p = p / mesh_scale(p)  # directions do not depend on scale; products stay finite
    a, b, c = p[tri[:, 0]], p[tri[:, 1]], p[tri[:, 2]]
    cross = np.cross(b - a, c - a)
    n = np.zeros_like(p)
    for k in range(3):
        np.add.at(n, tri[:, k], cross)
    n /= mesh_scale(n)  # a tiny mesh: sums of tiny products, brought back to order one
    return unit_rows(n)
