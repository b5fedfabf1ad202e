"""The heat equation u_t = α ∇²u on a 1D or 2D grid: explicit FTCS against implicit Euler.

§17.5's finite-difference approach on a partial differential equation (its figure 17.23): the
grid holds u at cells spaced Δx apart; a time step replaces u_t by a forward difference and
u_xx by the central second difference (u[i-1] - 2u[i] + u[i+1]) / Δx².

* FTCS (forward time, central space) is explicit: the new value is a sum of known ones,
  stable only while r = αΔt/Δx² <= 1/2 (in 2D, r_x + r_y <= 1/2), see :func:`ftcs_limit`.
* Backward (implicit) Euler takes the second difference at the new time: every new value
  depends on its new neighbours, so each step solves a linear system, tridiagonal in 1D
  (``scipy.linalg.solve_banded``) and sparse in 2D (``scipy.sparse``, factorised once). It
  is stable for every Δt.

Initial and boundary conditions: ``u0`` gives the initial values, and its edge cells are
Dirichlet boundary values held fixed; both schemes need them to close the equations of the
cells next to the edge (:func:`heat_stencil` lists the cells a new value depends on).

Conventions: arrays (nx,) in 1D and (ny, nx) in 2D (rows along y); ``spacing`` Δx, or
(Δy, Δx) in 2D; seconds.

Taught in: chapters/10_physics.ipynb
"""

from __future__ import annotations

import warnings
from typing import NamedTuple

import numpy as np
import numpy.typing as npt
import scipy.sparse as sp
from scipy.linalg import solve_banded
from scipy.sparse.linalg import SuperLU, splu

from ..checks import as_finite_array, check_choice, check_int, check_positive
from ..principles import StabilityWarning
from ..stepping import Progress, check_progress, run_recorded
from .integrators import UnstableStepError

__all__ = [
    "HEAT_METHODS",
    "MAX_HEAT_CELLS",
    "MAX_HEAT_VALUES",
    "HeatGrid",
    "HeatStencil",
    "ftcs_limit",
    "heat_stencil",
    "sine_mode_factor",
]

MAX_HEAT_CELLS = 4_000_000
"""Most cells a :class:`HeatGrid` may have (a 2D implicit grid also stores a sparse LU
factor several times that size); raise it (``sandbox.physics.heat.MAX_HEAT_CELLS = ...``)
on purpose."""

MAX_HEAT_VALUES = 50_000_000
"""Most numbers (frames x cells) :meth:`HeatGrid.run` records; raise it
(``sandbox.physics.heat.MAX_HEAT_VALUES = ...``) on purpose."""

HEAT_METHODS = ("ftcs", "implicit")
"""The schemes :class:`HeatGrid` knows: explicit FTCS and implicit (backward) Euler."""


class HeatStencil(NamedTuple):
    """Cells a new value u[n+1, i] depends on, as rows (time offset, space offset(s)).

    ``unknown``: cells at the new time solved together (the new cell itself included);
    ``known``: cells at the current time.
    """

    known: np.ndarray
    unknown: np.ndarray


def heat_stencil(method: str, ndim: int = 1) -> HeatStencil:
    """The stencil of ``method``: which cells enter the equation for u at (n+1, i).

    Parameters
    ----------
    method : {"ftcs", "implicit"}
    ndim : {1, 2}

    Returns
    -------
    HeatStencil
        ``known`` and ``unknown`` int arrays of shape (k, 1 + ndim): a time offset (0 now,
        1 next) then a space offset per axis (in 2D (dy, dx)).

    Examples
    --------
    >>> heat_stencil("ftcs").known.tolist()
    [[0, -1], [0, 0], [0, 1]]
    >>> heat_stencil("implicit").unknown.tolist()
    [[1, -1], [1, 0], [1, 1]]

    Taught in: chapters/10_physics.ipynb
    """
    check_choice("method", method, HEAT_METHODS)
    dims = check_int("ndim", ndim, low=1, high=2)
    centre = np.zeros((1, dims), dtype=int)
    neighbours = np.concatenate(
        [
            sign * np.eye(dims, dtype=int)[axis : axis + 1]
            for axis in range(dims)
            for sign in (-1, 1)
        ]
    )
    cross = np.concatenate(
        [neighbours[: len(neighbours) // 2], centre, neighbours[len(neighbours) // 2 :]]
    )
    if method == "ftcs":
        known, unknown = np.c_[np.zeros(len(cross), int), cross], np.c_[[1], centre]
    else:
        known, unknown = np.c_[[0], centre], np.c_[np.ones(len(cross), int), cross]
    return HeatStencil(known=known, unknown=unknown)


def _spacing(spacing: npt.ArrayLike, ndim: int) -> np.ndarray:
    """Per-axis spacing (ndim,), positive; a scalar is shared by every axis."""
    h = as_finite_array("spacing", spacing, ndim=(0, 1))
    h = np.full(ndim, float(h)) if h.ndim == 0 else h
    if h.shape != (ndim,) or not (h > 0).all():
        raise ValueError(f"`spacing` must be one positive step or {ndim} of them; got {h}")
    return h


def ftcs_limit(alpha: float, spacing: npt.ArrayLike, ndim: int = 1) -> float:
    """Largest Δt at which FTCS is stable.

    .. math:: \\Delta t \\le \\frac{1}{2 \\alpha \\sum_k 1 / \\Delta x_k^2}
              \\quad (\\Delta x^2 / 2\\alpha \\text{ in 1D: } r \\le 1/2)

    Parameters
    ----------
    alpha : float
        Diffusivity α > 0 (m²/s).
    spacing : float or array-like, shape (ndim,)
        Δx (1D) or (Δy, Δx) (2D).
    ndim : {1, 2}

    Returns
    -------
    float
        Δt limit in seconds.

    Examples
    --------
    >>> ftcs_limit(1.0, 0.1)
    0.005
    >>> ftcs_limit(1.0, 0.1, ndim=2)
    0.0025

    Taught in: chapters/10_physics.ipynb
    """
    a = check_positive("alpha", alpha)
    h = _spacing(spacing, check_int("ndim", ndim, low=1, high=2))
    return float(round(0.5 / (a * np.sum(1.0 / h**2)), 15))


def sine_mode_factor(method: str, r: float, intervals: int) -> float:
    """Per-step factor of the lowest sine mode u_i = sin(π i / N) under ``method``.

    The mode is an eigenvector of the second difference with eigenvalue
    -μ/Δx², μ = 4 sin²(π / 2N); so one step multiplies it by 1 - rμ (FTCS) or 1/(1 + rμ)
    (implicit). The continuous equation multiplies it by e^{-απ²Δt/L²} instead.

    Parameters
    ----------
    method : {"ftcs", "implicit"}
    r : float
        αΔt/Δx² > 0.
    intervals : int
        N, the number of intervals (cells - 1), N >= 2.

    Returns
    -------
    float

    Examples
    --------
    >>> round(sine_mode_factor("implicit", 0.5, 2), 12)  # mu = 2
    0.5

    Taught in: chapters/10_physics.ipynb
    """
    check_choice("method", method, HEAT_METHODS)
    ratio = check_positive("r", r)
    n = check_int("intervals", intervals, low=2)
    mu = 4 * np.sin(np.pi / (2 * n)) ** 2
    return float(1 - ratio * mu if method == "ftcs" else 1 / (1 + ratio * mu))


class HeatGrid:
    """A grid stepping u_t = α ∇²u with Dirichlet edges, by FTCS or implicit Euler.

    Set-up builds the implicit system once (the banded matrix in 1D, a sparse LU factor in
    2D); :meth:`step` and :meth:`run` then reuse it.

    .. math::

        \\text{FTCS: } u^{n+1}_i = u^n_i + r (u^n_{i-1} - 2u^n_i + u^n_{i+1}), \\qquad
        \\text{implicit: } -r u^{n+1}_{i-1} + (1 + 2r) u^{n+1}_i - r u^{n+1}_{i+1} = u^n_i

    with r = αΔt/Δx² (summed over the axes in 2D).

    Parameters
    ----------
    shape : tuple of int
        (nx,) or (ny, nx), at least 3 cells along each axis (two edges and one inside).
    alpha : float
        Diffusivity α > 0.
    spacing : float or array-like
        Δx, or (Δy, Δx) in 2D.
    dt : float
        Time step Δt > 0.
    method : {"ftcs", "implicit"}

    Raises
    ------
    ValueError
        A grid too small for the stencil or above :data:`MAX_HEAT_CELLS`, α, Δx or Δt
        <= 0, an unknown method.

    Warns
    -----
    StabilityWarning
        FTCS with Δt above :func:`ftcs_limit` (the run will grow without bound).

    Examples
    --------
    >>> grid = HeatGrid((5,), alpha=1.0, spacing=0.25, dt=0.1, method="implicit")
    >>> grid.step([0.0, 0.0, 1.0, 0.0, 0.0]).round(4).tolist()
    [0.0, 0.1278, 0.3355, 0.1278, 0.0]

    Taught in: chapters/10_physics.ipynb
    """

    def __init__(
        self,
        shape: tuple[int, ...],
        alpha: float,
        spacing: npt.ArrayLike,
        dt: float,
        method: str = "implicit",
    ):
        dims = tuple(shape) if isinstance(shape, (tuple, list)) else (shape,)
        if len(dims) not in (1, 2):
            raise ValueError(f"`shape` must be (nx,) or (ny, nx); got {shape!r}")
        sizes = tuple(check_int("shape", n, low=3) for n in dims)
        cells = int(np.prod(sizes))
        if cells > MAX_HEAT_CELLS:
            raise ValueError(
                f"a grid of {cells:,} cells exceeds MAX_HEAT_CELLS = {MAX_HEAT_CELLS:,}; raise "
                "sandbox.physics.heat.MAX_HEAT_CELLS on purpose"
            )
        self.shape = sizes
        self.alpha = check_positive("alpha", alpha)
        self.spacing = _spacing(spacing, len(sizes))
        self.dt = check_positive("dt", dt)
        self.method = check_choice("method", method, HEAT_METHODS)
        self.r = self.alpha * self.dt / self.spacing**2
        """r = αΔt/Δx² per axis, shape (ndim,)."""
        self.limit = ftcs_limit(self.alpha, self.spacing, len(sizes))
        """The FTCS limit on Δt (every Δt is stable for the implicit scheme)."""
        if self.method == "ftcs" and self.dt > self.limit:
            warnings.warn(
                f"`dt` = {self.dt:g} s is above the FTCS limit {self.limit:.4g} s "
                f"(r = {float(self.r.sum()):.3g} > 1/2): the run will grow without bound",
                StabilityWarning,
                stacklevel=2,
            )
        self._band: np.ndarray | None = None
        self._lu: SuperLU | None = None
        if self.method == "implicit" and len(sizes) == 1:
            self._band = self._banded_system()
        elif self.method == "implicit":
            self._lu = self._sparse_system()

    def _banded_system(self) -> np.ndarray:
        """The interior matrix I - Δt α ∇²_h of a 1D grid in banded form, shape (3, nx - 2)."""
        m, r = self.shape[0] - 2, float(self.r[0])
        band = np.empty((3, m))
        band[0], band[1], band[2] = -r, 1 + 2 * r, -r
        band[0, 0] = band[2, -1] = 0.0
        return band

    def _sparse_system(self) -> SuperLU:
        """The interior matrix I - Δt α ∇²_h of a 2D grid, sparse and LU-factorised."""
        inner = [n - 2 for n in self.shape]
        ops = [sp.diags([-1.0, 2.0, -1.0], [-1, 0, 1], shape=(m, m)) for m in inner]
        eyes = [sp.identity(m) for m in inner]
        matrix = (
            sp.identity(inner[0] * inner[1])
            + self.r[0] * sp.kron(ops[0], eyes[1])
            + (self.r[1] * sp.kron(eyes[0], ops[1]))
        )
        return splu(sp.csc_matrix(matrix))

    def _add_edge_terms(self, rhs: np.ndarray, u: np.ndarray) -> None:
        """Add r times the boundary neighbours of the cells next to the edges to ``rhs``:
        the known values that close the implicit equations."""
        for axis in range(u.ndim):
            for side in (0, -1):
                edge: list[slice | int] = [slice(1, -1)] * u.ndim
                row: list[slice | int] = [slice(None)] * u.ndim
                edge[axis] = row[axis] = side
                rhs[tuple(row)] += float(self.r[axis]) * u[tuple(edge)]

    def _neighbour_sum(self, u: np.ndarray) -> np.ndarray:
        """Sum over the axes k of r_k (u[i - e_k] + u[i + e_k]), on the interior cells."""
        inside = (slice(1, -1),) * u.ndim
        total = np.zeros(tuple(n - 2 for n in u.shape))
        for axis in range(u.ndim):
            lo, hi = list(inside), list(inside)
            lo[axis], hi[axis] = slice(None, -2), slice(2, None)
            total += float(self.r[axis]) * (u[tuple(lo)] + u[tuple(hi)])
        return total

    def step(self, u: npt.ArrayLike) -> np.ndarray:
        """The grid one Δt later; the edge cells are kept (``u`` is not changed).

        Parameters
        ----------
        u : array-like, shape ``self.shape``
            Current values, edges included.

        Returns
        -------
        ndarray, shape ``self.shape``
        """
        cur = as_finite_array("u", u)
        if cur.shape != self.shape:
            raise ValueError(f"`u` must have shape {self.shape}; got {cur.shape}")
        return self._advance(cur)

    def _advance(self, u: np.ndarray) -> np.ndarray:
        """One step of a checked grid."""
        inside = (slice(1, -1),) * u.ndim
        new = u.copy()
        if self.method == "ftcs":
            new[inside] = u[inside] * (1 - 2 * self.r.sum()) + self._neighbour_sum(u)
            return new
        rhs = u[inside].copy()
        self._add_edge_terms(rhs, u)
        if self._band is not None:
            new[inside] = solve_banded((1, 1), self._band, rhs, check_finite=False)
        elif self._lu is not None:
            new[inside] = self._lu.solve(rhs.ravel()).reshape(rhs.shape)
        return new

    def run(
        self,
        u0: npt.ArrayLike,
        steps: int,
        record_every: int = 1,
        progress: Progress | None = None,
    ) -> np.ndarray:
        """Step ``steps`` times from ``u0``, recording every ``record_every``-th grid.

        Parameters
        ----------
        u0 : array-like, shape ``self.shape``
            Initial values; its edges are the Dirichlet boundary values.
        steps : int
            Number of steps >= 0.
        record_every : int
            Record after every this many steps (>= 1).
        progress : callable, optional
            ``progress(done, total)`` after each step.

        Returns
        -------
        ndarray, shape (steps // record_every + 1, *self.shape)
            Frame k is the grid at time k * record_every * Δt.

        Raises
        ------
        ValueError
            A bad ``u0`` (wrong shape, NaN), ``steps`` or ``record_every``, or more than
            :data:`MAX_HEAT_VALUES` recorded numbers.
        UnstableStepError
            The grid became non-finite (FTCS above its limit, run long enough).

        Examples
        --------
        >>> grid = HeatGrid((3,), alpha=1.0, spacing=1.0, dt=0.25, method="ftcs")
        >>> grid.run([0.0, 1.0, 0.0], steps=2)[:, 1].tolist()
        [1.0, 0.5, 0.25]
        """
        u = as_finite_array("u0", u0)
        if u.shape != self.shape:
            raise ValueError(f"`u0` must have shape {self.shape}; got {u.shape}")
        n = check_int("steps", steps, low=0)
        every = check_int("record_every", record_every, low=1)
        frames = n // every + 1
        if frames * u.size > MAX_HEAT_VALUES:
            raise ValueError(
                f"{frames:,} frames x {u.size:,} cells exceeds MAX_HEAT_VALUES = "
                f"{MAX_HEAT_VALUES:,}; raise record_every or sandbox.physics.heat.MAX_HEAT_VALUES"
            )
        out = np.empty((frames, *self.shape))
        k = 0

        def advance(dt: float) -> None:
            nonlocal u, k
            with np.errstate(all="ignore"):
                u = self._advance(u)
            k += 1
            if not np.isfinite(u).all():
                raise UnstableStepError(
                    f"unstable run: the grid became non-finite at step {k} (t = {k * dt:g}) "
                    f"with dt = {dt:g} (the FTCS limit is dt <= {self.limit:.4g})",
                    k,
                    k * dt,
                    dt,
                    self.limit,
                )

        def record(frame: int) -> None:
            out[frame] = u

        run_recorded(advance, record, n, self.dt, every, check_progress(progress))
        return out
