"""Forward kinematics with a matrix stack, its batched form, and the Jacobian of a skeleton.

Forward kinematics (FK) evaluates every joint's world transform
:math:`W_j = W_{\text{parent}(j)} L_j` of a :class:`sandbox.kinematics.skeleton.Skeleton` (§17.4).
:func:`forward_kinematics` walks the tree depth first with an explicit stack of matrices,
as the chapter describes (push the current matrix going down, pop it when backtracking),
and can record each step; :func:`forward_kinematics_vectorized` gives the same numbers for
a whole batch of poses, one tree level at a time (the FK that inverse kinematics,
:mod:`sandbox.kinematics.ik`, runs at every iteration). :func:`jacobian` maps
joint-parameter rates to the effector's linear and angular velocity (from the world axes
of :func:`dof_axes`), the matrix that inverse kinematics inverts.

Conventions (the project's): right-handed, y-up, active rotations of column vectors,
4x4 homogeneous matrices ``[[R, p], [0, 1]]`` acting on column vectors ``[x, y, z, 1]``,
radians.

Taught in: chapters/06_skeletons_ik.ipynb
"""

from __future__ import annotations

from typing import Literal, NamedTuple, overload

import numpy as np
import numpy.typing as npt

from ..checks import as_finite_array, check_flag, check_positive
from ..rotations.conversions import rotvec_from_matrix
from . import _fast
from .skeleton import Skeleton, check_skeleton

__all__ = [
    "FKStep",
    "MAX_STEP",
    "MIN_STEP",
    "dof_axes",
    "finite_difference_jacobian",
    "forward_kinematics",
    "forward_kinematics_vectorized",
    "jacobian",
    "joint_positions",
    "local_transforms",
]


MIN_STEP = 1e-12
"""Smallest step :func:`finite_difference_jacobian` accepts (radians): rounding errors of
the differences grow as about 1e-16 / h, which is 1e-4 of the entries at this step."""
MAX_STEP = 1.0
"""Largest step :func:`finite_difference_jacobian` accepts (radians)."""


class FKStep(NamedTuple):
    """One step of the stack traversal recorded by ``forward_kinematics(..., trace=True)``.

    ``action`` is "push" (going down into ``joint``: the current matrix was pushed and then
    multiplied by the joint's local transform, so ``matrix`` is the joint's world transform)
    or "pop" (backtracking out of ``joint``: ``matrix`` is the restored parent matrix).
    ``depth`` is the number of matrices on the stack after the step.
    """

    action: str
    joint: str
    depth: int
    matrix: np.ndarray


def local_transforms(skeleton: Skeleton, pose: npt.ArrayLike, checked: bool = False) -> np.ndarray:
    """Local transform L_j = T(offset_j) R(rest_j) R_j(theta_j) of every joint.

    Parameters
    ----------
    skeleton : Skeleton
    pose : array-like, shape (..., n_dof)
        Joint parameters in radians (see the module docstring for their order).
    checked : bool
        ``skeleton`` is a Skeleton and ``pose`` what ``skeleton.check_pose`` returned (a
        solver's inner loop): skip the checks.

    Returns
    -------
    ndarray, shape (..., n, 4, 4)
        Homogeneous matrices mapping a joint's frame into its parent's frame.

    Raises
    ------
    ValueError
        A pose of the wrong length, NaN or infinity.

    Taught in: chapters/06_skeletons_ik.ipynb
    """
    if not checked:
        check_skeleton("skeleton", skeleton)
    return _homogeneous(skeleton.local_rotations(pose, checked), skeleton.offsets)


def _homogeneous(R: np.ndarray, p: np.ndarray) -> np.ndarray:
    """4x4 matrices [[R, p], [0, 1]] of rotations (..., 3, 3) and translations (..., 3)
    (``p`` broadcast against ``R``'s leading axes)."""
    out = np.zeros(R.shape[:-2] + (4, 4))
    out[..., :3, :3] = R
    out[..., :3, 3] = p
    out[..., 3, 3] = 1.0
    return out


@overload
def forward_kinematics(
    skeleton: Skeleton, pose: npt.ArrayLike, trace: Literal[False] = False
) -> np.ndarray: ...


@overload
def forward_kinematics(
    skeleton: Skeleton, pose: npt.ArrayLike, trace: Literal[True]
) -> tuple[np.ndarray, list[FKStep]]: ...


@overload
def forward_kinematics(
    skeleton: Skeleton, pose: npt.ArrayLike, trace: bool
) -> np.ndarray | tuple[np.ndarray, list[FKStep]]: ...


def forward_kinematics(
    skeleton: Skeleton, pose: npt.ArrayLike, trace: bool = False
) -> np.ndarray | tuple[np.ndarray, list[FKStep]]:
    """World transform of every joint by a depth-first walk with an explicit matrix stack.

    Starting from the identity, going down into joint j pushes the current matrix and
    multiplies it by j's local transform, which gives j's world transform; backtracking out
    of j pops the stack, restoring the parent's matrix before the next sibling is visited:

    .. math::

        W_j = W_{\\text{parent}(j)}\\, L_j(\\theta_j) = L_{\\text{root}} \\cdots L_j

    This is the chapter's procedure, written for reading rather than speed; for batches of
    poses use :func:`forward_kinematics_vectorized`, which gives the same numbers.

    Parameters
    ----------
    skeleton : Skeleton
    pose : array-like, shape (n_dof,)
        Joint parameters in radians.
    trace : bool
        Also return the list of :class:`FKStep` (one "push" and one "pop" per joint, in
        traversal order), for showing the stack at work.

    Returns
    -------
    world : ndarray, shape (n, 4, 4)
        ``world[j]`` maps joint j's frame to the world: rotation ``world[j, :3, :3]``,
        origin ``world[j, :3, 3]``.
    steps : list of FKStep
        Only with ``trace=True``.

    Raises
    ------
    ValueError
        A pose of the wrong length or shape, NaN or infinity.

    References
    ----------
    §17.4 of *Fundamentals of Computer Graphics* (the transformation stack); the same
    push/pop idiom as OpenGL's glPushMatrix/glPopMatrix.

    Examples
    --------
    >>> from sandbox.kinematics import planar_chain
    >>> arm = planar_chain(2, 1.0)
    >>> W = forward_kinematics(arm, [np.pi / 2, -np.pi / 2])
    >>> np.round(W[arm.index("tip"), :3, 3], 12) + 0.0
    array([1., 1., 0.])

    Taught in: chapters/06_skeletons_ik.ipynb
    """
    theta = check_skeleton("skeleton", skeleton).check_pose(pose)
    trace = check_flag("trace", trace)
    if theta.ndim != 1:
        raise ValueError(
            f"`pose` must be one pose of shape ({skeleton.n_dof},) here; got shape "
            f"{theta.shape} (forward_kinematics_vectorized takes batches)"
        )
    local = local_transforms(skeleton, theta)
    world = np.empty_like(local)
    steps: list[FKStep] = []
    current = np.eye(4)
    stack: list[np.ndarray] = []
    todo: list[tuple[str, int]] = [("down", skeleton.root)]  # the walk's own to-do list
    while todo:
        move, j = todo.pop()
        if move == "down":
            stack.append(current)  # push: remember the parent's matrix
            current = current @ local[j]  # and concatenate this joint's transform
            world[j] = current
            if trace:
                steps.append(FKStep("push", skeleton.names[j], len(stack), current.copy()))
            todo.append(("up", j))
            todo.extend(("down", c) for c in reversed(skeleton.children[j]))
        else:
            current = stack.pop()  # pop: undo this joint before the next branch
            if trace:
                steps.append(FKStep("pop", skeleton.names[j], len(stack), current.copy()))
    return (world, steps) if trace else world


def forward_kinematics_vectorized(
    skeleton: Skeleton, pose: npt.ArrayLike, checked: bool = False
) -> np.ndarray:
    """World transforms of every joint for one pose or a batch, one tree level at a time.

    All local transforms are built at once; then for each depth d = 1, 2, ... every joint at
    that depth gets :math:`W_j = W_{\\text{parent}(j)} L_j` in one batched product
    (``skeleton.levels``). The loop runs over the tree's height, not its joints or the batch.
    For one pose the same products run joint by joint in a private kernel
    (:mod:`sandbox.kinematics._fast`), where indexing a level would cost more than its product.

    Parameters
    ----------
    skeleton : Skeleton
    pose : array-like, shape (..., n_dof)
        One pose or a batch of poses (radians).
    checked : bool
        As for :func:`local_transforms` (inverse kinematics checks its pose once, then runs
        this FK at every iteration).

    Returns
    -------
    ndarray, shape (..., n, 4, 4)
        The same matrices as :func:`forward_kinematics`, per pose.

    Raises
    ------
    ValueError
        A pose of the wrong length, NaN or infinity.

    Examples
    --------
    >>> from sandbox.kinematics import planar_chain
    >>> arm = planar_chain(2, 1.0)
    >>> forward_kinematics_vectorized(arm, np.zeros((5, 2))).shape
    (5, 3, 4, 4)

    Taught in: chapters/06_skeletons_ik.ipynb
    """
    local = local_transforms(skeleton, pose, checked)
    if local.ndim == 3:  # one pose: the same products, joint by joint (kinematics/_fast.py)
        return _fast.world_from_local(local, skeleton.order, skeleton.parents.tolist())
    world = np.empty_like(local)
    world[..., skeleton.root, :, :] = local[..., skeleton.root, :, :]
    for joints, parents in skeleton.levels:
        world[..., joints, :, :] = world[..., parents, :, :] @ local[..., joints, :, :]
    return world


def joint_positions(skeleton: Skeleton, pose: npt.ArrayLike) -> np.ndarray:
    """World position of every joint, shape (..., n, 3), for one pose or a batch (for drawing).

    Taught in: chapters/06_skeletons_ik.ipynb
    """
    return forward_kinematics_vectorized(skeleton, pose)[..., :3, 3]


def dof_axes(
    skeleton: Skeleton,
    pose: npt.ArrayLike,
    world: npt.ArrayLike | None = None,
    checked: bool = False,
) -> np.ndarray:
    """World axis of every parameter's turn, shape (..., n_dof, 3) (unit vectors).

    Parameter k belongs to joint j = ``skeleton.dof_joint[k]``; its axis in the joint's own
    frame is :meth:`Skeleton.local_dof_axes`, carried into the world by the joint's world
    rotation:

    .. math::

        \\mathbf{a}_k = W_j[{:}3, {:}3]\\; \\mathbf{a}^{\\text{local}}_k

    Parameters
    ----------
    skeleton : Skeleton
    pose : array-like, shape (..., n_dof)
        Joint parameters in radians.
    world : array-like, shape (..., n, 4, 4), optional
        The world transforms of ``pose`` if already computed
        (:func:`forward_kinematics_vectorized`); computed here otherwise.
    checked : bool
        As for :func:`local_transforms`, and ``world`` is that pose's FK: skip the checks.

    Returns
    -------
    ndarray, shape (..., n_dof, 3)

    Raises
    ------
    ValueError
        A bad pose, or ``world`` of the wrong shape, NaN or infinity.

    Examples
    --------
    >>> from sandbox.kinematics import planar_chain
    >>> dof_axes(planar_chain(2), [0.3, 0.5])
    array([[0., 0., 1.],
           [0., 0., 1.]])

    Taught in: chapters/06_skeletons_ik.ipynb
    """
    if not checked:
        check_skeleton("skeleton", skeleton)
    local = skeleton.local_dof_axes(pose, checked)
    theta_shape = local.shape[:-2]
    if world is None:
        W = forward_kinematics_vectorized(skeleton, pose, checked)
    elif checked:
        W = np.asarray(world)
    else:
        W = as_finite_array("world", world)
        want = theta_shape + (skeleton.n_joints, 4, 4)
        if W.shape != want:
            raise ValueError(f"`world` must have shape {want} (one pose's FK); got {W.shape}")
    R = W[..., skeleton.dof_joint, :3, :3]
    return np.einsum("...dij,...dj->...di", R, local)


def jacobian(
    skeleton: Skeleton,
    pose: npt.ArrayLike,
    effector: str | int,
    root: str | int | None = None,
    orientation: bool = False,
) -> np.ndarray:
    """Analytic Jacobian of an effector's position (and orientation) with respect to the pose.

    Every parameter k is a turn by angle theta_k about a unit world axis a_k through its
    joint's origin p_k (for a ball joint, each of its three angles). Turning it moves the
    effector at x with velocity a_k x (x - p_k) and turns it with angular velocity a_k:

    .. math::

        J_{\\text{pos}}[:, k] = \\mathbf{a}_k \\times (\\mathbf{x} - \\mathbf{p}_k), \\qquad
        J_{\\text{rot}}[:, k] = \\mathbf{a}_k

    Columns of parameters outside the chain from ``root`` to ``effector`` are zero.

    Parameters
    ----------
    skeleton : Skeleton
    pose : array-like, shape (n_dof,)
        Joint parameters in radians.
    effector : str or int
        The joint whose origin is the end effector.
    root : str or int, optional
        First joint of the chain (its parameters included); default the skeleton's root.
        Must be the effector or one of its ancestors.
    orientation : bool
        Also return the three rows of the effector's angular velocity (world frame).

    Returns
    -------
    ndarray, shape (3, n_dof), or (6, n_dof) with ``orientation`` (position rows first)
        dx/dtheta in world units per radian; orientation rows are world angular velocity.

    Raises
    ------
    ValueError
        A bad pose, an unknown joint, or a root that is not an ancestor of the effector.

    References
    ----------
    Orin, D. E. & Schrader, W. W. (1984). Efficient computation of the Jacobian for robot
    manipulators. Int. J. Robotics Research 3(4), 66-75. §17.4 and its knee figure
    (the derivative as the limit of Δx/Δα with the other joints held fixed).

    Examples
    --------
    >>> from sandbox.kinematics import planar_chain
    >>> arm = planar_chain(2, 1.0)
    >>> np.round(jacobian(arm, [0.0, 0.0], "tip"), 12) + 0.0
    array([[0., 0.],
           [2., 1.],
           [0., 0.]])

    Taught in: chapters/06_skeletons_ik.ipynb
    """
    theta = check_skeleton("skeleton", skeleton).check_pose(pose)
    orientation = check_flag("orientation", orientation)
    if theta.ndim != 1:
        raise ValueError(f"`pose` must be one pose of shape ({skeleton.n_dof},); got {theta.shape}")
    e = skeleton.index(effector, "effector")
    cols = skeleton.chain_dofs(e, root, ("effector", "root"))
    world = forward_kinematics_vectorized(skeleton, theta)
    axes = dof_axes(skeleton, theta, world)[cols]
    pw = world[:, :3, 3]
    J = np.zeros((6 if orientation else 3, skeleton.n_dof))
    J[:3, cols] = np.cross(axes, pw[e] - pw[skeleton.dof_joint[cols]]).T
    if orientation:
        J[3:, cols] = axes.T
    return J


def finite_difference_jacobian(
    skeleton: Skeleton,
    pose: npt.ArrayLike,
    effector: str | int,
    root: str | int | None = None,
    orientation: bool = False,
    h: float = 1e-6,
) -> np.ndarray:
    """The Jacobian by central differences: change one parameter, hold the others (§17.4).

    .. math::

        J[:, k] \\approx \\frac{\\mathbf{x}(\\theta + h e_k) - \\mathbf{x}(\\theta - h e_k)}{2h}

    (orientation rows: the rotation vector of R(θ + h e_k) R(θ - h e_k)^T over 2h). This is
    the chapter's definition of the entries made numeric; :func:`jacobian` is exact.

    Parameters
    ----------
    skeleton, pose, effector, root, orientation
        As for :func:`jacobian`.
    h : float
        Step in radians, in [:data:`MIN_STEP`, :data:`MAX_STEP`] (error O(h^2), rounding
        O(eps / h)). The differences are divided by the step actually taken,
        (θ + h) - (θ - h) in floating point, not by 2h.

    Returns
    -------
    ndarray, shape (3, n_dof) or (6, n_dof)

    Raises
    ------
    ValueError
        As for :func:`jacobian`; ``h`` outside [MIN_STEP, MAX_STEP], or so small against
        the pose's angles that θ ± h rounds back to θ.

    Taught in: chapters/06_skeletons_ik.ipynb
    """
    theta = check_skeleton("skeleton", skeleton).check_pose(pose)
    orientation = check_flag("orientation", orientation)
    if theta.ndim != 1:
        raise ValueError(f"`pose` must be one pose of shape ({skeleton.n_dof},); got {theta.shape}")
    h = check_positive("h", h)
    if not MIN_STEP <= h <= MAX_STEP:
        raise ValueError(
            f"`h` must lie in [{MIN_STEP:g}, {MAX_STEP:g}] radians (below, rounding "
            "error of about 1e-16 / h swamps the difference; above, the difference "
            f"no longer approximates a derivative); got {h:g}"
        )
    e = skeleton.index(effector, "effector")
    cols = skeleton.chain_dofs(e, root, ("effector", "root"))
    up, down = theta[cols] + h, theta[cols] - h
    taken = up - down  # the step floating point actually made, at most a few ulps off 2h
    if (taken == 0).any():
        k = int(cols[np.argmax(taken == 0)])
        raise ValueError(
            f"`h` = {h:g} is lost against the angle {theta[k]:g} of "
            f"{skeleton.dof_names[k]!r} (θ ± h rounds to θ); use a larger step or "
            "wrap the angles into [-π, π]"
        )
    stepped = np.tile(theta, (2 * cols.size, 1))
    stepped[np.arange(cols.size), cols] = up
    stepped[cols.size + np.arange(cols.size), cols] = down
    W = forward_kinematics_vectorized(skeleton, stepped)[:, e]
    plus, minus = W[: cols.size], W[cols.size :]
    J = np.zeros((6 if orientation else 3, skeleton.n_dof))
    J[:3, cols] = (plus[:, :3, 3] - minus[:, :3, 3]).T / taken
    if orientation:
        turn = plus[:, :3, :3] @ np.swapaxes(minus[:, :3, :3], -1, -2)
        J[3:, cols] = rotvec_from_matrix(turn).T / taken
    return J
