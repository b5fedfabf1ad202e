"""Tests for sandbox.rotations.euler: the elementary turns, all 12 Euler/fixed orders against
scipy, gimbal lock, the angle-rate Jacobian, and unwrapping keyed angles.

scipy's Rotation is the independent reference: its quaternions are scalar-LAST (converted by
the shared helpers of tests/quaternions.py), its upper-case sequences are intrinsic and
lower-case ones extrinsic.
"""

import warnings

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from quaternions import from_scipy, same_rotation_error
from scipy.spatial.transform import Rotation

from sandbox.rotations import matrix_from_quat, quat_from_axis_angle, quat_multiply, random_quat
from sandbox.rotations import (
    euler_from_matrix, euler_from_quat, EULER_ORDERS, euler_rates_jacobian, GimbalLockWarning,
    matrix_from_angle, matrix_from_euler, quat_from_euler, unwrap_euler,
)

TOL = 1e-12


TAIT_BRYAN = EULER_ORDERS[:6]


PROPER = EULER_ORDERS[6:]


ALL_CONVENTIONS = [(order, intrinsic) for order in EULER_ORDERS for intrinsic in (True, False)]


def scipy_seq(order, intrinsic):
    return order if intrinsic else order.lower()


def angle_error(a, b):
    """Largest difference of angles modulo 2π."""
    d = np.mod(np.asarray(a) - np.asarray(b) + np.pi, 2 * np.pi) - np.pi
    return float(np.max(np.abs(d)))


def random_angles(rng, n, order):
    angles = rng.uniform(-np.pi, np.pi, (n, 3))
    if order[0] == order[2]:
        angles[:, 1] = rng.uniform(0, np.pi, n)
    else:
        angles[:, 1] = rng.uniform(-np.pi / 2, np.pi / 2, n)
    return angles


def locked_angles(rng, n, order):
    angles = rng.uniform(-3.0, 3.0, (n, 3))
    lock = (0.0, np.pi) if order[0] == order[2] else (np.pi / 2, -np.pi / 2)
    angles[:, 1] = rng.choice(lock, n)
    return angles


# -- (a) reference values ---------------------------------------------------------------------
def test_elementary_turns_are_right_handed_and_match_scipy():
    np.testing.assert_allclose(matrix_from_angle("X", 90, degrees=True) @ [0, 1, 0], [0, 0, 1],
                               atol=TOL)
    np.testing.assert_allclose(matrix_from_angle("Y", 90, degrees=True) @ [0, 0, 1], [1, 0, 0],
                               atol=TOL)
    np.testing.assert_allclose(matrix_from_angle("Z", 90, degrees=True) @ [1, 0, 0], [0, 1, 0],
                               atol=TOL)
    angles = np.random.default_rng(1).uniform(-4, 4, (2, 5))
    for k, axis in enumerate("XYZ"):
        ours = matrix_from_angle(axis, angles)
        assert ours.shape == (2, 5, 3, 3)
        theirs = Rotation.from_rotvec(angles.reshape(-1, 1) * np.eye(3)[k]).as_matrix()
        np.testing.assert_allclose(ours.reshape(-1, 3, 3), theirs, atol=TOL)


def test_euler_matrices_are_products_of_elementary_turns():
    angles = np.array([0.3, -0.7, 1.1])
    for order in EULER_ORDERS:
        turns = [matrix_from_angle(axis, a) for axis, a in zip(order, angles)]
        np.testing.assert_allclose(matrix_from_euler(angles, order), turns[0] @ turns[1] @ turns[2],
                                   atol=TOL)
        np.testing.assert_allclose(matrix_from_euler(angles, order, intrinsic=False),
                                   turns[2] @ turns[1] @ turns[0], atol=TOL)


def test_quarter_turn_about_x_is_right_handed():
    Rx = matrix_from_euler([90, 0, 0], "XYZ", degrees=True)
    np.testing.assert_allclose(Rx @ [0, 1, 0], [0, 0, 1], atol=TOL)  # right-handed about x


def test_intrinsic_and_extrinsic_are_reverses_of_each_other():
    angles = np.array([0.3, -0.7, 1.1])
    for order in EULER_ORDERS:
        fixed = matrix_from_euler(angles, order, intrinsic=False)
        rotating = matrix_from_euler(angles[::-1], order[::-1], intrinsic=True)
        np.testing.assert_allclose(fixed, rotating, atol=TOL)


def test_same_three_numbers_give_different_orientations_under_different_orders():
    angles = [30.0, 45.0, 60.0]
    mats = [matrix_from_euler(angles, order, degrees=True) for order in TAIT_BRYAN]
    for i in range(len(mats)):
        for j in range(i + 1, len(mats)):
            assert not np.allclose(mats[i], mats[j], atol=1e-3)


def test_jacobian_smallest_singular_value_closed_form():
    middle = np.linspace(-np.pi, np.pi, 41)
    for order in EULER_ORDERS:
        for intrinsic in (True, False):
            angles = np.stack([np.full_like(middle, 0.4), middle, np.full_like(middle, -1.3)], -1)
            sigma = np.linalg.svd(euler_rates_jacobian(angles, order, intrinsic),
                                  compute_uv=False)[:, -1]
            trig = np.sin(middle) if order[0] != order[2] else np.cos(middle)
            np.testing.assert_allclose(sigma, np.sqrt(1 - np.abs(trig)), atol=1e-7)


def test_jacobian_loses_rank_at_lock_only():
    for order in TAIT_BRYAN:
        J = euler_rates_jacobian([20, 90, -35], order, degrees=True)
        assert np.linalg.matrix_rank(J, tol=1e-9) == 2
        np.testing.assert_allclose(np.cross(J[:, 0], J[:, 2]), 0, atol=TOL)  # axes 1, 3 align
        assert np.linalg.matrix_rank(euler_rates_jacobian([20, 60, -35], order, degrees=True)) == 3


def test_unwrapping_removes_the_jump_through_180_degrees():
    keys = np.array([[170.0, 10.0, -175.0], [-170.0, 20.0, 175.0], [-150.0, 30.0, 160.0]])
    np.testing.assert_allclose(unwrap_euler(keys, degrees=True),
                               [[170, 10, -175], [190, 20, -185], [210, 30, -200]], atol=1e-12)
    np.testing.assert_allclose(unwrap_euler(np.deg2rad(keys)), np.deg2rad(
        unwrap_euler(keys, degrees=True)), atol=1e-12)


# -- (b) against scipy, all 12 orders, intrinsic and extrinsic; round trips -------------------
@pytest.mark.parametrize("order, intrinsic", ALL_CONVENTIONS)
def test_euler_conversions_match_scipy(order, intrinsic):
    rng = np.random.default_rng(2 * EULER_ORDERS.index(order) + intrinsic)
    seq = scipy_seq(order, intrinsic)
    angles = random_angles(rng, 100, order)
    ref = Rotation.from_euler(seq, angles)
    np.testing.assert_allclose(matrix_from_euler(angles, order, intrinsic), ref.as_matrix(),
                               atol=TOL)
    q = quat_from_euler(angles, order, intrinsic)
    assert same_rotation_error(q, from_scipy(ref.as_quat())) < TOL
    assert angle_error(euler_from_quat(q, order, intrinsic), ref.as_euler(seq)) < 1e-11
    assert angle_error(euler_from_quat(q, order, intrinsic), angles) < 1e-11  # in range
    assert angle_error(euler_from_quat(-q, order, intrinsic), angles) < 1e-11  # q ~ -q
    R = matrix_from_euler(angles, order, intrinsic)
    assert angle_error(euler_from_matrix(R, order, intrinsic), angles) < 1e-11


@pytest.mark.parametrize("order, intrinsic", ALL_CONVENTIONS)
def test_euler_ranges(order, intrinsic):
    angles = euler_from_quat(random_quat(11, 300), order, intrinsic)
    assert np.all(np.abs(angles[:, [0, 2]]) <= np.pi)
    if order[0] == order[2]:
        assert np.all((angles[:, 1] >= 0) & (angles[:, 1] <= np.pi))
    else:
        assert np.all(np.abs(angles[:, 1]) <= np.pi / 2 + 1e-15)


def test_degrees_flags():
    q = quat_from_euler([10.0, 20.0, 30.0], "ZYX", degrees=True)
    np.testing.assert_allclose(q, quat_from_euler(np.deg2rad([10.0, 20.0, 30.0]), "ZYX"))
    np.testing.assert_allclose(euler_from_quat(q, "ZYX", degrees=True), [10, 20, 30], atol=1e-12)
    np.testing.assert_allclose(
        euler_rates_jacobian([10, 20, 30], "ZYX", degrees=True),
        euler_rates_jacobian(np.deg2rad([10, 20, 30]), "ZYX"),
    )


@given(st.sampled_from(ALL_CONVENTIONS), st.integers(0, 2**31))
def test_round_trips_quat_euler_matrix(convention, seed):
    order, intrinsic = convention
    q = random_quat(seed)
    with warnings.catch_warnings():
        warnings.simplefilter("error", GimbalLockWarning)  # a random rotation is never locked
        angles = euler_from_quat(q, order, intrinsic)
    assert same_rotation_error(quat_from_euler(angles, order, intrinsic), q) < 1e-12
    np.testing.assert_allclose(matrix_from_euler(angles, order, intrinsic), matrix_from_quat(q),
                               atol=1e-12)


def test_unwrapped_keys_keep_their_orientations_and_never_jump_half_a_turn():
    rng = np.random.default_rng(5)
    steps = quat_from_axis_angle(rng.normal(size=(40, 3)), rng.uniform(0.1, 0.6, 40))  # small
    Q = [random_quat(rng)]
    for step in steps:
        Q.append(quat_multiply(Q[-1], step))
    Q = np.array(Q)
    for order in ("XYZ", "ZXZ"):
        angles = unwrap_euler(euler_from_quat(Q, order))
        assert np.abs(np.diff(angles, axis=0)).max() <= np.pi
        assert same_rotation_error(quat_from_euler(angles, order), Q) < 1e-12


# -- gimbal lock ------------------------------------------------------------------------------
@pytest.mark.parametrize("order, intrinsic", ALL_CONVENTIONS)
def test_lock_warns_and_still_reproduces_the_rotation(order, intrinsic):
    rng = np.random.default_rng(3)
    angles = locked_angles(rng, 20, order)
    q = quat_from_euler(angles, order, intrinsic)
    with pytest.warns(GimbalLockWarning, match="gimbal lock") as record:
        found = euler_from_quat(q, order, intrinsic)
    assert record[0].filename == __file__  # stacklevel=2 points at the caller
    assert "20 of 20" in str(record[0].message)
    np.testing.assert_array_equal(found[:, 2], 0.0)  # the convention: third angle zeroed
    assert same_rotation_error(quat_from_euler(found, order, intrinsic), q) < 1e-12
    np.testing.assert_allclose(matrix_from_euler(found, order, intrinsic),
                               matrix_from_euler(angles, order, intrinsic), atol=1e-12)
    with pytest.warns(GimbalLockWarning):
        from_matrix = euler_from_matrix(matrix_from_quat(q), order, intrinsic)
    np.testing.assert_allclose(matrix_from_euler(from_matrix, order, intrinsic),
                               matrix_from_quat(q), atol=1e-12)


def test_lock_message_and_no_warning_nearby():
    R = matrix_from_euler([30, 90, 40], "XYZ", degrees=True)
    with pytest.warns(GimbalLockWarning, match=r"intrinsic 'XYZ' the middle angle is ±90°"):
        angles = euler_from_matrix(R, "XYZ", degrees=True)
    assert angles[0] == pytest.approx(70.0) and angles[2] == 0.0  # only the sum 30 + 40 counts
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        euler_from_quat(quat_from_euler([30, 89.9, 40], "XYZ", degrees=True), "XYZ")


def test_nearly_locked_angles_warn_and_stay_accurate():
    angles = np.array([0.5, np.pi / 2 - 1e-9, -0.2])
    q = quat_from_euler(angles, "ZYX")
    with pytest.warns(GimbalLockWarning):
        found = euler_from_quat(q, "ZYX")
    assert same_rotation_error(quat_from_euler(found, "ZYX"), q) < 1e-8


# -- (c) finite differences: the Jacobian maps angle rates to angular velocity ----------------
@pytest.mark.parametrize("order, intrinsic", ALL_CONVENTIONS)
def test_euler_rates_jacobian_matches_finite_differences(order, intrinsic):
    rng = np.random.default_rng(8)
    theta, rates = rng.uniform(-2, 2, 3), rng.normal(size=3)
    h = 1e-6
    dR = (matrix_from_euler(theta + h * rates, order, intrinsic)
          - matrix_from_euler(theta - h * rates, order, intrinsic)) / (2 * h)
    W = dR @ matrix_from_euler(theta, order, intrinsic).T  # skew matrix of ω (world frame)
    omega = np.array([W[2, 1], W[0, 2], W[1, 0]])
    np.testing.assert_allclose(euler_rates_jacobian(theta, order, intrinsic) @ rates, omega,
                               atol=1e-8)


# -- (d) slow obvious oracles -----------------------------------------------------------------
def oracle_matrix(angles, order, intrinsic):
    """Textbook elementary matrices multiplied one sample at a time."""
    def elementary(axis, a):
        c, s = np.cos(a), np.sin(a)
        return {"X": np.array([[1, 0, 0], [0, c, -s], [0, s, c]]),
                "Y": np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]]),
                "Z": np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])}[axis]
    R = np.eye(3)
    for axis, a in zip(order, angles):
        R = R @ elementary(axis, a) if intrinsic else elementary(axis, a) @ R
    return R


def test_matrix_from_euler_matches_oracle():
    rng = np.random.default_rng(9)
    for order, intrinsic in ALL_CONVENTIONS:
        angles = rng.uniform(-3, 3, (4, 3))
        ours = matrix_from_euler(angles, order, intrinsic)
        for a, R in zip(angles, ours):
            np.testing.assert_allclose(R, oracle_matrix(a, order, intrinsic), atol=TOL)


# -- bad input --------------------------------------------------------------------------------
@pytest.mark.parametrize(
    "call, match",
    [
        (lambda: euler_from_matrix(2 * np.eye(3), "XYZ"), "`R`.*not orthonormal"),
        (lambda: euler_from_quat([0, 0, 0, 0], "XYZ"), "`q`"),
        (lambda: euler_from_quat([1, 0, 0, 0], "XXY"), "`order` must be one of"),
        (lambda: matrix_from_euler([0, 0, 0], "XY"), "`order` must be one of"),
        (lambda: quat_from_euler([0, 0, 0], 123), "`order`"),
        (lambda: quat_from_euler([0, 0, 0], "zyx"), r"`order` must be upper case.*`intrinsic`"),
        (lambda: matrix_from_euler([0, 0], "XYZ"), r"`angles` must have shape \(\.\.\., 3\)"),
        (lambda: euler_rates_jacobian([0, 0, np.nan], "XYZ"), "`angles` must be finite"),
        (lambda: matrix_from_angle("W", 0.3), "`axis` must be one of 'X', 'Y', 'Z'; got 'W'"),
        (lambda: matrix_from_angle("x", 0.3), r"`axis` must be one of .*upper case, like 'X'"),
        (lambda: matrix_from_angle(0, 0.3), "`axis` must be one of"),
        (lambda: matrix_from_angle("X", np.inf), "`angle` must be finite"),
        (lambda: matrix_from_angle("X", 0.3, degrees="yes"), "`degrees`"),
        (lambda: unwrap_euler([0.1, 0.2, 0.3]), r"`angles` must have 2 dimension"),
        (lambda: unwrap_euler([[0.1, 0.2]]), r"`angles` must have shape \(\.\.\., 3\)"),
        (lambda: unwrap_euler([[0.1, 0.2, np.nan]]), "`angles` must be finite"),
    ],
)
def test_errors_name_the_parameter(call, match):
    with pytest.raises(ValueError, match=match):
        call()
