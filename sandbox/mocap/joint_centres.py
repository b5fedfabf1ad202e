"""From skin markers to a skeleton: joint centres, the bone lengths they imply, joint angles.

Markers lie on the skin, not where the bones meet (§17.4.2). Two markers on opposite sides
of a joint, at the same distance from its centre, average to the centre exactly,

.. math::

    c_j(t) = \\tfrac{1}{2} \\left( x_{a(j)}(t) + x_{b(j)}(t) \\right),

whatever the joint's turn, because the two offsets cancel. The naive alternative takes one
marker per joint as its centre; the marker's offset then turns with the joint, so the
distances between neighbouring "centres" (the bone lengths) breathe as the limbs move, a
sure sign of a marker set that is too thin. Joint angles follow by chapter 06's inverse
kinematics, frame by frame, with a position goal on every estimated centre and each solve
started from the previous frame's answer (a warm start: consecutive poses are close, so a
few iterations suffice).

Conventions: positions in metres (the skeleton's units), frames along the first axis; poses
are chapter 06 pose vectors (radians); the root's world position per frame is the estimated
centre of the skeleton's root joint.

Taught in: chapters/09_motion_capture.ipynb
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import NamedTuple

import numpy as np
import numpy.typing as npt

from ..checks import check_int, check_positive
from ..kinematics import Goal, Skeleton, check_skeleton, solve
from ..vectors import check_frames, row_norms
from .performer import MarkerSet

__all__ = [
    "MAX_FIT_FRAMES",
    "PoseFit",
    "bone_lengths",
    "fit_poses",
    "joint_centres_from_pairs",
    "joint_centres_from_single",
]

MAX_FIT_FRAMES = 20_000
"""Most frames :func:`fit_poses` solves (one IK solve each); raise it
(``sandbox.mocap.joint_centres.MAX_FIT_FRAMES``) on purpose."""


class PoseFit(NamedTuple):
    """Joint angles fitted to joint centres, frame by frame.

    Attributes
    ----------
    poses : ndarray, shape (F, n_dof)
        The fitted poses (radians), within the joint limits.
    root_positions : ndarray, shape (F, 3)
        World position of the root per frame (its estimated centre).
    residuals : ndarray, shape (F,)
        Largest distance between a fitted joint and its estimated centre, per frame (m).
    iterations : ndarray of int, shape (F,)
        IK iterations each frame took.
    """

    poses: np.ndarray
    root_positions: np.ndarray
    residuals: np.ndarray
    iterations: np.ndarray


def _check_markers(markers: npt.ArrayLike, marker_set: MarkerSet) -> np.ndarray:
    if not isinstance(marker_set, MarkerSet):
        raise ValueError(f"`marker_set` must be a MarkerSet; got {type(marker_set).__name__}")
    m = check_frames("markers", markers, (None, len(marker_set.names), 3))
    if m.shape[0] == 0:
        raise ValueError("`markers` must hold at least one frame; got 0")
    return m


def joint_centres_from_pairs(markers: npt.ArrayLike, marker_set: MarkerSet) -> np.ndarray:
    """Joint centres as the midpoints of the two markers across each joint.

    .. math::

        c_j = \\tfrac{1}{2} (x_{a(j)} + x_{b(j)})

    Exact for markers at equal distances on opposite sides of the centre, without noise.

    Parameters
    ----------
    markers : array-like, shape (F, M, 3)
        World marker positions per frame, in the order of ``marker_set.names``; finite (fill
        the gaps of hidden markers first).
    marker_set : MarkerSet
        From :func:`~sandbox.mocap.skin_markers`: ``pairs`` (K, 2) names the two markers of
        each joint of ``centres``.

    Returns
    -------
    ndarray, shape (F, K, 3)
        The centre of each joint of ``marker_set.centres`` per frame.

    Raises
    ------
    ValueError
        Not a MarkerSet, a shape that disagrees with the marker set, NaN or infinity.

    Examples
    --------
    >>> from sandbox.mocap import skin_markers, walk
    >>> perf = walk(n_steps=1, frame_time=0.1)
    >>> markers, layout = skin_markers(perf)
    >>> centres = joint_centres_from_pairs(markers, layout)
    >>> bool(np.allclose(centres, perf.joint_positions(layout.centres)))
    True

    Taught in: chapters/09_motion_capture.ipynb
    """
    m = _check_markers(markers, marker_set)
    pairs = marker_set.pairs
    return 0.5 * (m[:, pairs[:, 0]] + m[:, pairs[:, 1]])


def joint_centres_from_single(markers: npt.ArrayLike, marker_set: MarkerSet) -> np.ndarray:
    """The naive joint centres: one marker per joint (the first of its pair), on the skin.

    The marker sits at a fixed offset in the joint's frame, so this "centre" is off by
    ``R_j o`` and the offset turns with the joint: neighbouring centres drift apart and
    together as the limbs move (:func:`bone_lengths` shows it). For contrast only.

    Parameters
    ----------
    markers : array-like, shape (F, M, 3)
    marker_set : MarkerSet

    Returns
    -------
    ndarray, shape (F, K, 3)

    Raises
    ------
    ValueError
        As :func:`joint_centres_from_pairs`.

    Taught in: chapters/09_motion_capture.ipynb
    """
    m = _check_markers(markers, marker_set)
    return m[:, marker_set.pairs[:, 0]].copy()


def bone_lengths(centres: npt.ArrayLike, pairs: npt.ArrayLike) -> np.ndarray:
    """Distance between the two centres of each bone, frame by frame.

    .. math::

        \\ell_b(t) = \\lVert c_{\\text{child}(b)}(t) - c_{\\text{parent}(b)}(t) \\rVert

    Constant for a rigid skeleton; a bone whose length varies over frames ("breathes") was
    measured between points that are not the joint centres.

    Parameters
    ----------
    centres : array-like, shape (F, K, 3)
        Joint centres per frame.
    pairs : array-like of int, shape (B, 2)
        (parent, child) indices into the K centres, for example ``marker_set.bones``.

    Returns
    -------
    ndarray, shape (F, B)

    Raises
    ------
    ValueError
        Wrong shapes, NaN or infinity, indices outside [0, K).

    Examples
    --------
    >>> c = [[[0, 0, 0], [0, -0.4, 0.3]]]
    >>> bone_lengths(c, [[0, 1]]).tolist()
    [[0.5]]

    Taught in: chapters/09_motion_capture.ipynb
    """
    c = check_frames("centres", centres, (None, None, 3))
    raw = np.asarray(pairs)
    if raw.ndim != 2 or raw.shape[1] != 2 or not np.issubdtype(raw.dtype, np.integer):
        raise ValueError(f"`pairs` must be integer index pairs of shape (B, 2); got {raw.shape}")
    K = c.shape[1]
    if raw.size and (raw.min() < 0 or raw.max() >= K):
        raise ValueError(f"`pairs` must index the {K} centres, in [0, {K - 1}]; got {raw.tolist()}")
    return row_norms(c[:, raw[:, 1]] - c[:, raw[:, 0]])


def fit_poses(
    skeleton: Skeleton,
    centres: npt.ArrayLike,
    joints: Sequence[str],
    start_pose: npt.ArrayLike | None = None,
    tol: float = 1e-6,
    max_iter: int = 100,
    damping: float = 0.01,
) -> PoseFit:
    """Joint angles that put the skeleton's joints on estimated centres, frame by frame.

    The root is placed on the centre of the skeleton's root joint; then chapter 06's
    :func:`~sandbox.kinematics.solve` (damped least squares) puts every other listed joint on
    its centre, with one position goal each on a chain from the root, started from the
    previous frame's pose (the first frame from ``start_pose``).

    Parameters
    ----------
    skeleton : Skeleton
        The performer's skeleton (bone lengths as measured; its root offset is replaced by
        the root's centre at every frame).
    centres : array-like, shape (F, K, 3)
        Estimated joint centres per frame (world, metres), for example
        :func:`joint_centres_from_pairs`.
    joints : sequence of str, length K
        The skeleton joint of each centre (``marker_set.centres``); must include the root.
    start_pose : array-like, shape (n_dof,), optional
        Where the first solve starts; default the rest pose.
    tol : float
        Stop a frame's solve when every joint is within ``tol`` of its centre (m).
    max_iter : int
        Largest number of IK iterations per frame.
    damping : float
        λ of the damped least-squares steps (m): small, because a warm-started frame begins
        close to its answer (chapter 06's default 0.1 would crawl the last millimetres).

    Returns
    -------
    PoseFit
        ``poses`` (F, n_dof), ``root_positions`` (F, 3), ``residuals`` (F,) (the largest
        distance to a centre: large where the centres disagree with the skeleton's bone
        lengths, noisy or single-marker centres for example) and ``iterations`` (F,).

    Raises
    ------
    ValueError
        Not a Skeleton; ``centres`` not (F, K, 3) with K = len(joints), NaN or infinity;
        an unknown or repeated joint, or no root among ``joints``; a bad start pose, ``tol``,
        ``max_iter`` or ``damping``; more than :data:`MAX_FIT_FRAMES` frames.

    Examples
    --------
    >>> from sandbox.mocap import walk
    >>> perf = walk(n_steps=1, frame_time=0.1)
    >>> names = ("pelvis", "l_hip", "l_knee", "l_ankle")
    >>> fit = fit_poses(perf.skeleton, perf.joint_positions(names), names, perf.poses[0])
    >>> bool(fit.residuals.max() < 1e-5)
    True

    Taught in: chapters/09_motion_capture.ipynb
    """
    skeleton = check_skeleton("skeleton", skeleton)
    names = tuple(joints)
    index = [skeleton.index(n, "joints") for n in names]
    if len(set(index)) != len(index):
        raise ValueError(f"`joints` must not repeat a joint; got {list(names)}")
    if skeleton.root not in index:
        raise ValueError(
            f"`joints` must include the root {skeleton.names[skeleton.root]!r} (its centre "
            "places the skeleton); got " + ", ".join(names[:8])
        )
    c = check_frames("centres", centres, (None, len(names), 3))
    F = check_int(
        "centres.shape[0]",
        c.shape[0],
        low=1,
        high=MAX_FIT_FRAMES,
        hint=" frames; raise sandbox.mocap.joint_centres.MAX_FIT_FRAMES on purpose",
    )
    theta = (
        skeleton.rest_pose()
        if start_pose is None
        else skeleton.clamp(skeleton.check_pose(start_pose, "start_pose"))
    )
    if theta.ndim != 1:
        raise ValueError(
            f"`start_pose` must be one pose of shape ({skeleton.n_dof},); got {theta.shape}"
        )
    tol = check_positive("tol", tol)
    max_iter = check_int("max_iter", max_iter, low=1)
    damping = check_positive("damping", damping)
    k_root = index.index(skeleton.root)
    roots = c[:, k_root].copy()
    shift = roots - skeleton.offsets[skeleton.root]
    others = [(k, n) for k, n in enumerate(names) if k != k_root]
    poses = np.empty((F, skeleton.n_dof))
    residuals = np.zeros(F)
    iterations = np.zeros(F, dtype=int)
    for f in range(F):
        goals = [Goal(n, position=c[f, k] - shift[f]) for k, n in others]
        if goals:
            theta, report = solve(
                skeleton, theta, goals, tol=tol, max_iter=max_iter, damping=damping
            )
            residuals[f] = float(report.goal_residuals.max())
            iterations[f] = report.iterations
        poses[f] = theta
    return PoseFit(poses, roots, residuals, iterations)
