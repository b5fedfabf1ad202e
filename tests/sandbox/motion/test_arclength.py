"""Tests for sandbox.motion.arclength: closed-form lengths, round trips, derivatives, oracles, errors."""

import warnings

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy import integrate

from sandbox.motion import arc_length, ArcLengthTable, ConvergenceWarning
from sandbox.motion.arclength import MAX_SAMPLES
from sandbox.motion import CircleArc, CubicBezier, Helix


class Bezier(CubicBezier):
    """The default control points: speed 3/2 (1 + (1-2u)^2), so s(u) in closed form below."""

    def s(self, u):
        u = np.asarray(u, dtype=float)
        return 1.5 * u + (1 - (1 - 2 * u) ** 3) / 4


class Wiggle:
    """A 3-D curve with no closed-form length (the independent check is scipy's quad)."""

    def __call__(self, u):
        u = np.asarray(u, dtype=float)
        return np.stack([u, np.sin(3 * u), 0.3 * u**3], axis=-1)

    def derivative(self, u):
        u = np.asarray(u, dtype=float)
        return np.stack([1 + 0 * u, 3 * np.cos(3 * u), 0.9 * u**2], axis=-1)


class Scalar:
    """A 1-D curve f(u) = u^3 - u on [1, 2] (returns shape (m,), not (m, d))."""

    def __call__(self, u):
        return np.asarray(u, dtype=float) ** 3 - u

    def derivative(self, u):
        return 3 * np.asarray(u, dtype=float) ** 2 - 1


class Still:
    def __call__(self, u):
        return np.zeros((np.size(u), 3)) + 1.0

    def derivative(self, u):
        return np.zeros((np.size(u), 3))


CURVES = [(Helix(), 0.0, 4 * np.pi), (CircleArc(), 0.0, 1.0), (Bezier(), 0.0, 1.0)]
IDS = ["helix", "circle-arc", "bezier"]


# -- (a) reference values ---------------------------------------------------------------

def test_bezier_closed_form_is_right():
    # the test's own closed form, checked against scipy's quad independently of the module
    speed = lambda u: np.linalg.norm(Bezier().derivative(np.array([u]))[0])  # noqa: E731
    assert integrate.quad(speed, 0, 1, epsabs=0, epsrel=1e-13)[0] == pytest.approx(2.0, rel=1e-13)
    assert Bezier().s(1.0) == 2.0


@pytest.mark.parametrize("curve, u0, u1", CURVES, ids=IDS)
def test_lengths_match_closed_forms(curve, u0, u1):
    exact = float(curve.s(u1) - curve.s(u0))
    assert arc_length(curve, u0, u1) == pytest.approx(exact, rel=1e-12)
    assert ArcLengthTable(curve, u0, u1, 200).length == pytest.approx(exact, rel=1e-12)


def test_reference_numbers():
    assert arc_length(Helix(2.0, 0.5), 0, 4 * np.pi) == pytest.approx(4 * np.pi * np.sqrt(4.25), rel=1e-13)
    assert arc_length(CircleArc(1.5, 2.0), 0, 1) == pytest.approx(3.0, rel=1e-13)
    assert arc_length(Bezier(), 0, 1) == pytest.approx(2.0, rel=1e-13)
    assert ArcLengthTable(Bezier(), samples=50).length == pytest.approx(2.0, rel=1e-14)


def test_table_matches_quad_on_a_curve_without_closed_form():
    curve = Wiggle()
    quad = integrate.quad(lambda u: np.linalg.norm(curve.derivative(np.array([u]))[0]),
                          0, 2, epsabs=0, epsrel=1e-13, limit=200)[0]
    assert ArcLengthTable(curve, 0, 2, 500).length == pytest.approx(quad, rel=1e-12)
    assert arc_length(curve, 0, 2) == pytest.approx(quad, rel=1e-12)


def test_chord_table_is_short_by_order_h_squared():
    errors = []
    for n in (50, 100, 200, 400):
        table = ArcLengthTable(Bezier(), samples=n, method="chord")
        errors.append(2.0 - table.length)
    assert all(e > 0 for e in errors)  # a polyline inscribed in a curve is shorter
    ratios = np.array(errors[:-1]) / np.array(errors[1:])
    np.testing.assert_allclose(ratios, 4.0, rtol=0.05)


def test_scalar_curve_length():
    # |f'| integrates to f(2) - f(1) = 6 - 0 since f is increasing on [1, 2]
    assert ArcLengthTable(Scalar(), 1.0, 2.0, 20).length == pytest.approx(6.0, rel=1e-14)
    assert arc_length(Scalar(), 1.0, 2.0) == pytest.approx(6.0, rel=1e-13)


def test_breakpoints_keep_a_kinked_curve_exact():
    class Kinked:  # |u| on [-1, 2]: length 3, speed jumps at u = 0
        def __call__(self, u):
            return np.abs(np.asarray(u, dtype=float))

        def derivative(self, u):
            return np.sign(np.asarray(u, dtype=float))

    table = ArcLengthTable(Kinked(), -1.0, 2.0, 9, order=2, breakpoints=[0.0])
    assert 0.0 in table.u_nodes and table.u_nodes.shape == (10,)
    assert table.length == pytest.approx(3.0, rel=1e-15)
    assert arc_length(Kinked(), -1.0, 2.0, breakpoints=[0.0]) == pytest.approx(3.0, rel=1e-13)


# -- (b) round trips and properties -------------------------------------------------------

@pytest.mark.parametrize("curve, u0, u1", CURVES, ids=IDS)
@given(frac=st.lists(st.floats(0.0, 1.0), min_size=1, max_size=20))
def test_round_trip_u_of_s_of_u(curve, u0, u1, frac):
    table = ArcLengthTable(curve, u0, u1, 300)
    u = u0 + np.array(frac) * (u1 - u0)
    # the table's own interpolants are exact inverses
    np.testing.assert_allclose(table.u(table.s(u)), u, atol=1e-12 * (u1 - u0))
    # and so are the quadrature s(u) and the Newton-refined u(s), judged in arc length
    # (u(s) is ill-conditioned where the speed vanishes, at u = 0 on the circle arc) and in u
    back = table.u(table.s(u, exact=True), newton=True)
    np.testing.assert_allclose(curve.s(back), curve.s(u), atol=1e-11 * table.length)
    fast = np.linalg.norm(curve.derivative(u), axis=-1) > 1e-3
    np.testing.assert_allclose(back[fast], u[fast], atol=1e-10 * (u1 - u0))


@pytest.mark.parametrize("curve, u0, u1", CURVES, ids=IDS)
def test_newton_reaches_the_true_arc_length(curve, u0, u1):
    table = ArcLengthTable(curve, u0, u1, 1000)
    s = np.random.default_rng(7).uniform(0, table.length, 5000)
    u, iterations = table.u(s, newton=True, tol=1e-12, return_iterations=True)
    rel = np.abs(curve.s(u) - s) / table.length  # judged by the closed form, not the module
    assert rel.max() < 1e-9
    assert iterations.max() <= 4
    # from the textbook's linear guess as well
    u, iterations = table.u(s, newton=True, start="linear", return_iterations=True)
    assert np.abs(curve.s(u) - s).max() / table.length < 1e-9 and iterations.max() <= 4
    if not isinstance(curve, Helix):  # s(u) is linear on a helix: the table alone is exact
        rel_guess = np.abs(curve.s(table.u(s)) - s) / table.length
        assert rel_guess.max() > 1e-8  # the table guess alone is much worse: Newton did work


def test_quadratic_start_handles_a_curve_starting_at_rest():
    # CircleArc has zero speed at u = 0 (theta = angle u^2): Newton from the linear guess
    # only halves its error per step near there, the quadratic start is exact.
    curve = CircleArc()
    table = ArcLengthTable(curve, 0, 1, 300)
    s = np.concatenate([np.geomspace(1e-14, 1e-2, 40), np.linspace(0, table.length, 200)])
    u, iterations = table.u(s, newton=True, return_iterations=True)
    assert np.abs(curve.s(u) - s).max() / table.length < 1e-12
    assert iterations.max() == 0  # s(u) = 3 u^2 is quadratic: the start is already the root
    with pytest.warns(ConvergenceWarning):
        table.u(s, newton=True, start="linear")
    u, iterations = table.u(s, newton=True, start="linear", max_iter=40, return_iterations=True)
    assert iterations.max() > 4 and np.abs(curve.s(u) - s).max() / table.length < 1e-12


def test_newton_from_a_chord_table_also_converges():
    table = ArcLengthTable(Bezier(), samples=100, method="chord")
    s = np.linspace(0, table.length, 301)
    u, it = table.u(s, newton=True, max_iter=6, return_iterations=True)
    np.testing.assert_allclose(Bezier().s(u), s, atol=1e-11)


def test_table_shapes_and_monotone():
    table = ArcLengthTable(Helix(), 0, 1, 64)
    assert table.u_nodes.shape == table.s_nodes.shape == (64,)
    assert np.all(np.diff(table.s_nodes) > 0)
    assert table.s(np.zeros((2, 3))).shape == (2, 3)
    assert table.u(np.full((4, 1), 0.5)).shape == (4, 1)
    u, it = table.u(0.5, newton=True, return_iterations=True)
    assert np.shape(u) == () and it.dtype.kind == "i"
    assert table.u(0.0) == 0.0 and table.u(table.length) == 1.0
    with pytest.raises(ValueError):
        table.s_nodes[0] = 1.0  # read-only


def test_interval_bracketing_ties_are_consistent():
    # a curve that stops for a while (zero speed on [0.4, 0.6]) gives equal table entries
    class Pause:
        def __call__(self, u):
            u = np.asarray(u, dtype=float)
            return np.clip(u, None, 0.4) + np.clip(u - 0.6, 0, None)

        def derivative(self, u):
            u = np.asarray(u, dtype=float)
            return ((u < 0.4) | (u > 0.6)).astype(float)

    table = ArcLengthTable(Pause(), 0, 1, 11, order=1)
    assert table.length == pytest.approx(0.8)
    u = table.u([0.1, 0.4, 0.5], newton=True)
    assert np.all(np.isfinite(u))
    np.testing.assert_allclose(Pause()(u), [0.1, 0.4, 0.5], atol=1e-12)


# -- (c) finite differences ---------------------------------------------------------------

@pytest.mark.parametrize("curve, u0, u1", CURVES[1:], ids=IDS[1:])
def test_ds_du_is_the_speed(curve, u0, u1):
    table = ArcLengthTable(curve, u0, u1, 400)
    u = np.random.default_rng(8).uniform(u0 + 0.01, u1 - 0.01, 50)
    h = 1e-6
    fd = (table.s(u + h, exact=True) - table.s(u - h, exact=True)) / (2 * h)
    speed = np.linalg.norm(curve.derivative(u), axis=-1)
    np.testing.assert_allclose(fd, speed, rtol=1e-7)
    # and du/ds of the refined inverse is 1 / speed
    s = table.s(u, exact=True)
    du = (table.u(s + h, newton=True) - table.u(s - h, newton=True)) / (2 * h)
    np.testing.assert_allclose(du, 1 / speed, rtol=1e-6)


# -- (d) slow obvious oracles ------------------------------------------------------------

def _bisection_u(table_u, table_s, s):
    """Per-value bisection in the table, then linear interpolation (plain Python)."""
    u_list, s_list = table_u.tolist(), table_s.tolist()
    out = []
    for target in s:
        lo, hi = 0, len(s_list) - 1
        while hi - lo > 1:
            mid = (lo + hi) // 2
            if s_list[mid] <= target:
                lo = mid
            else:
                hi = mid
        frac = (target - s_list[lo]) / (s_list[hi] - s_list[lo])
        out.append(u_list[lo] + frac * (u_list[hi] - u_list[lo]))
    return np.array(out)


def test_u_of_s_matches_a_bisection_oracle():
    table = ArcLengthTable(Wiggle(), 0, 2, 257)
    s = np.random.default_rng(9).uniform(0, table.length, 2000)
    np.testing.assert_allclose(table.u(s), _bisection_u(table.u_nodes, table.s_nodes, s), atol=1e-13)


def test_chord_table_matches_a_loop():
    curve = Helix()
    table = ArcLengthTable(curve, 0, 3, 40, method="chord")
    total, expected = 0.0, [0.0]
    for a, b in zip(np.linspace(0, 3, 40)[:-1], np.linspace(0, 3, 40)[1:]):
        total += float(np.linalg.norm(curve(np.array([b]))[0] - curve(np.array([a]))[0]))
        expected.append(total)
    np.testing.assert_allclose(table.s_nodes, expected, rtol=1e-14)


def test_table_nodes_match_quad_per_interval():
    curve = Wiggle()
    table = ArcLengthTable(curve, 0, 2, 33)
    speed = lambda u: np.linalg.norm(curve.derivative(np.array([u]))[0])  # noqa: E731
    quad = [integrate.quad(speed, 0, u, epsabs=0, epsrel=1e-13)[0] for u in table.u_nodes]
    np.testing.assert_allclose(table.s_nodes, quad, rtol=1e-12, atol=1e-14)


# -- warnings and bad input -------------------------------------------------------------

def test_newton_warns_when_max_iter_is_too_small():
    table = ArcLengthTable(Bezier(), samples=2)
    with pytest.warns(ConvergenceWarning, match="max_iter=1") as record:
        table.u(np.linspace(0.1, 1.9, 20), newton=True, max_iter=1, tol=1e-15)
    assert record[0].filename == __file__  # stacklevel=2 points at the caller
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        table.u(np.linspace(0.1, 1.9, 20), newton=True, max_iter=8)


def test_zero_length_curve():
    with pytest.raises(ValueError, match="`curve` has zero length on"):
        ArcLengthTable(Still(), 0, 1, 10)
    with pytest.raises(ValueError, match="`curve` has zero length"):
        ArcLengthTable(Still(), 0, 1, 10, method="chord")


@pytest.mark.parametrize("s, word", [(2.0 + 1e-9, "beyond the curve length"), (-1e-12, "negative")])
def test_s_outside_the_length(s, word):
    table = ArcLengthTable(Bezier(), samples=10)
    with pytest.raises(ValueError, match=rf"`s` must lie in \[0, length\].*{word}"):
        table.u([0.5, s])
    with pytest.raises(ValueError, match="`s` must be finite"):
        table.u(np.nan)


@pytest.mark.parametrize("samples", [0, -3, 1, 2.5, 10.0, True, "10"])
def test_bad_table_size(samples):
    with pytest.raises(ValueError, match=r"`samples` must be an integer >= 2; got"):
        ArcLengthTable(Bezier(), 0, 1, samples)


def test_table_size_limit():
    with pytest.raises(ValueError, match=r"`samples` = .* exceeds the limit .*MAX_SAMPLES"):
        ArcLengthTable(Bezier(), 0, 1, MAX_SAMPLES + 1)


@pytest.mark.parametrize("u0, u1", [(1.0, 1.0), (2.0, 1.0)])
def test_interval_must_increase(u0, u1):
    with pytest.raises(ValueError, match="`u1` must be greater than `u0`"):
        ArcLengthTable(Bezier(), u0, u1)
    with pytest.raises(ValueError, match="`u1` must be greater than `u0`"):
        arc_length(Bezier(), u0, u1)


def test_u_outside_the_interval():
    with pytest.raises(ValueError, match=r"`u` must lie in \[0, 1\]; got 1.5"):
        ArcLengthTable(Bezier(), 0, 1, 10).s([0.2, 1.5])


def test_bad_options():
    with pytest.raises(ValueError, match="`method` must be one of"):
        ArcLengthTable(Bezier(), method="simpson")
    with pytest.raises(ValueError, match="`order` must be an integer >= 1"):
        ArcLengthTable(Bezier(), order=0)
    table = ArcLengthTable(Bezier(), samples=10)
    with pytest.raises(ValueError, match="`tol` must be a finite positive number"):
        table.u(1.0, newton=True, tol=0)
    with pytest.raises(ValueError, match="`max_iter` must be an integer >= 0"):
        table.u(1.0, newton=True, max_iter=-1)
    with pytest.raises(ValueError, match="`start` must be one of 'quadratic', 'linear'"):
        table.u(1.0, newton=True, start="cubic")


def test_curve_protocol_errors():
    with pytest.raises(TypeError, match="`curve` must be callable"):
        ArcLengthTable(42)
    with pytest.raises(TypeError, match="`curve` must have a method derivative"):
        ArcLengthTable(lambda u: np.stack([u, u], -1))
    with pytest.raises(TypeError, match="derivative"):
        arc_length(lambda u: u, 0, 1)
    chord_only = ArcLengthTable(lambda u: np.stack([u, u], -1), samples=5, method="chord")
    assert chord_only.length == pytest.approx(np.sqrt(2))
    with pytest.raises(TypeError, match="derivative"):
        chord_only.u(0.5, newton=True)

    class WrongShape(Bezier):
        def derivative(self, u):
            return np.ones((3, 3))

    with pytest.raises(ValueError, match=r"`curve.derivative` must return shape"):
        ArcLengthTable(WrongShape(), samples=5)

    class Blows(Bezier):
        def derivative(self, u):
            return np.where(np.asarray(u)[:, None] > 0.5, np.nan, 1.0) + np.zeros((np.size(u), 2))

    with pytest.raises(ValueError, match=r"`curve.derivative` must be finite; .* at u = 0.5"):
        ArcLengthTable(Blows(), samples=5)


def test_quadrature_in_blocks_equals_one_block(monkeypatch):
    """The table's quadrature goes in blocks of bounded temporaries: the same lengths whether
    each block holds one interval or all of them (to rounding: the weighted sums of a block
    are one matrix product, whose summation order may depend on its size)."""
    from sandbox.motion import arclength

    whole = ArcLengthTable(Wiggle(), 0.0, 2.0, 500)
    monkeypatch.setattr(arclength, "_BLOCK_BUDGET", 1)  # one interval a block
    pieces = ArcLengthTable(Wiggle(), 0.0, 2.0, 500)
    np.testing.assert_allclose(pieces.s_nodes, whole.s_nodes, rtol=1e-14, atol=0)
    s = np.linspace(0.0, min(whole.length, pieces.length), 101)
    np.testing.assert_allclose(pieces.u(s, newton=True), whole.u(s, newton=True), rtol=1e-13)
