"""Bad input to the particle modules: refused at the public entry, by name, before any work.

The same five kinds as for the flock: resource guards that came too late or could be
slipped past (a step count with no bound, a burst repeated before the capacity cut it),
complex numbers taken for their real part, NaN or infinity from finite input (a softening
whose square underflows), arguments of the wrong kind, and messages naming the parameter.
"""

import math

import numpy as np
import pytest
from hypothesis import example, given
from hypothesis import strategies as st
from memory_use import peak_bytes

from sandbox.particles import (
    Attractor,
    BoxEmitter,
    ConeEmitter,
    Drag,
    Emitter,
    Gravity,
    ParticleSystem,
    PlaneCollider,
    PointEmitter,
    SphereCollider,
    SphereEmitter,
    Wind,
    figure_17_29,
    fireworks,
    fountain,
    smoke,
    tunnelled_fraction,
)
from sandbox.particles import emitters as E
from sandbox.particles import system as P

X = np.random.default_rng(5).uniform(-2, 2, (6, 3))
V = np.zeros((6, 3))


def refused(fn, name):
    with pytest.raises(ValueError) as info:
        fn()
    assert f"`{name}" in str(info.value), str(info.value)
    return str(info.value)


def system(**kw):
    return ParticleSystem([PointEmitter(rate=100.0, burst=20)], [Gravity()], [PlaneCollider()],
                          200, 0, **kw)


# --------------------------------------------------------------------------- resource guards

def test_a_tiny_dt_in_the_tunnelling_experiment_is_refused_instead_of_looping():
    message = refused(lambda: tunnelled_fraction(0, 1e-9), "dt")
    assert "MAX_STEPS" in message and "300,000,000" in message


def test_a_run_is_bounded_in_steps_and_slot_steps_before_the_first_step(monkeypatch):
    ps = system()
    refused(lambda: ps.run(P.MAX_STEPS + 1, 0.01, record_every=10**9), "steps")
    monkeypatch.setattr(P, "MAX_SLOT_STEPS", 200 * 50)
    message = refused(lambda: ps.run(51, 0.01, record_every=10**9), "steps")
    assert "slot-steps" in message and "MAX_SLOT_STEPS" in message
    assert ps.t == 0.0 and ps.born == 0
    monkeypatch.setattr(P, "MAX_SLOT_STEPS", 400 * 50)
    refused(lambda: tunnelled_fraction(0, 1 / 300, n=400), "dt")          # 90 steps of 400 slots
    assert 0.0 <= tunnelled_fraction(0, 1 / 30, n=400) <= 1.0


def test_an_on_death_burst_is_cut_to_the_free_slots_before_it_is_built():
    # 50 rockets die at once, each asking for 200,000 sparks: 10 million rows of positions
    # and velocities if the burst were repeated before the capacity of 1,000 cut it
    sparks = PointEmitter(burst=200_000)
    rockets = PointEmitter(burst=50, lifetime=0.01, on_death=sparks)
    ps = ParticleSystem([rockets], [], [], 1000, 0)
    ps.step(0.02)
    with pytest.warns(UserWarning, match="births dropped"):
        _, peak = peak_bytes(ps.step, 0.02)
    assert ps.n_alive == 1000 and ps.dropped == 50 * 200_000 - 1000
    assert peak < 8 << 20
    assert np.all(ps.source[ps.alive] == ps.all_emitters.index(sparks))


@pytest.mark.parametrize("rate, variance", [(1e13, 1e14), (1e30, 1e31), (1e100, None)])
def test_huge_rates_fill_the_capacity_without_drawing_huge_laws(rate, variance):
    ps = ParticleSystem([PointEmitter(rate=rate, variance=variance)], [], [], 100, 0)
    with pytest.warns(UserWarning, match="births dropped"):
        ps.step(0.1)
    assert ps.n_alive == 100 and ps.dropped > 0
    assert PointEmitter(rate=rate).count(0, 0.1) > 0


def test_a_very_wide_birth_law_never_asks_numpy_for_an_impossible_poisson_mean():
    em = PointEmitter(rate=10.0, variance=1e100)
    counts = [em.count(seed, 1.0) for seed in range(200)]
    assert all(isinstance(c, int) and c >= 0 for c in counts)


@pytest.mark.parametrize("make, name", [
    (lambda: PointEmitter(burst=E.MAX_BURST + 1), "burst"),
    (lambda: PointEmitter().sample(0, E.MAX_BURST + 1), "k"),
    (lambda: ParticleSystem([PointEmitter()], [], [], P.MAX_CAPACITY + 1, 0), "capacity"),
    (lambda: fountain(0, capacity=10**10), "capacity"),
    (lambda: tunnelled_fraction(0, 0.01, n=10**10), "n"),
])
def test_counts_are_refused_before_anything_is_allocated(make, name):
    message, peak = peak_bytes(refused, make, name)
    assert "limit" in message and peak < 1 << 20


# --------------------------------------------------------------------------- complex input

COMPLEX_CASES = [
    (lambda z: system().step(z), "dt"),
    (lambda z: system().run(2, z), "dt"),
    (lambda z: PointEmitter(rate=z), "rate"),
    (lambda z: PointEmitter(stop=z), "stop"),
    (lambda z: PointEmitter(position=np.array([0, 0, 0]) + z), "position"),
    (lambda z: ConeEmitter(half_angle=z), "half_angle"),
    (lambda z: SphereEmitter(spread=z), "spread"),
    (lambda z: BoxEmitter(half_extents=np.ones(3) * z), "half_extents"),
    (lambda z: PointEmitter().count(0, z), "dt"),
    (lambda z: Gravity((0, z, 0)), "g"),
    (lambda z: Drag(z), "k"),
    (lambda z: Wind((1, 0, 0), box_min=np.zeros(3) + z), "box_min"),
    (lambda z: Wind((1, 0, 0)).inside(X + z), "p"),
    (lambda z: Attractor((0, 0, 0), strength=z), "strength"),
    (lambda z: Attractor((0, 0, 0), softening=z), "softening"),
    (lambda z: Gravity().acceleration(X, V + z), "v"),
    (lambda z: PlaneCollider(restitution=z), "restitution"),
    (lambda z: PlaneCollider().signed_distance(X + z), "p"),
    (lambda z: SphereCollider(radius=z), "radius"),
    (lambda z: SphereCollider().signed_distance(X + z), "p"),
    (lambda z: fountain(0, rate=z), "rate"),
    (lambda z: tunnelled_fraction(0, z), "dt"),
    (lambda z: tunnelled_fraction(0, 0.01, speed=z), "speed"),
]


@pytest.mark.parametrize("z", [1 + 1j, 2 + 0j, np.complex128(0.5)])
@pytest.mark.parametrize("call, name", COMPLEX_CASES)
def test_complex_numbers_are_refused_not_cut_to_their_real_part(call, name, z):
    refused(lambda: call(z), name)


# --------------------------------------------------------------------------- no silent NaN

@pytest.mark.parametrize("softening", [1e-200, 1e-120, 1e-30])
def test_a_tiny_softening_gives_finite_accelerations_even_at_the_centre(softening):
    pull = Attractor((0, 0, 0), strength=10.0, softening=softening)
    p = np.array([[0.0, 0, 0], [1e-150, 0, 0], [1e-100, 0, 0], [1.0, 0, 0], [0, 1e50, 0]])
    a = pull.acceleration(p, np.zeros_like(p))
    assert np.all(np.isfinite(a))
    np.testing.assert_array_equal(a[0], 0.0)                 # no pull at the centre itself
    np.testing.assert_allclose(a[3], [-10.0, 0, 0], rtol=1e-12)
    ps = ParticleSystem([PointEmitter(burst=30, speed=0.0)], [pull], [], 30, 0)
    ps.run(5, 0.01)
    assert np.all(np.isfinite(ps.positions)) and np.all(np.isfinite(ps.velocities))


def test_a_pull_that_would_overflow_is_refused_with_the_softening_it_needs():
    message = refused(lambda: Attractor((0, 0, 0), strength=1e20, softening=1e-200),
                      "strength")
    assert "softening" in message
    Attractor((0, 0, 0), strength=1e20, softening=1e-95)


@given(st.floats(-1e6, 1e6), st.integers(-200, 0), st.floats(0.0, 3.0))
@example(10.0, -200, 0.0)
@example(-3.0, -150, 1e-160)
def test_attractor_accelerations_are_finite_for_any_supported_softening(strength, exponent, r):
    pull = Attractor((0, 0, 0), strength=strength, softening=10.0**exponent)
    p = np.array([[r, 0.0, 0.0], [0.0, r * 1e-100, 0.0]])
    assert np.all(np.isfinite(pull.acceleration(p, np.zeros_like(p))))


@pytest.mark.parametrize("make, name", [
    (lambda: PointEmitter(position=(1e300, 0, 0)), "position"),
    (lambda: PointEmitter(speed=1e300), "speed"),
    (lambda: ConeEmitter(direction=(1e300, 0, 0)), "direction"),
    (lambda: PlaneCollider(normal=(1e300, 0, 0)), "normal"),
    (lambda: SphereCollider().signed_distance(X * 1e200), "p"),
    (lambda: system().step(1e300), "dt"),
    (lambda: system().step(1e-300), "dt"),
])
def test_magnitudes_beyond_the_documented_range_are_refused(make, name):
    message = refused(make, name)
    assert "1e+100" in message or "1e-100" in message


# --------------------------------------------------------------------------- wrong kinds

@pytest.mark.parametrize("make, name", [
    (lambda: ParticleSystem(PointEmitter(), [], [], 10, 0), "emitters"),
    (lambda: ParticleSystem([3.0], [], [], 10, 0), "emitters[0]"),
    (lambda: ParticleSystem([PointEmitter()], Gravity(), [], 10, 0), "forces"),
    (lambda: ParticleSystem([PointEmitter()], [3.0], [], 10, 0), "forces[0]"),
    (lambda: ParticleSystem([PointEmitter()], [], PlaneCollider(), 10, 0), "colliders"),
    (lambda: ParticleSystem([PointEmitter()], [], [Gravity()], 10, 0), "colliders[0]"),
    (lambda: ParticleSystem([PointEmitter()], [], [], 10, 0, dtype=1.0), "dtype"),
    (lambda: ParticleSystem([PointEmitter()], [], [], 10, 0, dtype=np.int32), "dtype"),
    (lambda: ParticleSystem([PointEmitter()], [], [], 2.0, 0), "capacity"),
    (lambda: PointEmitter(on_death=3), "on_death"),
    (lambda: PointEmitter(burst=2.0), "burst"),
    (lambda: PointEmitter(burst=True), "burst"),
    (lambda: PointEmitter(stop=True), "stop"),
    (lambda: PointEmitter(stop=math.nan), "stop"),
    (lambda: PointEmitter(color=((True, False, True),)), "color"),
    (lambda: ConeEmitter(half_angle=True), "half_angle"),
    (lambda: PointEmitter().sample(0, 2.0), "k"),
    (lambda: PointEmitter().sample(0, 3, np.zeros((2, 3))), "origins"),
    (lambda: PointEmitter().sample(0, 2, [[0, 0, np.nan]] * 2), "origins"),
    (lambda: Wind((1, 0, 0), box_max=(1, 1, math.nan)), "box_max"),
    (lambda: Wind((1, 0, 0), box_max=(1, 1)), "box_max"),
    (lambda: Wind((1, 0, 0)).inside(np.zeros((4, 2))), "p"),
    (lambda: Attractor((0, 0, 0), strength=True), "strength"),
    (lambda: PlaneCollider(friction=True), "friction"),
    (lambda: PlaneCollider().signed_distance(np.zeros((4, 2))), "p"),
    (lambda: SphereCollider(continuous="yes"), "continuous"),
    (lambda: SphereCollider().signed_distance([[np.inf, 0, 0]]), "p"),
    (lambda: system().run(2.0, 0.1), "steps"),
    (lambda: system().run(2, 0.1, record_every=0), "record_every"),
    (lambda: system().run(2, 0.1, progress=3), "progress"),
    (lambda: system().run(2, 0.1, fields=3), "fields"),
    (lambda: system().run(2, 0.1, fields=("position",)), "fields"),
    (lambda: tunnelled_fraction(0, 0.01, n=2.0), "n"),
    (lambda: Gravity().acceleration(X, V[:2]), "v"),
])
def test_arguments_of_the_wrong_kind_or_shape_are_refused_by_name(make, name):
    refused(make, name)


@pytest.mark.parametrize("make", [
    lambda seed: ParticleSystem([PointEmitter()], [], [], 10, seed),
    lambda seed: fountain(seed),
    lambda seed: fireworks(seed),
    lambda seed: smoke(seed),
    lambda seed: figure_17_29(seed),
    lambda seed: tunnelled_fraction(seed, 0.01),
    lambda seed: PointEmitter(rate=5.0).count(seed, 0.1),
    lambda seed: PointEmitter().sample(seed, 2),
])
@pytest.mark.parametrize("seed", [-1, 2.5, True, None])
def test_seeds_must_be_non_negative_integers_or_generators(make, seed):
    refused(lambda: make(seed), "rng")


@pytest.mark.parametrize("force", [lambda p, v: p[:, :2], lambda p, v: p + 1j,
                                   lambda p, v: "wind"])
def test_a_force_of_your_own_must_return_real_accelerations_of_the_right_shape(force):
    ps = ParticleSystem([PointEmitter(burst=5)], [Gravity(), force], [], 10, 0)
    refused(lambda: ps.step(0.1), "forces[1]")


def test_emitters_are_checked_however_they_are_built():
    assert isinstance(PointEmitter(), Emitter)
    refused(lambda: PointEmitter(start=3.0, stop=2.0), "stop")
    PointEmitter(stop=math.inf)                          # an open window is allowed
    Wind((1, 0, 0), box_min=(-math.inf, 0, -math.inf))   # so is an open box
