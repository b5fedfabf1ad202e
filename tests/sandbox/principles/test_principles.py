"""Tests for sandbox.principles.principles: squash and stretch, bouncing ball, spring chain, phases."""

import numpy as np
import pytest
from hypothesis import example, given
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from sandbox.principles import (
    bouncing_ball, deformation_matrix, exaggerate, quat_aligning_y, spring_chain,
    spring_chain_max_dt, squash_stretch, StabilityWarning, three_phase_motion,
)
from sandbox.principles.principles import MAX_FRAMES, _matrix_from_quat

Y = np.array([0.0, 1.0, 0.0])


# -- squash and stretch ---------------------------------------------------------------------

def test_volume_is_kept_to_1e_12():
    rng = np.random.default_rng(20)
    v = rng.normal(scale=rng.uniform(0, 30, (5000, 1)), size=(5000, 3))
    contact = rng.random(5000) < 0.3
    for kw in ({}, {"gain": 2.0, "max_stretch": 5.0}, {"rigid": True}):
        scales, _ = squash_stretch(v, contact, **kw)
        np.testing.assert_allclose(scales.prod(axis=-1), 1.0, rtol=0, atol=1e-12)
        M = deformation_matrix(*squash_stretch(v, contact, **kw))
        np.testing.assert_allclose(np.linalg.det(M), 1.0, atol=1e-12)


def test_stretch_factor_closed_form_and_growth_with_speed():
    speeds = np.linspace(0, 40, 81)
    v = speeds[:, None] * np.array([0.6, -0.8, 0.0])
    scales, _ = squash_stretch(v, gain=0.2, max_stretch=3.0)
    expected = 1 + 2.0 * np.tanh(0.2 * speeds / 2.0)
    np.testing.assert_allclose(scales[:, 1], expected, rtol=1e-14)
    np.testing.assert_allclose(scales[:, 0], scales[:, 2])
    assert np.all(np.diff(scales[:, 1]) > 0) and scales[0, 1] == 1.0 and scales[-1, 1] < 3.0
    # low speed: slope ``gain``
    assert (squash_stretch([0, 1e-6, 0], gain=0.2)[0][1] - 1) / 1e-6 == pytest.approx(0.2, rel=1e-6)


def test_stretch_is_along_the_velocity_and_squash_along_the_normal():
    v = np.array([[3.0, -4.0, 0.0], [1.0, 2.0, 2.0]])
    scales, Q = squash_stretch(v, [False, True])
    M = deformation_matrix(scales, Q)
    unit = v[0] / 5.0
    np.testing.assert_allclose(M[0] @ unit, scales[0, 1] * unit, atol=1e-14)  # eigenvector
    assert scales[0, 1] > 1
    np.testing.assert_allclose(M[1] @ Y, scales[1, 1] * Y, atol=1e-14)  # squash along ground normal
    assert scales[1, 1] < 1
    # the squash on contact is the reciprocal of the stretch at the same speed
    flight, _ = squash_stretch(v[1])
    assert scales[1, 1] == pytest.approx(1 / flight[1], rel=1e-15)
    np.testing.assert_allclose(M, np.swapaxes(M, -1, -2), atol=1e-15)


def test_rigid_switch_and_rest():
    scales, Q = squash_stretch([[5.0, 0, 0], [0, 0, 0]], rigid=True)
    np.testing.assert_array_equal(scales, 1.0)
    np.testing.assert_allclose(Rotation.from_quat(Q[0], scalar_first=True).apply(Y), [1, 0, 0], atol=1e-15)
    scales, Q = squash_stretch([0.0, 0.0, 0.0])
    np.testing.assert_array_equal(scales, 1.0)
    np.testing.assert_allclose(Q, [1, 0, 0, 0], atol=1e-15)
    np.testing.assert_array_equal(squash_stretch([9.0, 9, 9], max_stretch=1.0)[0], 1.0)
    assert squash_stretch(np.zeros((4, 2, 3)))[0].shape == (4, 2, 3)


@given(st.lists(st.floats(-10, 10), min_size=3, max_size=3).filter(lambda a: np.linalg.norm(a) > 1e-6))
@example(direction=[0.0, -2.0, 1.1125369292536007e-308])  # near -y, a subnormal side component
def test_quaternion_maps_local_y_onto_the_direction(direction):
    d = np.array(direction)
    q = quat_aligning_y(d)
    assert np.linalg.norm(q) == pytest.approx(1.0, abs=1e-14)
    np.testing.assert_allclose(Rotation.from_quat(q, scalar_first=True).apply(Y), d / np.linalg.norm(d), atol=1e-12)
    assert q[2] == 0.0  # shortest arc: no twist about y


def test_quaternion_reference_values():
    s = np.sqrt(0.5)
    np.testing.assert_allclose(quat_aligning_y([1, 0, 0]), [s, 0, 0, -s], atol=1e-15)  # -90 deg about z
    np.testing.assert_allclose(quat_aligning_y([0, 0, 2]), [s, s, 0, 0], atol=1e-15)  # +90 deg about x
    np.testing.assert_allclose(quat_aligning_y([0, 3, 0]), [1, 0, 0, 0], atol=1e-15)
    np.testing.assert_allclose(quat_aligning_y([0, -1, 0]), [0, 1, 0, 0], atol=1e-15)
    np.testing.assert_allclose(Rotation.from_quat(quat_aligning_y([1e-9, -1, 0]), scalar_first=True).apply(Y),
                               [1e-9, -1, 0], atol=1e-12)


def test_matrix_convention_matches_scipy():
    Q = Rotation.random(50, random_state=21).as_quat(scalar_first=True)
    np.testing.assert_allclose(_matrix_from_quat(Q), Rotation.from_quat(Q, scalar_first=True).as_matrix(), atol=1e-14)


def test_squash_stretch_errors():
    with pytest.raises(ValueError, match=r"`v` must have shape \(\.\.\., 3\)"):
        squash_stretch([1.0, 2.0])
    with pytest.raises(ValueError, match="`gain` must be a finite non-negative number"):
        squash_stretch([1.0, 2.0, 3.0], gain=-1)
    with pytest.raises(ValueError, match=r"`max_stretch` must lie in \[1, inf\]; got 0.5"):
        squash_stretch([1.0, 2.0, 3.0], max_stretch=0.5)
    with pytest.raises(ValueError, match="`normal` must be non-zero"):
        squash_stretch([1.0, 2.0, 3.0], normal=[0, 0, 0])
    with pytest.raises(ValueError, match="`direction` must be non-zero"):
        quat_aligning_y([[1.0, 0, 0], [0, 0, 0]])
    with pytest.raises(ValueError, match="`v` must be finite"):
        squash_stretch([1.0, np.inf, 3.0])


# -- bouncing ball --------------------------------------------------------------------------

def test_impact_times_and_speeds_in_closed_form():
    h, g, e = 2.0, 9.81, 0.6
    ball = bouncing_ball(height=h, duration=6.0, dt=1 / 120, restitution=e, gravity=g, rest_speed=0.5)
    w0 = np.sqrt(2 * g * h)
    k = np.arange(ball.impact_times.shape[0])
    np.testing.assert_allclose(ball.impact_speeds, w0 * e**k, rtol=1e-14)
    expected = np.sqrt(2 * h / g) + np.concatenate([[0.0], np.cumsum(2 * w0 * e ** k[1:] / g)])
    np.testing.assert_allclose(ball.impact_times, expected, rtol=1e-14)
    assert e * ball.impact_speeds[-1] < 0.5 <= ball.impact_speeds[-1]  # stops bouncing there


def test_apex_heights_fall_as_e_squared():
    h, e, r = 1.0, 0.7, 0.1
    ball = bouncing_ball(height=h, duration=3.0, dt=1e-4, restitution=e, radius=r)
    for k in range(1, 4):
        between = (ball.t > ball.impact_times[k - 1]) & (ball.t < ball.impact_times[k])
        apex = ball.p[between, 1].max() - r
        assert apex == pytest.approx(h * e ** (2 * k), abs=9.81 * 1e-8)  # a frame within dt of the apex


def test_frames_contact_and_velocity():
    ball = bouncing_ball(height=1.0, duration=3.0, dt=1 / 60, restitution=0.7, radius=0.2,
                         horizontal_speed=0.5)
    assert ball.t.shape == (181,) and ball.p.shape == ball.v.shape == (181, 3)
    assert np.all(ball.p[:, 1] >= 0.2 - 1e-12)  # never below the ground
    np.testing.assert_allclose(ball.p[ball.contact, 1], 0.2)
    np.testing.assert_allclose(ball.v[ball.contact, 1], -ball.impact_speeds[: ball.contact.sum()], rtol=1e-14)
    np.testing.assert_allclose(ball.p[:, 0], 0.5 * ball.t, rtol=1e-15)
    np.testing.assert_array_equal(ball.p[:, 2], 0.0)
    # in flight, away from impacts, the velocity is the derivative of the parabola
    far = np.min(np.abs(ball.t[:, None] - ball.impact_times[None, :]), axis=1) > 1.5 / 60
    inner = np.flatnonzero(far[1:-1] & far[:-2] & far[2:]) + 1
    fd = (ball.p[inner + 1, 1] - ball.p[inner - 1, 1]) / (2 / 60)
    np.testing.assert_allclose(fd, ball.v[inner, 1], atol=1e-9)  # exact for a parabola
    # the contact flags drive the squash
    scales, _ = squash_stretch(ball.v, ball.contact)
    assert np.all(scales[ball.contact, 1] < 1) and np.all(scales[~ball.contact, 1] >= 1)


def test_restitution_limits():
    dead = bouncing_ball(height=1.0, duration=2.0, restitution=0.0)
    assert dead.impact_times.shape == (1,)
    after = dead.t > dead.impact_times[0] + 0.05
    np.testing.assert_array_equal(dead.p[after, 1], 0.1)
    np.testing.assert_array_equal(dead.v[after, 1], 0.0)
    elastic = bouncing_ball(height=1.0, duration=5.0, dt=1e-3, restitution=1.0)
    np.testing.assert_allclose(elastic.impact_speeds, elastic.impact_speeds[0], rtol=1e-14)
    assert elastic.p[elastic.t > 1.0, 1].max() == pytest.approx(1.1, abs=1e-5)


def _bounce_oracle(h, e, g, duration, step=1e-5):
    """Impact times by brute-force stepping a falling point (exact kinematics per step)."""
    y, vy, t, hits = h, 0.0, 0.0, []
    while t < duration and len(hits) < 4:
        y_new, vy_new = y + vy * step - 0.5 * g * step**2, vy - g * step
        if y_new < 0:  # solve the step's parabola for the crossing
            tau = (vy + np.sqrt(vy * vy + 2 * g * y)) / g
            hits.append(t + tau)
            vy_new, y_new, t = e * (g * tau - vy), 0.0, t + tau
            y, vy = y_new, vy_new
            continue
        y, vy, t = y_new, vy_new, t + step
    return np.array(hits)


def test_bouncing_ball_matches_a_stepping_oracle():
    ball = bouncing_ball(height=1.3, duration=4.0, restitution=0.65)
    oracle = _bounce_oracle(1.3, 0.65, 9.81, 4.0)
    np.testing.assert_allclose(ball.impact_times[:4], oracle, rtol=1e-9)


def test_bouncing_ball_errors():
    with pytest.raises(ValueError, match=r"`restitution` must lie in \[0, 1\]; got 1.2"):
        bouncing_ball(restitution=1.2)
    with pytest.raises(ValueError, match="`height` must be a finite positive number"):
        bouncing_ball(height=0.0)
    with pytest.raises(ValueError, match="`dt` must be a finite positive number"):
        bouncing_ball(dt=-0.1)
    with pytest.raises(ValueError, match=r"more than the limit .*sandbox.principles.principles.MAX_FRAMES"):
        bouncing_ball(duration=10.0, dt=10.0 / (MAX_FRAMES + 5))


# -- spring chain ---------------------------------------------------------------------------

def _chain_matrix(n):
    A = 2 * np.eye(n) - np.eye(n, k=1) - np.eye(n, k=-1)
    A[-1, -1] = 1.0
    return A


def _spectral_radius(n, k, c, m, cd, dt):
    """Semi-implicit Euler on the linearised chain: [x, v] -> [x + dt v', v'] (the oracle)."""
    K, C = k / m * _chain_matrix(n), (c * _chain_matrix(n) + cd * np.eye(n)) / m
    eye = np.eye(n)
    step = np.block([[eye - dt * dt * K, dt * (eye - dt * C)], [-dt * K, eye - dt * C]])
    return np.abs(np.linalg.eigvals(step)).max()


@pytest.mark.parametrize("n, k, c, m, cd", [(1, 100.0, 0.0, 1.0, 0.0), (3, 40.0, 0.2, 0.05, 0.02),
                                              (6, 40.0, 0.2, 0.05, 0.02), (10, 500.0, 1.0, 0.1, 0.0)])
def test_stability_limit_matches_the_linear_update_matrix(n, k, c, m, cd):
    lam = np.linalg.eigvalsh(_chain_matrix(n)).max()
    assert 4 * np.sin((2 * n - 1) * np.pi / (2 * (2 * n + 1))) ** 2 == pytest.approx(lam, rel=1e-12)
    limit = spring_chain_max_dt(n, k, c, m, cd)
    assert _spectral_radius(n, k, c, m, cd, 0.99 * limit) <= 1 + 1e-9
    assert _spectral_radius(n, k, c, m, cd, 1.01 * limit) > 1 + 1e-4


def _nudged_lead(steps):
    lead = np.zeros((steps, 3))
    lead[1:4, 1] = 1e-3  # a small jolt along the chain, then still
    return lead


def test_the_chain_really_diverges_beyond_the_limit_and_not_below():
    kw = dict(n_masses=6, stiffness=40.0, damping=0.0, mass=0.05, drag=0.0, gravity=(0, 0, 0))
    limit = spring_chain_max_dt(6, 40.0, 0.0, 0.05)
    rest = spring_chain(np.zeros((2, 3)), 0.5 * limit, **kw)[0]
    below = spring_chain(_nudged_lead(400), 0.95 * limit, check_stability=False, **kw)
    above = spring_chain(_nudged_lead(400), 1.05 * limit, check_stability=False, **kw)
    assert np.abs(below[-50:] - rest).max() < 1e-2
    assert np.abs(above[-1] - rest).max() > 1.0


def test_stability_check_raises_and_warns():
    limit = spring_chain_max_dt(6, 80.0, 0.1, 0.05, 0.05)  # the defaults
    with pytest.raises(ValueError, match=r"`dt` = .* s is too large.*unstable.*dt >= "):
        spring_chain(np.zeros((5, 3)), 1.001 * limit)
    with pytest.warns(StabilityWarning, match="80 %") as record:
        spring_chain(np.zeros((5, 3)), 0.9 * limit)
    assert record[0].filename == __file__  # stacklevel=2


def test_a_still_lead_leaves_the_chain_at_rest():
    out = spring_chain(np.tile([1.0, 2.0, 3.0], (100, 1)), 1 / 60, n_masses=4, rest_length=0.25,
                       gravity=(0, 0, 0))
    assert out.shape == (100, 5, 3)
    expected = np.array([1.0, 2.0, 3.0]) - 0.25 * np.arange(5)[:, None] * Y
    np.testing.assert_allclose(out, np.broadcast_to(expected, out.shape), atol=1e-15)
    # under gravity the chain starts in its static sag, so it stays still as well
    hanging = spring_chain(np.zeros((600, 3)), 1 / 60)
    np.testing.assert_allclose(hanging, np.broadcast_to(hanging[0], hanging.shape), atol=1e-12)
    assert np.all(-np.diff(hanging[0, :, 1]) > 0.1)  # stretched by the weight below


def test_hanging_chain_settles_to_the_static_sag():
    n, k, m, g = 5, 40.0, 0.05, 9.81
    # start tilted at rest length, far from equilibrium: it must swing down and settle
    out = spring_chain(np.zeros((6000, 3)), 1 / 300, n_masses=n, stiffness=k, mass=m, damping=0.3,
                       drag=0.1, gravity=(0, -g, 0), direction=(0.5, -1.0, 0.0))
    assert out[0, -1, 0] > 0.2
    np.testing.assert_allclose(out[-1, :, 0], 0.0, atol=1e-9)
    lengths = -np.diff(out[-1, :, 1])
    extension = m * g * np.arange(n, 0, -1) / k  # spring j carries the masses below it
    np.testing.assert_allclose(lengths, 0.1 + extension, atol=1e-9)


def test_follow_through_lags_then_overshoots_then_settles():
    # hair hanging from a head that moves 1 along +x in 1 s (eased) and stops
    dt = 1 / 120
    t = np.arange(0, 8, dt)
    x = np.clip(t, 0, 1)
    lead = np.stack([np.where(t < 1, 0.5 * (1 - np.cos(np.pi * x)), 1.0), 0 * t, 0 * t], axis=-1)
    out = spring_chain(lead, dt)
    tip_x = out[:, -1, 0]
    speeding_up = (t > 0.05) & (t < 0.6)
    assert np.all(tip_x[speeding_up] < lead[speeding_up, 0])  # the tip drags behind the head
    first_swing = np.abs(tip_x[(t > 1) & (t < 3)] - 1.0).max()
    assert first_swing > 0.2  # and keeps going after the head has stopped (follow-through)
    assert np.abs(tip_x[t > 6] - 1.0).max() < first_swing / 4  # then settles under the head
    assert np.all(np.abs(out[:, :, 2]) < 1e-15)  # a planar motion stays planar


def test_undamped_chain_keeps_its_energy_bounded():
    # symplectic Euler: the energy oscillates but does not drift
    n, k, m, L, dt = 4, 40.0, 0.05, 0.1, 1 / 240
    lead = _nudged_lead(5000)
    lead[1:4, 0] = 0.02  # and a sideways jolt
    out = spring_chain(lead, dt, n_masses=n, stiffness=k, mass=m, damping=0.0, drag=0.0, rest_length=L,
                       gravity=(0, 0, 0))
    p = out[5:, 1:]
    v = np.diff(out[4:, 1:], axis=0) / dt
    stretch = np.linalg.norm(np.diff(out[5:], axis=1), axis=-1) - L
    energy = 0.5 * m * (v**2).sum(axis=(1, 2)) + 0.5 * k * (stretch**2).sum(axis=1)
    assert p.shape[0] == energy.shape[0]
    assert energy.max() < 1.3 * energy[:200].max() and energy.min() > 0.5 * energy[:200].mean()


def _chain_oracle(lead, dt, n, L, k, c, m, cd, g, direction):
    """The same scheme one mass at a time in plain Python (the slow obvious version)."""
    lead_v = np.gradient(lead, dt, axis=0)
    p = [lead[0] + L * (j + 1) * direction for j in range(n)]
    v = [np.zeros(3) for _ in range(n)]
    frames = [np.array([lead[0], *p])]
    for i in range(len(lead) - 1):
        forces = []
        for j in range(n):
            force = m * g - cd * v[j]
            for a, b, va, vb, sign in ((j - 1, j, None, None, 1.0), (j, j + 1, None, None, -1.0)):
                if b >= n:
                    continue
                pa = lead[i] if a < 0 else p[a]
                va_ = lead_v[i] if a < 0 else v[a]
                d = p[b] - pa
                length = np.linalg.norm(d)
                unit = d / length
                f = -(k * (length - L) + c * np.dot(v[b] - va_, unit)) * unit
                force = force + sign * f
            forces.append(force)
        v = [v[j] + dt * forces[j] / m for j in range(n)]
        p = [p[j] + dt * v[j] for j in range(n)]
        frames.append(np.array([lead[i + 1], *p]))
    return np.array(frames)


def test_spring_chain_matches_a_per_mass_oracle():
    rng = np.random.default_rng(22)
    lead = np.cumsum(rng.normal(scale=0.01, size=(80, 3)), axis=0)
    kw = dict(n=4, L=0.15, k=30.0, c=0.3, m=0.04, cd=0.05, g=np.array([0, -9.81, 0]),
              direction=np.array([0.6, -0.8, 0.0]))
    fast = spring_chain(lead, 1 / 200, n_masses=4, rest_length=0.15, stiffness=30.0, damping=0.3,
                        mass=0.04, drag=0.05, gravity=(0, -9.81, 0), direction=(3, -4, 0))
    np.testing.assert_allclose(fast, _chain_oracle(lead, 1 / 200, **kw), atol=1e-12)


def test_spring_chain_errors():
    with pytest.raises(ValueError, match=r"`lead` must have shape \(\.\.\., 3\)"):
        spring_chain(np.zeros((5, 2)), 0.01)
    with pytest.raises(ValueError, match="`lead` must hold at least 2 positions"):
        spring_chain(np.zeros((1, 3)), 0.01)
    with pytest.raises(ValueError, match="`n_masses` must be an integer >= 1"):
        spring_chain(np.zeros((5, 3)), 0.01, n_masses=0)
    with pytest.raises(ValueError, match="`stiffness` must be a finite positive number"):
        spring_chain(np.zeros((5, 3)), 0.01, stiffness=0.0)
    with pytest.raises(ValueError, match="`direction` must be non-zero"):
        spring_chain(np.zeros((5, 3)), 0.01, direction=(0, 0, 0))
    with pytest.raises(ValueError, match="`dt` must be a finite positive number"):
        spring_chain(np.zeros((5, 3)), 0.0)


# -- anticipation, action, follow-through; exaggeration -------------------------------------

def test_three_phases_pass_through_their_poses_at_rest():
    t = np.array([0.0, 0.3, 0.5, 0.9])
    m = three_phase_motion(t, 2.0, 4.0, anticipation=0.25, overshoot=0.1)
    np.testing.assert_allclose(m.value, [2.0, 1.5, 4.2, 4.0], atol=1e-14)
    np.testing.assert_allclose(m.velocity, 0.0, atol=1e-14)  # slow in / slow out at every pose
    np.testing.assert_array_equal(m.phase, [0, 1, 2, 2])
    outside = three_phase_motion([-1.0, 5.0], 2.0, 4.0)
    np.testing.assert_allclose(outside.value, [2.0, 4.0])
    np.testing.assert_array_equal(outside.velocity, 0.0)


def test_three_phase_shape_and_direction():
    t = np.linspace(0, 0.9, 901)
    m = three_phase_motion(t, 0.0, 1.0)
    assert m.value.min() == pytest.approx(-0.15) and m.value.max() == pytest.approx(1.1)
    plain = three_phase_motion(t, 0.0, 1.0, anticipation=0.0, overshoot=0.0)
    assert np.all(np.diff(plain.value) >= -1e-15)  # without the principles: straight there
    grid = three_phase_motion(t[:900].reshape(3, -1), 0.0, 1.0)
    assert grid.value.shape == grid.velocity.shape == grid.phase.shape == (3, 300)


@pytest.mark.parametrize("easing", ["sine_in_out", "smoothstep", "cubic_in_out"])
def test_three_phase_velocity_matches_finite_differences(easing):
    t = np.random.default_rng(23).uniform(0.01, 0.89, 200)
    t = t[np.min(np.abs(t[:, None] - np.array([0.3, 0.5])), axis=1) > 1e-4]
    h = 1e-7
    m = three_phase_motion(t, -1.0, 3.0, easing=easing)
    fd = (three_phase_motion(t + h, -1.0, 3.0, easing=easing).value
          - three_phase_motion(t - h, -1.0, 3.0, easing=easing).value) / (2 * h)
    np.testing.assert_allclose(m.velocity, fd, rtol=1e-6, atol=1e-6)


def test_three_phase_errors():
    with pytest.raises(ValueError, match="`settle_time` must be a finite positive number"):
        three_phase_motion(0.1, 0.0, 1.0, settle_time=0.0)
    with pytest.raises(ValueError, match="`easing` must be one of"):
        three_phase_motion(0.1, 0.0, 1.0, easing="bounce")
    with pytest.raises(ValueError, match="`overshoot` must be a finite non-negative number"):
        three_phase_motion(0.1, 0.0, 1.0, overshoot=-0.1)


def test_exaggerate():
    x = np.array([[0.0, 1.0], [2.0, 4.0]])
    np.testing.assert_allclose(exaggerate(x, [1.0, 2.0], 1.0), x)
    np.testing.assert_allclose(exaggerate(x, [1.0, 2.0], 0.0), [[1.0, 2.0], [1.0, 2.0]])
    np.testing.assert_allclose(exaggerate(x, [1.0, 2.0], 2.0), [[-1.0, 0.0], [3.0, 6.0]])
    with pytest.raises(ValueError, match="`gain` must be a finite non-negative number"):
        exaggerate(x, 0.0, -1.0)
