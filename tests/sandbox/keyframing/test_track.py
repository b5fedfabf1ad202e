"""Tests for sandbox.keyframing.track: reference values, properties, finite differences, an oracle."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.interpolate import CubicHermiteSpline

from sandbox.keyframing import keyed_curve, printed_tcb_tangents, tcb_tangents, Track
from sandbox.vectors import row_blocks


def random_keys(rng, n=6, d=None, uniform=False):
    if uniform:
        times = np.arange(n, dtype=float) * 0.5
    else:
        times = np.cumsum(rng.uniform(0.2, 2.0, n))
    shape = (n,) if d is None else (n, d)
    return times, rng.normal(size=shape)


def random_tcb(rng, n):
    return tuple(rng.uniform(-1, 1, n) for _ in range(3))


# -- (d) a slow obvious oracle: Kochanek & Bartels (1984) as written in the paper --------
def oracle_value(times, values, t, tension, continuity, bias):
    """Per-sample loop over the paper's formulas: segment-parameter tangents TS/TD, the
    adjustment for uneven key spacing (eq. 10), and the cubic Hermite basis. Interior
    segments only (needs k-1 and k+2)."""
    k = int(np.searchsorted(times, t, side="right") - 1)
    assert 1 <= k <= len(times) - 3, "oracle covers interior segments only"

    def ts(i):  # source (outgoing) tangent at key i per unit parameter
        tt, c, b = tension[i], continuity[i], bias[i]
        d = ((1 - tt) * (1 + c) * (1 + b) / 2 * (values[i] - values[i - 1])
             + (1 - tt) * (1 - c) * (1 - b) / 2 * (values[i + 1] - values[i]))
        n_prev, n_next = times[i] - times[i - 1], times[i + 1] - times[i]
        return d * 2 * n_next / (n_prev + n_next)

    def td(i):  # destination (incoming) tangent at key i per unit parameter
        tt, c, b = tension[i], continuity[i], bias[i]
        d = ((1 - tt) * (1 - c) * (1 + b) / 2 * (values[i] - values[i - 1])
             + (1 - tt) * (1 + c) * (1 - b) / 2 * (values[i + 1] - values[i]))
        n_prev, n_next = times[i] - times[i - 1], times[i + 1] - times[i]
        return d * 2 * n_prev / (n_prev + n_next)

    s = (t - times[k]) / (times[k + 1] - times[k])
    h1 = 2 * s**3 - 3 * s**2 + 1
    h2 = -2 * s**3 + 3 * s**2
    h3 = s**3 - 2 * s**2 + s
    h4 = s**3 - s**2
    return h1 * values[k] + h2 * values[k + 1] + h3 * ts(k) + h4 * td(k + 1)


def test_matches_slow_oracle_on_random_keys():
    rng = np.random.default_rng(1)
    for _ in range(20):
        times, values = random_keys(rng, n=7)
        tension, continuity, bias = random_tcb(rng, 7)
        track = Track(times, values, tension=tension, continuity=continuity, bias=bias)
        samples = rng.uniform(times[1], times[-2], 25)
        expected = [oracle_value(times, values, t, tension, continuity, bias) for t in samples]
        np.testing.assert_allclose(track(samples), expected, rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("extrapolation", ["clamp", "linear", "cycle"])
@pytest.mark.parametrize("d", [None, 3])
def test_long_evaluations_in_blocks_equal_one_pass(d, extrapolation):
    """More samples than a block: the blocked evaluation equals short calls (one pass each)
    bit for bit, and the oracle on interior segments; the error names the global index."""
    rng = np.random.default_rng(7)
    times, values = random_keys(rng, n=9, d=d)
    tension, continuity, bias = random_tcb(rng, 9)
    track = Track(times, values, tension=tension, continuity=continuity, bias=bias,
                  extrapolation=extrapolation)
    block = first_block(track, 10**6)
    m = 2 * block + 123
    samples = rng.uniform(times[0] - 1.0, times[-1] + 1.0, m)
    blocked = track(samples)
    assert blocked.shape == (m,) + (() if d is None else (d,))
    pieces = np.concatenate([track(samples[i:i + 1000]) for i in range(0, m, 1000)])
    np.testing.assert_array_equal(blocked, pieces)
    np.testing.assert_array_equal(track.derivative(samples),
                                  np.concatenate([track.derivative(samples[i:i + 1000])
                                                  for i in range(0, m, 1000)]))
    inner = np.flatnonzero((samples > times[1]) & (samples < times[-2]))[-20:]
    assert inner.min() > block  # checked in a later block
    expected = [oracle_value(times, values, samples[i], tension, continuity, bias) for i in inner]
    np.testing.assert_allclose(blocked[inner], expected, rtol=1e-12, atol=1e-12)
    samples[block + 5] = np.inf
    with pytest.raises(ValueError, match=rf"`t` must be finite; got inf at index {block + 5}"):
        track(samples)


def first_block(curve, m):
    """Samples in the first block of a long evaluation of ``curve``."""
    return next(row_blocks(m, curve._interpolant.row_bytes, keyed_curve._BLOCK_BUDGET)).stop


# -- (a) reference values -------------------------------------------------------------
def test_uniform_catmull_rom_midpoint():
    p = np.array([0.3, 1.0, -2.0, 0.5])
    track = Track([0, 1, 2, 3], p, interpolation="catmull-rom")
    assert track(1.5) == pytest.approx((-p[0] + 9 * p[1] + 9 * p[2] - p[3]) / 16, abs=1e-14)


def test_uniform_catmull_rom_derivative_at_key():
    p = np.array([0.3, 1.0, -2.0, 0.5])
    track = Track([0, 1, 2, 3], p, interpolation="catmull-rom")
    assert track.derivative(1.0) == pytest.approx((p[2] - p[0]) / 2, abs=1e-14)
    assert track.derivative(2.0) == pytest.approx((p[3] - p[1]) / 2, abs=1e-14)


def test_book_uniform_formula_with_spacing_dt():
    dt = 0.25
    f = np.array([1.0, 4.0, 2.0])
    incoming, outgoing = tcb_tangents(np.arange(3) * dt, f)
    assert incoming[1] == pytest.approx((f[2] - f[0]) / (2 * dt))
    assert outgoing[1] == pytest.approx((f[2] - f[0]) / (2 * dt))


def test_tension_one_gives_zero_tangents():
    rng = np.random.default_rng(2)
    times, values = random_keys(rng, n=5)
    incoming, outgoing = tcb_tangents(times, values, tension=1.0, ends="chord")
    np.testing.assert_array_equal(incoming, 0.0)
    np.testing.assert_array_equal(outgoing, 0.0)


def test_continuity_minus_one_gives_corner_tangents():
    times = np.array([0.0, 1.0, 2.0])
    f = np.array([0.0, 2.0, 1.0])
    incoming, outgoing = tcb_tangents(times, f, continuity=-1.0)
    # Each side follows its own chord: the arriving slope in, the leaving slope out.
    assert incoming[1] == pytest.approx(f[1] - f[0])
    assert outgoing[1] == pytest.approx(f[2] - f[1])


def test_bias_plus_one_follows_left_chord_and_minus_one_right():
    times = np.array([0.0, 1.0, 2.0])
    f = np.array([0.0, 2.0, 1.0])
    incoming, outgoing = tcb_tangents(times, f, bias=1.0)
    assert incoming[1] == pytest.approx(f[1] - f[0])
    assert outgoing[1] == pytest.approx(f[1] - f[0])
    incoming, outgoing = tcb_tangents(times, f, bias=-1.0)
    assert incoming[1] == pytest.approx(f[2] - f[1])
    assert outgoing[1] == pytest.approx(f[2] - f[1])


def test_printed_formula_swaps_the_bias_pairing():
    times = np.array([0.0, 1.0, 2.0])
    f = np.array([0.0, 2.0, 1.0])
    _, paper = tcb_tangents(times, f, bias=1.0, ends="chord")
    _, printed = printed_tcb_tangents(times, f, bias=1.0)
    assert paper[1] == pytest.approx(f[1] - f[0])  # leans on the left neighbour, as the prose says
    assert printed[1] == pytest.approx(f[2] - f[1])  # leans on the right: contradicts the prose
    np.testing.assert_allclose(
        printed_tcb_tangents(times, f)[1], tcb_tangents(times, f, ends="chord")[1]
    )


def test_non_uniform_catmull_rom_against_scipy_hermite():
    rng = np.random.default_rng(3)
    times, values = random_keys(rng, n=8)
    track = Track(times, values, interpolation="catmull-rom", ends="chord")
    slopes = np.empty_like(values)
    slopes[1:-1] = (values[2:] - values[:-2]) / (times[2:] - times[:-2])
    slopes[0] = (values[1] - values[0]) / (times[1] - times[0])
    slopes[-1] = (values[-1] - values[-2]) / (times[-1] - times[-2])
    reference = CubicHermiteSpline(times, values, slopes)
    samples = np.linspace(times[0], times[-1], 301)
    np.testing.assert_allclose(track(samples), reference(samples), rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(track.derivative(samples[:-1]), reference(samples[:-1], 1),
                               rtol=1e-10, atol=1e-10)


def test_natural_ends_have_zero_second_derivative():
    rng = np.random.default_rng(4)
    times, values = random_keys(rng, n=5)
    track = Track(times, values, ends="natural")
    h = 1e-4
    for t, sign in ((times[0], 1), (times[-1], -1)):
        a, b, c = track(np.array([t, t + sign * h, t + sign * 2 * h]))
        assert abs((a - 2 * b + c) / h**2) < 1e-3 * (1 + abs(values).max())


def test_two_keys_natural_is_a_straight_line():
    track = Track([0.0, 2.0], [1.0, 5.0])
    np.testing.assert_allclose(track([0.5, 1.0, 1.5]), [2.0, 3.0, 4.0])


def test_zero_ends_ease_in_and_out():
    track = Track([0.0, 1.0, 2.0], [0.0, 1.0, 3.0], ends="zero")
    assert track.derivative(0.0) == 0.0
    assert track.derivative(2.0) == 0.0


def test_cyclic_ends_make_a_c1_loop():
    times = np.array([0.0, 1.0, 2.5, 4.0])
    f = np.array([0.0, 1.0, -1.0, 0.0])
    track = Track(times, f, ends="cyclic", extrapolation="cycle")
    h = 1e-6
    left = (track(4.0) - track(4.0 - h)) / h
    right = (track(4.0 + h) - track(4.0)) / h
    assert left == pytest.approx(right, rel=1e-4)
    assert track(5.0) == pytest.approx(track(1.0))


# -- (b) properties ---------------------------------------------------------------------
@given(
    seed=st.integers(0, 2**32 - 1),
    n=st.integers(2, 9),
    interpolation=st.sampled_from(["step", "linear", "catmull-rom", "tcb"]),
    ends=st.sampled_from(["natural", "chord", "zero"]),
)
def test_curve_passes_through_every_key(seed, n, interpolation, ends):
    rng = np.random.default_rng(seed)
    times, values = random_keys(rng, n=n, d=2)
    tension, continuity, bias = random_tcb(rng, n)
    track = Track(times, values, interpolation, tension, continuity, bias, ends=ends)
    np.testing.assert_allclose(track(times), values, rtol=1e-12, atol=1e-12)


@given(seed=st.integers(0, 2**32 - 1))
def test_c1_at_keys_when_continuity_is_zero(seed):
    rng = np.random.default_rng(seed)
    times, values = random_keys(rng, n=6)
    tension, _, bias = random_tcb(rng, 6)
    track = Track(times, values, tension=tension, continuity=0.0, bias=bias)
    h = 1e-6
    for t in times[1:-1]:
        left = (track(t) - track(t - h)) / h
        right = (track(t + h) - track(t)) / h
        scale = 1 + abs(left)
        assert abs(left - right) < 1e-3 * scale, (t, left, right)


def test_nonzero_continuity_makes_a_kink_of_the_predicted_size():
    rng = np.random.default_rng(5)
    times, values = random_keys(rng, n=5)
    track = Track(times, values, continuity=0.7)
    incoming, outgoing = track.tangents
    h = 1e-7
    t = times[2]
    assert (track(t) - track(t - h)) / h == pytest.approx(incoming[2], rel=1e-4)
    assert (track(t + h) - track(t)) / h == pytest.approx(outgoing[2], rel=1e-4)
    assert abs(incoming[2] - outgoing[2]) > 1e-3


def test_tcb_zero_equals_catmull_rom():
    rng = np.random.default_rng(6)
    for _ in range(10):
        times, values = random_keys(rng, n=7, d=3)
        samples = rng.uniform(times[0] - 1, times[-1] + 1, 200)
        np.testing.assert_array_equal(
            Track(times, values, "tcb")(samples), Track(times, values, "catmull-rom")(samples)
        )


def test_vector_track_is_componentwise():
    rng = np.random.default_rng(7)
    times, values = random_keys(rng, n=6, d=3)
    tension, continuity, bias = random_tcb(rng, 6)
    vector = Track(times, values, tension=tension, continuity=continuity, bias=bias)
    samples = np.linspace(times[0], times[-1], 50)
    for j in range(3):
        scalar = Track(times, values[:, j], tension=tension, continuity=continuity, bias=bias)
        np.testing.assert_allclose(vector(samples)[:, j], scalar(samples), rtol=1e-13, atol=1e-13)


# -- (c) finite differences of the claimed derivative ---------------------------------
@pytest.mark.parametrize("interpolation", ["linear", "catmull-rom", "tcb"])
@pytest.mark.parametrize("extrapolation", ["clamp", "linear", "cycle"])
def test_derivative_matches_finite_differences(interpolation, extrapolation):
    rng = np.random.default_rng(8)
    times, values = random_keys(rng, n=6)
    tension, continuity, bias = random_tcb(rng, 6)
    track = Track(times, values, interpolation, tension, continuity, bias, extrapolation)
    samples = rng.uniform(times[0] - 2, times[-1] + 2, 200)
    # keep away from keys (kinks) and period boundaries
    distance = np.abs(samples[:, None] - times[None, :]).min(axis=1)
    samples = samples[distance > 1e-3]
    if extrapolation == "cycle":
        period = times[-1] - times[0]
        phase = np.mod(samples - times[0], period)
        samples = samples[np.minimum(phase, period - phase) > 1e-3]
    h = 1e-6
    central = (track(samples + h) - track(samples - h)) / (2 * h)
    np.testing.assert_allclose(track.derivative(samples), central, rtol=1e-5, atol=1e-5)


def test_extrapolation_modes():
    times = np.array([0.0, 1.0, 2.0])
    f = np.array([0.0, 1.0, 3.0])
    clamp = Track(times, f, extrapolation="clamp")
    assert clamp(-5.0) == 0.0 and clamp(9.0) == 3.0
    linear = Track(times, f, extrapolation="linear")
    assert linear(3.0) == pytest.approx(3.0 + linear.tangents[0][-1])
    assert linear(-1.0) == pytest.approx(0.0 - linear.tangents[1][0])
    cycle = Track(times, f, extrapolation="cycle")
    assert cycle(2.5) == pytest.approx(cycle(0.5))
    assert cycle(-0.5) == pytest.approx(cycle(1.5))


def test_step_and_linear_values():
    track = Track([0.0, 1.0, 3.0], [2.0, 4.0, 0.0], "step")
    np.testing.assert_array_equal(track([0.0, 0.99, 1.0, 2.9, 3.0]), [2, 2, 4, 4, 0])
    track = Track([0.0, 1.0, 3.0], [2.0, 4.0, 0.0], "linear")
    np.testing.assert_allclose(track([0.5, 2.0]), [3.0, 2.0])
    np.testing.assert_allclose(track.derivative([0.5, 2.0]), [2.0, -2.0])


def test_keys_returns_what_was_given_and_inputs_are_not_mutated():
    times = [0.0, 1.0, 2.0]
    values = np.array([[0.0, 1.0], [1.0, 1.0], [2.0, 0.0]])
    original = values.copy()
    track = Track(times, values, tension=[0.1, 0.2, 0.3])
    keys = track.keys
    np.testing.assert_array_equal(keys.times, times)
    np.testing.assert_array_equal(keys.values, original)
    np.testing.assert_array_equal(keys.tension, [0.1, 0.2, 0.3])
    keys.values[0, 0] = 99.0
    np.testing.assert_array_equal(track.keys.values, original)
    np.testing.assert_array_equal(values, original)


def test_sample_covers_the_keyed_span():
    track = Track([0.5, 1.5], [0.0, 1.0])
    times, values = track.sample(fps=10)
    assert times[0] == 0.5 and times[-1] == 1.5 and len(times) == 11
    np.testing.assert_allclose(values, times - 0.5)


# -- every error message --------------------------------------------------------------
@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(times=[0.0], values=[1.0]), r"`times` must hold at least 2 keys; got 1"),
        (dict(times=[0, 0.5, 0.5], values=[1, 2, 3]),
         r"`times` must be strictly increasing; got 0, 0.5, 0.5 at index 2"),
        (dict(times=[0, 1, 2], values=[1, 2]), r"`values` must have one entry per key time \(3\); got 2"),
        (dict(times=[0, 1, np.nan], values=[1, 2, 3]), r"`times` must be finite; got nan at index 2"),
        (dict(times=[0, 1, 2], values=[1, np.inf, 3]), r"`values` must be finite; got inf at index 1"),
        (dict(times=[0, 1], values=[1, 2], interpolation="cubic"),
         r"`interpolation` must be one of 'step', 'linear', 'catmull-rom', 'tcb'; got 'cubic'"),
        (dict(times=[0, 1], values=[1, 2], extrapolation="mirror"),
         r"`extrapolation` must be one of 'clamp', 'linear', 'cycle'; got 'mirror'"),
        (dict(times=[0, 1], values=[1, 2], ends="open"), r"`ends` must be one of"),
        (dict(times=[0, 1, 2], values=[1, 2, 3], tension=1.5), r"`tension` must lie in \[-1, 1\]; got 1.5"),
        (dict(times=[0, 1, 2], values=[1, 2, 3], bias=[0, -2, 0]),
         r"`bias` must lie in \[-1, 1\]; got -2 at index 1"),
        (dict(times=[0, 1, 2], values=[1, 2, 3], continuity=[0, 0]),
         r"`continuity` must be a scalar or have one value per key \(3\); got 2 values"),
        (dict(times=[0, 1, 2], values=[1, 2, 3], ends="cyclic"), r"`ends`='cyclic' needs the last key"),
        (dict(times=[[0, 1]], values=[1, 2]), r"`times` must have 1 dimension\(s\); got shape \(1, 2\)"),
        (dict(times=[0, 1], values=["a", "b"]), r"`values` must be numeric"),
    ],
)
def test_bad_input_is_named(kwargs, match):
    with pytest.raises(ValueError, match=match):
        Track(**kwargs)


def test_bad_evaluation_times_and_fps():
    track = Track([0, 1], [0, 1])
    with pytest.raises(ValueError, match=r"`t` must be finite; got nan"):
        track(np.nan)
    with pytest.raises(ValueError, match=r"`fps` must be a finite positive number"):
        track.sample(fps=0)


def test_from_tangents_reproduces_a_tcb_track_and_checks_shapes():
    rng = np.random.default_rng(10)
    times, values = random_keys(rng, n=6, d=2)
    tension, continuity, bias = random_tcb(rng, 6)
    tcb = Track(times, values, tension=tension, continuity=continuity, bias=bias)
    hand = Track.from_tangents(times, values, *tcb.tangents)
    samples = np.linspace(times[0], times[-1], 97)
    np.testing.assert_allclose(hand(samples), tcb(samples), rtol=1e-13, atol=1e-13)
    assert hand.interpolation == "hermite"
    with pytest.raises(ValueError, match=r"`incoming` must have the shape of `values` \(6, 2\); got \(6,\)"):
        Track.from_tangents(times, values, np.zeros(6), np.zeros((6, 2)))
