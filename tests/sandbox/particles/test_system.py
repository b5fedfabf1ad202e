"""Tests for sandbox.particles.system: motion against the closed form and a per-particle loop,
the blocks, births and deaths, the fixed-capacity storage, clips, and bad input."""

import tracemalloc
import warnings

import numpy as np
import pytest

from sandbox.particles import (
    Attractor,
    ConeEmitter,
    Drag,
    Gravity,
    ParticleClip,
    ParticleSystem,
    PlaneCollider,
    PointEmitter,
    Wind,
    fireworks,
    fountain,
)
from sandbox.particles import system as P

G = np.array([0.0, -9.81, 0.0])

def burst_system(n, forces=(), colliders=(), capacity=None, seed=0, **emitter):
    """n particles born together at t = 0 from a point emitter (isotropic, given speed)."""
    kw = dict(burst=n, speed=3.0, lifetime=100.0, position=(0.0, 5.0, 0.0))
    kw.update(emitter)
    return ParticleSystem([PointEmitter(**kw)], forces, colliders, capacity or n, seed)

def test_ballistic_motion_matches_the_closed_form_parabola():
    ps = burst_system(50, [Gravity()], speed=4.0)
    ps.step(0.01)                      # births at t = 0, then the first step of motion
    p0 = ps.positions.copy() - ps.velocities * 0.01 + 0.5 * G * 0.01**2   # state at t = 0
    v0 = ps.velocities - G * 0.01
    for _ in range(199):
        ps.step(0.01)
    t = 2.0
    np.testing.assert_allclose(ps.positions, p0 + v0 * t + 0.5 * G * t * t, atol=1e-10)
    np.testing.assert_allclose(ps.velocities, v0 + G * t, atol=1e-10)

def slow_step(p, v, dt, forces_fn, plane_e):
    """Oracle: one particle at a time, plain Python floats."""
    out_p, out_v = [], []
    for pi, vi in zip(p.tolist(), v.tolist(), strict=True):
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

@pytest.mark.parametrize("budget", [P.STEP_BUDGET, 16 * 8 * 37])
def test_vectorised_step_matches_a_per_particle_loop(budget, monkeypatch):
    # 37-slot blocks: most blocks straddle the wind box, some lie wholly in or out of it
    wind = Wind((3.0, 0.0, -1.0), box_min=(-1, -10, -10), box_max=(1, 10, 10), k=2.0)
    pull = Attractor((0.5, 2.0, 0.0), strength=4.0, softening=0.3)
    forces = [Gravity(), Drag(0.4), wind, pull]

    def accel(p, v):
        a = [0.0, -9.81, 0.0]
        a = [a[c] - 0.4 * v[c] for c in range(3)]
        if all(lo <= x <= hi for x, lo, hi in zip(p, (-1, -10, -10), (1, 10, 10), strict=True)):
            a = [a[c] + 2.0 * ((3.0, 0.0, -1.0)[c] - v[c]) for c in range(3)]
        d = [(0.5, 2.0, 0.0)[c] - p[c] for c in range(3)]
        s = 4.0 / (sum(x * x for x in d) + 0.09) ** 1.5
        return [a[c] + s * d[c] for c in range(3)]

    monkeypatch.setattr(P, "STEP_BUDGET", budget)  # 37-slot blocks: 16 rows of 8 bytes
    ps = burst_system(300, forces, [PlaneCollider(restitution=0.4)], speed=6.0,
                      position=(0.0, 1.0, 0.0))
    ps.step(0.02)
    for _ in range(40):
        expect_p, expect_v = slow_step(ps.positions, ps.velocities, 0.02, accel, 0.4)
        ps.step(0.02)
        np.testing.assert_allclose(ps.positions, expect_p, atol=1e-12)
        np.testing.assert_allclose(ps.velocities, expect_v, atol=1e-12)

def test_blocks_with_dead_and_live_slots_give_the_same_run(monkeypatch):
    # a fountain's free list mixes dead and live slots in every block; small blocks (some
    # empty, some full, most mixed) must give the run of one block, to rounding
    runs = []
    for budget in (P.STEP_BUDGET, 16 * 8 * 64):
        monkeypatch.setattr(P, "STEP_BUDGET", budget)  # 37-slot blocks: 16 rows of 8 bytes
        ps = fountain(5, capacity=3000, rate=1000.0)
        ps.forces = ps.forces + (Wind((2.0, 0.0, 0.0), box_min=(0.0, 1.0, -9.0), k=1.5),)
        ps = ParticleSystem(ps.emitters, ps.forces, ps.colliders, 3000, 5)
        for _ in range(150):
            ps.step(1 / 60)
        runs.append(ps)
    one, small = runs
    assert one.died > 0 and small._block_live.size > 40
    np.testing.assert_array_equal(one.alive, small.alive)
    assert one.collisions == small.collisions
    np.testing.assert_allclose(small.positions[small.alive], one.positions[one.alive], atol=1e-12)
    np.testing.assert_allclose(small.velocities[small.alive], one.velocities[one.alive], atol=1e-12)
    assert np.all(small.velocities[~small.alive] == 0)
    np.testing.assert_array_equal(small._block_live,
                                  np.add.reduceat(small.alive, np.arange(0, 3000, 64)))

def test_particles_die_at_their_lifetime():
    dt = 1 / 64
    ps = burst_system(30, lifetime=0.5)
    for _ in range(32):
        ps.step(dt)
    assert ps.n_alive == 30 and np.all(ps.age[ps.alive] == 0.5)
    ps.step(dt)
    assert ps.n_alive == 0 and ps.died == 30
    assert np.all(ps.velocities == 0)                   # dead slots are frozen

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
    np.testing.assert_allclose(np.linalg.norm(ps.velocities[sparks] - [0, 5.0, 0], axis=1), 1.0)

def test_capacity_arrays_keep_their_identity_and_steps_allocate_little():
    ps = fountain(0, capacity=100_000, rate=4000.0)
    arrays = [ps.positions, ps.velocities, ps.age, ps.lifetime, ps.alive, ps.source]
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
    now = [ps.positions, ps.velocities, ps.age, ps.lifetime, ps.alive, ps.source]
    assert all(a is b for a, b in zip(arrays, now, strict=True))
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
    runs = [fireworks(seed, capacity=3000).run(120, 1 / 60, record_every=30)
            for seed in (4, 4, 5)]
    np.testing.assert_array_equal(runs[0].positions, runs[1].positions)
    np.testing.assert_array_equal(runs[0].colors, runs[1].colors)
    assert not np.array_equal(runs[0].positions, runs[2].positions)
    clip = runs[0]
    assert clip.t.shape == (5,) and clip.positions.shape == (5, 3000, 3)
    assert clip.positions.dtype == np.float32 and clip.alive.dtype == bool
    assert np.all(clip.sizes[~clip.alive] == 0)

def test_colour_and_size_over_life():
    em = PointEmitter(burst=4, lifetime=1.0, color=((1, 0, 0), (0, 0, 1)), size=(1.0, 0.0, 2.0))
    ps = ParticleSystem([em], [], [], 8, 0)
    for _ in range(3):
        ps.step(0.25)                              # age 0.75 now
    c, s = ps.colors(), ps.sizes()
    np.testing.assert_allclose(c[ps.alive], [[0.25, 0, 0.75]] * 4, atol=1e-6)
    np.testing.assert_allclose(s[ps.alive], 1.0, atol=1e-6)       # halfway from 0 to 2
    assert np.all(c[~ps.alive] == 0) and np.all(s[~ps.alive] == 0)

def test_float32_systems_run():
    ps = fountain(0, capacity=5000)
    ps32 = ParticleSystem(ps.emitters, ps.forces, ps.colliders, 5000, 0, dtype=np.float32)
    for _ in range(60):
        ps32.step(1 / 60)
    assert ps32.positions.dtype == np.float32 and ps32.n_alive > 0

@pytest.mark.parametrize("make, message", [
    (lambda: ParticleSystem([PointEmitter()], [], [], 0, 0), "`capacity` must be an integer"),
    (lambda: ParticleSystem([PointEmitter()], [], [], -5, 0), "`capacity` must be"),
    (lambda: ParticleSystem([PointEmitter()], [], [], 10, None), "`rng` must be a numpy Generator"),
    (lambda: ParticleSystem(["fountain"], [], [], 10, 0), "`emitters\\[0\\]` must be"),
])
def test_bad_input_is_refused_clearly(make, message):
    with pytest.raises(ValueError, match=message):
        make()


def test_bad_steps_and_clips_are_refused_clearly():
    ps = fountain(0, capacity=1000)
    for dt in (0.0, -1.0, np.inf):
        with pytest.raises(ValueError, match="`dt` must be a finite positive"):
            ps.step(dt)
    with pytest.raises(ValueError, match="`fields` entries"):
        ps.run(2, 0.1, fields=("speed",))
    with pytest.raises(ValueError, match="MiB, above the limit"):
        ParticleSystem([PointEmitter()], [], [], 1_000_000, 0).run(2000, 0.01)
    with pytest.raises(ValueError, match="exceeds the limit"):
        ParticleSystem([PointEmitter()], [], [], P.MAX_CAPACITY + 1, 0)


def test_the_state_and_the_clip_share_the_flocks_names():
    ps = fountain(1, capacity=500, rate=400.0)
    assert ps.positions.shape == ps.velocities.shape == (500, 3)
    assert ps.step(0.05) is ps
    clip = ps.run(4, 0.05, record_every=2)
    np.testing.assert_array_equal(clip.positions[-1], ps.positions.astype(np.float32))
    np.testing.assert_array_equal(clip.alive[-1], ps.alive)
    np.testing.assert_array_equal(clip.colors[-1], ps.colors())
    np.testing.assert_array_equal(clip.sizes[-1], ps.sizes())
    only = ps.run(2, 0.05, fields=("alive",))
    assert only.positions is None and only.colors is None and only.alive.shape == (3, 500)


def test_a_clip_checks_what_it_is_given():
    t = np.array([0.0, 0.1])
    alive = np.array([[True, False], [True, True]])
    positions = np.zeros((2, 2, 3), np.float32)
    clip = ParticleClip(t, positions, alive)
    assert clip.positions is positions and clip.sizes is None
    for kwargs, message in [
        (dict(t=[0.1, 0.0]), "non-decreasing"),
        (dict(t=t, positions=np.zeros((2, 2, 2))), r"`positions` must have shape \(2, any, 3\)"),
        (dict(t=t, positions=positions, alive=np.ones((2, 3), bool)),
         r"`alive` must have shape \(2, 2\)"),
        (dict(t=t, alive=alive.astype(float)), "`alive` must hold booleans"),
        (dict(t=t, colors=np.full((2, 2, 3), 1.5, np.float32)), r"`colors` must lie in \[0, 1\]"),
        (dict(t=t, sizes=-np.ones((2, 2))), "`sizes` must be non-negative"),
        (dict(t=t, positions=np.full((2, 2, 3), np.inf)), "`positions` must be finite"),
    ]:
        with pytest.raises(ValueError, match=message):
            ParticleClip(**kwargs)


def test_the_block_budget_sets_the_blocks(monkeypatch):
    monkeypatch.setattr(P, "STEP_BUDGET", 16 * 8 * 100)  # 100 float64 slots per block
    ps = ParticleSystem([PointEmitter(burst=10)], [], [], 1050, 0)
    assert ps._block_live.size == 11 and ps._block.n == 100
    ps32 = ParticleSystem([PointEmitter(burst=10)], [], [], 1050, 0, dtype=np.float32)
    assert ps32._block.n == 200  # half the bytes per row: twice the slots
