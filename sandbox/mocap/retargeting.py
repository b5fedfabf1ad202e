"""Retargeting: a captured motion played by a character with other proportions.

Captured joint rotations fit the performer's body; a character with longer legs or shorter
arms needs the motion adapted, under the constraints that made it look right: feet that stay
on the ground where they were planted, joints that do not bend past their limits (§17.4.2).
The classical recipe, in three steps:

1. copy every joint's local rotation to the joint of the same name (or as ``mapping`` says);
2. scale the root's travel, its height above the ground and its path over the ground, by
   the ratio of the two characters' leg lengths, :math:`r = \\ell_\\text{target} /
   \\ell_\\text{source}`, so that strides keep pace with the legs:

   .. math::

       x'_f = x_0 + r (x_f - x_0), \\qquad y'_f = g + r (y_f - g)

   (:math:`x` the ground-plane coordinates, :math:`g` the ground height);
3. enforce the constraints frame by frame with chapter 06's inverse kinematics
   (:func:`sandbox.kinematics.solve`): while a source foot was in contact with the ground
   (near it and slow), the target's foot is held at one point of the ground plane (where
   the copy put it on average over that contact) at the source foot's height above the
   ground (scaled by the ratio of the two feet's rest heights), and the poses are clamped to
   the target's joint limits (the solver keeps them there).

The bigger the change of proportions, the more the third step must bend the copied motion,
and the less of the original survives: :func:`retarget_errors` measures the constraint error
before and after enforcement as the legs grow or shrink, the section's point that large
changes break the motion.

Copying rotations needs two skeletons with the same rest pose. A real capture has its own
joint names, its own rest pose (often a T-pose, where the humanoid's arms hang down) and its
own units (centimetres): :func:`retarget_positions` retargets by positions instead. The
capture's world joint positions are scaled to the character's size by the ratio of leg
lengths (hip to knee to ankle, at the first frame), the ground put under the capture's lowest
ankle, and the character's joint angles fitted to them frame by frame by chapter 06's inverse
kinematics (:func:`sandbox.mocap.fit_poses`). Where the proportions differ (a shorter torso,
a longer thigh) the fit cannot meet every joint; its residuals say by how much.

Conventions: y up, the skeletons' length unit, radians; a skeleton's rest pose is its all-zero
pose; joints matched by name.

References
----------
Gleicher, M. (1998). Retargetting motion to new characters. SIGGRAPH '98, 33-42 (the
problem, and constraints enforced on the copied motion; here frame by frame rather than
over space and time at once).

Taught in: chapters/09_motion_capture.ipynb
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from types import MappingProxyType
from typing import Any, NamedTuple

import numpy as np
import numpy.typing as npt

from ..checks import as_finite_array, check_flag, check_positive
from ..kinematics import Goal, Skeleton, check_skeleton, humanoid, joint_positions, solve
from .bvh import BVH
from .clip import MotionClip
from .footskate import foot_contacts
from .joint_centres import fit_poses

__all__ = [
    "MAX_IK_FRAMES",
    "MIXAMO_TO_HUMANOID",
    "MOCAPBANK_TO_HUMANOID",
    "ConstraintErrors",
    "PositionRetarget",
    "RetargetSweep",
    "Retargeted",
    "leg_length",
    "retarget",
    "retarget_errors",
    "retarget_positions",
    "scaled_humanoid",
]

MAX_IK_FRAMES = 20_000
"""Most frames :func:`retarget` enforces by inverse kinematics in one call (one solve per
frame, milliseconds each); raise it (``sandbox.mocap.retargeting.MAX_IK_FRAMES``) on purpose,
or retarget a long clip in pieces (``clip.frames(...)``)."""

_LEG = ("knee", "ankle")
_ARM = ("elbow", "wrist", "hand")
_TORSO = ("spine", "chest", "neck", "head", "head_end", "l_shoulder", "r_shoulder")


def scaled_humanoid(leg: float = 1.0, arm: float = 1.0, torso: float = 1.0) -> Skeleton:
    """Chapter 06's humanoid with other proportions, standing on the ground at rest.

    ``leg`` scales the thighs and shins (the offsets of the knees and ankles), ``arm`` the
    upper arms, forearms and hands, ``torso`` the spine, neck and head and the shoulders'
    offsets from the chest. The hips, the feet and the joint limits stay as they are; the
    pelvis is raised or lowered so that the toes touch y = 0 at rest
    (:meth:`Skeleton.with_offsets`).

    Parameters
    ----------
    leg, arm, torso : float
        Positive scale factors (1 is :func:`sandbox.kinematics.humanoid`).

    Returns
    -------
    Skeleton

    Raises
    ------
    ValueError
        A scale that is not a finite positive number.

    Examples
    --------
    >>> tall = scaled_humanoid(leg=1.2)
    >>> round(leg_length(tall), 6), round(leg_length(scaled_humanoid()), 6)
    (1.12, 0.95)

    Taught in: chapters/09_motion_capture.ipynb
    """
    scales = {
        "leg": check_positive("leg", leg),
        "arm": check_positive("arm", arm),
        "torso": check_positive("torso", torso),
    }
    base = humanoid()
    offsets = np.array(base.offsets)
    for name in base.names:
        part = name.split("_", 1)[-1] if name[:2] in ("l_", "r_") else name
        for group, parts in (("leg", _LEG), ("arm", _ARM)):
            if part in parts:
                offsets[base.index(name)] *= scales[group]
        if name in _TORSO:
            offsets[base.index(name)] *= scales["torso"]
    offsets[base.root] = [0.0, leg_length(base.with_offsets(offsets)), 0.0]
    return base.with_offsets(offsets)


def leg_length(skeleton: Skeleton | MotionClip) -> float:
    """Height of the root above the skeleton's lowest joint in its rest pose.

    For a standing figure that is the length of its legs, from the pelvis to the soles: the
    measure by which :func:`retarget` scales the root's travel. The rest pose is the all-zero
    pose of a :class:`~sandbox.kinematics.Skeleton`, or the identity rotations of a
    :class:`MotionClip` (its offsets alone, :meth:`MotionClip.skeleton`).

    Parameters
    ----------
    skeleton : Skeleton or MotionClip

    Returns
    -------
    float
        In the skeleton's length unit; positive.

    Raises
    ------
    ValueError
        Not a Skeleton or a clip, or no joint below the root at rest.

    Examples
    --------
    >>> from sandbox.kinematics import humanoid
    >>> round(leg_length(humanoid()), 6)
    0.95

    Taught in: chapters/09_motion_capture.ipynb
    """
    skeleton = _rest_skeleton(skeleton)
    length = float(_rest_heights(skeleton)[skeleton.root])
    if not length > 0:
        raise ValueError(
            "`skeleton` must have a joint below its root at rest (a leg) to measure; the "
            f"lowest is {length:g} below it"
        )
    return length


def _rest_skeleton(skeleton: Skeleton | MotionClip) -> Skeleton:
    if isinstance(skeleton, MotionClip):
        return skeleton.skeleton()
    return check_skeleton("skeleton", skeleton)


def _rest_heights(skeleton: Skeleton) -> np.ndarray:
    """Height of every joint above the lowest one in the rest pose, shape (n,)."""
    at_origin = skeleton.with_root(np.zeros(3))
    heights = joint_positions(at_origin, np.zeros(skeleton.n_dof))[:, 1]
    return heights - heights.min()


class ConstraintErrors(NamedTuple):
    """How far a motion is from its constraints, per frame (or per case of a sweep).

    Attributes
    ----------
    foot_height : ndarray
        Largest vertical distance of a foot in contact from its height on the ground
        (the source's, scaled), skeleton units; 0 where no foot is in contact.
    foot_slide : ndarray
        Largest distance a foot in contact moved over the ground since the previous frame
        (when it was in contact then too), skeleton units.
    limit_violation : ndarray
        Largest amount by which a joint parameter lies beyond its limits, radians.
    """

    foot_height: np.ndarray
    foot_slide: np.ndarray
    limit_violation: np.ndarray


class Retargeted(NamedTuple):
    """What :func:`retarget` made.

    Attributes
    ----------
    clip : MotionClip
        The motion on the target skeleton.
    poses : ndarray, shape (F, n_dof)
        The target's poses (radians): after enforcement with ``enforce=True``, else the
        plain copy (the clip then holds the copied rotations themselves).
    root_positions : ndarray, shape (F, 3)
        The scaled root travel.
    contacts : ndarray of bool, shape (F, n_feet)
        Frames where each source foot was in contact with the ground.
    ratio : float
        Leg length of the target over the source's.
    before, after : ConstraintErrors
        Per frame (F,), for the copy and for the result.
    correction : ndarray, shape (F,)
        Largest change enforcement made to one parameter (radians), limits included.
    converged : ndarray of bool, shape (F,)
        Whether the solver met ``tol`` at each frame (True where it had nothing to do).
    """

    clip: MotionClip
    poses: np.ndarray
    root_positions: np.ndarray
    contacts: np.ndarray
    ratio: float
    before: ConstraintErrors
    after: ConstraintErrors
    correction: np.ndarray
    converged: np.ndarray


class RetargetSweep(NamedTuple):
    """The worst constraint error of each retargeting in :func:`retarget_errors`.

    Attributes
    ----------
    scales : ndarray, shape (S,)
        Leg scales of the targets.
    before, after : ConstraintErrors
        Each field of shape (S,): the largest value over the frames.
    correction : ndarray, shape (S,)
        Largest change enforcement made to one parameter (radians).
    """

    scales: np.ndarray
    before: ConstraintErrors
    after: ConstraintErrors
    correction: np.ndarray


def _sources(
    clip: MotionClip, target: Skeleton, mapping: Mapping[str, str] | None
) -> list[int | None]:
    """For each target joint, the index of the clip joint it copies (None: stays at rest)."""
    if mapping is None:
        mapping = {}
    if not isinstance(mapping, Mapping):
        raise ValueError(
            f"`mapping` must be a dict {{target joint: source joint}}; got {mapping!r}"
        )
    for name, source in mapping.items():
        target.index(name, "mapping")
        if source not in clip.names:
            raise ValueError(
                f"`mapping[{name!r}]` names {source!r}, not a joint of the clip; its joints: "
                f"{', '.join(clip.names[:12])}"
            )
    found = [mapping.get(name, name) for name in target.names]
    sources = [clip.names.index(n) if n in clip.names else None for n in found]
    if sources[target.root] is None:
        raise ValueError(
            f"the target's root {target.names[target.root]!r} must copy a joint of the clip: "
            "give its source in `mapping`"
        )
    return sources


def _runs(flags: np.ndarray) -> list[tuple[int, int]]:
    """(start, stop) of every run of True in a 1-d boolean array."""
    edges = np.diff(np.r_[0, flags.astype(int), 0])
    return list(zip(np.flatnonzero(edges == 1), np.flatnonzero(edges == -1), strict=True))


def _errors(
    feet: np.ndarray,
    goals: np.ndarray,
    contacts: np.ndarray,
    poses: np.ndarray,
    skeleton: Skeleton,
) -> ConstraintErrors:
    """Per-frame constraint errors of feet (F, k, 3) against goal heights (F, k)."""
    height = np.where(contacts, np.abs(feet[..., 1] - goals), 0.0).max(axis=1)
    step = np.zeros(contacts.shape)
    step[1:] = np.linalg.norm(np.diff(feet[..., [0, 2]], axis=0), axis=-1)
    both = contacts.copy()
    both[1:] &= contacts[:-1]
    both[0] = False
    slide = np.where(both, step, 0.0).max(axis=1)
    beyond = np.maximum(skeleton.lower - poses, poses - skeleton.upper)
    return ConstraintErrors(height, slide, np.maximum(beyond, 0.0).max(axis=1, initial=0.0))


def retarget(
    clip: MotionClip,
    target_skeleton: Skeleton,
    feet: Sequence[str] = ("l_ankle", "r_ankle"),
    ground: float = 0.0,
    enforce: bool = True,
    mapping: Mapping[str, str] | None = None,
    contact_height: float = 0.07,
    contact_speed: float = 0.15,
    tol: float = 1e-6,
    max_iter: int = 200,
) -> Retargeted:
    """Play ``clip`` on ``target_skeleton``: rotations copied, root travel scaled, constraints
    enforced by inverse kinematics.

    Each target joint takes the local rotation of the clip's joint of the same name (or of
    ``mapping[name]``; joints with neither stay at rest), read as chapter 06 parameters by
    :meth:`MotionClip.to_poses`. The root's travel is scaled by the ratio of leg lengths
    (:func:`leg_length`), its height above ``ground`` and its path from its first-frame
    place alike. With ``enforce``, the copied poses are clamped to the target's joint limits
    and, at every frame where a source foot was in contact (at most ``contact_height`` above
    the ground and at most ``contact_speed`` fast: :func:`sandbox.mocap.foot_contacts`),
    :func:`sandbox.kinematics.solve` moves that
    leg (the chain below the root) to put the foot at its planted point: fixed on the
    ground plane over the contact (where the copy put the foot, on average over it), at the
    source foot's height above the ground frame by frame, scaled by the ratio of the two
    feet's rest heights (1 for feet of the same size).

    Parameters
    ----------
    clip : MotionClip
        The source motion.
    target_skeleton : Skeleton
        The character (for example :func:`scaled_humanoid`); its root offset is not used.
    feet : sequence of str
        The target's foot joints (their sources found through ``mapping``).
    ground : float
        Height of the ground (y), for the source and the target.
    enforce : bool
        Enforce the constraints (False: the plain copy, for comparison).
    mapping : dict {target joint: source joint}, optional
        Sources of target joints whose names differ from the clip's.
    contact_height, contact_speed : float
        A source foot is in contact up to this height above the ground (skeleton units) and
        up to this speed (units per second); the defaults suit an ankle in metres.
    tol : float
        IK tolerance (skeleton units).
    max_iter : int
        IK iterations per frame.

    Returns
    -------
    Retargeted

    Raises
    ------
    ValueError
        Not a clip or a Skeleton, unknown feet or mapped joints, a target root with no
        source, non-positive thresholds or tolerance, ``enforce`` not a bool, more than
        :data:`MAX_IK_FRAMES` frames to enforce.

    References
    ----------
    Gleicher, M. (1998). Retargetting motion to new characters. SIGGRAPH '98, 33-42 (the
    problem, and constraints enforced after copying; here per frame, not over space-time).

    Examples
    --------
    >>> from sandbox.kinematics import humanoid
    >>> fig = humanoid()
    >>> still = MotionClip.from_poses(fig, np.zeros((3, fig.n_dof)), 1 / 30)
    >>> moved = retarget(still, scaled_humanoid(leg=1.2))
    >>> round(moved.ratio, 4), moved.root_positions[0].round(3).tolist()
    (1.1789, [0.0, 1.12, 0.0])

    Taught in: chapters/09_motion_capture.ipynb
    """
    if not isinstance(clip, MotionClip):
        raise ValueError(f"`clip` must be a MotionClip; got {type(clip).__name__}")
    target = check_skeleton("target_skeleton", target_skeleton)
    enforce = check_flag("enforce", enforce)
    ground = float(as_finite_array("ground", ground, ndim=0))
    contact_height = check_positive("contact_height", contact_height)
    contact_speed = check_positive("contact_speed", contact_speed)
    tol = check_positive("tol", tol)
    if isinstance(feet, str):
        feet = (feet,)
    foot = np.array([target.index(name, "feet") for name in feet], dtype=int)
    sources = _sources(clip, target, mapping)
    if enforce and clip.n_frames > MAX_IK_FRAMES:
        raise ValueError(
            f"enforcing {clip.n_frames:,} frames exceeds MAX_IK_FRAMES = {MAX_IK_FRAMES:,} "
            "(one IK solve per frame); retarget the clip in pieces (clip.frames(...)) or "
            "raise sandbox.mocap.retargeting.MAX_IK_FRAMES on purpose"
        )
    picked = [sources[k] for k in foot]
    if None in picked:
        missing = [target.names[k] for k in foot if sources[k] is None]
        raise ValueError(f"`feet` {missing} have no source joint in the clip: use `mapping`")
    picked_feet = [int(k) for k in picked if k is not None]

    # 1. rotations copied joint by joint (identity turns where there is no source)
    F = clip.n_frames
    q = np.broadcast_to(target.rest_rotations, (F, target.n_joints, 4)).copy()
    for j, s in enumerate(sources):
        if s is not None:
            q[:, j] = clip.rotations[:, s]
    # 2. the root's travel scaled by leg length
    ratio = leg_length(target) / leg_length(clip)
    roots = np.array(clip.root_positions)
    start = roots[0].copy()
    start[1] = ground
    roots = ratio * roots + (1.0 - ratio) * start
    copied = MotionClip(target.names, target.parents, target.offsets, roots, q, clip.frame_time)
    poses, _ = copied.to_poses(target)

    # where the feet must be: planted over each contact, at the source's height
    source_feet = clip.world_positions()[:, picked_feet]
    contacts = np.stack(
        [
            foot_contacts(source_feet[:, k], clip.frame_time, contact_height, contact_speed, ground)
            for k in range(len(foot))
        ],
        axis=1,
    )
    above = _rest_heights(clip.skeleton())[picked_feet]
    scale = np.where(above > 0, _rest_heights(target)[foot] / np.where(above > 0, above, 1), ratio)
    goals = copied.world_positions()[:, foot]
    copied_feet = goals.copy()
    goals[..., 1] = ground + scale * (source_feet[..., 1] - ground)
    for k in range(len(foot)):
        for a, b in _runs(contacts[:, k]):
            goals[a:b, k, ::2] = goals[a:b, k, ::2].mean(axis=0)
    before = _errors(copied_feet, goals[..., 1], contacts, poses, target)
    if not enforce:
        zero, done = np.zeros(F), np.ones(F, dtype=bool)
        return Retargeted(copied, poses, roots, contacts, ratio, before, before, zero, done)

    # 3. constraints: limits, then planted feet by IK (within the limits)
    solved = target.clamp(poses)
    converged = np.ones(F, dtype=bool)
    legs = [str(target.names[target.chain(k)[1]]) for k in foot]
    for f in np.flatnonzero(contacts.any(axis=1)):
        wanted = [
            Goal(target.names[k], position=goals[f, i], root=legs[i])
            for i, k in enumerate(foot)
            if contacts[f, i]
        ]
        frame = target.with_root(roots[f])
        solved[f], report = solve(frame, solved[f], wanted, tol=tol, max_iter=max_iter)
        converged[f] = report.converged
    result = MotionClip.from_poses(target, solved, clip.frame_time, roots)
    after = _errors(result.world_positions()[:, foot], goals[..., 1], contacts, solved, target)
    correction = np.abs(solved - poses).max(axis=1, initial=0.0)
    return Retargeted(result, solved, roots, contacts, ratio, before, after, correction, converged)


def retarget_errors(clip: MotionClip, scales: npt.ArrayLike, **options: Any) -> RetargetSweep:
    """The constraint error of retargeting ``clip`` onto ever more different legs.

    For each leg scale s the clip is retargeted (:func:`retarget`, with enforcement) onto
    ``scaled_humanoid(leg=s)``; the sweep keeps the worst error over the frames before and
    after enforcement, and the largest correction enforcement had to make. Near s = 1 the
    copy nearly fits and little changes; far from it the copy breaks its constraints more
    and enforcement must bend the motion further from the original.

    Parameters
    ----------
    clip : MotionClip
        A motion of chapter 06's humanoid (or one mapped onto it with ``mapping=``).
    scales : array-like, shape (S,)
        Positive leg scales, for example ``np.linspace(0.6, 1.6, 11)``.
    **options
        Passed to :func:`retarget` (``feet``, ``ground``, ``mapping``, thresholds ...).

    Returns
    -------
    RetargetSweep

    Raises
    ------
    ValueError
        Scales that are not a non-empty 1-d array of positive numbers; as :func:`retarget`.

    Examples
    --------
    >>> from sandbox.kinematics import humanoid
    >>> fig = humanoid()
    >>> still = MotionClip.from_poses(fig, np.zeros((2, fig.n_dof)), 1 / 30)
    >>> float(retarget_errors(still, [1.0, 1.5]).after.foot_height.max()) < 1e-6
    True

    Taught in: chapters/09_motion_capture.ipynb
    """
    values = as_finite_array("scales", scales, ndim=1)
    if values.size == 0 or (values <= 0).any():
        raise ValueError(f"`scales` must be positive leg scales, at least one; got {values}")
    if "enforce" in options:
        raise ValueError("`enforce` is not an option of retarget_errors: it reports both")
    runs = [retarget(clip, scaled_humanoid(leg=float(s)), **options) for s in values]

    def worst(which: str) -> ConstraintErrors:
        return ConstraintErrors(
            *(np.array([getattr(r, which)[k].max() for r in runs]) for k in range(3))
        )

    correction = np.array([r.correction.max() for r in runs])
    return RetargetSweep(values, worst("before"), worst("after"), correction)


MOCAPBANK_TO_HUMANOID: Mapping[str, str] = MappingProxyType(
    {
        "Hips": "pelvis",
        "Chest": "spine",
        "Chest2": "chest",
        "Neck": "neck",
        "Head": "head",
        "LeftShoulder": "l_shoulder",
        "LeftElbow": "l_elbow",
        "LeftWrist": "l_wrist",
        "RightShoulder": "r_shoulder",
        "RightElbow": "r_elbow",
        "RightWrist": "r_wrist",
        "LeftHip": "l_hip",
        "LeftKnee": "l_knee",
        "LeftAnkle": "l_ankle",
        "RightHip": "r_hip",
        "RightKnee": "r_knee",
        "RightAnkle": "r_ankle",
    }
)
"""Joints of the 18-joint capture ``mocapbank.bvh`` -> joints of chapter 06's humanoid.

{capture joint: humanoid joint}, read-only. A BVH joint sits where its bone starts, so a
name is matched by where the joint is at frame 0, not by its label alone: ``Chest`` (10 cm
above the hips) is the humanoid's ``spine``; ``Chest2``, the parent of the neck and collars,
its ``chest``; ``Neck`` starts at shoulder height, as the humanoid's ``neck`` does; the
capture's ``LeftShoulder`` is the shoulder ball joint (its ``LeftCollar``, a clavicle that
starts at the neck, has no humanoid counterpart and is left out).
"""

MIXAMO_TO_HUMANOID: Mapping[str, str] = MappingProxyType(
    {
        "mixamorig:Hips": "pelvis",
        "mixamorig:Spine": "spine",
        "mixamorig:Spine2": "chest",
        "mixamorig:Neck": "neck",
        "mixamorig:Head": "head",
        "mixamorig:HeadTop_End": "head_end",
        "mixamorig:LeftArm": "l_shoulder",
        "mixamorig:LeftForeArm": "l_elbow",
        "mixamorig:LeftHand": "l_wrist",
        "mixamorig:RightArm": "r_shoulder",
        "mixamorig:RightForeArm": "r_elbow",
        "mixamorig:RightHand": "r_wrist",
        "mixamorig:LeftUpLeg": "l_hip",
        "mixamorig:LeftLeg": "l_knee",
        "mixamorig:LeftFoot": "l_ankle",
        "mixamorig:LeftToeBase": "l_toe",
        "mixamorig:RightUpLeg": "r_hip",
        "mixamorig:RightLeg": "r_knee",
        "mixamorig:RightFoot": "r_ankle",
        "mixamorig:RightToeBase": "r_toe",
    }
)
"""Joints of the Mixamo rig (``freebvh.bvh``) -> joints of chapter 06's humanoid.

{capture joint: humanoid joint}, read-only; the fingers and eyes are left out. Mixamo names
its bones, not its joints: ``LeftShoulder`` is the clavicle (it starts beside the neck, left
out), ``LeftArm`` the upper arm, so the shoulder joint; ``LeftForeArm`` starts at the elbow,
``LeftHand`` at the wrist, ``LeftUpLeg`` at the hip, ``LeftLeg`` at the knee, ``LeftFoot`` at
the ankle. ``Spine2``, the parent of the neck and clavicles, is the humanoid's ``chest``
(``Spine1`` between them is left out).
"""

_LEG_CHAINS = (("l_hip", "l_knee", "l_ankle"), ("r_hip", "r_knee", "r_ankle"))


class PositionRetarget(NamedTuple):
    """What :func:`retarget_positions` made.

    Attributes
    ----------
    clip : MotionClip
        The motion on the character (its skeleton's names, offsets and rest rotations).
    poses : ndarray, shape (F, n_dof)
        The fitted poses (radians), within the character's joint limits.
    root_positions : ndarray, shape (F, 3)
        World position of the character's root per frame (the scaled capture root).
    scale : float
        Character units per capture unit: the ratio of the two leg lengths.
    residuals : ndarray, shape (F,)
        Largest distance between a fitted joint and its target per frame (character units):
        what inverse kinematics could not meet, mostly where the proportions differ.
    source_positions : ndarray, shape (F, K, 3)
        The targets: the capture's mapped joints scaled and put on the ground, in the order
        of ``mapping``; the root's is placed among the hips as the character's root is
        (:func:`retarget_positions`).
    """

    clip: MotionClip
    poses: np.ndarray
    root_positions: np.ndarray
    scale: float
    residuals: np.ndarray
    source_positions: np.ndarray


def _position_mapping(
    clip: MotionClip, skeleton: Skeleton, mapping: Mapping[str, str]
) -> tuple[list[int], list[str]]:
    """Clip joint indices and skeleton joint names of ``mapping``, checked."""
    if not isinstance(mapping, Mapping) or not mapping:
        raise ValueError(
            "`mapping` must be a non-empty dict {capture joint: character joint}; "
            f"got {mapping!r:.200}"
        )
    for source, name in mapping.items():
        if source not in clip.names:
            raise ValueError(
                f"`mapping` names {source!r}, not a joint of the clip; its joints: "
                f"{', '.join(clip.names[:12])}"
            )
        skeleton.index(name, f"mapping[{source!r}]")
    names = [str(n) for n in mapping.values()]
    if len(set(names)) != len(names):
        twice = sorted({n for n in names if names.count(n) > 1})
        raise ValueError(f"`mapping` must not send two joints to one; {twice} repeat")
    missing = [n for chain in _LEG_CHAINS for n in chain if n not in names]
    root = skeleton.names[skeleton.root]
    if root not in names:
        missing.insert(0, root)
    if missing:
        raise ValueError(
            f"`mapping` must give the character's root and legs a capture joint (they place "
            f"the root and measure the scale); missing: {', '.join(missing)}"
        )
    return [clip.index(s) for s in mapping], names


def _hip_frames(points: np.ndarray, hips: tuple[int, int], spine: int) -> np.ndarray:
    """Midpoints and frames of the hips, (..., 4, 3): the midpoint of the two hips, then
    the unit axes x (right hip to left hip), y (towards the spine, square to x), z = x × y."""
    left, right = points[..., hips[0], :], points[..., hips[1], :]
    mid = 0.5 * (left + right)
    x = left - right
    x /= np.linalg.norm(x, axis=-1, keepdims=True)
    up = points[..., spine, :] - mid
    y = up - (up * x).sum(axis=-1, keepdims=True) * x
    y /= np.linalg.norm(y, axis=-1, keepdims=True)
    return np.stack([mid, x, y, np.cross(x, y)], axis=-2)


def _chain_length(points: np.ndarray) -> float:
    """Length of the polyline through points (n, 3)."""
    return float(np.linalg.norm(np.diff(points, axis=0), axis=-1).sum())


def retarget_positions(
    clip: MotionClip | BVH,
    mapping: Mapping[str, str],
    skeleton: Skeleton | None = None,
    frames: slice | None = None,
) -> PositionRetarget:
    """Play a capture with other joint names, rest pose and units on a character, by
    fitting the character's joints to the capture's scaled joint positions.

    With :math:`s = \\ell_\\text{character} / \\ell_\\text{capture}`, the ratio of the leg
    lengths (hip to knee to ankle, the mean of both legs; the capture's at its first frame,
    the character's at rest), every mapped capture joint :math:`p` becomes the target

    .. math::

        x' = s\\,x, \\qquad z' = s\\,z, \\qquad y' = s\\,(y - y_a) + h_a,

    where :math:`y_a` is the height of the capture's lower ankle at its first frame and
    :math:`h_a` the character's ankle height above the ground at rest: the root's travel is
    scaled with the body, and the capture's ground goes under the character's feet. A
    capture's root joint need not sit where the character's does among its hips (mocapbank's
    ``Hips`` is level with its hip joints, the humanoid's pelvis 5 cm above them), so the
    root's target is not the capture's root itself but the point that has the character's
    rest place in the frame of the capture's hips: the midpoint of the two hips, x towards
    the left hip, y towards the root's other mapped child (the spine), square to x. The
    character's root is put on that target and its joint angles fitted to the others frame by
    frame (:func:`sandbox.mocap.fit_poses`, chapter 06's damped least squares, each frame
    started from the previous one). Positions, not rotations, are matched, so the two rest
    poses may differ (a T-pose capture on a figure whose arms hang down).

    Parameters
    ----------
    clip : MotionClip or BVH
        The capture (a BVH is converted by :meth:`BVH.to_clip`).
    mapping : dict {capture joint: character joint}
        For example :data:`MOCAPBANK_TO_HUMANOID`; it must reach the character's root and
        both legs (``l_hip``, ``l_knee``, ``l_ankle`` and the right ones).
    skeleton : Skeleton, optional
        The character, with chapter 06's humanoid leg names; default
        :func:`sandbox.kinematics.humanoid`.
    frames : slice, optional
        The frames to fit (``slice(None, None, 2)``: every second one, half the time); the
        scale and the ground are always measured at the clip's frame 0, so pieces of one
        clip line up. Default: all.

    Returns
    -------
    PositionRetarget
        Its clip's frame time is the capture's times the slice's step.

    Raises
    ------
    ValueError
        Not a clip, BVH or Skeleton; a mapping that names an unknown joint, sends two
        joints to one, misses the root or a leg joint, or has hips that coincide; ``frames``
        not a slice, selecting nothing or stepping backwards; as
        :func:`sandbox.mocap.fit_poses` (more than its frame limit).

    Examples
    --------
    A capture in centimetres of the humanoid at rest, its names prefixed:

    >>> from sandbox.kinematics import humanoid
    >>> fig = humanoid()
    >>> cm = fig.with_offsets(100 * np.asarray(fig.offsets))
    >>> still = MotionClip.from_poses(cm, np.zeros((2, cm.n_dof)), 1 / 30)
    >>> still = MotionClip(["cap_" + n for n in still.names], still.parents, still.offsets,
    ...                    still.root_positions, still.rotations, still.frame_time)
    >>> out = retarget_positions(still, {"cap_" + n: n for n in fig.names})
    >>> round(out.scale, 6), out.root_positions[0].round(6).tolist()
    (0.01, [0.0, 0.95, 0.0])

    Taught in: chapters/09_motion_capture.ipynb
    """
    if isinstance(clip, BVH):
        clip = clip.to_clip()
    if not isinstance(clip, MotionClip):
        raise ValueError(f"`clip` must be a MotionClip or a BVH; got {type(clip).__name__}")
    target = humanoid() if skeleton is None else check_skeleton("skeleton", skeleton)
    sources, names = _position_mapping(clip, target, mapping)
    if frames is None:
        frames = slice(None)
    if not isinstance(frames, slice):
        raise ValueError(f"`frames` must be a slice, such as slice(0, 100, 2); got {frames!r}")
    picked = range(clip.n_frames)[frames]
    if len(picked) == 0 or picked.step < 0:
        raise ValueError(
            f"`frames` must select at least one of the {clip.n_frames} frames, forwards; "
            f"got {frames!r}"
        )

    world = clip.world_positions()
    first = world[0]
    legs = [[sources[names.index(n)] for n in chain] for chain in _LEG_CHAINS]
    rest = joint_positions(target, target.rest_pose())
    ours = [[target.index(n) for n in chain] for chain in _LEG_CHAINS]
    scale = float(
        np.mean([_chain_length(rest[c]) for c in ours])
        / np.mean([_chain_length(first[c]) for c in legs])
    )
    ankles = [chain[-1] for chain in legs]
    ankle_height = float(_rest_heights(target)[[c[-1] for c in ours]].mean())
    goals = scale * world[np.asarray(picked)][:, sources]
    goals[..., 1] += ankle_height - scale * float(first[ankles, 1].min())

    # the root's target: at the character's place relative to the capture's hips and
    # spine (a capture's root joint need not sit where the character's does among its hips)
    spines = [
        names.index(n)
        for j, n in enumerate(target.names)
        if target.parents[j] == target.root and n in names and n not in ("l_hip", "r_hip")
    ]
    if spines:
        hips = (names.index("l_hip"), names.index("r_hip"))
        at_rest = _hip_frames(rest[[target.index(n) for n in names]], hips, spines[0])
        place = at_rest[1:] @ (rest[target.root] - at_rest[0])
        with np.errstate(invalid="ignore", divide="ignore"):
            moving = _hip_frames(goals, hips, spines[0])
        if not np.isfinite(moving).all():
            raise ValueError(
                "`mapping`: the capture's joints mapped to l_hip and r_hip coincide, or line "
                "up with the spine, at some frame: no frame of the hips to place the root in"
            )
        k_root = names.index(target.names[target.root])
        goals[:, k_root] = moving[:, 0] + np.einsum("fij,i->fj", moving[:, 1:], place)

    fit = fit_poses(target, goals, names)
    frame_time = clip.frame_time * picked.step
    moved = MotionClip.from_poses(target, fit.poses, frame_time, fit.root_positions)
    return PositionRetarget(moved, fit.poses, fit.root_positions, scale, fit.residuals, goals)
