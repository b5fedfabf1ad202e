"""Bad input to the keyframing modules (keyed curves, tracks, key sets, interval lookup):
every public entry refuses it by name, sampling has a documented frame limit, and finite
input never comes back as NaN or infinity.
"""

import numpy as np
import pytest
from bad_input import assert_complex_refused, assert_nan_and_text_refused, entry_label
from hypothesis import example, given
from hypothesis import strategies as st

from sandbox.keyframing import (
    Animation, check_keys, delete_key, frame_times, hermite_segment, insert_key, IntervalLookup,
    Keys, move_key, nearest_key, printed_tcb_tangents, search_interval, tcb_tangents, Track,
)
from sandbox.keyframing import keyed_curve

TIMES, VALUES = [0.0, 1.0, 2.0], [0.0, 1.0, 0.5]
TRACK = Track(TIMES, VALUES)
KEYS = TRACK.keys
VECTOR_KEYS = Track([0.0, 1.0], [[0.0, 0.0, 0.0], [1.0, 2.0, 3.0]]).keys

# (entry, keyword arguments that work, parameter to spoil)
ENTRIES = [
    (check_keys, dict(times=TIMES, values=VALUES), "times"),
    (check_keys, dict(times=TIMES, values=VALUES), "values"),
    (tcb_tangents, dict(times=TIMES, values=VALUES, tension=0.2), "tension"),
    (printed_tcb_tangents, dict(times=TIMES, values=VALUES, bias=0.2), "bias"),
    (hermite_segment, dict(p0=0.0, p1=1.0, m0=0.0, m1=0.0, x=[0.5]), "m1"),
    (hermite_segment, dict(p0=0.0, p1=1.0, m0=0.0, m1=0.0, x=[0.5]), "x"),
    (frame_times, dict(start=0.0, end=1.0, fps=30.0), "start"),
    (frame_times, dict(start=0.0, end=1.0, fps=30.0), "end"),
    (frame_times, dict(start=0.0, end=1.0, fps=30.0), "fps"),
    (Track.from_tangents, dict(times=TIMES, values=VALUES, incoming=[0.0] * 3,
                               outgoing=[0.0] * 3), "outgoing"),
    (TRACK.__call__, dict(t=[0.5]), "t"),
    (Track(TIMES, VALUES, "linear", extrapolation="linear").__call__, dict(t=[5.0]), "t"),
    (TRACK.derivative, dict(t=[0.5]), "t"),
    (TRACK.sample, dict(fps=30.0), "fps"),
    (insert_key, dict(keys=KEYS, t=0.5, value=0.3), "t"),
    (insert_key, dict(keys=KEYS, t=0.5, value=0.3), "value"),
    (move_key, dict(keys=KEYS, index=1, t=0.7), "t"),
    (nearest_key, dict(keys=KEYS, t=0.9, value=1.0), "t"),
    (nearest_key, dict(keys=KEYS, t=0.9, value=1.0), "value"),
    (nearest_key, dict(keys=KEYS, t=0.9, value=1.0, t_scale=1.0), "t_scale"),
    (nearest_key, dict(keys=KEYS, t=0.9, value=1.0, value_scale=1.0), "value_scale"),
    (Animation({"x": TRACK}).sample, dict(fps=30.0), "fps"),
    (search_interval, dict(nodes=[0.0, 1.0, 3.0], values=[0.5]), "values"),
    (IntervalLookup, dict(nodes=[0.0, 1.0, 3.0]), "nodes"),
    (IntervalLookup([0.0, 1.0, 3.0]).__call__, dict(values=[0.5]), "values"),
    (Track, dict(times=TIMES, values=VALUES, continuity=0.1), "continuity"),
]


@pytest.mark.parametrize("entry", ENTRIES, ids=entry_label)
def test_complex_input_is_refused_by_name(entry):
    assert_complex_refused(entry)


@pytest.mark.parametrize("entry", ENTRIES, ids=entry_label)
def test_nan_and_text_are_refused_by_name(entry):
    assert_nan_and_text_refused(entry)


# -- guards: frame limits, bounded loops ---------------------------------------------------------


@pytest.mark.parametrize("sample", [TRACK.sample, Animation({"x": TRACK}).sample,
                                    lambda fps: (frame_times(0.0, 2.0, fps), None)])


def test_sampling_has_a_documented_frame_limit(sample, monkeypatch):
    with pytest.raises(ValueError, match=r"`fps` = 1e\+09 .* gives 2,000,000,001 frames, more "
                                         r"than the limit 1,000,000; lower `fps` or raise "
                                         r"sandbox.keyframing.keyed_curve.MAX_FRAMES"):
        sample(1e9)
    monkeypatch.setattr(keyed_curve, "MAX_FRAMES", 100)
    assert sample(49.5)[0].shape == (100,)  # up to the limit ...
    with pytest.raises(ValueError, match="limit 100"):
        sample(50.0)  # ... and not one frame more


@pytest.mark.parametrize("fps", [np.nan, np.inf, 0.0, -30.0, True, 1 + 1j])
def test_a_bad_fps_cannot_switch_the_frame_limit_off(fps):
    with pytest.raises(ValueError, match="`fps`"):
        TRACK.sample(fps)


def test_frame_counts_that_overflow_are_refused():
    with pytest.raises(ValueError, match="more than can be counted frames"):
        frame_times(-1e308, 1e308, 1.0)
    with pytest.raises(ValueError, match="`end` must be later than `start`"):
        frame_times(1.0, 0.0, 30.0)


# -- finite input never gives NaN or infinity ---------------------------------------------------


@pytest.mark.parametrize("interpolation", ["catmull-rom", "tcb"])


@pytest.mark.parametrize("times", [[0.0, 1e-300, 2e-300], [0.0, 1e200, 2e200]])
def test_keys_too_close_or_too_far_apart_for_their_values_are_refused(times, interpolation):
    with pytest.raises(ValueError, match=r"`times` and `values` give a curve that floating "
                                         r"point cannot represent between keys 0 and 1"):
        Track(times, [0.0, 1.0, 0.0], interpolation)


def test_close_keys_that_the_curve_can_represent_still_work():
    fine = Track([0.0, 1e-100, 2e-100], [0.0, 1.0, 0.0], "catmull-rom")
    np.testing.assert_allclose(fine([0.0, 5e-101, 1e-100, 2e-100]), [0.0, 0.6875, 1.0, 0.0],
                               atol=1e-15)
    linear = Track([0.0, 1e-300], [0.0, 1.0], "linear")  # slope 1e300 is representable
    assert linear(5e-301) == pytest.approx(0.5)
    with pytest.raises(ValueError, match="floating point cannot represent"):
        Track([0.0, 1e-310], [0.0, 1.0], "linear")  # slope 1e310 is not


def test_values_whose_differences_overflow_are_refused():
    with pytest.raises(ValueError, match="difference between keys 0 and 1 overflows"):
        Track([0.0, 1.0], [-1e308, 1e308])
    with pytest.raises(ValueError, match="`times` must span a finite duration"):
        Track([-1e308, 1e308], [0.0, 1.0])


def test_extrapolation_that_overflows_raises_by_name():
    linear = Track([0.0, 1.0], [0.0, 10.0], "linear", extrapolation="linear")
    with pytest.raises(ValueError, match="`t` = 1e\\+308 is too far outside the keys"):
        linear(1e308)
    assert linear(1e306) == pytest.approx(1e307)


finite = st.floats(-1e308, 1e308, allow_nan=False)


@given(st.lists(finite, min_size=3, max_size=3, unique=True).map(sorted),
       st.lists(finite, min_size=3, max_size=3),
       st.sampled_from(["linear", "catmull-rom", "tcb", "step"]))
@example([0.0, 1e-300, 2e-300], [0.0, 1.0, 0.0], "tcb")
@example([0.0, 1e200, 2e200], [0.0, 1.0, 0.0], "catmull-rom")
def test_a_track_from_finite_keys_is_finite_or_refused(times, values, interpolation):
    try:
        with np.errstate(over="raise", invalid="raise", divide="raise"):
            track = Track(times, values, interpolation)
            samples = np.linspace(times[0], times[-1], 33)
            out, slope = track(samples), track.derivative(samples)
    except ValueError as exc:
        assert "`" in str(exc)
        return
    assert np.isfinite(out).all() and np.isfinite(slope).all()
    np.testing.assert_allclose(track(np.array(times)), values, rtol=1e-9,
                               atol=1e-9 * max(map(abs, values)))


@pytest.mark.parametrize("call, names", [
    (lambda: hermite_segment(0.0, 1.0, 0.0, 0.0, [1e300]), "`x`"),
    (lambda: nearest_key(KEYS, 0.0, 1e300, value_scale=1e-300), "`t_scale` = 1 and `value_scale`"),
])


def test_results_beyond_the_float_range_raise_instead_of_inf(call, names):
    with pytest.raises(ValueError, match=names):
        call()


# -- arguments of the wrong kind, numbers in helpers, shapes ----------------------------------


@pytest.mark.parametrize("edit", [
    lambda keys: insert_key(keys, 0.5, 0.3),
    lambda keys: move_key(keys, 1, t=0.7),
    lambda keys: delete_key(keys, 1),
    lambda keys: nearest_key(keys, 0.5, 0.3),
])


@pytest.mark.parametrize("wrong", [3.0, TRACK, (TIMES, VALUES), None])
def test_key_edits_refuse_what_is_not_keys(edit, wrong):
    with pytest.raises(ValueError, match="`keys` must be the Keys of a track"):
        edit(wrong)


def test_hand_made_keys_are_validated():
    assert insert_key(Keys([0.0, 1.0], [0.0, 1.0], 0.0, 0.0, 0.0), 0.5, 0.5).times.tolist() == \
        [0.0, 0.5, 1.0]
    with pytest.raises(ValueError, match="`times` must be strictly increasing"):
        delete_key(Keys(np.array([0.0, 1.0, 1.0]), np.zeros(3), *np.zeros((3, 3))), 0)
    with pytest.raises(ValueError, match="`keys.tension` must be a scalar or have one value"):
        move_key(Keys(np.array([0.0, 1.0]), np.zeros(2), np.zeros(3), 0.0, 0.0), 0, t=0.5)


@pytest.mark.parametrize("call, message", [
    (lambda: move_key(KEYS, True, t=0.5), "`index` must be a key index"),
    (lambda: delete_key(KEYS, 1.0), "`index` must be a key index"),
    (lambda: move_key(KEYS, 1, value=[1.0, 2.0]), "`value` must have 0 dimension"),
    (lambda: move_key(VECTOR_KEYS, 1, value=[1.0, 2.0]), r"`value` must have shape \(3,\)"),
    (lambda: nearest_key(KEYS, 0.0, 0.0, component=2.0), "`component` must be None"),
    (lambda: nearest_key(VECTOR_KEYS, 0.0, 0.0), "`component` must pick a coordinate"),
    (lambda: nearest_key(VECTOR_KEYS, 0.0, 0.0, component=2.0), "`component` must be an int"),
    (lambda: nearest_key(VECTOR_KEYS, 0.0, 0.0, component=3), "`component` = 3 exceeds"),
    (lambda: nearest_key(VECTOR_KEYS, 0.0, 0.0, component=-1), "`component` must be an int"),
    (lambda: nearest_key(KEYS, 0.0, 0.0, t_scale=0.0), "`t_scale` must be a finite positive"),
    (lambda: Animation({"x": 3.0}), r"`tracks\['x'\]` must be a Track"),
    (lambda: hermite_segment([0.0, 1.0], [0.0, 1.0, 2.0], 0.0, 0.0, 0.5), "`p0` .*`p1`"),
    (lambda: Track(TIMES, VALUES, interpolation=np.array(["tcb"] * 3)), "`interpolation`"),
    (lambda: tcb_tangents(TIMES, VALUES, ends=["natural"]), "`ends`"),
    (lambda: IntervalLookup([0.0, 2.0, 1.0]), "`nodes` must be non-decreasing"),
    (lambda: IntervalLookup([0.0, 1.0], max_buckets=2.5), "`max_buckets` must be an integer"),
    (lambda: IntervalLookup([0.0, 1.0, 3.0])([np.nan]), r"`values` must lie in \[0, 3\]"),
    (lambda: search_interval([0.0], [0.5]), "`nodes` must hold at least 2"),
])


def test_wrong_kinds_and_shapes_are_refused_by_name(call, message):
    with pytest.raises(ValueError, match=message):
        call()


def test_lookups_and_key_edits_still_accept_scalars():
    assert IntervalLookup([0.0, 1.0, 3.0])(2.0) == 1
    assert search_interval([0.0, 1.0, 3.0], 0.5) == 0
    key, distance = nearest_key(VECTOR_KEYS, 1.0, 2.0, component=1)
    assert (key, distance) == (1, 0.0)
