"""Tests for sandbox.principles.anticipation: the three phases pass through their poses at
rest, their shape, and velocities against finite differences."""

import numpy as np
import pytest

from sandbox.principles import three_phase_motion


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
