"""The motion capture checkers accept correct answers (written as a student would), explain
the usual wrong ones, and turn a broken answer into a failing verdict."""

import checker_contract as contract
import numpy as np
import pytest

from sandbox import exercises
from sandbox.exercises.mocap import (
    check_crossfade,
    check_foot_contacts,
    check_joint_centre,
    check_triangulation,
)
from sandbox.mocap import (
    foot_contacts,
    joint_centres_from_pairs,
    look_at_camera,
    skin_markers,
    triangulate,
    walk,
)
from sandbox.rotations import quat_from_axis_angle, quat_slerp, random_quat
from tests.quaternions import assert_quat_close


def test_the_package_re_exports_the_checkers():
    for name in ("check_crossfade", "check_foot_contacts", "check_joint_centre",
                 "check_triangulation"):
        assert name in exercises.__all__ and getattr(exercises, name) is globals()[name]


# -- two-view triangulation --------------------------------------------------------------------
def rays_midpoint(camera_a, camera_b, pixel_a, pixel_b, direction=None, origin=None):
    """The midpoint of the shortest segment between the two viewing rays (a student's way)."""
    direction = direction or (lambda cam, u, v: cam.R.T @ np.linalg.solve(cam.K, [u, v, 1.0]))
    origin = origin or (lambda cam: cam.center)
    (c1, c2) = origin(camera_a), origin(camera_b)
    d1, d2 = direction(camera_a, *pixel_a), direction(camera_b, *pixel_b)
    s1, s2 = np.linalg.lstsq(np.c_[d1, -d2], c2 - c1, rcond=None)[0]
    return (c1 + s1 * d1 + c2 + s2 * d2) / 2


def pixel_dlt(camera_a, camera_b, pixel_a, pixel_b):
    """Hartley and Zisserman's DLT in pixels: another right answer, with other weights."""
    rows = []
    for cam, (u, v) in ((camera_a, pixel_a), (camera_b, pixel_b)):
        P = cam.projection_matrix
        rows += [u * P[2] - P[0], v * P[2] - P[1]]
    X = np.linalg.svd(np.array(rows))[2][-1]
    return X[:3] / X[3]


def test_right_triangulations_pass():
    for right in (rays_midpoint, pixel_dlt):
        result = check_triangulation(right)
        assert result.passed and "23 markers (11 of them with noisy pixels)" in result.message, \
            result.message
    assert check_triangulation(rays_midpoint, cases=5, seed=9).passed


def test_the_student_midpoint_is_an_independent_oracle_for_the_core():
    """Noise-free pixels: the rays meet at the marker, for the loop and for the core."""
    a = look_at_camera([0.0, 1.2, 4.0], [0.0, 1.0, 0.0])
    b = look_at_camera([3.5, 1.8, 0.5], [0.0, 1.0, 0.0], focal=650.0)
    X = np.array([0.3, 1.4, -0.2])
    pa, pb = a.project(X), b.project(X)
    np.testing.assert_allclose(rays_midpoint(a, b, pa, pb), X, atol=1e-12)
    np.testing.assert_allclose(triangulate([a, b], np.stack([pa, pb])).points, X, atol=1e-12)


@pytest.mark.parametrize(
    "wrong, hint",
    [(lambda a, b, pa, pb: rays_midpoint(
        a, b, pa, pb, direction=lambda c, u, v: c.R.T @ (c.K @ [u, v, 1.0])), "K where K^-1"),
     (lambda a, b, pa, pb: rays_midpoint(a, b, pa[::-1], pb[::-1]), "u and v are swapped"),
     (lambda a, b, pa, pb: pixel_dlt(a, b, pa[::-1], pb[::-1]), "u and v are swapped"),
     (lambda a, b, pa, pb: (a.center + b.center) / 2, "midpoint of the two cameras' centres"),
     (lambda a, b, pa, pb: rays_midpoint(
         a, b, pa, pb, direction=lambda c, u, v: c.R @ np.linalg.solve(c.K, [u, v, 1.0])),
      "with R^T"),
     (lambda a, b, pa, pb: rays_midpoint(a, b, pa, pb, origin=lambda c: c.t), "not at t")],
)
def test_usual_triangulation_slips_get_their_hint(wrong, hint):
    result = check_triangulation(wrong)
    assert not result.passed and hint in result.message, result.message
    assert "the marker is at" in result.message and "yours gave" in result.message


def test_a_homogeneous_point_is_told_to_divide():
    def homogeneous(a, b, pa, pb):
        return np.append(rays_midpoint(a, b, pa, pb), 1.0) * 2.0
    message = check_triangulation(homogeneous).message
    assert "got shape (4,)" in message and "divide a homogeneous (x, y, z, w) by w" in message


def test_a_point_off_only_with_noise_is_judged_by_its_reprojection():
    def one_ray_only(a, b, pa, pb):  # right without noise, then trusts camera a alone
        exact = rays_midpoint(a, b, pa, pb)
        return exact if np.allclose(pixel_dlt(a, b, pa, pb), exact, atol=1e-9) else \
            a.center + (exact - a.center) * 1.02
    message = check_triangulation(one_ray_only).message
    assert "noisy, 0.5 px" in message and "reprojects" in message, message


def test_a_point_behind_the_cameras_fails_the_noisy_case():
    def mirrored_when_noisy(a, b, pa, pb):
        exact = rays_midpoint(a, b, pa, pb)
        return exact if np.allclose(pixel_dlt(a, b, pa, pb), exact, atol=1e-9) else \
            2 * a.center - exact
    assert "behind a camera" in check_triangulation(mirrored_when_noisy).message


# -- a joint centre from two markers -----------------------------------------------------------
def midpoint(front, back):
    return (front + back) / 2


def test_a_right_joint_centre_passes():
    result = check_joint_centre(midpoint)
    assert result.passed and "26 marker pairs" in result.message, result.message
    assert check_joint_centre(lambda f, b: 0.5 * f + 0.5 * b, cases=2, seed=3).passed


def test_the_midpoint_is_the_walks_true_joint_centre():
    """Symmetric markers without noise: the midpoint is the joint itself."""
    perf = walk(n_steps=1, frame_time=0.05)
    markers, layout = skin_markers(perf)
    for k, joint in enumerate(layout.centres):
        a, b = layout.pairs[k]
        np.testing.assert_allclose(midpoint(markers[:, a], markers[:, b]),
                                   perf.joint_positions([joint])[:, 0], atol=1e-12)
    np.testing.assert_allclose(joint_centres_from_pairs(markers, layout)[:, 0],
                               midpoint(markers[:, 0], markers[:, 1]), atol=1e-15)


@pytest.mark.parametrize(
    "wrong, hint",
    [(lambda f, b: f, "That is one marker"),
     (lambda f, b: b.copy(), "That is one marker"),
     (lambda f, b: f + b, "sum of the two markers"),
     (lambda f, b: (f - b) / 2, "half the difference")],
)
def test_usual_joint_centre_slips_get_their_hint(wrong, hint):
    result = check_joint_centre(wrong)
    assert not result.passed and hint in result.message, result.message
    assert "at frame 0" in result.message and "the centre is" in result.message


def test_the_single_marker_hint_names_the_naive_version():
    assert "joint_centres_from_single" in check_joint_centre(lambda f, b: f).message


def test_a_joint_centre_wrong_only_with_noise_is_caught():
    def rounded(front, back):
        return np.round(midpoint(front, back), 3)  # exact on the hand-built frames only
    result = check_joint_centre(rounded)
    assert not result.passed and "of a walk" in result.message, result.message


# -- foot contacts -----------------------------------------------------------------------------
def contacts(positions, frame_time, height_tol, speed_tol):
    velocity = np.gradient(positions, frame_time, axis=0)
    speed = np.linalg.norm(velocity, axis=1)
    return (positions[:, 1] <= height_tol) & (speed <= speed_tol)


def test_right_foot_contacts_pass():
    result = check_foot_contacts(contacts)
    assert result.passed and "17 feet" in result.message, result.message
    as_ints = lambda *a: contacts(*a).astype(int)  # noqa: E731
    assert check_foot_contacts(as_ints, cases=3, seed=5).passed


def test_the_student_contacts_agree_with_the_core_by_hand():
    """At rest for four frames, then lifting: frame 3 sees frame 4 move at (0.15, 0.1)/0.2."""
    foot = np.array([[0, 0.05, 0]] * 4 + [[0, 0.2, 0.1], [0, 0.3, 0.3]], dtype=float)
    assert contacts(foot, 0.1, 0.07, 0.15).tolist() == [True] * 3 + [False] * 3
    speed_3 = np.hypot(0.15, 0.1) / 0.2
    assert speed_3 > 0.15
    assert foot_contacts(foot, 0.1, 0.07, 0.15).tolist() == [True] * 3 + [False] * 3


def speed_of(positions, frame_time, horizontal=False):
    p = positions[:, [0, 2]] if horizontal else positions
    return np.linalg.norm(np.gradient(p, frame_time, axis=0), axis=1)


@pytest.mark.parametrize(
    "wrong, hint",
    [(lambda p, dt, h, v: (p[:, 1] <= h) & (speed_of(p, 1.0) <= v), "divide the change"),
     (lambda p, dt, h, v: (p[:, 1] <= h) | (speed_of(p, dt) <= v), "join the two tests with &"),
     (lambda p, dt, h, v: p[:, 1] <= h, "test its speed as well"),
     (lambda p, dt, h, v: speed_of(p, dt) <= v, "test its height as well"),
     (lambda p, dt, h, v: (p[:, 1] <= h) & (speed_of(p, dt, horizontal=True) <= v), "y included"),
     (lambda p, dt, h, v: (p[:, 1] < h) & (speed_of(p, dt) < v), "with <=, not <"),
     (lambda p, dt, h, v: (p[:, 1] <= h) & (np.append(
         np.linalg.norm(np.diff(p, axis=0), axis=1) / dt, 0.0) <= v), "central differences")],
)
def test_usual_contact_slips_get_their_hint(wrong, hint):
    result = check_foot_contacts(wrong)
    assert not result.passed and hint in result.message, result.message
    assert "yours says" in result.message


def test_contacts_that_are_not_booleans_are_refused():
    message = check_foot_contacts(lambda p, dt, h, v: speed_of(p, dt)).message
    assert "must return booleans" in message, message


# -- the blend of a crossfade ------------------------------------------------------------------
def slerp_rows(q_a, q_b, w):
    dot = np.sum(q_a * q_b, axis=1, keepdims=True)
    q_b = np.where(dot < 0, -q_b, q_b)
    theta = np.arccos(np.clip(np.abs(dot), 0.0, 1.0))
    sin = np.sin(theta)
    tiny = sin < 1e-9
    safe = np.where(tiny, 1.0, sin)
    a = np.where(tiny, 1 - w, np.sin((1 - w) * theta) / safe)
    b = np.where(tiny, w, np.sin(w * theta) / safe)
    return a * q_a + b * q_b


def test_a_right_blend_passes():
    result = check_crossfade(slerp_rows)
    assert result.passed and "24 poses" in result.message, result.message
    flipped_start = lambda qa, qb, w: -slerp_rows(qa, qb, w)  # noqa: E731 - q and -q agree
    assert check_crossfade(flipped_start, cases=3, seed=2).passed


def test_the_student_slerp_is_an_independent_oracle_for_the_core():
    """A third of a 120 degree turn is 40 degrees; rows agree with quat_slerp up to sign."""
    q = slerp_rows(np.array([[1.0, 0, 0, 0]]), quat_from_axis_angle([0, 0, 1], 120,
                                                                  degrees=True)[None], 1 / 3)
    np.testing.assert_allclose(q[0], quat_from_axis_angle([0, 0, 1], 40, degrees=True),
                               atol=1e-12)
    q_a, q_b = random_quat(8, 10), -random_quat(9, 10)
    assert_quat_close(slerp_rows(q_a, q_b, 0.3), quat_slerp(q_a, q_b, 0.3), atol=1e-12)


def linear(q_a, q_b, w):
    return (1 - w) * q_a + w * q_b


def long_way(q_a, q_b, w):
    return quat_slerp(q_a, q_b, w, shortest=False)


def nlerp(q_a, q_b, w):
    q_b = np.where(np.sum(q_a * q_b, axis=1, keepdims=True) < 0, -q_b, q_b)
    mix = linear(q_a, q_b, w)
    return mix / np.linalg.norm(mix, axis=1, keepdims=True)


def divides_by_sin(q_a, q_b, w):
    dot = np.sum(q_a * q_b, axis=1, keepdims=True)
    q_b = np.where(dot < 0, -q_b, q_b)
    theta = np.arccos(np.abs(dot))
    return (np.sin((1 - w) * theta) * q_a + np.sin(w * theta) * q_b) / np.sin(theta)


@pytest.mark.parametrize(
    "wrong, hint",
    [(linear, "plain linear mix"),
     (long_way, "long way round"),
     (nlerp, "That is nlerp"),
     (lambda q_a, q_b, w: slerp_rows(q_a, q_b, 1 - w), "w is the weight of the second pose"),
     (lambda q_a, q_b, w: 1.5 * slerp_rows(q_a, q_b, w), "not of unit length")],
)
def test_usual_blend_slips_get_their_hint(wrong, hint):
    result = check_crossfade(wrong)
    assert not result.passed and hint in result.message, result.message
    assert "the blend is" in result.message


def test_a_blend_that_divides_by_a_zero_sine_is_told_why():
    with np.errstate(invalid="ignore", divide="ignore"):
        result = check_crossfade(divides_by_sin)
    assert not result.passed and "NaN or infinity" in result.message
    assert "crossfade of a clip with itself is the clip" in result.message, result.message


# -- broken answers: a verdict, never a traceback ----------------------------------------------
FUNCTION_CHECKERS = [
    (check_triangulation, rays_midpoint),
    (check_joint_centre, midpoint),
    (check_foot_contacts, contacts),
    (check_crossfade, slerp_rows),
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


@pytest.mark.parametrize("checker, right", FUNCTION_CHECKERS[:2] + FUNCTION_CHECKERS[3:])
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


@pytest.mark.parametrize("checker, right", FUNCTION_CHECKERS)
def test_the_checkers_do_not_write_into_their_inputs(checker, right):
    contract.assert_inputs_written_into_do_not_matter(checker, right)
