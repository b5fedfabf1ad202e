"""Tests for sandbox.physics.differences: the quotients against hand values and exact
derivatives, their measured orders 1, 1 and 2, the sampled form, and bad input."""

import numpy as np
import pytest

from sandbox.physics import (
    backward_difference,
    central_difference,
    difference,
    difference_errors,
    fit_order,
    forward_difference,
    sampled_difference,
)

STEPS = np.logspace(-1, -3, 5)


def test_quotients_of_a_cubic_have_their_known_leading_errors():
    # f = x^3 at x = 1: f' = 3; forward 3 + 3h + h^2, backward 3 - 3h + h^2, central 3 + h^2
    f, h = (lambda x: x**3), 0.1
    assert float(forward_difference(f, 1.0, h)) == pytest.approx(3 + 3 * h + h**2, rel=1e-12)
    assert float(backward_difference(f, 1.0, h)) == pytest.approx(3 - 3 * h + h**2, rel=1e-12)
    assert float(central_difference(f, 1.0, h)) == pytest.approx(3 + h**2, rel=1e-12)


@pytest.mark.parametrize(("scheme", "order"), [("forward", 1), ("backward", 1), ("central", 2)])
def test_measured_order_of_each_scheme(scheme, order):
    errors = difference_errors(np.sin, np.cos, 0.7, STEPS, scheme)
    assert fit_order(STEPS, errors) == pytest.approx(order, abs=0.05)


def test_vectorised_over_points_and_matches_the_exact_derivative():
    x = np.linspace(-2, 2, 9).reshape(3, 3)
    got = difference(np.exp, x, 1e-5, "central")
    assert got.shape == (3, 3)
    np.testing.assert_allclose(got, np.exp(x), rtol=1e-9)


def test_sampled_differences_equal_the_callable_ones_at_the_samples():
    h = 0.05
    x = np.arange(0, 1 + h / 2, h)
    f = np.sin(x)
    np.testing.assert_allclose(sampled_difference(f, h, "forward"),
                               forward_difference(np.sin, x[:-1], h), rtol=1e-9)
    np.testing.assert_allclose(sampled_difference(f, h, "backward"),
                               backward_difference(np.sin, x[1:], h), rtol=1e-9)
    np.testing.assert_allclose(sampled_difference(f, h, "central"),
                               central_difference(np.sin, x[1:-1], h), rtol=1e-9)


def test_fit_order_recovers_an_exact_power_law():
    h = np.array([0.2, 0.1, 0.05, 0.025])
    assert fit_order(h, 7.0 * h**3) == pytest.approx(3.0, abs=1e-12)


@pytest.mark.parametrize(
    ("call", "name"),
    [
        (lambda: difference(np.sin, 0.0, 0.0), "`h`"),
        (lambda: difference(np.sin, 0.0, -1.0), "`h`"),
        (lambda: difference(np.sin, np.nan, 0.1), "`x`"),
        (lambda: difference(np.sin, 0.0, 0.1, "sideways"), "`scheme`"),
        (lambda: difference("sin", 0.0, 0.1), "`f`"),
        (lambda: difference(np.log, -1.0, 0.1), "`f`"),
        (lambda: sampled_difference([1.0, 2.0], 0.1, "central"), "`values`"),
        (lambda: sampled_difference([1.0, np.nan, 2.0], 0.1), "`values`"),
        (lambda: fit_order([0.1, 0.01], [1e-3, 0.0]), "`errors`"),
        (lambda: fit_order([0.1], [1e-3]), "`steps`"),
        (lambda: difference_errors(np.sin, np.cos, 0.0, [0.1, -0.1]), "`steps`"),
    ],
)
def test_bad_input_names_the_parameter(call, name):
    with pytest.raises(ValueError, match=name), np.errstate(invalid="ignore"):
        call()
