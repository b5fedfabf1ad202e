"""Tests for sandbox.rotations.conversions: rotation matrices and quaternions, rotation vectors,
the camera's look-at rotation, and the element-wise matrix blend.

scipy's Rotation is the independent reference: its quaternions are scalar-LAST (converted by
the shared helpers of tests/quaternions.py).
"""

import numpy as np
import pytest
from quaternions import same_rotation_error, to_scipy
from scipy.spatial.transform import Rotation

from sandbox.rotations import quat_from_axis_angle, quat_rotate, random_quat
from sandbox.rotations import matrix_from_euler, quat_from_euler
from sandbox.rotations import (
    check_rotation_matrix, matrix_from_axis_angle, matrix_from_quat, matrix_lerp, quat_from_matrix,
    quat_look_at, rotvec_from_matrix,
)

TOL = 1e-12


# -- (a) reference values ---------------------------------------------------------------------
def test_quarter_turn_matrix_is_active_on_column_vectors():
    R = matrix_from_quat(quat_from_axis_angle([0, 0, 1], np.pi / 2))
    np.testing.assert_allclose(R @ [1, 0, 0], [0, 1, 0], atol=TOL)  # active, column vectors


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


def test_rotation_vectors_of_reference_turns():
    np.testing.assert_allclose(rotvec_from_matrix(np.eye(3)), [0, 0, 0], atol=TOL)
    half = rotvec_from_matrix(np.diag([1.0, -1.0, -1.0]))  # a half turn about x, either sign
    np.testing.assert_allclose(np.abs(half), [np.pi, 0, 0], atol=TOL)
    R = matrix_from_quat(quat_from_axis_angle([0, 3, 4], 0.5))
    np.testing.assert_allclose(rotvec_from_matrix(R), [0, 0.3, 0.4], atol=TOL)


def test_the_camera_looks_down_its_minus_z_axis():
    np.testing.assert_allclose(quat_look_at([0, 0, 5], [0, 0, 0]), [1, 0, 0, 0], atol=TOL)
    c = np.sqrt(0.5)
    np.testing.assert_allclose(quat_look_at([5, 0, 0], [0, 0, 0]), [c, 0, c, 0], atol=TOL)
    np.testing.assert_allclose(quat_look_at([0, 0, -5], [0, 0, 0]), [0, 0, 1, 0], atol=TOL)
    above = matrix_from_quat(quat_look_at([0, 6, 0], [0, 0, 0]))  # straight down
    np.testing.assert_allclose(above @ [0, 0, -1], [0, -1, 0], atol=TOL)
    np.testing.assert_allclose(above @ [1, 0, 0], [1, 0, 0], atol=TOL)  # x stays to the right


# -- (b) against scipy; properties ------------------------------------------------------------
def test_matrix_from_quat_and_back_match_scipy():
    q = random_quat(np.random.default_rng(0), 500)
    rot = Rotation.from_quat(to_scipy(q))
    np.testing.assert_allclose(matrix_from_quat(q), rot.as_matrix(), atol=TOL)
    assert same_rotation_error(quat_from_matrix(rot.as_matrix()), q) < TOL
    np.testing.assert_allclose(matrix_from_quat(-q), matrix_from_quat(q), atol=TOL)


def test_rodrigues_matches_scipy_and_the_quaternion_route():
    rng = np.random.default_rng(11)
    axes, angles = rng.normal(size=(200, 3)) * 5, rng.uniform(-7, 7, 200)
    R = matrix_from_axis_angle(axes, angles)
    unit = axes / np.linalg.norm(axes, axis=1, keepdims=True)
    np.testing.assert_allclose(R, Rotation.from_rotvec(unit * angles[:, None]).as_matrix(),
                               atol=TOL)
    np.testing.assert_allclose(R, matrix_from_quat(quat_from_axis_angle(axes, angles)), atol=TOL)
    assert matrix_from_axis_angle([0, 0, 1], np.zeros((2, 3))).shape == (2, 3, 3, 3)
    np.testing.assert_allclose(matrix_from_axis_angle([1, 0, 0], 90, degrees=True) @ [0, 1, 0],
                               [0, 0, 1], atol=TOL)


def test_rotvec_from_matrix_matches_scipy_including_half_turns():
    rng = np.random.default_rng(9)
    vecs = np.vstack([rng.normal(size=(50, 3)), [[np.pi, 0, 0], [0, 0, -np.pi + 1e-9], [0, 0, 0]],
                      [[1e-9, 0, 0], [0, 2e-12, 1e-12]]])
    R = Rotation.from_rotvec(vecs).as_matrix()
    ours = rotvec_from_matrix(R)
    theirs = Rotation.from_matrix(R).as_rotvec()
    np.testing.assert_allclose(Rotation.from_rotvec(ours).as_matrix(), R, atol=1e-12)
    small = np.linalg.norm(theirs, axis=1) < 3.1
    np.testing.assert_allclose(ours[small], theirs[small], atol=1e-12)
    assert rotvec_from_matrix(R.reshape(5, 11, 3, 3)).shape == (5, 11, 3)


def test_look_at_matches_a_frame_built_with_scipy_and_does_not_roll():
    rng = np.random.default_rng(12)
    eye, target = rng.normal(size=(200, 3)) * 4, rng.normal(size=(200, 3))
    q = quat_look_at(eye, target)
    assert q.shape == (200, 4) and np.all(q[:, 0] >= 0)
    turn = Rotation.from_quat(to_scipy(q))
    forward = (target - eye) / np.linalg.norm(target - eye, axis=1, keepdims=True)
    np.testing.assert_allclose(turn.apply([0.0, 0.0, -1.0]), forward, atol=1e-12)
    np.testing.assert_allclose(turn.apply([1.0, 0.0, 0.0])[:, 1], 0.0, atol=1e-12)  # no roll
    assert np.all(turn.apply([0.0, 1.0, 0.0])[:, 1] > 0)  # the top of the picture is up
    # scipy's own answer: the rotation taking -z to the view and +y as close as it can to up
    theirs, _ = Rotation.align_vectors([forward[0], [0.0, 1.0, 0.0]], [[0, 0, -1.0], [0, 1.0, 0]],
                                       weights=[np.inf, 1.0])
    assert same_rotation_error(q[0], np.roll(theirs.as_quat(), 1)) < 1e-9


def test_look_at_with_another_up_and_along_the_up_axis():
    q = quat_look_at([0, 0, 0], [1, 0, 0], up=[0, 0, 2])  # z up: the camera's top towards +z
    R = matrix_from_quat(q)
    np.testing.assert_allclose(R @ [0, 0, -1], [1, 0, 0], atol=TOL)
    np.testing.assert_allclose(R @ [0, 1, 0], [0, 0, 1], atol=TOL)
    for direction in ([0, 1, 0], [0, -1, 0]):  # along up: a right-handed frame all the same
        R = matrix_from_quat(quat_look_at([0, 0, 0], direction))
        np.testing.assert_allclose(R @ [0, 0, -1], direction, atol=TOL)
        np.testing.assert_allclose(R @ R.T, np.eye(3), atol=TOL)
        assert np.linalg.det(R) == pytest.approx(1.0)


# -- (d) slow obvious oracles -----------------------------------------------------------------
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


def test_quat_from_matrix_matches_eigenvector_oracle():
    mats = matrix_from_quat(random_quat(10, 100))
    ours = quat_from_matrix(mats)
    theirs = np.array([oracle_quat_from_matrix(R) for R in mats])
    assert same_rotation_error(ours, theirs) < 1e-12
    p = np.array([0.3, -1.0, 2.0])
    np.testing.assert_allclose(quat_rotate(ours, p), mats @ p, atol=TOL)


def test_matrix_from_quat_matches_the_formula_one_sample_at_a_time():
    for s, x, y, z in random_quat(13, 50) * 3.0:  # not unit: normalised first
        n = np.sqrt(s * s + x * x + y * y + z * z)
        s, x, y, z = s / n, x / n, y / n, z / n
        R = [[1 - 2 * (y * y + z * z), 2 * (x * y - s * z), 2 * (x * z + s * y)],
             [2 * (x * y + s * z), 1 - 2 * (x * x + z * z), 2 * (y * z - s * x)],
             [2 * (x * z - s * y), 2 * (y * z + s * x), 1 - 2 * (x * x + y * y)]]
        np.testing.assert_allclose(matrix_from_quat([s * 3, x * 3, y * 3, z * 3]), R, atol=TOL)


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
        (lambda: matrix_lerp(np.eye(2), np.eye(3), 0.5), "`R1` must be the same size"),
        (lambda: matrix_lerp(np.eye(3), near_orthonormal(0.1), 0.5), "`R1`"),
        (lambda: matrix_lerp(np.eye(3), np.eye(3), [np.inf]), "`t` must be finite"),
        (lambda: check_rotation_matrix("M", np.eye(4)), r"`M` must have shape"),
        (lambda: matrix_from_quat([0, 0, 0, 0]), "`q` must be a non-zero quaternion"),
        (lambda: rotvec_from_matrix(np.eye(3) * 1e300), "`R` must be a rotation matrix"),
        (lambda: rotvec_from_matrix(np.eye(4)), r"`R` must have shape \(\.\.\., 3, 3\)"),
        (lambda: rotvec_from_matrix(np.full((3, 3), np.nan)), "`R` must be finite"),
        (lambda: rotvec_from_matrix(np.diag([1.0, 1.0, -1.0])), "a reflection"),
        (lambda: matrix_from_axis_angle([0, 0, 0], 0.3), "`axis` must be a non-zero vector"),
        (lambda: matrix_from_axis_angle(np.ones((2, 3)), [1, 2, 3]), "`axis`.*`angle`"),
        (lambda: matrix_from_axis_angle([1, 0, 0], np.nan), "`angle` must be finite"),
        (lambda: quat_look_at([1, 2, 3], [1, 2, 3]), "`target` must differ from `eye`"),
        (lambda: quat_look_at([1, 2, 3], [0, 0, 0], up=[0, 0, 0]), "`up` must be a non-zero"),
        (lambda: quat_look_at([1, 2], [0, 0, 0]), r"`eye` must have shape \(\.\.\., 3\)"),
        (lambda: quat_look_at(np.zeros((2, 3)), np.ones((3, 3))), "`eye`.*`target`"),
        (lambda: quat_look_at([0, 0, 1], [0, np.nan, 0]), "`target` must be finite"),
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
