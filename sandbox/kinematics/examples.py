"""Ready-made skeletons for the lessons: a serial chain, a planar arm, a small humanoid.

Taught in: chapters/06_skeletons_ik.ipynb
"""

from __future__ import annotations

from typing import Any

import numpy as np
import numpy.typing as npt

from ..checks import as_finite_array, check_choice, check_int, preview
from ..vectors import row_norms_scaled
from . import skeleton as _skeleton
from .skeleton import Skeleton, check_limits

__all__ = ["humanoid", "planar_chain", "serial_chain"]


def serial_chain(
    lengths: npt.ArrayLike,
    axes: str | npt.ArrayLike = "z",
    limits: npt.ArrayLike | None = None,
    direction: npt.ArrayLike = (1.0, 0.0, 0.0),
) -> Skeleton:
    """A chain of revolute joints j0 ... j(n-1) and a fixed end site "tip".

    Joint j0 is at the origin; each link of length ``lengths[k]`` runs along ``direction``
    in the rest pose (straight), so the tip starts at ``sum(lengths) * direction``.

    Parameters
    ----------
    lengths : array-like, shape (n,)
        Positive link lengths.
    axes : "x", "y", "z", "alternate" or array-like, shape (3,) or (n, 3)
        Revolute axes: one for all, "alternate" for z, y, z, y, ... (a chain that leaves the
        plane), or one row per joint.
    limits : array-like, shape (2,) or (n, 2), optional
        Radians; one pair for every joint or one per joint.
    direction : array-like, shape (3,)
        Direction of the straight rest chain.

    Returns
    -------
    Skeleton
        n + 1 joints; n parameters.

    Raises
    ------
    ValueError
        Non-positive lengths or lengths above :data:`sandbox.kinematics.skeleton.MAX_OFFSET`,
        more than ``MAX_JOINTS - 1`` links (:data:`sandbox.kinematics.skeleton.MAX_JOINTS`),
        a zero direction, an unknown axis name, or wrong shapes.

    Taught in: chapters/06_skeletons_ik.ipynb
    """
    return _serial_chain(lengths, axes, limits, direction, "lengths")


def _serial_chain(lengths: Any, axes: Any, limits: Any, direction: Any, name: str) -> Skeleton:
    lengths = as_finite_array(name, lengths, ndim=(0, 1)).ravel()
    if lengths.size == 0 or (lengths <= 0).any():
        raise ValueError(f"`{name}` must be one or more positive numbers; got {preview(lengths)}")
    n = lengths.size
    if n + 1 > _skeleton.MAX_JOINTS:
        raise ValueError(
            f"a chain of {n:,} links has {n + 1:,} joints, more than the limit "
            f"{_skeleton.MAX_JOINTS:,}; raise sandbox.kinematics.skeleton.MAX_JOINTS on purpose "
            "if you need more"
        )
    if lengths.max() > _skeleton.MAX_OFFSET:
        raise ValueError(
            f"`{name}` must be at most {_skeleton.MAX_OFFSET:g} (sandbox.kinematics.skeleton."
            f"MAX_OFFSET); got {lengths.max():g}"
        )
    d = as_finite_array("direction", direction, ndim=1, last_axis=3)
    size = float(row_norms_scaled(d))
    if size < 1e-12:
        raise ValueError(f"`direction` must be a non-zero vector; got {preview(d)}")
    d = d / size
    named = {"x": np.array([1.0, 0, 0]), "y": np.array([0, 1.0, 0]), "z": np.array([0, 0, 1.0])}
    if axes is None:
        raise ValueError("`axes` must be one of 'x', 'y', 'z', 'alternate' or vectors; got None")
    if isinstance(axes, str):
        if axes == "alternate":
            rows = np.array([named["z"] if k % 2 == 0 else named["y"] for k in range(n)])
        else:
            rows = np.tile(named[check_choice("axes", axes, ("x", "y", "z", "alternate"))], (n, 1))
    else:
        rows = as_finite_array("axes", axes, ndim=(1, 2), last_axis=3)
        rows = np.broadcast_to(rows, (n, 3)) if rows.ndim == 1 or rows.shape[0] == 1 else rows
        if rows.shape != (n, 3):
            raise ValueError(f"`axes` must have shape (3,) or ({n}, 3); got {rows.shape}")
    names = [f"j{k}" for k in range(n)] + ["tip"]
    parents = [None] + names[:-1]
    offsets = np.vstack([np.zeros(3), lengths[:, None] * d])
    all_axes = np.vstack([rows, [[0.0, 0.0, 1.0]]])
    box = None
    if limits is not None:
        box = check_limits("limits", limits)
        box = np.broadcast_to(box, (n, 2)) if box.shape == (2,) else box
    return Skeleton(
        names, parents, offsets, joint_types=["revolute"] * n + ["fixed"], axes=all_axes, limits=box
    )


def planar_chain(
    n_links: int = 2, link_length: float | npt.ArrayLike = 1.0, limits: npt.ArrayLike | None = None
) -> Skeleton:
    """A planar arm in the xy-plane: revolute joints about z, straight along +x at rest.

    With two links of lengths l1, l2 and angles (θ1, θ2) the tip is at
    (l1 cos θ1 + l2 cos(θ1 + θ2), l1 sin θ1 + l2 sin(θ1 + θ2), 0).

    Parameters
    ----------
    n_links : int
        Number of links (and of joints j0 ... j(n-1)); the end site is "tip".
    link_length : float or array-like, shape (n_links,)
        One length for all links or one each.
    limits : array-like, shape (2,) or (n_links, 2), optional
        Radians.

    Raises
    ------
    ValueError
        ``n_links`` not an integer >= 1 or above ``MAX_JOINTS - 1``
        (:data:`sandbox.kinematics.skeleton.MAX_JOINTS`, checked before anything is allocated),
        non-positive lengths, a ``link_length`` array of the wrong length.

    Examples
    --------
    >>> planar_chain(3).dof_names
    ('j0', 'j1', 'j2')

    Taught in: chapters/06_skeletons_ik.ipynb
    """
    limit = _skeleton.MAX_JOINTS - 1  # n links, n joints and the tip
    try:
        n_links = check_int(
            "n_links",
            n_links,
            low=1,
            high=limit,
            hint=" links (one joint each, plus the tip); raise "
            "sandbox.kinematics.skeleton.MAX_JOINTS on purpose if you need more",
        )
    except ValueError as exc:
        if "exceeds" in str(exc):
            raise
        raise ValueError(f"`n_links` must be a positive integer; got {n_links!r}") from None
    lengths = as_finite_array("link_length", link_length, ndim=(0, 1))
    if lengths.ndim == 1 and lengths.shape != (n_links,):
        raise ValueError(
            f"`link_length` must be one number or {n_links} (one per link); got {lengths.shape[0]}"
        )
    return _serial_chain(
        np.broadcast_to(lengths, (n_links,)), "z", limits, (1.0, 0.0, 0.0), "link_length"
    )


def humanoid() -> Skeleton:
    """The demo figure: pelvis root, a spine to the head, two arms and two legs (metres, y-up).

    The figure stands at the origin facing +z, 1.77 m tall, arms hanging down; its left
    side is +x. Joints (parent in brackets; ball unless stated):

    - pelvis (root, at y = 0.95), spine, chest, neck, head, head_end (fixed)
    - l_/r_shoulder [chest], l_/r_elbow [shoulder] (revolute, bends the forearm forward,
      limits 0 to 150°), l_/r_wrist, l_/r_hand (fixed end site)
    - l_/r_hip [pelvis], l_/r_knee [hip] (revolute, bends the shin backward, 0 to 145°),
      l_/r_ankle, l_/r_toe (fixed end site, on the ground)

    Ball-joint limits are per Euler angle (x: swing forward/back, negative forward; y: twist
    about the bone; z: swing sideways). 22 joints, 43 parameters; the rest pose (all zero)
    is within the limits, with straight elbows and knees (singular for IK, on purpose).

    Examples
    --------
    >>> fig = humanoid()
    >>> fig.n_joints, fig.n_dof
    (22, 43)

    Taught in: chapters/06_skeletons_ik.ipynb
    """
    joints: list[tuple[str, str | None, tuple[float, float, float], str, Any]] = [
        ("pelvis", None, (0.0, 0.95, 0.0), "ball", None),
        ("spine", "pelvis", (0.0, 0.10, 0.0), "ball", [(-0.5, 0.5)] * 3),
        ("chest", "spine", (0.0, 0.22, 0.0), "ball", [(-0.5, 0.5)] * 3),
        ("neck", "chest", (0.0, 0.20, 0.0), "ball", [(-0.6, 0.6)] * 3),
        ("head", "neck", (0.0, 0.10, 0.0), "ball", [(-0.6, 0.6)] * 3),
        ("head_end", "head", (0.0, 0.20, 0.0), "fixed", None),
    ]
    for side, sign in (("l", 1.0), ("r", -1.0)):
        abduct = (-0.3, 2.8) if sign > 0 else (-2.8, 0.3)
        hip_side = (-0.4, 1.0) if sign > 0 else (-1.0, 0.4)
        joints += [
            (
                f"{side}_shoulder",
                "chest",
                (sign * 0.18, 0.17, 0.0),
                "ball",
                [(-3.0, 1.0), (-1.5, 1.5), abduct],
            ),
            (
                f"{side}_elbow",
                f"{side}_shoulder",
                (0.0, -0.29, 0.0),
                "revolute",
                (0.0, np.deg2rad(150)),
            ),
            (f"{side}_wrist", f"{side}_elbow", (0.0, -0.26, 0.0), "ball", [(-1.0, 1.0)] * 3),
            (f"{side}_hand", f"{side}_wrist", (0.0, -0.08, 0.0), "fixed", None),
            (
                f"{side}_hip",
                "pelvis",
                (sign * 0.10, -0.05, 0.0),
                "ball",
                [(-2.0, 0.5), (-0.8, 0.8), hip_side],
            ),
            (f"{side}_knee", f"{side}_hip", (0.0, -0.43, 0.0), "revolute", (0.0, np.deg2rad(145))),
            (
                f"{side}_ankle",
                f"{side}_knee",
                (0.0, -0.42, 0.0),
                "ball",
                [(-0.8, 0.8), (-0.3, 0.3), (-0.4, 0.4)],
            ),
            (f"{side}_toe", f"{side}_ankle", (0.0, -0.05, 0.14), "fixed", None),
        ]
    names = [j[0] for j in joints]
    axes = {}
    for side in "lr":
        axes[f"{side}_elbow"] = (-1.0, 0.0, 0.0)  # positive angle brings the hand forward (+z)
        axes[f"{side}_knee"] = (1.0, 0.0, 0.0)  # positive angle takes the foot back (-z)
    return Skeleton(
        names,
        [j[1] for j in joints],
        [j[2] for j in joints],
        joint_types=[j[3] for j in joints],
        axes=axes,
        limits={j[0]: j[4] for j in joints if j[4] is not None},
    )
