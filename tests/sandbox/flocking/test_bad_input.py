"""Bad input to the flocking modules: refused at the public entry, by name, before any work.

Five kinds of fault, each with its own tests: resource guards that a large argument could
slip past (or that came after the allocation they guard), complex numbers taken for their
real part, NaN or infinity produced from finite input, arguments of the wrong kind or
shape, and messages that named an internal variable instead of the public parameter.
"""

import math

import numpy as np
import pytest
from hypothesis import example, given
from hypothesis import strategies as st
from memory_use import peak_bytes, refusal_peak
from scipy.spatial import cKDTree

from sandbox.flocking import (
    Flock,
    FlockParams,
    LeaderGoal,
    MigrationGoal,
    Neighbours,
    PathGoal,
    PlaneObstacle,
    SphereObstacle,
    alignment_velocity,
    allocate_acceleration,
    allocation_fractions,
    average_urges,
    avoidance_velocity,
    clamp_norm,
    clamp_speed,
    cohesion_velocity,
    external_acceleration,
    external_velocity,
    find_neighbours,
    leader_velocity,
    migration_velocity,
    nearest_neighbour_distances,
    obstacle_course,
    path_velocity,
    quat_from_heading,
    random_flock,
    separation_velocity,
    spread,
    turnback,
    wander_velocity,
)
from sandbox.flocking import flock as B
from sandbox.flocking import neighbours as neighbour_search
from sandbox.vectors import row_norms

RNG = np.random.default_rng(7)
P = RNG.uniform(-2, 2, (6, 3))
V = RNG.uniform(-1, 1, (6, 3)) + [1.0, 0, 0]


def nb():
    return find_neighbours(P, 3.0)


def refused(fn, name):
    """fn() raises ValueError whose message names the parameter `name`."""
    with pytest.raises(ValueError) as info:
        fn()
    assert f"`{name}" in str(info.value), str(info.value)
    return str(info.value)




def _refusal_peak_message(fn):
    peak, info = refusal_peak(fn)
    return peak, str(info.value)


# --------------------------------------------------------------------------- resource guards

@pytest.mark.parametrize("make, name", [
    (lambda: random_flock(0, 10**10), "n"),
    (lambda: obstacle_course(0, 10**10), "n"),
    (lambda: turnback(0, n_followers=10**10), "n_followers"),
])
def test_flock_sizes_are_refused_before_anything_is_allocated(make, name):
    peak, message = _refusal_peak_message(make)
    assert f"`{name}`" in message and "MAX_BOIDS" in message
    assert peak < 1 << 20


def test_a_dense_cluster_with_a_far_outlier_is_refused_before_pairs_are_listed():
    # 9,000 boids inside a 1 cm box and one a kilometre away: the extent of the flock says
    # "sparse", but the cluster alone holds 40 million pairs, twice the limit
    p = np.vstack([np.random.default_rng(0).uniform(0, 0.01, (9000, 3)), [[1e3, 1e3, 1e3]]])
    peak, message = _refusal_peak_message(lambda: find_neighbours(p, radius=1.0))
    assert "40,495,500 neighbour pairs" in message and "MAX_PAIRS" in message
    assert peak < 16 << 20                      # the pair list alone would take over 1 GB


def test_the_exact_count_lets_through_what_fits_under_a_low_limit(monkeypatch):
    # with the limit lowered below n(n-1)/2 the grid bound and the exact count are both
    # exercised; a flock whose true pair count fits is searched as usual
    p = np.random.default_rng(1).uniform(0, 10, (60, 3))
    pairs = len(cKDTree(p).query_pairs(1.5))
    monkeypatch.setattr(neighbour_search, "MAX_PAIRS", pairs)
    assert find_neighbours(p, 1.5).i.size == 2 * pairs
    monkeypatch.setattr(neighbour_search, "MAX_PAIRS", pairs - 1)
    with pytest.raises(ValueError, match=f"{pairs:,} neighbour pairs"):
        find_neighbours(p, 1.5)


clouds = st.tuples(st.integers(2, 60), st.integers(0, 3), st.floats(0.05, 3.0),
                   st.integers(0, 2**32 - 1))


@given(clouds)
@example((40, 3, 1.0, 0))
def test_the_grid_bound_never_undercounts_the_pairs(cloud):
    # uniform points plus a few tight clusters: the bound must hold for any arrangement
    n, clusters, radius, seed = cloud
    rng = np.random.default_rng(seed)
    parts = [rng.uniform(0, 5, (n, 3))]
    for _ in range(clusters):
        parts.append(rng.uniform(0, 0.2, (n // 2 + 1, 3)) + rng.uniform(0, 5, 3))
    p = np.vstack(parts)
    exact = (cKDTree(p).count_neighbors(cKDTree(p), radius) - len(p)) // 2
    assert neighbour_search._pair_bound(p, radius) >= exact


@pytest.mark.parametrize("radius", [1e-3, 1e-9])
def test_the_grid_bound_holds_when_cells_are_merged_or_points_coincide(radius):
    # a wide flock and a tiny radius ask for more cells than the grid keeps (they merge);
    # copies of one point share a cell
    rng = np.random.default_rng(4)
    p = np.vstack([rng.uniform(-1e6, 1e6, (300, 3)), np.zeros((50, 3)),
                   rng.uniform(0, 2 * radius, (50, 3))])
    exact = (cKDTree(p).count_neighbors(cKDTree(p), radius) - len(p)) // 2
    assert exact >= 50 * 49 // 2
    assert neighbour_search._pair_bound(p, radius) >= exact


def test_a_run_is_bounded_in_steps_and_boid_steps_before_the_first_step(monkeypatch):
    flock = random_flock(0, 50)
    refused(lambda: flock.run(B.MAX_STEPS + 1, 0.01, record_every=10**9), "steps")
    monkeypatch.setattr(B, "MAX_BOID_STEPS", 50 * 100)
    message = refused(lambda: flock.run(101, 0.01, record_every=10**9), "steps")
    assert "boid-steps" in message and "MAX_BOID_STEPS" in message
    assert flock.t == 0.0                       # refused before any step was taken
    assert flock.run(100, 0.01, record_every=50).t.shape == (3,)


def test_many_copies_of_one_position_are_measured_without_quadratic_work():
    # a k-d tree cannot split copies of one point; they are settled first (distance 0)
    rng = np.random.default_rng(2)
    p = np.vstack([np.zeros((300, 3)), rng.integers(0, 3, (200, 3)).astype(float),
                   rng.uniform(-3, 3, (100, 3)), [[-0.0, 0.0, 0.0]]])
    rng.shuffle(p)
    d = np.linalg.norm(p[:, None] - p[None], axis=-1)
    np.fill_diagonal(d, np.inf)
    np.testing.assert_allclose(nearest_neighbour_distances(p), d.min(axis=1), atol=0)
    assert not nearest_neighbour_distances(np.zeros((200_000, 3))).any()


def test_projecting_onto_a_long_path_keeps_its_temporaries_small():
    path = PathGoal(np.c_[np.arange(2000.0), np.zeros((2000, 2))])
    p = np.random.default_rng(3).uniform(0, 2000, (4000, 3))
    s, peak = peak_bytes(path.project, p)
    np.testing.assert_allclose(s, np.clip(p[:, 0], 0, 1999), atol=1e-9)
    assert peak < 100 << 20                     # all pairs at once would take 190 MB per array


# --------------------------------------------------------------------------- complex input

COMPLEX_CASES = [
    (lambda z: find_neighbours(P, z), "radius"),
    (lambda z: find_neighbours(P, 3.0, V, fov=z), "fov"),
    (lambda z: find_neighbours(P + z, 3.0), "p"),
    (lambda z: clamp_norm(V, z), "max_norm"),
    (lambda z: clamp_speed(V, z, 2.0), "min_speed"),
    (lambda z: clamp_speed(V, 0.5, z), "max_speed"),
    (lambda z: allocation_fractions([1.0, 2.0], z), "budget"),
    (lambda z: allocate_acceleration(np.stack([V, V]) * z, 1.0), "requests"),
    (lambda z: average_urges(np.stack([V, V]), [1.0, z]), "weights"),
    (lambda z: separation_velocity(P, V, nb(), z, 1.0), "separation_radius"),
    (lambda z: cohesion_velocity(P, V, nb(), 3.0, z), "speed"),
    (lambda z: avoidance_velocity(P, V, [PlaneObstacle((0, -5, 0), (0, 1, 0))], z, 1, 1),
     "distance"),
    (lambda z: path_velocity(P, V, PathGoal([[0, 0, 0], [1, 0, 0]]), z), "speed"),
    (lambda z: leader_velocity(P, V, LeaderGoal(0), z, 0.5), "max_speed"),
    (lambda z: migration_velocity(V, MigrationGoal((1, 0, 0)), z), "speed"),
    (lambda z: wander_velocity(V, 0, z), "speed"),
    (lambda z: external_acceleration(V, drag=z), "drag"),
    (lambda z: external_velocity(V, z), "dt"),
    (lambda z: quat_from_heading(V, V, bank=z), "bank"),
    (lambda z: quat_from_heading(V, V, gravity=z), "gravity"),
    (lambda z: SphereObstacle((0, 0, 0), z), "radius"),
    (lambda z: PathGoal([[0, 0, 0], [1, 0, 0]], lookahead=z), "lookahead"),
    (lambda z: LeaderGoal(0, distance=z), "distance"),
    (lambda z: MigrationGoal((1, 0, 0), speed=z), "speed"),
    (lambda z: FlockParams(fov=z), "fov"),
    (lambda z: FlockParams(min_speed=z), "min_speed"),
    (lambda z: FlockParams(weights={"cohesion": z}), "weights['cohesion']"),
    (lambda z: random_flock(0, 5, jitter=z), "jitter"),
    (lambda z: random_flock(0, 5).step(z), "dt"),
    (lambda z: random_flock(0, 5).run(2, 0.1, bank=z), "bank"),
    (lambda z: random_flock(0, 5).quaternions(bank=z), "bank"),
]


@pytest.mark.parametrize("z", [1 + 1j, 2 + 0j, np.complex128(1.5)])
@pytest.mark.parametrize("call, name", COMPLEX_CASES)
def test_complex_numbers_are_refused_not_cut_to_their_real_part(call, name, z):
    refused(lambda: call(z), name)


# --------------------------------------------------------------------------- no silent NaN

def test_norms_of_huge_and_tiny_vectors_neither_overflow_nor_vanish():
    x = np.array([[3e200, 4e200, 0.0], [3.0, 4.0, 0.0], [0.0, 0.0, 0.0]])
    np.testing.assert_allclose(row_norms(x), [5e200, 5.0, 0.0], rtol=1e-15)
    np.testing.assert_allclose(clamp_speed(x, 1.0, 2.0), [[1.2, 1.6, 0], [1.2, 1.6, 0], [0, 0, 0]])
    np.testing.assert_allclose(clamp_norm(x, 10.0), [[6, 8, 0], [3, 4, 0], [0, 0, 0]])
    tiny = np.array([[[3e-200, 4e-200, 0.0]], [[1.0, 0.0, 0.0]]])
    a = allocate_acceleration(tiny, 1e-200)                 # the first urge gets 1e-200
    np.testing.assert_allclose(a, [[0.6e-200, 0.8e-200, 0.0]], rtol=1e-12)
    huge = np.array([[[1e300, 0.0, 0.0]], [[0.0, 1e300, 0.0]]])
    np.testing.assert_allclose(allocate_acceleration(huge, 1.5e300), [[1e300, 0.5e300, 0]])
    np.testing.assert_allclose(average_urges(huge, [1e308, 1e308]), [[0.5e300, 0.5e300, 0]])


@given(st.lists(st.floats(-1.0, 1.0), min_size=3, max_size=3), st.integers(-300, 300))
@example([1.0, 1.0, 0.0], 200)
@example([0.5, -1.0, 0.25], -200)
def test_clamp_speed_is_exact_at_every_scale(components, power):
    # the direction of a velocity survives scaling by any power of ten it can represent
    v = np.array([components]) * 10.0**power
    speed = float(np.linalg.norm(np.array(components))) * 10.0**power
    out = clamp_speed(v, 0.0, 1.0)
    assert np.all(np.isfinite(out))
    if speed > 1e-12 and np.all(np.isfinite(v)):
        np.testing.assert_allclose(np.linalg.norm(out), min(speed, 1.0), rtol=1e-12)


def test_a_step_that_would_carry_boids_off_every_scale_is_refused():
    flock = random_flock(0, 5, FlockParams(max_speed=1e100, cruise_speed=1e99), jitter=0.0)
    refused(lambda: flock.step(1e100), "dt")
    assert flock.t == 0.0 and np.all(np.isfinite(flock.positions))


@pytest.mark.parametrize("make, name", [
    (lambda: find_neighbours(P * 1e200, 1.0), "p"),
    (lambda: spread(P * 1e200), "p"),
    (lambda: nearest_neighbour_distances(P * 1e300), "p"),
    (lambda: SphereObstacle((0, 0, 0), 1.0).signed_distance(P * 1e200), "p"),
    (lambda: PlaneObstacle((0, 0, 0), (1e300, 0, 0)), "normal"),
    (lambda: find_neighbours(P, 1e300), "radius"),
    (lambda: FlockParams(max_speed=1e300), "max_speed"),
    (lambda: FlockParams(response_time=1e-300), "response_time"),
])
def test_magnitudes_beyond_the_documented_range_are_refused(make, name):
    message = refused(make, name)
    assert "1e+100" in message or "1e-100" in message


def test_a_boid_moving_along_world_up_and_x_still_gets_a_rotation():
    q = quat_from_heading([[1.0, 0, 0], [0, 0, 0]], up=(1.0, 0.0, 0.0))
    np.testing.assert_allclose(np.linalg.norm(q, axis=1), 1.0)
    assert np.all(np.isfinite(q))


# --------------------------------------------------------------------------- wrong kinds

@pytest.mark.parametrize("bad", [1.0, "neighbours", None, np.zeros((6, 3))])
@pytest.mark.parametrize("call", [
    lambda x: separation_velocity(P, V, x, 1.0, 1.0),
    lambda x: alignment_velocity(V, x),
    lambda x: cohesion_velocity(P, V, x, 3.0, 1.0),
    lambda x: Flock(P, V, FlockParams(), 0).desired_velocities(0 if x is None else x),
])
def test_a_number_or_an_array_is_not_taken_for_neighbours(call, bad):
    refused(lambda: call(bad), "neighbours")


def test_neighbours_of_another_flock_are_refused():
    other = find_neighbours(np.vstack([P, P + 0.1]), 3.0)            # 12 boids, not 6
    for call in (lambda: separation_velocity(P, V, other, 1.0, 1.0),
                 lambda: alignment_velocity(V, other),
                 lambda: cohesion_velocity(P, V, other, 3.0, 1.0),
                 lambda: Flock(P, V, FlockParams(), 0).desired_velocities(other)):
        message = refused(call, "neighbours")
        assert "6 boids" in message and "12" in message


def test_neighbours_built_by_hand_are_checked():
    Neighbours([0, 1], [1, 0], [[1.0, 0, 0], [-1.0, 0, 0]], [1.0, 1.0], 2)
    refused(lambda: Neighbours([0, 2], [1, 0], [[1.0, 0, 0]] * 2, [1.0, 1.0], 2), "i")
    refused(lambda: Neighbours([0.5], [1], [[1.0, 0, 0]], [1.0], 2), "i")
    refused(lambda: Neighbours([0], [1], [[np.nan, 0, 0]], [1.0], 2), "offset")
    refused(lambda: Neighbours([0], [1], [[1.0, 0, 0]], [1.0, 2.0], 2), "distance")
    refused(lambda: Neighbours([0], [1], [[1.0, 0, 0]], [1.0], 2.0), "n")
    refused(lambda: nb().sum(np.ones(3)), "values")
    refused(lambda: nb().sum(np.full(nb().i.size, np.inf)), "values")


@pytest.mark.parametrize("make, name", [
    (lambda: FlockParams(weights=3.0), "weights"),
    (lambda: FlockParams(priorities=3), "priorities"),
    (lambda: FlockParams(obstacles=SphereObstacle((0, 0, 0), 1.0)), "obstacles"),
    (lambda: FlockParams(obstacles=(1.0,)), "obstacles[0]"),
    (lambda: FlockParams(path=(0, 0, 0)), "path"),
    (lambda: Flock(P, V, 3.0, 0), "params"),
    (lambda: random_flock(0, 5, params={"radius": 2.0}), "params"),
    (lambda: avoidance_velocity(P, V, 2.0, 1.0, 1.0, 1.0), "obstacles"),
    (lambda: avoidance_velocity(P, V, ["wall"], 1.0, 1.0, 1.0), "obstacles[0]"),
    (lambda: path_velocity(P, V, [[0, 0, 0], [1, 0, 0]], 1.0), "path"),
    (lambda: leader_velocity(P, V, 0, 4.0, 0.5), "leader"),
    (lambda: migration_velocity(V, (1.0, 0, 0), 1.0), "migration"),
    (lambda: Flock(P, V, FlockParams(), 0).steering(3.0), "desired"),
    (lambda: Flock(P, V, FlockParams(), 0).steering({"flee": V}), "desired key"),
    (lambda: Flock(P, V, FlockParams(), 0).steering({"cohesion": V[:2]}), "desired['cohesion']"),
    (lambda: Flock(P, V, FlockParams(), 0).run(2, 0.1, progress="bar"), "progress"),
    (lambda: PathGoal([[0, 0, 0], [1, 0, 0]], closed="yes"), "closed"),
])
def test_objects_of_the_wrong_kind_are_refused_by_name(make, name):
    refused(make, name)


@pytest.mark.parametrize("make, name", [
    (lambda: clamp_speed(V, 3.0, 2.0), "min_speed"),
    (lambda: clamp_speed(V, -1.0, 2.0), "min_speed"),
    (lambda: clamp_norm(V, -1.0), "max_norm"),
    (lambda: clamp_norm(V, [1.0, 2.0]), "max_norm"),
    (lambda: allocation_fractions(3.0, 1.0), "magnitudes"),
    (lambda: allocation_fractions([1.0, 2.0], True), "budget"),
    (lambda: allocate_acceleration(np.stack([V, V]), [1.0, 2.0]), "budget"),
    (lambda: average_urges(np.stack([V, V]), [1.0]), "weights"),
    (lambda: quat_from_heading(V, V, bank=math.inf), "bank"),
    (lambda: quat_from_heading(V, V, bank=True), "bank"),
    (lambda: quat_from_heading(V, up=(0, 0, 0)), "up"),
    (lambda: quat_from_heading(V, V[:2]), "acceleration"),
    (lambda: find_neighbours(P, 3.0, V[:2], fov=360.0), "v"),
    (lambda: find_neighbours(P, 3.0, V, fov=True), "fov"),
    (lambda: find_neighbours(P, 3.0, max_neighbours=2.0), "max_neighbours"),
    (lambda: find_neighbours(P.astype(bool), 3.0), "p"),
    (lambda: separation_velocity(P[:2], V, nb(), 1.0, 1.0), "p"),
    (lambda: random_flock(0, 2.0), "n"),
    (lambda: random_flock(0, True), "n"),
    (lambda: random_flock(0, 5, heading=(0, 0, 0)), "heading"),
    (lambda: turnback(0, n_followers=-1), "n_followers"),
    (lambda: turnback(0, n_followers=3.0), "n_followers"),
    (lambda: FlockParams(max_neighbours=2.0), "max_neighbours"),
    (lambda: FlockParams(fov=True), "fov"),
    (lambda: LeaderGoal(1.0), "index"),
    (lambda: Flock(P, V, FlockParams(), 0).run(2.0, 0.1), "steps"),
    (lambda: Flock(P, V, FlockParams(), 0).run(2, 0.1, record_every=1.0), "record_every"),
    (lambda: spread(np.zeros((0, 3))), "p"),
])
def test_numbers_and_shapes_are_checked_at_the_entry(make, name):
    refused(make, name)


@pytest.mark.parametrize("make", [
    lambda seed: random_flock(seed, 5),
    lambda seed: obstacle_course(seed, 5),
    lambda seed: turnback(seed),
    lambda seed: Flock(P, V, FlockParams(), seed),
    lambda seed: wander_velocity(V, seed, 1.0),
])
@pytest.mark.parametrize("seed", [-1, 1.5, True, "0"])
def test_seeds_must_be_non_negative_integers_or_generators(make, seed):
    refused(lambda: make(seed), "rng")


# --------------------------------------------------------------------------- names in messages

@pytest.mark.parametrize("make, name", [
    (lambda: allocate_acceleration(np.full((2, 6, 3), np.nan), 1.0), "requests"),
    (lambda: FlockParams(max_speed=0.1), "min_speed"),
    (lambda: Flock(P, V, FlockParams(), 0).run(2, 0.1, bank=np.nan), "bank"),
    (lambda: random_flock(0, 5).quaternions(gravity=-1.0), "gravity"),
    (lambda: external_velocity(V, 0.1, mass=0.0), "mass"),
    (lambda: Flock(np.zeros((B.MAX_BOIDS + 1, 3)), np.zeros((B.MAX_BOIDS + 1, 3)),
                   FlockParams(), 0), "positions"),
])
def test_messages_name_the_public_parameter(make, name):
    refused(make, name)
