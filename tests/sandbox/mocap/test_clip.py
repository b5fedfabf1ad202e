"""Tests for sandbox.mocap.clip: a clip made from chapter 06 poses has the world positions of
chapter 06's forward kinematics (an independent path: matrices, one pose at a time); world
rotations agree with scipy's Rotation; slicing keeps the frames; bad input names the
parameter."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from sandbox.kinematics import forward_kinematics_vectorized, humanoid, joint_positions
from sandbox.mocap import MotionClip


@pytest.fixture(scope="module")
def walkish():
    skeleton = humanoid()
    rng = np.random.default_rng(4)
    poses = skeleton.clamp(rng.normal(0.0, 0.3, (40, skeleton.n_dof)))
    roots = skeleton.offsets[0] + rng.normal(0.0, 0.1, (40, 3))
    return skeleton, poses, roots, MotionClip.from_poses(skeleton, poses, 1 / 30, roots)


def test_world_positions_are_chapter_06_forward_kinematics(walkish):
    skeleton, poses, roots, clip = walkish
    expected = np.stack([joint_positions(skeleton.with_root(r), p) for r, p in zip(roots, poses,
                                                                                  strict=True)])
    np.testing.assert_allclose(clip.world_positions(), expected, atol=1e-12)


def test_world_rotations_agree_with_scipy(walkish):
    skeleton, poses, roots, clip = walkish
    world = forward_kinematics_vectorized(skeleton, poses)[..., :3, :3]
    q = clip.world_rotations()
    ours = Rotation.from_quat(q[..., [1, 2, 3, 0]].reshape(-1, 4)).as_matrix()  # scalar last
    np.testing.assert_allclose(ours, world.reshape(-1, 3, 3), atol=1e-12)


def test_times_slices_and_skeleton(walkish):
    skeleton, _, roots, clip = walkish
    assert clip.n_frames == 40 and clip.n_joints == 22
    assert clip.duration == pytest.approx(39 / 30)
    half = clip.frames(0, None, 2)
    assert half.n_frames == 20 and half.frame_time == pytest.approx(2 / 30)
    np.testing.assert_allclose(half.world_positions(), clip.world_positions()[::2], atol=1e-12)
    rest = clip.skeleton()
    assert rest.names == skeleton.names and rest.n_dof == 3 * 22
    np.testing.assert_allclose(rest.offsets[0], roots[0])
    assert clip.index("l_knee") == skeleton.names.index("l_knee")


@pytest.mark.parametrize("change, word", [
    ({"names": ["a", "a"]}, "unique"),
    ({"parents": [0, -1]}, "root"),
    ({"parents": [-1, 1]}, "before its children"),
    ({"offsets": np.zeros((3, 3))}, "offsets"),
    ({"root_positions": np.zeros((2, 2))}, "root_positions"),
    ({"rotations": np.zeros((2, 2, 4))}, "zero quaternion"),
    ({"rotations": np.ones((3, 2, 4))}, "rotations"),
    ({"frame_time": 0.0}, "frame_time"),
    ({"offsets": [[0, 0, 0], [np.nan, 0, 0]]}, "offsets"),
])
def test_bad_input_names_the_parameter(change, word):
    args = {"names": ["hip", "knee"], "parents": [-1, 0], "offsets": [[0, 0, 0], [0, -1, 0]],
            "root_positions": np.zeros((2, 3)), "rotations": np.tile([1.0, 0, 0, 0], (2, 2, 1)),
            "frame_time": 0.1}
    args.update(change)
    with pytest.raises(ValueError, match=word):
        MotionClip(**args)


def test_an_unknown_joint_is_named(walkish):
    with pytest.raises(ValueError, match="no joint 'tail'"):
        walkish[3].index("tail")
