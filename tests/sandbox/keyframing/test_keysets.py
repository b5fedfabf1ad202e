"""Tests for sandbox.keyframing.keysets: key edits keep keys valid; animations sample their own tracks."""

import numpy as np
import pytest
from quaternions import assert_quat_close

from sandbox.keyframing import Track
from sandbox.keyframing import Animation, delete_key, insert_key, move_key, nearest_key
from sandbox.keyframing.keysets import MIN_KEY_GAP
from sandbox.rotations import QuaternionTrack, quat_from_axis_angle


@pytest.fixture
def keys():
    return Track([0.0, 1.0, 2.0], [[0, 0, 0], [1, 2, 0], [2, 0, 1]], tension=[0.1, 0.2, 0.3]).keys


def test_insert_key_keeps_order_and_gives_zero_tcb(keys):
    new = insert_key(keys, 1.5, [9, 9, 9])
    np.testing.assert_array_equal(new.times, [0, 1, 1.5, 2])
    np.testing.assert_array_equal(new.values[2], [9, 9, 9])
    np.testing.assert_array_equal(new.tension, [0.1, 0.2, 0.0, 0.3])
    assert keys.times.shape == (3,)  # input untouched


def test_inserting_the_curve_value_keeps_a_linear_track_unchanged():
    track = Track([0.0, 2.0, 3.0], [0.0, 4.0, 1.0], "linear")
    new = Track(*insert_key(track.keys, 1.0, track(1.0))[:2], "linear")
    samples = np.linspace(0, 3, 31)
    np.testing.assert_allclose(new(samples), track(samples))


def test_move_key_is_clamped_between_neighbours(keys):
    moved = move_key(keys, 1, t=5.0, value=[7, 7, 7])
    assert moved.times[1] == pytest.approx(2.0 - MIN_KEY_GAP)
    np.testing.assert_array_equal(moved.values[1], [7, 7, 7])
    Track(moved.times, moved.values)  # still a valid track
    assert move_key(keys, 0, t=-3.0).times[0] == -3.0


def test_delete_key_and_its_limit(keys):
    fewer = delete_key(keys, 1)
    np.testing.assert_array_equal(fewer.times, [0, 2])
    np.testing.assert_array_equal(fewer.tension, [0.1, 0.3])
    with pytest.raises(ValueError, match="at least 2 keys"):
        delete_key(fewer, 0)


def test_nearest_key_uses_scaled_distance(keys):
    assert nearest_key(keys, 0.9, 2.1, component=1)[0] == 1
    assert nearest_key(keys, 1.9, 0.0, component=1)[0] == 2


def test_edit_errors(keys):
    with pytest.raises(ValueError, match=r"`t` must not coincide with an existing key; got 1"):
        insert_key(keys, 1.0, [0, 0, 0])
    with pytest.raises(ValueError, match=r"`value` must have shape \(3,\); got \(2,\)"):
        insert_key(keys, 0.5, [0, 0])
    with pytest.raises(ValueError, match=r"`index` must be a key index in \[0, 2\]; got 5"):
        move_key(keys, 5, t=0.0)
    with pytest.raises(ValueError, match=r"`t` must be finite"):
        move_key(keys, 1, t=np.nan)


def test_animation_tracks_keep_their_own_key_times():
    position = Track([0.0, 1.0, 2.0, 4.0], np.arange(12.0).reshape(4, 3))
    color = Track([0.5, 3.0], [[1, 0, 0], [0, 0, 1]], "linear")
    anim = Animation({"position": position, "color": color})
    assert (anim.start, anim.end) == (0.0, 4.0)
    times, sampled = anim.sample(fps=4)
    assert times[0] == 0.0 and times[-1] == 4.0 and len(times) == 17
    np.testing.assert_allclose(sampled["color"][times == 0.5][0], [1, 0, 0])
    np.testing.assert_allclose(sampled["position"], position(times))
    np.testing.assert_array_equal(anim.key_times()["color"], [0.5, 3.0])


def test_animation_holds_a_quaternion_track_beside_position_tracks():
    position = Track([0.0, 1.0, 3.0], np.arange(9.0).reshape(3, 3), "catmull-rom")
    turn = QuaternionTrack([0.5, 2.0, 4.0], quat_from_axis_angle([0, 1, 0], [0.0, 90.0, 180.0],
                                                                 degrees=True), "squad")
    anim = Animation({"position": position, "turn": turn})
    assert (anim.start, anim.end) == (0.0, 4.0)
    times, sampled = anim.sample(fps=10)
    assert sampled["turn"].shape == (41, 4) and sampled["position"].shape == (41, 3)
    assert_quat_close(sampled["turn"], turn(times))
    assert_quat_close(sampled["turn"][times <= 0.5], turn.keys.Q[0])  # held before its first key
    np.testing.assert_array_equal(anim.key_times()["turn"], [0.5, 2.0, 4.0])
    at_two = anim(2.0)
    assert_quat_close(at_two["turn"], quat_from_axis_angle([0, 1, 0], 90.0, degrees=True))
    np.testing.assert_allclose(at_two["position"], position(2.0))


def test_animation_errors():
    with pytest.raises(ValueError, match="`tracks` must be a non-empty mapping"):
        Animation({})
    with pytest.raises(ValueError, match=r"`tracks\['x'\]` must be a Track, a QuaternionTrack "
                                         r"or another KeyedCurve; got list"):
        Animation({"x": [1, 2]})
    with pytest.raises(ValueError, match="`fps` must be a finite positive number"):
        Animation({"x": Track([0, 1], [0, 1])}).sample(fps=-1)
