"""Tests for sandbox.particles.colliders: restitution by energy (e² per bounce), pushing out of
balls, continuous collisions, the tunnelling bounds and the signed distances."""

import math

import numpy as np
import pytest

from sandbox.particles import (
    Drag,
    Gravity,
    ParticleSystem,
    PlaneCollider,
    PointEmitter,
    SphereCollider,
    fountain,
)


def apexes(e, dt=2e-4, h=2.0, bounces=3):
    ps = ParticleSystem([PointEmitter(position=(0, h, 0), burst=1, speed=0.0, lifetime=100)],
                        [Gravity()], [PlaneCollider(restitution=e)], 1, 0)
    ps.step(dt)
    heights, top, rising = [], 0.0, False
    while len(heights) < bounces:
        ps.step(dt)
        y, vy = ps.positions[0, 1], ps.velocities[0, 1]
        if vy > 0:
            rising, top = True, max(top, y)
        elif rising:                               # just passed an apex
            heights.append(top)
            rising, top = False, 0.0
    return np.array([h] + heights)

@pytest.mark.parametrize("e, dt", [(0.3, 5e-5), (0.6, 2e-4), (0.9, 2e-4)])
def test_restitution_loses_energy_by_e_squared_per_bounce(e, dt):
    # energy at the apex is m g h, so apex heights shrink by e^2 per bounce. The bounce is
    # found at the end of a step, an error of order g dt / v_impact: low bounces need small dt
    heights = apexes(e, dt)
    ratios = heights[1:] / heights[:-1]
    np.testing.assert_allclose(ratios, e * e, rtol=3e-3)

def test_axis_aligned_and_general_planes_bounce_alike():
    # (0, 1, 1e-9) takes the general path (a dot product per slot), (0, 1, 0) the one-row
    # path; the two grounds differ by 1e-9 rad, so the runs agree to about 1e-8
    runs = []
    for normal in ((0.0, 1.0, 0.0), (0.0, 1.0, 1e-9)):
        ground = PlaneCollider((0, 0, 0), normal, restitution=0.6, friction=0.3)
        ps = ParticleSystem(fountain(2, rate=1500.0).emitters, [Gravity(), Drag(0.1)],
                            [ground], 4000, 2)
        for _ in range(120):
            ps.step(1 / 60)
        runs.append(ps)
    assert runs[0].collisions == runs[1].collisions > 300
    np.testing.assert_allclose(runs[0].positions, runs[1].positions, atol=1e-7)
    np.testing.assert_allclose(runs[0].velocities, runs[1].velocities, atol=1e-7)

def test_sphere_collider_pushes_out_and_reflects():
    ball = SphereCollider((0, 0, 0), 1.0, restitution=0.5)
    ps = ParticleSystem([PointEmitter(position=(-2, 0, 0), burst=1, speed=0.0,
                                      velocity=(10.0, 0, 0), lifetime=9)], [], [ball], 1, 0)
    ps.step(0.11)                                # 1.1 forward: ends 0.1 deep in the ball
    np.testing.assert_allclose(ps.positions[0], [-1.0 - 0.5 * 0.1, 0, 0], atol=1e-12)
    np.testing.assert_allclose(ps.velocities[0], [-5.0, 0, 0], atol=1e-12)

def test_continuous_collision_bounces_at_the_surface():
    ball = SphereCollider((0, 0, 0), 0.5, restitution=1.0, continuous=True)
    ps = ParticleSystem([PointEmitter(position=(-2, 0, 0), burst=1, speed=0.0,
                                      velocity=(10.0, 0, 0), lifetime=9)], [], [ball], 1, 0)
    ps.step(0.3)                                 # path -2 -> 1 crosses the ball: hit at -0.5
    np.testing.assert_allclose(ps.positions[0], [-0.5 - 1.5, 0, 0], atol=1e-12)
    np.testing.assert_allclose(ps.velocities[0], [-10.0, 0, 0], atol=1e-12)
    assert ps.max_safe_dt() == math.inf

def head_on_beam(step_over_radius, radius=0.5, speed=10.0, n=41, e=0.5):
    """n particles on the x axis flying at a ball's centre; their starting offsets cover one
    whole step, so some step ends at every depth. Returns the system after 1.5 s."""
    dt = step_over_radius * radius / speed
    starts = -3.0 - np.linspace(0.0, 1.0, n, endpoint=False) * speed * dt
    beam = [PointEmitter(position=(x, 0.0, 0.0), burst=1, speed=0.0, velocity=(speed, 0, 0),
                         lifetime=100.0) for x in starts]
    ps = ParticleSystem(beam, [], [SphereCollider((0, 0, 0), radius, restitution=e)], n, 0)
    ps.step(dt)
    assert ps.max_safe_dt() == pytest.approx(radius / speed, rel=1e-12)  # R / v, not 2R / v
    for _ in range(int(1.5 / dt)):
        ps.step(dt)
    return ps

def test_a_step_longer_than_the_radius_lets_a_particle_through_the_centre():
    # under R per step, every particle is caught on the near half and bounces back
    ps = head_on_beam(0.95)
    assert np.all(ps.positions[:, 0] < -0.5) and np.all(ps.velocities[:, 0] == -5.0)
    # just over R, the ones caught past the centre are pushed out of the far side and fly on,
    # although 1.05 R is far below the ball's diameter 2R
    ps = head_on_beam(1.05)
    behind = ps.positions[:, 0] > 0.5
    assert 0 < behind.sum() < ps.capacity
    assert np.all(ps.velocities[behind, 0] == 10.0)         # not slowed: never reflected
    np.testing.assert_array_equal(ps.velocities[~behind, 0], -5.0)

def test_max_safe_dt_follows_the_radius_and_planes_never_tunnel():
    fast = PointEmitter(position=(0, 1, 0), burst=3, speed=0.0, velocity=(0, -100.0, 0),
                        lifetime=9)
    balls = [SphereCollider((5, 0, 0), 0.5), SphereCollider((9, 0, 0), 0.2)]
    ps = ParticleSystem([fast], [], [PlaneCollider(restitution=0.5), *balls], 3, 0)
    ps.step(1e-3)
    assert ps.max_safe_dt() == pytest.approx(0.2 / 100.0)     # the smaller ball's radius
    assert balls[0].thickness == 1.0 and balls[0].max_step == 0.5
    # a half-space has no far side: a step of 10 units still bounces off the ground
    ps = ParticleSystem([fast], [], [PlaneCollider(restitution=0.5)], 3, 0)
    assert ps.max_safe_dt() == math.inf
    ps.step(0.1)
    assert np.all(ps.positions[:, 1] >= 0) and np.all(ps.velocities[:, 1] == 50.0)


def test_signed_distances_of_planes_and_balls():
    ground = PlaneCollider((0, 1.0, 0), (0, 2.0, 0))
    np.testing.assert_allclose(ground.signed_distance([[0, 3.0, 0], [5, 0.5, -1]]), [2.0, -0.5])
    ball = SphereCollider((1.0, 0, 0), 0.5)
    np.testing.assert_allclose(ball.signed_distance([[1.0, 0, 0], [1.0, 2.0, 0]]), [-0.5, 1.5])
    assert ground.thickness == ground.max_step == math.inf
    assert SphereCollider(radius=0.5, continuous=True).max_step == math.inf


@pytest.mark.parametrize("make, message", [
    (lambda: SphereCollider(radius=-1.0), "`radius` must be a finite positive"),
    (lambda: PlaneCollider(restitution=1.5), r"`restitution` must lie in \[0, 1\]"),
    (lambda: PlaneCollider(normal=(0, 0, 0)), "`normal` must be a non-zero"),
    (lambda: SphereCollider(continuous="yes"), "`continuous` must be True or False"),
])
def test_bad_input_is_refused_clearly(make, message):
    with pytest.raises(ValueError, match=message):
        make()
