"""Bad input to the rotation modules: every public entry refuses it by name, and finite input
never comes back as NaN or infinity.

Covers sandbox.rotations.quaternion, quaternion_interpolation, quaternion_track, rotation_conversions
and euler_angles, one test (or parametrized table) per kind of fault.
"""

import warnings

import numpy as np
import pytest
from hypothesis import example, given
from hypothesis import strategies as st

from bad_input import assert_complex_refused, entry_label, spoiled

from sandbox.rotations import quaternion
from sandbox.rotations import (
    euler_from_matrix, euler_from_quat, euler_rates_jacobian, GimbalLockWarning,
    matrix_from_angle, matrix_from_euler, quat_from_euler, unwrap_euler,
)
from sandbox.rotations import (
    axis_angle_from_quat, check_quat, quat_angle_between, quat_canonical, quat_conjugate,
    quat_distance, quat_exp, quat_from_axis_angle, quat_identity, quat_inverse, quat_log,
    quat_multiply, quat_norm, quat_normalize, quat_rotate, random_quat,
)
from sandbox.rotations import (
    align_keys, quat_de_casteljau, quat_nlerp, quat_slerp, quat_squad, quat_squad_segment,
    squad_control_points, squad_controls,
)
from sandbox.rotations import QuaternionTrack
from sandbox.rotations import (
    check_rotation_matrix, matrix_from_axis_angle, matrix_from_quat, matrix_lerp,
    quat_from_matrix, quat_look_at, rotvec_from_matrix,
)

Q0 = np.array([0.9, 0.1, -0.3, 0.2])
Q1 = np.array([0.2, 0.7, 0.1, -0.6])
KEYS = np.array([[1.0, 0, 0, 0], [0.8, 0.6, 0, 0], [0.8, 0, 0.6, 0]])
R = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])  # +90 degrees about z
TRACK = QuaternionTrack([0.0, 1.0, 2.0], KEYS)

# (entry, keyword arguments that work, parameter to spoil): every array or scalar input
ENTRIES = [
    (quat_multiply, dict(q1=Q0, q2=Q1), "q1"),
    (quat_multiply, dict(q1=Q0, q2=Q1), "q2"),
    (quat_conjugate, dict(q=Q0), "q"),
    (quat_norm, dict(q=Q0), "q"),
    (quat_normalize, dict(q=Q0), "q"),
    (quat_inverse, dict(q=Q0), "q"),
    (quat_rotate, dict(q=Q0, p=[1.0, 2.0, 3.0]), "q"),
    (quat_rotate, dict(q=Q0, p=[1.0, 2.0, 3.0]), "p"),
    (quat_from_axis_angle, dict(axis=[0.0, 0.0, 1.0], angle=0.5), "axis"),
    (quat_from_axis_angle, dict(axis=[0.0, 0.0, 1.0], angle=0.5), "angle"),
    (axis_angle_from_quat, dict(q=Q0), "q"),
    (quat_canonical, dict(q=Q0), "q"),
    (quat_angle_between, dict(q0=Q0, q1=Q1), "q0"),
    (quat_angle_between, dict(q0=Q0, q1=Q1), "q1"),
    (quat_distance, dict(q0=Q0, q1=Q1), "q1"),
    (quat_exp, dict(w=[0.0, 0.1, 0.2, 0.3]), "w"),
    (quat_log, dict(q=Q0), "q"),
    (quat_slerp, dict(q0=Q0, q1=Q1, t=0.3), "q0"),
    (quat_slerp, dict(q0=Q0, q1=Q1, t=0.3), "t"),
    (quat_slerp, dict(q0=np.tile(Q0, (300, 1)), q1=Q1, t=0.3), "q0"),  # the blocked kernel
    (quat_nlerp, dict(q0=Q0, q1=Q1, t=0.3), "q1"),
    (quat_nlerp, dict(q0=Q0, q1=Q1, t=0.3), "t"),
    (align_keys, dict(Q=KEYS), "Q"),
    (quat_de_casteljau, dict(control_points=KEYS, t=[0.3]), "control_points"),
    (quat_de_casteljau, dict(control_points=KEYS, t=[0.3]), "t"),
    (squad_control_points, dict(Q=KEYS), "Q"),
    (squad_controls, dict(Q=KEYS, dt=[0.5, 1.0]), "Q"),
    (squad_controls, dict(Q=KEYS, dt=[0.5, 1.0]), "dt"),
    (quat_squad_segment, dict(q0=Q0, q1=Q1, a0=Q0, a1=Q1, u=0.3), "a1"),
    (quat_squad_segment, dict(q0=Q0, q1=Q1, a0=Q0, a1=Q1, u=0.3), "u"),
    (quat_squad, dict(Q=KEYS, u=[0.5]), "u"),
    (QuaternionTrack, dict(times=[0.0, 1.0, 2.0], Q=KEYS), "times"),
    (QuaternionTrack, dict(times=[0.0, 1.0, 2.0], Q=KEYS), "Q"),
    (TRACK.__call__, dict(t=[0.5]), "t"),
    (TRACK.angular_velocity, dict(t=[0.5]), "t"),
    (TRACK.sample, dict(fps=30.0), "fps"),
    (matrix_from_quat, dict(q=Q0), "q"),
    (matrix_from_quat, dict(q=np.tile(Q0, (300, 1))), "q"),  # the blocked fast path
    (quat_from_matrix, dict(R=R), "R"),
    (rotvec_from_matrix, dict(R=R), "R"),
    (rotvec_from_matrix, dict(R=R, tol=1e-6), "tol"),
    (matrix_from_axis_angle, dict(axis=[0.0, 0.0, 1.0], angle=0.5), "axis"),
    (matrix_from_axis_angle, dict(axis=[0.0, 0.0, 1.0], angle=0.5), "angle"),
    (quat_look_at, dict(eye=[1.0, 2.0, 3.0], target=[0.0, 0.5, 0.0]), "eye"),
    (quat_look_at, dict(eye=[1.0, 2.0, 3.0], target=[0.0, 0.5, 0.0]), "target"),
    (quat_look_at, dict(eye=[1.0, 2.0, 3.0], target=[0.0, 0.5, 0.0], up=[0.0, 1.0, 0.5]), "up"),
    (quat_from_matrix, dict(R=R, tol=1e-6), "tol"),
    (check_rotation_matrix, dict(name="R", R=R, tol=1e-6), "tol"),
    (matrix_lerp, dict(R0=R, R1=R.T, t=0.5), "t"),
    (matrix_from_euler, dict(angles=[0.1, 0.2, 0.3], order="XYZ"), "angles"),
    (quat_from_euler, dict(angles=[0.1, 0.2, 0.3], order="XYZ"), "angles"),
    (euler_from_quat, dict(q=Q0, order="ZYX"), "q"),
    (euler_from_matrix, dict(R=R, order="ZYX", tol=1e-6), "tol"),
    (euler_rates_jacobian, dict(angles=[0.1, 0.2, 0.3], order="XYZ"), "angles"),
    (matrix_from_angle, dict(axis="Y", angle=[0.1, 0.2]), "angle"),
    (unwrap_euler, dict(angles=[[0.1, 0.2, 0.3], [3.0, -3.0, 0.5]]), "angles"),
]


@pytest.mark.parametrize("entry", ENTRIES, ids=entry_label)
def test_complex_input_is_refused_by_name(entry):
    assert_complex_refused(entry)


@pytest.mark.parametrize("entry", ENTRIES, ids=entry_label)
def test_nan_is_refused_by_name(entry):
    fn, kwargs, name = entry
    with pytest.raises(ValueError, match=f"`{name}`"):
        fn(**spoiled(kwargs, name, lambda a: np.where(a.ravel()[0] == a, np.nan, a)))


@pytest.mark.parametrize("entry", ENTRIES, ids=entry_label)
def test_text_is_refused_by_name(entry):
    fn, kwargs, name = entry
    with pytest.raises(ValueError, match=f"`{name}`"):
        fn(**{**kwargs, name: "abc"})


# -- normalisation of huge and tiny quaternions -----------------------------------------------

unit_quats = st.lists(st.floats(-1.0, 1.0), min_size=4, max_size=4).map(np.array).filter(
    lambda q: np.linalg.norm(q) > 0.1)


@given(unit_quats, st.integers(-11, 307))
@example(np.array([1.0, 1.0, 0.0, 0.0]), 200)  # the square of 1e200 overflows
def test_normalising_a_scaled_quaternion_is_exact(q, exponent):
    scaled = q * 10.0**exponent
    expected = q / np.linalg.norm(q)
    np.testing.assert_allclose(quat_normalize(scaled), expected, rtol=0, atol=4e-16)
    np.testing.assert_allclose(check_quat("q", scaled, normalize=True), expected, rtol=0,
                               atol=4e-16)


@given(unit_quats, st.integers(-300, 307))
@example(np.array([1.0, 1.0, 0.0, 0.0]), -300)  # the square of 1e-300 underflows to 0
def test_the_norm_of_a_scaled_quaternion_scales(q, exponent):
    scale = 10.0**exponent
    assert quat_norm(q * scale) == pytest.approx(np.linalg.norm(q) * scale, rel=1e-15)


@given(unit_quats, st.integers(150, 300))
def test_rotations_by_huge_quaternions_are_rotations(q, exponent):
    p = np.array([0.3, -1.2, 2.0])
    big = q * 10.0**exponent
    np.testing.assert_allclose(quat_rotate(big, p), quat_rotate(q, p), atol=1e-14)
    np.testing.assert_allclose(matrix_from_quat(big), matrix_from_quat(q), atol=1e-15)
    np.testing.assert_allclose(quat_slerp(big, Q1, 0.3), quat_slerp(q, Q1, 0.3), atol=1e-15)
    np.testing.assert_allclose(quat_nlerp(big, Q1, 0.3), quat_nlerp(q, Q1, 0.3), atol=1e-15)
    assert quat_angle_between(big, q) == pytest.approx(0.0, abs=3e-8)
    # ln|q| is representable although |q|^2 is not
    assert quat_log(big)[0] == pytest.approx(np.log(np.linalg.norm(q)) + exponent * np.log(10))
    inverse = quat_inverse(big)
    np.testing.assert_allclose(quat_multiply(big, inverse), [1, 0, 0, 0], atol=1e-15)


def test_the_example_of_the_tracker():
    rotated = quat_rotate([1e200, 1e200, 0, 0], [0.0, 1.0, 0.0])  # 90 degrees about x
    np.testing.assert_allclose(rotated, [0.0, 0.0, 1.0], atol=1e-15)


def test_tiny_vector_parts_give_their_axis_and_angle():
    axis, angle = axis_angle_from_quat([1.0, 0.0, 3e-170, 4e-170])
    np.testing.assert_allclose(axis, [0.0, 0.6, 0.8], rtol=1e-15)
    assert angle == pytest.approx(1e-169, rel=1e-15)
    np.testing.assert_allclose(quat_log([1.0, 0.0, 3e-170, 4e-170])[1:], [0, 3e-170, 4e-170],
                               rtol=1e-15)


def test_a_huge_axis_is_normalised():
    np.testing.assert_allclose(quat_from_axis_angle([0.0, 0.0, 1e300], np.pi),
                               [0.0, 0.0, 0.0, 1.0], atol=1e-16)


@pytest.mark.parametrize("call, names", [
    (lambda: quat_norm([1.7e308, 1.7e308, 0, 0]), "`q`"),
    (lambda: quat_multiply([1e300, 0, 0, 0], [1e300, 0, 0, 0]), "`q1` and `q2`"),
    (lambda: quat_exp([800.0, 0, 0, 0]), "`w`"),
    (lambda: quat_rotate(Q0, [1.7e308, 1.7e308, 0.0]), "`p`"),
    (lambda: matrix_lerp(np.eye(3), np.diag([-1.0, -1.0, 1.0]), 1.7e308), "`t`"),
])
def test_results_beyond_the_float_range_raise_instead_of_inf(call, names):
    with pytest.raises(ValueError, match=f"{names}.*overflows"):
        call()


finite = st.floats(allow_nan=False, allow_infinity=False)


@given(st.lists(finite, min_size=4, max_size=4), st.lists(finite, min_size=4, max_size=4),
       finite)
@example([1.0, 0.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0], 1e308)  # equal keys far outside [0, 1]
def test_finite_quaternions_give_finite_results_or_a_clear_error(a, b, t):
    for call in (lambda: quat_multiply(a, b), lambda: quat_slerp(a, b, t),
                 lambda: quat_nlerp(a, b, t), lambda: quat_rotate(a, b[:3]),
                 lambda: quat_log(a), lambda: quat_inverse(a), lambda: matrix_from_quat(a),
                 lambda: quat_angle_between(a, b), lambda: euler_from_quat(a, "XYZ")):
        try:
            with np.errstate(over="raise", invalid="raise", divide="raise"), \
                    warnings.catch_warnings():  # none inside; gimbal lock is documented
                warnings.simplefilter("ignore", GimbalLockWarning)
                out = call()
        except ValueError as exc:
            assert "`" in str(exc)  # the message names a parameter
            continue
        except FloatingPointError:
            pytest.fail("a floating-point exception escaped")
        assert np.isfinite(out).all()


def test_nlerp_far_outside_the_keys_keeps_the_direction():
    np.testing.assert_allclose(quat_nlerp(Q0, Q0, 1e308), Q0 / np.linalg.norm(Q0), atol=1e-15)
    far = quat_nlerp(Q0, Q1, 1e308)
    a, b = Q0 / np.linalg.norm(Q0), Q1 / np.linalg.norm(Q1)
    np.testing.assert_allclose(far, (b - a) / np.linalg.norm(b - a), atol=1e-12)


def test_slerp_of_equal_keys_far_outside_them_stays_on_the_key():
    unit = Q0 / np.linalg.norm(Q0)
    for q0 in (Q0, np.tile(Q0, (300, 1))):  # the checked path and the blocked fast path
        np.testing.assert_allclose(quat_slerp(q0, Q0, 1e300), np.broadcast_to(unit, q0.shape),
                                   atol=1e-15)
    with pytest.raises(ValueError, match="`t` is too far outside"):
        quat_slerp(Q0, Q1, 1.7e308)  # the angle t θ itself overflows


def test_matrix_lerp_far_outside_the_keys_does_not_cancel():
    np.testing.assert_allclose(matrix_lerp(R, R, 1e300), R)


# -- arguments of the wrong kind, numbers in helpers, shapes ----------------------------------

@pytest.mark.parametrize("call, name", [
    (lambda: quat_from_axis_angle([0, 0, 1], 30, degrees="yes"), "degrees"),
    (lambda: axis_angle_from_quat(Q0, degrees=1.0), "degrees"),
    (lambda: quat_angle_between(Q0, Q1, degrees=None), "degrees"),
    (lambda: quat_slerp(Q0, Q1, 0.5, shortest="no"), "shortest"),
    (lambda: quat_slerp(np.tile(Q0, (300, 1)), Q1, 0.5, shortest=np.array([1, 0])), "shortest"),
    (lambda: quat_nlerp(Q0, Q1, 0.5, shortest=2), "shortest"),
    (lambda: quat_de_casteljau(KEYS, 0.5, shortest=[True]), "shortest"),
    (lambda: matrix_from_euler([0, 0, 0], "XYZ", intrinsic="fixed"), "intrinsic"),
    (lambda: euler_from_quat(Q0, "XYZ", degrees=np.array([1, 1])), "degrees"),
    (lambda: check_quat("q", Q0, normalize="yes"), "normalize"),
    (lambda: check_quat(3, Q0), "name"),
    (lambda: check_rotation_matrix("R", R, dims=(2.0,)), "dims"),
    (lambda: check_rotation_matrix("R", R, dims=3.5), "dims"),
    (lambda: quat_identity(2.0), "shape"),
    (lambda: quat_identity(-1), "shape"),
    (lambda: quat_identity((2, True)), "shape"),
    (lambda: random_quat(0, 2.0), "size"),
    (lambda: random_quat(0, (3, -1)), "size"),
    (lambda: random_quat(-1, 2), "rng"),
    (lambda: random_quat(True, 2), "rng"),
    (lambda: random_quat(1.5, 2), "rng"),
    (lambda: QuaternionTrack([0, 1], KEYS[:2], interpolation=np.array(["slerp"] * 2)),
     "interpolation"),
])
def test_wrong_kinds_are_refused_by_name(call, name):
    with pytest.raises(ValueError, match=f"`{name}`"):
        call()


@pytest.mark.parametrize("call, names", [
    (lambda: quat_multiply(np.ones((2, 4)), np.ones((3, 4))), ("`q1`", "`q2`")),
    (lambda: quat_rotate(np.ones((2, 4)), np.ones((3, 3))), ("`q`", "`p`")),
    (lambda: quat_from_axis_angle(np.ones((2, 3)), [1.0, 2.0, 3.0]), ("`axis`", "`angle`")),
    (lambda: quat_angle_between(np.ones((2, 4)), np.ones((3, 4))), ("`q0`", "`q1`")),
    (lambda: quat_distance(np.ones((2, 4)), np.ones((3, 4))), ("`q0`", "`q1`")),
    (lambda: quat_slerp(np.ones((2, 4)), np.ones((3, 4)), 0.5), ("`q0`", "`q1`")),
    (lambda: quat_slerp(np.ones((3, 4)), Q1, [0.1, 0.2]), ("`q0`", "`t`")),
    (lambda: quat_nlerp(np.ones((2, 4)), Q1, [0.1, 0.2, 0.3]), ("`q0`", "`t`")),
    (lambda: quat_squad_segment(np.ones((2, 4)), np.ones((3, 4)), Q0, Q1, 0.5), ("`q0`", "`q1`")),
    (lambda: quat_squad_segment(np.ones((3, 4)), Q1, Q0, Q1, [0.1, 0.2]), ("`q0`", "`u`")),
    (lambda: matrix_lerp(np.tile(R, (2, 1, 1)), R, [0.1, 0.2, 0.3]), ("`R0`", "`t`")),
])
def test_shapes_that_do_not_broadcast_are_named(call, names):
    with pytest.raises(ValueError, match="broadcast") as info:
        call()
    assert all(name in str(info.value) for name in names)


def test_batches_have_a_documented_limit(monkeypatch):
    with pytest.raises(ValueError, match=r"limit 50,000,000; raise sandbox.rotations.quaternion.MAX_BATCH"):
        random_quat(0, 10**12)
    with pytest.raises(ValueError, match="MAX_BATCH"):
        quat_identity((10**6, 10**6))
    monkeypatch.setattr(quaternion, "MAX_BATCH", 10)
    assert random_quat(0, 10).shape == (10, 4)
    with pytest.raises(ValueError, match="limit 10"):
        random_quat(0, 11)


# -- tolerances ------------------------------------------------------------------------------

NOT_A_ROTATION = np.ones((3, 3))


@pytest.mark.parametrize("tol", [np.nan, np.inf, -1.0, -1e-9, 1 + 1j, "1e-6", None, True])
def test_a_bad_tolerance_cannot_switch_off_the_rotation_check(tol):
    for call in (lambda: quat_from_matrix(NOT_A_ROTATION, tol=tol),
                 lambda: euler_from_matrix(NOT_A_ROTATION, "XYZ", tol=tol),
                 lambda: check_rotation_matrix("R", NOT_A_ROTATION, tol=tol)):
        with pytest.raises(ValueError, match="`tol`"):
            call()
    with pytest.raises(ValueError, match="`tol`"):
        quat_from_matrix(R, tol=tol)  # refused even for a valid matrix


def test_a_zero_tolerance_is_exact_and_huge_entries_fail_the_check():
    np.testing.assert_allclose(quat_from_matrix(np.eye(3), tol=0.0), [1, 0, 0, 0])
    with pytest.raises(ValueError, match="not orthonormal: max error inf"):
        quat_from_matrix(np.full((3, 3), 1e300))


# -- quaternion tracks -------------------------------------------------------------------------

def test_quaternion_track_frames_have_a_limit():
    with pytest.raises(ValueError, match=r"`fps` = 1e\+09 .* limit 1,000,000.*MAX_FRAMES"):
        TRACK.sample(1e9)


def test_quaternion_keys_too_close_for_a_finite_angular_velocity_are_refused():
    with pytest.raises(ValueError, match="`times` must be far enough apart.*index 1"):
        QuaternionTrack([0.0, 1e-310, 2e-310], KEYS)
    with pytest.raises(ValueError, match="`times` must span a finite duration"):
        QuaternionTrack([-1e308, 0.0, 1e308], KEYS)
    close = QuaternionTrack([0.0, 1e-300, 2e-300], KEYS)  # close, but representable
    assert np.isfinite(close.angular_velocity([0.0, 5e-301, 1.5e-300])).all()
