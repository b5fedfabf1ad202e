"""Tests for sandbox.particles.scenes: what each scene shows (nothing under the ground, Figure
17.29's bounce and down-draught, tunnelling and its cure) and ``rng`` first."""

import numpy as np
import pytest

from sandbox.particles import (
    figure_17_29,
    fireworks,
    fountain,
    smoke,
    tunnelled_fraction,
    tunnelling,
)


def test_no_live_particle_is_below_the_ground_after_a_step():
    for scene in (fountain, fireworks, smoke, figure_17_29):
        for dt in (1 / 120, 1 / 20):
            ps = scene(3, capacity=12_000)
            for _ in range(int(2 / dt)):
                ps.step(dt)
                assert ps.positions[ps.alive, 1].min(initial=0.0) >= -1e-12
            assert ps.born > 0

def test_tunnelling_is_demonstrated_and_continuous_collision_prevents_it():
    assert tunnelled_fraction(0, 1 / 480) == 0.0          # speed * dt = 0.08 < R = 0.25
    assert tunnelled_fraction(0, 1 / 120) > 0.1           # 0.33: under 2R = 0.5 but over R
    assert tunnelled_fraction(0, 1 / 30) > 0.3            # speed * dt = 1.33 > 2R: jumps over
    assert tunnelled_fraction(0, 1 / 30, continuous=True) == 0.0
    assert tunnelled_fraction(0, 1 / 5, continuous=True) == 0.0

def test_figure_17_29_particles_bounce_then_get_blown_down():
    ps = figure_17_29(0, capacity=20_000)
    for _ in range(150):
        ps.step(1 / 60)
    live = ps.alive
    x, y, vx = ps.positions[live, 0], ps.positions[live, 1], ps.velocities[live, 0]
    assert np.any((vx < 0) & (x < -1.0))              # some bounced back off the ball
    past = x > 3.0
    assert past.sum() > 100 and np.median(y[past]) < 1.0   # those past it were blown down


@pytest.mark.parametrize("make", [fountain, fireworks, smoke, figure_17_29,
                                  lambda rng, capacity: tunnelling(rng, n=capacity)])
def test_rng_comes_first_and_the_same_seed_gives_the_same_run(make):
    runs = []
    for rng in (3, np.random.default_rng(3), 4):
        ps = make(rng, capacity=2000)
        for _ in range(20):
            ps.step(1 / 30)
        runs.append(ps.positions[ps.alive].copy())
    assert runs[0].size > 0
    np.testing.assert_array_equal(runs[0], runs[1])
    assert runs[0].shape != runs[2].shape or not np.array_equal(runs[0], runs[2])


def test_the_tunnelling_beam_is_aimed_at_the_ball():
    ps = tunnelling(0, speed=10.0, radius=0.5, n=50).step(1e-3)
    assert ps.n_alive == 50 and ps.colliders[0].radius == 0.5
    np.testing.assert_allclose(ps.velocities[:, 1:], 0.0, atol=1e-12)  # straight along +x
    assert np.all(ps.velocities[:, 0] > 0) and np.all(ps.positions[:, 0] < -2.9)
