"""Foot skating: finding the frames where a foot should be planted, measuring how far it
slides there, and planting it with inverse kinematics.

Captured or edited motion often lets a foot that should stand still on the ground glide a
little: noise, joint centres off the bone, or a root whose travel no longer matches the legs
(§17.4.2 names the problem and its cure, inverse kinematics that forces the limb's end where
it must be). A foot is *in contact* at a frame when it is near the ground and nearly still,

.. math::

    y(t) - y_0 \\le h_{tol} \\quad\\text{and}\\quad \\lVert \\dot x(t) \\rVert \\le v_{tol},

with the velocity from central differences. Each run of contact frames is one contact
interval; the *slide* of an interval is the horizontal (x, z) path the foot travels during
it, zero for a truly planted foot. The cleanup keeps the detected intervals, puts the foot at
one place per interval (the interval's mean or first position), and solves chapter 06's IK
on the leg (a chain from the hip, with the foot's original orientation kept) at every frame
of the interval; a few frames either side blend the correction in and out so the foot does
not jump when it lifts. Kovar, Schreiner and Gleicher (2002) clean foot skate the same way,
planted constraints met by IK per frame with the correction blended at the edges; they also
let the root and the bone lengths give a little, which this teaching version does not.

Conventions: metres and seconds, y up (the ground at y = ``ground``); a foot's positions are
the world positions of one joint (the ankle, or the toe) per frame.

Taught in: chapters/09_motion_capture.ipynb
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import NamedTuple

import numpy as np
import numpy.typing as npt

from ..checks import check_choice, check_flag, check_int, check_positive
from ..kinematics import Goal, Skeleton, check_skeleton, forward_kinematics_vectorized, solve
from ..rotations import quat_from_matrix
from ..vectors import bounded_real, check_frames, row_norms
from .performer import Performance

__all__ = [
    "MAX_CLEAN_FRAMES",
    "FootSkate",
    "SkateCleanup",
    "clean_foot_skate",
    "contact_intervals",
    "foot_contacts",
    "foot_skate",
    "foot_speed",
]

MAX_CLEAN_FRAMES = 20_000
"""Most frames :func:`clean_foot_skate` solves (IK at each contact frame); raise it
(``sandbox.mocap.footskate.MAX_CLEAN_FRAMES``) on purpose."""


class FootSkate(NamedTuple):
    """How far a foot slides while it should be planted.

    Attributes
    ----------
    intervals : ndarray of int, shape (n, 2)
        First frame and one past the last frame of each contact interval.
    slides : ndarray, shape (n,)
        Horizontal (x, z) path length of the foot during each interval (m).
    speeds : ndarray, shape (n,)
        Mean horizontal slide speed of each interval (m/s; 0 for a one-frame interval).
    total : float
        Sum of the slides (m).
    worst : float
        Largest slide (m; 0 without contact).
    """

    intervals: np.ndarray
    slides: np.ndarray
    speeds: np.ndarray
    total: float
    worst: float


class SkateCleanup(NamedTuple):
    """Poses with the feet planted, and the slides before and after.

    Attributes
    ----------
    poses : ndarray, shape (F, n_dof)
        The cleaned poses (only the legs of the feet change).
    contacts : dict of str to ndarray of bool, shape (F,)
        The contact frames found for each foot (on the input motion).
    before, after : dict of str to FootSkate
        Each foot's slides over the same intervals, on the input and on the cleaned motion.
    residuals : ndarray, shape (F,)
        Largest IK error per frame (position in m or orientation in rad; 0 where no foot
        was planted).
    """

    poses: np.ndarray
    contacts: dict[str, np.ndarray]
    before: dict[str, FootSkate]
    after: dict[str, FootSkate]
    residuals: np.ndarray


def _check_positions(positions: npt.ArrayLike) -> np.ndarray:
    p = check_frames("positions", positions, (None, 3))
    if p.shape[0] == 0:
        raise ValueError("`positions` must hold at least one frame; got 0")
    return p


def contact_intervals(contacts: npt.ArrayLike) -> np.ndarray:
    """Runs of True in a per-frame mask, as (start, stop) frame pairs (stop exclusive).

    Parameters
    ----------
    contacts : array-like of bool, shape (F,)

    Returns
    -------
    ndarray of int, shape (n, 2)

    Raises
    ------
    ValueError
        Not a 1-D boolean array.

    Examples
    --------
    >>> contact_intervals([False, True, True, False, True]).tolist()
    [[1, 3], [4, 5]]

    Taught in: chapters/09_motion_capture.ipynb
    """
    mask = check_frames("contacts", contacts, (None,), dtype=bool)
    edges = np.diff(np.concatenate([[0], mask.astype(np.int8), [0]]))
    return np.stack([np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)], axis=-1)


def foot_contacts(
    positions: npt.ArrayLike,
    frame_time: float,
    height_tol: float = 0.07,
    speed_tol: float = 0.15,
    ground: float = 0.0,
) -> np.ndarray:
    """Frames where a foot is near the ground and nearly still.

    .. math::

        c(t) = \\left[\\, y(t) - y_0 \\le h_{tol} \\,\\right] \\wedge
               \\left[\\, \\lVert \\dot x(t) \\rVert \\le v_{tol} \\,\\right]

    with the velocity by central differences (one-sided at the ends).

    Parameters
    ----------
    positions : array-like, shape (F, 3)
        World positions of one foot joint per frame (m).
    frame_time : float
        Seconds between frames.
    height_tol : float
        Largest height above the ground of a planted foot joint (m): the default suits an
        ankle (5 cm above the floor when the foot is flat) or a toe.
    speed_tol : float
        Largest speed of a planted foot (m/s); loose enough to catch a foot that skates.
    ground : float
        Height of the floor (m).

    Returns
    -------
    ndarray of bool, shape (F,)

    Raises
    ------
    ValueError
        ``positions`` not (F, 3) or not finite; ``frame_time`` not positive; ``height_tol``
        or ``speed_tol`` negative; ``ground`` not finite.

    Examples
    --------
    >>> foot = [[0, 0.05, 0]] * 4 + [[0, 0.2, 0.1], [0, 0.3, 0.3]]
    >>> foot_contacts(foot, frame_time=0.1).tolist()  # frame 3 sees frame 4 move
    [True, True, True, False, False, False]

    Taught in: chapters/09_motion_capture.ipynb
    """
    p = _check_positions(positions)
    frame_time = check_positive("frame_time", frame_time)
    height_tol = check_positive("height_tol", height_tol, strict=False)
    speed_tol = check_positive("speed_tol", speed_tol, strict=False)
    ground = bounded_real("ground", ground)
    if p.shape[0] < 2:
        return np.asarray(p[:, 1] - ground <= height_tol)
    speed = foot_speed(p, frame_time, horizontal=False)
    return np.asarray((p[:, 1] - ground <= height_tol) & (speed <= speed_tol))


def foot_speed(positions: npt.ArrayLike, frame_time: float, horizontal: bool = False) -> np.ndarray:
    """A foot's speed at every frame (m/s), shape (F,), by central differences in time
    (one-sided at the ends); with ``horizontal`` only over the ground (x, z), the speed of
    a slide.

    Taught in: chapters/09_motion_capture.ipynb
    """
    p = _check_positions(positions)
    dt = check_positive("frame_time", frame_time)
    velocity = np.gradient(p, dt, axis=0) if p.shape[0] > 1 else np.zeros_like(p)
    if check_flag("horizontal", horizontal):
        velocity = velocity[:, [0, 2]]
    return row_norms(velocity)


def foot_skate(positions: npt.ArrayLike, contacts: npt.ArrayLike, frame_time: float) -> FootSkate:
    """The horizontal slide of a foot during each of its contact intervals.

    .. math::

        s_i = \\sum_{t, t + 1 \\in I_i} \\lVert (x, z)(t + 1) - (x, z)(t) \\rVert

    Parameters
    ----------
    positions : array-like, shape (F, 3)
        World positions of the foot joint per frame (m).
    contacts : array-like of bool, shape (F,)
        Contact frames, for example from :func:`foot_contacts`.
    frame_time : float
        Seconds between frames (for the slide speeds).

    Returns
    -------
    FootSkate
        intervals, slides, mean slide speeds, total and worst slide.

    Raises
    ------
    ValueError
        Shapes that disagree, NaN or infinity, ``frame_time`` not positive.

    Examples
    --------
    >>> foot = [[0, 0, 0], [0, 0, 0.01], [0, 0, 0.02], [0, 0.3, 0.2]]
    >>> skate = foot_skate(foot, [True, True, True, False], frame_time=0.1)
    >>> skate.intervals.tolist(), np.round(skate.slides, 12).tolist()
    ([[0, 3]], [0.02])

    Taught in: chapters/09_motion_capture.ipynb
    """
    p = _check_positions(positions)
    mask = check_frames("contacts", contacts, (p.shape[0],), dtype=bool)
    frame_time = check_positive("frame_time", frame_time)
    intervals = contact_intervals(mask)
    steps = row_norms(np.diff(p[:, [0, 2]], axis=0))  # step f: from frame f to f + 1
    travelled = np.concatenate([[0.0], np.cumsum(steps)])
    slides = travelled[intervals[:, 1] - 1] - travelled[intervals[:, 0]]
    spans = (intervals[:, 1] - 1 - intervals[:, 0]) * frame_time
    speeds = np.divide(slides, spans, out=np.zeros_like(slides), where=spans > 0)
    worst = float(slides.max()) if slides.size else 0.0
    return FootSkate(intervals, slides, speeds, float(slides.sum()), worst)


def _planted_targets(
    p: np.ndarray, intervals: np.ndarray, plant: str, blend: int
) -> tuple[np.ndarray, np.ndarray]:
    """Per-frame foot targets (F, 3) and their weights (F,) in [0, 1]: 1 in contact, fading
    to 0 over ``blend`` frames either side (the nearest interval wins)."""
    F = p.shape[0]
    weight = np.zeros(F)
    shift = np.zeros((F, 3))
    for start, stop in intervals:
        spot = p[start:stop].mean(axis=0) if plant == "mean" else p[start]
        weight[start:stop] = 1.0
        shift[start:stop] = spot - p[start:stop]
        for k in range(1, blend + 1):
            w = 1.0 - k / (blend + 1)
            for f, edge in ((start - k, start), (stop - 1 + k, stop - 1)):
                if 0 <= f < F and w > weight[f]:
                    weight[f] = w
                    shift[f] = w * (spot - p[edge])
    return p + shift, weight


def _chain_root(skeleton: Skeleton, foot: int) -> str:
    """The foot's ancestor just below the skeleton's root (the hip for an ankle)."""
    j = foot
    while int(skeleton.parents[j]) not in (skeleton.root, -1):
        j = int(skeleton.parents[j])
    return skeleton.names[j]


def clean_foot_skate(
    skeleton: Skeleton,
    poses: npt.ArrayLike,
    root_positions: npt.ArrayLike,
    feet: Sequence[str] = ("l_ankle", "r_ankle"),
    frame_time: float = 1 / 60,
    height_tol: float = 0.07,
    speed_tol: float = 0.15,
    plant: str = "mean",
    blend: int = 4,
    tol: float = 1e-6,
    max_iter: int = 50,
    damping: float = 0.01,
) -> SkateCleanup:
    """Plant each foot at one place per contact interval by inverse kinematics on its leg.

    For every foot: the contact frames of the input (:func:`foot_contacts`), one target per
    interval (its mean or first position), faded in and out over ``blend`` frames; then at
    each frame with a target, chapter 06's :func:`~sandbox.kinematics.solve` with a goal on
    the foot (its target position and its original world orientation) on the chain from the
    hip, started from the frame's own pose. The root and the rest of the body are untouched.

    Parameters
    ----------
    skeleton : Skeleton
        Its root offset is the root's rest place; ``root_positions`` move it.
    poses : array-like, shape (F, n_dof)
    root_positions : array-like, shape (F, 3)
        World position of the root per frame.
    feet : sequence of str
        The foot joints to plant (the ankles by default).
    frame_time : float
    height_tol, speed_tol : float
        Contact detection, as in :func:`foot_contacts` (floor at y = 0).
    plant : {"mean", "first"}
        Where an interval's foot stands: the mean of its positions, or its first one.
    blend : int
        Frames over which the correction fades in before and out after each interval.
    tol, max_iter, damping : float, int, float
        Of each frame's IK solve (damped least squares; the start pose is close to the
        answer, so the damping is small).

    Returns
    -------
    SkateCleanup
        The cleaned poses, the contacts, the slides before and after, IK residuals.

    Raises
    ------
    ValueError
        Not a Skeleton; poses or root positions of the wrong shape, NaN or infinity; an
        unknown or repeated foot, or the root as a foot; a bad ``plant``, ``blend``,
        ``tol``, ``max_iter``, ``damping`` or detection tolerance; more than
        :data:`MAX_CLEAN_FRAMES` frames.

    Examples
    --------
    >>> from sandbox.mocap import walk
    >>> perf = walk(n_steps=2, frame_time=1 / 30, skate=0.1)
    >>> fixed = clean_foot_skate(perf.skeleton, perf.poses, perf.root_positions,
    ...                          frame_time=perf.frame_time)
    >>> fixed.after["l_ankle"].worst < 0.1 * fixed.before["l_ankle"].worst
    True

    References
    ----------
    Kovar, L., Schreiner, J. & Gleicher, M. (2002). Footskate cleanup for motion capture
    editing. Proc. ACM SIGGRAPH/Eurographics Symposium on Computer Animation, 97-104.

    Taught in: chapters/09_motion_capture.ipynb
    """
    skeleton = check_skeleton("skeleton", skeleton)
    theta = skeleton.check_pose(poses, "poses")
    if theta.ndim != 2:
        raise ValueError(f"`poses` must have shape (F, {skeleton.n_dof}); got {theta.shape}")
    F = check_int(
        "poses.shape[0]",
        theta.shape[0],
        low=1,
        high=MAX_CLEAN_FRAMES,
        hint=" frames; raise sandbox.mocap.footskate.MAX_CLEAN_FRAMES on purpose",
    )
    roots = check_frames("root_positions", root_positions, (F, 3))
    names = tuple(feet)
    index = [skeleton.index(n, "feet") for n in names]
    if len(set(index)) != len(index) or skeleton.root in index:
        raise ValueError(f"`feet` must be distinct joints other than the root; got {list(names)}")
    plant = check_choice("plant", plant, ("mean", "first"))
    blend = check_int("blend", blend, low=0)
    frame_time = check_positive("frame_time", frame_time)
    tol = check_positive("tol", tol)
    max_iter = check_int("max_iter", max_iter, low=1)
    damping = check_positive("damping", damping)
    shift = roots - skeleton.offsets[skeleton.root]
    W = forward_kinematics_vectorized(skeleton, theta)[:, index]
    orientations = quat_from_matrix(W[..., :3, :3])
    before_positions = W[..., :3, 3] + shift[:, None]
    contacts, before, targets, weights = {}, {}, [], []
    for k, name in enumerate(names):
        p = before_positions[:, k]
        contacts[name] = foot_contacts(p, frame_time, height_tol, speed_tol)
        before[name] = foot_skate(p, contacts[name], frame_time)
        goal, weight = _planted_targets(p, before[name].intervals, plant, blend)
        targets.append(goal - shift)  # in the skeleton's own frame (root at its rest place)
        weights.append(weight)
    chains = [_chain_root(skeleton, j) for j in index]
    cleaned = theta.copy()
    residuals = np.zeros(F)
    for f in range(F):
        goals = [
            Goal(n, position=targets[k][f], orientation=orientations[f, k], root=chains[k])
            for k, n in enumerate(names)
            if weights[k][f] > 0
        ]
        if goals:
            cleaned[f], report = solve(
                skeleton, theta[f], goals, tol=tol, max_iter=max_iter, damping=damping
            )
            residuals[f] = float(report.goal_residuals.max())
    after_positions = Performance(skeleton, cleaned, roots, frame_time).joint_positions(names)
    after = {
        n: foot_skate(after_positions[:, k], contacts[n], frame_time) for k, n in enumerate(names)
    }
    return SkateCleanup(cleaned, contacts, before, after, residuals)
