"""BVH files: the Biovision Hierarchy format that motion-capture systems write, read and written.

A capture session ends as joint angles sampled frame by frame (§17.4.2); the BVH format
stores them as plain text in two parts. HIERARCHY declares the skeleton: each ``ROOT`` or
``JOINT`` has a name, an ``OFFSET`` from its parent (the bone, in the file's length unit) and
the ``CHANNELS`` the motion gives it, nested in braces; an ``End Site`` gives the tip of a
last bone. MOTION holds ``Frames:``, ``Frame Time:`` (seconds) and one line of numbers per
frame, every joint's channels in file order. Rotations are in degrees in the file, and the
order in which a joint lists its rotation channels is the order of its intrinsic Euler turns:
``Zrotation Xrotation Yrotation`` means the local rotation

.. math::

    R_j = R_z(\\theta_1)\\, R_x(\\theta_2)\\, R_y(\\theta_3)

acting on column vectors. Position channels, when a joint has them, give its translation in
its parent's frame and replace its offset (for a root: its world position), as common BVH
readers do. World positions follow by forward kinematics,
:math:`x^w_j = x^w_{p(j)} + R^w_{p(j)} t_j` and :math:`R^w_j = R^w_{p(j)} R_j`.

Read (:func:`read_bvh`) case-insensitively, with rotation-first root channels, several roots,
``End Site`` with or without a name and any rotation order per joint; a malformed file gets a
``ValueError`` with the line number and what was expected there. Written
(:func:`write_bvh`, :meth:`BVH.to_text`) back to the same hierarchy and numbers. A one-root
file converts to a :class:`~sandbox.mocap.MotionClip` (:meth:`BVH.to_clip`) and a clip to a
BVH (:func:`bvh_from_clip`).

Conventions: the file's axes and length unit (y up in both sample files); degrees in
``motion`` as in the file, radians and quaternions [s, x, y, z] everywhere else.

References
----------
Meredith, M. and Maddock, S. (2001). Motion capture file formats explained. Department of
Computer Science, University of Sheffield, technical report CS-01-11.

Taught in: chapters/09_motion_capture.ipynb
"""

from __future__ import annotations

import io
import os
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import numpy.typing as npt

from ..checks import as_finite_array, check_choice, check_int, check_positive
from ..rotations import (
    EULER_ORDERS,
    euler_from_quat,
    quat_from_euler,
    quat_multiply,
    quat_rotate,
    unwrap_euler,
)
from ._bvh_parse import channel_name, parse_bvh
from .clip import MotionClip

__all__ = [
    "BVH",
    "EXAMPLE_BVH",
    "MAX_BVH_FRAMES",
    "MAX_BVH_JOINTS",
    "bvh_from_clip",
    "read_bvh",
    "write_bvh",
]

MAX_BVH_FRAMES = 1_000_000
"""Most frames a BVH may hold; raise it (``sandbox.mocap.bvh.MAX_BVH_FRAMES``) on purpose."""

MAX_BVH_JOINTS = 1_000
"""Most joints a BVH may declare; raise it (``sandbox.mocap.bvh.MAX_BVH_JOINTS``) on purpose."""

EXAMPLE_BVH = """HIERARCHY
ROOT hip
{
  OFFSET 0 1 0
  CHANNELS 4 Xposition Yposition Zposition Zrotation
  JOINT knee
  {
    OFFSET 0 -0.5 0
    CHANNELS 0
    End Site
    {
      OFFSET 0 -0.5 0
    }
  }
}
MOTION
Frames: 2
Frame Time: 0.1
0 1 0 0
1 1 0 90
"""
"""A two-joint BVH text (a hip that slides along x and turns about z, a knee below it) for
examples and experiments: ``read_bvh(EXAMPLE_BVH)``."""

_AXES = "XYZ"


def _depth_first(parents: Sequence[int]) -> tuple[list[int], list[list[int]]]:
    """Joints in depth-first order (each root's tree in turn, children in index order), and
    every joint's children."""
    children: list[list[int]] = [[] for _ in parents]
    roots: list[int] = []
    for j, p in enumerate(parents):
        (roots if p < 0 else children[p]).append(j)
    order: list[int] = []
    stack = roots[::-1]
    while stack:
        j = stack.pop()
        order.append(j)
        stack.extend(children[j][::-1])
    return order, children


def _check_names(joints: Sequence[str]) -> tuple[str, ...]:
    names = tuple(joints)
    bad = [n for n in names if not isinstance(n, str) or not n or n.split() != [n] or n in "{}"]
    if not names or bad:
        raise ValueError(
            f"`joints` must be non-empty names without spaces or braces; got {list(names)[:5]!r}"
        )
    if len(set(names)) != len(names):
        repeated = sorted({n for n in names if names.count(n) > 1})
        raise ValueError(f"`joints` must be unique; {repeated[:5]} repeat")
    return names


def _check_parents(parents: npt.ArrayLike, J: int) -> np.ndarray:
    tree = np.asarray(parents)
    if tree.shape != (J,) or not np.issubdtype(tree.dtype, np.integer):
        raise ValueError(f"`parents` must be {J} integer indices (-1 for a root); got {parents!r}")
    tree = tree.astype(int)
    if (
        tree[0] >= 0
        or (tree < -1).any()
        or (tree >= np.arange(J)).any()
        or _depth_first(tree.tolist())[0] != [*range(J)]
    ):
        raise ValueError(
            "`parents` must list the joints depth first, as a BVH file nests them (a root "
            f"first, every joint right after its parent's earlier children); got {tree.tolist()}"
        )
    return tree


def _check_sites(name: str, sites: npt.ArrayLike) -> np.ndarray:
    arr = as_finite_array(name, sites)
    if arr.size % 3 or arr.ndim > 2 or (arr.ndim == 2 and arr.shape[1] != 3):
        raise ValueError(f"`{name}` must have shape (k, 3); got shape {arr.shape}")
    return arr.reshape(-1, 3)


def _rotation_plan(name: str, channels: tuple[str, ...]) -> tuple[str, list[int]]:
    """The Euler order of a joint's rotation channels and the positions of its three angles
    among its channels (-1: a missing turn, angle 0), e.g. ("ZXY", [3, 4, 5])."""
    turns = [(k, c[0]) for k, c in enumerate(channels) if c.endswith("rotation")]
    axes = "".join(a for _, a in turns)
    if len(axes) == 3 and axes in EULER_ORDERS:
        return axes, [k for k, _ in turns]
    if len(axes) < 3 and len(set(axes)) == len(axes):
        rest = [a for a in _AXES if a not in axes]
        return axes + "".join(rest[: 3 - len(axes)]), [k for k, _ in turns] + [-1] * (3 - len(axes))
    raise ValueError(
        f"joint {name!r}: rotation channels {' '.join(c for c in channels if 'rot' in c)} "
        f"are not an Euler order (at most three turns, as one of {', '.join(EULER_ORDERS)})"
    )


class BVH:
    """A BVH file's skeleton and motion, as in the file: joints, offsets, channels, frames.

    Parameters
    ----------
    joints : sequence of str
        Joint names in file order (End Sites are not joints), without spaces.
    parents : array-like of int, shape (J,)
        Parent index of each joint, -1 for a root, in the file's depth-first order.
    offsets : array-like, shape (J, 3)
        Each joint's OFFSET from its parent (a root's from the origin), the file's units.
    channels : sequence of J sequences of str
        Each joint's channel names in the order of its motion columns, any letter case
        (kept as ``Xposition`` ... ``Zrotation``): at most one position channel per axis and
        at most three rotation channels forming an Euler order.
    frame_time : float
        Seconds between two frames.
    motion : array-like, shape (F, C)
        One row per frame, every joint's channels in turn (C channels in all); positions in
        the file's units, rotations in degrees.
    end_sites : sequence of J array-likes of shape (k, 3), optional
        The End Site offsets below each joint (default none).

    Attributes
    ----------
    joints : tuple of str
    parents : ndarray of int, shape (J,)
    offsets : ndarray, shape (J, 3)
    channels : tuple of tuple of str
    frame_time : float
    motion : ndarray, shape (F, C)
    end_sites : tuple of ndarray, each (k, 3)
    n_frames, n_joints : int
    roots : list of int
        Indices of the root joints.

    Raises
    ------
    ValueError
        Repeated or empty names, parents out of depth-first order, unknown channel names,
        channels that are no Euler order, shapes that disagree (naming the array), NaN or
        infinity, a frame time <= 0, more than :data:`MAX_BVH_FRAMES` frames or
        :data:`MAX_BVH_JOINTS` joints.

    Examples
    --------
    >>> bvh = BVH(["hip", "knee"], [-1, 0], [[0, 1, 0], [0, -0.5, 0]],
    ...           [["Xposition", "Yposition", "Zposition", "Zrotation", "Xrotation",
    ...             "Yrotation"], ["Xrotation"]], 1 / 30, [[0, 1, 0, 90, 0, 0, 0]])
    >>> np.round(bvh.world_positions(), 12).tolist()
    [[[0.0, 1.0, 0.0], [0.5, 1.0, 0.0]]]

    Taught in: chapters/09_motion_capture.ipynb
    """

    def __init__(
        self,
        joints: Sequence[str],
        parents: npt.ArrayLike,
        offsets: npt.ArrayLike,
        channels: Sequence[Sequence[str]],
        frame_time: float,
        motion: npt.ArrayLike,
        end_sites: Sequence[npt.ArrayLike] | None = None,
    ) -> None:
        self.joints = _check_names(joints)
        J = check_int("number of joints", len(self.joints), 1, MAX_BVH_JOINTS,
                      "; raise sandbox.mocap.bvh.MAX_BVH_JOINTS to allow more")  # fmt: skip
        self.parents = _check_parents(parents, J)
        self.offsets = as_finite_array("offsets", offsets)
        if self.offsets.shape != (J, 3):
            raise ValueError(f"`offsets` must have shape ({J}, 3); got {self.offsets.shape}")
        self.channels = self._check_channels(channels)
        self.frame_time = float(check_positive("frame_time", frame_time))
        C = sum(len(c) for c in self.channels)
        self.motion = as_finite_array("motion", motion, ndim=2)
        if self.motion.shape[1:] != (C,):
            raise ValueError(
                f"`motion` must have {C} columns (one per channel); got shape {self.motion.shape}"
            )
        check_int("number of frames", self.motion.shape[0], 1, MAX_BVH_FRAMES,
                      "; raise sandbox.mocap.bvh.MAX_BVH_FRAMES to allow more")  # fmt: skip
        sites = [np.empty((0, 3))] * J if end_sites is None else list(end_sites)
        if len(sites) != J:
            raise ValueError(f"`end_sites` must hold one array per joint ({J}); got {len(sites)}")
        self.end_sites = tuple(_check_sites(f"end_sites[{j}]", s) for j, s in enumerate(sites))
        self._starts = np.cumsum([0] + [len(c) for c in self.channels])
        self._plans = [
            _rotation_plan(n, c) for n, c in zip(self.joints, self.channels, strict=True)
        ]
        self.roots = [j for j in range(J) if self.parents[j] < 0]
        for arr in (self.parents, self.offsets, self.motion, *self.end_sites):
            arr.flags.writeable = False

    @staticmethod
    def _check_channels(channels: Sequence[Sequence[str]]) -> tuple[tuple[str, ...], ...]:
        kept = []
        for j, names in enumerate(channels):
            if isinstance(names, str):
                raise ValueError(f"`channels[{j}]` must be a sequence of names; got {names!r}")
            spelled = tuple(channel_name(c) for c in names)
            if None in spelled:
                raise ValueError(
                    f"`channels[{j}]` must name channels Xposition ... Zrotation (any case); "
                    f"got {list(names)!r}"
                )
            moves = [c for c in spelled if c and c.endswith("position")]
            if len(set(moves)) != len(moves):
                raise ValueError(f"`channels[{j}]` repeats a position channel: {list(names)!r}")
            kept.append(tuple(c for c in spelled if c))
        return tuple(kept)

    # -- sizes ------------------------------------------------------------------------------
    @property
    def n_frames(self) -> int:
        return int(self.motion.shape[0])

    @property
    def n_joints(self) -> int:
        return len(self.joints)

    def index(self, name: str) -> int:
        """Index of the joint ``name`` (a clear error naming the joints if there is none)."""
        if name not in self.joints:
            raise ValueError(
                f"no joint {name!r} in this BVH; its joints: {', '.join(self.joints[:12])}"
                + (" ..." if self.n_joints > 12 else "")
            )
        return self.joints.index(name)

    def _moving_joints(self) -> list[int]:
        """Non-root joints with position channels (bones whose length is animated)."""
        return [
            j
            for j, c in enumerate(self.channels)
            if self.parents[j] >= 0 and any(n.endswith("position") for n in c)
        ]

    # -- the motion as rotations and translations -----------------------------------------
    def local_motion(self) -> tuple[np.ndarray, np.ndarray]:
        """Every joint's translation and rotation relative to its parent, at every frame.

        A position channel replaces that axis of the joint's offset; missing rotation
        channels are turns of 0. Euler angles are converted with
        :func:`~sandbox.rotations.quat_from_euler` in the order the channels are written.

        Returns
        -------
        translations : ndarray, shape (F, J, 3)
            The file's units.
        rotations : ndarray, shape (F, J, 4)
            Unit quaternions [s, x, y, z] (intrinsic turns in channel order).
        """
        F, J = self.n_frames, self.n_joints
        padded = np.concatenate([self.motion, np.zeros((F, 1))], axis=1)  # column -1: zero
        translations = np.array(np.broadcast_to(self.offsets, (F, J, 3)))
        groups: dict[str, tuple[list[int], list[list[int]]]] = {}
        for j, (order, picks) in enumerate(self._plans):
            start = int(self._starts[j])
            for k, c in enumerate(self.channels[j]):
                if c.endswith("position"):
                    translations[:, j, _AXES.index(c[0])] = self.motion[:, start + k]
            group = groups.setdefault(order, ([], []))
            group[0].append(j)
            group[1].append([start + k if k >= 0 else -1 for k in picks])
        rotations = np.empty((F, J, 4))
        for order, (members, columns) in groups.items():
            rotations[:, members] = quat_from_euler(padded[:, columns], order, degrees=True)
        return translations, rotations

    # -- conversions ------------------------------------------------------------------------
    def to_clip(self) -> MotionClip:
        """The motion as a :class:`~sandbox.mocap.MotionClip` (one root required).

        The root's translation (its position channels, or its offset) becomes
        ``root_positions``; each joint's Euler channels become its local quaternion
        (:meth:`local_motion`).

        Raises
        ------
        ValueError
            Several roots, or a non-root joint with position channels (a clip keeps every
            bone's length fixed, so it cannot hold a bone animated in length).

        Examples
        --------
        >>> bvh = read_bvh(EXAMPLE_BVH)
        >>> bvh.to_clip()
        MotionClip(2 joints, 2 frames at 10 fps, root 'hip')
        """
        if len(self.roots) != 1:
            names = ", ".join(self.joints[r] for r in self.roots)
            raise ValueError(f"a MotionClip has one root; this BVH has {len(self.roots)} ({names})")
        moving = self._moving_joints()
        if moving:
            raise ValueError(
                f"joint {self.joints[moving[0]]!r} has position channels: a MotionClip keeps "
                "fixed bone offsets, so it cannot hold a bone whose offset changes per frame "
                "(world_positions() still computes such a file)"
            )
        translations, rotations = self.local_motion()
        return MotionClip(
            self.joints, self.parents, self.offsets, translations[:, 0], rotations, self.frame_time
        )

    def world_positions(self) -> np.ndarray:
        """World position of every joint at every frame, shape (F, J, 3), the file's units.

        Forward kinematics over all frames at once: the clip's (:meth:`to_clip`) when the
        file has one root and fixed bones, otherwise the same recursion over
        :meth:`local_motion` with each root placed by its own translation.

        Examples
        --------
        >>> np.round(read_bvh(EXAMPLE_BVH).world_positions()[1], 12).tolist()
        [[1.0, 1.0, 0.0], [1.5, 1.0, 0.0]]
        """
        if len(self.roots) == 1 and not self._moving_joints():
            return self.to_clip().world_positions()
        translations, rotations = self.local_motion()
        world_q = rotations.copy()
        world_x = translations.copy()
        for j in range(self.n_joints):  # parents come first
            p = self.parents[j]
            if p >= 0:
                world_x[:, j] = world_x[:, p] + quat_rotate(world_q[:, p], translations[:, j])
                world_q[:, j] = quat_multiply(world_q[:, p], rotations[:, j])
        return world_x

    # -- text -------------------------------------------------------------------------------
    def to_text(self, precision: int = 6) -> str:
        """The BVH file's text: offsets and motion with ``precision`` decimals.

        Joints are written in their order, each joint's End Sites after its child joints;
        channels in the kept spelling, indented by tabs.

        Examples
        --------
        >>> text = read_bvh(EXAMPLE_BVH).to_text(precision=1)
        >>> print(text, end="")  # doctest: +NORMALIZE_WHITESPACE
        HIERARCHY
        ROOT hip
        {
            OFFSET 0.0 1.0 0.0
            CHANNELS 4 Xposition Yposition Zposition Zrotation
            JOINT knee
            {
                OFFSET 0.0 -0.5 0.0
                CHANNELS 0
                End Site
                {
                    OFFSET 0.0 -0.5 0.0
                }
            }
        }
        MOTION
        Frames: 2
        Frame Time: 0.1
        0.0 1.0 0.0 0.0
        1.0 1.0 0.0 90.0
        """
        digits = check_int("precision", precision, 0, 17)

        def numbers(values: np.ndarray) -> str:
            return " ".join(f"{v:.{digits}f}" for v in values)

        out = ["HIERARCHY"]
        children = _depth_first(self.parents.tolist())[1]
        # what is left to write, last first: (kind, joint, End Site index, depth)
        stack = [("joint", r, 0, 0) for r in self.roots[::-1]]
        while stack:
            kind, j, k, depth = stack.pop()
            pad = "\t" * depth
            if kind == "close":
                out.append(pad + "}")
            elif kind == "end":
                site = numbers(self.end_sites[j][k])
                out += [pad + "End Site", pad + "{", f"{pad}\tOFFSET {site}", pad + "}"]
            else:
                chans = self.channels[j]
                out += [
                    f"{pad}{'ROOT' if self.parents[j] < 0 else 'JOINT'} {self.joints[j]}",
                    pad + "{",
                    f"{pad}\tOFFSET {numbers(self.offsets[j])}",
                    f"{pad}\tCHANNELS {len(chans)}" + "".join(" " + c for c in chans),
                ]
                stack.append(("close", j, 0, depth))
                stack += [("end", j, k, depth + 1) for k in range(len(self.end_sites[j]))][::-1]
                stack += [("joint", c, 0, depth + 1) for c in children[j][::-1]]
        out += ["MOTION", f"Frames: {self.n_frames}", f"Frame Time: {self.frame_time:.10g}"]
        buffer = io.StringIO()
        np.savetxt(buffer, self.motion, fmt=f"%.{digits}f", delimiter=" ")
        return "\n".join(out) + "\n" + buffer.getvalue()

    def __repr__(self) -> str:
        return (
            f"BVH({self.n_joints} joints, {self.n_frames} frames at "
            f"{1.0 / self.frame_time:.4g} fps, root {self.joints[0]!r})"
        )


def read_bvh(source: str | os.PathLike[str]) -> BVH:
    """Read a BVH file: its path, or its text.

    Keywords and channel names are read in any letter case; a root may list its rotation
    channels before its position channels; a file may hold several roots; an End Site may
    carry a name (not kept); a joint may have position channels.

    Parameters
    ----------
    source : str or path-like
        A path, or the file's text (a string that starts with HIERARCHY or spans lines).

    Returns
    -------
    BVH

    Raises
    ------
    ValueError
        No such file, or a malformed file: the message starts with the line number and says
        what was expected there (a missing brace, an unknown keyword, a channel count that
        disagrees with the frame lines, a value that is not a finite number, a Frames count
        that disagrees with the lines); more than :data:`MAX_BVH_FRAMES` frames or
        :data:`MAX_BVH_JOINTS` joints.

    Examples
    --------
    >>> bvh = read_bvh(EXAMPLE_BVH)
    >>> bvh.joints, bvh.parents.tolist(), bvh.channels[0]
    (('hip', 'knee'), [-1, 0], ('Xposition', 'Yposition', 'Zposition', 'Zrotation'))
    >>> read_bvh(EXAMPLE_BVH.replace("JOINT", "JIONT"))  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ValueError: line 6: expected JOINT, End Site or '}' inside joint 'hip' ...; got 'JIONT'

    Taught in: chapters/09_motion_capture.ipynb
    """
    if isinstance(source, str) and ("\n" in source or source.lstrip()[:9].upper() == "HIERARCHY"):
        text = source
    elif isinstance(source, (str, os.PathLike)):
        path = Path(source)
        if not path.is_file():
            raise ValueError(f"`source` must be a BVH file's path or its text; no file {path}")
        text = path.read_text(encoding="utf-8-sig")
    else:
        raise ValueError(f"`source` must be a path or a BVH text; got {type(source).__name__}")
    tree, frame_time, motion = parse_bvh(text, MAX_BVH_JOINTS, MAX_BVH_FRAMES)
    return BVH(
        tree.joints, tree.parents, tree.offsets, tree.channels, frame_time, motion,
        [np.array(s, dtype=float).reshape(-1, 3) for s in tree.end_sites],
    )  # fmt: skip


def write_bvh(bvh: BVH, path: str | os.PathLike[str], precision: int = 6) -> None:
    """Write ``bvh`` to the file ``path`` (:meth:`BVH.to_text`, ``precision`` decimals).

    Reading the file back gives the same joints, channels and frame time, and offsets and
    motion rounded to ``precision`` decimals.

    Taught in: chapters/09_motion_capture.ipynb
    """
    if not isinstance(bvh, BVH):
        raise ValueError(f"`bvh` must be a BVH; got {type(bvh).__name__}")
    Path(path).write_text(bvh.to_text(precision))


def bvh_from_clip(clip: MotionClip, order: str = "ZXY") -> BVH:
    """A BVH of a :class:`~sandbox.mocap.MotionClip`, so a sandbox clip can be written out.

    The root gets the channels ``Xposition Yposition Zposition`` (its offset written as 0,
    so readers that add the root's offset to its positions agree), every joint three
    rotation channels in ``order``; the angles are :func:`~sandbox.rotations.euler_from_quat`
    of the local quaternions, in degrees, made continuous over frames with
    :func:`~sandbox.rotations.unwrap_euler`. Joints are listed depth first, as the file
    nests them (the clip's order when it already is).

    Parameters
    ----------
    clip : MotionClip
    order : str
        One of :data:`~sandbox.rotations.EULER_ORDERS` (BVH files mostly use "ZXY" or "ZYX").

    Returns
    -------
    BVH

    Warns
    -----
    GimbalLockWarning
        Rotations at gimbal lock for ``order`` (still reproduced exactly by the angles).

    Examples
    --------
    >>> clip = read_bvh(EXAMPLE_BVH).to_clip()
    >>> bvh_from_clip(clip, "ZYX").channels[1]
    ('Zrotation', 'Yrotation', 'Xrotation')

    Taught in: chapters/09_motion_capture.ipynb
    """
    if not isinstance(clip, MotionClip):
        raise ValueError(f"`clip` must be a MotionClip; got {type(clip).__name__}")
    check_choice("order", order, EULER_ORDERS)
    keep = _depth_first(clip.parents.tolist())[0]
    where = {old: new for new, old in enumerate(keep)}
    parents = [where[int(clip.parents[j])] if clip.parents[j] >= 0 else -1 for j in keep]
    turns = tuple(axis + "rotation" for axis in order)
    angles = euler_from_quat(clip.rotations[:, keep], order, degrees=True)
    columns = [clip.root_positions] + [
        unwrap_euler(angles[:, j], degrees=True) for j in range(len(keep))
    ]
    offsets = np.array(clip.offsets[keep], dtype=float)
    offsets[0] = 0.0
    channels = [("Xposition", "Yposition", "Zposition", *turns)] + [turns] * (len(keep) - 1)
    names = [clip.names[j] for j in keep]
    return BVH(names, parents, offsets, channels, clip.frame_time, np.hstack(columns))
