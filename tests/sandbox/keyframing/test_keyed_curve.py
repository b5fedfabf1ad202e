"""Tests for sandbox.keyframing.keyed_curve: the key-time checks, frame times, and what every
keyed curve shares (segment lookup, extrapolation, blocked evaluation), through a small
curve written here with an interpolant of its own."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from sandbox.keyframing import (
    check_key_times, frame_times, Interpolant, KeyedCurve, SegmentTimes, Track,
)
from sandbox.keyframing import keyed_curve
from sandbox.rotations import QuaternionTrack, random_quat


class Chords(Interpolant):
    """The slow obvious interpolant: a straight line per segment, written per sample."""

    row_bytes = 64

    def __init__(self, times, values):
        self.times, self.values = np.asarray(times, float), np.asarray(values, float)
        self.calls = []

    def value(self, at):
        self.calls.append(at.t.shape[0])
        k, d = at.segment, at.offset
        h = self.times[k + 1] - self.times[k]
        return self.values[k] + d * (self.values[k + 1] - self.values[k]) / h

    def derivative(self, at):
        k = at.segment
        return (self.values[k + 1] - self.values[k]) / (self.times[k + 1] - self.times[k])

    def end_slopes(self):
        slopes = np.diff(self.values) / np.diff(self.times)
        return slopes[0], slopes[-1]


class ChordCurve(KeyedCurve):
    def __init__(self, times, values, extrapolation="clamp"):
        times = check_key_times(times, len(values))
        super().__init__(times, Chords(times, values), extrapolation)


TIMES, VALUES = [0.0, 1.0, 3.0, 4.0], [0.0, 2.0, -2.0, 1.0]


def segment_oracle(times, t):
    """The segment of each time by a loop: the last k with t_k <= t, kept in [0, n - 2]."""
    return np.array([min(max(k for k in range(len(times)) if times[k] <= x), len(times) - 2)
                     for x in t])


# -- (a) reference values ---------------------------------------------------------------------
def test_check_key_times_returns_floats_and_names_what_it_refuses():
    np.testing.assert_array_equal(check_key_times([0, 1, 3], 3), [0.0, 1.0, 3.0])
    with pytest.raises(ValueError, match=r"`times` must hold at least 2 keys; got 1"):
        check_key_times([0.0], 1)
    with pytest.raises(ValueError, match=r"`Q` must have one quaternion per key time \(3\); got 2"):
        check_key_times([0.0, 1.0, 2.0], 2, "Q", "one quaternion")
    with pytest.raises(ValueError, match=r"`times` must be strictly increasing; got 0, 1, 1 at index 2"):
        check_key_times([0.0, 1.0, 1.0], 3)
    with pytest.raises(ValueError, match="`times` must span a finite duration"):
        check_key_times([-1e308, 1e308], 2)
    with pytest.raises(ValueError, match=r"`times` must have 1 dimension\(s\)"):
        check_key_times([[0.0, 1.0]], 2)


def test_frame_times_end_on_the_last_key():
    np.testing.assert_array_equal(frame_times(0.0, 1.0, 4), [0.0, 0.25, 0.5, 0.75, 1.0])
    out = frame_times(0.5, 1.5, 3.3)
    assert out[0] == 0.5 and out[-1] == 1.5 and out.shape == (5,)
    assert frame_times(0.0, 1e-9, 1.0).shape == (2,)  # at least the two ends


def test_span_and_samples():
    curve = ChordCurve(TIMES, VALUES)
    assert (curve.start, curve.end, curve.duration) == (0.0, 4.0, 4.0)
    np.testing.assert_array_equal(curve.key_times, TIMES)
    curve.key_times[0] = 9.0  # a copy
    assert curve.start == 0.0
    t, values = curve.sample(fps=2)
    np.testing.assert_array_equal(t, np.arange(9) / 2)
    np.testing.assert_allclose(values, np.interp(t, TIMES, VALUES))


# -- (b) properties: the lookup and the extrapolation ------------------------------------------
@given(st.lists(st.floats(-3.0, 7.0), min_size=1, max_size=40))
def test_segments_and_offsets_match_a_loop(samples):
    curve = ChordCurve(TIMES, VALUES, extrapolation="clamp")
    t = np.array(samples)
    at = curve._locate(t)
    assert isinstance(at, SegmentTimes)
    local = np.clip(t, 0.0, 4.0)
    np.testing.assert_array_equal(at.local, local)
    np.testing.assert_array_equal(at.segment, segment_oracle(TIMES, local))
    np.testing.assert_array_equal(at.offset, local - np.array(TIMES)[at.segment])
    np.testing.assert_allclose(curve(t), np.interp(t, TIMES, VALUES), atol=1e-12)


def test_extrapolation_modes_on_a_curve_of_its_own():
    t = np.array([-2.0, -0.5, 0.5, 3.5, 4.0, 4.5, 6.0, 8.0])
    clamp = ChordCurve(TIMES, VALUES, "clamp")
    np.testing.assert_allclose(clamp(t), np.interp(t, TIMES, VALUES))
    np.testing.assert_array_equal(clamp.derivative(t)[[0, 1, 5, 6, 7]], 0.0)
    linear = ChordCurve(TIMES, VALUES, "linear")
    np.testing.assert_allclose(linear([-1.0, 5.0]), [-2.0, 4.0])  # slopes 2 and 3 continued
    np.testing.assert_allclose(linear.derivative([-1.0, 5.0]), [2.0, 3.0])
    cycle = ChordCurve(TIMES, VALUES, "cycle")
    phase = np.mod(t, 4.0)
    local = np.where((phase == 0) & (t > 0), 4.0, phase)  # a period boundary after t_0: the end
    np.testing.assert_allclose(cycle(t), np.interp(local, TIMES, VALUES), atol=1e-12)
    assert cycle(8.0) == VALUES[-1] and cycle(-4.0) == VALUES[0]
    np.testing.assert_allclose(cycle.derivative([4.5, -0.5]), [2.0, 3.0])


def test_scalars_empty_input_and_shapes():
    curve = ChordCurve(TIMES, VALUES)
    assert curve(0.5).shape == () and float(curve(0.5)) == 1.0
    assert curve(np.array([])).shape == (0,)
    with pytest.raises(ValueError, match=r"`t` must be a scalar or have shape \(m,\); got shape"):
        curve(np.zeros((2, 2)))
    with pytest.raises(ValueError, match="`t` must be finite; got nan at index 1"):
        curve([0.5, np.nan])
    with pytest.raises(ValueError, match="`t` must be real"):
        curve([0.5 + 1j])


def test_long_evaluations_go_in_blocks_and_equal_one_pass(monkeypatch):
    curve = ChordCurve(TIMES, VALUES, "cycle")
    t = np.random.default_rng(3).uniform(-5.0, 9.0, 1000)
    whole = curve(t)
    assert curve._interpolant.calls == [1000]
    monkeypatch.setattr(keyed_curve, "_BLOCK_BUDGET", 64 * 300)  # 300 samples a block
    curve._interpolant.calls.clear()
    np.testing.assert_array_equal(curve(t), whole)
    assert curve._interpolant.calls == [1, 300, 300, 300, 100]  # a probe for the value shape
    t[650] = np.inf
    with pytest.raises(ValueError, match="`t` must be finite; got inf at index 650"):
        curve(t)


def test_track_and_quaternion_track_are_keyed_curves():
    track = Track(TIMES, VALUES)
    turn = QuaternionTrack(TIMES, random_quat(0, 4))
    for curve in (track, turn):
        assert isinstance(curve, KeyedCurve) and isinstance(curve._interpolant, Interpolant)
        np.testing.assert_array_equal(curve.key_times, TIMES)
        assert curve.sample(fps=10)[0].shape == (41,)


# -- errors -------------------------------------------------------------------------------------
def test_an_interpolant_must_implement_something():
    class Nothing(Interpolant):
        pass

    at = SegmentTimes(*(np.zeros(1) for _ in range(4)))
    with pytest.raises(NotImplementedError, match="Nothing implements no value"):
        Nothing().value(at)
    with pytest.raises(NotImplementedError, match="cannot extrapolate linearly"):
        Nothing().end_slopes()


def test_the_base_refuses_an_unknown_extrapolation():
    times = check_key_times(TIMES, 4)
    with pytest.raises(ValueError, match="`extrapolation` must be 'clamp', 'linear' or 'cycle'"):
        KeyedCurve(times, Chords(TIMES, VALUES), "mirror")
