"""A free-form deformation lattice keyed in time: its control points are animated parameters.

§17.3 notes that the control points of a lattice can themselves be animated: the lattice is
keyed like any other parameter, and the object inside follows. :class:`KeyedLattice` holds
K poses of one lattice (K arrays of control points) at K key times and interpolates every
coordinate of every control point with a chapter 02 :class:`sandbox.keyframing.Track`
(Catmull-Rom by default), so the in-betweens of the lattice, and through it of the object,
come from the same curves as any keyed value. Since the deformed object is linear in the
control points, interpolating the control points and then deforming is the same as
deforming at the keys and interpolating the object's vertices with the same weights; the
lattice is just far fewer numbers to key.

:func:`squash_lean_pose` makes the poses of the chapter's example: a volume-keeping squash or
stretch along one edge of the lattice, about the middle of its bottom face (chapter 01's
squash and stretch done by a lattice), and a lean that bends the lattice sideways, more
towards its top.

Conventions: control points have shape (L+1, M+1, N+1, 3), indexed [i, j, k] along the
lattice's edges S, T, U; times in seconds, strictly increasing.

Taught in: chapters/05_deformations.ipynb
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from ..checks import as_finite_array, check_choice
from ..keyframing import Track
from ..vectors import bounded_real
from .lattice import BoundPoints, Lattice

__all__ = ["KeyedLattice", "squash_lean_pose"]

_EDGES = ("s", "t", "u")


class KeyedLattice:
    """A lattice whose control points are keyed in time.

    Parameters
    ----------
    lattice : Lattice
        The frame and shape; its own control points are not used.
    times : array-like, shape (K,)
        Key times (s), strictly increasing, K >= 2.
    poses : array-like, shape (K, L+1, M+1, N+1, 3)
        The control points at each key.
    interpolation : {"step", "linear", "catmull-rom", "tcb"}
        How the control points move between keys (as for :class:`sandbox.keyframing.Track`).

    Attributes
    ----------
    lattice : Lattice
    times : ndarray, shape (K,)
    poses : ndarray, shape (K, L+1, M+1, N+1, 3)
        Read-only.
    track : Track
        The track of the flattened control points, values of shape (K, 3 (L+1)(M+1)(N+1)).

    Raises
    ------
    ValueError
        If ``lattice`` is not a Lattice, a pose has the wrong shape or is not finite (naming
        ``poses[k]``), fewer than two keys are given, or the times are not increasing.

    Examples
    --------
    >>> lattice = Lattice([0, 0, 0], np.eye(3), (2, 2, 2))
    >>> keyed = KeyedLattice(lattice, [0.0, 1.0], [lattice.grid, 2 * lattice.grid],
    ...                      interpolation="linear")
    >>> keyed.deform([[0.5, 0.5, 0.5]], [0.0, 0.5, 1.0])[:, 0].tolist()
    [[0.5, 0.5, 0.5], [0.75, 0.75, 0.75], [1.0, 1.0, 1.0]]

    Taught in: chapters/05_deformations.ipynb
    """

    def __init__(
        self,
        lattice: Lattice,
        times: npt.ArrayLike,
        poses: npt.ArrayLike,
        interpolation: str = "catmull-rom",
    ) -> None:
        if not isinstance(lattice, Lattice):
            raise ValueError(f"`lattice` must be a Lattice; got {type(lattice).__name__}")
        self.lattice = lattice
        checker = Lattice(lattice.origin, lattice.axes, lattice.shape)
        if isinstance(poses, np.ndarray):
            given = list(poses) if poses.ndim == 5 else [poses]
        else:
            given = list(poses)  # type: ignore[arg-type]  # a sequence of arrays
        if len(given) < 2:
            raise ValueError(f"`poses` must hold at least two keyed poses; got {len(given)}")
        checked = []
        for k, pose in enumerate(given):
            try:
                checker.control_points = pose
            except ValueError as error:
                raise ValueError(f"`poses[{k}]`: {error}") from None
            checked.append(checker.control_points)
        stacked = np.stack(checked)
        stacked.flags.writeable = False
        self.poses = stacked
        self.track = Track(
            times, stacked.reshape(len(checked), -1), interpolation=interpolation, ends="zero"
        )
        self.times = self.track.key_times

    @property
    def duration(self) -> float:
        """Time from the first key to the last (s)."""
        return float(self.times[-1] - self.times[0])

    def control_points_at(self, t: npt.ArrayLike) -> np.ndarray:
        """The interpolated control points at times ``t``: shape (L+1, M+1, N+1, 3) for a
        scalar time, (F, L+1, M+1, N+1, 3) for F times (held at the first and last pose
        outside the keys)."""
        times = as_finite_array("t", t)
        values = np.asarray(self.track(times), dtype=float)
        return values.reshape(*times.shape, *self.lattice.shape, 3)

    def deform(self, points: npt.ArrayLike | BoundPoints, t: npt.ArrayLike) -> np.ndarray:
        """The points deformed at every time of ``t``.

        Parameters
        ----------
        points : array-like, shape (n, 3), or BoundPoints
            Undeformed points, or points already bound to a lattice with this frame and shape
            (their weights are reused).
        t : array-like, shape (F,) or scalar

        Returns
        -------
        numpy.ndarray, shape (F, n, 3) (or (n, 3) for a scalar time)
        """
        if isinstance(points, BoundPoints):
            bound = points
            same = (
                bound.lattice.shape == self.lattice.shape
                and np.array_equal(bound.lattice.origin, self.lattice.origin)
                and np.array_equal(bound.lattice.axes, self.lattice.axes)
            )
            if not same:
                raise ValueError(
                    "`points` must be bound to a lattice with this frame and shape "
                    f"{self.lattice.shape}; got one of shape {bound.lattice.shape} or another frame"
                )
        else:
            bound = self.lattice.bind(points)
        frames = self.control_points_at(t)
        if frames.ndim == 4:
            return bound.deform(frames)
        return np.stack([bound.deform(cp) for cp in frames])


def squash_lean_pose(
    lattice: Lattice, squash: float = 0.0, lean: float = 0.0, along: str = "t", toward: str = "s"
) -> np.ndarray:
    """Control points of ``lattice`` squashed (or stretched) along one edge and leant sideways.

    Squash: every grid point moves towards the middle of the face where that edge starts
    (the bottom, for ``along="t"`` on a y-up lattice) by the factor h = 1 - ``squash`` along
    the edge, and away from the edge's centre line by 1 / sqrt(h) across it, so the lattice's
    volume, and the volume of an object inside, is kept (h (1/sqrt(h))^2 = 1); a negative
    ``squash`` stretches. Lean: the layer at parameter v along the edge moves by
    ``lean`` v^2 times the edge ``toward``, which bends the lattice (not an affine map, so
    the object bends too).

    Parameters
    ----------
    lattice : Lattice
    squash : float
        Relative shortening along ``along``, in (-1, 0.9]: 0.3 squashes to 70 %, -0.3
        stretches to 130 %.
    lean : float
        Sideways shift of the top layer, in units of the edge ``toward`` (finite).
    along, toward : {"s", "t", "u"}
        The squashed edge and the edge the lattice leans along (different).

    Returns
    -------
    numpy.ndarray, shape (L+1, M+1, N+1, 3)

    Raises
    ------
    ValueError
        If ``squash`` is out of range, ``lean`` is not finite, or the edges are not two
        different names of "s", "t", "u".

    Examples
    --------
    >>> lattice = Lattice([-1, 0, -1], np.diag([2.0, 2.0, 2.0]), (2, 2, 2))
    >>> squash_lean_pose(lattice, squash=0.75)[1, 1, 1].tolist()  # top corner
    [2.0, 0.5, 2.0]

    Taught in: chapters/05_deformations.ipynb
    """
    if not isinstance(lattice, Lattice):
        raise ValueError(f"`lattice` must be a Lattice; got {type(lattice).__name__}")
    axis = _EDGES.index(check_choice("along", along, _EDGES))
    side = _EDGES.index(check_choice("toward", toward, _EDGES))
    if side == axis:
        raise ValueError(f"`toward` must differ from `along`; both are {along!r}")
    amount = bounded_real("squash", squash)
    if not -1.0 < amount <= 0.9:
        raise ValueError(f"`squash` must be in (-1, 0.9] (1 flattens the lattice); got {squash}")
    shift = bounded_real("lean", lean)
    h = 1.0 - amount
    edge = lattice.axes[axis]
    base = lattice.origin + 0.5 * lattice.axes.sum(axis=0) - 0.5 * edge  # the start face's middle
    offset = lattice.grid - base
    unit = edge / np.linalg.norm(edge)
    along_part = (offset @ unit)[..., None] * unit
    across_part = offset - along_part
    v = np.linspace(0.0, 1.0, lattice.shape[axis]).reshape(
        [-1 if a == axis else 1 for a in range(3)]
    )
    lean_part = shift * (v**2)[..., None] * lattice.axes[side]
    return base + h * along_part + across_part / np.sqrt(h) + lean_part
