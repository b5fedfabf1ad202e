"""The rotations checkers accept correct answers (written as a student would) and explain
the usual wrong ones."""

import math

import numpy as np
import pytest

from sandbox.exercises.rotations import check_quat_multiply, check_slerp
from sandbox.rotations import quat_multiply
from sandbox.rotations import quat_nlerp, quat_slerp


# -- quaternion product -----------------------------------------------------------------------
def student_product(q1, q2):
    """The chapter's formula, written out with numpy."""
    s1, v1, s2, v2 = q1[0], q1[1:], q2[0], q2[1:]
    return np.concatenate([[s1 * s2 - v1 @ v2], s1 * v2 + s2 * v1 + np.cross(v1, v2)])


def test_correct_products_pass():
    assert check_quat_multiply(student_product).passed
    result = check_quat_multiply(quat_multiply)
    assert result.passed and "i j = k" in result.message
    assert "PASSED" in repr(result)


@pytest.mark.parametrize(
    "wrong, hint",
    [
        (lambda a, b: student_product(b, a), "not commutative"),
        (lambda a, b: np.concatenate([[a[0] * b[0] + a[1:] @ b[1:]],
                                      a[0] * b[1:] + b[0] * a[1:] + np.cross(a[1:], b[1:])]),
         "minus the dot product"),
        (lambda a, b: np.concatenate([[a[0] * b[0] - a[1:] @ b[1:]], a[0] * b[1:] + b[0] * a[1:]]),
         "cross product"),
        (lambda a, b: a * b, "component by component"),
    ],
)
def test_usual_product_slips_get_a_hint(wrong, hint):
    result = check_quat_multiply(wrong)
    assert not result.passed
    assert hint in result.message and "expected" in result.message
    assert "NOT YET" in repr(result)


def test_the_first_basis_failure_is_named():
    result = check_quat_multiply(lambda a, b: student_product(b, a))
    assert "case 1 (i j)" in result.message  # i i = -1 is symmetric; i j is the first to fail


def test_product_shape_and_exceptions_are_explained():
    assert "shape (4,)" in check_quat_multiply(lambda a, b: np.zeros(3)).message
    result = check_quat_multiply(lambda a, b: a @ b @ c)  # noqa: F821 - a student's NameError
    assert not result.passed and "NameError" in result.message


def test_product_checker_does_not_let_the_student_mutate_its_cases():
    def mutating(a, b):
        out = student_product(a, b)
        a[:] = 0.0
        return out

    assert check_quat_multiply(mutating).passed


# -- slerp ---------------------------------------------------------------------------------
def student_slerp(q0, q1, t):
    """A careful student's slerp in plain Python: shortest path, clipped dot, small angles."""
    dot = sum(a * b for a, b in zip(q0, q1))
    if dot < 0:
        q1, dot = [-b for b in q1], -dot
    theta = math.acos(min(dot, 1.0))
    if theta < 1e-8:
        blend = [(1 - t) * a + t * b for a, b in zip(q0, q1)]
        norm = math.sqrt(sum(c * c for c in blend))
        return [c / norm for c in blend]
    w0, w1 = math.sin((1 - t) * theta) / math.sin(theta), math.sin(t * theta) / math.sin(theta)
    return [w0 * a + w1 * b for a, b in zip(q0, q1)]


def test_correct_slerps_pass():
    assert check_slerp(student_slerp).passed
    assert check_slerp(lambda q0, q1, t: quat_slerp(q0, q1, t)).passed


def test_the_other_sign_is_the_same_rotation():
    result = check_slerp(lambda q0, q1, t: -quat_slerp(q0, q1, t))
    assert result.passed, result.message


def test_nlerp_is_recognised():
    result = check_slerp(lambda q0, q1, t: quat_nlerp(q0, q1, t))
    assert not result.passed and "That is nlerp" in result.message


def test_missing_shortest_path_is_recognised():
    result = check_slerp(lambda q0, q1, t: quat_slerp(q0, q1, t, shortest=False))
    assert not result.passed and "long way round" in result.message


def naive_slerp(q0, q1, t):
    """Right formula in plain Python, no care for θ = 0."""
    dot = sum(a * b for a, b in zip(q0, q1))
    if dot < 0:
        q1, dot = [-b for b in q1], -dot
    theta = math.acos(min(dot, 1.0))
    w0, w1 = math.sin((1 - t) * theta) / math.sin(theta), math.sin(t * theta) / math.sin(theta)
    return [w0 * a + w1 * b for a, b in zip(q0, q1)]


def test_division_by_sin_zero_is_explained():
    result = check_slerp(naive_slerp)
    assert not result.passed
    assert "ZeroDivisionError" in result.message and "normalised linear blend" in result.message

    def numpy_naive(q0, q1, t):  # the same with numpy: NaN instead of an exception
        if q0 @ q1 < 0:
            q1 = -q1
        theta = np.arccos(min(q0 @ q1, 1.0))
        with np.errstate(all="ignore"):
            return (np.sin((1 - t) * theta) * q0 + np.sin(t * theta) * q1) / np.sin(theta)

    result = check_slerp(numpy_naive)
    assert not result.passed and "nan" in result.message and "sin θ is tiny" in result.message


def test_nan_from_an_unclipped_dot_product_is_explained():
    def unclipped(q0, q1, t):
        q0, q1 = np.asarray(q0), np.asarray(q1)
        if q0 @ q1 < 0:
            q1 = -q1
        with np.errstate(all="ignore"):
            theta = np.arccos(q0 @ q1 * (1 + 1e-15))  # rounding pushed just above 1
            return (np.sin((1 - t) * theta) * q0 + np.sin(t * theta) * q1) / np.sin(theta)

    result = check_slerp(unclipped)
    assert not result.passed and "clip q0 · q1" in result.message


def test_slerp_shape_is_explained():
    result = check_slerp(lambda q0, q1, t: np.zeros((2, 4)))
    assert not result.passed and "shape (4,)" in result.message


def test_checkers_are_deterministic_and_seeded():
    wrong = lambda q0, q1, t: quat_nlerp(q0, q1, t)  # noqa: E731
    assert check_slerp(wrong).message == check_slerp(wrong).message
    assert check_slerp(wrong, seed=1).passed is False
