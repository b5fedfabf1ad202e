"""Transitions between clips: pose distance, root alignment, crossfades and stitching.

A library of captured clips becomes new motion when one clip can hand over to another
(§17.4.2): find frames where the two bodies are in nearly the same pose, move the second clip
so that its root stands where the first one's does and faces the same way, and blend from
one to the other over a few frames. This is the core of Kovar, Gleicher and Pighin's motion
graphs, in a simplified form.

Pose distance. Each frame is a cloud of joint positions taken relative to the root's place
on the ground, :math:`(x, 0, z)`, and turned by minus the root's heading :math:`h` (its yaw
about y), so that where a clip stands and which way it faces do not count; heights do. The
distance of two frames is the Euclidean distance of their clouds,

.. math::

    D(i, k) = \\Big(\\sum_j \\| R_y(-h^a_i)(x^a_{ij} - c^a_i)
                          - R_y(-h^b_k)(x^b_{kj} - c^b_k) \\|^2 \\Big)^{1/2}

and a transition is judged by the mean of D along the frames it blends. Kovar et al. instead
compare clouds of points on the skin over a window of frames, weighted, after the 2-D rigid
alignment (turn about y and shift on the ground) that minimises their distance in closed
form; here the points are the joints, unweighted, and each frame is aligned by its own root.

Blending. The heading of a root is the direction its local +z axis points to on the ground,
:math:`h = \\mathrm{atan2}(f_x, f_z)` (chapter 06's humanoid faces +z); it is undefined
when that axis points straight up or down. During a blend of n frames the weight rises by
smoothstep, :math:`w_m = 3u^2 - 2u^3` with :math:`u = m / (n - 1)` (0 at the first blended
frame, 1 at the last, with zero slope at both ends), every joint's local rotation is
:func:`sandbox.rotations.quat_slerp` (a's, b's; w) and the root position
:math:`(1 - w) p_a + w p_b`.

All clips given together must share one skeleton (names, parents and offsets) and one frame
time.

References
----------
Kovar, L., Gleicher, M. and Pighin, F. (2002). Motion graphs. ACM Transactions on Graphics
21(3) (SIGGRAPH 2002), 473-482.

Taught in: chapters/09_motion_capture.ipynb
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import NamedTuple

import numpy as np
from scipy.spatial.distance import cdist

from ..checks import check_int
from ..principles import smoothstep
from ..rotations import quat_from_axis_angle, quat_multiply, quat_rotate, quat_slerp
from ..vectors import bounded_in_range
from .clip import MotionClip

__all__ = [
    "MAX_POSE_PAIRS",
    "Stitched",
    "Transition",
    "align",
    "best_transition",
    "blend_weights",
    "crossfade",
    "heading",
    "pose_distance",
    "stitch",
]

MAX_POSE_PAIRS = 25_000_000
"""Most frame pairs :func:`pose_distance` compares (the matrix takes 8 bytes each); raise it
(``sandbox.mocap.transitions.MAX_POSE_PAIRS``) on purpose, or compare shorter clips."""

_UP = np.array([0.0, 1.0, 0.0])


class Transition(NamedTuple):
    """Where to cut from one clip to the next: the blend starts at ``frame_a`` of the first
    clip and ``frame_b`` of the second; ``distance`` is the mean pose distance along it."""

    frame_a: int
    frame_b: int
    distance: float


class Stitched(NamedTuple):
    """A chain of clips: the ``clip`` made, and the ``transitions`` taken between each clip
    and the next (``frame_a`` counted in the clip made so far)."""

    clip: MotionClip
    transitions: tuple[Transition, ...]


def _check_clip(name: str, clip: object) -> MotionClip:
    if not isinstance(clip, MotionClip):
        raise ValueError(f"`{name}` must be a MotionClip; got {type(clip).__name__}")
    return clip


def _check_pair(a: MotionClip, b: MotionClip, names: tuple[str, str]) -> None:
    """The two clips must share one skeleton and one frame time."""
    first, second = names
    if a.names != b.names or not np.array_equal(a.parents, b.parents):
        raise ValueError(
            f"`{first}` and `{second}` must be clips of the same skeleton (the same joint "
            f"names and parents); got {a.n_joints} joints ({', '.join(a.names[:4])} ...) and "
            f"{b.n_joints} ({', '.join(b.names[:4])} ...)"
        )
    if not np.allclose(a.offsets[1:], b.offsets[1:], rtol=1e-9, atol=1e-12):
        j = 1 + int(np.abs(a.offsets[1:] - b.offsets[1:]).max(axis=1).argmax())
        raise ValueError(
            f"`{first}` and `{second}` must be clips of the same skeleton; the offsets of "
            f"joint {a.names[j]!r} differ: {a.offsets[j].tolist()} and {b.offsets[j].tolist()}"
        )
    if not np.isclose(a.frame_time, b.frame_time, rtol=1e-9, atol=0.0):
        raise ValueError(
            f"`{first}` and `{second}` must have the same frame time; got {a.frame_time:g} s "
            f"and {b.frame_time:g} s (resample one first)"
        )


def heading(clip: MotionClip) -> np.ndarray:
    """The root's heading at every frame: the yaw about y of its local +z axis, shape (F,).

    .. math::

        h = \\mathrm{atan2}(f_x, f_z), \\qquad \\mathbf{f} = q_\\text{root}\\, \\mathbf{e}_z

    in radians, (-π, π]; turning a clip by an angle about y adds that angle.

    Examples
    --------
    >>> from sandbox.rotations import quat_from_axis_angle
    >>> q = quat_from_axis_angle([0, 1, 0], 0.5)
    >>> clip = MotionClip(["root"], [-1], [[0, 0, 0]], [[0, 0, 0]], [[q]], 0.1)
    >>> heading(clip).round(12).tolist()
    [0.5]

    Taught in: chapters/09_motion_capture.ipynb
    """
    forward = quat_rotate(_check_clip("clip", clip).rotations[:, 0], [0.0, 0.0, 1.0])
    return np.arctan2(forward[:, 0], forward[:, 2])


def _ground_clouds(clip: MotionClip) -> np.ndarray:
    """Joint positions relative to the root's place on the ground, turned by minus its
    heading: (F, J * 3)."""
    p = clip.world_positions()
    centre = p[:, :1] * [1.0, 0.0, 1.0]
    turn = quat_from_axis_angle(_UP, -heading(clip))
    return quat_rotate(turn[:, None], p - centre).reshape(clip.n_frames, -1)


def pose_distance(clip_a: MotionClip, clip_b: MotionClip) -> np.ndarray:
    """Distance between every pose of ``clip_a`` and every pose of ``clip_b``.

    Each frame's joints are placed relative to the root's spot on the ground and turned by
    minus the root's heading (:func:`heading`), then compared as point clouds: the
    Euclidean distance over all joints (module docstring; a simplified form of Kovar et
    al.'s distance). The result does not change when either clip is turned about y or moved
    over the ground.

    Parameters
    ----------
    clip_a, clip_b : MotionClip
        Clips of one skeleton.

    Returns
    -------
    ndarray, shape (Fa, Fb)
        D[i, k] between frame i of a and frame k of b, in the skeleton's length unit.

    Raises
    ------
    ValueError
        Not clips, clips of different skeletons, more than :data:`MAX_POSE_PAIRS` pairs.

    Examples
    --------
    >>> from sandbox.kinematics import humanoid
    >>> fig = humanoid()
    >>> clip = MotionClip.from_poses(fig, np.zeros((3, fig.n_dof)), 1 / 30)
    >>> pose_distance(clip, clip).tolist()
    [[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]]

    Taught in: chapters/09_motion_capture.ipynb
    """
    a, b = _check_clip("clip_a", clip_a), _check_clip("clip_b", clip_b)
    _check_pair(a, b, ("clip_a", "clip_b"))
    pairs = a.n_frames * b.n_frames
    if pairs > MAX_POSE_PAIRS:
        raise ValueError(
            f"comparing {a.n_frames:,} x {b.n_frames:,} frames exceeds MAX_POSE_PAIRS = "
            f"{MAX_POSE_PAIRS:,}; compare shorter clips (clip.frames(...)) or raise "
            "sandbox.mocap.transitions.MAX_POSE_PAIRS on purpose"
        )
    return np.asarray(cdist(_ground_clouds(a), _ground_clouds(b)))


def _check_blend(blend_frames: object, a: MotionClip, b: MotionClip) -> int:
    shortest = min(a.n_frames, b.n_frames)
    if shortest < 2:
        raise ValueError(f"a blend needs clips of at least 2 frames; got {shortest}")
    return check_int(
        "blend_frames",
        blend_frames,
        low=2,
        high=shortest,
        hint=" (at most the frames of the shorter clip)",
    )


def best_transition(
    clip_a: MotionClip,
    clip_b: MotionClip,
    blend_frames: int,
    min_frame_a: int = 0,
    max_frame_b: int | None = None,
) -> Transition:
    """The best place to blend from ``clip_a`` into ``clip_b`` over ``blend_frames`` frames.

    A blend starting at frame i of a and frame k of b mixes the frames i ... i + n - 1 of a
    with k ... k + n - 1 of b, so i <= Fa - n and k <= Fb - n; the pair with the smallest
    mean pose distance along those frames, :math:`\\frac{1}{n} \\sum_{m<n} D(i + m, k + m)`
    (:func:`pose_distance`), wins (the first one on a tie).

    Parameters
    ----------
    clip_a, clip_b : MotionClip
        Clips of one skeleton and frame time.
    blend_frames : int
        n, at least 2 and at most the frames of the shorter clip.
    min_frame_a : int
        Earliest frame of a where the blend may start (to keep a's beginning).
    max_frame_b : int, optional
        Latest frame of b where the blend may start (to keep b's end); default Fb - n.

    Returns
    -------
    Transition

    Raises
    ------
    ValueError
        As :func:`pose_distance`; ``blend_frames`` out of range; ``min_frame_a`` past
        Fa - n, ``max_frame_b`` past Fb - n or negative.

    Examples
    --------
    >>> from sandbox.kinematics import humanoid
    >>> fig = humanoid()
    >>> knee = np.zeros((20, fig.n_dof))
    >>> knee[:, fig.dofs("l_knee")] = np.linspace(0, 1, 20)[:, None]
    >>> clip = MotionClip.from_poses(fig, knee, 1 / 30)
    >>> best_transition(clip.frames(0, 12), clip.frames(8), 3)
    Transition(frame_a=8, frame_b=0, distance=0.0)

    Taught in: chapters/09_motion_capture.ipynb
    """
    a, b = _check_clip("clip_a", clip_a), _check_clip("clip_b", clip_b)
    D = pose_distance(a, b)
    n = _check_blend(blend_frames, a, b)
    rows, cols = a.n_frames - n + 1, b.n_frames - n + 1
    start = check_int(
        "min_frame_a", min_frame_a, low=0, high=rows - 1, hint=f" (Fa - blend_frames = {rows - 1})"
    )
    if max_frame_b is not None:
        cols = 1 + check_int(
            "max_frame_b",
            max_frame_b,
            low=0,
            high=cols - 1,
            hint=f" (Fb - blend_frames = {cols - 1})",
        )
    window = np.zeros((rows - start, cols))
    for m in range(n):  # the mean along each blend's diagonal of D
        window += D[m + start : m + rows, m : m + cols]
    window /= n
    i, k = np.unravel_index(int(np.argmin(window)), window.shape)
    return Transition(int(i) + start, int(k), float(window[i, k]))


def align(clip_b: MotionClip, frame_b: int, clip_a: MotionClip, frame_a: int) -> MotionClip:
    """``clip_b`` turned about y and moved over the ground so that at ``frame_b`` its root
    stands where ``clip_a``'s stands at ``frame_a`` and faces the same way.

    With :math:`\\Delta = h^a - h^b` the difference of headings (:func:`heading`) and
    :math:`c` the roots' places on the ground, :math:`(x, 0, z)`, every root position and
    root rotation of b becomes

    .. math::

        p' = R_y(\\Delta)(p - c^b) + c^a, \\qquad q' = q_y(\\Delta)\\, q

    (heights are kept; the other joints' local rotations do not change).

    Parameters
    ----------
    clip_b : MotionClip
        The clip to move.
    frame_b : int
        Its frame to match, in [0, Fb).
    clip_a : MotionClip
        The clip to match (only its root is used).
    frame_a : int
        Its frame, in [0, Fa).

    Returns
    -------
    MotionClip
        The moved copy of ``clip_b``.

    Raises
    ------
    ValueError
        Not clips; frames not integers in range.

    Examples
    --------
    >>> from sandbox.rotations import quat_from_axis_angle
    >>> a = MotionClip(["root"], [-1], [[0, 0, 0]], [[1, 1, 2]],
    ...                [[quat_from_axis_angle([0, 1, 0], 0.3)]], 0.1)
    >>> b = MotionClip(["root"], [-1], [[0, 0, 0]], [[5, 0.9, 5]], [[[1, 0, 0, 0]]], 0.1)
    >>> moved = align(b, 0, a, 0)
    >>> moved.root_positions.round(12).tolist(), heading(moved).round(12).tolist()
    ([[1.0, 0.9, 2.0]], [0.3])

    Taught in: chapters/09_motion_capture.ipynb
    """
    b, a = _check_clip("clip_b", clip_b), _check_clip("clip_a", clip_a)
    fb = check_int("frame_b", frame_b, low=0, high=b.n_frames - 1, hint=" (a frame of clip_b)")
    fa = check_int("frame_a", frame_a, low=0, high=a.n_frames - 1, hint=" (a frame of clip_a)")
    turn = float(heading(a)[fa] - heading(b)[fb])
    q = quat_from_axis_angle(_UP, turn)
    ground = np.array([1.0, 0.0, 1.0])
    roots = quat_rotate(q, b.root_positions - b.root_positions[fb] * ground)
    roots += a.root_positions[fa] * ground
    rotations = np.array(b.rotations)
    rotations[:, 0] = quat_multiply(q, b.rotations[:, 0])
    return b.with_motion(roots, rotations)


def blend_weights(blend_frames: int) -> np.ndarray:
    """The blend's weights of the second clip: smoothstep of m / (n - 1), shape (n,).

    .. math::

        w_m = 3u^2 - 2u^3, \\qquad u = \\frac{m}{n - 1}, \\quad m = 0, \\dots, n - 1

    exactly 0 at the first blended frame and 1 at the last
    (:func:`sandbox.principles.smoothstep`).

    Examples
    --------
    >>> blend_weights(5).tolist()
    [0.0, 0.15625, 0.5, 0.84375, 1.0]

    Taught in: chapters/09_motion_capture.ipynb
    """
    n = check_int("blend_frames", blend_frames, low=2)
    return smoothstep(np.arange(n) / (n - 1))


def crossfade(
    clip_a: MotionClip, clip_b: MotionClip, frame_a: int, frame_b: int, blend_frames: int
) -> MotionClip:
    """One clip: ``clip_a`` up to ``frame_a``, a blend of ``blend_frames`` frames into
    ``clip_b``, then the rest of ``clip_b``.

    ``clip_b`` is first aligned to ``clip_a`` at the blend's first frame (:func:`align`).
    Blended frame m (m = 0 ... n - 1) mixes frame ``frame_a + m`` of a with frame
    ``frame_b + m`` of the aligned b: every local rotation by
    :func:`sandbox.rotations.quat_slerp` with weight :math:`w_m` (:func:`blend_weights`,
    smoothstep: 0 at the first, 1 at the last), the root position by the same linear mix.
    The result has ``frame_a + Fb - frame_b`` frames.

    Parameters
    ----------
    clip_a, clip_b : MotionClip
        Clips of one skeleton and frame time.
    frame_a : int
        First blended frame of a, in [0, Fa - n].
    frame_b : int
        First blended frame of b, in [0, Fb - n].
    blend_frames : int
        n, at least 2 and at most the frames of the shorter clip.

    Returns
    -------
    MotionClip

    Raises
    ------
    ValueError
        Not clips, clips of different skeletons or frame times, frames or ``blend_frames``
        out of range.

    Examples
    --------
    >>> from sandbox.kinematics import humanoid
    >>> fig = humanoid()
    >>> clip = MotionClip.from_poses(fig, np.zeros((10, fig.n_dof)), 1 / 30)
    >>> crossfade(clip, clip.frames(2), 4, 0, 3).n_frames
    12

    Taught in: chapters/09_motion_capture.ipynb
    """
    a, b = _check_clip("clip_a", clip_a), _check_clip("clip_b", clip_b)
    _check_pair(a, b, ("clip_a", "clip_b"))
    n = _check_blend(blend_frames, a, b)
    fa = check_int("frame_a", frame_a, low=0, high=a.n_frames - n, hint=" (Fa - blend_frames)")
    fb = check_int("frame_b", frame_b, low=0, high=b.n_frames - n, hint=" (Fb - blend_frames)")
    moved = align(b, fb, a, fa)
    w = blend_weights(n)
    qa, qb = a.rotations[fa : fa + n], moved.rotations[fb : fb + n]
    pa, pb = a.root_positions[fa : fa + n], moved.root_positions[fb : fb + n]
    mixed = quat_slerp(qa, qb, w[:, None])
    mixed_roots = (1.0 - w[:, None]) * pa + w[:, None] * pb
    roots = np.concatenate([a.root_positions[:fa], mixed_roots, moved.root_positions[fb + n :]])
    rotations = np.concatenate([a.rotations[:fa], mixed, moved.rotations[fb + n :]])
    return a.with_motion(roots, rotations)


def stitch(clips: Sequence[MotionClip], blend_frames: int, keep: float = 0.5) -> Stitched:
    """Chain clips by their best transitions: each next clip is crossfaded in where it fits
    the motion made so far best.

    The cut into clip k + 1 (:func:`best_transition`) leaves the motion made so far after
    the fraction ``keep`` of what follows the previous blend, and enters clip k + 1 within
    its first 1 - ``keep`` (of the frames where a blend can start), so that each clip
    contributes a part of itself rather than a few frames; :func:`crossfade` joins them.

    Parameters
    ----------
    clips : sequence of MotionClip
        At least one; one skeleton and frame time.
    blend_frames : int
        n, at least 2 and at most the frames of every clip.
    keep : float
        In [0, 1]: 0 searches every frame pair, 1 cuts at the very end of one clip into the
        very start of the next.

    Returns
    -------
    Stitched
        The clip, and the transition taken into each clip after the first.

    Raises
    ------
    ValueError
        No clips, a non-clip (named by its index), clips of different skeletons or frame
        times, ``blend_frames`` out of range, ``keep`` outside [0, 1].

    Examples
    --------
    >>> from sandbox.kinematics import humanoid
    >>> fig = humanoid()
    >>> knee = np.zeros((30, fig.n_dof))
    >>> knee[:, fig.dofs("l_knee")] = np.linspace(0, 1.5, 30)[:, None]
    >>> clip = MotionClip.from_poses(fig, knee, 1 / 30)
    >>> made = stitch([clip.frames(0, 20), clip.frames(10)], 4)
    >>> made.clip.n_frames, made.transitions
    (30, (Transition(frame_a=10, frame_b=0, distance=0.0),))

    Taught in: chapters/09_motion_capture.ipynb
    """
    if isinstance(clips, MotionClip) or not isinstance(clips, Sequence) or not clips:
        raise ValueError(
            f"`clips` must be a non-empty sequence of MotionClips; got {clips!r}"[:200]
        )
    chain = [_check_clip(f"clips[{k}]", c) for k, c in enumerate(clips)]
    for k, c in enumerate(chain[1:], start=1):
        _check_pair(chain[0], c, ("clips[0]", f"clips[{k}]"))
    keep = bounded_in_range("keep", keep, 0.0, 1.0)
    made, taken, entered = chain[0], [], 0
    for c in chain[1:]:
        n = _check_blend(blend_frames, made, c)
        last = made.n_frames - n  # latest start of a blend in the motion made so far
        cut = best_transition(
            made,
            c,
            n,
            min_frame_a=entered + int(np.ceil(keep * (last - entered))),
            max_frame_b=int((1.0 - keep) * (c.n_frames - n)),
        )
        made = crossfade(made, c, cut.frame_a, cut.frame_b, n)
        taken.append(cut)
        entered = min(cut.frame_a + n, made.n_frames - n)
    return Stitched(made, tuple(taken))
