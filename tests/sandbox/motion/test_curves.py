"""Tests for sandbox.motion.curves: the test curves themselves, their closed-form lengths
against scipy's quad, their derivatives against finite differences, and the Bezier curve
against de Casteljau's construction."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy import integrate

from sandbox.motion import CircleArc, CubicBezier, Helix

CURVES = [(Helix(), 4 * np.pi), (Helix(1.0, 0.0), 2.0), (CircleArc(), 1.0), (CircleArc(0.5, 7.0), 1.0)]
IDS = ["helix", "circle-helix", "circle-arc", "tight-circle-arc"]


def quad_length(curve, u):
    """The independent check: scipy's adaptive quadrature of |p'(u)|."""
    speed = lambda x: float(np.linalg.norm(curve.derivative(x)))  # noqa: E731
    return integrate.quad(speed, 0.0, u, epsabs=0.0, epsrel=1e-13, limit=200)[0]


def de_casteljau(P, u):
    """The slow obvious Bezier point: repeated linear interpolation of the control points."""
    level = [np.asarray(p, float) for p in P]
    while len(level) > 1:
        level = [(1 - u) * a + u * b for a, b in zip(level[:-1], level[1:])]
    return level[0]


# -- (a) reference values -----------------------------------------------------------------------
def test_helix_points_and_constant_speed():
    helix = Helix(radius=2.0, pitch=0.5)
    np.testing.assert_allclose(helix(0.0), [2.0, 0.0, 0.0])
    np.testing.assert_allclose(helix(np.pi / 2), [0.0, 2.0, np.pi / 4], atol=1e-15)
    u = np.linspace(0.0, 10.0, 7)
    np.testing.assert_allclose(np.linalg.norm(helix.derivative(u), axis=-1), np.sqrt(4.25))
    assert helix(u).shape == helix.derivative(u).shape == (7, 3)


def test_circle_arc_starts_at_rest_on_its_circle():
    arc = CircleArc(radius=1.5, angle=2.0)
    np.testing.assert_array_equal(arc.derivative(0.0), [0.0, 0.0])  # the hard case for Newton
    u = np.linspace(0.0, 1.0, 11)
    np.testing.assert_allclose(np.linalg.norm(arc(u), axis=-1), 1.5)
    np.testing.assert_allclose(arc(1.0), 1.5 * np.array([np.cos(2.0), np.sin(2.0)]))
    assert float(arc.s(1.0)) == pytest.approx(3.0)


def test_bezier_ends_and_end_tangents():
    P = np.array([[0.0, 0.0, 1.0], [1.0, 2.0, 0.0], [3.0, -1.0, 2.0], [4.0, 0.5, 0.0]])
    curve = CubicBezier(P)
    np.testing.assert_allclose(curve(np.array([0.0, 1.0])), P[[0, 3]], atol=1e-15)
    np.testing.assert_allclose(curve.derivative(0.0), 3 * (P[1] - P[0]))
    np.testing.assert_allclose(curve.derivative(1.0), 3 * (P[3] - P[2]))
    default = CubicBezier()  # (0,0), (0,1), (1,1), (1,0): length exactly 2
    assert quad_length(default, 1.0) == pytest.approx(2.0, rel=1e-12)


@pytest.mark.parametrize("curve, u1", CURVES, ids=IDS)
def test_closed_form_lengths_match_quad(curve, u1):
    for u in (0.3 * u1, u1):
        assert float(curve.s(u)) == pytest.approx(quad_length(curve, u), rel=1e-11)


# -- (b) properties -----------------------------------------------------------------------------
@given(st.floats(0.0, 1.0), st.integers(0, 2**31))
def test_bezier_matches_de_casteljau(u, seed):
    P = np.random.default_rng(seed).normal(size=(4, 3))
    np.testing.assert_allclose(CubicBezier(P)(u), de_casteljau(P, u), atol=1e-12)


# -- (c) finite differences ---------------------------------------------------------------------
@pytest.mark.parametrize("curve", [Helix(), CircleArc(), CubicBezier(np.arange(12.0).reshape(4, 3) ** 0.5)],
                         ids=["helix", "circle-arc", "bezier"])
def test_derivatives_match_central_differences(curve):
    u = np.linspace(0.05, 0.95, 19)
    h = 1e-6
    central = (curve(u + h) - curve(u - h)) / (2 * h)
    np.testing.assert_allclose(curve.derivative(u), central, rtol=1e-7, atol=1e-7)


# -- errors -------------------------------------------------------------------------------------
def test_bad_curves_and_parameters_are_refused_by_name():
    with pytest.raises(ValueError, match="`control_points` must hold 4 points; got 3"):
        CubicBezier(np.zeros((3, 2)))
    with pytest.raises(ValueError, match="`radius` must be a finite positive number"):
        Helix(radius=0.0)
    with pytest.raises(ValueError, match="`angle` must be a finite positive number"):
        CircleArc(angle=-1.0)
    with pytest.raises(ValueError, match="`u` must be finite"):
        Helix()(np.nan)
    with pytest.raises(ValueError, match="`u` is too large"):
        CircleArc()(1e200)
