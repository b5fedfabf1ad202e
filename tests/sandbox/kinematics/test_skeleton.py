"""Tests for sandbox.kinematics.skeleton: the tree (parents in any order, one root, no cycle),
the pose vector and its helpers, the joints' own turns and the axes of their parameters, the
levels of the tree, link lengths, and bad input.

scipy's Rotation is the independent reference for the joints' turns (rotation vectors for
revolute joints, intrinsic x-y-z Euler angles for ball joints).
"""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from sandbox.kinematics import forward_kinematics, joint_positions
from sandbox.kinematics import check_limits, Skeleton
from sandbox.kinematics.skeleton import MAX_JOINTS
from sandbox.kinematics import humanoid, planar_chain
from sandbox.rotations import matrix_from_axis_angle, matrix_from_quat

TOL = 1e-12


def skew(a):
    return np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])


# -- (a) reference values -------------------------------------------------------------------

def test_ball_joint_is_intrinsic_xyz_like_scipy():
    sk = Skeleton(["a", "b"], [None, "a"], [[0, 0, 0], [0, 1, 0]], joint_types=["ball", "fixed"])
    rng = np.random.default_rng(0)
    for angles in rng.uniform(-3, 3, (20, 3)):
        W = forward_kinematics(sk, angles)
        R = Rotation.from_euler("XYZ", angles).as_matrix()
        np.testing.assert_allclose(sk.local_rotations(angles)[0], R, atol=TOL)
        np.testing.assert_allclose(W[0, :3, :3], R, atol=TOL)
        np.testing.assert_allclose(W[1, :3, 3], R @ [0, 1, 0], atol=TOL)


def test_rest_rotation_turns_the_frame_before_the_joint():
    q = np.array([np.cos(np.pi / 4), 0.0, 0.0, np.sin(np.pi / 4)])  # +90 deg about z
    sk = Skeleton(["a", "b", "c"], [None, "a", "b"], [[1, 2, 3], [1, 0, 0], [1, 0, 0]],
                  rest_rotations=[[1, 0, 0, 0], q, [1, 0, 0, 0]],
                  joint_types=["fixed", "revolute", "fixed"], axes={"b": (0, 0, 1)})
    W = forward_kinematics(sk, [0.0])
    np.testing.assert_allclose(W[2, :3, 3], [2, 3, 3], atol=TOL)  # b at (2,2,3); c one step along +y
    W = forward_kinematics(sk, [np.pi / 2])
    np.testing.assert_allclose(W[2, :3, 3], [1, 2, 3], atol=TOL)  # turned on to -x


def test_link_lengths_and_stretching():
    arm = planar_chain(2, [1.0, 0.5])
    np.testing.assert_allclose(arm.link_lengths, [0.0, 1.0, 0.5])
    long = arm.with_offsets(arm.offsets * [[1], [2], [2]])
    np.testing.assert_allclose(joint_positions(long, [0.0, 0.0])[-1], [3.0, 0.0, 0.0])
    moved = arm.with_root([0, 1, 0])
    np.testing.assert_allclose(joint_positions(moved, [0.0, 0.0])[-1], [1.5, 1.0, 0.0])
    np.testing.assert_array_equal(moved.lower, arm.lower)


def test_pose_helpers():
    fig = humanoid()
    pose = fig.make_pose({"l_elbow": 30, "l_hip": [10, 0, -5]}, degrees=True)
    assert pose[fig.dofs("l_elbow")][0] == pytest.approx(np.pi / 6)
    np.testing.assert_allclose(pose[fig.dofs("l_hip")], np.deg2rad([10, 0, -5]))
    assert fig.dof_names[fig.dofs("l_hip")][1] == "l_hip.y"
    wild = np.full(fig.n_dof, 10.0)
    clamped = fig.clamp(wild)
    assert np.all(clamped <= fig.upper) and np.all(clamped >= fig.lower)
    assert wild[0] == 10.0  # input untouched
    np.testing.assert_array_equal(fig.chain("l_hand", "chest"),
                                  [fig.index(n) for n in ("chest", "l_shoulder", "l_elbow",
                                                          "l_wrist", "l_hand")])
    np.testing.assert_array_equal(fig.chain_dofs("l_knee", "l_hip"),
                                  np.r_[fig.dofs("l_hip").start:fig.dofs("l_knee").stop])


def test_revolute_joints_turn_about_their_axis_like_scipy():
    rng = np.random.default_rng(20)
    axis = rng.normal(size=3)
    rest = np.roll(Rotation.random(random_state=3).as_quat(), 1)
    sk = Skeleton(["a", "b"], [None, "a"], [[0, 0, 0], [1, 0, 0]], rest_rotations=[rest, [1, 0, 0, 0]],
                  joint_types=["revolute", "fixed"], axes=[axis, [0, 0, 1]])
    for angle in rng.uniform(-4, 4, 10):
        expected = Rotation.from_quat(np.roll(rest, -1)) * Rotation.from_rotvec(
            angle * axis / np.linalg.norm(axis))
        np.testing.assert_allclose(sk.local_rotations([angle])[0], expected.as_matrix(), atol=TOL)
        np.testing.assert_allclose(  # the precomputed Rodrigues terms: the core's formula
            sk.local_rotations([angle])[0],
            matrix_from_quat(rest) @ matrix_from_axis_angle(axis, angle), atol=TOL)
    np.testing.assert_allclose(sk.local_rotations([0.0])[1], np.eye(3), atol=TOL)


def test_local_rotations_keep_batch_shapes():
    fig = humanoid()
    poses = np.random.default_rng(21).uniform(-1, 1, (2, 3, fig.n_dof))
    R = fig.local_rotations(poses)
    assert R.shape == (2, 3, fig.n_joints, 3, 3)
    np.testing.assert_allclose(R[1, 2], fig.local_rotations(poses[1, 2]), atol=TOL)


# -- (b) properties ---------------------------------------------------------------------------

def test_local_dof_axes_are_the_derivatives_of_the_joints_turns():
    """dR/dθ_k = R [a_k]x for the axis a_k of parameter k in the joint's turned frame."""
    fig = humanoid()
    rng = np.random.default_rng(22)
    h = 1e-6
    for _ in range(3):
        pose = rng.uniform(-1.2, 1.2, fig.n_dof)
        R, axes = fig.local_rotations(pose), fig.local_dof_axes(pose)
        np.testing.assert_allclose(np.linalg.norm(axes, axis=-1), 1.0, atol=TOL)
        for k in range(fig.n_dof):
            j = fig.dof_joint[k]
            step = np.zeros(fig.n_dof)
            step[k] = h
            dR = (fig.local_rotations(pose + step)[j] - fig.local_rotations(pose - step)[j]) / (2 * h)
            np.testing.assert_allclose(dR, R[j] @ skew(axes[k]), atol=1e-8)


def test_levels_walk_the_tree_one_depth_at_a_time():
    for sk in (planar_chain(6), humanoid()):
        seen = {sk.root}
        for depth, (joints, parents) in enumerate(sk.levels, start=1):
            joints = np.arange(sk.n_joints)[joints]
            np.testing.assert_array_equal(np.arange(sk.n_joints)[parents], sk.parents[joints])
            assert np.all(sk.depth[joints] == depth) and set(sk.parents[joints]) <= seen
            seen |= set(joints.tolist())
        assert seen == set(range(sk.n_joints))
    assert all(isinstance(j, slice) and isinstance(p, slice) for j, p in planar_chain(6).levels)
    assert Skeleton(["a"], [None], [[0, 0, 0]]).levels == ()


def test_chain_messages_name_the_callers_parameters():
    arm = planar_chain(2)
    with pytest.raises(ValueError, match="`goals\\[0\\].effector` names an unknown joint 'hand'"):
        arm.chain("hand", params=("goals[0].effector", "goals[0].root"))
    with pytest.raises(ValueError, match="`goals\\[0\\].root` 'tip' must be an ancestor"):
        arm.chain_dofs("j1", "tip", params=("goals[0].effector", "goals[0].root"))
    assert arm.index("j1", "effector") == 1 and arm.dofs("j1", "values") == slice(1, 2)


def test_check_limits_keeps_infinities_and_refuses_nan():
    np.testing.assert_array_equal(check_limits("limits", [(0, np.inf)]), [[0.0, np.inf]])
    with pytest.raises(ValueError, match="`limits` must not contain NaN"):
        check_limits("limits", [(0, np.nan)])
    with pytest.raises(ValueError, match="`limits\\['knee'\\]` must be numeric"):
        check_limits("limits['knee']", "wide")


# -- bad input ------------------------------------------------------------------------------

def three(parents, **kw):
    return Skeleton(["a", "b", "c"], parents, np.zeros((3, 3)), **kw)


@pytest.mark.parametrize("parents, message", [
    ([None, "a", "x"], "unknown joint 'x'"),
    ([None, "a", 7], r"index in \[0, 2\]"),
    ([None, None, "a"], "exactly one root"),
    (["c", "a", "b"], "got none, and the joints form a cycle: a -> c -> b -> a"),
    ([None, "c", "b"], "cycle: b -> c -> b"),
    ([None, "b", "a"], "cycle: b -> b"),
    ([None, "a"], "one entry per joint"),
    ([None, "a", 1.5], "a joint name, an index or None"),
])
def test_bad_parents_are_named(parents, message):
    with pytest.raises(ValueError, match=message):
        three(parents)


@pytest.mark.parametrize("kwargs, message", [
    ({"joint_types": "hinge"}, "must be one of 'revolute', 'ball', 'fixed'; got 'hinge'"),
    ({"joint_types": ["ball"] * 2}, "one per joint"),
    ({"joint_types": "revolute", "axes": {"b": (0, 0, 0)}}, "non-zero vector"),
    ({"axes": {"zz": (1, 0, 0)}}, "unknown joint 'zz'"),
    ({"axes": np.ones((2, 3))}, "one row per joint"),
    ({"joint_types": "revolute", "limits": {"a": (1, -1)}}, r"low <= high; got \(1, -1\)"),
    ({"joint_types": "revolute", "limits": {"a": (np.nan, 1)}}, "NaN"),
    ({"joint_types": ["fixed", "ball", "ball"], "limits": {"a": (0, 1)}}, "fixed joint 'a'"),
    ({"joint_types": "ball", "limits": {"a": [(0, 1)] * 2}}, "one .low, high. pair or 3 pairs"),
    ({"joint_types": "ball", "limits": np.zeros((4, 2))}, r"shape \(n_dof, 2\) = \(9, 2\)"),
    ({"rest_rotations": np.zeros((3, 4))}, "non-zero quaternions"),
    ({"rest_rotations": np.ones((2, 4))}, "one row per joint"),
])
def test_bad_joint_descriptions_are_named(kwargs, message):
    with pytest.raises(ValueError, match=message):
        three([None, "a", "b"], **kwargs)


def test_bad_names_and_offsets():
    with pytest.raises(ValueError, match="unique; got 'a' at indices 0 and 1"):
        Skeleton(["a", "a"], [None, 0], np.zeros((2, 3)))
    with pytest.raises(ValueError, match="non-empty strings"):
        Skeleton(["a", ""], [None, 0], np.zeros((2, 3)))
    with pytest.raises(ValueError, match="at least one joint"):
        Skeleton([], [], np.zeros((0, 3)))
    with pytest.raises(ValueError, match="`offsets` must be finite"):
        Skeleton(["a", "b"], [None, 0], [[0, 0, 0], [np.nan, 0, 0]])
    with pytest.raises(ValueError, match="one row per joint"):
        Skeleton(["a", "b"], [None, 0], np.zeros((3, 3)))


def test_too_many_joints_is_refused_with_the_limit():
    n = MAX_JOINTS + 1
    with pytest.raises(ValueError, match="exceeds the limit 10,000"):
        Skeleton([f"j{k}" for k in range(n)], [None] + list(range(n - 1)), np.zeros((n, 3)))


def test_bad_pose_values_are_named():
    fig = humanoid()
    with pytest.raises(ValueError, match="joint 'l_hand' is fixed"):
        fig.make_pose({"l_hand": 1.0})
    with pytest.raises(ValueError, match=r"must have 3 value\(s\); got 2"):
        fig.make_pose({"l_hip": [1.0, 2.0]})
    with pytest.raises(ValueError, match="must have 43 values"):
        fig.local_rotations(np.zeros(42))
