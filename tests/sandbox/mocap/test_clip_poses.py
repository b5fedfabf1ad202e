"""Tests for MotionClip.to_poses: it inverts MotionClip.from_poses on chapter 06's humanoid
(smooth random poses within the limits, away from gimbal lock), unwraps angles over frames,
maps joints by name, warns about the swing a hinge cannot make, and names bad input."""

import warnings

import numpy as np
import pytest

from sandbox.kinematics import Skeleton, humanoid
from sandbox.mocap import MotionClip
from sandbox.rotations import quat_from_axis_angle, quat_multiply


def smooth_poses(skeleton, frames, rng, margin=0.05):
    """Random poses drifting slowly inside the limits; the ball joints' middle angles kept
    at most 1.3 rad (gimbal lock is at pi/2)."""
    lo = np.maximum(skeleton.lower, -np.pi) + margin
    hi = np.minimum(skeleton.upper, np.pi) - margin
    middle = np.zeros(skeleton.n_dof, bool)
    for j, kind in enumerate(skeleton.joint_types):
        if kind == "ball":
            middle[skeleton.dof_start[j] + 1] = True
    lo[middle], hi[middle] = np.maximum(lo[middle], -1.3), np.minimum(hi[middle], 1.3)
    phase = rng.uniform(0, 2 * np.pi, skeleton.n_dof)
    speed = rng.uniform(0.5, 2.0, skeleton.n_dof)
    t = np.linspace(0.0, 3.0, frames)[:, None]
    return lo + (hi - lo) * 0.5 * (1 + np.sin(speed * t + phase))


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_to_poses_inverts_from_poses(seed):
    fig = humanoid()
    rng = np.random.default_rng(seed)
    poses = smooth_poses(fig, 60, rng)
    roots = fig.offsets[0] + rng.normal(0, 0.2, (60, 3))
    clip = MotionClip.from_poses(fig, poses, 1 / 30, roots)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no swing dropped, no gimbal lock
        back, back_roots = clip.to_poses(fig)
    np.testing.assert_allclose(back, poses, atol=1e-9)
    np.testing.assert_array_equal(back_roots, roots)


def test_angles_past_half_a_turn_are_unwrapped_over_frames():
    hinge = Skeleton(["a", "b"], [None, "a"], [[0, 0, 0], [1, 0, 0]],
                     joint_types=["fixed", "revolute"])
    angles = np.linspace(0.0, 5.0, 40)  # past pi: read back as -2pi + angle without unwrapping
    clip = MotionClip.from_poses(hinge, angles[:, None], 0.1)
    np.testing.assert_allclose(clip.to_poses(hinge)[0][:, 0], angles, atol=1e-12)


def test_joints_are_matched_by_name_and_rest_rotations_are_taken_out():
    rest = quat_from_axis_angle([0, 1, 0], 0.7)
    a = Skeleton(["root", "tip"], [None, "root"], [[0, 0, 0], [0, 1, 0]],
                 rest_rotations=[[1, 0, 0, 0], rest], joint_types="ball")
    b = Skeleton(["tip", "root"], ["root", None], [[0, 1, 0], [0, 0, 0]],
                 rest_rotations=[rest, [1, 0, 0, 0]], joint_types="ball")
    poses = np.array([[0.1, 0.2, 0.3, -0.4, 0.5, 0.6]])
    clip = MotionClip.from_poses(a, poses, 0.1)
    back, _ = clip.to_poses(b)  # b lists tip's three angles first
    np.testing.assert_allclose(back[0], np.r_[poses[0, 3:], poses[0, :3]], atol=1e-12)


def test_a_hinge_drops_the_swing_off_its_axis_and_says_how_much():
    balls = Skeleton(["a", "b"], [None, "a"], [[0, 0, 0], [1, 0, 0]], joint_types="ball")
    hinge = Skeleton(["a", "b"], [None, "a"], [[0, 0, 0], [1, 0, 0]],
                     joint_types=["ball", "revolute"], axes={"b": (0, 0, 1)})
    # b turns 0.8 about z then 0.3 about its own x: the twist about z is 0.8 exactly only
    # for the swing-twist split t = swing * twist; build it that way round
    twist = quat_from_axis_angle([0, 0, 1], 0.8)
    swing = quat_from_axis_angle([1, 0, 0], 0.3)
    q = np.stack([[1.0, 0, 0, 0], quat_multiply(swing, twist)])[None]
    clip = MotionClip(["a", "b"], [-1, 0], balls.offsets, [[0, 0, 0]], q, 0.1)
    with pytest.warns(UserWarning, match=r"'b' turns off its axis by up to 0.3 rad"):
        poses, _ = clip.to_poses(hinge)
    assert poses[0, 3] == pytest.approx(0.8, abs=1e-12)


@pytest.mark.parametrize("skeleton, word", [
    ("humanoid", "Skeleton"),
    (Skeleton(["pelvis"], [None], [[0, 0, 0]]), "not the other"),
])
def test_bad_skeletons_are_named(skeleton, word):
    fig = humanoid()
    clip = MotionClip.from_poses(fig, np.zeros((2, fig.n_dof)), 0.1)
    with pytest.raises(ValueError, match=word):
        clip.to_poses(skeleton)


def test_a_different_tree_is_named():
    a = Skeleton(["r", "x", "y"], [None, "r", "x"], np.eye(3))
    b = Skeleton(["r", "x", "y"], [None, "r", "r"], np.eye(3))
    clip = MotionClip.from_poses(a, np.zeros((1, 9)), 0.1)
    with pytest.raises(ValueError, match="joint 'y' has parent 'r'; in the clip its parent is 'x'"):
        clip.to_poses(b)
    with pytest.raises(ValueError, match="swing_tol"):
        clip.to_poses(a, swing_tol=-1.0)
