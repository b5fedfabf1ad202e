"""Tests for sandbox.rotations.quaternion: reference values, scipy cross-checks, properties, an oracle.

scipy.spatial.transform.Rotation stores quaternions scalar-LAST (x, y, z, w); the sandbox
is scalar-FIRST [s, x, y, z]. Every comparison goes through to_scipy / from_scipy below.
"""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from sandbox.rotations import (
    axis_angle_from_quat, check_quat, quat_angle_between, quat_canonical, quat_conjugate,
    quat_distance, quat_exp, quat_from_axis_angle, quat_identity, quat_inverse, quat_log,
    quat_multiply, quat_norm, quat_normalize, quat_rotate, random_quat,
)

TOL = 1e-12  # double-precision rounding over a handful of products


def to_scipy(q):
    return np.roll(np.asarray(q, dtype=float), -1, axis=-1)


def from_scipy(x):
    return np.roll(np.asarray(x, dtype=float), 1, axis=-1)


def same_rotation_error(a, b):
    """Largest min(|a - b|, |a + b|) over unit-normalised rows: q and -q count as equal."""
    a = np.asarray(a, float) / np.linalg.norm(a, axis=-1, keepdims=True)
    b = np.asarray(b, float) / np.linalg.norm(b, axis=-1, keepdims=True)
    return float(np.max(np.minimum(np.linalg.norm(a - b, axis=-1), np.linalg.norm(a + b, axis=-1))))


ONE, I, J, K = np.eye(4)


# -- (a) reference values and closed forms ---------------------------------------------------
def test_hamilton_units():
    assert np.array_equal(quat_multiply(I, J), K)
    assert np.array_equal(quat_multiply(J, K), I)
    assert np.array_equal(quat_multiply(K, I), J)
    assert np.array_equal(quat_multiply(J, I), -K)  # not commutative
    for unit in (I, J, K):
        assert np.array_equal(quat_multiply(unit, unit), -ONE)
    assert np.array_equal(quat_multiply(quat_multiply(I, J), K), -ONE)  # i j k = -1


def test_quarter_turn_about_z_maps_x_to_y():
    q = quat_from_axis_angle([0, 0, 1], np.pi / 2)
    np.testing.assert_allclose(q, [np.sqrt(0.5), 0, 0, np.sqrt(0.5)], atol=TOL)
    np.testing.assert_allclose(quat_rotate(q, [1, 0, 0]), [0, 1, 0], atol=TOL)
    np.testing.assert_allclose(quat_rotate(q, [0, 1, 0]), [-1, 0, 0], atol=TOL)


def test_rz90_after_rx90_is_120_degrees_about_diagonal():
    qx = quat_from_axis_angle([1, 0, 0], 90, degrees=True)
    qz = quat_from_axis_angle([0, 0, 1], 90, degrees=True)
    axis, angle = axis_angle_from_quat(quat_multiply(qz, qx), degrees=True)
    assert angle == pytest.approx(120.0, abs=1e-10)
    np.testing.assert_allclose(axis, np.ones(3) / np.sqrt(3), atol=TOL)


def test_inverse_uses_squared_norm_for_non_unit_quaternions():
    q = np.array([1.0, 2.0, -1.0, 0.5])  # |q|^2 = 6.25
    np.testing.assert_allclose(quat_multiply(q, quat_inverse(q)), ONE, atol=TOL)
    np.testing.assert_allclose(quat_multiply(quat_inverse(q), q), ONE, atol=TOL)
    printed = quat_conjugate(q) / np.linalg.norm(q)  # the chapter's 1/|q| version
    assert not np.allclose(quat_multiply(q, printed), ONE)


def test_norm_conjugate_identity_and_normalize():
    q = np.array([1.0, -2.0, 2.0, 4.0])
    assert quat_norm(q) == pytest.approx(5.0)
    np.testing.assert_array_equal(quat_conjugate(q), [1.0, 2.0, -2.0, -4.0])
    np.testing.assert_allclose(quat_normalize(q), q / 5.0)
    assert quat_identity().shape == (4,)
    assert quat_identity((2, 3)).shape == (2, 3, 4)
    np.testing.assert_array_equal(quat_identity(3)[:, 0], 1.0)


def test_axis_angle_edge_cases():
    axis, angle = axis_angle_from_quat(ONE)  # identity: angle 0, conventional x axis
    assert angle == 0.0 and np.array_equal(axis, [1.0, 0.0, 0.0])
    axis, angle = axis_angle_from_quat(-K)  # half turn about z written as [0, 0, 0, -1]
    assert angle == pytest.approx(np.pi) and np.allclose(axis, [0, 0, 1])
    tiny = quat_from_axis_angle([0, 1, 0], 1e-9)
    assert axis_angle_from_quat(tiny)[1] == pytest.approx(1e-9, rel=1e-12)  # atan2 keeps it


def test_canonical_picks_non_negative_scalar_and_breaks_ties():
    np.testing.assert_array_equal(quat_canonical([-0.5, 0.5, -0.5, 0.5]), [0.5, -0.5, 0.5, -0.5])
    np.testing.assert_array_equal(quat_canonical([0.0, 0.0, -1.0, 0.0]), [0.0, 0.0, 1.0, 0.0])
    np.testing.assert_array_equal(quat_canonical([0.0, -0.6, 0.8, 0.0]), [0.0, 0.6, -0.8, 0.0])


def test_log_and_exp_closed_forms():
    q = quat_from_axis_angle([0, 0, 1], 2.0)
    np.testing.assert_allclose(quat_log(q), [0, 0, 0, 1.0], atol=TOL)
    np.testing.assert_allclose(quat_exp([0, 0, 0, 1.0]), q, atol=TOL)
    np.testing.assert_allclose(quat_log([2.0, 0, 0, 0]), [np.log(2.0), 0, 0, 0])
    np.testing.assert_allclose(quat_exp(quat_log([-3.0, 0, 0, 0])), [-3.0, 0, 0, 0], atol=1e-14)
    np.testing.assert_array_equal(quat_exp(np.zeros(4)), ONE)


def test_angle_between_and_distance_are_domain_aware():
    q0 = quat_from_axis_angle([1, 2, 3], 0.4)
    q1 = quat_multiply(quat_from_axis_angle([0, 1, 0], 0.7), q0)
    assert quat_angle_between(q0, q1) == pytest.approx(0.7)
    assert quat_angle_between(q0, -q1) == pytest.approx(0.7)
    assert quat_angle_between(q0, -q0) == pytest.approx(0.0, abs=1e-7)
    assert quat_distance(q0, -q0) == pytest.approx(0.0, abs=TOL)
    assert quat_distance(q0, q1) == pytest.approx(2 * np.sin(0.7 / 4))
    assert quat_angle_between(ONE, K, degrees=True) == pytest.approx(180.0)


# -- (b) against scipy on seeded random rotations; properties ---------------------------------
def test_products_match_scipy_composition():
    rng = np.random.default_rng(0)
    a, b = random_quat(rng, 200), random_quat(rng, 200)
    ours = quat_multiply(a, b)
    composed = Rotation.from_quat(to_scipy(a)) * Rotation.from_quat(to_scipy(b))  # a after b
    theirs = from_scipy(composed.as_quat())
    assert same_rotation_error(ours, theirs) < TOL


def test_rotate_matches_scipy_apply_and_ignores_sign_and_scale():
    rng = np.random.default_rng(1)
    q, p = random_quat(rng, 300), rng.normal(size=(300, 3))
    expected = Rotation.from_quat(to_scipy(q)).apply(p)
    np.testing.assert_allclose(quat_rotate(q, p), expected, atol=TOL)
    np.testing.assert_allclose(quat_rotate(-q, p), expected, atol=TOL)  # q and -q: same turn
    np.testing.assert_allclose(quat_rotate(3.5 * q, p), expected, atol=TOL)


def test_axis_angle_matches_scipy_rotvec_both_ways():
    rng = np.random.default_rng(2)
    q = random_quat(rng, 300)
    axis, angle = axis_angle_from_quat(q)
    rotvec = Rotation.from_quat(to_scipy(q)).as_rotvec()
    np.testing.assert_allclose(axis * angle[:, None], rotvec, atol=TOL)
    assert same_rotation_error(quat_from_axis_angle(axis, angle), q) < TOL
    assert np.all((angle >= 0) & (angle <= np.pi))


def test_broadcasting_over_leading_axes():
    rng = np.random.default_rng(3)
    a, b = random_quat(rng, (5, 1)), random_quat(rng, 3)
    out = quat_multiply(a, b)
    assert out.shape == (5, 3, 4)
    np.testing.assert_allclose(out[2, 1], quat_multiply(a[2, 0], b[1]))
    assert quat_rotate(a, np.ones((3, 3))).shape == (5, 3, 3)
    assert quat_from_axis_angle([0, 0, 1], np.zeros((2, 6))).shape == (2, 6, 4)


def test_inputs_are_not_mutated():
    q = np.array([[-1.0, 2.0, 3.0, 4.0]])
    kept = q.copy()
    for f in (quat_conjugate, quat_inverse, quat_normalize, quat_canonical, quat_log):
        f(q)
    np.testing.assert_array_equal(q, kept)


def test_random_quat_is_seeded_and_unit():
    a = random_quat(np.random.default_rng(7), 10)
    b = random_quat(7, 10)
    np.testing.assert_array_equal(a, b)
    np.testing.assert_allclose(np.linalg.norm(a, axis=-1), 1.0)
    assert random_quat(np.random.default_rng(0)).shape == (4,)


unit_quats = st.lists(st.floats(-1, 1), min_size=4, max_size=4).filter(
    lambda v: np.linalg.norm(v) > 0.1
)


@given(unit_quats, unit_quats, unit_quats)
def test_product_is_associative_and_norm_multiplicative(p, q, r):
    pq_r = quat_multiply(quat_multiply(p, q), r)
    p_qr = quat_multiply(p, quat_multiply(q, r))
    np.testing.assert_allclose(pq_r, p_qr, atol=1e-12)
    assert quat_norm(quat_multiply(p, q)) == pytest.approx(quat_norm(p) * quat_norm(q))


@given(unit_quats)
def test_log_exp_round_trip(q):
    np.testing.assert_allclose(quat_exp(quat_log(q)), q, atol=1e-12)


# -- (c) finite differences -----------------------------------------------------------------
def test_power_curve_derivative_is_q_times_log():
    """d/du exp(u log q) = exp(u log q) log q: the tangent that slerp and squad build on."""
    q = quat_from_axis_angle([1.0, -2.0, 0.5], 2.1)
    w = quat_log(q)
    h = 1e-6
    for u in (0.0, 0.3, 0.9):
        fd = (quat_exp((u + h) * w) - quat_exp((u - h) * w)) / (2 * h)
        np.testing.assert_allclose(fd, quat_multiply(quat_exp(u * w), w), atol=1e-9)


# -- (d) a slow obvious oracle: the chapter's [s; v] formulas, one sample at a time ---------
def oracle_product(q1, q2):
    s1, v1, s2, v2 = q1[0], np.array(q1[1:]), q2[0], np.array(q2[1:])
    return np.concatenate([[s1 * s2 - v1 @ v2], s1 * v2 + s2 * v1 + np.cross(v1, v2)])


def oracle_rotate(q, p):
    inverse = np.concatenate([[q[0]], -np.array(q[1:])]) / (np.asarray(q) @ q)
    full = oracle_product(oracle_product(q, np.concatenate([[0.0], p])), inverse)
    assert abs(full[0]) < 1e-12  # the scalar part of q p q^-1 vanishes
    return full[1:]


def test_vectorised_code_matches_per_sample_oracle():
    rng = np.random.default_rng(4)
    a, b = rng.normal(size=(50, 4)), rng.normal(size=(50, 4))
    p = rng.normal(size=(50, 3))
    products = np.array([oracle_product(x, y) for x, y in zip(a, b)])
    np.testing.assert_allclose(quat_multiply(a, b), products, atol=1e-12)
    rotated = np.array([oracle_rotate(x, y) for x, y in zip(a, p)])
    np.testing.assert_allclose(quat_rotate(a, p), rotated, atol=1e-12)


# -- bad input: every error names its parameter ----------------------------------------------
@pytest.mark.parametrize(
    "call, match",
    [
        (lambda: quat_normalize([0, 0, 0, 0]), "`q` must be a non-zero quaternion"),
        (lambda: quat_inverse([[1, 0, 0, 0], [0, 0, 0, 0]]), r"`q`.*at index 1"),
        (lambda: quat_rotate([0, 0, 0, 0], [1, 0, 0]), "`q`"),
        (lambda: axis_angle_from_quat(np.zeros(4)), "`q`"),
        (lambda: quat_log(np.zeros(4)), "`q`"),
        (lambda: quat_angle_between([1, 0, 0, 0], np.zeros(4)), "`q1`"),
        (lambda: quat_distance(np.zeros(4), [1, 0, 0, 0]), "`q0`"),
        (lambda: quat_multiply([1, 0, 0], [1, 0, 0, 0]), r"`q1` must have shape \(\.\.\., 4\)"),
        (lambda: quat_multiply([1, 0, 0, 0], [[1, 2]]), "`q2`"),
        (lambda: quat_rotate([1, 0, 0, 0], [1, 0]), r"`p` must have shape \(\.\.\., 3\)"),
        (lambda: quat_conjugate([1, np.nan, 0, 0]), "`q` must be finite"),
        (lambda: quat_from_axis_angle([0, 0, 0], 1.0), "`axis` must be a non-zero vector"),
        (lambda: quat_from_axis_angle([0, 0, 1], "a lot"), "`angle` must be numeric"),
        (lambda: check_quat("Q", "abcd"), "`Q` must be numeric"),
        (lambda: random_quat(None), "`rng` must be a numpy Generator"),
    ],
)
def test_errors_name_the_parameter(call, match):
    with pytest.raises(ValueError, match=match):
        call()
