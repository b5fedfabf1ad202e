"""Tests for sandbox.motion.distance_time: distance-time functions and p(t) = p(u(s(t)))."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy import integrate

from sandbox.motion import ArcLengthTable
from sandbox.motion import CubicBezier, Helix
from sandbox.motion import (
    ConstantAcceleration, ConstantSpeed, DistanceCurve, EaseInOut, from_acceleration,
    from_velocity, reparameterize,
)


Bezier = CubicBezier  # control points (0,0),(0,1),(1,1),(1,0): length 2


class KeyedLine:
    """Stands in for a keyframe Track: a scalar curve with start and end (its key times)."""

    start, end = 1.0, 3.0

    def __call__(self, u):
        return np.asarray(u, dtype=float) ** 2

    def derivative(self, u):
        return 2 * np.asarray(u, dtype=float)


def _fd(f, t, h=1e-6):
    return (f(t + h) - f(t - h)) / (2 * h)


TIMINGS = {
    "constant speed": ConstantSpeed(2.0, 10.0, s0=1.0, start=0.5),
    "constant acceleration": ConstantAcceleration(1.0, -0.2, 4.0),
    "ease trapezoid": EaseInOut(10.0, 4.0, 0.3, 0.2),
    "ease sine": EaseInOut(10.0, 4.0, 0.3, 0.2, profile="sine"),
    "keys": DistanceCurve([0.0, 1.0, 2.5, 4.0], [0.0, 1.0, 6.0, 6.5]),
    "velocity callable": from_velocity(lambda t: 1 + 0.5 * np.sin(t), np.linspace(0, 5, 11)),
    "acceleration callable": from_acceleration(np.cos, np.linspace(0, 5, 11), v0=1.0),
    "velocity samples": from_velocity([0.0, 2.0, 1.0, 3.0], [0.0, 1.0, 2.0, 3.0]),
    "acceleration samples": from_acceleration([1.0, -1.0, 0.5], [0.0, 1.0, 2.0], v0=1.0),
}


# -- (a) reference values ---------------------------------------------------------------

def test_the_chapters_keys_met_by_a_jerky_and_a_uniform_motion():
    jerky = from_velocity(lambda t: np.where(t < 1.0, 11.0, 1.0), np.arange(11.0))
    uniform = ConstantSpeed(2.0, 10.0)
    for motion in (jerky, uniform):  # both satisfy the keys (0, 0) and (10, 20)
        assert motion(0.0) == 0.0 and motion(10.0) == pytest.approx(20.0, rel=1e-14)
    assert jerky(1.0) == pytest.approx(11.0, rel=1e-14)
    assert jerky.derivative(0.5) == 11.0 and uniform.derivative(0.5) == 2.0


def test_constant_speed_and_acceleration_closed_forms():
    m = ConstantSpeed(2.0, 10.0, s0=1.0, start=0.5)
    assert m(5.5) == 11.0 and m.derivative(3.0) == 2.0 and m.derivative(3.0, order=2) == 0.0
    assert (m.start, m.end, m.duration, m.distance) == (0.5, 10.5, 10.0, 20.0)
    a = ConstantAcceleration(1.0, 2.0, 3.0)
    assert a(3.0) == 12.0 and a.derivative(3.0) == 7.0 and a.derivative(1.0, order=2) == 2.0


def test_outside_the_span_the_motion_holds():
    m = ConstantAcceleration(1.0, 2.0, 3.0)
    np.testing.assert_array_equal(m([-1.0, 4.0]), [0.0, 12.0])
    np.testing.assert_array_equal(m.derivative([-1.0, 4.0]), 0.0)
    np.testing.assert_array_equal(m.derivative([-1.0, 4.0], order=2), 0.0)


@pytest.mark.parametrize("profile", ["trapezoid", "sine"])
def test_ease_in_out_reference_values(profile):
    m = EaseInOut(10.0, 4.0, 0.25, 0.25, profile=profile)
    vmax = 10.0 / (4.0 * 0.75)
    assert m.peak_speed == pytest.approx(vmax, rel=1e-15)
    assert m(0.0) == 0.0 and m(4.0) == pytest.approx(10.0, rel=1e-15)
    assert m(1.0) == pytest.approx(vmax / 2, rel=1e-14)  # a ramp covers v_max t_a / 2
    assert m(3.0) == pytest.approx(10.0 - vmax / 2, rel=1e-14)
    assert m.derivative(0.0) == 0.0 and m.derivative(4.0) == pytest.approx(0.0, abs=1e-14)
    assert m.derivative(2.0) == pytest.approx(vmax, rel=1e-15)
    if profile == "trapezoid":
        assert m.derivative(0.5, order=2) == pytest.approx(vmax, rel=1e-14)
    else:  # acceleration is continuous: zero at the ends of each ramp
        assert m.derivative(0.0, order=2) == 0.0
        assert m.derivative(1.0 - 1e-12, order=2) == pytest.approx(0.0, abs=1e-9)
        assert m.derivative(0.5) == pytest.approx(vmax / 2, rel=1e-14)


def test_ease_in_out_limits():
    np.testing.assert_allclose(EaseInOut(6.0, 3.0, 0.0, 0.0)(np.linspace(0, 3, 7)), np.arange(7.0))
    triangle = EaseInOut(6.0, 3.0, 0.5, 0.5)
    assert triangle.peak_speed == pytest.approx(4.0) and triangle(1.5) == pytest.approx(3.0)


def test_distance_curve_passes_through_its_keys_and_stays_flat_on_a_hold():
    times, dist = [0.0, 1.0, 2.0, 3.0, 4.0], [0.0, 2.0, 2.0, 5.0, 9.0]
    curve = DistanceCurve(times, dist)
    np.testing.assert_allclose(curve(times), dist, atol=1e-15)
    np.testing.assert_allclose(curve(np.linspace(1, 2, 11)), 2.0, atol=1e-15)  # a hold, no overshoot
    keys = curve.keys
    keys[1][0] = 99.0  # a copy
    assert curve(0.0) == 0.0


def test_integrated_controls_are_exact_for_polynomials_and_smooth_functions():
    t = np.linspace(0, 5, 37)
    v = from_velocity(lambda t: 1 + 0.5 * np.sin(t), np.linspace(0, 5, 11))
    np.testing.assert_allclose(v(t), t + 0.5 * (1 - np.cos(t)), atol=1e-12)
    a = from_acceleration(np.cos, np.linspace(0, 5, 11), v0=1.0, s0=2.0)
    np.testing.assert_allclose(a(t), 2.0 + t + 1 - np.cos(t), atol=1e-12)
    np.testing.assert_allclose(a.derivative(t), 1.0 + np.sin(t), atol=1e-12)
    # constant acceleration samples reproduce the parabola exactly
    c = from_acceleration([2.0, 2.0, 2.0], [0.0, 1.0, 3.0], v0=1.0)
    np.testing.assert_allclose(c(t[t <= 3]), ConstantAcceleration(1.0, 2.0, 3.0)(t[t <= 3]), atol=1e-12)


def test_velocity_samples_follow_the_trapezoid_rule_at_second_order():
    # nodes: exactly scipy's cumulative trapezoid; against the smooth v: O(h^2)
    errors = []
    for n in (11, 21, 41):
        times = np.linspace(0, 5, n)
        v = 1 + 0.5 * np.sin(times)
        m = from_velocity(v, times)
        np.testing.assert_allclose(m(times), integrate.cumulative_trapezoid(v, times, initial=0),
                                   atol=1e-13)
        tt = np.linspace(0, 5, 301)
        errors.append(np.abs(m(tt) - (tt + 0.5 * (1 - np.cos(tt)))).max())
        h = times[1] - times[0]
        assert errors[-1] <= 5 * h**2 * 0.5 / 12 + 1e-12  # T h^2 max|v''| / 12
    assert errors[0] / errors[1] == pytest.approx(4, rel=0.15)
    assert errors[1] / errors[2] == pytest.approx(4, rel=0.15)


# -- (b) properties ---------------------------------------------------------------------

@pytest.mark.parametrize("name", sorted(TIMINGS))
def test_every_timing_is_non_decreasing(name):
    m = TIMINGS[name]
    t = np.linspace(m.start - 0.5, m.end + 0.5, 2001)
    assert np.all(np.diff(m(t)) >= -1e-12)
    assert np.all(m.derivative(t) >= -1e-12)


@given(steps=st.lists(st.floats(0.0, 5.0), min_size=2, max_size=8),
       gaps=st.lists(st.floats(0.05, 2.0), min_size=8, max_size=8))
def test_distance_curve_is_monotone_for_any_monotone_keys(steps, gaps):
    dist = np.concatenate([[0.0], np.cumsum(steps)])
    times = np.concatenate([[0.0], np.cumsum(gaps[: len(steps)])])
    curve = DistanceCurve(times, dist)
    t = np.linspace(times[0], times[-1], 400)
    assert np.all(np.diff(curve(t)) >= -1e-12)
    assert curve(times[-1]) == pytest.approx(dist[-1], abs=1e-12)


# -- (c) finite differences ---------------------------------------------------------------

@pytest.mark.parametrize("name", sorted(TIMINGS))
def test_derivatives_match_finite_differences(name):
    m = TIMINGS[name]
    rng = np.random.default_rng(11)
    t = rng.uniform(m.start + 0.01, m.end - 0.01, 200)
    # stay clear of joins where the acceleration may jump (ramps, keys, sample nodes)
    joins = np.array([0.0, 1.0, 1.2, 2.0, 2.5, 3.0, 3.2, 4.0, 0.5, 10.5])
    t = t[np.min(np.abs(t[:, None] - joins), axis=1) > 1e-3]
    np.testing.assert_allclose(m.derivative(t), _fd(m, t), rtol=1e-7, atol=1e-7)
    if name != "velocity callable":  # needs the callable's own derivative (tested below)
        np.testing.assert_allclose(m.derivative(t, order=2), _fd(m.derivative, t),
                                   rtol=1e-6, atol=1e-6)


def test_acceleration_of_a_callable_velocity_needs_its_derivative():
    class Velocity:
        def __call__(self, t):
            return 1 + 0.5 * np.sin(t)

        def derivative(self, t):
            return 0.5 * np.cos(t)

    t = np.linspace(0.1, 4.9, 9)
    m = from_velocity(Velocity(), np.linspace(0, 5, 6))
    np.testing.assert_allclose(m.derivative(t, order=2), 0.5 * np.cos(t), atol=1e-15)
    with pytest.raises(ValueError, match="needs its derivative"):
        TIMINGS["velocity callable"].derivative(1.0, order=2)


# -- (d) oracle ----------------------------------------------------------------------------

def test_trapezoid_ease_matches_quad_of_its_velocity_profile():
    T, D, fa, fd = 5.0, 7.0, 0.3, 0.4
    vmax = D / (T * (1 - fa / 2 - fd / 2))

    def speed(t):  # the trapezoid written out directly
        if t < fa * T:
            return vmax * t / (fa * T)
        if t > T - fd * T:
            return vmax * (T - t) / (fd * T)
        return vmax

    m = EaseInOut(D, T, fa, fd)
    for t in np.linspace(0, T, 23):
        expected = integrate.quad(speed, 0, t, points=[fa * T, T - fd * T], epsabs=1e-13)[0]
        assert m(t) == pytest.approx(expected, abs=1e-11)


def test_integrated_velocity_matches_quad_at_random_times():
    v = lambda t: np.exp(-t) * (2 + np.cos(5 * t)) + 0.1  # noqa: E731
    m = from_velocity(v, np.linspace(0, 3, 31))
    for t in np.random.default_rng(12).uniform(0, 3, 15):
        assert m(t) == pytest.approx(integrate.quad(v, 0, t, epsabs=1e-14)[0], abs=1e-11)


# -- p(t) = p(u(s(t))) ----------------------------------------------------------------------

def test_a_reparameterized_helix_moves_at_the_asked_speed():
    curve = Helix()
    table = ArcLengthTable(curve, 0, 4 * np.pi, 500)
    p = reparameterize(curve, ConstantSpeed(3.0, table.length / 3.0), table)
    t = np.linspace(0.05, table.length / 3 - 0.05, 100)
    h = 1e-5
    fd_speed = np.linalg.norm(p(t + h) - p(t - h), axis=-1) / (2 * h)
    np.testing.assert_allclose(fd_speed, 3.0, rtol=1e-7)
    np.testing.assert_allclose(np.linalg.norm(p.derivative(t), axis=-1), 3.0, rtol=1e-12)


@pytest.mark.parametrize("profile", ["trapezoid", "sine"])
def test_a_reparameterized_bezier_follows_an_ease(profile):
    curve = Bezier()  # far from arc-length parameterized: speed 3 at the ends, 1.5 mid-way
    timing = EaseInOut(2.0, 4.0, 0.25, 0.25, profile=profile)
    p = reparameterize(curve, timing, u0=0.0, u1=1.0, samples=400)
    rng = np.random.default_rng(13)
    t = rng.uniform(0.01, 3.99, 200)
    t = t[np.min(np.abs(t[:, None] - np.array([1.0, 3.0])), axis=1) > 1e-3]
    h = 1e-6
    fd = (p(t + h) - p(t - h)) / (2 * h)
    np.testing.assert_allclose(fd, p.derivative(t), atol=2e-6)
    np.testing.assert_allclose(np.linalg.norm(fd, axis=-1), timing.derivative(t), atol=2e-6)
    # the distance travelled along the path is s(t)
    np.testing.assert_allclose(p.table.s(p.u(t), exact=True), timing(t), atol=1e-11)
    np.testing.assert_allclose(p(4.0), [1.0, 0.0], atol=1e-12)


def test_shapes_scalar_curve_and_track_like_interval():
    line = KeyedLine()  # takes u0, u1 from start and end; u^2 on [1, 3] has length 8
    p = reparameterize(line, ConstantSpeed(2.0, 4.0))
    assert p.table.length == pytest.approx(8.0, rel=1e-14)
    assert p(2.0) == pytest.approx(1.0 + 4.0, rel=1e-12)  # 4 along from f = 1
    assert p(np.zeros((2, 3))).shape == (2, 3)
    assert p.derivative(np.full(5, 1.0)) == pytest.approx(np.full(5, 2.0), rel=1e-12)
    q = reparameterize(Helix(), ConstantSpeed(1.0, 2.0), u0=0.0, u1=1.0)
    assert q(0.5).shape == (3,) and q(np.zeros((2, 4))).shape == (2, 4, 3)


def test_stationary_path_point_warns_in_the_velocity():
    class Cusp:
        def __call__(self, u):
            return np.asarray(u, dtype=float) ** 3

        def derivative(self, u):
            return 3 * np.asarray(u, dtype=float) ** 2

    p = reparameterize(Cusp(), ConstantSpeed(1.0, 2.0), u0=-1.0, u1=1.0, samples=101)
    with pytest.warns(RuntimeWarning, match="stationary"):
        v = p.derivative([0.5, 1.0, 1.5])
    assert v[0] == pytest.approx(1.0) and v[1] == 0.0


# -- bad input --------------------------------------------------------------------------

def test_non_monotone_keys_say_where():
    with pytest.raises(ValueError, match=r"`distances` must be non-decreasing.*3 then 2 at index 2 \(t = 2 s\)"):
        DistanceCurve([0.0, 1.0, 2.0, 3.0], [0.0, 3.0, 2.0, 4.0])
    with pytest.raises(ValueError, match="`times` must be strictly increasing"):
        DistanceCurve([0.0, 1.0, 1.0], [0.0, 1.0, 2.0])
    with pytest.raises(ValueError, match="same length"):
        DistanceCurve([0.0, 1.0, 2.0], [0.0, 1.0])


def test_braking_that_would_turn_back_says_when():
    with pytest.raises(ValueError, match=r"turns back at t = 2 s"):
        ConstantAcceleration(2.0, -1.0, 3.0)
    with pytest.raises(ValueError, match="`v0` must be a finite non-negative number"):
        ConstantAcceleration(-1.0, 1.0, 3.0)
    with pytest.raises(ValueError, match="`speed` must be a finite non-negative number"):
        ConstantSpeed(-2.0, 1.0)
    with pytest.raises(ValueError, match="`duration` must be a finite positive number"):
        ConstantSpeed(2.0, 0.0)


def test_negative_velocity_controls_say_when():
    with pytest.raises(ValueError, match=r"`velocity` samples must be >= 0.*got -1 at index 2 \(t = 2 s\)"):
        from_velocity([1.0, 0.5, -1.0, 2.0], [0.0, 1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match=r"`velocity` control gives a negative velocity after t = 3.1 s"):
        from_velocity(lambda t: np.where(t > 3.1, -1.0, 1.0), np.linspace(0, 5, 51))
    with pytest.raises(ValueError, match=r"`acceleration` control gives a negative velocity after t = 1 s"):
        from_acceleration([-1.0, -1.0], [0.0, 2.0], v0=1.0)
    with pytest.raises(ValueError, match=r"negative velocity after t = 2.5 s"):
        from_acceleration(lambda t: 0.0 * t - 2.0, [0.0, 1.0, 4.0], v0=5.0)


def test_bad_integration_inputs():
    with pytest.raises(ValueError, match="`velocity` samples must match `times`"):
        from_velocity([1.0, 2.0], [0.0, 1.0, 2.0])
    with pytest.raises(ValueError, match="`times` must hold at least 2"):
        from_velocity(np.cos, [0.0])
    with pytest.raises(ValueError, match="`velocity` must return one value per time"):
        from_velocity(lambda t: np.ones((2, 2)), [0.0, 1.0])
    with pytest.raises(ValueError, match=r"`acceleration` must be finite; got nan at t = "):
        from_acceleration(lambda t: np.where(t > 0.5, np.nan, 1.0), [0.0, 1.0])
    with pytest.raises(ValueError, match="`order` must be an integer"):
        from_velocity(np.cos, [0.0, 1.0], order=0)


def test_bad_ease_parameters():
    with pytest.raises(ValueError, match=r"`accel_fraction` \+ `decel_fraction` must be <= 1"):
        EaseInOut(1.0, 1.0, 0.6, 0.5)
    with pytest.raises(ValueError, match=r"`decel_fraction` must lie in \[0, 1\]"):
        EaseInOut(1.0, 1.0, 0.2, -0.1)
    with pytest.raises(ValueError, match="`profile` must be one of"):
        EaseInOut(1.0, 1.0, profile="cubic")
    with pytest.raises(ValueError, match="`order` must be one of 1, 2"):
        EaseInOut(1.0, 1.0).derivative(0.5, order=3)
    with pytest.raises(ValueError, match="`t` must be finite"):
        EaseInOut(1.0, 1.0)(np.nan)


def test_s_beyond_the_curve_length():
    # the first time on a check grid where s(t) = t leaves the path of length 2
    with pytest.raises(ValueError, match=r"s\(t\) = 2.00\d* at t = 2.00\d* s lies outside the path \[0, 2\] \(beyond the curve's length\)"):
        reparameterize(Bezier(), ConstantSpeed(1.0, 3.0), u0=0.0, u1=1.0)
    p = reparameterize(Bezier(), lambda t: 0.5 * np.asarray(t), u0=0.0, u1=1.0)  # no span known
    assert p(4.0) == pytest.approx([1.0, 0.0])
    with pytest.raises(ValueError, match=r"at t = 5 s lies outside the path"):
        p([1.0, 5.0])
    with pytest.raises(ValueError, match=r"lies outside the path"):
        p(-1.0)  # negative s
    with pytest.raises(TypeError, match="`s_of_t` has no derivative"):
        p.derivative(1.0)


def test_reparameterize_needs_an_interval_and_the_right_table():
    with pytest.raises(ValueError, match="`u0` and `u1`"):
        reparameterize(Bezier(), ConstantSpeed(1.0, 1.0))
    table = ArcLengthTable(Bezier(), 0, 1, 50)
    with pytest.raises(ValueError, match="`table` was built for another curve"):
        reparameterize(Bezier(), ConstantSpeed(1.0, 1.0), table)
    with pytest.raises(TypeError, match="`table` must be an ArcLengthTable"):
        reparameterize(Bezier(), ConstantSpeed(1.0, 1.0), table="table")
    with pytest.raises(TypeError, match="`s_of_t` must be callable"):
        reparameterize(table.curve, 2.0, table)
