"""Tests for sandbox.principles.easing: reference values, properties, finite differences, an oracle."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.optimize import brentq

from sandbox.principles import (
    cubic_bezier, CubicBezierEasing, ease, ease_derivative, Easing, EASINGS,
)

NAMES = sorted(EASINGS)
# Which easings start / stop at rest (slow in / slow out).
AT_REST = {
    "linear": (False, False),
    "quad_in": (True, False),
    "quad_out": (False, True),
    "quad_in_out": (True, True),
    "cubic_in": (True, False),
    "cubic_out": (False, True),
    "cubic_in_out": (True, True),
    "sine_in_out": (True, True),
    "smoothstep": (True, True),
}


def test_registry_names_are_the_documented_ones():
    assert set(EASINGS) == set(AT_REST)
    with pytest.raises(TypeError):
        EASINGS["new"] = EASINGS["linear"]  # read-only


# -- (a) reference values ---------------------------------------------------------------

@pytest.mark.parametrize("name", NAMES)
def test_ends_hit_zero_and_one_exactly(name):
    assert ease(name, 0.0) == 0.0
    assert ease(name, 1.0) == 1.0


@pytest.mark.parametrize("name", NAMES)
def test_zero_speed_exactly_where_claimed(name):
    f = EASINGS[name]
    start, end = AT_REST[name]
    assert bool(f.derivative(0.0) == 0.0) is start and f.starts_at_rest is start
    assert bool(f.derivative(1.0) == 0.0) is end and f.ends_at_rest is end
    # where the speed is not zero it is clearly so
    for x, at_rest in ((0.0, start), (1.0, end)):
        if not at_rest:
            assert f.derivative(x) >= 1.0


@pytest.mark.parametrize(
    "name, x, expected",
    [
        ("linear", 0.3, 0.3),
        ("quad_in", 0.5, 0.25),
        ("quad_out", 0.5, 0.75),
        ("quad_in_out", 0.25, 0.125),
        ("quad_in_out", 0.75, 0.875),
        ("cubic_in", 0.5, 0.125),
        ("cubic_out", 0.5, 0.875),
        ("cubic_in_out", 0.25, 0.0625),
        ("sine_in_out", 1 / 3, 0.25),  # (1 - cos(pi/3)) / 2
        ("smoothstep", 0.25, 0.15625),
    ],
)
def test_closed_form_values(name, x, expected):
    assert ease(name, x) == pytest.approx(expected, abs=1e-15)


@pytest.mark.parametrize("name", ["quad_in_out", "cubic_in_out", "sine_in_out", "smoothstep"])
def test_symmetric_easings_pass_the_middle_at_half(name):
    assert ease(name, 0.5) == pytest.approx(0.5, abs=1e-15)


def test_bezier_special_cases_are_known_curves():
    x = np.linspace(0, 1, 101)
    # Control x at 1/3 and 2/3 make X(tau) = tau; y at 0 and 1 then give 3 tau^2 - 2 tau^3.
    np.testing.assert_allclose(cubic_bezier(1 / 3, 0, 2 / 3, 1)(x), ease("smoothstep", x), atol=1e-14)
    np.testing.assert_allclose(cubic_bezier(1 / 3, 1 / 3, 2 / 3, 2 / 3)(x), x, atol=1e-14)
    # (0, 0, 1, 1) is linear too, although X' vanishes at both ends (Newton must fall back).
    np.testing.assert_allclose(cubic_bezier(0, 0, 1, 1)(x), x, atol=1e-12)
    np.testing.assert_allclose(cubic_bezier(0, 0, 1, 1).derivative(x), 1.0, atol=1e-6)


def test_bezier_end_slopes_follow_the_control_points():
    f = cubic_bezier(0.25, 0.1, 0.25, 1.0)  # the CSS "ease"
    assert f.derivative(0.0) == pytest.approx(0.1 / 0.25, rel=1e-12)
    assert f.derivative(1.0) == 0.0 and f.ends_at_rest and not f.starts_at_rest
    assert cubic_bezier(0.42, 0, 0.58, 1).starts_at_rest
    assert cubic_bezier(0.0, 0.5, 1.0, 0.5).derivative(0.0) == np.inf  # leaves vertically


def test_bezier_may_overshoot_but_ends_at_one():
    back = cubic_bezier(0.6, -0.3, 0.7, 1.4)
    x = np.linspace(0, 1, 401)
    y = back(x)
    assert y.min() < -0.01 and y.max() > 1.01
    assert y[0] == 0.0 and y[-1] == 1.0


# -- (b) properties ---------------------------------------------------------------------

@pytest.mark.parametrize("name", NAMES)
def test_clamped_outside_and_shape_preserved(name):
    x = np.array([[-2.0, -1e-9], [1 + 1e-9, 5.0]])
    y = ease(name, x)
    assert y.shape == (2, 2)
    np.testing.assert_array_equal(y, [[0.0, 0.0], [1.0, 1.0]])
    np.testing.assert_array_equal(ease_derivative(name, x), 0.0)


@pytest.mark.parametrize("name", NAMES)
@given(x=st.floats(0.0, 1.0))
def test_monotone_and_in_unit_interval(name, x):
    f = EASINGS[name]
    y = f(x)
    assert 0.0 <= y <= 1.0
    assert f.derivative(x) >= 0.0
    assert f(min(x + 1e-3, 1.0)) >= y


@pytest.mark.parametrize("pair", [("quad_in", "quad_out"), ("cubic_in", "cubic_out")])
def test_out_is_the_point_reflection_of_in(pair):
    x = np.random.default_rng(1).uniform(0, 1, 200)
    f_in, f_out = (EASINGS[n] for n in pair)
    np.testing.assert_allclose(f_out(x), 1 - f_in(1 - x), atol=1e-15)


@pytest.mark.parametrize("name", ["quad_in_out", "cubic_in_out", "sine_in_out", "smoothstep"])
def test_in_out_is_point_symmetric_about_the_middle(name):
    x = np.random.default_rng(2).uniform(0, 1, 200)
    np.testing.assert_allclose(ease(name, x) + ease(name, 1 - x), 1.0, atol=1e-15)


def test_bezier_solver_inverts_x_for_random_controls():
    rng = np.random.default_rng(3)
    for _ in range(50):
        x1, x2 = rng.uniform(0, 1, 2)
        f = cubic_bezier(x1, rng.uniform(-1, 2), x2, rng.uniform(-1, 2))
        x = rng.uniform(0, 1, 500)
        tau = f.solve(x)
        X = f._curve(tau, f.x1, f.x2)[0]
        np.testing.assert_allclose(X, x, atol=1e-13)


# -- (c) finite differences ---------------------------------------------------------------

def _central(f, x, h=1e-6):
    return (f(x + h) - f(x - h)) / (2 * h)


@pytest.mark.parametrize("name", NAMES)
def test_derivative_matches_finite_differences(name):
    f = EASINGS[name]
    x = np.random.default_rng(4).uniform(0.01, 0.99, 300)
    # central differences with h = 1e-6: truncation ~1e-12 * f''', rounding ~1e-10
    np.testing.assert_allclose(f.derivative(x), _central(f, x), atol=1e-7)


@pytest.mark.parametrize("name", ["quad_in_out", "cubic_in_out"])
def test_in_out_is_c1_at_the_join(name):
    f = EASINGS[name]
    assert f.derivative(0.5 - 1e-12) == pytest.approx(f.derivative(0.5 + 1e-12), rel=1e-9)


def test_bezier_derivative_matches_finite_differences():
    rng = np.random.default_rng(5)
    for _ in range(40):
        # x1, x2 kept away from 0 and 1 so that dy/dx stays bounded for the difference quotient
        x1, x2 = rng.uniform(0.05, 0.95, 2)
        f = cubic_bezier(x1, rng.uniform(-0.5, 1.5), x2, rng.uniform(-0.5, 1.5))
        x = rng.uniform(0.02, 0.98, 100)
        np.testing.assert_allclose(f.derivative(x), _central(f, x), rtol=1e-5, atol=1e-6)


# -- (d) a slow obvious oracle ----------------------------------------------------------

def _bezier_oracle(x1, y1, x2, y2, x):
    """Solve X(tau) = x by Brent's method one value at a time, then evaluate Y."""
    def bez(a, b, tau):
        return 3 * (1 - tau) ** 2 * tau * a + 3 * (1 - tau) * tau**2 * b + tau**3
    out = []
    for xi in x:
        tau = brentq(lambda s: bez(x1, x2, s) - xi, 0.0, 1.0, xtol=1e-15)
        out.append(bez(y1, y2, tau))
    return np.array(out)


@pytest.mark.parametrize("controls", [(0.25, 0.1, 0.25, 1.0), (0.42, 0.0, 0.58, 1.0),
                                      (0.0, 0.0, 0.58, 1.0), (1.0, 0.0, 0.0, 1.0),
                                      (0.6, -0.3, 0.7, 1.4)])
def test_bezier_matches_a_brent_oracle(controls):
    x = np.linspace(0.001, 0.999, 97)
    # (1, 0, 0, 1) has X' = 0 at tau = 1/2 where tau(x) is ill-conditioned: compare in y
    np.testing.assert_allclose(cubic_bezier(*controls)(x), _bezier_oracle(*controls, x), atol=1e-9)


# -- bad input --------------------------------------------------------------------------

def test_unknown_name():
    with pytest.raises(ValueError, match="`name` must be one of .*got 'bounce'"):
        ease("bounce", 0.5)
    with pytest.raises(ValueError, match="`name`"):
        ease_derivative("Linear", 0.5)


def test_non_finite_x():
    with pytest.raises(ValueError, match="`x` must be finite; got nan"):
        ease("linear", [0.1, np.nan])
    with pytest.raises(ValueError, match="`x` must be numeric"):
        ease("linear", "half")


@pytest.mark.parametrize("bad, name", [((-0.1, 0, 0.5, 1), "x1"), ((0.2, 0, 1.5, 1), "x2")])
def test_bezier_x_controls_must_lie_in_unit_interval(bad, name):
    with pytest.raises(ValueError, match=rf"`{name}` must lie in \[0, 1\]"):
        cubic_bezier(*bad)


def test_bezier_y_controls_must_be_finite():
    with pytest.raises(ValueError, match="`y2` must be finite"):
        CubicBezierEasing(0.2, 0.0, 0.8, np.inf)


def test_easing_object_accepted_by_the_functions():
    f = cubic_bezier(0.42, 0, 0.58, 1)
    assert isinstance(f, Easing)
    assert ease(f, 0.5) == pytest.approx(0.5, abs=1e-14)
    assert ease_derivative(f, 2.0) == 0.0
