"""Bad input to the motion-control modules (test curves, arc length, distance-time
functions): every public entry refuses it by name, and finite input never comes back as NaN
or infinity.
"""

import numpy as np
import pytest
from bad_input import assert_complex_refused, assert_nan_and_text_refused, entry_label

from sandbox.motion import (
    arc_length, ArcLengthTable, CircleArc, ConstantAcceleration, ConstantSpeed, CubicBezier,
    DistanceCurve, EaseInOut, from_acceleration, from_velocity, Helix, reparameterize,
)

TABLE = ArcLengthTable(Helix(), 0.0, 1.0, 50)
MOTION = ConstantSpeed(1.0, 2.0)
PATH = reparameterize(Helix(), ConstantSpeed(0.5, 2.0), u0=0.0, u1=1.0)

# (entry, keyword arguments that work, parameter to spoil)
ENTRIES = [
    (Helix, dict(radius=2.0, pitch=0.5), "pitch"),
    (Helix().__call__, dict(u=[0.5]), "u"),
    (CircleArc().derivative, dict(u=[0.5]), "u"),
    (CubicBezier().__call__, dict(u=[0.5]), "u"),
    (ConstantAcceleration, dict(v0=0.0, acceleration=2.0, duration=3.0), "acceleration"),
    (ConstantSpeed, dict(speed=2.0, duration=3.0, start=0.0), "start"),
    (EaseInOut, dict(distance=10.0, duration=4.0, accel_fraction=0.25), "accel_fraction"),
    (DistanceCurve, dict(times=[0.0, 1.0], distances=[0.0, 5.0]), "distances"),
    (MOTION.derivative, dict(t=[0.5]), "t"),
    (from_velocity, dict(velocity=[1.0, 2.0], times=[0.0, 1.0]), "velocity"),
    (from_acceleration, dict(acceleration=[1.0, 2.0], times=[0.0, 1.0], v0=0.0), "v0"),
    (PATH.__call__, dict(t=[0.5]), "t"),
    (PATH.derivative, dict(t=[0.5]), "t"),
    (arc_length, dict(curve=Helix(), u0=0.0, u1=1.0), "u1"),
    (arc_length, dict(curve=Helix(), u0=0.0, u1=1.0, epsrel=1e-10), "epsrel"),
    (ArcLengthTable, dict(curve=Helix(), u0=0.0, u1=1.0), "u0"),
    (TABLE.s, dict(u=[0.5]), "u"),
    (TABLE.u, dict(s=[0.5]), "s"),
    (TABLE.u, dict(s=[0.5], tol=1e-12), "tol"),
]


@pytest.mark.parametrize("entry", ENTRIES, ids=entry_label)
def test_complex_input_is_refused_by_name(entry):
    assert_complex_refused(entry)


@pytest.mark.parametrize("entry", ENTRIES, ids=entry_label)
def test_nan_and_text_are_refused_by_name(entry):
    assert_nan_and_text_refused(entry)


# -- finite input never gives NaN or infinity ---------------------------------------------------


@pytest.mark.parametrize("call, names", [
    (lambda: CircleArc().s(1e300), "`u`"),
    (lambda: CubicBezier([[0, 0], [1e308, 0], [0, 0], [0, 0]]), "`control_points`"),
    (lambda: ConstantAcceleration(1e300, 1e300, 1e300), "`v0`, `acceleration`"),
    (lambda: EaseInOut(1e308, 1e-300), "`distance`"),
    (lambda: EaseInOut(1.0, 1.0, 1e-320, 0.0), "`distance`"),
    (lambda: from_velocity([1e308, 1e308], [0.0, 10.0]), "`velocity`"),
    (lambda: from_acceleration([1e308, 1e308], [0.0, 10.0]), "`acceleration`"),
    (lambda: DistanceCurve([0.0, 1e-300, 2e-300], [0.0, 1.0, 2.0]), "`times` and `distances`"),
    (lambda: ArcLengthTable(Helix(1e307, 1e307), -1e307, 1e307, 10), "`curve` is too long"),
    (lambda: ArcLengthTable(Helix(), -1e308, 1e308, 10), "`u1` - `u0` must be finite"),
    (lambda: ConstantSpeed(1.0, 4.0, start=1e300), "`duration` = 4 s is lost in rounding"),
])


def test_results_beyond_the_float_range_raise_instead_of_inf(call, names):
    with pytest.raises(ValueError, match=names):
        call()


def test_newton_on_tiny_and_huge_tables_stays_finite():
    tiny = ArcLengthTable(Helix(), 0.0, 1e-300, 10)
    u = tiny.u(np.linspace(0.0, tiny.length, 7), newton=True)
    np.testing.assert_allclose(u, np.linspace(0.0, 1e-300, 7), rtol=1e-9)
    huge = ArcLengthTable(Helix(1.0, 1.0), -1e300, 1.0, 100)
    assert np.isfinite(huge.u(huge.length / 3, newton=True))


# -- arguments of the wrong kind, numbers in helpers, shapes ----------------------------------


@pytest.mark.parametrize("call, message", [
    (lambda: EaseInOut(1.0, 1.0, profile=np.array(["sine"] * 2)), "`profile`"),
    (lambda: EaseInOut(1.0, 1.0, accel_fraction=[0.1, 0.2]), "`accel_fraction` must have 0"),
    (lambda: MOTION.derivative(0.5, order=1.0), "`order` must be an integer"),
    (lambda: MOTION.derivative(0.5, order=True), "`order` must be an integer"),
    (lambda: from_velocity([1.0, 1.0], [0.0, 1.0], order=8.0), "`order` must be an integer"),
    (lambda: from_velocity(lambda t: t + 1j, [0.0, 1.0]), "`velocity` must return real"),
    (lambda: reparameterize(Helix(), MOTION, u0=0.0, u1=1.0, newton="yes"), "`newton`"),
    (lambda: reparameterize(Helix(), lambda t: 0 * t + 0.1j, u0=0.0, u1=1.0)(0.5),
     "`s_of_t` must return real"),
    (lambda: ArcLengthTable(Helix(), samples=50.0), "`samples` must be an integer"),
    (lambda: ArcLengthTable(Helix(), method=np.array(["chord"] * 2)), "`method`"),
    (lambda: TABLE.s(0.5, exact="yes"), "`exact` must be True or False"),
    (lambda: TABLE.u(0.5, newton=1), "`newton` must be True or False"),
    (lambda: TABLE.u(0.5, return_iterations=None), "`return_iterations`"),
    (lambda: TABLE.u(0.5, start=np.array(["linear"] * 2)), "`start`"),
    (lambda: arc_length(Helix(), 0.0, 1.0, epsrel=1e-20), "`epsrel` must be at least"),
])


def test_wrong_kinds_and_shapes_are_refused_by_name(call, message):
    with pytest.raises(ValueError, match=message):
        call()


def test_paths_still_accept_empty_input():
    assert PATH.derivative([]).shape == (0, 3)


# -- tolerances ------------------------------------------------------------------------------


@pytest.mark.parametrize("tol", [np.nan, np.inf, -1e-12, 0.0, 1 + 1j, None])
def test_a_bad_newton_tolerance_is_refused_with_or_without_newton(tol):
    for newton in (True, False):
        with pytest.raises(ValueError, match="`tol`"):
            TABLE.u(0.5, newton=newton, tol=tol)


@pytest.mark.parametrize("epsrel", [np.nan, np.inf, -1e-10, 0.0])
def test_a_bad_quadrature_tolerance_is_refused(epsrel):
    with pytest.raises(ValueError, match="`epsrel`"):
        arc_length(Helix(), 0.0, 1.0, epsrel=epsrel)
