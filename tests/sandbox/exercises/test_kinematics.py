"""The kinematics checkers accept correct answers (written as a student would) and explain
the usual wrong ones."""

import numpy as np
import pytest

from sandbox.exercises.kinematics import (
    check_blend_vertex,
    check_fk_two_link,
    check_jacobian_column,
)


# -- two-link forward kinematics ----------------------------------------------------------------
def student_fk(t1, t2, l1, l2):
    return np.array([l1 * np.cos(t1) + l2 * np.cos(t1 + t2), l1 * np.sin(t1) + l2 * np.sin(t1 + t2)])


def test_correct_fk_passes_with_two_or_three_components():
    result = check_fk_two_link(student_fk)
    assert result.passed and "34 poses" in result.message
    assert check_fk_two_link(lambda *a: np.r_[student_fk(*a), 0.0]).passed


@pytest.mark.parametrize(
    "wrong, hint",
    [
        (lambda t1, t2, l1, l2: [l1 * np.cos(t1) + l2 * np.cos(t2), l1 * np.sin(t1) + l2 * np.sin(t2)],
         "relative to the first link"),
        (lambda t1, t2, l1, l2: student_fk(t1, t2, l1, l2)[::-1], "swapped: x uses cos"),
        (lambda t1, t2, l1, l2: student_fk(np.deg2rad(t1), np.deg2rad(t2), l1, l2), "already in radians"),
        (lambda t1, t2, l1, l2: student_fk(t1, t2, l2, l1), "link lengths are swapped"),
    ],
)
def test_usual_fk_slips_get_a_hint(wrong, hint):
    result = check_fk_two_link(wrong)
    assert not result.passed and hint in result.message, result.message
    assert "the tip is at" in result.message


def test_fk_shape_and_exceptions_are_explained():
    assert "shape" in check_fk_two_link(lambda *a: np.zeros(4)).message
    result = check_fk_two_link(lambda *a: undefined)  # noqa: F821 - a student's NameError
    assert not result.passed and "NameError" in result.message


def test_a_wrong_answer_on_random_poses_only_is_caught():
    def wrong_when_far(t1, t2, l1, l2):  # right on the hand-picked poses, wrong elsewhere
        out = student_fk(t1, t2, l1, l2)
        return out if abs(l1 - 1.0) < 1e-12 else out + 1e-3
    assert not check_fk_two_link(wrong_when_far).passed


# -- one Jacobian column ---------------------------------------------------------------------------
def student_column(axis, joint, effector):
    return np.cross(axis, effector - joint)


def test_correct_column_passes():
    result = check_jacobian_column(student_column)
    assert result.passed and "25 joints" in result.message


@pytest.mark.parametrize(
    "wrong, hint",
    [
        (lambda a, p, x: np.cross(x - p, a), "sign is flipped"),
        (lambda a, p, x: np.cross(a, x), "effector − joint"),
        (lambda a, p, x: x - p, "cross product with the axis"),
    ],
)
def test_usual_column_slips_get_a_hint(wrong, hint):
    result = check_jacobian_column(wrong)
    assert not result.passed and hint in result.message, result.message


def test_column_checker_against_finite_differences_of_its_own_cases():
    """The reference the checker uses is a real derivative: a finite-difference column of the
    same chain matches student_column, so a checker bug cannot pass a wrong formula."""
    from sandbox.kinematics import forward_kinematics
    from sandbox.kinematics import serial_chain
    chain = serial_chain([0.6, 0.5, 0.4, 0.3], axes="alternate")
    pose = np.random.default_rng(3).uniform(-1.5, 1.5, 4)
    W = forward_kinematics(chain, pose)
    for k in range(4):
        h = 1e-6
        step = np.zeros(4)
        step[k] = h
        fd = (forward_kinematics(chain, pose + step)[-1, :3, 3]
              - forward_kinematics(chain, pose - step)[-1, :3, 3]) / (2 * h)
        axis = W[k, :3, :3] @ chain.axes[k]
        np.testing.assert_allclose(student_column(axis, W[k, :3, 3], W[-1, :3, 3]), fd, atol=1e-8)


def test_column_shape_is_explained():
    assert "shape (3,)" in check_jacobian_column(lambda a, p, x: np.zeros(2)).message


# -- one smoothly skinned vertex -------------------------------------------------------------------
def student_blend(v, w, M):
    return sum(wi * (Mi @ np.append(v, 1.0))[:3] for wi, Mi in zip(w, M))


def test_correct_blend_passes():
    result = check_blend_vertex(student_blend)
    assert result.passed and "25 cases" in result.message


@pytest.mark.parametrize(
    "wrong, hint",
    [
        (lambda v, w, M: sum(wi * (Mi[:3, :3] @ v) for wi, Mi in zip(w, M)), "translation is missing"),
        (lambda v, w, M: sum((Mi @ np.append(v, 1.0))[:3] for Mi in M) / len(M), "weighted by w_i"),
        (lambda v, w, M: student_blend(v, w / np.sum(w), M), "as given"),
    ],
)
def test_usual_blend_slips_get_a_hint(wrong, hint):
    result = check_blend_vertex(wrong)
    assert not result.passed and hint in result.message, result.message


def test_blend_oracle_is_the_rigid_transform_for_one_joint():
    """With one influence of weight 1 the reference is that joint's rigid transform, so the
    checker's reference cannot be a wrong formula that happens to agree with itself."""
    assert not check_blend_vertex(lambda v, w, M: v).passed
    assert "shape (3,)" in check_blend_vertex(lambda v, w, M: np.zeros(4)).message
