"""Tests for sandbox.mocap.transitions: the pose distance against a slow per-pair oracle
(scipy's Rotation), zero on the diagonal, symmetric, blind to turning and moving a clip about
y but not to lifting it; alignment matches root places and headings; the blend weights are
smoothstep with 0 and 1 at the ends and the blended rotations are scipy's Slerp; a
crossfade of a clip with itself is the clip; the best transition agrees with a brute-force
search; stitched clips have the expected length, real BVH segments included; bad input
names the parameter."""

from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation, Slerp

from sandbox.kinematics import humanoid
from sandbox.mocap import (
    MotionClip,
    align,
    best_transition,
    blend_weights,
    crossfade,
    heading,
    pose_distance,
    read_bvh,
    stitch,
    walk,
)

BVH = Path(__file__).resolve().parents[3] / ".." / "shared" / "data" / "bvh" / "mocapbank.bvh"


@pytest.fixture(scope="module")
def clip():
    return walk(n_steps=3, frame_time=1 / 30).clip()


def rot(q):
    return Rotation.from_quat(np.array(q)[..., [1, 2, 3, 0]])  # scipy is scalar last


def turned(clip, angle, shift):
    """The clip turned by ``angle`` about the vertical line through the origin, then moved
    by ``shift``."""
    turn = Rotation.from_rotvec([0.0, angle, 0.0])
    roots = turn.apply(np.array(clip.root_positions)) + shift
    root_q = (turn * rot(clip.rotations[:, 0])).as_quat()[:, [3, 0, 1, 2]]
    q = np.array(clip.rotations)
    q[:, 0] = root_q
    return clip.with_motion(roots, q)


def slow_distance(a, b):
    """Frame by frame: the root's heading from its forward axis, the cloud turned back."""
    def cloud(c, f):
        p = c.world_positions()[f]
        forward = rot(c.rotations[f, 0]).apply([0.0, 0.0, 1.0])
        h = np.arctan2(forward[0], forward[2])
        rel = p - [p[0, 0], 0.0, p[0, 2]]
        return Rotation.from_rotvec([0.0, -h, 0.0]).apply(rel)

    return np.array([[np.sqrt(((cloud(a, i) - cloud(b, k)) ** 2).sum())
                      for k in range(b.n_frames)] for i in range(a.n_frames)])


def test_pose_distance_agrees_with_a_slow_oracle(clip):
    a, b = clip.frames(0, 12), turned(clip.frames(20, 30), 0.8, [1.0, 0.0, -2.0])
    np.testing.assert_allclose(pose_distance(a, b), slow_distance(a, b), atol=1e-12)


def test_pose_distance_is_zero_on_the_diagonal_and_symmetric(clip):
    D = pose_distance(clip, clip)
    assert D.shape == (clip.n_frames, clip.n_frames)
    np.testing.assert_array_equal(np.diag(D), 0.0)
    np.testing.assert_allclose(D, D.T, atol=1e-12)
    a, b = clip.frames(0, 15), clip.frames(10, 40)
    np.testing.assert_allclose(pose_distance(a, b), pose_distance(b, a).T, atol=1e-12)
    assert D[0, 1:].min() > 0


@pytest.mark.parametrize("angle, shift", [(0.7, [0.5, 0.0, -3.0]), (-2.5, [0.0, 0.0, 0.0]),
                                          (np.pi, [10.0, 0.0, 4.0])])
def test_pose_distance_ignores_turning_and_moving_about_y(clip, angle, shift):
    moved = turned(clip, angle, shift)
    np.testing.assert_allclose(pose_distance(clip, moved), pose_distance(clip, clip),
                               atol=1e-12)


def test_pose_distance_sees_heights(clip):
    lifted = clip.with_motion(clip.root_positions + [0.0, 0.1, 0.0], clip.rotations)
    # every joint 0.1 higher: the clouds differ by 0.1 in each of J points
    np.testing.assert_allclose(np.diag(pose_distance(clip, lifted)),
                               0.1 * np.sqrt(clip.n_joints), rtol=1e-12)


@pytest.mark.parametrize("frame_a, frame_b", [(0, 0), (7, 30), (40, 3)])
def test_align_matches_root_places_and_headings(clip, frame_a, frame_b):
    other = turned(clip, 2.0, [3.0, 0.0, 1.0])
    moved = align(other, frame_b, clip, frame_a)
    np.testing.assert_allclose(moved.root_positions[frame_b, ::2],
                               clip.root_positions[frame_a, ::2], atol=1e-12)
    np.testing.assert_array_equal(moved.root_positions[:, 1], other.root_positions[:, 1])
    turn = heading(moved)[frame_b] - heading(clip)[frame_a]
    assert np.cos(turn) == pytest.approx(1.0, abs=1e-15) and abs(np.sin(turn)) < 1e-12
    np.testing.assert_array_equal(moved.rotations[:, 1:], other.rotations[:, 1:])
    # a rigid move: the clip's own pose distances and its path's shape are kept
    step = np.diff(moved.root_positions, axis=0)
    np.testing.assert_allclose(np.linalg.norm(step, axis=1),
                               np.linalg.norm(np.diff(other.root_positions, axis=0), axis=1),
                               atol=1e-12)
    np.testing.assert_allclose(pose_distance(moved, clip), pose_distance(other, clip),
                               atol=1e-12)


def test_blend_weights_are_smoothstep_from_0_to_1():
    w = blend_weights(7)
    u = np.arange(7) / 6
    np.testing.assert_allclose(w, 3 * u**2 - 2 * u**3, atol=1e-15)
    assert w[0] == 0.0 and w[-1] == 1.0 and np.all(np.diff(w) > 0)
    assert blend_weights(2).tolist() == [0.0, 1.0]


def test_a_crossfade_of_a_clip_with_itself_is_the_clip(clip):
    for frame in (0, 10, clip.n_frames - 8):
        same = crossfade(clip, clip, frame, frame, 8)
        assert same.n_frames == clip.n_frames
        np.testing.assert_allclose(same.rotations, clip.rotations, atol=1e-12)
        np.testing.assert_allclose(same.root_positions, clip.root_positions, atol=1e-12)


def test_a_crossfade_blends_by_slerp_between_its_ends(clip):
    a, b = clip.frames(0, 40), turned(clip.frames(15), 1.2, [2.0, 0.0, 0.0])
    fa, fb, n = 20, 6, 9
    out = crossfade(a, b, fa, fb, n)
    moved = align(b, fb, a, fa)
    assert out.n_frames == fa + b.n_frames - fb
    np.testing.assert_array_equal(out.rotations[:fa], a.rotations[:fa])
    np.testing.assert_allclose(out.rotations[fa + n:], moved.rotations[fb + n:], atol=1e-15)
    np.testing.assert_allclose(out.rotations[fa], a.rotations[fa], atol=1e-12)  # weight 0
    np.testing.assert_allclose(out.rotations[fa + n - 1], moved.rotations[fb + n - 1],
                               atol=1e-12)  # weight 1
    w = blend_weights(n)
    for m in range(1, n - 1):
        for j in (0, clip.index("l_hip"), clip.index("r_knee")):
            ends = rot(np.stack([a.rotations[fa + m, j], moved.rotations[fb + m, j]]))
            expected = Slerp([0.0, 1.0], ends)([w[m]])
            got = rot(out.rotations[fa + m, j])
            assert (got.inv() * expected).magnitude()[0] < 1e-12
        p = (1 - w[m]) * a.root_positions[fa + m] + w[m] * moved.root_positions[fb + m]
        np.testing.assert_allclose(out.root_positions[fa + m], p, atol=1e-12)


def test_best_transition_agrees_with_a_brute_force_search(clip):
    a, b = clip.frames(0, 25), turned(clip.frames(30), 0.4, [1.0, 0.0, 1.0])
    n = 5
    D = slow_distance(a, b)
    best = min(((np.mean([D[i + m, k + m] for m in range(n)]), i, k)
                for i in range(a.n_frames - n + 1) for k in range(b.n_frames - n + 1)))
    cut = best_transition(a, b, n)
    assert (cut.frame_a, cut.frame_b) == best[1:]
    assert cut.distance == pytest.approx(best[0], abs=1e-12)
    later = best_transition(a, b, n, min_frame_a=15, max_frame_b=3)
    assert later.frame_a >= 15 and later.frame_b <= 3


def test_best_transition_finds_where_a_clip_repeats(clip):
    # the walk repeats after one gait cycle (2 steps at 1.8 steps/s, 30 frames/s)
    a, b = clip.frames(0, 20), turned(clip.frames(10), -0.5, [0.0, 0.0, 0.0])
    cut = best_transition(a, b, 4)
    assert cut.frame_a - cut.frame_b == 10 and cut.distance < 1e-12


def test_a_stitched_clip_has_the_expected_length(clip):
    parts = [clip.frames(0, 30), turned(clip.frames(20, 60), 1.0, [5.0, 0.0, 0.0]),
             clip.frames(35)]
    made = stitch(parts, 6)
    assert len(made.transitions) == 2
    length = parts[0].n_frames
    for cut, part in zip(made.transitions, parts[1:], strict=True):
        assert cut.frame_a < length and cut.frame_b <= part.n_frames - 6
        length = cut.frame_a + part.n_frames - cut.frame_b
    assert made.clip.n_frames == length
    assert stitch(parts[:1], 6).clip is parts[0]


def test_two_real_clips_are_stitched():
    if not BVH.exists():
        pytest.skip("the shared BVH files are not here")
    capture = read_bvh(BVH).to_clip()
    first, second = capture.frames(0, 201), capture.frames(250, 456)
    made = stitch([first, second], 10)
    (cut,) = made.transitions
    assert made.clip.n_frames == cut.frame_a + second.n_frames - cut.frame_b
    assert 100 <= cut.frame_a <= 191 and 0 <= cut.frame_b <= 98  # keep = 0.5 of each
    # no jump at the seams: the root moves no more per frame than in the capture
    speed = np.linalg.norm(np.diff(made.clip.root_positions, axis=0), axis=1)
    assert speed.max() <= 1.5 * np.linalg.norm(np.diff(capture.root_positions, axis=0),
                                                axis=1).max()


def test_clips_of_other_skeletons_or_frame_times_are_refused(clip):
    other = MotionClip(["a", "b"], [-1, 0], [[0, 0, 0], [0, 1, 0]], np.zeros((5, 3)),
                       np.tile([1.0, 0, 0, 0], (5, 2, 1)), clip.frame_time)
    with pytest.raises(ValueError, match="same skeleton"):
        pose_distance(clip, other)
    slower = clip.frames(0, None, 2)
    with pytest.raises(ValueError, match="same frame time"):
        crossfade(clip, slower, 0, 0, 3)
    fig = humanoid()
    longer = fig.with_offsets(fig.offsets * [1.0, 1.1, 1.0])
    longer = MotionClip.from_poses(longer, np.zeros((5, 43)), 1 / 30)
    with pytest.raises(ValueError, match="offsets of joint 'l_knee' differ"):
        stitch([clip, longer], 3)


@pytest.mark.parametrize("call, word", [
    (lambda c: crossfade(c, c, 0, 0, 1), "blend_frames"),
    (lambda c: crossfade(c, c, 0, 0, 10**6), "blend_frames"),
    (lambda c: crossfade(c, c, c.n_frames - 3, 0, 4), "frame_a"),
    (lambda c: crossfade(c, c, 0, -1, 4), "frame_b"),
    (lambda c: crossfade("c", c, 0, 0, 4), "clip_a"),
    (lambda c: align(c, c.n_frames, c, 0), "frame_b"),
    (lambda c: align(c, 0, c, 1.5), "frame_a"),
    (lambda c: best_transition(c, c, 4, min_frame_a=c.n_frames), "min_frame_a"),
    (lambda c: best_transition(c, c, 4, max_frame_b=-1), "max_frame_b"),
    (lambda c: stitch([], 4), "clips"),
    (lambda c: stitch(c, 4), "clips"),
    (lambda c: stitch([c, "c"], 4), r"clips\[1\]"),
    (lambda c: stitch([c, c], 4, keep=1.5), "keep"),
    (lambda c: heading("c"), "clip"),
    (lambda c: blend_weights(2.0), "blend_frames"),
])
def test_bad_input_names_the_parameter(clip, call, word):
    with pytest.raises(ValueError, match=word):
        call(clip)


def test_too_many_pairs_are_refused(clip, monkeypatch):
    import sandbox.mocap.transitions as transitions

    monkeypatch.setattr(transitions, "MAX_POSE_PAIRS", 100)
    with pytest.raises(ValueError, match="MAX_POSE_PAIRS"):
        pose_distance(clip, clip)
