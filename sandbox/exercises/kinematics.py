"""Checkers for the kinematics chapters' exercises: two-link forward kinematics, one column
of the Jacobian, and one smoothly skinned vertex.

Angles are radians, positions metres-free scene units. A wrong answer is explained with the
first failing case and, where a common slip explains it (absolute instead of relative angles,
degrees, cos and sin swapped, the cross product's order, the joint's position left out), a hint.

Taught in: chapters/06_skeletons_ik.ipynb, chapters/07_skinning.ipynb
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ..kinematics.examples import planar_chain, serial_chain
from ..kinematics.forward import forward_kinematics, jacobian
from ..kinematics.skinning import linear_blend_skin
from ..rotations.conversions import matrix_from_quat
from ..rotations.quaternion import random_quat
from .checking import CheckResult, call_student, check_arguments

__all__ = ["check_blend_vertex", "check_fk_two_link", "check_jacobian_column"]


def _fmt(v) -> str:
    return "(" + ", ".join(f"{x:.4g}" for x in np.asarray(v, dtype=float).ravel() + 0.0) + ")"


def _two_link_slips(t1: float, t2: float, l1: float, l2: float) -> list[tuple[np.ndarray, str]]:
    return [
        (
            np.array([l1 * np.cos(t1) + l2 * np.cos(t2), l1 * np.sin(t1) + l2 * np.sin(t2)]),
            " The second angle is relative to the first link: the forearm points at θ1 + θ2, "
            "which is what the matrix stack does when it multiplies the two joint transforms.",
        ),
        (
            np.array(
                [l1 * np.sin(t1) + l2 * np.sin(t1 + t2), l1 * np.cos(t1) + l2 * np.cos(t1 + t2)]
            ),
            " x and y are swapped: x uses cos, y uses sin (angles from the +x axis).",
        ),
        (
            np.array(
                [
                    l1 * np.cos(np.deg2rad(t1)) + l2 * np.cos(np.deg2rad(t1 + t2)),
                    l1 * np.sin(np.deg2rad(t1)) + l2 * np.sin(np.deg2rad(t1 + t2)),
                ]
            ),
            " The angles are already in radians: do not convert them from degrees.",
        ),
        (
            np.array(
                [l2 * np.cos(t1) + l1 * np.cos(t1 + t2), l2 * np.sin(t1) + l1 * np.sin(t1 + t2)]
            ),
            " The link lengths are swapped: l1 is the upper arm (from the base to the elbow).",
        ),
    ]


def check_fk_two_link(fn: Callable, cases: int = 30, seed: int = 0) -> CheckResult:
    """Compare ``fn(theta1, theta2, l1, l2) -> (x, y)`` with the core's FK of a planar arm.

    The reference is :func:`sandbox.kinematics.forward.forward_kinematics` on
    :func:`sandbox.kinematics.examples.planar_chain` (two revolute joints about z); the tip is at
    (l1 cos θ1 + l2 cos(θ1 + θ2), l1 sin θ1 + l2 sin(θ1 + θ2)). Hand-picked poses come first
    (straight, a right-angled elbow, folded back), then seeded random ones.
    """
    cases, rng = check_arguments(fn, cases, seed)
    fixed = [
        (0.0, 0.0, 1.0, 1.0),
        (np.pi / 2, -np.pi / 2, 1.0, 1.0),
        (0.3, np.pi / 2, 1.0, 0.5),
        (np.pi / 3, np.pi, 1.0, 0.6),
    ]
    for case in range(len(fixed) + cases):
        if case < len(fixed):
            t1, t2, l1, l2 = fixed[case]
        else:
            t1, t2 = rng.uniform(-np.pi, np.pi, 2)
            l1, l2 = rng.uniform(0.3, 2.0, 2)
        arm = planar_chain(2, [l1, l2])
        expected = forward_kinematics(arm, [t1, t2])[arm.index("tip"), :2, 3]
        got, failure = call_student(fn, float(t1), float(t2), float(l1), float(l2))
        if failure is not None:
            return failure
        got = got.ravel()
        if got.shape not in ((2,), (3,)):
            return CheckResult(
                False, f"return the tip as (x, y); got an array of shape {got.shape}"
            )
        if not np.allclose(got[:2], expected, rtol=0, atol=1e-9):
            hint = next(
                (
                    h
                    for cand, h in _two_link_slips(t1, t2, l1, l2)
                    if np.allclose(got[:2], cand, atol=1e-9)
                ),
                "",
            )
            return CheckResult(
                False,
                f"for θ1 = {t1:.4g}, θ2 = {t2:.4g}, l1 = {l1:.4g}, "
                f"l2 = {l2:.4g} the tip is at {_fmt(expected)}; yours "
                f"gave {_fmt(got[:2])}.{hint}",
            )
    return CheckResult(
        True, f"your two-link FK matches the matrix stack on {len(fixed) + cases} poses."
    )


def check_jacobian_column(fn: Callable, cases: int = 25, seed: int = 0) -> CheckResult:
    """Compare ``fn(axis, joint_position, effector_position) -> column`` with the core.

    For a revolute joint turning about the unit world ``axis`` through ``joint_position``,
    the effector moves with velocity axis × (effector − joint) per radian: the column of
    :func:`sandbox.kinematics.forward.jacobian` for that joint. The cases are the joints of seeded
    random poses of a 4-joint chain that leaves the plane, so every column is a real one.
    """
    cases, rng = check_arguments(fn, cases, seed)
    chain = serial_chain([0.6, 0.5, 0.4, 0.3], axes="alternate")
    tip = chain.index("tip")
    checked = 0
    for case in range(cases):
        pose = rng.uniform(-1.5, 1.5, chain.n_dof)
        world = forward_kinematics(chain, pose)
        J = jacobian(chain, pose, "tip")
        k = case % chain.n_dof
        j = int(chain.dof_joint[k])
        axis = world[j, :3, :3] @ chain.axes[j]
        p, x = world[j, :3, 3], world[tip, :3, 3]
        got, failure = call_student(fn, axis.copy(), p.copy(), x.copy())
        if failure is not None:
            return failure
        got = got.ravel()
        if got.shape != (3,):
            return CheckResult(False, f"return one column of shape (3,); got shape {got.shape}")
        if not np.allclose(got, J[:, k], rtol=0, atol=1e-9):
            hint = ""
            if np.allclose(got, -J[:, k], atol=1e-9):
                hint = (
                    " The sign is flipped: the order of the cross product matters, "
                    "axis × (effector − joint), not the other way round."
                )
            elif np.allclose(got, np.cross(axis, x), atol=1e-9):
                hint = (
                    " The lever arm runs from the joint to the effector: use "
                    "effector − joint, not the effector's position alone."
                )
            elif np.allclose(got, x - p, atol=1e-9):
                hint = (
                    " The velocity is perpendicular to the lever arm:"
                    " take the cross product with the axis."
                )
            return CheckResult(
                False,
                f"for joint {chain.names[j]} (axis {_fmt(axis)}, at {_fmt(p)}) "
                f"and the effector at {_fmt(x)} the column is "
                f"{_fmt(J[:, k])}; yours gave {_fmt(got)}.{hint}",
            )
        checked += 1
    return CheckResult(
        True,
        f"your Jacobian column matches the core on {checked} joints of random "
        "poses (and so, by the chapter's figure, the finite differences).",
    )


def _random_transforms(rng: np.random.Generator, n: int) -> np.ndarray:
    T = np.tile(np.eye(4), (n, 1, 1))
    T[:, :3, :3] = matrix_from_quat(random_quat(rng, n))
    T[:, :3, 3] = rng.uniform(-1.0, 1.0, (n, 3))
    return T


def check_blend_vertex(fn: Callable, cases: int = 25, seed: int = 0) -> CheckResult:
    """Compare ``fn(vertex, weights, matrices) -> position`` with linear blend skinning.

    ``vertex`` has shape (3,) (rest position), ``weights`` shape (k,) (normalised, but the
    checker also tries weights that do not sum to one, which must be used as given),
    ``matrices`` shape (k, 4, 4): the skinning matrices M_i = P_i B_i^-1 of the influencing
    joints. The answer is sum_i w_i (M_i [v, 1])[:3], as
    :func:`sandbox.kinematics.skinning.linear_blend_skin` computes it.
    """
    cases, rng = check_arguments(fn, cases, seed)
    for case in range(cases):
        k = 3 if case % 5 == 4 else 1 + case % 4
        v = rng.uniform(-1.0, 1.0, 3)
        w = rng.uniform(0.1, 1.0, k)
        if case % 5 != 4:
            w = w / w.sum()
        M = _random_transforms(rng, k)
        expected = linear_blend_skin(
            v[None], w[None], np.arange(k)[None], np.tile(np.eye(4), (k, 1, 1)), M
        )[0]
        got, failure = call_student(fn, v.copy(), w.copy(), M.copy())
        if failure is not None:
            return failure
        got = got.ravel()
        if got.shape != (3,):
            return CheckResult(False, f"return one position of shape (3,); got shape {got.shape}")
        if not np.allclose(got, expected, rtol=0, atol=1e-9):
            hint = ""
            rotation_only = sum(wi * (Mi[:3, :3] @ v) for wi, Mi in zip(w, M, strict=True))
            unweighted = sum((Mi @ np.r_[v, 1.0])[:3] for Mi in M) / k
            if np.allclose(got, rotation_only, atol=1e-9):
                hint = (
                    " The translation is missing: apply the 4x4 matrices to the homogeneous "
                    "point [x, y, z, 1], not only their 3x3 part."
                )
            elif np.allclose(got, unweighted, atol=1e-9):
                hint = " Each joint's proposal must be weighted by w_i, not averaged equally."
            elif case % 5 == 4 and np.allclose(got, expected / w.sum(), atol=1e-9):
                hint = (
                    " Use the weights as given: these do not sum to one, and the chapter notes "
                    "normalisation is usual but not required."
                )
            return CheckResult(
                False,
                f"case {case + 1}: vertex {_fmt(v)}, weights {_fmt(w)}: "
                f"expected {_fmt(expected)}; yours gave {_fmt(got)}.{hint}",
            )
    return CheckResult(True, f"your blended vertex matches linear blend skinning on {cases} cases.")
