"""Tests for sandbox.rotations.interpolation (slerp, nlerp, de Casteljau, squad) and
sandbox.rotations.quaternion_track (keyframed orientations, built on them).

scipy's Slerp and Rotation (scalar-LAST quaternions, converted below) are the independent
reference; the continuity claims are checked with finite differences.
"""

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation, Slerp

from sandbox.rotations import (
    quat_angle_between, quat_conjugate, quat_from_axis_angle, quat_multiply, random_quat,
)
from sandbox.rotations import (
    align_keys, quat_de_casteljau, quat_nlerp, quat_slerp, quat_squad, quat_squad_segment,
    squad_control_points,
)
from sandbox.rotations import QuaternionTrack

TOL = 1e-12
IDENTITY = np.array([1.0, 0.0, 0.0, 0.0])


def to_scipy(q):
    return np.roll(np.asarray(q, dtype=float), -1, axis=-1)


def from_scipy(x):
    return np.roll(np.asarray(x, dtype=float), 1, axis=-1)


def same_rotation_error(a, b):
    """Largest min(|a - b|, |a + b|): q and -q count as equal."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    return float(np.max(np.minimum(np.linalg.norm(a - b, axis=-1), np.linalg.norm(a + b, axis=-1))))


def angular_speed(curve, t, h=1e-6):
    """|ω| = 2 |dq/dt| for a unit-quaternion curve, by central differences."""
    return 2 * np.linalg.norm((curve(t + h) - curve(t - h)) / (2 * h), axis=-1)


def one_sided_velocities(curve, t, h=1e-5):
    """Second-order one-sided dq/dt just left and just right of t."""
    left = (3 * curve(t) - 4 * curve(t - h) + curve(t - 2 * h)) / (2 * h)
    right = (-3 * curve(t) + 4 * curve(t + h) - curve(t + 2 * h)) / (2 * h)
    return left, right


def random_track_keys(rng, n=6):
    return np.cumsum(rng.uniform(0.3, 2.0, n)), random_quat(rng, n)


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


def test_track_keys_are_aligned_without_changing_rotations():
    rng = np.random.default_rng(4)
    times, Q = random_track_keys(rng)
    flipped = Q * np.array([1, -1, 1, -1, -1, 1])[:, None]
    a, b = QuaternionTrack(times, Q), QuaternionTrack(times, flipped)
    t = np.linspace(times[0], times[-1], 50)
    assert same_rotation_error(a(t), b(t)) < TOL
    aligned = b.aligned_keys
    assert np.all(np.sum(aligned[1:] * aligned[:-1], axis=-1) >= 0)
    assert same_rotation_error(aligned, Q) < TOL
    np.testing.assert_allclose(b.keys.Q, flipped)  # keys as given


@pytest.mark.parametrize("interpolation", ["slerp", "squad", "nlerp", "step"])
def test_track_passes_through_keys_and_clamps(interpolation):
    rng = np.random.default_rng(5)
    times, Q = random_track_keys(rng)
    track = QuaternionTrack(times, 2.0 * Q, interpolation=interpolation)
    assert same_rotation_error(track(times), Q) < TOL
    np.testing.assert_allclose(np.linalg.norm(track(np.linspace(0, 12, 40)), axis=-1), 1.0)
    before, after = times[0] - 1.0, times[-1] + 1.0
    assert same_rotation_error(track([before, after]), Q[[0, -1]]) < TOL
    np.testing.assert_array_equal(track.angular_velocity([before, after]), 0.0)
    assert track(0.5 * (times[0] + times[1])).shape == (4,)
    assert track.angular_velocity(times[1]).shape == (3,)


def test_step_track_holds_previous_key():
    times, Q = [0.0, 1.0, 2.0], random_quat(6, 3)
    track = QuaternionTrack(times, Q, interpolation="step")
    t = np.array([0.0, 0.99, 1.0, 1.5, 2.0])
    assert same_rotation_error(track(t), Q[[0, 0, 1, 1, 2]]) < TOL
    np.testing.assert_array_equal(track.angular_velocity(t), 0.0)


def test_slerp_track_angular_velocity_is_the_key_rotation_vector_over_the_step():
    times, Q = [0.0, 0.5, 2.0], random_quat(7, 3)
    track = QuaternionTrack(times, Q)
    rots = Rotation.from_quat(to_scipy(Q))
    for k, t in ((0, 0.2), (1, 1.1)):
        world = (rots[k + 1] * rots[k].inv()).as_rotvec()  # the turn from key k to k + 1
        expected = world / (times[k + 1] - times[k])
        np.testing.assert_allclose(track.angular_velocity(t), expected, atol=1e-12)


def test_sample_and_repr():
    track = QuaternionTrack([0.0, 1.0], random_quat(8, 2), interpolation="nlerp")
    times, values = track.sample(fps=10)
    assert times.shape == (11,) and values.shape == (11, 4)
    assert "2 keys" in repr(track) and "'nlerp'" in repr(track)
    assert track.duration == 1.0


# -- (c) finite differences: speeds and continuity --------------------------------------------
def test_slerp_speed_is_constant_and_nlerp_speed_is_not():
    q1 = quat_from_axis_angle([0, 0, 1], 120, degrees=True)
    t = np.linspace(0.02, 0.98, 25)
    slerp_speed = angular_speed(lambda x: quat_slerp(IDENTITY, q1, x), t)
    nlerp_speed = angular_speed(lambda x: quat_nlerp(IDENTITY, q1, x), t)
    np.testing.assert_allclose(slerp_speed, np.deg2rad(120), rtol=1e-8)
    assert nlerp_speed.max() / nlerp_speed.min() > 1.3  # faster in the middle
    assert np.argmax(nlerp_speed) == len(t) // 2


@pytest.mark.parametrize("interpolation", ["slerp", "squad", "nlerp", "step"])
def test_track_derivatives_match_finite_differences(interpolation):
    rng = np.random.default_rng(9)
    times, Q = random_track_keys(rng)
    track = QuaternionTrack(times, Q, interpolation=interpolation)
    t = np.linspace(times[0], times[-1], 301)
    t = t[np.min(np.abs(t[:, None] - times), axis=1) > 1e-4]  # keep clear of the keys
    h = 1e-6
    fd = (track(t + h) - track(t - h)) / (2 * h)
    np.testing.assert_allclose(track.derivative(t), fd, atol=1e-7)
    speed = np.linalg.norm(track.angular_velocity(t), axis=-1)
    np.testing.assert_allclose(speed, angular_speed(track, t), atol=1e-7)


def test_squad_track_is_c1_at_keys_with_unequal_spacing():
    rng = np.random.default_rng(10)
    times, Q = random_track_keys(rng, n=7)
    squad = QuaternionTrack(times, Q, interpolation="squad")
    slerp = QuaternionTrack(times, Q, interpolation="slerp")
    for tk in times[1:-1]:
        left, right = one_sided_velocities(squad, tk)
        np.testing.assert_allclose(left, right, atol=1e-6)
        np.testing.assert_allclose(squad.derivative(tk), right, atol=1e-6)
        left, right = one_sided_velocities(slerp, tk)  # the contrast: slerp has corners
        assert np.max(np.abs(left - right)) > 1e-2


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
        (lambda: QuaternionTrack([0.0, 1.0, 1.0], random_quat(0, 3)), "`times` must be strictly"),
        (lambda: QuaternionTrack([0.0], [IDENTITY]), "`times` must hold at least 2 keys"),
        (lambda: QuaternionTrack([0.0, 1.0], random_quat(0, 3)), "`Q` must have one quaternion"),
        (lambda: QuaternionTrack([0.0, 1.0], IDENTITY), r"`Q` must have shape \(n, 4\)"),
        (lambda: QuaternionTrack([[0.0, 1.0]], random_quat(0, 2)), "`times` must have 1"),
        (lambda: QuaternionTrack([0, 1], random_quat(0, 2), interpolation="cubic"),
         "`interpolation` must be one of"),
        (lambda: QuaternionTrack([0, 1], random_quat(0, 2), extrapolation="cycle"),
         "`extrapolation` must be one of"),
        (lambda: QuaternionTrack([0, 1], random_quat(0, 2))(np.zeros((2, 2))), "`t` must have"),
        (lambda: QuaternionTrack([0, 1], random_quat(0, 2)).sample(fps=0), "`fps` must be"),
    ],
)
def test_errors_name_the_parameter(call, match):
    with pytest.raises(ValueError, match=match):
        call()


def test_blocked_fast_path_matches_the_checked_path_on_large_batches():
    # Large inputs take a blocked path with cheap finiteness checks; small ones the checked path.
    rng = np.random.default_rng(42)
    q0 = rng.normal(size=(20_000, 4))
    q1 = rng.normal(size=(20_000, 4))
    t = rng.uniform(-0.5, 1.5, 20_000)
    whole = quat_slerp(q0, q1, t)
    pieces = np.concatenate([quat_slerp(q0[i:i + 100], q1[i:i + 100], t[i:i + 100])
                             for i in range(0, 20_000, 100)])
    np.testing.assert_allclose(whole, pieces, rtol=1e-12, atol=1e-12)
    bad = q0.copy()
    bad[15_000, 2] = np.nan
    with pytest.raises(ValueError, match=r"`q0` must be finite"):
        quat_slerp(bad, q1, t)


def slerp_in_small_pieces(q0, q1, t, shortest=True):
    """quat_slerp on broadcast, flattened input in pieces of 100: always the checked path."""
    lead = np.broadcast_shapes(np.shape(q0)[:-1], np.shape(q1)[:-1], np.shape(t))
    a = np.broadcast_to(q0, lead + (4,)).reshape(-1, 4)
    b = np.broadcast_to(q1, lead + (4,)).reshape(-1, 4)
    u = np.broadcast_to(t, lead).reshape(-1)
    pieces = [quat_slerp(a[i:i + 100], b[i:i + 100], u[i:i + 100], shortest=shortest)
              for i in range(0, a.shape[0], 100)]
    return np.concatenate(pieces).reshape(lead + (4,))


def awkward_pairs(n, rng, shortest, rescale):
    """n unit pairs with the fast path's special rows; with ``rescale``, non-unit norms too.

    Rows 0-9: q1 = q0 (θ = 0, the limit branch); rows 10-19: q1 = -q0 (flipped by
    ``shortest``, replaced otherwise); row 20: q0 . q1 = -0.0 exactly (no flip: it is not
    negative). ``rescale`` varies the norms from row n // 2 on, so that blocks of unit
    input (which skip the normalisation) and of non-unit input both occur.
    """
    q0, q1 = random_quat(rng, n), random_quat(rng, n)
    q1[:10] = q0[:10]
    q1[10:20] = -q0[10:20] if shortest else random_quat(rng, 10)
    q0[20], q1[20] = [1.0, 0.0, 0.0, 0.0], [-0.0, -1.0, -0.0, -0.0]
    if rescale:
        q0[n // 2:] *= rng.uniform(0.01, 100.0, (n - n // 2, 1))
        q1[n // 2:] *= rng.uniform(0.01, 100.0, (n - n // 2, 1))
    return q0, q1


@pytest.mark.parametrize("rescale", [False, True])
@pytest.mark.parametrize("shortest", [True, False])
@pytest.mark.parametrize("offset", [0, -1, 1, 8195])  # around one and several blocks
def test_fast_path_at_block_boundaries_matches_checked_path_and_oracle(offset, shortest,
                                                                         rescale):
    from sandbox.rotations.interpolation import _BLOCK
    n = _BLOCK + offset
    rng = np.random.default_rng(n + shortest)
    q0, q1 = awkward_pairs(n, rng, shortest, rescale)
    t = rng.uniform(-0.5, 1.5, n)  # outside [0, 1] the arc continues
    whole = quat_slerp(q0, q1, t, shortest=shortest)
    assert whole.shape == (n, 4)
    np.testing.assert_allclose(whole, slerp_in_small_pieces(q0, q1, t, shortest),
                               rtol=1e-12, atol=1e-12)
    for i in [*range(10), 10, 15, 20, n // 2 - 1, n // 2, n - 1]:  # the slow oracle
        a, b = q0[i] / np.linalg.norm(q0[i]), q1[i] / np.linalg.norm(q1[i])
        if shortest and np.dot(a, b) < 0:
            b = -b
        want = a * (1 - t[i]) + b * t[i] if np.allclose(a, b) else oracle_slerp_4d(a, b, t[i])
        np.testing.assert_allclose(whole[i], want, atol=1e-12)
    half = t[20] * np.pi / 2  # -0.0 is not negative: q1 is kept as given, not flipped
    np.testing.assert_allclose(whole[20], [np.cos(half), -np.sin(half), 0, 0], atol=1e-12)


def test_fast_path_keeps_every_broadcast_shape():
    from sandbox.rotations.interpolation import _FEW
    rng = np.random.default_rng(7)
    many = random_quat(rng, 2 * _FEW)
    grid = random_quat(rng, (20, 1)) * 3.0
    cases = [
        (many[0], many, 0.3),                                   # one q0 against many q1
        (many, many[::-1], rng.uniform(0, 1, (3, 1, 1))[..., 0]),  # t adds a leading axis
        (grid, random_quat(rng, (1, 30)), rng.uniform(0, 1, (20, 30))),
        (many.reshape(2, _FEW, 4), many[0], rng.uniform(0, 1, _FEW)),
        (many, random_quat(rng, (2 * _FEW, 2)).reshape(-1, 8)[:, 4:], 0.5),  # non-contiguous
    ]
    for q0, q1, t in cases:
        want = slerp_in_small_pieces(q0, q1, t)
        got = quat_slerp(q0, q1, t)
        assert got.shape == want.shape
        np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-12)
    assert quat_slerp(many[0], many[1], 0.5).shape == (4,)  # n = 1: the checked path
