"""Motion clips: a skeleton's root travel and every joint's local rotation, frame by frame.

Captured motion arrives as samples, not keys: at every frame (one each ``frame_time``
seconds) the root joint's world position and the rotation of every joint relative to its
parent (§17.4.2). A :class:`MotionClip` holds exactly that, in the form the rest of this
package works on (BVH files, retargeting, transitions), and computes the world positions of
the joints by forward kinematics over all frames at once: a joint's world frame is its
parent's frame, moved by the joint's rest offset and turned by its local rotation,

.. math::

    R^w_j = R^w_{p(j)} q_j, \\qquad x^w_j = x^w_{p(j)} + R^w_{p(j)} \\mathbf{o}_j,

with the root at its own position and rotation. A clip can be made from chapter 06 poses
(:meth:`MotionClip.from_poses`) and gives back a chapter 06 :class:`~sandbox.kinematics.Skeleton`
of ball joints for drawing and IK (:meth:`MotionClip.skeleton`).

Conventions: y up, the file's or the skeleton's length unit; quaternions [s, x, y, z]
(scalar first, Hamilton product), rotations active on column vectors; joints listed with
every parent before its children (as in a BVH file); times t_f = f * frame_time.

Taught in: chapters/09_motion_capture.ipynb
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

from ..checks import as_finite_array, check_positive
from ..kinematics import Skeleton
from ..rotations import (
    euler_from_quat,
    matrix_from_quat,
    quat_conjugate,
    quat_from_matrix,
    quat_multiply,
    unwrap_euler,
)

__all__ = ["MAX_CLIP_FRAMES", "MotionClip"]

MAX_CLIP_FRAMES = 1_000_000
"""Most frames a clip may hold; raise it (``sandbox.mocap.clip.MAX_CLIP_FRAMES``) on purpose."""


def _check_tree(names: Sequence[str], parents: npt.ArrayLike) -> tuple[tuple[str, ...], np.ndarray]:
    labels = tuple(names)
    if not labels or not all(isinstance(n, str) and n for n in labels):
        raise ValueError(f"`names` must be non-empty strings; got {list(labels)[:5]!r}")
    if len(set(labels)) != len(labels):
        seen = [n for n in labels if labels.count(n) > 1]
        raise ValueError(f"`names` must be unique; {sorted(set(seen))[:5]} repeat")
    tree = np.asarray(parents)
    if tree.shape != (len(labels),) or not np.issubdtype(tree.dtype, np.integer):
        got = repr(parents)[:200]
        raise ValueError(
            f"`parents` must be {len(labels)} integer indices (-1 for the root); got {got}"
        )
    tree = tree.astype(int)
    roots = np.flatnonzero(tree < 0)
    if roots.tolist() != [0]:
        raise ValueError(
            f"`parents` must have exactly one root, the first joint (-1 at index 0); "
            f"got roots at {roots.tolist()}"
        )
    later = np.flatnonzero(tree >= np.arange(len(labels)))
    if later.size:
        j = int(later[0])
        raise ValueError(
            f"`parents` must list every parent before its children; joint {j} "
            f"({labels[j]!r}) has parent {int(tree[j])}"
        )
    return labels, tree


class MotionClip:
    """A sampled motion of one skeleton: root positions and local joint rotations per frame.

    Parameters
    ----------
    names : sequence of str
        Joint names, every parent before its children, the root first.
    parents : array-like of int, shape (J,)
        Parent index of each joint, -1 for the root.
    offsets : array-like, shape (J, 3)
        Each joint's rest offset in its parent's frame (the root's is not used: its place is
        ``root_positions``).
    root_positions : array-like, shape (F, 3)
        World position of the root at each frame.
    rotations : array-like, shape (F, J, 4)
        Rotation of each joint relative to its parent's frame (the root's: relative to the
        world) at each frame, unit quaternions [s, x, y, z] (normalised here).
    frame_time : float
        Seconds between two frames.

    Attributes
    ----------
    names : tuple of str
    parents : ndarray of int, shape (J,)
    offsets, root_positions, rotations : ndarray
        As given (read-only).
    frame_time : float
    n_frames, n_joints : int

    Raises
    ------
    ValueError
        Names empty or repeated, a parent after its child or not exactly one root, shapes
        that disagree (naming the array and the shapes), NaN or infinity, a zero
        quaternion, a frame time <= 0, more than :data:`MAX_CLIP_FRAMES` frames.

    Examples
    --------
    >>> clip = MotionClip(["hip", "knee"], [-1, 0], [[0, 0, 0], [0, -0.5, 0]],
    ...                   root_positions=[[0, 1, 0]], rotations=[[[1, 0, 0, 0]] * 2],
    ...                   frame_time=1 / 30)
    >>> clip.world_positions().tolist()
    [[[0.0, 1.0, 0.0], [0.0, 0.5, 0.0]]]

    Taught in: chapters/09_motion_capture.ipynb
    """

    def __init__(
        self,
        names: Sequence[str],
        parents: npt.ArrayLike,
        offsets: npt.ArrayLike,
        root_positions: npt.ArrayLike,
        rotations: npt.ArrayLike,
        frame_time: float,
    ) -> None:
        self.names, self.parents = _check_tree(names, parents)
        J = len(self.names)
        self.offsets = as_finite_array("offsets", offsets)
        if self.offsets.shape != (J, 3):
            raise ValueError(f"`offsets` must have shape ({J}, 3); got {self.offsets.shape}")
        self.root_positions = as_finite_array("root_positions", root_positions)
        if self.root_positions.ndim != 2 or self.root_positions.shape[1] != 3:
            raise ValueError(
                f"`root_positions` must have shape (F, 3); got {self.root_positions.shape}"
            )
        F = self.root_positions.shape[0]
        if not 1 <= F <= MAX_CLIP_FRAMES:
            raise ValueError(
                f"a clip must have 1 to MAX_CLIP_FRAMES = {MAX_CLIP_FRAMES:,} frames; got {F:,}"
            )
        q = as_finite_array("rotations", rotations)
        if q.shape != (F, J, 4):
            raise ValueError(f"`rotations` must have shape ({F}, {J}, 4); got {q.shape}")
        norms = np.linalg.norm(q, axis=-1)
        if not (norms > 1e-12).all():
            f, j = np.argwhere(norms <= 1e-12)[0]
            raise ValueError(f"`rotations[{f}, {j}]` is a zero quaternion")
        self.rotations = q / norms[..., None]
        self.frame_time = float(check_positive("frame_time", frame_time))
        for arr in (self.parents, self.offsets, self.root_positions, self.rotations):
            arr.flags.writeable = False

    # -- sizes and times ---------------------------------------------------------------------
    @property
    def n_frames(self) -> int:
        return int(self.root_positions.shape[0])

    @property
    def n_joints(self) -> int:
        return len(self.names)

    @property
    def times(self) -> np.ndarray:
        """Time of every frame (s), shape (F,)."""
        return np.arange(self.n_frames) * self.frame_time

    @property
    def duration(self) -> float:
        """Time from the first frame to the last (s)."""
        return (self.n_frames - 1) * self.frame_time

    def index(self, name: str) -> int:
        """Index of the joint ``name`` (a clear error naming the joints if there is none)."""
        try:
            return self.names.index(name)
        except ValueError:
            raise ValueError(
                f"no joint {name!r} in this clip; its joints: {', '.join(self.names[:12])}"
                + (" ..." if self.n_joints > 12 else "")
            ) from None

    # -- forward kinematics ------------------------------------------------------------------
    def world_rotations(self) -> np.ndarray:
        """World orientation of every joint at every frame, shape (F, J, 4) (s >= 0)."""
        return quat_from_matrix(self._world()[0])

    def world_positions(self) -> np.ndarray:
        """World position of every joint at every frame, shape (F, J, 3)."""
        return self._world()[1]

    def _world(self) -> tuple[np.ndarray, np.ndarray]:
        """World rotation matrices (F, J, 3, 3) and positions (F, J, 3): the local rotations
        turned into matrices once, then one batched matrix product per joint (cheaper than
        quaternion products, each of which checks its operands)."""
        F, J = self.n_frames, self.n_joints
        # joint-major (J, F, ...) so that every joint's frames are one contiguous block
        local = np.ascontiguousarray(matrix_from_quat(self.rotations).transpose(1, 0, 2, 3))
        Rw = np.empty((J, F, 3, 3))
        xw = np.empty((J, F, 3))
        Rw[0] = local[0]
        xw[0] = self.root_positions
        for j in range(1, J):  # parents come first
            p = self.parents[j]
            np.add(xw[p], Rw[p] @ self.offsets[j], out=xw[j])
            np.matmul(Rw[p], local[j], out=Rw[j])
        return Rw.transpose(1, 0, 2, 3), xw.transpose(1, 0, 2)

    # -- new clips from this one ------------------------------------------------------------
    def frames(self, start: int = 0, stop: int | None = None, step: int = 1) -> MotionClip:
        """The frames ``start:stop:step`` as a new clip (frame time times ``step``)."""
        picked = slice(start, stop, step)
        roots = self.root_positions[picked]
        if roots.shape[0] == 0:
            raise ValueError(
                f"frames {start}:{stop}:{step} select no frame of a clip of {self.n_frames}"
            )
        return MotionClip(
            self.names,
            self.parents,
            self.offsets,
            roots,
            self.rotations[picked],
            self.frame_time * abs(step),
        )

    def with_motion(self, root_positions: npt.ArrayLike, rotations: npt.ArrayLike) -> MotionClip:
        """The same skeleton and frame time with other root positions and rotations."""
        return MotionClip(
            self.names, self.parents, self.offsets, root_positions, rotations, self.frame_time
        )

    def skeleton(self) -> Skeleton:
        """The clip's skeleton as a chapter 06 :class:`~sandbox.kinematics.Skeleton` of ball
        joints at rest (identity rotations), the root at its first-frame position."""
        offsets = np.array(self.offsets, dtype=float)
        offsets[0] = self.root_positions[0]
        parents = [None if p < 0 else int(p) for p in self.parents]
        return Skeleton(list(self.names), parents, offsets, joint_types="ball")

    # -- from chapter 06 ---------------------------------------------------------------------
    @classmethod
    def from_poses(
        cls,
        skeleton: Skeleton,
        poses: npt.ArrayLike,
        frame_time: float,
        root_positions: npt.ArrayLike | None = None,
    ) -> MotionClip:
        """A clip of chapter 06 poses: each joint's local rotation is the skeleton's rest
        rotation times the turn of its parameters (:meth:`Skeleton.local_rotations`).

        Parameters
        ----------
        skeleton : Skeleton
            Its joints must list every parent before its children.
        poses : array-like, shape (F, n_dof)
        frame_time : float
        root_positions : array-like, shape (F, 3), optional
            The root's travel; default the skeleton's root offset at every frame.
        """
        if not isinstance(skeleton, Skeleton):
            raise ValueError(f"`skeleton` must be a Skeleton; got {type(skeleton).__name__}")
        theta = skeleton.check_pose(poses)
        if theta.ndim != 2:
            raise ValueError(f"`poses` must have shape (F, {skeleton.n_dof}); got {theta.shape}")
        F = theta.shape[0]
        if root_positions is None:
            roots = np.broadcast_to(skeleton.offsets[skeleton.root], (F, 3))
        else:
            roots = as_finite_array("root_positions", root_positions)
        q = quat_from_matrix(skeleton.local_rotations(theta, checked=True))
        return cls(skeleton.names, skeleton.parents, skeleton.offsets, roots, q, frame_time)

    def to_poses(
        self, skeleton: Skeleton, swing_tol: float = 1e-6
    ) -> tuple[np.ndarray, np.ndarray]:
        """Chapter 06 poses of this clip: the inverse of :meth:`from_poses`.

        Each joint's turn is its local rotation relative to the skeleton's rest rotation,
        :math:`t_j = \\text{rest}_j^{-1} q_j`. A ball joint's three parameters are the
        intrinsic XYZ Euler angles of that turn (:func:`sandbox.rotations.euler_from_quat`),
        made continuous over the frames (:func:`sandbox.rotations.unwrap_euler`). A revolute
        joint's parameter is the signed angle of the turn's twist about its axis
        :math:`\\mathbf{a}`, :math:`2\\,\\mathrm{atan2}(\\mathbf{v}\\cdot\\mathbf{a}, s)` for
        :math:`t = (s, \\mathbf{v})`, also unwrapped; the rest of the turn (its swing off the
        axis, which a hinge cannot make) is dropped, with a warning giving its largest angle
        when that exceeds ``swing_tol``. A fixed joint has no parameter.

        Parameters
        ----------
        skeleton : Skeleton
            A chapter 06 skeleton with the same joint names and the same tree (each joint
            with the same parent); its order may differ from the clip's.
        swing_tol : float
            Largest swing (radians) a revolute joint may drop without a warning.

        Returns
        -------
        poses : ndarray, shape (F, skeleton.n_dof)
            Radians; not clamped to the skeleton's limits.
        root_positions : ndarray, shape (F, 3)
            The clip's root travel (a copy).

        Warns
        -----
        UserWarning
            A revolute joint whose turns leave its axis by more than ``swing_tol``.
        GimbalLockWarning
            A ball joint at gimbal lock (middle Euler angle at ±90°).

        Raises
        ------
        ValueError
            Not a Skeleton, names or parents that differ from the clip's, a negative
            ``swing_tol``.

        Examples
        --------
        >>> from sandbox.kinematics import humanoid
        >>> fig = humanoid()
        >>> pose = fig.make_pose({"l_knee": 0.5, "r_hip": [-0.3, 0.1, 0.0]})
        >>> poses, roots = MotionClip.from_poses(fig, [pose], 1 / 30).to_poses(fig)
        >>> bool(np.allclose(poses[0], pose, atol=1e-12)), roots.tolist()
        (True, [[0.0, 0.95, 0.0]])

        Taught in: chapters/09_motion_capture.ipynb
        """
        if not isinstance(skeleton, Skeleton):
            raise ValueError(f"`skeleton` must be a Skeleton; got {type(skeleton).__name__}")
        swing_tol = check_positive("swing_tol", swing_tol, strict=False)
        missing = sorted(set(skeleton.names) ^ set(self.names))
        if missing:
            raise ValueError(
                f"`skeleton` must have the clip's joint names; these are in one but not the "
                f"other: {', '.join(missing[:8])}" + (" ..." if len(missing) > 8 else "")
            )
        cols = np.array([self.names.index(n) for n in skeleton.names])
        for j, col in enumerate(cols):
            p, cp = int(skeleton.parents[j]), int(self.parents[col])
            if (p < 0) != (cp < 0) or (p >= 0 and skeleton.names[p] != self.names[cp]):
                mine = "none" if cp < 0 else repr(self.names[cp])
                theirs = "none" if p < 0 else repr(skeleton.names[p])
                raise ValueError(
                    f"`skeleton` joint {skeleton.names[j]!r} has parent {theirs}; in the clip "
                    f"its parent is {mine}"
                )
        turn = quat_multiply(quat_conjugate(skeleton.rest_rotations), self.rotations[:, cols])
        poses = np.zeros((self.n_frames, skeleton.n_dof))
        for j, kind in enumerate(skeleton.joint_types):
            start = int(skeleton.dof_start[j])
            if kind == "ball":
                angles = euler_from_quat(turn[:, j], "XYZ")
                poses[:, start : start + 3] = unwrap_euler(angles)
            elif kind == "revolute":
                s, v = turn[:, j, 0], turn[:, j, 1:]
                along = v @ skeleton.axes[j]
                angle = 2.0 * np.arctan2(along, s)
                poses[:, start] = np.unwrap(np.pi - np.mod(np.pi - angle, 2.0 * np.pi))
                swing = np.linalg.norm(v - along[:, None] * skeleton.axes[j], axis=-1)
                largest = float(2.0 * np.arcsin(np.clip(swing, 0.0, 1.0)).max())
                if largest > swing_tol:
                    warnings.warn(
                        f"revolute joint {skeleton.names[j]!r} turns off its axis by up to "
                        f"{largest:.3g} rad; that swing was dropped",
                        stacklevel=2,
                    )
        return poses, np.array(self.root_positions)

    def __repr__(self) -> str:
        return (
            f"MotionClip({self.n_joints} joints, {self.n_frames} frames at "
            f"{1.0 / self.frame_time:.4g} fps, root {self.names[0]!r})"
        )
