"""Tests for sandbox.kinematics.forward: hand-computed FK, the stack walk against the vectorised
FK and a slow oracle, the trace of the matrix stack, the world axes of the parameters, and the
analytic Jacobian against finite differences.

scipy's Rotation is the independent reference for the joints' turns (rotation vectors for the
revolute joints, intrinsic x-y-z Euler angles for the ball joints) and for the rest rotations.
"""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from sandbox.kinematics import (
    dof_axes, finite_difference_jacobian, forward_kinematics, forward_kinematics_vectorized,
    jacobian, joint_positions, local_transforms,
)
from sandbox.kinematics import humanoid, planar_chain
from skeletons import random_tree, slow_fk

TOL = 1e-12


# -- (a) reference values -------------------------------------------------------------------

@pytest.mark.parametrize("t1, t2", [(0.0, 0.0), (np.pi / 2, 0.0), (np.pi / 2, -np.pi / 2),
                                    (0.3, 1.1), (-2.0, 2.5), (np.pi, np.pi)])
def test_planar_two_link_matches_the_hand_computed_pose(t1, t2):
    l1, l2 = 1.5, 0.8
    arm = planar_chain(2, [l1, l2])
    W = forward_kinematics(arm, [t1, t2])
    elbow = [l1 * np.cos(t1), l1 * np.sin(t1), 0.0]
    tip = [elbow[0] + l2 * np.cos(t1 + t2), elbow[1] + l2 * np.sin(t1 + t2), 0.0]
    np.testing.assert_allclose(W[0, :3, 3], 0.0, atol=TOL)
    np.testing.assert_allclose(W[1, :3, 3], elbow, atol=TOL)
    np.testing.assert_allclose(W[2, :3, 3], tip, atol=TOL)
    c, s = np.cos(t1 + t2), np.sin(t1 + t2)
    np.testing.assert_allclose(W[2, :3, :3], [[c, -s, 0], [s, c, 0], [0, 0, 1]], atol=TOL)


def test_hand_computed_right_angles():
    arm = planar_chain(2, 1.0)
    np.testing.assert_allclose(forward_kinematics(arm, [np.pi / 2, -np.pi / 2])[2, :3, 3],
                               [1.0, 1.0, 0.0], atol=TOL)
    np.testing.assert_allclose(forward_kinematics(arm, [np.pi / 2, np.pi / 2])[2, :3, 3],
                               [-1.0, 1.0, 0.0], atol=TOL)


def test_convention_plus_90_about_z_maps_x_to_y():
    arm = planar_chain(1, 1.0)
    np.testing.assert_allclose(forward_kinematics(arm, [np.pi / 2])[1, :3, 3], [0, 1, 0], atol=TOL)


# -- (b) property loops: the stack walk, the vectorised FK and the oracle agree ------------

def test_stack_fk_equals_vectorised_fk_and_slow_oracle_on_random_trees():
    rng = np.random.default_rng(1)
    for trial in range(25):
        sk = random_tree(rng, int(rng.integers(1, 15)))
        poses = rng.uniform(-np.pi, np.pi, (4, sk.n_dof))
        batch = forward_kinematics_vectorized(sk, poses)
        for k, pose in enumerate(poses):
            stack = forward_kinematics(sk, pose)
            np.testing.assert_allclose(stack, batch[k], atol=1e-12)
            np.testing.assert_allclose(stack, slow_fk(sk, pose), atol=1e-12)


def test_vectorised_fk_keeps_batch_shape_and_humanoid_agrees():
    fig = humanoid()
    poses = np.random.default_rng(2).uniform(-1, 1, (2, 3, fig.n_dof))
    W = forward_kinematics_vectorized(fig, poses)
    assert W.shape == (2, 3, fig.n_joints, 4, 4)
    np.testing.assert_allclose(W[1, 2], forward_kinematics(fig, poses[1, 2]), atol=1e-12)
    R = W[..., :3, :3]
    np.testing.assert_allclose(R @ np.swapaxes(R, -1, -2), np.broadcast_to(np.eye(3), R.shape),
                               atol=1e-12)
    np.testing.assert_allclose(W[..., 3, :], np.broadcast_to([0, 0, 0, 1.0], W.shape[:-2] + (4,)))


def test_a_joint_depends_only_on_its_ancestors():
    fig = humanoid()
    rng = np.random.default_rng(3)
    pose = rng.uniform(-1, 1, fig.n_dof)
    other = pose.copy()
    other[fig.dofs("r_shoulder")] += 0.5
    other[fig.dofs("l_knee")] += 0.5
    a, b = joint_positions(fig, pose), joint_positions(fig, other)
    for name in ("l_hand", "head_end", "r_toe", "l_knee"):
        np.testing.assert_allclose(a[fig.index(name)], b[fig.index(name)], atol=TOL)
    assert np.linalg.norm(a[fig.index("r_hand")] - b[fig.index("r_hand")]) > 0.05
    assert np.linalg.norm(a[fig.index("l_toe")] - b[fig.index("l_toe")]) > 0.05


def test_trace_pushes_going_down_and_pops_when_backtracking():
    fig = humanoid()
    pose = np.random.default_rng(4).uniform(-0.5, 0.5, fig.n_dof)
    world, steps = forward_kinematics(fig, pose, trace=True)
    np.testing.assert_array_equal(world, forward_kinematics(fig, pose))
    pushes = [s for s in steps if s.action == "push"]
    assert [s.joint for s in pushes] == [fig.names[j] for j in fig.order]
    assert sum(s.action == "pop" for s in steps) == fig.n_joints
    assert steps[-1].depth == 0 and steps[-1].action == "pop"
    np.testing.assert_array_equal(steps[-1].matrix, np.eye(4))
    depth = 0
    for s in steps:
        depth += 1 if s.action == "push" else -1
        assert s.depth == depth >= 0
        j = fig.index(s.joint)
        if s.action == "push":
            assert s.depth == fig.depth[j] + 1
            np.testing.assert_array_equal(s.matrix, world[j])
        else:  # the restored matrix is the parent's (the identity above the root)
            parent = fig.parents[j]
            np.testing.assert_array_equal(s.matrix, world[parent] if parent >= 0 else np.eye(4))
    # a joint is popped only after all its descendants
    pop_order = [s.joint for s in steps if s.action == "pop"]
    for j, p in enumerate(fig.parents):
        if p >= 0:
            assert pop_order.index(fig.names[j]) < pop_order.index(fig.names[p])


def test_local_transforms_rebuild_world():
    fig = humanoid()
    pose = np.random.default_rng(5).uniform(-1, 1, fig.n_dof)
    L = local_transforms(fig, pose)
    W = forward_kinematics(fig, pose)
    for j, p in enumerate(fig.parents):
        expected = L[j] if p < 0 else W[p] @ L[j]
        np.testing.assert_allclose(W[j], expected, atol=1e-12)


def test_dof_axes_are_the_world_turn_axes_of_the_parameters():
    """Turning parameter k by a small angle h turns the world frame of every joint below it
    by h about its axis: the rotation vector of the change is h a_k."""
    rng = np.random.default_rng(10)
    for _ in range(10):
        sk = random_tree(rng, int(rng.integers(2, 10)))
        if sk.n_dof == 0:
            continue
        pose = rng.uniform(-np.pi, np.pi, sk.n_dof)
        axes = dof_axes(sk, pose)
        np.testing.assert_allclose(np.linalg.norm(axes, axis=-1), 1.0, atol=1e-12)
        W = forward_kinematics(sk, pose)
        np.testing.assert_array_equal(dof_axes(sk, pose, W), axes)
        h = 1e-6
        for k in range(sk.n_dof):
            j = sk.dof_joint[k]
            step = np.zeros(sk.n_dof)
            step[k] = h
            turn = forward_kinematics(sk, pose + step)[j, :3, :3] @ W[j, :3, :3].T
            np.testing.assert_allclose(Rotation.from_matrix(turn).as_rotvec() / h, axes[k],
                                       atol=1e-5)


def test_dof_axes_keep_batch_shapes():
    fig = humanoid()
    poses = np.random.default_rng(11).uniform(-1, 1, (2, 3, fig.n_dof))
    axes = dof_axes(fig, poses)
    assert axes.shape == (2, 3, fig.n_dof, 3)
    np.testing.assert_allclose(axes[1, 2], dof_axes(fig, poses[1, 2]), atol=1e-12)


# -- (c) the analytic Jacobian against finite differences ----------------------------------

def central_difference(skeleton, pose, effector, h=1e-6):
    """Independent of the core's helper: perturb one parameter at a time through the stack FK."""
    e = skeleton.index(effector)
    J = np.zeros((6, skeleton.n_dof))
    for k in range(skeleton.n_dof):
        step = np.zeros(skeleton.n_dof)
        step[k] = h
        Wp, Wm = forward_kinematics(skeleton, pose + step)[e], forward_kinematics(skeleton, pose - step)[e]
        J[:3, k] = (Wp[:3, 3] - Wm[:3, 3]) / (2 * h)
        J[3:, k] = Rotation.from_matrix(Wp[:3, :3] @ Wm[:3, :3].T).as_rotvec() / (2 * h)
    return J


@pytest.mark.parametrize("effector", ["l_hand", "r_toe", "head_end", "l_elbow"])
def test_analytic_jacobian_matches_finite_differences_on_the_figure(effector):
    fig = humanoid()
    rng = np.random.default_rng(6)
    for _ in range(3):
        pose = rng.uniform(-1.2, 1.2, fig.n_dof)
        J = jacobian(fig, pose, effector, orientation=True)
        # central differences: O(h^2) truncation + O(eps/h) rounding, about 1e-9 here
        np.testing.assert_allclose(J, central_difference(fig, pose, effector), atol=1e-8)
        np.testing.assert_allclose(J, finite_difference_jacobian(fig, pose, effector, orientation=True),
                                   atol=1e-8)


def test_jacobian_of_random_trees_matches_finite_differences():
    rng = np.random.default_rng(7)
    for _ in range(15):
        sk = random_tree(rng, int(rng.integers(2, 12)))
        if sk.n_dof == 0:
            continue
        pose = rng.uniform(-np.pi, np.pi, sk.n_dof)
        leaf = int(rng.choice([j for j in range(sk.n_joints) if not sk.children[j]]))
        np.testing.assert_allclose(jacobian(sk, pose, leaf, orientation=True),
                                   central_difference(sk, pose, sk.names[leaf]), atol=1e-8)


def test_jacobian_of_the_planar_two_link_arm_in_closed_form():
    l1, l2, t1, t2 = 1.5, 0.8, 0.4, -1.1
    J = jacobian(planar_chain(2, [l1, l2]), [t1, t2], "tip")
    s1, c1, s12, c12 = np.sin(t1), np.cos(t1), np.sin(t1 + t2), np.cos(t1 + t2)
    expected = [[-l1 * s1 - l2 * s12, -l2 * s12], [l1 * c1 + l2 * c12, l2 * c12], [0, 0]]
    np.testing.assert_allclose(J, expected, atol=TOL)


def test_jacobian_columns_outside_the_chain_are_zero():
    fig = humanoid()
    pose = np.random.default_rng(8).uniform(-1, 1, fig.n_dof)
    J = jacobian(fig, pose, "l_hand", root="l_shoulder", orientation=True)
    chain = fig.chain_dofs("l_hand", "l_shoulder")
    outside = np.setdiff1d(np.arange(fig.n_dof), chain)
    assert np.all(J[:, outside] == 0)
    full = jacobian(fig, pose, "l_hand", orientation=True)
    np.testing.assert_allclose(J[:, chain], full[:, chain], atol=TOL)
    assert np.abs(full[:, fig.dofs("spine")]).max() > 0.1  # from the root, the spine moves the hand


def test_jacobian_orientation_rows_are_the_dof_axes_of_the_chain():
    fig = humanoid()
    pose = np.random.default_rng(12).uniform(-1, 1, fig.n_dof)
    J = jacobian(fig, pose, "l_hand", root="chest", orientation=True)
    chain = fig.chain_dofs("l_hand", "chest")
    np.testing.assert_allclose(J[3:, chain], dof_axes(fig, pose)[chain].T, atol=TOL)


# -- bad input ------------------------------------------------------------------------------

def test_bad_poses_are_named():
    fig = humanoid()
    with pytest.raises(ValueError, match="must have 43 values, one per joint parameter .*got 42"):
        forward_kinematics(fig, np.zeros(42))
    with pytest.raises(ValueError, match="must be finite; got nan at index 3"):
        forward_kinematics(fig, np.r_[np.zeros(3), np.nan, np.zeros(39)])
    with pytest.raises(ValueError, match="must have 43 values"):
        forward_kinematics_vectorized(fig, np.zeros((5, 40)))
    with pytest.raises(ValueError, match="one pose"):
        forward_kinematics(fig, np.zeros((2, 43)))
    with pytest.raises(ValueError, match="must be finite"):
        jacobian(fig, np.full(43, np.inf), "l_hand")
    with pytest.raises(ValueError, match="unknown joint 'hand'"):
        jacobian(fig, np.zeros(43), "hand")
    with pytest.raises(ValueError, match="must be an ancestor of the effector 'l_hand'"):
        jacobian(fig, np.zeros(43), "l_hand", root="r_shoulder")
    with pytest.raises(ValueError, match="`h` must be a finite positive number"):
        finite_difference_jacobian(fig, np.zeros(43), "l_hand", h=0)
    with pytest.raises(ValueError, match=r"`world` must have shape \(22, 4, 4\)"):
        dof_axes(fig, np.zeros(43), np.zeros((21, 4, 4)))


@pytest.mark.parametrize("skeleton", [planar_chain(7), humanoid()], ids=["chain", "humanoid"])
def test_the_checked_path_gives_the_same_numbers_without_the_checks(skeleton):
    """A solver checks its pose once and runs the same FK with checked=True at every step."""
    rng = np.random.default_rng(8)
    theta = skeleton.check_pose(rng.uniform(-1.0, 1.0, (3, skeleton.n_dof)))
    world = forward_kinematics_vectorized(skeleton, theta)
    np.testing.assert_array_equal(forward_kinematics_vectorized(skeleton, theta, checked=True), world)
    np.testing.assert_array_equal(dof_axes(skeleton, theta, world, checked=True),
                                  dof_axes(skeleton, theta, world))
    np.testing.assert_array_equal(dof_axes(skeleton, theta, checked=True), dof_axes(skeleton, theta))
    np.testing.assert_array_equal(local_transforms(skeleton, theta, checked=True),
                                  local_transforms(skeleton, theta))
    bad = theta.copy()
    bad[0, 0] = np.nan
    with pytest.raises(ValueError, match="`pose` must be finite"):
        forward_kinematics_vectorized(skeleton, bad)  # the default still checks
