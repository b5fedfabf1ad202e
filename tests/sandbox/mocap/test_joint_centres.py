"""Tests for sandbox.mocap.joint_centres: pair midpoints are the joint centres exactly
without noise (and σ/√2 off with noise); bone lengths between pair centres are the
skeleton's links at every frame while single-marker bones breathe by their closed form;
IK fitted to noise-free centres puts the joints back on them; bad input names the
parameter."""

import numpy as np
import pytest

from sandbox.kinematics import humanoid
from sandbox.mocap import (
    Performance,
    bone_lengths,
    fit_poses,
    joint_centres_from_pairs,
    joint_centres_from_single,
    skin_markers,
    walk,
)
from sandbox.mocap import joint_centres as joint_centres_module


@pytest.fixture(scope="module")
def capture():
    perf = walk(n_steps=4, frame_time=1 / 60)
    markers, layout = skin_markers(perf)
    return perf, markers, layout


def test_pair_midpoints_are_the_joint_centres(capture):
    perf, markers, layout = capture
    centres = joint_centres_from_pairs(markers, layout)
    assert centres.shape == (perf.n_frames, len(layout.centres), 3)
    np.testing.assert_allclose(centres, perf.joint_positions(layout.centres), atol=1e-12)
    # The single marker is off the centre by its radius, at every frame.
    single = joint_centres_from_single(markers, layout)
    off = np.linalg.norm(single - centres, axis=-1)
    radius = np.linalg.norm(layout.offsets[layout.pairs[:, 0]], axis=1)
    np.testing.assert_allclose(off, np.broadcast_to(radius, off.shape), atol=1e-12)


def test_noise_on_the_markers_shrinks_by_root_two_at_the_midpoint(capture):
    perf, markers, layout = capture
    sigma = 0.004
    rng = np.random.default_rng(7)
    noisy = markers + rng.normal(0.0, sigma, markers.shape)
    error = joint_centres_from_pairs(noisy, layout) - perf.joint_positions(layout.centres)
    # (F * K * 3) ≈ 6000 samples: the sample std is within 3 % of σ/√2 with high probability.
    assert error.std() == pytest.approx(sigma / np.sqrt(2), rel=0.03)


def test_pair_bones_are_rigid_single_marker_bones_breathe(capture):
    perf, markers, layout = capture
    sk = perf.skeleton
    pair = bone_lengths(joint_centres_from_pairs(markers, layout), layout.bones)
    single = bone_lengths(joint_centres_from_single(markers, layout), layout.bones)
    assert pair.shape == single.shape == (perf.n_frames, len(layout.bones))
    assert pair.std(axis=0).max() < 1e-9
    # Parent-child bones are the skeleton's links.
    for b, (p, c) in enumerate(layout.bones):
        child = sk.index(layout.centres[c])
        if sk.names[int(sk.parents[child])] == layout.centres[p]:
            np.testing.assert_allclose(pair[:, b], sk.link_lengths[child], atol=1e-12)
    assert single.std(axis=0).max() > 5e-3
    # The thigh between the front hip and front knee markers, in the hip's frame:
    # |(0, -L - r_k sin k, r_k cos k - r_h)| with k the knee angle.
    b = [(layout.centres[p], layout.centres[c]) for p, c in layout.bones].index(("l_hip", "l_knee"))
    k = perf.poses[:, sk.dofs("l_knee")][:, 0]
    r_h, r_k, L = 0.08, 0.06, 0.43
    expected = np.hypot(L + r_k * np.sin(k), r_k * np.cos(k) - r_h)
    np.testing.assert_allclose(single[:, b], expected, atol=1e-12)
    assert single[:, b].std() > 5e-3


def test_bone_lengths_closed_form():
    centres = [[[0, 0, 0], [3, 4, 0], [3, 4, 12]], [[1, 1, 1], [1, 1, 2], [1, 1, 2]]]
    np.testing.assert_allclose(bone_lengths(centres, [[0, 1], [1, 2]]), [[5, 12], [1, 0]])


def test_fit_poses_recovers_joint_positions():
    perf = walk(n_steps=2, frame_time=1 / 30)
    markers, layout = skin_markers(perf)
    centres = joint_centres_from_pairs(markers, layout)
    fit = fit_poses(perf.skeleton, centres, layout.centres, perf.poses[0])
    assert fit.poses.shape == perf.poses.shape and fit.residuals.shape == (perf.n_frames,)
    np.testing.assert_allclose(fit.root_positions, perf.root_positions, atol=1e-12)
    assert fit.residuals.max() < 1e-5
    fitted = Performance(perf.skeleton, fit.poses, fit.root_positions, perf.frame_time)
    np.testing.assert_allclose(
        fitted.joint_positions(layout.centres), perf.joint_positions(layout.centres), atol=1e-4
    )
    sk = perf.skeleton
    assert (fit.poses >= sk.lower).all() and (fit.poses <= sk.upper).all()
    # Single-marker centres disagree with the bone lengths: IK cannot meet them.
    single = fit_poses(
        sk, joint_centres_from_single(markers, layout), layout.centres, perf.poses[0], max_iter=20
    )
    assert single.residuals.min() > 1e-3


def test_fit_poses_from_the_rest_pose_and_a_root_alone():
    perf = walk(n_steps=1, frame_time=0.1)
    names = ("pelvis", "l_hip", "l_knee", "l_ankle", "r_hip", "r_knee", "r_ankle")
    fit = fit_poses(perf.skeleton, perf.joint_positions(names), names)  # rest start: singular
    assert fit.residuals.max() < 1e-5
    only_root = fit_poses(perf.skeleton, perf.root_positions[:, None], ["pelvis"])
    np.testing.assert_array_equal(only_root.poses, np.zeros_like(perf.poses))


def test_bad_input_names_the_parameter(capture, monkeypatch):
    perf, markers, layout = capture
    with pytest.raises(ValueError, match="marker_set"):
        joint_centres_from_pairs(markers, "layout")
    with pytest.raises(ValueError, match="markers"):
        joint_centres_from_pairs(markers[:, :5], layout)
    hidden = markers.copy()
    hidden[3, 2] = np.nan
    with pytest.raises(ValueError, match="markers"):
        joint_centres_from_single(hidden, layout)
    with pytest.raises(ValueError, match="markers"):
        joint_centres_from_pairs(markers[:0], layout)
    with pytest.raises(ValueError, match="pairs"):
        bone_lengths(np.zeros((2, 3, 3)), [[0, 3]])
    with pytest.raises(ValueError, match="pairs"):
        bone_lengths(np.zeros((2, 3, 3)), [0, 1])
    with pytest.raises(ValueError, match="centres"):
        bone_lengths(np.zeros((2, 3)), [[0, 1]])
    sk = humanoid()
    centres = perf.joint_positions(("pelvis", "l_knee"))[:3]
    with pytest.raises(ValueError, match="skeleton"):
        fit_poses("humanoid", centres, ("pelvis", "l_knee"))
    with pytest.raises(ValueError, match="joints"):
        fit_poses(sk, centres, ("pelvis", "no_such_joint"))
    with pytest.raises(ValueError, match="joints"):
        fit_poses(sk, centres, ("l_hip", "l_knee"))  # no root
    with pytest.raises(ValueError, match="joints"):
        fit_poses(sk, centres, ("pelvis", "pelvis"))
    with pytest.raises(ValueError, match="centres"):
        fit_poses(sk, centres, ("pelvis", "l_knee", "l_hip"))
    with pytest.raises(ValueError, match="start_pose"):
        fit_poses(sk, centres, ("pelvis", "l_knee"), start_pose=np.zeros(5))
    for name, value in (("tol", 0.0), ("max_iter", 0), ("damping", -1.0)):
        with pytest.raises(ValueError, match=name):
            fit_poses(sk, centres, ("pelvis", "l_knee"), **{name: value})
    monkeypatch.setattr(joint_centres_module, "MAX_FIT_FRAMES", 2)
    with pytest.raises(ValueError, match="MAX_FIT_FRAMES"):
        fit_poses(sk, centres, ("pelvis", "l_knee"))
