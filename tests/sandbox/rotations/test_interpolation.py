"""Tests for sandbox.rotations.interpolation (slerp, nlerp, de Casteljau, squad); the keyframed
orientations built on them are tested in test_quaternion_track.py.

scipy's Slerp and Rotation (scalar-LAST quaternions, converted by the shared helpers of
tests/quaternions.py) are the independent reference; the continuity claims are checked with
finite differences.
"""

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from quaternions import (
    angular_speed, from_scipy, one_sided_velocities, same_rotation_error, to_scipy,
)
from scipy.spatial.transform import Rotation, Slerp

from sandbox.rotations import (
    quat_angle_between, quat_conjugate, quat_from_axis_angle, quat_multiply, random_quat,
)
from sandbox.rotations import (
    align_keys, quat_de_casteljau, quat_nlerp, quat_slerp, quat_squad, quat_squad_segment,
    squad_control_points, squad_controls,
)

TOL = 1e-12
IDENTITY = np.array([1.0, 0.0, 0.0, 0.0])


# -- (a) reference values ---------------------------------------------------------------------
def test_slerp_and_nlerp_at_a_quarter_of_120_degrees():
    q1 = quat_from_axis_angle([0, 0, 1], 120, degrees=True)
    assert quat_angle_between(IDENTITY, quat_slerp(IDENTITY, q1, 0.25), degrees=True) == \
        pytest.approx(30.0, abs=1e-10)
    nlerp_angle = quat_angle_between(IDENTITY, quat_nlerp(IDENTITY, q1, 0.25), degrees=True)
    exact = np.rad2deg(2 * np.arctan2(0.25 * np.sin(np.pi / 3), 0.75 + 0.25 * np.cos(np.pi / 3)))
    assert nlerp_angle == pytest.approx(exact, abs=1e-10)
    assert nlerp_angle == pytest.approx(27.8, abs=0.05)


def test_slerp_endpoints_and_midpoint_axis():
    q0 = quat_from_axis_angle([1, 0, 0], 0.4)
    q1 = quat_from_axis_angle([1, 0, 0], 2.0)
    out = quat_slerp(q0, q1, [0.0, 0.5, 1.0])
    np.testing.assert_allclose(out[0], q0, atol=TOL)
    np.testing.assert_allclose(out[2], q1, atol=TOL)
    np.testing.assert_allclose(out[1], quat_from_axis_angle([1, 0, 0], 1.2), atol=TOL)


def test_shortest_path_flag():
    q0 = IDENTITY
    q1 = -quat_from_axis_angle([0, 1, 0], 0.5)  # same rotation as +q1, stored on the far side
    short = quat_slerp(q0, q1, 0.5)
    assert quat_angle_between(q0, short) == pytest.approx(0.25)
    long = quat_slerp(q0, q1, 0.5, shortest=False)  # the other way round: 2π - 0.5
    assert quat_angle_between(q0, long) == pytest.approx((2 * np.pi - 0.5) / 2)
    assert same_rotation_error(quat_nlerp(q0, q1, 0.3), quat_nlerp(q0, -q1, 0.3)) < TOL


def test_slerp_of_nearly_equal_keys_stays_unit_and_accurate():
    q0 = quat_from_axis_angle([0, 0, 1], 0.3)
    for gap in (0.0, 1e-12, 1e-8, 5e-5, 2e-4):
        q1 = quat_from_axis_angle([0, 0, 1], 0.3 + gap)
        out = quat_slerp(q0, q1, np.linspace(0, 1, 7))
        np.testing.assert_allclose(np.linalg.norm(out, axis=-1), 1.0, atol=1e-15)
        expected = quat_from_axis_angle([0, 0, 1], 0.3 + gap * np.linspace(0, 1, 7))
        np.testing.assert_allclose(out, expected, atol=1e-15)


def test_de_casteljau_endpoints_and_two_points_is_slerp():
    rng = np.random.default_rng(0)
    P = align_keys(random_quat(rng, 4))
    ends = quat_de_casteljau(P, [0.0, 1.0])
    np.testing.assert_allclose(ends, P[[0, -1]], atol=TOL)
    t = np.linspace(0, 1, 9)
    np.testing.assert_allclose(quat_de_casteljau(P[:2], t), quat_slerp(P[0], P[1], t), atol=TOL)
    assert quat_de_casteljau(P, 0.5).shape == (4,)
    assert quat_de_casteljau(P, np.zeros((2, 3))).shape == (2, 3, 4)


def test_squad_with_two_keys_is_slerp():
    Q = random_quat(np.random.default_rng(1), 2)
    u = np.linspace(0, 1, 11)
    assert same_rotation_error(quat_squad(Q, u), quat_slerp(Q[0], Q[1], u)) < TOL


# -- (b) against scipy; properties ------------------------------------------------------------
def test_slerp_matches_scipy_slerp_per_pair():
    rng = np.random.default_rng(2)
    t = np.linspace(0, 1, 13)
    for _ in range(20):
        pair = random_quat(rng, 2)
        theirs = Slerp([0, 1], Rotation.from_quat(to_scipy(pair)))(t).as_quat()
        assert same_rotation_error(quat_slerp(pair[0], pair[1], t), from_scipy(theirs)) < TOL


def test_vectorised_slerp_over_many_pairs_matches_scipy():
    rng = np.random.default_rng(3)
    q0, q1, t = random_quat(rng, 500), random_quat(rng, 500), rng.uniform(0, 1, 500)
    r0, r1 = Rotation.from_quat(to_scipy(q0)), Rotation.from_quat(to_scipy(q1))
    theirs = r0 * Rotation.from_rotvec((r0.inv() * r1).as_rotvec() * t[:, None])
    assert same_rotation_error(quat_slerp(q0, q1, t), from_scipy(theirs.as_quat())) < TOL


@given(st.integers(0, 2**31), st.floats(0, 1))
def test_slerp_angle_is_linear_in_t(seed, t):
    q0, q1 = random_quat(seed, 2)
    total = quat_angle_between(q0, q1)
    assert quat_angle_between(q0, quat_slerp(q0, q1, t)) == pytest.approx(t * total, abs=1e-9)
    assert quat_angle_between(quat_slerp(q0, q1, t), q1) == pytest.approx((1 - t) * total,
                                                                         abs=1e-9)


# -- (c) finite differences: speeds and continuity --------------------------------------------
def test_slerp_speed_is_constant_and_nlerp_speed_is_not():
    q1 = quat_from_axis_angle([0, 0, 1], 120, degrees=True)
    t = np.linspace(0.02, 0.98, 25)
    slerp_speed = angular_speed(lambda x: quat_slerp(IDENTITY, q1, x), t)
    nlerp_speed = angular_speed(lambda x: quat_nlerp(IDENTITY, q1, x), t)
    np.testing.assert_allclose(slerp_speed, np.deg2rad(120), rtol=1e-8)
    assert nlerp_speed.max() / nlerp_speed.min() > 1.3  # faster in the middle
    assert np.argmax(nlerp_speed) == len(t) // 2


def test_uniform_squad_is_c1_in_u_and_passes_through_keys():
    Q = random_quat(11, 5)
    curve = lambda u: quat_squad(Q, u)  # noqa: E731
    assert same_rotation_error(curve(np.arange(5.0)), Q) < TOL
    for uk in (1.0, 2.0, 3.0):
        left, right = one_sided_velocities(curve, uk)
        np.testing.assert_allclose(left, right, atol=1e-6)


def test_cubic_de_casteljau_leaves_along_its_first_leg():
    """Shoemake's cubic: the angular velocity at t = 0 is 3 times the first leg's rotation."""
    P = align_keys(random_quat(12, 4))
    h = 1e-6
    dq = (-3 * quat_de_casteljau(P, 0.0) + 4 * quat_de_casteljau(P, h)
          - quat_de_casteljau(P, 2 * h)) / (2 * h)
    omega = 2 * quat_multiply(dq, quat_conjugate(P[0]))[1:]
    leg = (Rotation.from_quat(to_scipy(P[1])) * Rotation.from_quat(to_scipy(P[0])).inv())
    np.testing.assert_allclose(omega, 3 * leg.as_rotvec(), atol=1e-6)


# -- (d) slow obvious oracles, built on scipy's Rotation one sample at a time -----------------
def oracle_slerp(r0, r1, t):
    return r0 * Rotation.from_rotvec(t * (r0.inv() * r1).as_rotvec())


def oracle_slerp_4d(a, b, t):
    """Shoemake's formula on the 4D vectors as written, without a shortest-path flip."""
    theta = math.acos(max(-1.0, min(1.0, float(np.dot(a, b)))))
    return (math.sin((1 - t) * theta) * np.asarray(a) + math.sin(t * theta) * np.asarray(b)) \
        / math.sin(theta)


def oracle_de_casteljau(points, t):
    level = [Rotation.from_quat(to_scipy(p)) for p in points]
    while len(level) > 1:
        level = [oracle_slerp(a, b, t) for a, b in zip(level[:-1], level[1:])]
    return from_scipy(level[0].as_quat())


def oracle_squad_point(Q, k):
    r = [Rotation.from_quat(to_scipy(q)) for q in Q]
    ahead = (r[k].inv() * r[k + 1]).as_rotvec() / 2  # log(q_k^-1 q_k+1): half rotation vector
    behind = (r[k].inv() * r[k - 1]).as_rotvec() / 2
    return from_scipy((r[k] * Rotation.from_rotvec(2 * -(ahead + behind) / 4)).as_quat())


def test_de_casteljau_matches_oracle():
    P = align_keys(random_quat(13, 4))
    for t in (0.1, 0.45, 0.8):
        assert same_rotation_error(quat_de_casteljau(P, t), oracle_de_casteljau(P, t)) < 1e-12


def test_squad_control_points_and_segment_match_oracle():
    Q = align_keys(random_quat(14, 5))
    A = squad_control_points(Q)
    for k in range(1, 4):
        assert same_rotation_error(A[k], oracle_squad_point(Q, k)) < 1e-12
    np.testing.assert_allclose(A[[0, -1]], Q[[0, -1]])
    u = 0.3  # with these far-apart random keys A[1] . A[2] < 0: squad makes no sign flips
    assert np.dot(A[1], A[2]) < 0
    expected = oracle_slerp_4d(oracle_slerp_4d(Q[1], Q[2], u), oracle_slerp_4d(A[1], A[2], u),
                               2 * u * (1 - u))
    assert same_rotation_error(quat_squad_segment(Q[1], Q[2], A[1], A[2], u), expected) < 1e-12
    assert same_rotation_error(quat_squad(Q, 1 + u), expected) < 1e-12


def test_squad_controls_reduce_to_shoemakes_points_for_equal_spacings():
    Q = random_quat(15, 6)
    incoming, outgoing = squad_controls(Q, np.full(5, 0.7))
    np.testing.assert_allclose(outgoing, squad_control_points(Q), atol=TOL)
    np.testing.assert_allclose(incoming, squad_control_points(Q), atol=TOL)
    incoming, outgoing = squad_controls(Q, [0.2, 1.0, 0.5, 3.0, 0.1])
    np.testing.assert_allclose(incoming[[0, -1]], align_keys(Q)[[0, -1]], atol=TOL)
    assert same_rotation_error(outgoing[1:-1], squad_control_points(Q)[1:-1]) > 1e-3


def test_squad_controls_make_the_timed_curve_c1_at_the_keys():
    """Key k at time times[k]: the segment parameter u = (t - t_k) / dt_k."""
    Q, dt = align_keys(random_quat(16, 4)), np.array([0.3, 1.2, 0.6])
    times = np.concatenate([[0.0], np.cumsum(dt)])
    incoming, outgoing = squad_controls(Q, dt)

    def curve(t):
        k = np.clip(np.searchsorted(times, t, side="right") - 1, 0, 2)
        u = (t - times[k]) / dt[k]
        return quat_squad_segment(Q[k], Q[k + 1], outgoing[k], incoming[k + 1], u)

    for tk in times[1:-1]:
        left, right = one_sided_velocities(curve, tk)
        np.testing.assert_allclose(left, right, atol=1e-5)


# -- bad input --------------------------------------------------------------------------------
@pytest.mark.parametrize(
    "call, match",
    [
        (lambda: quat_slerp([0, 0, 0, 0], IDENTITY, 0.5), "`q0` must be a non-zero quaternion"),
        (lambda: quat_nlerp(IDENTITY, [0, 0, 0], 0.5), r"`q1` must have shape \(\.\.\., 4\)"),
        (lambda: quat_slerp(IDENTITY, -IDENTITY, 0.5, shortest=False), "`q1` must not be the"),
        (lambda: quat_nlerp(IDENTITY, [-1, 0, 0, 0], 0.5, shortest=False), "`q1`"),
        (lambda: quat_slerp(IDENTITY, IDENTITY, np.nan), "`t` must be finite"),
        (lambda: quat_de_casteljau([IDENTITY], 0.5), "`control_points` must have shape"),
        (lambda: quat_de_casteljau([IDENTITY, IDENTITY], 1.5), r"`t` must lie in \[0, 1\]"),
        (lambda: quat_squad([IDENTITY], 0.0), "`Q` must hold at least 2 keys"),
        (lambda: quat_squad([IDENTITY, IDENTITY], 1.5), r"`u` must lie in \[0, 1\]"),
        (lambda: squad_control_points(np.zeros((3, 4))), "`Q` must be a non-zero quaternion"),
        (lambda: quat_squad_segment(IDENTITY, IDENTITY, [0, 0, 0, 0], IDENTITY, 0.5), "`a0`"),
        (lambda: align_keys(IDENTITY), r"`Q` must have shape \(n, 4\)"),
        (lambda: squad_controls([IDENTITY], []), "`Q` must hold at least 2 keys"),
        (lambda: squad_controls([IDENTITY] * 3, [1.0]), r"`dt` must have one spacing .*\(2,\)"),
        (lambda: squad_controls([IDENTITY] * 3, [1.0, 0.0]), "`dt` must be positive; got 0"),
        (lambda: squad_controls([IDENTITY] * 3, [1.0, np.nan]), "`dt` must be finite"),
    ],
)
def test_errors_name_the_parameter(call, match):
    with pytest.raises(ValueError, match=match):
        call()

