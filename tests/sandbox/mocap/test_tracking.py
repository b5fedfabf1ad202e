"""Tests for sandbox.mocap.tracking: relabelling undoes the optical model's label swaps and
follows shuffled points; gap filling is exact on a line and equals chapter 02's Track through
the valid samples, leaving long gaps masked; the zero-phase filter has no lag on a sine below
its cutoff, the causal one lags by scipy's group delay; the lag and residual helper measures a
known shift; bad input names the parameter."""

import numpy as np
import pytest
import scipy.signal

from sandbox.keyframing import Track
from sandbox.mocap import (
    fill_gaps,
    filter_effect,
    optical_readings,
    relabel,
    ring_of_cameras,
    smooth,
    triangulate,
)


def weaving_markers(frames=120, seed=0):
    """Six markers on straight lines that cross one another several times."""
    rng = np.random.default_rng(seed)
    start = rng.uniform(-0.8, 0.8, (6, 3)) + [0.0, 1.0, 0.0]
    end = start[[3, 4, 5, 0, 1, 2]] + rng.normal(0.0, 0.05, (6, 3))
    s = np.linspace(0.0, 1.0, frames)[:, None, None]
    return (1 - s) * start + s * end


def test_relabel_undoes_the_swaps_of_the_optical_model():
    X = weaving_markers()
    cams = ring_of_cameras(4)
    seen = optical_readings(cams, X, 0.3, rng=8, swap_distance=0.15)
    assert len(seen.swaps) >= 1  # the case really swaps
    found = triangulate(cams, seen.pixels, seen.visible)
    shuffled_error = np.abs(found.points - X).max()
    tracks = relabel(found.points, found.valid, max_jump=0.03)
    assert tracks.valid.all()
    assert np.abs(tracks.points - X).max() < 0.01 < shuffled_error
    np.testing.assert_array_equal(tracks.source, np.argsort(seen.labels, axis=1))


def test_relabel_follows_shuffled_points_with_gaps():
    rng = np.random.default_rng(1)
    X = weaving_markers(80, seed=1)
    order = np.array([rng.permutation(6) for _ in range(80)])
    order[0] = np.arange(6)
    shuffled = np.take_along_axis(X, order[:, :, None], axis=1)
    valid = rng.random((80, 6)) > 0.1
    valid[:3] = True
    shuffled[~valid] = np.nan  # missing points may be NaN
    tracks = relabel(shuffled, valid, max_jump=0.05)
    truth_slot = np.argsort(order, axis=1)  # where each true marker sits in each frame
    expect = np.where(np.take_along_axis(valid, truth_slot, axis=1), truth_slot, -1)
    np.testing.assert_array_equal(tracks.source, expect)
    assert np.isfinite(tracks.points).all()
    np.testing.assert_allclose(tracks.points[tracks.valid], X[tracks.valid], atol=1e-12)


def test_a_marker_seen_late_takes_a_free_track():
    x = np.zeros((3, 2, 3))
    x[:, 0, 0] = [0.0, 0.1, 0.2]
    x[:, 1, 0] = [np.nan, 5.0, 5.1]
    valid = np.array([[True, False], [True, True], [True, True]])
    tracks = relabel(x, valid, max_jump=0.5)
    assert tracks.source.tolist() == [[0, -1], [0, 1], [0, 1]]
    assert tracks.points[0, 1].tolist() == [0.0, 0.0, 0.0]


def line_and_gaps():
    times = np.arange(40) * 0.05
    X = np.stack([np.c_[1 + 2 * times, -times, 0.5 * times + 3],
                  np.c_[times, np.sin(times), times**2]], axis=1)
    valid = np.ones((40, 2), dtype=bool)
    valid[5:8] = False  # 3 frames
    valid[20:30, 1] = False  # 10 frames
    valid[:2, 0] = False  # before the first sample
    valid[-3:, 0] = False  # after the last
    return times, X, valid


def test_fill_gaps_is_exact_on_a_straight_line_and_leaves_the_rest_masked():
    times, X, valid = line_and_gaps()
    broken = X.copy()
    broken[~valid] = np.nan
    filled = fill_gaps(broken, valid, times, max_gap=4)
    np.testing.assert_allclose(filled.points[5:8, 0], X[5:8, 0], atol=1e-12)
    expect = valid.copy()
    expect[5:8] = True
    np.testing.assert_array_equal(filled.valid, expect)
    assert np.isfinite(filled.points).all() and (filled.points[~filled.valid] == 0).all()
    np.testing.assert_array_equal(filled.points[valid], X[valid])


def test_fill_gaps_is_the_catmull_rom_track_through_the_valid_samples():
    times, X, valid = line_and_gaps()
    filled = fill_gaps(X, valid, times, max_gap=10)
    keys = np.flatnonzero(valid[:, 1])
    curve = Track(times[keys], X[keys, 1], interpolation="catmull-rom")
    holes = np.r_[5:8, 20:30]
    np.testing.assert_allclose(filled.points[holes, 1], curve(times[holes]), atol=1e-12)
    assert filled.valid[:, 1].all()
    # a signal that is that track (a cubic inside the one segment spanning the gap) is
    # recovered exactly from its samples at the key frames
    cubic = X[:, 1].copy()
    cubic[holes] = curve(times[holes])
    again = fill_gaps(cubic[:, None], valid[:, 1:], times, max_gap=10)
    np.testing.assert_allclose(again.points[:, 0], cubic, atol=1e-12)


def test_smooth_zero_phase_has_no_lag_below_the_cutoff():
    dt, f0 = 0.01, 1.0
    t = np.arange(1000) * dt
    x = np.sin(2 * np.pi * f0 * t)
    y = smooth(x, cutoff_hz=6.0, frame_time=dt, order=2, zero_phase=True)
    middle = slice(200, 800)  # six whole periods away from the ends
    c = np.mean(y[middle] * np.cos(2 * np.pi * f0 * t[middle]))
    s = np.mean(y[middle] * np.sin(2 * np.pi * f0 * t[middle]))
    assert abs(np.arctan2(c, s)) < 1e-3


def test_smooth_causal_lags_by_the_group_delay():
    dt, f0, fc = 0.01, 0.5, 8.0
    t = np.arange(4000) * dt
    x = np.sin(2 * np.pi * f0 * t)
    y = smooth(x, cutoff_hz=fc, frame_time=dt, order=2, zero_phase=False)
    b, a = scipy.signal.butter(2, fc, fs=1 / dt)
    _, delay = scipy.signal.group_delay((b, a), w=[f0], fs=1 / dt)
    effect = filter_effect(x[1000:], y[1000:], frame_time=dt)  # past the start transient
    # a sine is delayed by the phase delay, which agrees with the group delay to second
    # order in f0 / fc (here 1/16): about 1 % apart
    assert effect.lag == pytest.approx(delay[0] * dt, rel=0.02)
    assert effect.lag > 0.02 and effect.residual < 1e-3


def test_smooth_removes_noise_above_the_cutoff():
    rng = np.random.default_rng(3)
    dt = 1 / 120
    t = np.arange(1200) * dt
    clean = np.c_[np.sin(2 * np.pi * t), np.cos(2 * np.pi * 0.5 * t)]
    noisy = clean + rng.normal(0.0, 0.02, clean.shape)
    y = smooth(noisy, cutoff_hz=5.0, frame_time=dt)
    assert y.shape == clean.shape
    assert np.std(y - clean) < 0.3 * np.std(noisy - clean)


def test_filter_effect_measures_a_known_shift():
    dt = 0.01
    t = np.arange(500) * dt
    clean = np.sin(2 * np.pi * 0.7 * t)
    late = np.sin(2 * np.pi * 0.7 * (t - 0.034))  # 3.4 frames late
    effect = filter_effect(clean, late, frame_time=dt)
    assert effect.lag == pytest.approx(0.034, abs=5e-4)
    assert effect.residual < 2e-3
    early = filter_effect(clean, np.sin(2 * np.pi * 0.7 * (t + 0.05)), frame_time=dt)
    assert early.lag == pytest.approx(-0.05, abs=5e-4)


@pytest.mark.parametrize("call, word", [
    (lambda: relabel(np.zeros((2, 2, 3)), np.ones((2, 2), bool), 0.0), "max_jump"),
    (lambda: relabel(np.zeros((2, 2, 3)), np.ones((2, 3), bool), 0.1), "valid"),
    (lambda: relabel(np.full((2, 2, 3), np.nan), np.ones((2, 2), bool), 0.1), "points"),
    (lambda: relabel(np.zeros((2, 3)), np.ones((2, 2), bool), 0.1), "points"),
    (lambda: fill_gaps(np.zeros((3, 1, 3)), np.ones((3, 1), bool), [0, 1, 1], 2), "times"),
    (lambda: fill_gaps(np.zeros((3, 1, 3)), np.ones((3, 1), bool), [0, 1], 2), "times"),
    (lambda: fill_gaps(np.zeros((3, 1, 3)), np.ones((3, 1), bool), [0, 1, 2], 0), "max_gap"),
    (lambda: smooth(np.zeros(100), 60.0, 0.01), "Nyquist"),
    (lambda: smooth(np.zeros(100), 0.0, 0.01), "cutoff_hz"),
    (lambda: smooth(np.zeros(100), 5.0, -0.01), "frame_time"),
    (lambda: smooth(np.zeros(100), 5.0, 0.01, order=0), "order"),
    (lambda: smooth(np.zeros(5), 5.0, 0.01), "frames"),
    (lambda: smooth([0.0, np.nan, 1.0], 5.0, 0.01), "points"),
    (lambda: smooth(np.zeros(100), 5.0, 0.01, zero_phase="no"), "zero_phase"),
    (lambda: filter_effect(np.zeros(10), np.zeros(9), 0.01), "filtered"),
])
def test_bad_input_names_the_parameter(call, word):
    with pytest.raises(ValueError, match=word):
        call()
