"""Local deformation: pull one seed vertex and let its neighbours follow, less and less with
distance (§17.3 of *Fundamentals of Computer Graphics*).

A student moves the seed vertex s by a displacement d; every vertex i then moves by the same
vector scaled by an attenuation kernel a of its distance to the seed,

.. math::

    \\mathbf{p}_i' = \\mathbf{p}_i + a\\!\\left(\\frac{D(i, s)}{r}\\right) \\mathbf{d},
    \\qquad a(0) = 1, \\quad a(x) = 0 \\text{ for } x \\ge 1,

so the seed moves by exactly d and nothing beyond the radius r moves. The distance D is
measured either in a straight line (``metric="euclidean"``) or over the surface
(``metric="surface"``): the length of the shortest path along the mesh's edges, found by
Dijkstra's algorithm on the graph whose nodes are the vertices and whose edges, weighted by
their lengths, are the triangles' sides. The path along edges is never shorter than the
straight line, and on a fine mesh it comes close to the true distance over the surface.
Where two sheets lie close in space but far apart over the surface (a folded strip, closed
lips: see :mod:`sandbox.deformation.meshes`), only the surface distance leaves the far sheet
in place.

:func:`local_deform` returns the moved vertices; :func:`local_pull` returns them together
with the weights, from one computation of the distances (a view that shows both calls it
once per change); :func:`local_weights` returns the weights alone.

Conventions: vertices (n, 3) in scene units, y up; faces (m, 3) of vertex indices; a
distance to a vertex that no path of edges reaches is ``inf``, and its attenuation is 0.

Taught in: chapters/05_deformations.ipynb
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from types import MappingProxyType
from typing import NamedTuple

import numpy as np
import numpy.typing as npt
import scipy.sparse
from scipy.sparse.csgraph import dijkstra

from ..checks import check_choice, preview
from ..principles.easing import smoothstep
from ..vectors import bounded_positive, check_points, check_vec3, row_norms

__all__ = [
    "ATTENUATIONS",
    "MAX_DISTANCE_ENTRIES",
    "METRICS",
    "LocalPull",
    "attenuation",
    "local_deform",
    "local_pull",
    "local_weights",
    "surface_distances",
]

METRICS = ("surface", "euclidean")
"""The two ways :func:`local_deform` measures the distance to the seed."""

MAX_DISTANCE_ENTRIES = 25_000_000
"""Most distances :func:`surface_distances` returns at once: k seeds on a mesh of n vertices
give a (k, n) array, 8 bytes an entry (the default is 200 MB). Raise it
(``sandbox.deformation.local.MAX_DISTANCE_ENTRIES``) on purpose."""

_GAUSSIAN_FALL = 4.5
"""exp(-4.5 x^2) is the Gaussian whose standard deviation is a third of the radius."""


def _linear(x: np.ndarray) -> np.ndarray:
    return np.clip(1.0 - x, 0.0, 1.0)


def _smoothstep(x: np.ndarray) -> np.ndarray:
    return 1.0 - smoothstep(x)


def _gaussian(x: np.ndarray) -> np.ndarray:
    floor = math.exp(-_GAUSSIAN_FALL)
    inside = x < 1.0
    out = np.zeros(x.shape)
    out[inside] = (np.exp(-_GAUSSIAN_FALL * x[inside] ** 2) - floor) / (1.0 - floor)
    return out


ATTENUATIONS: Mapping[str, Callable[[np.ndarray], np.ndarray]] = MappingProxyType(
    {"linear": _linear, "smoothstep": _smoothstep, "gaussian": _gaussian}
)
"""The attenuation kernels a(x) of the normalised distance x = distance / radius (x >= 0).

Each is 1 at x = 0, falls to 0 at x = 1 and stays 0 beyond:

- ``"linear"``: :math:`a(x) = 1 - x`, a cone with a crease at the seed and at the rim;
- ``"smoothstep"``: :math:`a(x) = 1 - (3x^2 - 2x^3)`, flat at the seed and at the rim
  (:func:`sandbox.principles.easing.smoothstep`);
- ``"gaussian"``: the bell :math:`e^{-4.5 x^2}` (standard deviation a third of the radius),
  lowered by its value at the rim and rescaled, :math:`a(x) = (e^{-4.5 x^2} - e^{-4.5}) /
  (1 - e^{-4.5})`, so that it reaches 0 at the radius instead of jumping there.
"""


def _check_distances(distance: npt.ArrayLike) -> np.ndarray:
    """Non-negative distances as floats; +inf (a vertex out of reach) is allowed."""
    try:
        raw = np.asarray(distance)
    except ValueError as exc:  # ragged nested lists
        raise ValueError(f"`distance` must be an array of numbers; got {distance!r}") from exc
    if raw.dtype.kind not in "iuf":
        raise ValueError(f"`distance` must hold real numbers; got {raw.dtype}: {preview(raw)}")
    arr = raw.astype(float)
    bad = np.isnan(arr) | (arr < 0)
    if bad.any():
        index = tuple(int(i) for i in np.argwhere(bad)[0])
        where = f" at index {index[0] if len(index) == 1 else index}" if index else ""
        raise ValueError(
            f"`distance` must be non-negative (inf for out of reach); got {arr[index]}{where}"
        )
    return arr


def attenuation(distance: npt.ArrayLike, radius: float, kernel: str = "smoothstep") -> np.ndarray:
    """How much a vertex at ``distance`` from the seed follows it: a(distance / radius).

    .. math::

        w = a\\!\\left(\\frac{\\text{distance}}{r}\\right), \\qquad w = 1 \\text{ at the seed},
        \\quad w = 0 \\text{ at and beyond the radius}

    Parameters
    ----------
    distance : array-like, any shape
        Distances to the seed (non-negative; ``inf`` for a vertex no path reaches).
    radius : float
        Radius r of the region that moves (positive).
    kernel : str, optional
        One of :data:`ATTENUATIONS`: ``"linear"``, ``"smoothstep"`` (default) or
        ``"gaussian"``.

    Returns
    -------
    ndarray, the shape of ``distance``
        Weights in [0, 1].

    Raises
    ------
    ValueError
        A negative or NaN distance, a radius that is not positive and finite, or an unknown
        kernel.

    Examples
    --------
    >>> attenuation([0.0, 0.5, 1.0, 2.0], radius=1.0, kernel="linear").tolist()
    [1.0, 0.5, 0.0, 0.0]
    >>> attenuation([0.0, 0.25, 0.5, np.inf], radius=0.5).tolist()
    [1.0, 0.5, 0.0, 0.0]

    Taught in: chapters/05_deformations.ipynb
    """
    d = _check_distances(distance)
    r = bounded_positive("radius", radius)
    check_choice("kernel", kernel, tuple(ATTENUATIONS))
    return ATTENUATIONS[kernel](d / r)


def _check_faces(faces: npt.ArrayLike, n_vertices: int) -> np.ndarray:
    """Triangles (m, 3) of integer vertex indices in [0, n_vertices)."""
    try:
        tri = np.asarray(faces)
    except ValueError as exc:  # ragged nested lists
        raise ValueError(
            f"`faces` must be an (m, 3) array of vertex indices; got {faces!r}"
        ) from exc
    if tri.size == 0 and tri.ndim in (1, 2):
        tri = tri.reshape(0, 3).astype(np.int64)
    if tri.dtype.kind not in "iu":
        raise ValueError(f"`faces` must hold integer vertex indices; got dtype {tri.dtype}")
    if tri.ndim != 2 or tri.shape[1] != 3:
        raise ValueError(f"`faces` must have shape (m, 3); got shape {tri.shape}")
    if tri.size:
        out = (tri < 0) | (tri >= n_vertices)
        if out.any():
            i, k = (int(j) for j in np.argwhere(out)[0])
            raise ValueError(
                f"`faces` must index vertices 0 ... {n_vertices - 1}; got {tri[i, k]} at "
                f"index ({i}, {k})"
            )
    return tri.astype(np.int64, copy=False)


def _check_seeds(name: str, seeds: object, n_vertices: int) -> tuple[np.ndarray, bool]:
    """Seed indices as int64 (k,), and whether one seed was given as a scalar."""
    single = isinstance(seeds, (int, np.integer)) or (
        isinstance(seeds, np.ndarray) and seeds.ndim == 0
    )
    try:
        arr = np.asarray(seeds)
    except ValueError as exc:  # ragged nested lists
        raise ValueError(f"`{name}` must be vertex indices; got {seeds!r}") from exc
    if arr.ndim > 1 or arr.size == 0:
        raise ValueError(
            f"`{name}` must be one vertex index or a non-empty sequence of them; got shape "
            f"{arr.shape}"
        )
    if isinstance(seeds, (bool, np.bool_)) or arr.dtype.kind not in "iu":
        raise ValueError(f"`{name}` must be integer vertex indices; got {seeds!r}"[:300])
    flat = arr.reshape(-1).astype(np.int64)
    out = (flat < 0) | (flat >= n_vertices)
    if out.any():
        i = int(np.argmax(out))
        where = "" if single else f" at index {i}"
        raise ValueError(
            f"`{name}` must index vertices 0 ... {n_vertices - 1}; got {flat[i]}{where}"
        )
    return flat, single


def _edge_graph(p: np.ndarray, tri: np.ndarray) -> scipy.sparse.csr_matrix:
    """The mesh graph: one entry (i, j), i < j, per side of a triangle, weighted by its length.

    A side shared by two triangles is listed once (a sparse matrix would add up repeats);
    a degenerate side from a vertex to itself is left out.
    """
    n = p.shape[0]
    a, b = tri.ravel(), tri[:, [1, 2, 0]].ravel()  # the sides (0, 1), (1, 2), (2, 0)
    lo, hi = np.minimum(a, b), np.maximum(a, b)
    keys = np.sort(lo[lo != hi] * n + hi[lo != hi])  # one number per side, sorted
    keys = keys[np.diff(keys, prepend=-1) != 0]  # each side once
    i, j = keys // n, keys % n
    length = row_norms(p[j] - p[i])
    return scipy.sparse.csr_matrix((length, (i, j)), shape=(n, n))


def _distances_from(p: np.ndarray, tri: np.ndarray, index: np.ndarray) -> np.ndarray:
    """Dijkstra from each seed in ``index`` over the mesh graph: shape (len(index), n)."""
    return np.asarray(dijkstra(_edge_graph(p, tri), directed=False, indices=index))


def surface_distances(
    vertices: npt.ArrayLike, faces: npt.ArrayLike, seeds: int | Sequence[int] | npt.ArrayLike
) -> np.ndarray:
    """Distance over the surface from the seed vertices to every vertex: the length of the
    shortest path along the mesh's edges.

    .. math::

        D(s, i) = \\min_{\\text{paths } s = v_0, v_1, \\dots, v_k = i}
        \\sum_{l=1}^{k} \\lVert \\mathbf{p}_{v_l} - \\mathbf{p}_{v_{l-1}} \\rVert

    over paths whose steps are sides of the triangles. Dijkstra's algorithm
    (:func:`scipy.sparse.csgraph.dijkstra`) finds it on the graph of the mesh's edges.
    D(s, i) is never less than the straight-line distance, and equals it when the straight
    segment is itself a chain of edges.

    Parameters
    ----------
    vertices : array-like, shape (n, 3)
        Vertex positions.
    faces : array-like of int, shape (m, 3)
        Vertex indices of each triangle (orientation does not matter).
    seeds : int or sequence of int
        One seed vertex, or several.

    Returns
    -------
    ndarray, shape (n,) for one seed, (len(seeds), n) for a sequence
        Distances; 0 at the seed, ``inf`` at a vertex no path of edges reaches (another
        piece of the mesh, or a vertex of no triangle).

    Raises
    ------
    ValueError
        Vertices of the wrong shape or with NaN, faces that are not integer triangles or
        index a vertex that does not exist, seeds that are not vertex indices, or more
        seeds than the limit allows: k seeds times n vertices above
        :data:`MAX_DISTANCE_ENTRIES`.

    References
    ----------
    Dijkstra, E. W. (1959). A note on two problems in connexion with graphs. Numerische
    Mathematik 1, 269-271.

    Examples
    --------
    >>> square = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]]
    >>> surface_distances(square, [[0, 1, 2]], seeds=0).tolist()
    [0.0, 1.0, 1.4142135623730951, inf]

    Taught in: chapters/05_deformations.ipynb
    """
    p = check_points("vertices", vertices)
    tri = _check_faces(faces, p.shape[0])
    index, single = _check_seeds("seeds", seeds, p.shape[0])
    entries = index.size * p.shape[0]
    if entries > MAX_DISTANCE_ENTRIES:
        raise ValueError(
            f"`seeds` has {index.size:,} seed{'s' if index.size > 1 else ''} on a mesh of "
            f"{p.shape[0]:,} vertices, {entries:,} distances, more than the limit "
            f"MAX_DISTANCE_ENTRIES = {MAX_DISTANCE_ENTRIES:,}; pass fewer seeds or raise "
            "sandbox.deformation.local.MAX_DISTANCE_ENTRIES"
        )
    dist = _distances_from(p, tri, index)
    return dist[0] if single else dist


class LocalPull(NamedTuple):
    """The result of :func:`local_pull`: the moved vertices and how much each followed.

    Attributes
    ----------
    vertices : ndarray, shape (n, 3)
        The moved vertices p' = p + w d.
    weights : ndarray, shape (n,)
        The weights w = a(D(i, s) / r) in [0, 1]: 1 at the seed, 0 from the radius on.
    """

    vertices: np.ndarray
    weights: np.ndarray


def _weights(
    p: np.ndarray,
    faces: npt.ArrayLike,
    seed: int,
    radius: float,
    kernel: str,
    metric: str,
) -> np.ndarray:
    """The weights (n,) of checked vertices ``p``; checks every other argument."""
    tri = _check_faces(faces, p.shape[0])
    index, single = _check_seeds("seed", seed, p.shape[0])
    if not single:
        raise ValueError(f"`seed` must be one vertex index (an integer); got {seed!r}"[:300])
    r = bounded_positive("radius", radius)
    check_choice("kernel", kernel, tuple(ATTENUATIONS))
    check_choice("metric", metric, METRICS)
    if metric == "surface":
        dist = _distances_from(p, tri, index)[0]
    else:
        dist = row_norms(p - p[index[0]])
    return ATTENUATIONS[kernel](dist / r)


def local_weights(
    vertices: npt.ArrayLike,
    faces: npt.ArrayLike,
    seed: int,
    radius: float,
    kernel: str = "smoothstep",
    metric: str = "surface",
) -> np.ndarray:
    """How much each vertex follows the seed: a(D(i, s) / r), shape (n,), 1 at the seed and 0
    from the radius on (the factor of :func:`local_deform`).

    Parameters and errors as for :func:`local_deform` (without the displacement). To have
    the moved vertices as well, call :func:`local_pull`: it finds the distances once for
    both.

    Examples
    --------
    >>> line = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0], [3.0, 0.0, 0.0]]
    >>> local_weights(line, [[0, 1, 2], [1, 2, 3]], 0, radius=2.0, kernel="linear")
    array([1. , 0.5, 0. , 0. ])

    Taught in: chapters/05_deformations.ipynb
    """
    return _weights(check_points("vertices", vertices), faces, seed, radius, kernel, metric)


def local_pull(
    vertices: npt.ArrayLike,
    faces: npt.ArrayLike,
    seed: int,
    displacement: npt.ArrayLike,
    radius: float,
    kernel: str = "smoothstep",
    metric: str = "surface",
) -> LocalPull:
    """:func:`local_deform` and :func:`local_weights` in one call: the moved vertices and the
    weights, from one computation of the distances.

    .. math::

        w_i = a\\!\\left(\\frac{D(i, s)}{r}\\right), \\qquad
        \\mathbf{p}_i' = \\mathbf{p}_i + w_i \\mathbf{d}

    Parameters and errors as for :func:`local_deform`.

    Returns
    -------
    LocalPull
        ``vertices`` (n, 3), the moved vertices, and ``weights`` (n,), the factor each
        vertex moved by (1 at the seed, 0 from the radius on).

    Examples
    --------
    >>> line = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0], [3.0, 0.0, 0.0]]
    >>> pull = local_pull(line, [[0, 1, 2], [1, 2, 3]], 0, [0.0, 1.0, 0.0], radius=2.0,
    ...                   kernel="linear")
    >>> pull.weights
    array([1. , 0.5, 0. , 0. ])
    >>> pull.vertices[:, 1]
    array([1. , 0.5, 0. , 0. ])

    Taught in: chapters/05_deformations.ipynb
    """
    d = check_vec3("displacement", displacement)
    p = check_points("vertices", vertices)
    weights = _weights(p, faces, seed, radius, kernel, metric)  # checks the rest
    return LocalPull(p + weights[:, None] * d, weights)  # a new array; the input is kept


def local_deform(
    vertices: npt.ArrayLike,
    faces: npt.ArrayLike,
    seed: int,
    displacement: npt.ArrayLike,
    radius: float,
    kernel: str = "smoothstep",
    metric: str = "surface",
) -> np.ndarray:
    """Move the seed vertex by ``displacement`` and its neighbours by the attenuated amount.

    .. math::

        \\mathbf{p}_i' = \\mathbf{p}_i + a\\!\\left(\\frac{D(i, s)}{r}\\right) \\mathbf{d}

    with D the distance over the surface (:func:`surface_distances`) or in a straight line,
    and a the kernel (:data:`ATTENUATIONS`). The seed moves by exactly d; vertices at
    distance r or more do not move. The input is not changed. To have the weights as well,
    call :func:`local_pull`.

    Parameters
    ----------
    vertices : array-like, shape (n, 3)
        Vertex positions.
    faces : array-like of int, shape (m, 3)
        Triangles (checked with either metric).
    seed : int
        Index of the vertex the student pulls.
    displacement : array-like, shape (3,)
        The seed's move d.
    radius : float
        Radius r of the region that follows (positive).
    kernel : str, optional
        ``"linear"``, ``"smoothstep"`` (default) or ``"gaussian"``.
    metric : str, optional
        ``"surface"`` (default): along the mesh's edges; ``"euclidean"``: a straight line.

    Returns
    -------
    ndarray, shape (n, 3)
        The moved vertices.

    Raises
    ------
    ValueError
        Bad vertices or faces (see :func:`surface_distances`), a seed out of range, a
        displacement that is not a finite 3-vector, a radius that is not positive, or an
        unknown kernel or metric.

    Examples
    --------
    >>> line = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0], [3.0, 0.0, 0.0]]
    >>> faces = [[0, 1, 2], [1, 2, 3]]
    >>> local_deform(line, faces, 0, [0.0, 1.0, 0.0], radius=2.0, kernel="linear")[:, 1]
    array([1. , 0.5, 0. , 0. ])

    Taught in: chapters/05_deformations.ipynb
    """
    return local_pull(vertices, faces, seed, displacement, radius, kernel, metric).vertices
