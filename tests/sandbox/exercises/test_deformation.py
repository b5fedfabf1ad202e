"""The deformation checkers accept correct answers (written as a student would), explain the
usual wrong ones, turn a broken answer into a failing verdict, and the composition question's
key is the one the formulas give."""

import inspect
import math

import checker_contract as contract
import numpy as np
import pytest

from sandbox import exercises
from sandbox.deformation import Lattice, bend, compose, twist
from sandbox.exercises.deformation import (
    check_attenuation,
    check_bernstein_point,
    check_composition_order,
    check_twist,
)


def test_the_package_re_exports_the_checkers():
    for name in ("check_attenuation", "check_bernstein_point", "check_composition_order",
                 "check_twist"):
        assert name in exercises.__all__ and getattr(exercises, name) is globals()[name]


# -- the Bernstein sum of one lattice point ----------------------------------------------------
def B(n, i, x):
    return math.comb(n, i) * (1 - x) ** (n - i) * x**i


def bernstein_sum(s, t, u, P, degrees=None, basis=B):
    L, M, N = degrees or (n - 1 for n in P.shape[:3])
    return sum(basis(L, i, s) * basis(M, j, t) * basis(N, k, u) * P[i, j, k]
               for i in range(P.shape[0]) for j in range(P.shape[1]) for k in range(P.shape[2]))


def student_point(stu, P):
    s, t, u = stu
    return bernstein_sum(s, t, u, P)


def test_a_correct_bernstein_sum_passes():
    result = check_bernstein_point(student_point)
    assert result.passed and "25 points" in result.message, result.message
    assert repr(result).startswith("PASSED")
    assert check_bernstein_point(student_point, cases=3, seed=11).passed


def test_the_student_sum_is_an_independent_oracle_for_the_lattice():
    """The loop above agrees with the core on a deformed lattice of a general frame, and the
    undeformed grid reproduces a point: the checker's reference is the real sum."""
    rng = np.random.default_rng(5)
    lattice = Lattice([0.0, 0.0, 0.0], np.eye(3), (3, 4, 2))
    lattice.control_points = lattice.grid + rng.normal(0.0, 0.3, (3, 4, 2, 3))
    stu = rng.uniform(0, 1, (6, 3))
    expected = np.array([student_point(p, np.asarray(lattice.control_points)) for p in stu])
    np.testing.assert_allclose(lattice.deform(stu), expected, atol=1e-12)
    np.testing.assert_allclose(student_point([0.2, 0.3, 0.9], Lattice(
        [0, 0, 0], np.eye(3), (3, 3, 3)).grid), [0.2, 0.3, 0.9], atol=1e-12)


def swapped_t_u(stu, P):
    s, u, t = stu  # read as the misprinted P(s, u, t)
    return bernstein_sum(s, t, u, P)


def no_binomial(stu, P):
    return bernstein_sum(*stu, P, basis=lambda n, i, x: (1 - x) ** (n - i) * x**i)


def degree_too_high(stu, P):
    return bernstein_sum(*stu, P, degrees=P.shape[:3])


@pytest.mark.parametrize(
    "wrong, hint",
    [(swapped_t_u, "t and u are swapped"),
     (no_binomial, "binomial coefficient is missing"),
     (degree_too_high, "degree is one less than the number of control points")],
)
def test_usual_bernstein_slips_get_their_hint(wrong, hint):
    result = check_bernstein_point(wrong)
    assert not result.passed and hint in result.message, result.message
    assert "the point is" in result.message and "yours gave" in result.message
    assert repr(result).startswith("NOT YET")
    others = {"t and u are swapped", "binomial coefficient is missing", "degree is one less"}
    assert not any(h in result.message for h in others - {hint.split(" than")[0]})


def test_the_swapped_slip_message_names_the_misprint():
    assert "P(s, u, t) is a misprint for P(s, t, u)" in check_bernstein_point(swapped_t_u).message


def test_a_bernstein_sum_wrong_only_on_random_lattices_is_caught():
    def wrong_on_big_lattices(stu, P):
        out = student_point(stu, P)
        return out + 1e-3 if P.size > 3 * 40 else out  # the hand-picked lattices are small
    result = check_bernstein_point(wrong_on_big_lattices)
    assert not result.passed and "on a lattice of" in result.message


# -- a twist about z ---------------------------------------------------------------------------
def twist_with(theta_of, sign=1.0):
    def fn(points, rate):
        x, y, z = np.asarray(points, dtype=float).T
        theta = theta_of(rate, z)
        c, s = np.cos(theta), np.sin(theta)
        return np.column_stack([x * c - sign * y * s, sign * x * s + y * c, z])
    return fn


student_twist = twist_with(lambda rate, z: rate * z)


def test_a_correct_twist_passes():
    result = check_twist(student_twist)
    assert result.passed and "23 sets of points" in result.message, result.message


def test_the_twist_reference_is_the_closed_form():
    """A quarter turn at z = 0.5 for a half turn per unit length, as the formula says."""
    np.testing.assert_allclose(student_twist(np.array([[1.0, 0.0, 0.5]]), np.pi),
                               [[0.0, 1.0, 0.5]], atol=1e-15)
    pts = np.random.default_rng(2).uniform(-1, 1, (7, 3))
    np.testing.assert_allclose(student_twist(pts, 1.3), twist(pts, 1.3, axis="z"), atol=1e-14)


def test_a_twist_that_writes_into_its_input_still_passes():
    def in_place(points, rate):
        points[:] = student_twist(points, rate)
        return points
    assert check_twist(in_place).passed


@pytest.mark.parametrize(
    "wrong, hint",
    [(twist_with(lambda rate, z: rate + 0 * z), "same angle"),
     (twist_with(lambda rate, z: rate * z, sign=-1.0), "turns the wrong way"),
     (twist_with(lambda rate, z: np.deg2rad(rate) * z), "already in radians"),
     (twist_with(lambda rate, z: np.rad2deg(rate * z)), "take radians"),
     (lambda p, rate: student_twist(p, rate) * [1.0, 1.0, 2.0], "z must not change")],
)
def test_usual_twist_slips_get_their_hint(wrong, hint):
    result = check_twist(wrong)
    assert not result.passed and hint in result.message, result.message
    assert "goes to" in result.message


def test_the_constant_angle_slip_fails_where_z_is_zero():
    """A slice at z = 0 must not turn: the first failing point of the rigid turn is (1, 0, 0)."""
    message = check_twist(twist_with(lambda rate, z: rate + 0 * z)).message
    assert "rate = 3.142 the point (1, 0, 0) (row 0) goes to (1, 0, 0)" in message, message


# -- the smoothstep attenuation kernel ---------------------------------------------------------
def student_weight(distance, radius):
    x = min(distance / radius, 1.0)
    return 1 - (3 * x**2 - 2 * x**3)


def test_a_correct_attenuation_passes_written_for_numbers_or_arrays():
    result = check_attenuation(student_weight)
    assert result.passed and "48 distances" in result.message, result.message
    x = lambda d, r: np.clip(np.asarray(d) / r, 0, 1)  # noqa: E731
    assert check_attenuation(lambda d, r: 1 - 3 * x(d, r) ** 2 + 2 * x(d, r) ** 3).passed
    assert check_attenuation(lambda d, r: [student_weight(d, r)]).passed  # one number in a list


def test_the_attenuation_reference_is_the_closed_form():
    assert student_weight(0.0, 2.0) == 1.0 and student_weight(2.0, 2.0) == 0.0
    assert student_weight(3.0, 2.0) == 0.0 and student_weight(1.0, 2.0) == 0.5
    assert student_weight(0.25, 1.0) == pytest.approx(1 - 3 / 16 + 2 / 64, abs=1e-15)


def unclamped(d, r):
    x = d / r
    return 1 - (3 * x**2 - 2 * x**3)


@pytest.mark.parametrize(
    "wrong, hint",
    [(lambda d, r: max(0.0, 1 - d / r), "linear falloff"),
     (lambda d, r: 1 - d / r, "linear falloff"),
     (unclamped, "must stay 0"),
     (lambda d, r: student_weight(d, 1.0), "Divide the distance by the radius"),
     (lambda d, r: 1 - student_weight(d, r), "smoothstep itself")],
)
def test_usual_attenuation_slips_get_their_hint(wrong, hint):
    result = check_attenuation(wrong)
    assert not result.passed and hint in result.message, result.message
    assert "the weight is" in result.message


def test_the_missing_clamp_is_caught_beyond_the_radius():
    message = check_attenuation(unclamped).message
    assert "at distance 1.5 with radius 1 (x = d/r = 1.5) the weight is 0; yours gave 1." in message


def test_an_attenuation_wrong_only_on_random_cases_is_caught():
    fixed = {(0.0, 1.0), (0.25, 1.0), (1.5, 1.0), (0.5, 2.5), (1.0, 1.0), (2.5, 2.5),
             (0.3, 0.4), (1.0, 0.4)}
    assert not check_attenuation(
        lambda d, r: student_weight(d, r) + (0 if (d, r) in fixed else 1e-4)).passed


# -- broken answers: a verdict, never a traceback ----------------------------------------------
FUNCTION_CHECKERS = [
    (check_bernstein_point, student_point),
    (check_twist, student_twist),
    (check_attenuation, student_weight),
]


@pytest.mark.parametrize("checker, right", FUNCTION_CHECKERS)
@pytest.mark.parametrize(
    "broken, words",
    [(lambda *a: undefined, "raised NameError"),  # noqa: F821 - a student's typo
     (lambda *a: None, "returned None"),
     (lambda *a: "a string", "raised ValueError"),
     (lambda *a: np.zeros((2, 7)), "shape"),
     (lambda *a: 1j * np.ones(3), "complex")],
)
def test_a_broken_answer_gets_a_failing_verdict(checker, right, broken, words):
    result = checker(broken)
    assert not result.passed and words in result.message, result.message


@pytest.mark.parametrize("checker, right", FUNCTION_CHECKERS)
@pytest.mark.parametrize("bad", [np.nan, np.inf])
def test_nan_or_infinity_is_named(checker, right, bad):
    contract.assert_nan_or_infinity_is_named(checker, right, bad)


@pytest.mark.parametrize("checker, right", FUNCTION_CHECKERS)
def test_the_shape_message_says_what_to_return(checker, right):
    contract.assert_the_shape_message_says_what_to_return(checker)


@pytest.mark.parametrize("checker, right", FUNCTION_CHECKERS)
@pytest.mark.parametrize("fn", [3.0, None, "my_function"])
def test_something_that_is_not_a_function_is_refused_by_name(checker, right, fn):
    contract.assert_a_non_function_is_refused_by_name(checker, fn)


@pytest.mark.parametrize("checker, right", FUNCTION_CHECKERS)
def test_the_case_count_and_seed_are_checked(checker, right):
    contract.assert_the_case_count_and_seed_are_checked(checker, right)


# -- composition order -------------------------------------------------------------------------
P = np.array([[0.0, 1.0, 0.0]])
TWIST_Y = lambda p: twist(p, np.pi / 2, axis="y")  # noqa: E731
BEND = lambda p: bend(p, np.pi / 2)  # noqa: E731


def test_the_printed_options_are_the_two_orders_by_hand_and_by_the_core():
    """The twist leaves the axis point alone, the bend puts y = 1 on the quarter circle of
    radius 2/π: (0, 2/π, 2/π). Bent first, that point is turned about y by π/2 · 2/π = 1."""
    r = 2 / np.pi
    twist_first, bend_first = [0.0, r, r], [r * np.sin(1.0), r, r * np.cos(1.0)]
    np.testing.assert_allclose(compose([TWIST_Y, BEND])(P)[0], twist_first, atol=1e-12)
    np.testing.assert_allclose(compose([BEND, TWIST_Y])(P)[0], bend_first, atol=1e-12)
    doc = inspect.getdoc(check_composition_order)
    shown = lambda v: "(" + ", ".join(f"{x:.3f}" for x in v) + ")"  # noqa: E731
    assert f"(a) {shown(bend_first)}" in doc and f"(b) {shown(twist_first)}" in doc, doc
    assert "(c) the same point in both orders" in doc


@pytest.mark.parametrize("answer", ["b", "B", " b ", "(b)"])
def test_the_right_answer_passes(answer):
    result = check_composition_order(answer)
    assert result.passed and "twist then bend" in result.message


@pytest.mark.parametrize("answer, words", [("a", "bend then twist"), ("c", "the order matters")])
def test_a_wrong_answer_is_explained(answer, words):
    result = check_composition_order(answer)
    assert not result.passed and words in result.message, result.message


@pytest.mark.parametrize("answer", [2, None, "d", "", "ab", ["b"]])
def test_an_answer_that_is_not_a_letter_is_refused_with_a_verdict(answer):
    result = check_composition_order(answer)
    assert not result.passed and 'one letter as a string, "a", "b" or "c"' in result.message
