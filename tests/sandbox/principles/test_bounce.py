"""Tests for sandbox.principles.bounce: impacts in closed form, apex heights, contact
frames, a stepping oracle."""

import numpy as np
import pytest

from sandbox.principles import bouncing_ball, squash_stretch
from sandbox.principles.bounce import MAX_FRAMES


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
    with pytest.raises(ValueError, match=r"more than the limit .*sandbox.principles.bounce.MAX_FRAMES"):
        bouncing_ball(duration=10.0, dt=10.0 / (MAX_FRAMES + 5))
