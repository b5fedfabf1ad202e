"""Free-form deformation: a lattice of control points round an object, moved to bend it.

A lattice is a parallelepiped with corner ``origin`` X0 and edge vectors S, T, U. A point X
inside it has *local coordinates* (s, t, u) in [0, 1], with
X = X0 + s S + t T + u U, found with the cross products of the edges (§17.3; Sederberg &
Parry 1986):

.. math::

    s = \\frac{(T \\times U) \\cdot (X - X_0)}{(T \\times U) \\cdot S}, \\quad
    t = \\frac{(S \\times U) \\cdot (X - X_0)}{(S \\times U) \\cdot T}, \\quad
    u = \\frac{(S \\times T) \\cdot (X - X_0)}{(S \\times T) \\cdot U}.

The lattice carries (L+1) x (M+1) x (N+1) control points, at first on the regular grid
P_ijk = X0 + (i/L) S + (j/M) T + (k/N) U. Once they are moved, every point inside is carried
to the trivariate Bernstein (Bezier) sum of the moved control points at its original
coordinates,

.. math::

    P(s, t, u) = \\sum_{i=0}^{L} \\binom{L}{i} (1-s)^{L-i} s^i
                 \\sum_{j=0}^{M} \\binom{M}{j} (1-t)^{M-j} t^j
                 \\sum_{k=0}^{N} \\binom{N}{k} (1-u)^{N-k} u^k \\, P_{ijk},

with s paired with i, t with j and u with k. The chapter prints the left side as
P(s, u, t); the sums show the order meant, which is the paper's.

Points outside the lattice are left where they are, as in the paper. Since Bernstein
polynomials sum to one and reproduce linear functions, the undeformed grid gives back every
point, and a grid moved by an affine map moves the points inside by that map. Keeping the
two outer layers of control points on every face in place keeps the deformed object
continuous with its first derivatives where it crosses the lattice's boundary.

:class:`BoundPoints` computes the Bernstein weights of a fixed set of points (the vertices of a
mesh) once, so that moving control points re-evaluates the mesh with one matrix product;
:func:`travelling_bulge` is a deformation tool, a lattice whose middle layers bulge out,
slid along an object.

Conventions: points are rows (n, 3) with components x, y, z (y up); the axes of the lattice
are the rows S, T, U of a (3, 3) array; control points have shape (L+1, M+1, N+1, 3),
indexed [i, j, k] along S, T, U.

References
----------
T. W. Sederberg and S. R. Parry, "Free-form deformation of solid geometric models",
SIGGRAPH 1986, pp. 151-160.

Taught in: chapters/05_deformations.ipynb
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

from ..checks import as_finite_array, check_choice, check_int, preview
from ..vectors import bounded_real, check_points, check_vec3
from . import _lattice

__all__ = [
    "MAX_CONTROL_POINTS",
    "BoundPoints",
    "Lattice",
    "bernstein",
    "travelling_bulge",
]

MAX_CONTROL_POINTS = 100_000
"""Most control points a lattice may have; raise it
(``sandbox.deformation.lattice.MAX_CONTROL_POINTS``) on purpose."""

_FLAT_FRAME = 1e-9
"""Axes whose parallelepiped has a volume below this fraction of |S| |T| |U| do not span 3D."""

_DIRECTIONS = ("s", "t", "u")


def bernstein(degree: int, x: npt.ArrayLike) -> np.ndarray:
    """The Bernstein polynomials of one degree at every value of ``x``.

    .. math::

        B_i^n(x) = \\binom{n}{i} (1-x)^{n-i} x^i, \\qquad i = 0, \\dots, n.

    They are non-negative on [0, 1], sum to one, and reproduce linear functions:
    :math:`\\sum_i (i/n) B_i^n(x) = x`.

    Parameters
    ----------
    degree : int
        n >= 0.
    x : array-like, any shape
        Parameter values (usually in [0, 1]).

    Returns
    -------
    numpy.ndarray, shape ``x.shape + (degree + 1,)``
        ``[..., i]`` holds :math:`B_i^n(x)`.

    Raises
    ------
    ValueError
        If ``degree`` is not an integer >= 0 or ``x`` is not finite.

    Examples
    --------
    >>> bernstein(2, 0.5).tolist()
    [0.25, 0.5, 0.25]

    Taught in: chapters/05_deformations.ipynb
    """
    n = check_int("degree", degree, low=0)
    values = as_finite_array("x", x)[..., None]
    i = np.arange(n + 1)
    coefficients = np.array([math.comb(n, k) for k in range(n + 1)], dtype=float)
    return coefficients * (1.0 - values) ** (n - i) * values**i


def _check_shape(shape: Sequence[int]) -> tuple[int, int, int]:
    try:
        entries = tuple(shape)
    except TypeError:
        entries = ()
    ok = len(entries) == 3 and all(
        isinstance(n, (int, np.integer)) and not isinstance(n, (bool, np.bool_)) and n >= 2
        for n in entries
    )
    if not ok:
        raise ValueError(
            "`shape` must hold three integers >= 2 (control points along S, T and U); "
            f"got {shape!r}"
        )
    count = math.prod(int(n) for n in entries)
    if count > MAX_CONTROL_POINTS:
        raise ValueError(
            f"`shape` {tuple(int(n) for n in entries)} gives {count:,} control points, more "
            f"than the limit {MAX_CONTROL_POINTS:,}; raise "
            "sandbox.deformation.lattice.MAX_CONTROL_POINTS to allow more"
        )
    return int(entries[0]), int(entries[1]), int(entries[2])


def _check_axes(axes: npt.ArrayLike) -> np.ndarray:
    arr = as_finite_array("axes", axes, ndim=2)
    if arr.shape != (3, 3):
        raise ValueError(f"`axes` must have shape (3, 3), edges S, T, U as rows; got {arr.shape}")
    lengths = np.linalg.norm(arr, axis=1)
    volume = abs(float(np.linalg.det(arr)))
    if not volume > _FLAT_FRAME * float(np.prod(lengths)):
        raise ValueError(
            "`axes` must span 3D (the edges S, T, U may not be zero or lie in one plane); "
            f"got rows {preview(arr[0])}; {preview(arr[1])}; {preview(arr[2])} "
            f"(volume {volume:g})"
        )
    return arr


def _in_unit_cube(stu: np.ndarray) -> np.ndarray:
    """Which rows (s, t, u) lie in [0, 1]^3: the points inside the lattice."""
    return np.all((stu >= 0.0) & (stu <= 1.0), axis=1)


class Lattice:
    """A free-form deformation lattice: a parallelepiped frame and its control points.

    Parameters
    ----------
    origin : array-like, shape (3,)
        The corner X0 where (s, t, u) = (0, 0, 0), components x, y, z.
    axes : array-like, shape (3, 3)
        The edge vectors S, T, U as rows; they must span 3D (any lengths, not necessarily
        orthogonal).
    shape : sequence of 3 int
        Control points per direction, (L+1, M+1, N+1), each at least 2 (degree L = 1 is
        trilinear).

    Attributes
    ----------
    origin : ndarray, shape (3,)
    axes : ndarray, shape (3, 3)
    shape : tuple of 3 int
    degrees : tuple of 3 int
        (L, M, N), the Bernstein degrees along S, T, U.
    grid : ndarray, shape (L+1, M+1, N+1, 3)
        The undeformed control points X0 + (i/L) S + (j/M) T + (k/N) U (read-only).
    control_points : ndarray, shape (L+1, M+1, N+1, 3)
        The current control points P_ijk, at first the grid. Reading gives a read-only
        view; assign a whole array to change them (it is checked for shape and finiteness
        and copied): ``cp = lattice.control_points.copy(); cp[1, 2, 1] += (0, 0.3, 0);
        lattice.control_points = cp``.

    Raises
    ------
    ValueError
        If ``origin`` is not a finite 3-vector, ``axes`` is not (3, 3) or does not span 3D,
        or ``shape`` is not three integers >= 2 (or exceeds :data:`MAX_CONTROL_POINTS`).

    References
    ----------
    T. W. Sederberg and S. R. Parry, "Free-form deformation of solid geometric models",
    SIGGRAPH 1986.

    Examples
    --------
    >>> lattice = Lattice([0, 0, 0], np.diag([2.0, 1.0, 1.0]), (3, 2, 2))
    >>> lattice.local_coordinates([[1.0, 0.25, 0.5]]).tolist()
    [[0.5, 0.25, 0.5]]
    >>> cp = lattice.control_points.copy()
    >>> cp[1, :, :, 1] += 0.5  # lift the middle layer
    >>> lattice.control_points = cp
    >>> lattice.deform([[1.0, 0.25, 0.5], [5.0, 0.0, 0.0]]).tolist()
    [[1.0, 0.5, 0.5], [5.0, 0.0, 0.0]]

    Taught in: chapters/05_deformations.ipynb
    """

    def __init__(self, origin: npt.ArrayLike, axes: npt.ArrayLike, shape: Sequence[int]) -> None:
        self.shape = _check_shape(shape)
        self.origin = check_vec3("origin", origin)
        self.axes = _check_axes(axes)
        self.degrees = (self.shape[0] - 1, self.shape[1] - 1, self.shape[2] - 1)
        self.origin.flags.writeable = False
        self.axes.flags.writeable = False
        # the dual frame: column c is the normal of the face pair of one direction, scaled so
        # that its dot product with that direction's edge is 1 (the formulas above)
        S, T, U = self.axes
        normals = np.stack([np.cross(T, U), np.cross(S, U), np.cross(S, T)], axis=1)
        self._dual = normals / np.einsum("ci,ic->c", self.axes, normals)
        steps = [np.linspace(0.0, 1.0, n) for n in self.shape]
        s, t, u = np.meshgrid(*steps, indexing="ij")
        grid = self.origin + s[..., None] * S + t[..., None] * T + u[..., None] * U
        grid.flags.writeable = False
        self.grid = grid
        self._control_points = grid

    @property
    def control_points(self) -> np.ndarray:
        return self._control_points

    @control_points.setter
    def control_points(self, value: npt.ArrayLike) -> None:
        self._control_points = self._checked_control_points(value)

    def _checked_control_points(self, value: npt.ArrayLike) -> np.ndarray:
        want = (*self.shape, 3)
        try:
            got = str(np.shape(value)) if not isinstance(value, (str, bytes)) else repr(value)
        except ValueError:  # ragged nested lists
            got = "a ragged array"
        if got != str(want):
            raise ValueError(f"`control_points` must have shape {want}; got {got}")
        arr = as_finite_array("control_points", value, ndim=4).copy()
        arr.flags.writeable = False
        return arr

    def local_coordinates(self, points: npt.ArrayLike) -> np.ndarray:
        """Local coordinates (s, t, u) of points: X = X0 + s S + t T + u U.

        Parameters
        ----------
        points : array-like, shape (n, 3)
            Points x, y, z.

        Returns
        -------
        numpy.ndarray, shape (n, 3)
            (s, t, u) of each point; a point is inside the lattice when all three lie in
            [0, 1].

        Raises
        ------
        ValueError
            If ``points`` is not a finite (n, 3) array.

        Examples
        --------
        >>> Lattice([1, 0, 0], np.eye(3), (2, 2, 2)).local_coordinates([[1.5, 2, 0]]).tolist()
        [[0.5, 2.0, 0.0]]
        """
        return self._coordinates(check_points("points", points))

    def _coordinates(self, p: np.ndarray) -> np.ndarray:
        """(s, t, u) of checked points (n, 3): their offsets from X0 against the dual frame."""
        return (p - self.origin) @ self._dual

    def inside(self, points: npt.ArrayLike) -> np.ndarray:
        """Whether each point lies in the lattice (closed): a bool array of shape (n,)."""
        return _in_unit_cube(self.local_coordinates(points))

    def deform(self, points: npt.ArrayLike) -> np.ndarray:
        """Move points by the lattice: the Bernstein sum of the control points at (s, t, u).

        Computes P(s, t, u) of the module's formula (s with i, t with j, u with k; the
        chapter prints the left side as P(s, u, t)) for every point inside the lattice, and
        leaves points outside it unchanged.

        Parameters
        ----------
        points : array-like, shape (n, 3)
            Points x, y, z (for example the vertices of a mesh), in their undeformed place.

        Returns
        -------
        numpy.ndarray, shape (n, 3)
            The deformed points (a new array).

        Raises
        ------
        ValueError
            If ``points`` is not a finite (n, 3) array.

        Examples
        --------
        >>> Lattice([0, 0, 0], np.eye(3), (4, 4, 4)).deform([[0.2, 0.3, 0.9]]).round(12).tolist()
        [[0.2, 0.3, 0.9]]
        """
        p = check_points("points", points)
        stu = self._coordinates(p)
        inside = _in_unit_cube(stu)
        s, t, u = stu[inside].T
        L, M, N = self.degrees
        out = p.copy()
        # the formula's three nested sums, innermost (u with k) first
        over_k = np.einsum("nk,ijkc->nijc", bernstein(N, u), self._control_points, optimize=True)
        over_j = np.einsum("nj,nijc->nic", bernstein(M, t), over_k, optimize=True)
        out[inside] = np.einsum("ni,nic->nc", bernstein(L, s), over_j, optimize=True)
        return out

    def bind(self, points: npt.ArrayLike) -> BoundPoints:
        """Precompute the Bernstein weights of ``points`` (see :class:`BoundPoints`)."""
        return BoundPoints(self, points)


class BoundPoints:
    """A fixed set of points bound to a lattice, their Bernstein weights computed once.

    The deformed position of an inside point is linear in the control points,

    .. math::

        X_n = \\sum_{ijk} W_{n,ijk} P_{ijk}, \\qquad
        W_{n,ijk} = B_i^L(s_n) B_j^M(t_n) B_k^N(u_n),

    so with the weights W known, moving control points costs one product of W with the
    flattened control points, however the lattice was edited. The weights depend only on the
    lattice's frame and shape, not on its control points. (The product is evaluated in its
    factored form, the t-u weights first and then the s weights, which reads less memory and
    gives the same numbers to rounding.)

    Parameters
    ----------
    lattice : Lattice
        The lattice; its current control points are used by :meth:`deform` unless others
        are given.
    points : array-like, shape (n, 3)
        The points in their undeformed place (for example a mesh's rest vertices); copied.

    Attributes
    ----------
    lattice : Lattice
    points : ndarray, shape (n, 3)
        The undeformed points (read-only).
    inside : ndarray of bool, shape (n,)
        Which points lie in the lattice; the others never move.
    weights : ndarray, shape (number inside, (L+1)(M+1)(N+1))
        The matrix W of the formula, columns ordered like ``control_points.reshape(-1, 3)``
        (formed on request: it is large).

    Raises
    ------
    ValueError
        If ``lattice`` is not a :class:`Lattice` or ``points`` is not a finite (n, 3) array.

    Examples
    --------
    >>> lattice = Lattice([0, 0, 0], np.eye(3), (2, 2, 2))
    >>> mesh = lattice.bind([[0.5, 0.5, 0.5], [2.0, 0.0, 0.0]])
    >>> mesh.deform(lattice.grid * 2).tolist()
    [[1.0, 1.0, 1.0], [2.0, 0.0, 0.0]]

    Taught in: chapters/05_deformations.ipynb
    """

    def __init__(self, lattice: Lattice, points: npt.ArrayLike) -> None:
        if not isinstance(lattice, Lattice):
            raise ValueError(f"`lattice` must be a Lattice; got {type(lattice).__name__}")
        self.lattice = lattice
        self.points = check_points("points", points).copy()
        self.points.flags.writeable = False
        stu = lattice._coordinates(self.points)
        self.inside = _in_unit_cube(stu)
        self.inside.flags.writeable = False
        self._all_inside = bool(self.inside.all())
        s, t, u = stu[self.inside].T
        L, M, N = lattice.degrees
        self._weights_s = bernstein(L, s)
        self._weights_tu = _lattice.tu_weights(bernstein(M, t), bernstein(N, u))

    @property
    def weights(self) -> np.ndarray:
        n = self._weights_s.shape[0]
        return (self._weights_s[:, :, None] * self._weights_tu[:, None, :]).reshape(n, -1)

    def deform(self, control_points: npt.ArrayLike | None = None) -> np.ndarray:
        """The deformed points for the lattice's control points, or for ``control_points``.

        Parameters
        ----------
        control_points : array-like, shape (L+1, M+1, N+1, 3), optional
            Control points to evaluate instead of the lattice's own (checked like an
            assignment to :attr:`Lattice.control_points`; the lattice is not changed).

        Returns
        -------
        numpy.ndarray, shape (n, 3)
            Equal to ``lattice.deform(points)`` for those control points.

        Raises
        ------
        ValueError
            If ``control_points`` has the wrong shape or is not finite.
        """
        if control_points is None:
            P = self.lattice.control_points
        else:
            P = self.lattice._checked_control_points(control_points)
        moved = _lattice.evaluate(self._weights_s, self._weights_tu, P)
        if self._all_inside:
            return moved
        out = self.points.copy()
        out[self.inside] = moved
        return out


def travelling_bulge(lattice: Lattice, position: float, amount: float, along: str = "u") -> Lattice:
    """A deformation tool: ``lattice`` slid along one of its edges, its middle layers bulged.

    The tool is the lattice's frame moved by ``position`` (a distance in scene units) along
    the unit direction of edge ``along``, with control points on its grid except those of the
    middle layers across that edge (layer indices 2 ... n - 3 of the n layers along it).
    These are pushed away from the tool's centre line (the line through the lattice's
    centre along ``along``) by ``amount`` times their distance from it, measured across the
    two other edges: a middle layer is widened by the factor 1 + amount. An object running
    through the tool along ``along`` gets a round bump (a pinch when ``amount`` < 0) that
    moves when ``position`` does: keying ``position`` in time slides the bump along the
    object (§17.3). The two outer layers at each end stay on the grid, so the object stays
    continuous with its first derivatives where it enters and leaves the tool; the
    lattice's cross-section should enclose the object so that it crosses only the end faces.

    For a point inside the tool at (s, t, u), with along = "u", the displacement is
    ``amount * (B_2 + ... + B_{N-2})(u) * ((s - 1/2) S + (t - 1/2) T)``.

    Parameters
    ----------
    lattice : Lattice
        The tool at its starting place; only its frame and shape are used, not its
        control points. It needs at least 5 layers along ``along``.
    position : float
        Distance from the starting place along the edge ``along`` (scene units).
    amount : float
        Relative widening of the middle layers, greater than -1 (0 gives no bulge).
    along : {"s", "t", "u"}
        The edge (S, T or U) the tool travels along.

    Returns
    -------
    Lattice
        A new lattice, the moved and bulged tool.

    Raises
    ------
    ValueError
        If ``lattice`` is not a Lattice or has fewer than 5 layers along ``along``,
        ``position`` is not a finite number, ``amount`` is not greater than -1, or
        ``along`` is not one of "s", "t", "u".

    Examples
    --------
    >>> tool = Lattice([-1, -1, 0], np.diag([2.0, 2.0, 1.0]), (3, 3, 5))
    >>> moved = travelling_bulge(tool, position=2.0, amount=0.5)
    >>> moved.origin.tolist()
    [-1.0, -1.0, 2.0]
    >>> moved.deform([[0.5, 0.0, 2.5]]).round(12).tolist()  # in the middle section
    [[0.59375, 0.0, 2.5]]

    Taught in: chapters/05_deformations.ipynb
    """
    if not isinstance(lattice, Lattice):
        raise ValueError(f"`lattice` must be a Lattice; got {type(lattice).__name__}")
    axis = _DIRECTIONS.index(check_choice("along", along, _DIRECTIONS))
    layers = lattice.shape[axis]
    if layers < 5:
        raise ValueError(
            f"`lattice` must have at least 5 layers of control points along {along!r} (two "
            f"outer layers at each end stay fixed); got shape {lattice.shape}"
        )
    distance = bounded_real("position", position)
    widening = bounded_real("amount", amount)
    if not widening > -1.0:
        raise ValueError(
            "`amount` must be greater than -1 (-1 collapses the middle layers onto the "
            f"centre line); got {amount}"
        )
    edge = lattice.axes[axis]
    tool = Lattice(
        lattice.origin + distance * edge / np.linalg.norm(edge), lattice.axes, lattice.shape
    )
    # offsets of the grid from the centre line, across the two other edges
    centred = [np.linspace(-0.5, 0.5, n) for n in lattice.shape]
    centred[axis] = np.zeros(layers)
    s, t, u = np.meshgrid(*centred, indexing="ij")
    across = s[..., None] * lattice.axes[0] + t[..., None] * lattice.axes[1]
    across += u[..., None] * lattice.axes[2]
    middle = np.zeros(layers)
    middle[2 : layers - 2] = 1.0
    mask = middle.reshape([-1 if a == axis else 1 for a in range(3)])
    tool.control_points = tool.grid + widening * mask[..., None] * across
    return tool
