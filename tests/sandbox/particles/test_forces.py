"""Tests for sandbox.particles.forces: each force's acceleration against its formula, the
attractor against its potential, and the wind box in and out of a system."""

import math

import numpy as np
import pytest

from sandbox.particles import Attractor, Drag, Gravity, ParticleSystem, PointEmitter, Wind


def test_attractor_is_minus_the_gradient_of_its_potential():
    # a = s (c - p) / (r^2 + eps^2)^(3/2)  is  -grad U  with  U = -s / sqrt(r^2 + eps^2)
    pull = Attractor((0.2, -0.1, 0.4), strength=3.0, softening=0.5)

    def U(x):
        return -3.0 / math.sqrt(float(np.sum((x - pull.position) ** 2)) + 0.25)

    rng = np.random.default_rng(1)
    h = 1e-6
    for x in rng.normal(size=(20, 3)) * 2:
        grad = np.array([(U(x + h * e) - U(x - h * e)) / (2 * h) for e in np.eye(3)])
        np.testing.assert_allclose(pull.acceleration(x[None], np.zeros((1, 3)))[0], -grad,
                                   rtol=1e-6, atol=1e-9)

def test_wind_applies_only_inside_its_box():
    wind = Wind((5.0, 0.0, 0.0), box_min=(0, 0, 0), box_max=(1, 1, 1), k=2.0)
    p = np.array([[0.5, 0.5, 0.5], [1.5, 0.5, 0.5], [0.5, -0.1, 0.5], [1.0, 1.0, 1.0]])
    v = np.array([[1.0, 0, 0]] * 4)
    np.testing.assert_allclose(wind.acceleration(p, v),
                               [[8.0, 0, 0], [0, 0, 0], [0, 0, 0], [8.0, 0, 0]])
    assert wind.inside(p).tolist() == [True, False, False, True]
    # in a system: a stream crossing the box changes velocity only while inside
    ps = ParticleSystem([PointEmitter(position=(-2.0, 0.5, 0.5), burst=20, speed=0.0,
                                      velocity=(2.0, 0, 0), lifetime=100.0)],
                        [Wind((0, 3.0, 0), (0, 0, 0), (1, 10, 1), k=1.0)], [], 20, 0)
    ps.step(0.01)
    for _ in range(400):
        was_inside = Wind((0, 3.0, 0), (0, 0, 0), (1, 10, 1)).inside(ps.positions)
        v_before = ps.velocities.copy()
        ps.step(0.01)
        changed = np.any(ps.velocities != v_before, axis=1)
        assert np.array_equal(changed, was_inside)
    assert np.all(ps.velocities[:, 1] > 0) and np.all(ps.positions[:, 0] > 1)


def test_each_force_is_its_formula():
    rng = np.random.default_rng(2)
    p, v = rng.normal(size=(50, 3)) * 3, rng.normal(size=(50, 3))
    np.testing.assert_array_equal(Gravity((0, -2.0, 1.0)).acceleration(p, v),
                                  np.tile([0, -2.0, 1.0], (50, 1)))
    np.testing.assert_allclose(Drag(0.3).acceleration(p, v), -0.3 * v)
    wind = Wind((1.0, 2.0, 0), box_min=(-1, -np.inf, -1), box_max=(1, np.inf, 1), k=0.5)
    inside = (np.abs(p[:, 0]) <= 1) & (np.abs(p[:, 2]) <= 1)
    assert 0 < inside.sum() < 50
    expected = np.where(inside[:, None], 0.5 * ((1.0, 2.0, 0) - v), 0.0)
    np.testing.assert_allclose(wind.acceleration(p, v), expected)
    pull = Attractor((1.0, 0, 0), strength=-2.0, softening=0.5)  # negative: repels
    d = (1.0, 0, 0) - p
    expected = -2.0 * d / ((d**2).sum(axis=1) + 0.25)[:, None] ** 1.5
    np.testing.assert_allclose(pull.acceleration(p, v), expected, rtol=1e-13)
    assert pull.softening_squared == 0.25


@pytest.mark.parametrize("make, message", [
    (lambda: Wind((1, 0, 0), (0, 0, 0), (1, 0, 1)), "`box_min` must be below `box_max`"),
    (lambda: Drag(-1.0), "`k` must be a finite non-negative"),
    (lambda: Gravity((0, np.nan, 0)), "`g` must be finite"),
])
def test_bad_input_is_refused_clearly(make, message):
    with pytest.raises(ValueError, match=message):
        make()
