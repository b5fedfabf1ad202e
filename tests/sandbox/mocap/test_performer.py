"""Tests for sandbox.mocap.performer: the walk's world positions agree with chapter 06's
matrix forward kinematics one frame at a time; the stance foot is planted (no slide, on the
ground) and slides by the closed-form amount when the root's travel is scaled; the gait has
the shape it claims (speed, knee, arms against legs, pelvis bob); skin markers ride rigidly
on their joints; bad input names the parameter."""

import numpy as np
import pytest

from sandbox.kinematics import forward_kinematics, humanoid
from sandbox.mocap import MarkerSet, MotionClip, Performance, skin_markers, walk
from sandbox.mocap import performer as performer_module

CADENCE, STRIDE, STANCE = 1.8, 1.0, 0.6


@pytest.fixture(scope="module")
def perf():
    return walk(n_steps=4, stride=STRIDE, cadence=CADENCE, frame_time=1 / 60)


def stance_intervals(perf, shift):
    """Ground-truth stance frames of one foot (left: shift 0, right: 0.5), as index runs."""
    phase = (perf.times * CADENCE / 2 + shift) % 1.0
    idx = np.flatnonzero(phase < STANCE)
    return np.split(idx, np.flatnonzero(np.diff(idx) > 1) + 1)


def slow_positions(perf):
    """World joint positions by chapter 06's matrix-stack FK, one frame at a time."""
    sk = perf.skeleton
    return np.stack(
        [
            forward_kinematics(sk.with_root(r), p)[:, :3, 3]
            for p, r in zip(perf.poses, perf.root_positions, strict=True)
        ]
    )


def test_shapes_frames_and_limits(perf):
    F = round(4 / CADENCE * 60) + 1
    assert isinstance(perf, Performance)
    assert perf.poses.shape == (F, 43) and perf.root_positions.shape == (F, 3)
    assert perf.frame_time == pytest.approx(1 / 60) and perf.n_frames == F
    sk = perf.skeleton
    assert (perf.poses >= sk.lower).all() and (perf.poses <= sk.upper).all()


def test_joint_positions_agree_with_matrix_forward_kinematics(perf):
    np.testing.assert_allclose(perf.joint_positions(), slow_positions(perf), atol=1e-12)
    np.testing.assert_allclose(perf.clip().world_positions(), slow_positions(perf), atol=1e-12)
    assert isinstance(perf.clip(), MotionClip)
    two = perf.joint_positions(["l_toe", "pelvis"])
    np.testing.assert_allclose(two[:, 1], perf.root_positions, atol=1e-12)


@pytest.mark.parametrize("side, shift", [("l", 0.0), ("r", 0.5)])
def test_stance_foot_is_planted_on_the_ground(perf, side, shift):
    ankle, toe = np.moveaxis(perf.joint_positions([f"{side}_ankle", f"{side}_toe"]), 1, 0)
    runs = stance_intervals(perf, shift)
    assert len(runs) >= 2
    for run in runs:
        # No slip at all (round-off only), the ankle at its rest height, the toe on the floor.
        assert np.ptp(ankle[run], axis=0).max() < 1e-12
        np.testing.assert_allclose(ankle[run, 1], 0.05, atol=1e-12)
        np.testing.assert_allclose(toe[run, 1], 0.0, atol=1e-12)
    # Consecutive plants of one foot are one stride apart along +z.
    z = [ankle[run[0], 2] for run in runs]
    np.testing.assert_allclose(np.diff(z), STRIDE, atol=1e-12)
    # In swing the foot clears the floor (it leaves it at the first swing frame).
    swing = np.setdiff1d(np.arange(perf.n_frames), np.concatenate(runs))
    assert toe[swing, 1].min() > -1e-12 and ankle[swing, 1].max() == pytest.approx(0.13, abs=1e-3)


def test_skate_slides_the_stance_foot_by_the_closed_form_amount(perf):
    skate = 0.05
    sliding = walk(n_steps=4, stride=STRIDE, cadence=CADENCE, skate=skate)
    np.testing.assert_array_equal(sliding.poses, perf.poses)  # the legs are unchanged
    ankle = sliding.joint_positions(["l_ankle"])[:, 0]
    speed = STRIDE * CADENCE / 2
    for run in stance_intervals(perf, 0.0):
        slide = ankle[run[-1], 2] - ankle[run[0], 2]
        assert slide == pytest.approx(skate * speed * (len(run) - 1) / 60, rel=1e-9)
        assert np.ptp(ankle[run][:, [0, 1]], axis=0).max() < 1e-12  # it slides along z only
    # A whole stance lasts STANCE of a cycle: the slide is skate * stance * stride, to a frame.
    full = max(len(r) for r in stance_intervals(perf, 0.0))
    assert skate * speed * (full - 1) / 60 == pytest.approx(
        skate * STANCE * STRIDE, abs=skate * speed / 60
    )


def test_gait_shape(perf):
    sk = perf.skeleton
    root = perf.root_positions
    # The pelvis travels at stride * cadence / 2, bobbing a few centimetres.
    speed = (root[-1, 2] - root[0, 2]) / (perf.times[-1] - perf.times[0])
    assert speed == pytest.approx(STRIDE * CADENCE / 2, rel=1e-12)
    assert 0.02 < np.ptp(root[:, 1]) < 0.07
    # Highest near mid-stance (phase stance / 2 of either foot), lowest in double support.
    phase = (perf.times * CADENCE / 2) % 0.5
    assert abs(phase[np.argmax(root[:, 1])] - STANCE / 2 % 0.5) < 0.06
    knee = perf.poses[:, sk.dofs("l_knee")][:, 0]
    stance = np.concatenate(stance_intervals(perf, 0.0))
    assert np.degrees(knee[stance]).min() == pytest.approx(12.0, abs=0.1)  # nearly straight
    assert np.degrees(knee[stance]).max() < 35.0
    assert 45.0 < np.degrees(knee).max() < 60.0  # the swing knee folds
    # Arms swing against the legs: the left arm goes forward (negative x) as the left leg
    # goes back (positive x), and the two arms are mirror images.
    l_arm, r_arm = (
        perf.poses[:, sk.dofs("l_shoulder")][:, 0],
        perf.poses[:, sk.dofs("r_shoulder")][:, 0],
    )
    l_hip = perf.poses[:, sk.dofs("l_hip")][:, 0]
    assert np.corrcoef(l_arm, l_hip)[0, 1] < -0.8
    np.testing.assert_allclose(l_arm, -r_arm, atol=1e-12)


def test_another_body_walks_planted():
    base = humanoid()
    offsets = base.offsets.copy()
    for side in "lr":
        for joint in ("knee", "ankle"):
            offsets[base.index(f"{side}_{joint}")] *= 1.15  # longer legs
    tall = walk(n_steps=2, skeleton=base.with_offsets(offsets))
    ankle = tall.joint_positions(["l_ankle"])[:, 0]
    for run in stance_intervals(tall, 0.0):
        assert np.ptp(ankle[run], axis=0).max() < 1e-12


def test_markers_ride_rigidly_on_their_joints(perf):
    markers, layout = skin_markers(perf)
    assert isinstance(layout, MarkerSet)
    M = len(layout.names)
    assert markers.shape == (perf.n_frames, M, 3) == (perf.n_frames, 32, 3)
    assert len(set(layout.names)) == M and layout.pairs.shape == (15, 2)
    for joint in ("l_elbow", "r_elbow", "l_knee", "r_knee", "l_ankle", "r_ankle"):
        assert joint in layout.centres
    centres = perf.joint_positions(layout.joints)
    distance = np.linalg.norm(markers - centres, axis=-1)
    np.testing.assert_allclose(
        distance,
        np.broadcast_to(np.linalg.norm(layout.offsets, axis=1), distance.shape),
        atol=1e-12,
    )
    # Against the slow path: the joint's world matrix times the offset, frame by frame.
    sk = perf.skeleton
    for f in (0, 37, perf.n_frames - 1):
        W = forward_kinematics(sk.with_root(perf.root_positions[f]), perf.poses[f])
        for m in (0, 9, M - 1):
            j = sk.index(layout.joints[m])
            expected = W[j, :3, :3] @ layout.offsets[m] + W[j, :3, 3]
            np.testing.assert_allclose(markers[f, m], expected, atol=1e-12)
    # Pairs sit on opposite sides at equal radius; bones link each centre to its nearest
    # ancestor among the centres (the knee's is the hip, the hip's the pelvis).
    a, b = layout.offsets[layout.pairs[:, 0]], layout.offsets[layout.pairs[:, 1]]
    np.testing.assert_allclose(a, -b, atol=0)
    bones = {(layout.centres[p], layout.centres[c]) for p, c in layout.bones}
    assert {
        ("l_hip", "l_knee"),
        ("pelvis", "l_hip"),
        ("chest", "head"),
        ("l_elbow", "l_wrist"),
    } <= bones
    thick, _ = skin_markers(perf, thickness=2.0)
    np.testing.assert_allclose(np.linalg.norm(thick - centres, axis=-1), 2 * distance, atol=1e-12)


def test_bad_input_names_the_parameter(monkeypatch):
    with pytest.raises(ValueError, match="n_steps"):
        walk(n_steps=0)
    with pytest.raises(ValueError, match="stride"):
        walk(stride=-1.0)
    with pytest.raises(ValueError, match="stride"):
        walk(stride=3.0)  # too long for the legs
    with pytest.raises(ValueError, match="cadence"):
        walk(cadence=0.0)
    with pytest.raises(ValueError, match="frame_time"):
        walk(frame_time=0.0)
    with pytest.raises(ValueError, match="stance"):
        walk(stance=0.9)
    with pytest.raises(ValueError, match="skate"):
        walk(skate=2.0)
    with pytest.raises(ValueError, match="skeleton"):
        walk(skeleton="humanoid")
    from sandbox.kinematics import planar_chain

    with pytest.raises(ValueError, match="skeleton"):
        walk(skeleton=planar_chain(2))
    monkeypatch.setattr(performer_module, "MAX_WALK_FRAMES", 50)
    with pytest.raises(ValueError, match="MAX_WALK_FRAMES"):
        walk(n_steps=4)
    with pytest.raises(ValueError, match="performance"):
        skin_markers("walk")
    with pytest.raises(ValueError, match="thickness"):
        skin_markers(walk(n_steps=1, frame_time=0.1), thickness=0.0)
