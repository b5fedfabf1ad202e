"""Tests for sandbox.rotations.conversions (matrices and quaternions) and sandbox.rotations.euler
(all 12 Euler/fixed orders, gimbal lock), which share the scipy references and the error table.

scipy's Rotation is the independent reference: its quaternions are scalar-LAST (converted
below), its upper-case sequences are intrinsic and lower-case ones extrinsic.
"""

import warnings

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from sandbox.rotations import quat_from_axis_angle, quat_rotate, random_quat
from sandbox.rotations import (
    euler_from_matrix, euler_from_quat, EULER_ORDERS, euler_rates_jacobian, GimbalLockWarning,
    matrix_from_euler, quat_from_euler,
)
from sandbox.rotations import (
    check_rotation_matrix, matrix_from_quat, matrix_lerp, quat_from_matrix,
)

TOL = 1e-12
TAIT_BRYAN = EULER_ORDERS[:6]
PROPER = EULER_ORDERS[6:]
ALL_CONVENTIONS = [(order, intrinsic) for order in EULER_ORDERS for intrinsic in (True, False)]


def to_scipy(q):
    return np.roll(np.asarray(q, dtype=float), -1, axis=-1)


def from_scipy(x):
    return np.roll(np.asarray(x, dtype=float), 1, axis=-1)


def scipy_seq(order, intrinsic):
    return order if intrinsic else order.lower()


def same_rotation_error(a, b):
    """Largest min(|a - b|, |a + b|): q and -q count as equal."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    return float(np.max(np.minimum(np.linalg.norm(a - b, axis=-1), np.linalg.norm(a + b, axis=-1))))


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
def test_quarter_turn_matrix_and_conventions():
    R = matrix_from_quat(quat_from_axis_angle([0, 0, 1], np.pi / 2))
    np.testing.assert_allclose(R @ [1, 0, 0], [0, 1, 0], atol=TOL)  # active, column vectors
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


def test_shepperd_reads_half_turns_and_tiny_turns_accurately():
    for axis in ([1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 0], [1, -2, 3]):
        for angle in (np.pi, np.pi - 1e-9, 1e-9, 0.0):
            q = quat_from_axis_angle(axis, angle)
            assert same_rotation_error(quat_from_matrix(matrix_from_quat(q)), q) < 1e-14


def test_quat_from_matrix_returns_non_negative_scalar():
    q = quat_from_matrix(matrix_from_quat(random_quat(5, 200)))
    assert np.all(q[:, 0] >= 0)
    np.testing.assert_allclose(np.linalg.norm(q, axis=-1), 1.0, atol=TOL)


def test_matrix_lerp_halfway_between_plus_and_minus_90():
    ccw, cw = np.array([[0.0, -1.0], [1.0, 0.0]]), np.array([[0.0, 1.0], [-1.0, 0.0]])
    np.testing.assert_array_equal(matrix_lerp(cw, ccw, 0.5), np.zeros((2, 2)))  # the chapter's
    Rp = matrix_from_euler([0, 0, 90], "XYZ", degrees=True)
    Rm = matrix_from_euler([0, 0, -90], "XYZ", degrees=True)
    np.testing.assert_allclose(matrix_lerp(Rp, Rm, 0.5), np.diag([0, 0, 1.0]), atol=TOL)
    steps = matrix_lerp(Rp, Rm, np.linspace(0, 1, 5))
    assert steps.shape == (5, 3, 3)
    np.testing.assert_allclose(steps[0], Rp)
    np.testing.assert_allclose(steps[-1], Rm)
    dets = np.linalg.det(steps)
    assert dets[2] == pytest.approx(0.0, abs=TOL) and dets[1] < 1  # shrinks, then collapses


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


# -- (b) against scipy, all 12 orders, intrinsic and extrinsic; round trips -------------------
def test_matrix_from_quat_and_back_match_scipy():
    q = random_quat(np.random.default_rng(0), 500)
    rot = Rotation.from_quat(to_scipy(q))
    np.testing.assert_allclose(matrix_from_quat(q), rot.as_matrix(), atol=TOL)
    assert same_rotation_error(quat_from_matrix(rot.as_matrix()), q) < TOL
    np.testing.assert_allclose(matrix_from_quat(-q), matrix_from_quat(q), atol=TOL)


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


def oracle_quat_from_matrix(R):
    """Bar-Itzhack's method: q is the top eigenvector of a symmetric 4x4 matrix built from R."""
    K = np.array([
        [R[0, 0] - R[1, 1] - R[2, 2], R[1, 0] + R[0, 1], R[2, 0] + R[0, 2], R[2, 1] - R[1, 2]],
        [R[1, 0] + R[0, 1], R[1, 1] - R[0, 0] - R[2, 2], R[2, 1] + R[1, 2], R[0, 2] - R[2, 0]],
        [R[2, 0] + R[0, 2], R[2, 1] + R[1, 2], R[2, 2] - R[0, 0] - R[1, 1], R[1, 0] - R[0, 1]],
        [R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1], R[0, 0] + R[1, 1] + R[2, 2]],
    ]) / 3
    x, y, z, s = np.linalg.eigh(K)[1][:, -1]
    return np.array([s, x, y, z])


def test_matrix_from_euler_matches_oracle():
    rng = np.random.default_rng(9)
    for order, intrinsic in ALL_CONVENTIONS:
        angles = rng.uniform(-3, 3, (4, 3))
        ours = matrix_from_euler(angles, order, intrinsic)
        for a, R in zip(angles, ours):
            np.testing.assert_allclose(R, oracle_matrix(a, order, intrinsic), atol=TOL)


def test_quat_from_matrix_matches_eigenvector_oracle():
    mats = matrix_from_quat(random_quat(10, 100))
    ours = quat_from_matrix(mats)
    theirs = np.array([oracle_quat_from_matrix(R) for R in mats])
    assert same_rotation_error(ours, theirs) < 1e-12
    p = np.array([0.3, -1.0, 2.0])
    np.testing.assert_allclose(quat_rotate(ours, p), mats @ p, atol=TOL)


# -- bad input --------------------------------------------------------------------------------
def near_orthonormal(error):
    R = np.eye(3)
    R[2, 0] = error
    return R


@pytest.mark.parametrize(
    "call, match",
    [
        (lambda: quat_from_matrix(np.diag([1.0, 1.0, -1.0])), r"`R`.*a reflection: det = -1"),
        (lambda: quat_from_matrix(near_orthonormal(0.3)),
         r"`R`.*columns not orthonormal: max error 0\.3"),
        (lambda: quat_from_matrix(np.stack([np.eye(3), -np.eye(3)])), r"det = -1 at index 1"),
        (lambda: quat_from_matrix(np.eye(3)[:2]), r"`R` must have shape \(\.\.\., 3, 3\)"),
        (lambda: quat_from_matrix(np.full((3, 3), np.nan)), "`R` must be finite"),
        (lambda: euler_from_matrix(2 * np.eye(3), "XYZ"), "`R`.*not orthonormal"),
        (lambda: matrix_lerp(np.eye(2), np.eye(3), 0.5), "`R1` must be the same size"),
        (lambda: matrix_lerp(np.eye(3), near_orthonormal(0.1), 0.5), "`R1`"),
        (lambda: matrix_lerp(np.eye(3), np.eye(3), [np.inf]), "`t` must be finite"),
        (lambda: check_rotation_matrix("M", np.eye(4)), r"`M` must have shape"),
        (lambda: matrix_from_quat([0, 0, 0, 0]), "`q` must be a non-zero quaternion"),
        (lambda: euler_from_quat([0, 0, 0, 0], "XYZ"), "`q`"),
        (lambda: euler_from_quat([1, 0, 0, 0], "XXY"), "`order` must be one of"),
        (lambda: matrix_from_euler([0, 0, 0], "XY"), "`order` must be one of"),
        (lambda: quat_from_euler([0, 0, 0], 123), "`order`"),
        (lambda: quat_from_euler([0, 0, 0], "zyx"), r"`order` must be upper case.*`intrinsic`"),
        (lambda: matrix_from_euler([0, 0], "XYZ"), r"`angles` must have shape \(\.\.\., 3\)"),
        (lambda: euler_rates_jacobian([0, 0, np.nan], "XYZ"), "`angles` must be finite"),
    ],
)
def test_errors_name_the_parameter(call, match):
    with pytest.raises(ValueError, match=match):
        call()


def test_tolerance_can_be_relaxed_for_hand_typed_matrices():
    typed = np.round(matrix_from_euler([0.3, 0.2, 0.1], "XYZ"), 4)
    with pytest.raises(ValueError, match="tolerance 1e-06"):
        quat_from_matrix(typed)
    q = quat_from_matrix(typed, tol=1e-3)
    assert same_rotation_error(q, quat_from_euler([0.3, 0.2, 0.1], "XYZ")) < 1e-3


def test_matrix_from_quat_large_batch_matches_small_batches():
    rng = np.random.default_rng(43)
    Q = rng.normal(size=(20_000, 4))
    whole = matrix_from_quat(Q)
    pieces = np.concatenate([matrix_from_quat(Q[i:i + 100]) for i in range(0, 20_000, 100)])
    np.testing.assert_allclose(whole, pieces, rtol=1e-12, atol=1e-12)
    Q[15_000, 1] = np.inf
    with pytest.raises(ValueError, match=r"`q`"):
        matrix_from_quat(Q)


@pytest.mark.parametrize("offset", [0, -1, 1, 8195])  # around one and several blocks
def test_matrix_from_quat_at_block_boundaries_matches_scipy(offset):
    from sandbox.rotations.conversions import _BLOCK
    n = _BLOCK + offset
    rng = np.random.default_rng(n)
    Q = random_quat(rng, n)
    Q[n // 2:] *= rng.uniform(0.01, 100.0, (n - n // 2, 1))  # unit and non-unit blocks
    got = matrix_from_quat(Q)
    assert got.shape == (n, 3, 3)
    np.testing.assert_allclose(got, Rotation.from_quat(to_scipy(Q)).as_matrix(), atol=TOL)


def test_matrix_from_quat_keeps_batch_shapes_on_the_fast_path():
    from sandbox.rotations.conversions import _FEW
    rng = np.random.default_rng(44)
    grid = random_quat(rng, (3, _FEW, 2)) * 2.0
    got = matrix_from_quat(grid)
    assert got.shape == (3, _FEW, 2, 3, 3)
    want = Rotation.from_quat(to_scipy(grid.reshape(-1, 4))).as_matrix().reshape(got.shape)
    np.testing.assert_allclose(got, want, atol=TOL)
    strided = random_quat(rng, (2 * _FEW, 2)).reshape(-1, 8)[::2, 4:]  # non-contiguous
    np.testing.assert_allclose(matrix_from_quat(strided),
                               Rotation.from_quat(to_scipy(strided)).as_matrix(), atol=TOL)
    assert matrix_from_quat(strided[0]).shape == (3, 3)  # n = 1: the checked path
