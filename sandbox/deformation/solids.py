"""A solid to deform by a lattice, and the lattice that boxes an object in.

A free-form deformation moves whatever lies inside its lattice (§17.3). :func:`uv_sphere`
builds one of the objects chapter 05 puts there, a closed sphere of latitude rings (the
chapter's other solids, a bar and a cylinder, are in :mod:`sandbox.deformation.shapes`);
:func:`enclosing_lattice` boxes an object in an axis-aligned lattice with a margin, and
:func:`lattice_edges` lists the segments that join neighbouring control points, the
wireframe a view draws.

Meshes are :class:`~sandbox.deformation.shapes.SolidMesh`: vertices (n, 3) and triangles
(m, 3) of vertex indices, counter-clockwise seen from outside. Lengths are in scene units; y
is up. Control points are indexed [i, j, k] along the lattice's edges S, T, U, as in
:mod:`sandbox.deformation.lattice`.

Taught in: chapters/05_deformations.ipynb
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

from ..checks import check_int
from ..vectors import bounded_positive, check_points, check_vec3
from . import lattice as lattice_module
from .lattice import Lattice
from .shapes import SolidMesh, cylinder_mesh

__all__ = ["enclosing_lattice", "lattice_edges", "uv_sphere"]


def uv_sphere(
    radius: float = 1.0,
    center: npt.ArrayLike = (0.0, 0.0, 0.0),
    rings: int = 12,
    segments: int = 24,
) -> SolidMesh:
    """A sphere of latitude rings between a south pole (-y) and a north pole (+y).

    Ring k (k = 1 ... rings - 1, counted from the north pole) lies at the polar angle
    :math:`\\theta_k = \\pi k /` rings from +y and holds ``segments`` vertices at the
    azimuths :math:`\\varphi_j = 2 \\pi j /` segments,

    .. math::

        p_{kj} = c + r (\\sin\\theta_k \\cos\\varphi_j, \\; \\cos\\theta_k, \\;
                 -\\sin\\theta_k \\sin\\varphi_j),

    so every vertex lies on the sphere; the triangles between them enclose a little less
    than :math:`\\tfrac{4}{3} \\pi r^3`. It is made from
    :func:`~sandbox.deformation.shapes.cylinder_mesh` with ``rings - 1`` rings of vertices:
    each ring is carried onto its latitude and the two cap centres onto the poles, which
    keeps the cylinder's triangles and their outward orientation.

    Parameters
    ----------
    radius : float, optional
        Positive.
    center : array-like, shape (3,), optional
        The centre c.
    rings : int, optional
        Bands of latitude, at least 3 (``rings - 1`` rings of vertices).
    segments : int, optional
        Vertices per ring, at least 3.

    Returns
    -------
    SolidMesh
        ``(rings - 1) * segments + 2`` vertices (the rings from south to north, then the
        south and the north pole) and ``2 * (rings - 1) * segments`` triangles.

    Raises
    ------
    ValueError
        A radius that is not positive and finite, a centre that is not a finite 3-vector,
        too few rings or segments, or a mesh larger than
        ``sandbox.deformation.meshes.MAX_MESH_VERTICES``.

    Examples
    --------
    >>> ball = uv_sphere(radius=2.0, rings=3, segments=4)
    >>> ball.vertices.shape, ball.faces.shape
    ((10, 3), (16, 3))
    >>> bool(np.allclose(np.linalg.norm(ball.vertices, axis=1), 2.0, rtol=0, atol=1e-12))
    True

    Taught in: chapters/05_deformations.ipynb
    """
    radius = bounded_positive("radius", radius)
    c = check_vec3("center", center)
    rings = check_int("rings", rings, low=3)
    cylinder = cylinder_mesh(radius=1.0, height=1.0, segments=segments, rings=rings - 2)
    x, y, z = cylinder.vertices.T  # y in [0, 1]: ring number (rings - 2) y from the bottom
    on_axis = np.hypot(x, z) < 0.5  # the two cap centres
    theta = np.where(on_axis, np.pi * (1.0 - y), np.pi * (rings - 1 - (rings - 2) * y) / rings)
    unit = np.stack([np.sin(theta) * x, np.cos(theta), np.sin(theta) * z], axis=1)
    return SolidMesh(c + radius * unit, cylinder.faces)


def enclosing_lattice(
    points: npt.ArrayLike, shape: Sequence[int] = (3, 3, 3), margin: float = 0.1
) -> Lattice:
    """An axis-aligned lattice round ``points``: their bounding box widened by a margin.

    Each side of the box :math:`[\\min p, \\max p]` moves out by ``margin`` times the
    box's largest extent, so every point lies strictly inside (local coordinates in
    (0, 1)) even when the points are flat. The edges S, T, U run along x, y and z.

    Parameters
    ----------
    points : array-like, shape (n, 3)
        The object's vertices (x, y, z), at least one.
    shape : sequence of 3 int, optional
        Control points per direction, (L+1, M+1, N+1), as for :class:`Lattice`.
    margin : float, optional
        Padding as a fraction of the largest extent (positive).

    Returns
    -------
    Lattice
        Its control points on the undeformed grid.

    Raises
    ------
    ValueError
        If ``points`` is not a finite (n, 3) array with n >= 1, ``margin`` is not positive,
        the points all coincide, or ``shape`` is not accepted by :class:`Lattice`.

    Examples
    --------
    >>> lattice = enclosing_lattice([[0, 0, 0], [2, 1, 1]], shape=(2, 2, 2), margin=0.25)
    >>> lattice.origin.tolist(), np.diag(lattice.axes).tolist()
    ([-0.5, -0.5, -0.5], [3.0, 2.0, 2.0])

    Taught in: chapters/05_deformations.ipynb
    """
    p = check_points("points", points)
    if p.shape[0] == 0:
        raise ValueError("`points` must hold at least one point; got none")
    margin = bounded_positive("margin", margin)
    low, high = p.min(axis=0), p.max(axis=0)
    extent = float((high - low).max())
    if not extent > 0:
        raise ValueError(
            f"`points` must not all coincide; got {p.shape[0]} copies of {low.tolist()}"
        )
    pad = margin * extent
    return Lattice(low - pad, np.diag(high - low + 2 * pad), shape)


def lattice_edges(shape: Sequence[int]) -> np.ndarray:
    """The segments of a lattice's wireframe: pairs of neighbouring control points.

    Control point [i, j, k] of a lattice of ``shape`` (L+1, M+1, N+1) has the flat index
    ``(i * (M+1) + j) * (N+1) + k``, its row in ``control_points.reshape(-1, 3)``. It is
    joined to [i+1, j, k], [i, j+1, k] and [i, j, k+1] where those exist.

    Parameters
    ----------
    shape : sequence of 3 int
        Control points per direction, each at least 1.

    Returns
    -------
    numpy.ndarray of int, shape (E, 2)
        Flat index pairs, first every edge along S, then along T, then along U;
        :math:`E = L(M+1)(N+1) + (L+1)M(N+1) + (L+1)(M+1)N`.

    Raises
    ------
    ValueError
        If ``shape`` is not three integers >= 1, or has more control points than
        ``sandbox.deformation.lattice.MAX_CONTROL_POINTS``.

    Examples
    --------
    >>> lattice_edges((2, 2, 1)).tolist()
    [[0, 2], [1, 3], [0, 1], [2, 3]]

    Taught in: chapters/05_deformations.ipynb
    """
    try:
        entries = () if isinstance(shape, (str, bytes)) else tuple(shape)
    except TypeError:
        entries = ()
    if len(entries) != 3:
        raise ValueError(f"`shape` must hold three integers (L+1, M+1, N+1); got {shape!r}")
    limit = lattice_module.MAX_CONTROL_POINTS
    dims = tuple(check_int(f"shape[{a}]", n, low=1, high=limit) for a, n in enumerate(entries))
    if math.prod(dims) > limit:
        raise ValueError(
            f"`shape` {dims} gives {math.prod(dims):,} control points, more than the limit "
            f"{limit:,} (sandbox.deformation.lattice.MAX_CONTROL_POINTS)"
        )
    flat = np.arange(math.prod(dims)).reshape(dims)
    pairs = []
    for axis in range(3):
        head = np.delete(flat, -1, axis=axis) if dims[axis] > 1 else flat[:0]
        tail = np.delete(flat, 0, axis=axis) if dims[axis] > 1 else flat[:0]
        pairs.append(np.stack([head.ravel(), tail.ravel()], axis=1))
    return np.concatenate(pairs).astype(np.int64)
