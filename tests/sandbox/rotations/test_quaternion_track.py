"""Tests for sandbox.rotations.quaternion_track (keyframed orientations played back by slerp,
squad, nlerp or steps).

scipy's Rotation (scalar-LAST quaternions, converted by the shared helpers) is the independent
reference; the derivatives and the continuity claims are checked with finite differences.
"""

import numpy as np
import pytest
from quaternions import angular_speed, one_sided_velocities, same_rotation_error, to_scipy
from scipy.spatial.transform import Rotation

from sandbox.rotations import QuaternionTrack, random_quat

TOL = 1e-12
IDENTITY = np.array([1.0, 0.0, 0.0, 0.0])


def random_track_keys(rng, n=6):
    return np.cumsum(rng.uniform(0.3, 2.0, n)), random_quat(rng, n)


# -- (a) reference values; (b) properties ------------------------------------------------------
def test_track_keys_are_aligned_without_changing_rotations():
    rng = np.random.default_rng(4)
    times, Q = random_track_keys(rng)
    flipped = Q * np.array([1, -1, 1, -1, -1, 1])[:, None]
    a, b = QuaternionTrack(times, Q), QuaternionTrack(times, flipped)
    t = np.linspace(times[0], times[-1], 50)
    assert same_rotation_error(a(t), b(t)) < TOL
    aligned = b.aligned_keys
    assert np.all(np.sum(aligned[1:] * aligned[:-1], axis=-1) >= 0)
    assert same_rotation_error(aligned, Q) < TOL
    np.testing.assert_allclose(b.keys.Q, flipped)  # keys as given


@pytest.mark.parametrize("interpolation", ["slerp", "squad", "nlerp", "step"])
def test_track_passes_through_keys_and_clamps(interpolation):
    rng = np.random.default_rng(5)
    times, Q = random_track_keys(rng)
    track = QuaternionTrack(times, 2.0 * Q, interpolation=interpolation)
    assert same_rotation_error(track(times), Q) < TOL
    np.testing.assert_allclose(np.linalg.norm(track(np.linspace(0, 12, 40)), axis=-1), 1.0)
    before, after = times[0] - 1.0, times[-1] + 1.0
    assert same_rotation_error(track([before, after]), Q[[0, -1]]) < TOL
    np.testing.assert_array_equal(track.angular_velocity([before, after]), 0.0)
    assert track(0.5 * (times[0] + times[1])).shape == (4,)
    assert track.angular_velocity(times[1]).shape == (3,)


def test_step_track_holds_previous_key():
    times, Q = [0.0, 1.0, 2.0], random_quat(6, 3)
    track = QuaternionTrack(times, Q, interpolation="step")
    t = np.array([0.0, 0.99, 1.0, 1.5, 2.0])
    assert same_rotation_error(track(t), Q[[0, 0, 1, 1, 2]]) < TOL
    np.testing.assert_array_equal(track.angular_velocity(t), 0.0)


def test_slerp_track_angular_velocity_is_the_key_rotation_vector_over_the_step():
    times, Q = [0.0, 0.5, 2.0], random_quat(7, 3)
    track = QuaternionTrack(times, Q)
    rots = Rotation.from_quat(to_scipy(Q))
    for k, t in ((0, 0.2), (1, 1.1)):
        world = (rots[k + 1] * rots[k].inv()).as_rotvec()  # the turn from key k to k + 1
        expected = world / (times[k + 1] - times[k])
        np.testing.assert_allclose(track.angular_velocity(t), expected, atol=1e-12)


def test_sample_and_repr():
    track = QuaternionTrack([0.0, 1.0], random_quat(8, 2), interpolation="nlerp")
    times, values = track.sample(fps=10)
    assert times.shape == (11,) and values.shape == (11, 4)
    assert "2 keys" in repr(track) and "'nlerp'" in repr(track)
    assert track.duration == 1.0


# -- (c) finite differences: speeds and continuity --------------------------------------------
@pytest.mark.parametrize("interpolation", ["slerp", "squad", "nlerp", "step"])
def test_track_derivatives_match_finite_differences(interpolation):
    rng = np.random.default_rng(9)
    times, Q = random_track_keys(rng)
    track = QuaternionTrack(times, Q, interpolation=interpolation)
    t = np.linspace(times[0], times[-1], 301)
    t = t[np.min(np.abs(t[:, None] - times), axis=1) > 1e-4]  # keep clear of the keys
    h = 1e-6
    fd = (track(t + h) - track(t - h)) / (2 * h)
    np.testing.assert_allclose(track.derivative(t), fd, atol=1e-7)
    speed = np.linalg.norm(track.angular_velocity(t), axis=-1)
    np.testing.assert_allclose(speed, angular_speed(track, t), atol=1e-7)


def test_squad_track_is_c1_at_keys_with_unequal_spacing():
    rng = np.random.default_rng(10)
    times, Q = random_track_keys(rng, n=7)
    squad = QuaternionTrack(times, Q, interpolation="squad")
    slerp = QuaternionTrack(times, Q, interpolation="slerp")
    for tk in times[1:-1]:
        left, right = one_sided_velocities(squad, tk)
        np.testing.assert_allclose(left, right, atol=1e-6)
        np.testing.assert_allclose(squad.derivative(tk), right, atol=1e-6)
        left, right = one_sided_velocities(slerp, tk)  # the contrast: slerp has corners
        assert np.max(np.abs(left - right)) > 1e-2


# -- bad input --------------------------------------------------------------------------------
@pytest.mark.parametrize(
    "call, match",
    [
        (lambda: QuaternionTrack([0.0, 1.0, 1.0], random_quat(0, 3)), "`times` must be strictly"),
        (lambda: QuaternionTrack([0.0], [IDENTITY]), "`times` must hold at least 2 keys"),
        (lambda: QuaternionTrack([0.0, 1.0], random_quat(0, 3)), "`Q` must have one quaternion"),
        (lambda: QuaternionTrack([0.0, 1.0], IDENTITY), r"`Q` must have shape \(n, 4\)"),
        (lambda: QuaternionTrack([[0.0, 1.0]], random_quat(0, 2)), "`times` must have 1"),
        (lambda: QuaternionTrack([0, 1], random_quat(0, 2), interpolation="cubic"),
         "`interpolation` must be one of"),
        (lambda: QuaternionTrack([0, 1], random_quat(0, 2), extrapolation="cycle"),
         "`extrapolation` must be one of"),
        (lambda: QuaternionTrack([0, 1], random_quat(0, 2))(np.zeros((2, 2))),
         r"`t` must be a scalar or have shape \(m,\)"),
        (lambda: QuaternionTrack([0, 1], random_quat(0, 2)).sample(fps=0), "`fps` must be"),
    ],
)
def test_errors_name_the_parameter(call, match):
    with pytest.raises(ValueError, match=match):
        call()
