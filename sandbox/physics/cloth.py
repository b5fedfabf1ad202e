"""A mass-spring cloth: particles joined by springs, stepped explicitly or implicitly (§17.5).

Cloth is a prime use of physics-based animation (§17.5, Figure 17.22). Here it is a
rows x cols grid of point masses m joined by three kinds of springs: *structural* springs
to the 4 grid neighbours, *shear* springs along the diagonals of each square, and *bend*
springs to the neighbours two away, each kind with its own stiffness. A spring of rest
length L between particles i and j pulls i with

.. math::

    \\mathbf f_i = k (l - L)\\, \\hat{\\mathbf d}, \\quad \\mathbf d = \\mathbf x_j - \\mathbf x_i,
    \\quad l = |\\mathbf d|, \\quad \\hat{\\mathbf d} = \\mathbf d / l,

and j with -f_i; every particle also feels gravity m g and an air damping -c v. Pinned
particles stay where they are. Colliders (chapter 15's ground plane and sphere) push a
particle that ends a step inside them out to the nearest surface point and remove its
inward velocity (times the collider's restitution, 0 for cloth) and scale its sliding
velocity by (1 - friction).

Two steps of size h:

* **semi-implicit (symplectic) Euler**: v += h f(x, v) / m, then x += h v. Cheap (all
  springs at once, vectorised), but stable only while h stays below about 2 / ω_max, where
  ω_max is the highest spring frequency (:attr:`Cloth.max_stable_dt` is a safe bound);
  stiff springs force tiny steps.
* **implicit**: one Newton step of backward Euler linearised at the current state (Baraff &
  Witkin 1998),

  .. math::

      \\left(M - h^2 \\frac{\\partial f}{\\partial x} - h \\frac{\\partial f}{\\partial v}\\right)
      \\Delta v = h \\left(f + h \\frac{\\partial f}{\\partial x} v\\right),

  then v += Δv and x += h v. The matrix is assembled as a sparse matrix of 3 x 3 blocks
  and solved by conjugate gradients; it stays bounded at steps far beyond the explicit
  limit. A compressed spring's Jacobian drops its transverse term (Choi & Ko 2002), so
  the matrix is symmetric positive definite; pinned particles have identity rows and
  columns and Δv = 0.

Instability is caught, never handed on: a step that leaves a non-finite state, or whose
energy rises far above what the cloth had before its first step (a conservative system
with damping can only lose energy), raises :class:`ClothInstabilityError` naming the step and
suggesting a smaller step or the implicit method.

Conventions: right-handed, y up, seconds, SI units (m, kg, N/m, N s/m); particle (r, c)
has index r * cols + c; row 0 is the "top" edge. Resource guards: :data:`MAX_CLOTH_PARTICLES`
particles, :data:`MAX_RUN_STEPS` steps and :data:`MAX_CLIP_BYTES` of clip per run.

References
----------
Baraff, D. & Witkin, A. (1998). Large steps in cloth simulation. Proceedings of SIGGRAPH
98, 43-54.
Choi, K.-J. & Ko, H.-S. (2002). Stable but responsive cloth. ACM Transactions on Graphics
21(3), 604-611.
Provot, X. (1995). Deformation constraints in a mass-spring model to describe rigid cloth
behavior. Graphics Interface 95, 147-154.

Taught in: chapters/10_physics.ipynb
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
import scipy.sparse as sp
from scipy.sparse.linalg import LinearOperator, cg

from ..checks import check_choice, check_int
from ..particles.colliders import PlaneCollider, SphereCollider
from ..stepping import run_recorded
from ..vectors import bounded_array, bounded_positive, check_points, check_vec3
from .colliders import CollisionTests, check_colliders, collision_tests
from .integrators import UnstableStepError

__all__ = [
    "CLOTH_METHODS",
    "CORNERS",
    "MAX_CLIP_BYTES",
    "MAX_CLOTH_PARTICLES",
    "MAX_RUN_STEPS",
    "Cloth",
    "ClothClip",
    "ClothInstabilityError",
]

MAX_CLOTH_PARTICLES = 262_144
"""Most particles a cloth may have (512 x 512); raise it
(``sandbox.physics.cloth.MAX_CLOTH_PARTICLES = ...``) on purpose."""
MAX_CLIP_BYTES = 1 << 30
"""Largest clip (positions of every frame, 24 bytes per particle and frame) one
:meth:`Cloth.run` records; raise it (``sandbox.physics.cloth.MAX_CLIP_BYTES = ...``) on
purpose."""
MAX_RUN_STEPS = 1_000_000
"""Most steps one :meth:`Cloth.run` takes; raise it (``sandbox.physics.cloth.MAX_RUN_STEPS =
...``) on purpose."""

CLOTH_METHODS = ("semi-implicit", "implicit")
"""The step methods of :meth:`Cloth.step`."""
CORNERS = ("top_left", "top_right", "bottom_left", "bottom_right")
"""Corner names accepted as pins: (0, 0), (0, cols - 1), (rows - 1, 0), (rows - 1, cols - 1)."""

#: Lengths are divided by no less than this (m): a zero-length spring (d = 0) stays finite.
_TINY = 1e-200
#: The contact normal given to a particle at the very centre of a sphere.
_UP = np.array([0.0, 1.0, 0.0])
#: Energy above the start by this many times the reference scale counts as a blow-up.
_BLOW_UP = 10.0


class ClothInstabilityError(UnstableStepError):
    """A cloth step blew up (a non-finite state or a runaway energy): the integrators' error,
    so that one ``except UnstableStepError`` catches both; ``limit`` is the safe step of
    semi-implicit Euler (None for the implicit step)."""


@dataclass(frozen=True, eq=False)
class ClothClip:
    """A recorded cloth run, ready to draw: positions per frame, the triangles, the energy.

    Attributes
    ----------
    t : ndarray, shape (frames,)
        Frame times (s).
    positions : ndarray, shape (frames, rows * cols, 3)
        Particle positions per frame.
    faces : ndarray of int, shape (2 (rows - 1)(cols - 1), 3)
        Triangles (particle indices, counter-clockwise seen from +y for a flat cloth).
    energy : ndarray, shape (frames,)
        :meth:`Cloth.energy` per frame (J).
    """

    t: np.ndarray
    positions: np.ndarray
    faces: np.ndarray
    energy: np.ndarray


def _grid_springs(rows: int, cols: int) -> dict[str, np.ndarray]:
    """Index pairs (S, 2) of the structural, shear and bend springs of a rows x cols grid."""
    index = np.arange(rows * cols).reshape(rows, cols)

    def pairs(a: np.ndarray, b: np.ndarray) -> np.ndarray:
        return np.c_[a.ravel(), b.ravel()]

    return {
        "structural": np.r_[pairs(index[:, :-1], index[:, 1:]), pairs(index[:-1], index[1:])],
        "shear": np.r_[
            pairs(index[:-1, :-1], index[1:, 1:]), pairs(index[:-1, 1:], index[1:, :-1])
        ],
        "bend": np.r_[pairs(index[:, :-2], index[:, 2:]), pairs(index[:-2], index[2:])],
    }


def _grid_faces(rows: int, cols: int) -> np.ndarray:
    index = np.arange(rows * cols).reshape(rows, cols)
    a, b = index[:-1, :-1].ravel(), index[:-1, 1:].ravel()
    c, d = index[1:, :-1].ravel(), index[1:, 1:].ravel()
    return np.r_[np.c_[a, c, b], np.c_[b, c, d]].astype(np.int64)


class Cloth:
    """A rows x cols mass-spring cloth with gravity, damping, pins and colliders.

    Parameters
    ----------
    shape : (int, int)
        (rows, cols), each >= 2, at most :data:`MAX_CLOTH_PARTICLES` particles in all.
    spacing : float
        Rest distance between grid neighbours (m), > 0.
    stiffness : float or (float, float, float)
        Spring constants (N/m), >= 0: one for all, or (structural, shear, bend).
    damping : float
        Air damping c >= 0 (N s/m): each particle feels -c v.
    mass : float
        Mass of each particle (kg), > 0.
    pins : sequence of int or str
        Particles held still: flat indices r * cols + c in [0, rows * cols) or names from
        :data:`CORNERS`.
    colliders : sequence of PlaneCollider or SphereCollider
        Solids the cloth may not enter (from :mod:`sandbox.particles`).
    gravity : array-like, shape (3,)
        Acceleration of gravity (m/s²), y up.
    origin : array-like, shape (3,)
        Position of particle 0 (the top-left corner).
    plane : {"xz", "xy"}
        Rest layout: "xz" lies flat (columns along +x, rows along +z); "xy" hangs
        (columns along +x, rows down along -y).
    cg_rtol : float
        Relative residual |A Δv - b| / |b| at which the implicit step's conjugate gradients
        stop, > 0 (they also stop below a 1e-14 part of the cloth's force scale, which is
        rounding: a cloth at rest has b = 0).

    Attributes
    ----------
    positions, velocities : ndarray, shape (rows * cols, 3)
        The state, updated in place by :meth:`step`.
    t : float
        Time (s) since the start.
    springs : ndarray of int, shape (S, 2)
        Spring end points (i, j); ``rest_lengths`` and ``spring_stiffness`` (S,) go with them.
    faces : ndarray of int, shape (F, 3)
        Triangles for drawing.

    Examples
    --------
    >>> cloth = Cloth((3, 3), 0.1, stiffness=100.0, mass=0.01, pins=["top_left"])
    >>> cloth.springs.shape, cloth.step(1e-3).t
    ((26, 2), 0.001)

    Taught in: chapters/10_physics.ipynb
    """

    def __init__(
        self,
        shape: tuple[int, int],
        spacing: float = 0.1,
        stiffness: float | Sequence[float] = (500.0, 100.0, 20.0),
        damping: float = 0.01,
        mass: float = 0.01,
        pins: Sequence[int | str] = (),
        colliders: Sequence[PlaneCollider | SphereCollider] = (),
        gravity: npt.ArrayLike = (0.0, -9.81, 0.0),
        origin: npt.ArrayLike = (0.0, 0.0, 0.0),
        plane: str = "xz",
        cg_rtol: float = 1e-6,
    ) -> None:
        rows, cols = self._check_shape(shape)
        self.shape = (rows, cols)
        self.spacing = bounded_positive("spacing", spacing)
        self.damping = bounded_positive("damping", damping, strict=False)
        self.mass = bounded_positive("mass", mass)
        self.gravity = check_vec3("gravity", gravity)
        self.cg_rtol = bounded_positive("cg_rtol", cg_rtol)
        origin_ = check_vec3("origin", origin)
        check_choice("plane", plane, ("xz", "xy"))
        kinds = _grid_springs(rows, cols)
        k = self._check_stiffness(stiffness)
        n = rows * cols
        self.n = n
        self.springs = np.concatenate(list(kinds.values()))
        self.spring_stiffness = np.concatenate(
            [np.full(len(v), k[i]) for i, v in enumerate(kinds.values())]
        )
        self.pinned = self._check_pins(pins, rows, cols)
        self.colliders = check_colliders(colliders)
        r, c = np.divmod(np.arange(n), cols)
        step = self.spacing
        if plane == "xz":
            offsets = np.c_[c * step, np.zeros(n), r * step]
        else:
            offsets = np.c_[c * step, -r * step, np.zeros(n)]
        self.positions = origin_ + offsets
        self.velocities = np.zeros((n, 3))
        self.t = 0.0
        self.steps = 0
        i, j = self.springs.T
        self.rest_lengths = np.linalg.norm(self.positions[j] - self.positions[i], axis=1)
        self.faces = _grid_faces(rows, cols)
        self.free = np.ones(n, bool)
        self.free[self.pinned] = False
        self._k_rest = self.spring_stiffness * self.rest_lengths
        # a typical force on one particle (N): its weight plus a spring stretched by its length
        self._force_scale = self.mass * float(np.linalg.norm(self.gravity)) + float(
            self._k_rest.max()
        )
        self._setup_blocks()
        self._last_dv = np.zeros(3 * n)
        self._energy_scale = self._reference_energy()
        self._start_energy = self.energy()

    # ------------------------------------------------------------------ checks
    @staticmethod
    def _check_shape(shape: object) -> tuple[int, int]:
        if isinstance(shape, (str, bytes)) or not isinstance(shape, Sequence) or len(shape) != 2:
            raise ValueError(f"`shape` must be (rows, cols); got {shape!r}")
        rows = check_int("shape", shape[0], low=2)
        cols = check_int("shape", shape[1], low=2)
        if rows * cols > MAX_CLOTH_PARTICLES:
            raise ValueError(
                f"`shape` = {rows} x {cols} is {rows * cols:,} particles, above the limit "
                f"MAX_CLOTH_PARTICLES = {MAX_CLOTH_PARTICLES:,} (raise "
                "sandbox.physics.cloth.MAX_CLOTH_PARTICLES on purpose)"
            )
        return rows, cols

    @staticmethod
    def _check_stiffness(stiffness: npt.ArrayLike) -> np.ndarray:
        arr = bounded_array("stiffness", stiffness, ndim=(0, 1))
        if arr.ndim == 0:
            arr = np.full(3, float(arr))
        if arr.shape != (3,):
            raise ValueError(
                "`stiffness` must be one number or three (structural, shear, bend); "
                f"got {arr.size} values"
            )
        if (arr < 0).any():
            raise ValueError(f"`stiffness` must be non-negative; got {arr.tolist()}")
        return arr

    @staticmethod
    def _check_pins(pins: object, rows: int, cols: int) -> np.ndarray:
        if isinstance(pins, (str, bytes)) or not isinstance(pins, Sequence):
            raise ValueError(f"`pins` must be a sequence of indices or corner names; got {pins!r}")
        corners = dict(zip(CORNERS, (0, cols - 1, (rows - 1) * cols, rows * cols - 1), strict=True))
        out = []
        for pin in pins:
            if isinstance(pin, str):
                if pin not in corners:
                    raise ValueError(
                        f"`pins` names must be one of {', '.join(CORNERS)}; got {pin!r}"
                    )
                out.append(corners[pin])
            else:
                if isinstance(pin, (bool, np.bool_)) or not isinstance(pin, (int, np.integer)):
                    raise ValueError(f"`pins` must hold integers or corner names; got {pin!r}")
                if not 0 <= pin < rows * cols:
                    raise ValueError(
                        f"`pins` must lie in [0, {rows * cols}) for a {rows} x {cols} cloth; "
                        f"got {pin}"
                    )
                out.append(int(pin))
        return np.unique(np.asarray(out, np.int64))

    # ------------------------------------------------------------------ forces
    def _spring_geometry(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Spring vectors d = x_j - x_i (S, 3) and lengths l (S,)."""
        d = np.asarray(self._difference @ x)
        return d, np.sqrt(np.einsum("ij,ij->i", d, d))

    def _gather(self, per_spring: np.ndarray) -> np.ndarray:
        """Sum per-spring vectors (S, 3) into particle i with + and particle j with -: (n, 3)."""
        return np.asarray(self._scatter @ per_spring)

    def _spring_terms(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
        """d (S, 3), l (S,), the spring forces (n, 3) and energy, in one pass over the springs."""
        d, length = self._spring_geometry(x)
        stretch = length - self.rest_lengths
        tension = self.spring_stiffness * stretch
        # k (l - L) / l = k - k L / l; a spring of zero length has d = 0 and pulls nothing
        per_length = self.spring_stiffness - self._k_rest / np.maximum(length, _TINY)
        forces = self._gather(per_length[:, None] * d)
        return d, length, forces, 0.5 * float(tension @ stretch)

    def spring_forces(self, positions: npt.ArrayLike | None = None) -> np.ndarray:
        """Sum of the spring forces on each particle (N), all springs at once.

        .. math:: \\mathbf f_i = \\sum_{(i,j)} k (l - L) \\hat{\\mathbf d}, \\quad
            \\mathbf f_j = -\\mathbf f_i

        The per-spring forces are summed into their end points by a sparse incidence
        matrix (+1 at i, -1 at j), so no Python loop runs over springs or particles.

        Parameters
        ----------
        positions : array-like, shape (rows * cols, 3), optional
            Where to evaluate (default: the current positions).

        Returns
        -------
        ndarray, shape (rows * cols, 3)
            Minus the gradient of :meth:`spring_energy`.
        """
        return self._spring_terms(self._positions(positions))[2]

    def spring_energy(self, positions: npt.ArrayLike | None = None) -> float:
        """Elastic energy Σ ½ k (l - L)² of all springs (J)."""
        return self._spring_terms(self._positions(positions))[3]

    def _other_energy(self) -> float:
        """Kinetic energy ½ m Σ|v|² plus the gravity potential -m Σ g · x (J)."""
        v = self.velocities
        kinetic = 0.5 * self.mass * float(np.einsum("ij,ij->", v, v))
        return kinetic - self.mass * float(np.sum(self.positions @ self.gravity))

    def energy(self) -> float:
        """Total energy (J): kinetic ½ m|v|², springs ½ k (l - L)², gravity -m g · x."""
        return self._other_energy() + self.spring_energy()

    def forces(self) -> np.ndarray:
        """All forces on each particle (N): springs, gravity m g, damping -c v; (n, 3)."""
        return self._external(self.spring_forces())

    def _external(self, spring_forces: np.ndarray) -> np.ndarray:
        return spring_forces + self.mass * self.gravity - self.damping * self.velocities

    def _positions(self, positions: npt.ArrayLike | None) -> np.ndarray:
        if positions is None:
            return self.positions
        return check_points("positions", positions, self.n)

    # ------------------------------------------------------------------ Jacobian
    def _setup_blocks(self) -> None:
        """Incidence matrices of the springs and the block sparsity of the implicit matrix.

        ``_difference`` (S, n) takes positions to spring vectors x_j - x_i; ``_scatter``
        (n, S), minus its transpose, adds a spring's force to i and takes it from j;
        ``_ends`` (n, S) sums a spring's value into both ends. The implicit matrix has n
        diagonal 3 x 3 blocks, then blocks (i, j) and (j, i) per spring; ``_slots`` says
        where each lands in the sorted block storage.
        """
        i, j = self.springs.T
        n, s = self.n, len(self.springs)
        rows = np.r_[np.arange(s), np.arange(s)]
        self._difference = sp.csr_matrix(
            (np.r_[-np.ones(s), np.ones(s)], (rows, np.r_[i, j])), shape=(s, n)
        )
        self._scatter = (-self._difference.T).tocsr()
        self._ends = abs(self._difference.T).tocsr()
        block_rows = np.r_[np.arange(n), i, j]
        block_cols = np.r_[np.arange(n), j, i]
        order = np.lexsort((block_cols, block_rows))
        self._slots = np.empty_like(order)
        self._slots[order] = np.arange(order.size)
        self._block_indices = block_cols[order]
        self._block_indptr = np.searchsorted(block_rows[order], np.arange(n + 1))
        both = self.free[i] & self.free[j]
        self._off_mask = both.astype(float)[:, None, None]

    def _spring_blocks(self, d: np.ndarray, length: np.ndarray, definite: bool) -> np.ndarray:
        """K_s = k [d̂ d̂ᵀ + α (I - d̂ d̂ᵀ)], α = 1 - L / l (clamped at 0 when ``definite``)."""
        unit = d / np.where(length > 0, length, 1.0)[:, None]
        alpha = 1.0 - self.rest_lengths / np.where(length > 0, length, np.inf)
        if definite:
            alpha = np.maximum(alpha, 0.0)
        k = self.spring_stiffness
        blocks = (k * (1.0 - alpha))[:, None, None] * (unit[:, :, None] * unit[:, None, :])
        diagonal = np.arange(3)
        blocks[:, diagonal, diagonal] += (k * alpha)[:, None]
        return blocks

    def _bsr(self, diagonal: np.ndarray, off: np.ndarray) -> sp.bsr_matrix:
        """Block matrix: ``diagonal`` (n, 3, 3); ``off`` (S, 3, 3) at (i, j), (j, i)."""
        n, s = self.n, len(self.springs)
        data = np.empty((n + 2 * s, 3, 3))
        data[self._slots[:n]] = diagonal
        data[self._slots[n : n + s]] = off
        data[self._slots[n + s :]] = off
        size = 3 * n
        return sp.bsr_matrix(
            (data, self._block_indices, self._block_indptr), shape=(size, size), blocksize=(3, 3)
        )

    def _diagonal_sum(self, blocks: np.ndarray) -> np.ndarray:
        """Σ of the spring blocks meeting at each particle: (n, 3, 3)."""
        return np.asarray(self._ends @ blocks.reshape(-1, 9)).reshape(self.n, 3, 3)

    def force_jacobian(
        self, positions: npt.ArrayLike | None = None, definite: bool = True
    ) -> sp.bsr_matrix:
        """∂f/∂x of the spring forces, a sparse (3n, 3n) matrix of 3 x 3 blocks.

        A spring contributes :math:`K_s = k [\\hat d \\hat d^T + (1 - L/l)(I - \\hat d
        \\hat d^T)]` to blocks (i, j) and (j, i) and -K_s to (i, i) and (j, j). With
        ``definite`` (the implicit step's choice) a compressed spring (l < L) keeps only
        k d̂ d̂ᵀ, so -∂f/∂x is positive semi-definite; ``definite=False`` gives the exact
        derivative. Gravity has none; damping enters as ∂f/∂v = -c I.

        Parameters
        ----------
        positions : array-like, shape (rows * cols, 3), optional
            Where to evaluate (default: the current positions).
        definite : bool
            Clamp the transverse term of compressed springs.

        Returns
        -------
        scipy.sparse.bsr_matrix, shape (3n, 3n)
            Row 3 i + a, column 3 j + b: ∂f_{i,a}/∂x_{j,b}; symmetric.
        """
        blocks = self._spring_blocks(*self._spring_geometry(self._positions(positions)), definite)
        return self._bsr(-self._diagonal_sum(blocks), blocks)

    def implicit_system(self, dt: float) -> tuple[sp.bsr_matrix, np.ndarray]:
        """The linear system A Δv = b of one implicit step (Baraff & Witkin 1998).

        .. math::

            A = M - h^2 \\frac{\\partial f}{\\partial x} - h \\frac{\\partial f}{\\partial v},
            \\quad b = h \\left(f + h \\frac{\\partial f}{\\partial x} v\\right),

        with M = m I, ∂f/∂v = -c I and the definite Jacobian of :meth:`force_jacobian`, so
        A is symmetric positive definite. Pinned particles get identity rows and columns and
        b = 0 (their Δv is 0).

        Parameters
        ----------
        dt : float
            Step h (s), > 0.

        Returns
        -------
        A : scipy.sparse.bsr_matrix, shape (3n, 3n)
        b : ndarray, shape (3n,)
            Components of particle i at 3 i, 3 i + 1, 3 i + 2.
        """
        h = bounded_positive("dt", dt)
        d, length, forces, _ = self._spring_terms(self.positions)
        return self._implicit_system(h, d, length, self._external(forces))

    def _implicit_system(
        self, h: float, d: np.ndarray, length: np.ndarray, forces: np.ndarray
    ) -> tuple[sp.bsr_matrix, np.ndarray]:
        """A and b from the spring vectors, lengths and total forces of the current state."""
        v = self.velocities
        blocks = self._spring_blocks(d, length, True)
        diag = (h * h) * self._diagonal_sum(blocks)
        diag += (self.mass + h * self.damping) * np.eye(3)
        diag[self.pinned] = np.eye(3)
        off = (-h * h) * blocks * self._off_mask
        A = self._bsr(diag, off)
        jv = self._gather(np.einsum("sab,sb->sa", blocks, self._difference @ v))
        b = h * (forces + h * jv)
        b[self.pinned] = 0.0
        return A, b.ravel()

    # ------------------------------------------------------------------ stepping
    @property
    def max_stable_dt(self) -> float:
        """A safe step for semi-implicit Euler: 2 / ω with ω² the Gershgorin bound 2 max Σk / m.

        The largest eigenvalue of -∂f/∂x at rest is at most twice the largest sum of the
        spring constants meeting at one particle, so steps below this bound keep every
        undamped mode stable; the true limit is a little larger.
        """
        i, j = self.springs.T
        total = np.bincount(i, self.spring_stiffness, self.n) + np.bincount(
            j, self.spring_stiffness, self.n
        )
        top = float(total.max())
        return float("inf") if top == 0 else 2.0 / np.sqrt(2.0 * top / self.mass)

    def step(self, dt: float, method: str = "semi-implicit") -> Cloth:
        """Advance the cloth by one step of ``dt`` seconds, in place; return the cloth.

        The state the step starts from is checked first (its energy against the start's),
        and the new state is kept only if it is finite.

        Parameters
        ----------
        dt : float
            Step h (s), > 0.
        method : {"semi-implicit", "implicit"}
            Symplectic Euler, or one linearised backward Euler step solved by conjugate
            gradients (see the module notes).

        Raises
        ------
        ValueError
            dt <= 0, an unknown method.
        ClothInstabilityError
            The previous step left an energy far above the start's, or this one a
            non-finite state (which is not kept).
        """
        h = bounded_positive("dt", dt)
        check_choice("method", method, CLOTH_METHODS)
        with np.errstate(over="ignore", invalid="ignore"):
            d, length, spring_forces, spring_energy = self._spring_terms(self.positions)
            self._check_energy(spring_energy + self._other_energy(), h, method)
            forces = self._external(spring_forces)
            if method == "semi-implicit":
                v = forces * (h / self.mass)
            else:
                v = self._solve(h, d, length, forces)
            v += self.velocities
            v[self.pinned] = 0.0
            x = v * h
            x += self.positions
            self._collide(x, v)
            total = float(np.sum(x)) + float(np.sum(v))  # NaN or inf if any is
        if not np.isfinite(total):
            self._fail(self.steps + 1, h, method, "its state would no longer be finite")
        self.positions[...] = x
        self.velocities[...] = v
        self.t += h
        self.steps += 1
        return self

    def _solve(self, h: float, d: np.ndarray, length: np.ndarray, forces: np.ndarray) -> np.ndarray:
        """Δv of one implicit step: conjugate gradients, Jacobi-preconditioned, warm-started."""
        A, b = self._implicit_system(h, d, length, forces)
        if not np.isfinite(b).all():
            return np.full((self.n, 3), np.nan)
        inverse = 1.0 / A.diagonal()
        jacobi = LinearOperator(A.shape, matvec=lambda r: inverse * r.ravel(), dtype=float)
        # a residual below a 1e-14 part of the cloth's force scale is rounding (a cloth at rest)
        floor = 1e-14 * h * self._force_scale * np.sqrt(b.size)
        dv, info = cg(
            A, b, x0=self._last_dv, rtol=self.cg_rtol, atol=floor, M=jacobi, maxiter=self.n
        )
        if info > 0:
            warnings.warn(
                f"conjugate gradients did not reach cg_rtol = {self.cg_rtol:g} in {info} "
                f"iterations at step {self.steps + 1}; the step is approximate",
                RuntimeWarning,
                stacklevel=3,
            )
        self._last_dv = np.asarray(dv)
        return self._last_dv.reshape(self.n, 3)

    def _collide(self, x: np.ndarray, v: np.ndarray) -> None:
        """Push free particles of x found inside a collider out; remove their inward velocity
        (x and v are changed in place)."""
        # a particle pushed out of one collider may land in another: a few passes
        for _ in range(3 if len(self.colliders) > 1 else 1):
            moved = False
            for collider in self.colliders:
                if isinstance(collider, PlaneCollider):
                    depth = (x - collider.point) @ collider.normal
                else:
                    radial = x - collider.center
                    depth = np.sqrt(np.einsum("ij,ij->i", radial, radial)) - collider.radius
                inside = np.flatnonzero((depth < 0) & self.free)
                if inside.size == 0:
                    continue
                moved = True
                if isinstance(collider, PlaneCollider):
                    normal = np.broadcast_to(collider.normal, (inside.size, 3))
                    x[inside] -= depth[inside, None] * normal
                else:
                    out = radial[inside]
                    length = (depth[inside] + collider.radius)[:, None]
                    normal = np.where(length > 0, out / np.where(length > 0, length, 1.0), _UP)
                    x[inside] = collider.center + collider.radius * normal
                vn = np.einsum("ij,ij->i", v[inside], normal)
                tangent = v[inside] - vn[:, None] * normal
                vn = np.where(vn < 0, -collider.restitution * vn, vn)
                v[inside] = (1.0 - collider.friction) * tangent + vn[:, None] * normal
            if not moved:
                break

    def _reference_energy(self) -> float:
        """An energy scale: every spring doubled in length, plus gravity across the cloth."""
        springs = 0.5 * float(np.sum(self.spring_stiffness * self.rest_lengths**2))
        size = self.spacing * max(self.shape)
        falls = self.n * self.mass * float(np.linalg.norm(self.gravity)) * size
        return springs + falls + 1e-12

    def _check_energy(self, energy: float, h: float, method: str) -> None:
        """Raise if ``energy`` (of the state after step ``self.steps``) ran away.

        The reference is the energy before the first step, so a state set by hand after
        construction (a push, a moved particle) counts as the start.
        """
        if self.steps == 0:
            self._start_energy = energy
        rise = energy - self._start_energy
        if np.isfinite(energy) and rise <= _BLOW_UP * self._energy_scale:
            return
        self._fail(
            self.steps,
            h,
            method,
            f"its energy rose by {rise:.3g} J from {self._start_energy:.3g} J",
        )

    def _fail(self, step: int, h: float, method: str, reason: str) -> None:
        hint = (
            f"take a smaller dt (semi-implicit Euler is safe below about "
            f"{self.max_stable_dt:.3g} s) or method='implicit'"
            if method == "semi-implicit"
            else "take a smaller dt"
        )
        raise ClothInstabilityError(
            f"the cloth blew up at step {step} (dt = {h:g}, method {method!r}): {reason}; {hint}",
            step=step,
            t=self.t + (h if step > self.steps else 0.0),  # the time the failed step reached
            dt=h,
            limit=self.max_stable_dt if method == "semi-implicit" else None,
        )

    def run(
        self,
        duration: float,
        dt: float,
        method: str = "semi-implicit",
        frames: int | None = None,
    ) -> ClothClip:
        """Step the cloth for ``duration`` seconds and record a clip at evenly spaced frames.

        The frames are ``record_every`` steps apart, with ``record_every`` the whole number
        of steps nearest to duration / (frames - 1) / dt, so the run covers
        (frames - 1) x record_every steps (``clip.t`` holds the times reached).

        Parameters
        ----------
        duration : float
            Seconds to simulate, > 0.
        dt : float
            Step (s), > 0.
        method : {"semi-implicit", "implicit"}
        frames : int, optional
            Frames to record, >= 2, including the start (default: every step).

        Returns
        -------
        ClothClip

        Raises
        ------
        ValueError
            Bad arguments, more than :data:`MAX_RUN_STEPS` steps or a clip above
            :data:`MAX_CLIP_BYTES`.
        ClothInstabilityError
            As :meth:`step`.
        """
        length = bounded_positive("duration", duration)
        h = bounded_positive("dt", dt)
        check_choice("method", method, CLOTH_METHODS)
        steps = max(1, round(length / h))
        if frames is None:
            every, count = 1, steps + 1
        else:
            count = check_int("frames", frames, low=2, high=MAX_RUN_STEPS + 1)
            every = max(1, round(length / (count - 1) / h))
        total = every * (count - 1)
        check_int(
            "duration / dt",
            total,
            high=MAX_RUN_STEPS,
            hint=" (raise sandbox.physics.cloth.MAX_RUN_STEPS on purpose)",
        )
        if count * self.n * 24 > MAX_CLIP_BYTES:
            raise ValueError(
                f"`frames` = {count:,} frames of {self.n:,} particles make a clip of "
                f"{count * self.n * 24:,} bytes, above MAX_CLIP_BYTES = {MAX_CLIP_BYTES:,} "
                "(record fewer frames, or raise sandbox.physics.cloth.MAX_CLIP_BYTES on purpose)"
            )
        positions = np.empty((count, self.n, 3))
        energy = np.empty(count)
        times = np.empty(count)

        def record(k: int) -> None:
            positions[k] = self.positions
            with np.errstate(over="ignore", invalid="ignore"):
                energy[k] = self.energy()
            self._check_energy(energy[k], h, method)
            times[k] = self.t

        run_recorded(lambda step: self.step(step, method), record, total, h, every)
        return ClothClip(times, positions, self.faces.copy(), energy)

    def collision_tests(self, radius: float | None = None) -> CollisionTests:
        """Count one collision pass over the current positions, naively and with a grid.

        Parameters
        ----------
        radius : float, optional
            Contact distance (default: half the spacing).

        Returns
        -------
        CollisionTests
            See :func:`sandbox.physics.collision_tests`.
        """
        r = 0.5 * self.spacing if radius is None else radius
        return collision_tests(self.positions, r, self.colliders)
