"""Tests for sandbox.particles.system: emitters, births and deaths, forces, collisions, scenes."""

import math
import tracemalloc
import warnings

import numpy as np
import pytest
from scipy import stats

from sandbox.particles import system as P
from sandbox.particles import (
    Attractor, BoxEmitter, ConeEmitter, Drag, Gravity, ParticleSystem, PlaneCollider,
    PointEmitter, SphereCollider, SphereEmitter, Wind,
)

G = np.array([0.0, -9.81, 0.0])


def burst_system(n, forces=(), colliders=(), capacity=None, seed=0, **emitter):
    """n particles born together at t = 0 from a point emitter (isotropic, given speed)."""
    kw = dict(burst=n, speed=3.0, lifetime=100.0, position=(0.0, 5.0, 0.0))
    kw.update(emitter)
    return ParticleSystem([PointEmitter(**kw)], forces, colliders, capacity or n, seed)


# --------------------------------------------------------------------------- motion

def test_ballistic_motion_matches_the_closed_form_parabola():
    ps = burst_system(50, [Gravity()], speed=4.0)
    ps.step(0.01)                      # births at t = 0, then the first step of motion
    p0 = ps.position.copy() - ps.velocity * 0.01 + 0.5 * G * 0.01**2   # state at t = 0
    v0 = ps.velocity - G * 0.01
    for _ in range(199):
        ps.step(0.01)
    t = 2.0
    np.testing.assert_allclose(ps.position, p0 + v0 * t + 0.5 * G * t * t, atol=1e-10)
    np.testing.assert_allclose(ps.velocity, v0 + G * t, atol=1e-10)


def slow_step(p, v, dt, forces_fn, plane_e):
    """Oracle: one particle at a time, plain Python floats."""
    out_p, out_v = [], []
    for pi, vi in zip(p.tolist(), v.tolist()):
        a = forces_fn(pi, vi)
        pn = [pi[c] + vi[c] * dt + 0.5 * a[c] * dt * dt for c in range(3)]
        vn = [vi[c] + a[c] * dt for c in range(3)]
        if pn[1] < 0:                               # ground y = 0, normal +y
            pn[1] = -plane_e * pn[1]
            if vn[1] < 0:
                vn[1] = -plane_e * vn[1]
        out_p.append(pn)
        out_v.append(vn)
    return np.array(out_p), np.array(out_v)


@pytest.mark.parametrize("block_bytes", [P._BLOCK_BYTES, 8 * 37])
def test_vectorised_step_matches_a_per_particle_loop(block_bytes, monkeypatch):
    # 37-slot blocks: most blocks straddle the wind box, some lie wholly in or out of it
    wind = Wind((3.0, 0.0, -1.0), box_min=(-1, -10, -10), box_max=(1, 10, 10), k=2.0)
    pull = Attractor((0.5, 2.0, 0.0), strength=4.0, softening=0.3)
    forces = [Gravity(), Drag(0.4), wind, pull]

    def accel(p, v):
        a = [0.0, -9.81, 0.0]
        a = [a[c] - 0.4 * v[c] for c in range(3)]
        if all(lo <= x <= hi for x, lo, hi in zip(p, (-1, -10, -10), (1, 10, 10))):
            a = [a[c] + 2.0 * ((3.0, 0.0, -1.0)[c] - v[c]) for c in range(3)]
        d = [(0.5, 2.0, 0.0)[c] - p[c] for c in range(3)]
        s = 4.0 / (sum(x * x for x in d) + 0.09) ** 1.5
        return [a[c] + s * d[c] for c in range(3)]

    monkeypatch.setattr(P, "_BLOCK_BYTES", block_bytes)
    ps = burst_system(300, forces, [PlaneCollider(restitution=0.4)], speed=6.0,
                      position=(0.0, 1.0, 0.0))
    ps.step(0.02)
    for _ in range(40):
        expect_p, expect_v = slow_step(ps.position, ps.velocity, 0.02, accel, 0.4)
        ps.step(0.02)
        np.testing.assert_allclose(ps.position, expect_p, atol=1e-12)
        np.testing.assert_allclose(ps.velocity, expect_v, atol=1e-12)


def test_blocks_with_dead_and_live_slots_give_the_same_run(monkeypatch):
    # a fountain's free list mixes dead and live slots in every block; small blocks (some
    # empty, some full, most mixed) must give the run of one block, to rounding
    runs = []
    for block_bytes in (P._BLOCK_BYTES, 8 * 64):
        monkeypatch.setattr(P, "_BLOCK_BYTES", block_bytes)
        ps = P.fountain(5, capacity=3000, rate=1000.0)
        ps.forces = ps.forces + (Wind((2.0, 0.0, 0.0), box_min=(0.0, 1.0, -9.0), k=1.5),)
        ps = ParticleSystem(ps.emitters, ps.forces, ps.colliders, 3000, 5)
        for _ in range(150):
            ps.step(1 / 60)
        runs.append(ps)
    one, small = runs
    assert one.died > 0 and small._block_live.size > 40
    np.testing.assert_array_equal(one.alive, small.alive)
    assert one.collisions == small.collisions
    np.testing.assert_allclose(small.position[small.alive], one.position[one.alive], atol=1e-12)
    np.testing.assert_allclose(small.velocity[small.alive], one.velocity[one.alive], atol=1e-12)
    assert np.all(small.velocity[~small.alive] == 0)
    np.testing.assert_array_equal(small._block_live,
                                  np.add.reduceat(small.alive, np.arange(0, 3000, 64)))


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
        was_inside = Wind((0, 3.0, 0), (0, 0, 0), (1, 10, 1)).inside(ps.position)
        v_before = ps.velocity.copy()
        ps.step(0.01)
        changed = np.any(ps.velocity != v_before, axis=1)
        assert np.array_equal(changed, was_inside)
    assert np.all(ps.velocity[:, 1] > 0) and np.all(ps.position[:, 0] > 1)


# --------------------------------------------------------------------------- collisions

def apexes(e, dt=2e-4, h=2.0, bounces=3):
    ps = ParticleSystem([PointEmitter(position=(0, h, 0), burst=1, speed=0.0, lifetime=100)],
                        [Gravity()], [PlaneCollider(restitution=e)], 1, 0)
    ps.step(dt)
    heights, top, rising = [], 0.0, False
    while len(heights) < bounces:
        ps.step(dt)
        y, vy = ps.position[0, 1], ps.velocity[0, 1]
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


def test_no_live_particle_is_below_the_ground_after_a_step():
    for scene in (P.fountain, P.fireworks, P.smoke, P.figure_17_29):
        for dt in (1 / 120, 1 / 20):
            ps = scene(3, capacity=12_000)
            for _ in range(int(2 / dt)):
                ps.step(dt)
                assert ps.position[ps.alive, 1].min(initial=0.0) >= -1e-12
            assert ps.born > 0


def test_axis_aligned_and_general_planes_bounce_alike():
    # (0, 1, 1e-9) takes the general path (a dot product per slot), (0, 1, 0) the one-row
    # path; the two grounds differ by 1e-9 rad, so the runs agree to about 1e-8
    runs = []
    for normal in ((0.0, 1.0, 0.0), (0.0, 1.0, 1e-9)):
        ground = PlaneCollider((0, 0, 0), normal, restitution=0.6, friction=0.3)
        ps = ParticleSystem(P.fountain(2, rate=1500.0).emitters, [Gravity(), Drag(0.1)],
                            [ground], 4000, 2)
        for _ in range(120):
            ps.step(1 / 60)
        runs.append(ps)
    assert runs[0].collisions == runs[1].collisions > 300
    np.testing.assert_allclose(runs[0].position, runs[1].position, atol=1e-7)
    np.testing.assert_allclose(runs[0].velocity, runs[1].velocity, atol=1e-7)


def test_sphere_collider_pushes_out_and_reflects():
    ball = SphereCollider((0, 0, 0), 1.0, restitution=0.5)
    ps = ParticleSystem([PointEmitter(position=(-2, 0, 0), burst=1, speed=0.0,
                                      velocity=(10.0, 0, 0), lifetime=9)], [], [ball], 1, 0)
    ps.step(0.11)                                # 1.1 forward: ends 0.1 deep in the ball
    np.testing.assert_allclose(ps.position[0], [-1.0 - 0.5 * 0.1, 0, 0], atol=1e-12)
    np.testing.assert_allclose(ps.velocity[0], [-5.0, 0, 0], atol=1e-12)


def test_tunnelling_is_demonstrated_and_continuous_collision_prevents_it():
    assert P.tunnelling_demo(1 / 480) == 0.0          # speed * dt = 0.08 < R = 0.25
    assert P.tunnelling_demo(1 / 120) > 0.1           # 0.33: under 2R = 0.5 but over R
    assert P.tunnelling_demo(1 / 30) > 0.3            # speed * dt = 1.33 > 2R: jumps over
    assert P.tunnelling_demo(1 / 30, continuous=True) == 0.0
    assert P.tunnelling_demo(1 / 5, continuous=True) == 0.0


def test_continuous_collision_bounces_at_the_surface():
    ball = SphereCollider((0, 0, 0), 0.5, restitution=1.0, continuous=True)
    ps = ParticleSystem([PointEmitter(position=(-2, 0, 0), burst=1, speed=0.0,
                                      velocity=(10.0, 0, 0), lifetime=9)], [], [ball], 1, 0)
    ps.step(0.3)                                 # path -2 -> 1 crosses the ball: hit at -0.5
    np.testing.assert_allclose(ps.position[0], [-0.5 - 1.5, 0, 0], atol=1e-12)
    np.testing.assert_allclose(ps.velocity[0], [-10.0, 0, 0], atol=1e-12)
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
    assert np.all(ps.position[:, 0] < -0.5) and np.all(ps.velocity[:, 0] == -5.0)
    # just over R, the ones caught past the centre are pushed out of the far side and fly on,
    # although 1.05 R is far below the ball's diameter 2R
    ps = head_on_beam(1.05)
    behind = ps.position[:, 0] > 0.5
    assert 0 < behind.sum() < ps.capacity
    assert np.all(ps.velocity[behind, 0] == 10.0)         # not slowed: never reflected
    np.testing.assert_array_equal(ps.velocity[~behind, 0], -5.0)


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
    assert np.all(ps.position[:, 1] >= 0) and np.all(ps.velocity[:, 1] == 50.0)


# --------------------------------------------------------------------------- births and deaths

def count_births(emitter, dt, steps, seed=0):
    ps = ParticleSystem([emitter], [], [], 500, seed)
    counts = np.empty(steps)
    for k in range(steps):
        before = ps.born
        ps.step(dt)
        counts[k] = ps.born - before
    return counts


@pytest.mark.parametrize("rate, variance", [(500.0, None), (500.0, 2000.0), (500.0, 100.0)])
def test_births_follow_the_given_mean_and_variance(rate, variance):
    dt, steps = 0.02, 3000
    counts = count_births(PointEmitter(rate=rate, variance=variance, lifetime=0.01), dt, steps)
    mean, var = rate * dt, (rate if variance is None else variance) * dt
    assert abs(counts.mean() - mean) < 5 * math.sqrt(var / steps)
    # the sample variance's spread is about var * sqrt(2 / steps) (4 % here); allow 4 sigma
    extra = 0.25 if variance is not None and variance < rate else 0.0  # documented rounding
    assert var * (1 - 4 * math.sqrt(2 / steps)) < counts.var() < \
        (var + extra) * (1 + 4 * math.sqrt(2 / steps))


def test_poisson_births_pass_a_goodness_of_fit_test():
    counts = count_births(PointEmitter(rate=150.0, lifetime=0.01), 0.02, 3000)
    values, observed = np.unique(counts, return_counts=True)
    expected = stats.poisson(3.0).pmf(values) * counts.size
    keep = expected > 5
    chi2 = ((observed[keep] - expected[keep]) ** 2 / expected[keep]).sum()
    assert chi2 < stats.chi2(keep.sum() - 1).ppf(0.999)


def test_particles_die_at_their_lifetime():
    dt = 1 / 64
    ps = burst_system(30, lifetime=0.5)
    for _ in range(32):
        ps.step(dt)
    assert ps.n_alive == 30 and np.all(ps.age[ps.alive] == 0.5)
    ps.step(dt)
    assert ps.n_alive == 0 and ps.died == 30
    assert np.all(ps.velocity == 0)                   # dead slots are frozen


def test_emission_window_and_burst_timing():
    em = PointEmitter(rate=80.0, variance=0.0, start=0.5, stop=1.0, burst=7, lifetime=10)
    ps = ParticleSystem([em], [], [], 1000, 0)
    born = []
    for _ in range(12):
        before = ps.born
        ps.step(0.125)                                 # exact in binary: t hits 0.5 and 1.0
        born.append(ps.born - before)
    assert born == [0] * 4 + [7 + 10, 10, 10, 10] + [0] * 4


def test_on_death_bursts_spawn_where_the_parent_died():
    spark = PointEmitter(burst=5, speed=1.0, lifetime=10.0, inherit=0.5)
    rocket = ConeEmitter(position=(0, 0, 0), direction=(0, 1, 0), half_angle=0.0, burst=2,
                         speed=10.0, lifetime=0.25, on_death=spark)
    ps = ParticleSystem([rocket], [], [], 20, 0)
    for _ in range(5):
        ps.step(1 / 16)                                # the 5th step starts at age 0.25: death
    assert ps.n_alive == 5 + 5                        # rockets gone, two shells of 5
    sparks = ps.alive & (ps.source == 1)
    assert sparks.sum() == 10
    # sparks left the rockets' death point (y = 2.5) at speed 1 plus half the rocket's 10 m/s
    np.testing.assert_allclose(np.linalg.norm(ps.velocity[sparks] - [0, 5.0, 0], axis=1), 1.0)


def test_capacity_arrays_keep_their_identity_and_steps_allocate_little():
    ps = P.fountain(0, capacity=100_000, rate=4000.0)
    arrays = [ps.position, ps.velocity, ps.age, ps.lifetime, ps.alive, ps.source]
    pointers = [a.ctypes.data for a in arrays]
    for _ in range(150):                               # reach a steady state of births and deaths
        ps.step(1 / 60)
    assert ps.died > 0
    tracemalloc.start()
    try:
        before = tracemalloc.get_traced_memory()[0]
        tracemalloc.reset_peak()
        for _ in range(20):
            ps.step(1 / 60)
        peak = tracemalloc.get_traced_memory()[1] - before
    finally:
        tracemalloc.stop()
    assert [a.ctypes.data for a in arrays] == pointers
    assert all(a is b for a, b in zip(arrays, [ps.position, ps.velocity, ps.age, ps.lifetime,
                                               ps.alive, ps.source]))
    # temporaries scale with the births of a step, not the capacity: below one float column
    assert peak < 8 * ps.capacity


def test_full_capacity_drops_births_with_one_warning():
    ps = ParticleSystem([PointEmitter(rate=1000.0, variance=0.0, lifetime=10.0)], [], [], 50, 0)
    with pytest.warns(UserWarning, match="capacity 50 is full"):
        ps.step(0.1)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        ps.step(0.1)
    assert ps.n_alive == 50 and ps.dropped == 150


def test_same_seed_same_run():
    runs = [P.fireworks(seed, capacity=3000).run(120, 1 / 60, record_every=30)
            for seed in (4, 4, 5)]
    np.testing.assert_array_equal(runs[0].position, runs[1].position)
    np.testing.assert_array_equal(runs[0].color, runs[1].color)
    assert not np.array_equal(runs[0].position, runs[2].position)
    clip = runs[0]
    assert clip.t.shape == (5,) and clip.position.shape == (5, 3000, 3)
    assert clip.position.dtype == np.float32 and clip.alive.dtype == bool
    assert np.all(clip.size[~clip.alive] == 0)


# --------------------------------------------------------------------------- emitters

def test_cone_directions_stay_inside_the_cone_and_fill_it():
    em = ConeEmitter(direction=(1, 1, 0), half_angle=0.4, speed=2.0)
    _, v, _ = em.sample(np.random.default_rng(0), 20_000)
    axis = np.array([1, 1, 0]) / math.sqrt(2)
    cos = v @ axis / 2.0
    assert cos.min() >= math.cos(0.4) - 1e-12
    # uniform over the solid angle: cos(theta) uniform on [cos 0.4, 1]
    assert stats.kstest(cos, stats.uniform(math.cos(0.4), 1 - math.cos(0.4)).cdf).pvalue > 1e-3


def test_point_emitter_is_isotropic():
    _, v, _ = PointEmitter(speed=1.0).sample(np.random.default_rng(1), 20_000)
    np.testing.assert_allclose(np.linalg.norm(v, axis=1), 1.0)
    assert np.abs(v.mean(axis=0)).max() < 4 / math.sqrt(3 * 20_000)
    assert stats.kstest(v[:, 1], stats.uniform(-1, 2).cdf).pvalue > 1e-3   # Archimedes


def test_shape_emitters_start_on_the_surface_moving_out():
    rng = np.random.default_rng(2)
    p, v, _ = SphereEmitter(center=(1, 2, 3), radius=0.5, speed=2.0).sample(rng, 2000)
    rel = p - [1, 2, 3]
    np.testing.assert_allclose(np.linalg.norm(rel, axis=1), 0.5)
    np.testing.assert_allclose(v, 2.0 * rel / 0.5, atol=1e-12)
    h = np.array([1.0, 0.5, 2.0])
    p, v, _ = BoxEmitter(half_extents=h, speed=1.0).sample(rng, 6000)
    on_face = np.isclose(np.abs(p), h)
    assert np.all(on_face.sum(axis=1) >= 1) and np.all(np.abs(p) <= h + 1e-12)
    face = np.argmax(on_face, axis=1)
    np.testing.assert_allclose(v[np.arange(6000), face], np.sign(p[np.arange(6000), face]))
    area = np.array([h[1] * h[2], h[0] * h[2], h[0] * h[1]])
    np.testing.assert_allclose(np.bincount(face) / 6000, area / area.sum(), atol=0.03)


def test_speed_and_lifetime_distributions():
    em = PointEmitter(speed=5.0, speed_sd=0.5, lifetime=2.0, lifetime_sd=0.3)
    _, v, life = em.sample(np.random.default_rng(3), 20_000)
    speed = np.linalg.norm(v, axis=1)
    assert abs(speed.mean() - 5.0) < 0.02 and abs(speed.std() - 0.5) < 0.02
    assert abs(life.mean() - 2.0) < 0.02 and abs(life.std() - 0.3) < 0.02


def test_colour_and_size_over_life():
    em = PointEmitter(burst=4, lifetime=1.0, color=((1, 0, 0), (0, 0, 1)), size=(1.0, 0.0, 2.0))
    ps = ParticleSystem([em], [], [], 8, 0)
    for _ in range(3):
        ps.step(0.25)                              # age 0.75 now
    c, s = ps.colors(), ps.sizes()
    np.testing.assert_allclose(c[ps.alive], [[0.25, 0, 0.75]] * 4, atol=1e-6)
    np.testing.assert_allclose(s[ps.alive], 1.0, atol=1e-6)       # halfway from 0 to 2
    assert np.all(c[~ps.alive] == 0) and np.all(s[~ps.alive] == 0)


# --------------------------------------------------------------------------- scenes, bad input

def test_figure_17_29_particles_bounce_then_get_blown_down():
    ps = P.figure_17_29(0, capacity=20_000)
    for _ in range(150):
        ps.step(1 / 60)
    live = ps.alive
    x, y, vx = ps.position[live, 0], ps.position[live, 1], ps.velocity[live, 0]
    assert np.any((vx < 0) & (x < -1.0))              # some bounced back off the ball
    past = x > 3.0
    assert past.sum() > 100 and np.median(y[past]) < 1.0   # those past it were blown down


def test_float32_systems_run():
    ps = P.fountain(0, capacity=5000)
    ps32 = ParticleSystem(ps.emitters, ps.forces, ps.colliders, 5000, 0, dtype=np.float32)
    for _ in range(60):
        ps32.step(1 / 60)
    assert ps32.position.dtype == np.float32 and ps32.n_alive > 0


@pytest.mark.parametrize("make, message", [
    (lambda: ParticleSystem([PointEmitter()], capacity=0, rng=0), "`capacity` must be an integer"),
    (lambda: ParticleSystem([PointEmitter()], capacity=-5, rng=0), "`capacity` must be"),
    (lambda: ParticleSystem([PointEmitter()], capacity=10), "`rng` must be a numpy Generator"),
    (lambda: ParticleSystem(["fountain"], capacity=10, rng=0), "`emitters\\[0\\]` must be"),
    (lambda: PointEmitter(position=(np.nan, 0, 0)), "`position` must be finite; got nan"),
    (lambda: PointEmitter(rate=-1.0), "`rate` must be a finite non-negative"),
    (lambda: PointEmitter(lifetime=0.0), "`lifetime` must be a finite positive"),
    (lambda: PointEmitter(start=2.0, stop=1.0), "`stop` must be later"),
    (lambda: ConeEmitter(direction=(0, 0, 0)), "`direction` must be a non-zero"),
    (lambda: SphereEmitter(radius=0.0), "`radius` must be a finite positive"),
    (lambda: SphereCollider(radius=-1.0), "`radius` must be a finite positive"),
    (lambda: PlaneCollider(restitution=1.5), r"`restitution` must lie in \[0, 1\]"),
    (lambda: Wind((1, 0, 0), (0, 0, 0), (1, 0, 1)), "`box_min` must be below `box_max`"),
    (lambda: PointEmitter(color=((2.0, 0, 0),)), r"`color` must lie in \[0, 1\]"),
])
def test_bad_input_is_refused_clearly(make, message):
    with pytest.raises(ValueError, match=message):
        make()


def test_bad_steps_and_clips_are_refused_clearly():
    ps = P.fountain(0, capacity=1000)
    for dt in (0.0, -1.0, np.inf):
        with pytest.raises(ValueError, match="`dt` must be a finite positive"):
            ps.step(dt)
    with pytest.raises(ValueError, match="`fields` entries"):
        ps.run(2, 0.1, fields=("speed",))
    with pytest.raises(ValueError, match="MiB, above the limit"):
        ParticleSystem([PointEmitter()], capacity=1_000_000, rng=0).run(2000, 0.01)
    with pytest.raises(ValueError, match="exceeds the limit"):
        ParticleSystem([PointEmitter()], capacity=P.MAX_CAPACITY + 1, rng=0)
