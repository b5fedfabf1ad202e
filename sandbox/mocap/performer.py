"""A synthetic performer: a procedural walk on chapter 06's humanoid, wearing skin markers.

A capture session needs a performer whose true motion is known, so that every later stage
(sensors, triangulation, cleanup, joint centres) can be scored against it (§17.4.2). The walk
here is built the way a gait diagram reads. Each foot spends a fraction ``stance`` of the
gait cycle (two steps, T = 2 / cadence seconds) planted on the ground and the rest swinging
forward along a lifted arc; the pelvis travels along +z at the walking speed
v = stride / T, bobs like an inverted pendulum over the stance leg (highest at mid-stance),
sways towards the stance side and turns a little with the leading leg. The legs then follow by
closed-form IK: with thigh and shin lengths l1, l2 and the hip-to-ankle distance d, the knee
bends by

.. math::

    k = \\pi - \\arccos\\frac{l_1^2 + l_2^2 - d^2}{2 l_1 l_2},

the hip swings the leg onto the ankle target, and the ankle turns the foot back flat (pitched
a little toe-down in swing). The stance ankle is therefore planted exactly: there is no foot
skating in the ground truth. ``skate > 0`` scales the root's travel afterwards so that the
stance foot slides by ``skate * stance * stride`` per step, something for the cleanup to fix.
The arms swing opposite to the legs and the chest counter-turns the pelvis.

Markers sit on the skin at a radius from the bone, each riding rigidly on one joint's frame:
two on opposite sides (front and back) of the pelvis, hips, knees, ankles, chest, head,
shoulders, elbows and wrists, one on top of each toe. Their world positions come from the
joints' world transforms, for all frames at once.

Conventions: metres and seconds, y up, the walk along +z, the figure's left side +x; poses
are chapter 06 pose vectors (radians); root positions are the pelvis' world position per
frame (the skeleton's root offset is its rest place).

Taught in: chapters/09_motion_capture.ipynb
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..checks import check_int, check_positive
from ..kinematics import Skeleton, check_skeleton, forward_kinematics_vectorized, humanoid
from ..rotations import euler_from_matrix, matrix_from_angle, matrix_from_euler
from ..vectors import bounded_in_range
from .clip import MotionClip

__all__ = ["MAX_WALK_FRAMES", "MarkerSet", "Performance", "skin_markers", "walk"]

MAX_WALK_FRAMES = 100_000
"""Most frames :func:`walk` makes; raise it (``sandbox.mocap.performer.MAX_WALK_FRAMES``) on
purpose."""

_LIFT = 0.08  # swing foot's highest lift (m)
_TOE_DOWN = 0.25  # swing foot's largest toe-down pitch (rad)
_KNEE_STANCE = np.deg2rad(12.0)  # least knee bend of a leg that carries the pelvis
_SWAY = 0.015  # pelvis sideways sway towards the stance leg (m)
_YAW = 0.08  # pelvis turn with the leading leg (rad)
_TILT = 0.05  # pelvis forward tilt (rad)
_SOFT = 0.005  # width of the smooth minimum of the two legs' pelvis heights (m)
_ARM = 0.3  # shoulder swing amplitude (rad)

# Skin markers: (joint, offset to the front in the joint's frame); a front and a back marker.
_PAIRED = (
    ("pelvis", 0.12),
    ("l_hip", 0.08),
    ("r_hip", 0.08),
    ("l_knee", 0.06),
    ("r_knee", 0.06),
    ("l_ankle", 0.045),
    ("r_ankle", 0.045),
    ("chest", 0.11),
    ("head", 0.10),
    ("l_shoulder", 0.06),
    ("r_shoulder", 0.06),
    ("l_elbow", 0.045),
    ("r_elbow", 0.045),
    ("l_wrist", 0.03),
    ("r_wrist", 0.03),
)
_TOE_MARKER = 0.03  # height of a toe marker above the toe joint (m)


class Performance(NamedTuple):
    """A performed motion of one skeleton: chapter 06 poses and the root's travel.

    Attributes
    ----------
    skeleton : Skeleton
        Chapter 06 skeleton; its root offset is the rest place of the root.
    poses : ndarray, shape (F, n_dof)
        One pose per frame (radians).
    root_positions : ndarray, shape (F, 3)
        World position of the root joint per frame.
    frame_time : float
        Seconds between two frames.
    """

    skeleton: Skeleton
    poses: np.ndarray
    root_positions: np.ndarray
    frame_time: float

    @property
    def n_frames(self) -> int:
        return int(self.poses.shape[0])

    @property
    def times(self) -> np.ndarray:
        """Time of every frame (s), shape (F,)."""
        return np.arange(self.n_frames) * self.frame_time

    def clip(self) -> MotionClip:
        """The performance as a :class:`~sandbox.mocap.MotionClip` (local quaternions)."""
        return MotionClip.from_poses(
            self.skeleton, self.poses, self.frame_time, self.root_positions
        )

    def world_transforms(self) -> np.ndarray:
        """World transform of every joint per frame, shape (F, J, 4, 4) (the root moved)."""
        return _world_transforms(self.skeleton, self.poses, self.root_positions)

    def joint_positions(self, names: tuple[str, ...] | list[str] | None = None) -> np.ndarray:
        """World position of every joint (or of the joints ``names``) per frame, (F, J, 3)."""
        p = self.world_transforms()[..., :3, 3]
        if names is None:
            return p
        return p[:, [self.skeleton.index(n, "names") for n in names]]


class MarkerSet(NamedTuple):
    """Which joint each skin marker rides on, where, and which markers face each other.

    Attributes
    ----------
    names : tuple of str, length M
        Marker names ("l_knee_front", "l_toe" ...).
    joints : tuple of str, length M
        The joint whose frame each marker rides on.
    offsets : ndarray, shape (M, 3)
        Each marker's place in its joint's frame (metres; the joint centre is the origin).
    centres : tuple of str, length K
        The joints with a pair of markers across them.
    pairs : ndarray of int, shape (K, 2)
        For each of ``centres`` its (front, back) marker indices: opposite sides of the joint,
        so their midpoint is the joint centre.
    bones : ndarray of int, shape (B, 2)
        (parent, child) indices into ``centres``: each centre and its nearest ancestor among
        the centres, the segments whose lengths a marker-based skeleton should keep.
    """

    names: tuple[str, ...]
    joints: tuple[str, ...]
    offsets: np.ndarray
    centres: tuple[str, ...]
    pairs: np.ndarray
    bones: np.ndarray


def _world_transforms(skeleton: Skeleton, poses: np.ndarray, roots: np.ndarray) -> np.ndarray:
    W = forward_kinematics_vectorized(skeleton, poses)
    W[..., :3, 3] += (roots - skeleton.offsets[skeleton.root])[:, None, :]
    return W


# -- the walk --------------------------------------------------------------------------------
class _Legs(NamedTuple):
    thigh: float
    shin: float
    ankle_height: float


def _leg_lengths(skeleton: Skeleton) -> _Legs:
    need: tuple[str, ...] = (
        "pelvis",
        "spine",
        "chest",
        "l_shoulder",
        "r_shoulder",
        "l_elbow",
        "r_elbow",
    )
    for side in "lr":
        need += (f"{side}_hip", f"{side}_knee", f"{side}_ankle", f"{side}_toe")
    missing = [n for n in need if n not in skeleton.names]
    if missing:
        raise ValueError(
            f"`skeleton` must be humanoid-like (chapter 06's humanoid() joint names); it has no "
            f"{', '.join(repr(n) for n in missing[:4])}"
        )
    off = skeleton.offsets
    knee, ankle, toe = (off[skeleton.index(f"l_{n}")] for n in ("knee", "ankle", "toe"))
    if abs(knee[0]) + abs(knee[2]) > 1e-9 * abs(knee[1]) or knee[1] >= 0:
        raise ValueError("`skeleton` must have its knees straight below the hips at rest")
    if abs(ankle[0]) + abs(ankle[2]) > 1e-9 * abs(ankle[1]) or ankle[1] >= 0:
        raise ValueError("`skeleton` must have its ankles straight below the knees at rest")
    return _Legs(float(-knee[1]), float(-ankle[1]), float(max(-toe[1], 0.0)))


def _knee_bend(d: np.ndarray, legs: _Legs) -> np.ndarray:
    """Knee bend (rad) that puts the ankle at distance ``d`` from the hip (law of cosines)."""
    a, b = legs.thigh, legs.shin
    inner = np.arccos(np.clip((a * a + b * b - d * d) / (2 * a * b), -1.0, 1.0))
    return np.pi - inner


def _foot_tracks(
    phase: np.ndarray, cycle: np.ndarray, stance: float, stride: float, side_x: float, ground: float
) -> tuple[np.ndarray, np.ndarray]:
    """World ankle positions (F, 3) and foot pitch (F,) of one foot, from its gait phase."""
    swing = phase >= stance
    u = np.where(swing, (phase - stance) / (1.0 - stance), 0.0)
    # A stance of cycle c is centred on the hip's place at its mid-stance (z = v t): with the
    # cycle starting at phase 0, mid-stance is at (c + stance / 2) strides.
    planted = (cycle + stance / 2) * stride
    ease = 0.5 - 0.5 * np.cos(np.pi * u)
    z = planted + np.where(swing, stride * ease, 0.0)
    y = ground + np.where(swing, _LIFT * np.sin(np.pi * u), 0.0)  # lifts off at once
    pitch = np.where(swing, _TOE_DOWN * np.sin(np.pi * u) ** 2, 0.0)
    return np.stack([np.full_like(z, side_x), y, z], axis=-1), pitch


def _solve_leg(
    hip_world: np.ndarray,
    ankle_world: np.ndarray,
    pelvis_R: np.ndarray,
    foot_R: np.ndarray,
    legs: _Legs,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Hip Euler angles (F, 3), knee bend (F,), ankle Euler angles (F, 3) reaching the ankle
    targets with the foot turned to ``foot_R`` (closed form, vectorised over frames)."""
    w = np.einsum("fji,fj->fi", pelvis_R, ankle_world - hip_world)  # in the pelvis frame
    d = np.linalg.norm(w, axis=-1)
    k = _knee_bend(d, legs)
    py = -(legs.thigh + legs.shin * np.cos(k))  # ankle in the hip frame: (0, py, pz) then
    pz = -legs.shin * np.sin(k)  # turned sideways by Rz(c), then forward by Rx(a)
    c = np.arcsin(np.clip(w[:, 0] / -py, -1.0, 1.0))
    qy, qz = py * np.cos(c), pz
    a = np.arctan2(qy * w[:, 2] - qz * w[:, 1], qy * w[:, 1] + qz * w[:, 2])
    hip = np.stack([a, np.zeros_like(a), c], axis=-1)
    shin_R = pelvis_R @ matrix_from_euler(hip, "XYZ") @ matrix_from_angle("X", k)
    ankle = euler_from_matrix(np.swapaxes(shin_R, -1, -2) @ foot_R, "XYZ")
    return hip, k, ankle


def walk(
    n_steps: int = 4,
    stride: float = 1.0,
    cadence: float = 1.8,
    frame_time: float = 1 / 60,
    skeleton: Skeleton | None = None,
    stance: float = 0.6,
    skate: float = 0.0,
) -> Performance:
    """A procedural walk along +z with the stance foot planted on the ground.

    The gait cycle lasts T = 2 / cadence; the left foot's phase is φ = (t / T) mod 1 (the
    right's φ + 1/2), in stance for φ < ``stance``. The pelvis moves at v = stride / T, as
    high as both legs allow with their knees bent by at least 12° (a smooth minimum of the
    two legs' bounds): an inverted pendulum over the stance leg, whose knee stays at 12°
    through single support and bends a little more in double support, when both flat feet
    are down. Each leg is then solved in closed form (module docstring); the arms swing
    opposite to the legs.

    Parameters
    ----------
    n_steps : int
        Number of steps (half gait cycles); the clip has round(n_steps / cadence / frame_time)
        + 1 frames.
    stride : float
        Length of one stride (two steps: how far a foot moves per cycle), metres.
    cadence : float
        Steps per second.
    frame_time : float
        Seconds between frames.
    skeleton : Skeleton, optional
        A figure with chapter 06's :func:`~sandbox.kinematics.humanoid` joint names and legs
        straight down at rest (another body's proportions are fine); default ``humanoid()``.
    stance : float
        Fraction of the gait cycle a foot is on the ground, in [0.5, 0.8] (0.6 is typical:
        double support when both feet are down).
    skate : float
        Extra root travel, as a fraction of the true travel (0: none): with ``skate > 0`` the
        stance foot slides forward by ``skate * stance * stride`` over a whole stance.

    Returns
    -------
    Performance
        poses (F, n_dof), root_positions (F, 3), the skeleton and frame time.

    Raises
    ------
    ValueError
        ``n_steps`` not an integer >= 1; ``stride``, ``cadence`` or ``frame_time`` not
        positive; ``stance`` outside [0.5, 0.8]; ``skate`` outside [-0.5, 0.5]; a skeleton
        without the humanoid's joints; a stride too long for the legs; more than
        :data:`MAX_WALK_FRAMES` frames.

    Examples
    --------
    >>> perf = walk(n_steps=2, cadence=2.0, frame_time=0.05)
    >>> perf.poses.shape, perf.root_positions.shape
    ((21, 43), (21, 3))

    Taught in: chapters/09_motion_capture.ipynb
    """
    n_steps = check_int("n_steps", n_steps, low=1)
    stride = check_positive("stride", stride)
    cadence = check_positive("cadence", cadence)
    frame_time = check_positive("frame_time", frame_time)
    stance = bounded_in_range("stance", stance, 0.5, 0.8)
    skate = bounded_in_range("skate", skate, -0.5, 0.5)
    fig = humanoid() if skeleton is None else check_skeleton("skeleton", skeleton)
    legs = _leg_lengths(fig)
    span = n_steps / cadence
    if span / frame_time > MAX_WALK_FRAMES:
        raise ValueError(
            f"a walk of {n_steps} steps at cadence {cadence:g} with frame_time {frame_time:g} "
            f"has more than MAX_WALK_FRAMES = {MAX_WALK_FRAMES:,} frames; raise "
            "sandbox.mocap.performer.MAX_WALK_FRAMES on purpose"
        )
    F = int(round(span / frame_time)) + 1
    t = np.arange(F) * frame_time
    T = 2.0 / cadence
    cycles = t / T
    return _walk_frames(fig, legs, cycles, stride, stance, skate, frame_time)


def _walk_frames(
    fig: Skeleton,
    legs: _Legs,
    cycles: np.ndarray,
    stride: float,
    stance: float,
    skate: float,
    frame_time: float,
) -> Performance:
    off = fig.offsets
    rest_root = off[fig.root]
    a, b = legs.thigh, legs.shin
    reach = a + b
    straight = np.sqrt(a * a + b * b + 2 * a * b * np.cos(_KNEE_STANCE))
    phase_l = cycles % 1.0
    sway = _SWAY * np.cos(2 * np.pi * (phase_l - stance / 2))  # towards the left in its stance
    yaw = -_YAW * np.cos(2 * np.pi * phase_l)  # left hip forward at left heel strike
    pelvis_euler = np.stack([np.full_like(yaw, _TILT), yaw, np.zeros_like(yaw)], axis=-1)
    pelvis_R = matrix_from_euler(pelvis_euler, "XYZ")
    root = np.stack(
        [rest_root[0] + sway, np.zeros_like(sway), rest_root[2] + cycles * stride], axis=-1
    )
    feet, hips, heights = {}, {}, []
    for side, shift in (("l", 0.0), ("r", 0.5)):
        hip_off = off[fig.index(f"{side}_hip")]
        feet[side] = _foot_tracks(
            (cycles + shift) % 1.0,
            np.floor(cycles + shift) - shift,
            stance,
            stride,
            rest_root[0] + hip_off[0],
            legs.ankle_height,
        )
        feet[side][0][:, 2] += rest_root[2]
        hips[side] = np.einsum("fij,j->fi", pelvis_R, hip_off)  # hip from the root
        gap = root[:, [0, 2]] + hips[side][:, [0, 2]] - feet[side][0][:, [0, 2]]
        level = np.sqrt(np.maximum(straight**2 - (gap**2).sum(axis=-1), 0.0))
        # The highest root from which this leg, bent by _KNEE_STANCE, reaches its ankle.
        heights.append(feet[side][0][:, 1] + level - hips[side][:, 1])
    # The pelvis rides as high as both legs allow (an inverted pendulum over the stance leg),
    # a smooth minimum of the two bounds (never above either).
    root[:, 1] = -_SOFT * np.logaddexp(-heights[0] / _SOFT, -heights[1] / _SOFT)
    pose = np.zeros((cycles.size, fig.n_dof))
    pose[:, fig.dofs("pelvis")] = pelvis_euler
    for side in "lr":
        ankle, pitch = feet[side]
        hip_world = root + hips[side]
        if (np.linalg.norm(ankle - hip_world, axis=-1) > reach * (1 - 1e-9)).any():
            raise ValueError(
                f"`stride` = {stride:g} is too long for legs of reach {reach:.3g} "
                f"(stance {stance:g})"
            )
        hip, knee, foot = _solve_leg(
            hip_world, ankle, pelvis_R, matrix_from_angle("X", pitch), legs
        )
        pose[:, fig.dofs(f"{side}_hip")] = hip
        pose[:, fig.dofs(f"{side}_knee")] = knee[:, None]
        pose[:, fig.dofs(f"{side}_ankle")] = foot
    _swing_arms(fig, pose, phase_l, yaw)
    root[:, 2] = rest_root[2] + (1.0 + skate) * (root[:, 2] - rest_root[2])
    return Performance(fig, pose, root, frame_time)


def _swing_arms(fig: Skeleton, pose: np.ndarray, phase_l: np.ndarray, yaw: np.ndarray) -> None:
    """Arms swinging opposite to the legs, the chest turning against the pelvis (in place)."""
    swing = _ARM * np.cos(2 * np.pi * phase_l)  # left arm back when the left leg is forward
    for name in ("spine", "chest"):
        pose[:, fig.dofs(name)] = np.stack(
            [-_TILT / 2 * np.ones_like(yaw), -0.6 * yaw, 0 * yaw], -1
        )
    for side, sign in (("l", 1.0), ("r", -1.0)):
        arm = sign * swing
        pose[:, fig.dofs(f"{side}_shoulder")] = np.stack(
            [arm, np.zeros_like(arm), np.full_like(arm, sign * 0.08)], axis=-1
        )
        pose[:, fig.dofs(f"{side}_elbow")] = (0.35 - 0.2 * arm)[:, None]


# -- skin markers ----------------------------------------------------------------------------
def _marker_set(skeleton: Skeleton, thickness: float) -> MarkerSet:
    names: list[str] = []
    joints: list[str] = []
    offsets: list[tuple[float, float, float]] = []
    pairs = []
    for joint, radius in _PAIRED:
        r = radius * thickness
        pairs.append((len(names), len(names) + 1))
        for where, z in (("front", r), ("back", -r)):
            names.append(f"{joint}_{where}")
            joints.append(joint)
            offsets.append((0.0, 0.0, z))
    for side in "lr":
        names.append(f"{side}_toe")
        joints.append(f"{side}_toe")
        offsets.append((0.0, _TOE_MARKER * thickness, 0.0))
    centres = tuple(j for j, _ in _PAIRED)
    index = {skeleton.index(j): k for k, j in enumerate(centres)}
    bones = []
    for k, j in enumerate(centres):
        p = int(skeleton.parents[skeleton.index(j)])
        while p >= 0 and p not in index:
            p = int(skeleton.parents[p])
        if p >= 0:
            bones.append((index[p], k))
    return MarkerSet(
        tuple(names),
        tuple(joints),
        np.array(offsets),
        centres,
        np.array(pairs, dtype=int),
        np.array(bones, dtype=int),
    )


def skin_markers(performance: Performance, thickness: float = 1.0) -> tuple[np.ndarray, MarkerSet]:
    """World positions of skin markers on a performance, frame by frame, and their layout.

    Marker m rides on joint j(m) at offset o_m in that joint's frame:

    .. math::

        x_m(t) = R^w_{j(m)}(t)\\, o_m + x^w_{j(m)}(t),

    with the joint's world rotation and position from forward kinematics (all frames at
    once). A front and a back marker sit at radius r on either side of the pelvis, hips,
    knees, ankles, chest, head, shoulders, elbows and wrists (their midpoint is the joint
    centre); one sits on top of each toe.

    Parameters
    ----------
    performance : Performance
        From :func:`walk`, on a skeleton with the humanoid's joint names.
    thickness : float
        Scale of every marker radius (1: a lean adult, 0.03 to 0.12 m from the bone).

    Returns
    -------
    markers : ndarray, shape (F, M, 3)
        World marker positions (M = 32 for the humanoid).
    marker_set : MarkerSet
        Names, joints, offsets, the pairs across each joint and the bones between centres.
        The ground truth for scoring is ``performance.joint_positions(marker_set.centres)``.

    Raises
    ------
    ValueError
        Not a Performance, a skeleton without the marker joints, ``thickness`` not positive.

    Examples
    --------
    >>> markers, layout = skin_markers(walk(n_steps=1, frame_time=0.1))
    >>> markers.shape, layout.pairs.shape
    ((7, 32, 3), (15, 2))

    Taught in: chapters/09_motion_capture.ipynb
    """
    if not isinstance(performance, Performance):
        raise ValueError(f"`performance` must be a Performance; got {type(performance).__name__}")
    thickness = check_positive("thickness", thickness)
    skeleton = performance.skeleton
    layout = _marker_set(skeleton, thickness)
    W = performance.world_transforms()
    rider = [skeleton.index(j, "performance.skeleton") for j in layout.joints]
    Wm = W[:, rider]
    return np.einsum("fmij,mj->fmi", Wm[..., :3, :3], layout.offsets) + Wm[..., :3, 3], layout
