"""Tests for sandbox.flocking.flock: neighbourhoods, urges, allocation, heading, and flock behaviour."""

import dataclasses
import math
import warnings

import numpy as np
import pytest
from hypothesis import assume, example, given
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from sandbox.flocking import flock as B
from sandbox.flocking import (
    alignment_velocity, allocate_acceleration, allocation_fractions, average_urges,
    avoidance_velocity, clamp_speed, cohesion_velocity, external_velocity, find_neighbours, Flock,
    FlockParams, leader_velocity, LeaderGoal, MigrationGoal, nearest_neighbour_distances,
    order_parameter, PathGoal, PlaneObstacle, quat_from_heading, random_flock,
    separation_velocity, SphereObstacle, spread,
)

ONLY = {u: 0.0 for u in B.URGES}


def only(urge, **kw):
    """Parameters with a single urge switched on."""
    return FlockParams(weights={**ONLY, urge: 1.0}, **kw)


# --------------------------------------------------------------------------- oracles

def brute_neighbours(p, v, radius, fov_deg, max_neighbours=None):
    """Slow obvious oracle: every ordered pair, one at a time."""
    n = len(p)
    half = math.radians(fov_deg) / 2
    seen = {}
    for i in range(n):
        row = []
        for j in range(n):
            if i == j:
                continue
            d = p[j] - p[i]
            dist = float(np.linalg.norm(d))
            if dist > radius:
                continue
            speed = float(np.linalg.norm(v[i]))
            if fov_deg < 360 and speed > 0:
                cos = float(d @ v[i]) / (speed * dist) if dist > 0 else 1.0
                if math.acos(max(-1.0, min(1.0, cos))) > half + 1e-9:
                    continue
            row.append((dist, j))
        row.sort()
        if max_neighbours is not None:
            row = row[:max_neighbours]
        seen[i] = {j for _, j in row}
    return seen


def as_sets(nb):
    out = {i: set() for i in range(nb.n)}
    for i, j in zip(nb.i.tolist(), nb.j.tolist()):
        out[i].add(j)
    return out


def allocation_oracle(requests, budget):
    """Hand out the budget one urge at a time, in a plain loop, for each boid."""
    u, n, _ = requests.shape
    out = np.zeros((n, 3))
    for b in range(n):
        left = budget
        for k in range(u):
            mag = float(np.linalg.norm(requests[k, b]))
            if left <= 0:
                break
            share = min(mag, left)
            if mag > 0:
                out[b] += requests[k, b] * share / mag
            left -= share
    return out


# --------------------------------------------------------------------------- neighbours

@pytest.mark.parametrize("fov", [360.0, 270.0, 120.0, 0.0])
@pytest.mark.parametrize("seed", range(4))
def test_neighbour_search_matches_brute_force(seed, fov):
    rng = np.random.default_rng(seed)
    p = rng.uniform(0, 6, (70, 3))
    v = rng.normal(size=(70, 3))
    v[:3] = 0.0                                   # boids at rest see all round
    expected = brute_neighbours(p, v, 1.7, fov)
    for method in ("kdtree", "brute"):
        nb = find_neighbours(p, 1.7, v, fov, method=method)
        assert as_sets(nb) == expected
        np.testing.assert_allclose(nb.offset, p[nb.j] - p[nb.i], atol=1e-12)
        np.testing.assert_allclose(nb.distance, np.linalg.norm(nb.offset, axis=1), atol=1e-12)


@pytest.mark.parametrize("seed", range(3))
def test_max_neighbours_keeps_the_nearest(seed):
    rng = np.random.default_rng(10 + seed)
    p = rng.uniform(0, 4, (60, 3))
    v = rng.normal(size=(60, 3))
    nb = find_neighbours(p, 2.0, v, 300.0, max_neighbours=4)
    assert as_sets(nb) == brute_neighbours(p, v, 2.0, 300.0, max_neighbours=4)
    assert nb.count().max() <= 4


def test_neighbour_reference_values():
    nb = find_neighbours([[0, 0, 0], [1, 0, 0], [5, 0, 0]], radius=2.0)
    assert nb.count().tolist() == [1, 1, 0]
    # boid 0 flies +x with a 90 degree cone: sees the mate ahead, not the one behind
    nb = find_neighbours([[0, 0, 0], [1, 0, 0], [-1, 0, 0]], 2.0, [[1, 0, 0]] * 3, fov=90.0)
    assert sorted(as_sets(nb)[0]) == [1]


# --------------------------------------------------------------------------- urges

def test_separation_formula_for_two_boids():
    p = np.array([[0.0, 0, 0], [0.6, 0, 0]])
    v = np.array([[1.0, 0, 0], [1.0, 0, 0]])
    nb = find_neighbours(p, 2.0)
    out = separation_velocity(p, v, nb, separation_radius=1.0, speed=2.0)
    np.testing.assert_allclose(out[0], [1.0 - 2.0 * 0.4, 0, 0])  # pushed away by (1 - 0.6)
    np.testing.assert_allclose(out[1], [1.0 + 2.0 * 0.4, 0, 0])
    far = separation_velocity(p * 3, v, find_neighbours(p * 3, 2.0), 1.0, 2.0)
    np.testing.assert_allclose(far, v)                       # beyond r_s: no request


def test_alignment_and_cohesion_reference_values():
    p = np.array([[0.0, 0, 0], [1.0, 0, 0], [0, 1.0, 0], [9.0, 9, 9]])
    v = np.array([[1.0, 0, 0], [0, 2.0, 0], [0, 0, 3.0], [1, 1, 1]])
    nb = find_neighbours(p, 1.5)
    np.testing.assert_allclose(alignment_velocity(v, nb)[0], [0, 1.0, 1.5])
    np.testing.assert_allclose(alignment_velocity(v, nb)[3], v[3])        # alone
    np.testing.assert_allclose(cohesion_velocity(p, v, nb, 1.5, 3.0)[0],
                               3.0 * np.array([0.5, 0.5, 0]) / 1.5)
    np.testing.assert_allclose(cohesion_velocity(p, v, nb, 1.5, 3.0)[3], v[3])


def test_avoidance_field_values_and_extent():
    ball = SphereObstacle((0, 0, 0), 1.0)
    p = np.array([[1.5, 0, 0], [0, 2.5, 0], [0, 3.5, 0]])
    v = np.zeros((3, 3))
    out = avoidance_velocity(p, v, [ball], distance=2.0, strength=4.0, response_time=0.5)
    np.testing.assert_allclose(out[0], [0.5 * 4.0 * (1 / 0.5 - 1 / 2.0), 0, 0])
    np.testing.assert_allclose(out[1], [0, 0.5 * 4.0 * (1 / 1.5 - 1 / 2.0), 0])
    np.testing.assert_allclose(out[2], 0.0)                               # beyond D
    ground = PlaneObstacle((0, 0, 0), (0, 2, 0))
    np.testing.assert_allclose(avoidance_velocity([[3, 1, 0]], [[1, 0, 0]], [ground], 2.0, 4.0,
                                                  1.0), [[1, 4.0 * 0.5, 0]])


def test_avoidance_field_is_minus_the_gradient_of_its_potential():
    # a = k (1/d - 1/D) n  is  -grad U  with  U = -k (ln d - d / D)  (d distance to surface)
    ball, D, k = SphereObstacle((0.3, -0.2, 0.1), 1.2), 2.0, 3.0

    def U(x):
        d = np.linalg.norm(x - ball.center) - ball.radius
        return -k * (math.log(d) - d / D)

    rng = np.random.default_rng(5)
    h = 1e-6
    for _ in range(20):
        x = ball.center + rng.normal(size=3) * 0 + _random_unit(rng) * rng.uniform(1.4, 3.0)
        a = avoidance_velocity(x[None], np.zeros((1, 3)), [ball], D, k, 1.0)[0]
        grad = np.array([(U(x + h * e) - U(x - h * e)) / (2 * h) for e in np.eye(3)])
        np.testing.assert_allclose(a, -grad, rtol=1e-6, atol=1e-8)


def _random_unit(rng):
    x = rng.normal(size=3)
    return x / np.linalg.norm(x)


def test_path_goal_projection_and_lookahead():
    path = PathGoal([[0, 0, 0], [10, 0, 0], [10, 10, 0]], lookahead=2.0)
    assert path.length == pytest.approx(20.0)
    np.testing.assert_allclose(path.project(np.array([[3.0, 1.0, 0], [11.0, 4.0, 0]])), [3, 14])
    np.testing.assert_allclose(path.point_at(np.array([12.0, 99.0])), [[10, 2, 0], [10, 10, 0]])
    desired = B.path_velocity([[3.0, 1.0, 0]], [[0, 0, 0]], path, speed=2.0)
    np.testing.assert_allclose(desired[0], 2.0 * np.array([2.0, -1.0, 0]) / math.sqrt(5))
    loop = PathGoal([[0, 0, 0], [4, 0, 0], [4, 4, 0]], closed=True, lookahead=1.0)
    np.testing.assert_allclose(loop.point_at(np.array([loop.length + 1.0])), [[1, 0, 0]])


def test_leader_and_migration_urges():
    p = np.array([[0.0, 0, 0], [-3.0, 0, 0], [-1.0, 0, 0]])
    v = np.array([[2.0, 0, 0], [0, 0, 0], [2.0, 0, 0]])
    out = leader_velocity(p, v, LeaderGoal(0, distance=1.0), max_speed=4.0, response_time=1.0)
    np.testing.assert_allclose(out[0], v[0])                       # the leader is not a follower
    np.testing.assert_allclose(out[1], [4.0, 0, 0])                # 2 + (-1 - -3)/1 = 4: clamped
    np.testing.assert_allclose(out[2], [2.0, 0, 0])                # in its slot: match velocity
    dirs = np.array([[0, 0, 1.0], [0, 0, 0], [1, 0, 0]])
    mig = B.migration_velocity(v, MigrationGoal(dirs, speed=3.0), speed=1.0)
    np.testing.assert_allclose(mig, [[0, 0, 3.0], v[1], [3.0, 0, 0]])


def test_external_velocity_is_newtons_law():
    v = np.array([[1.0, 0, 0]])
    out = external_velocity(v, 0.5, gravity=(0, -10, 0), wind=(3, 0, 0), drag=2.0, mass=4.0)
    np.testing.assert_allclose(out, [[1.0 + 0.5 * 2.0 / 4.0 * 2.0, -5.0, 0]])


# --------------------------------------------------------------------------- negotiation

def test_allocation_reference_values():
    np.testing.assert_allclose(allocation_fractions([3.0, 4.0, 5.0], 5.0), [1.0, 0.5, 0.0])
    r = np.array([[[3.0, 0, 0]], [[0, 4.0, 0]], [[0, 0, 9.0]]])
    np.testing.assert_allclose(allocate_acceleration(r, 5.0), [[3.0, 2.0, 0]])
    np.testing.assert_allclose(allocate_acceleration(r, 100.0), [[3.0, 4.0, 9.0]])  # all fits
    np.testing.assert_allclose(allocate_acceleration(r, 2.0), [[2.0, 0, 0]])        # top only
    # averaging cancels opposing urges that allocation resolves in favour of the first
    opposed = np.array([[[4.0, 0, 0]], [[-4.0, 0, 0]]])
    np.testing.assert_allclose(average_urges(opposed, [1.0, 1.0]), 0.0)
    np.testing.assert_allclose(allocate_acceleration(opposed, 4.0), [[4.0, 0, 0]])


def test_allocation_of_tiny_requests_after_tiny_ones_is_exact():
    # a request far smaller than the next one must still count before it: the budget it
    # takes is gone for the second urge, whatever the magnitudes
    f = allocation_fractions([[7.9e-60], [1.0]], 1.7e-241)
    assert 0 < f[0, 0] < 1 and f[1, 0] == 0.0
    f = allocation_fractions([[1e-300], [1e-300], [1.0]], 1.5e-300)
    np.testing.assert_allclose(f[:, 0], [1.0, 0.5, 0.0])
    assert f[2, 0] == 0.0


@given(st.lists(st.floats(0.0, 50.0), min_size=1, max_size=6), st.floats(0.0, 60.0),
       st.integers(-1000, 1000))
@example(magnitudes=[1.0, 7.9e-60, 3.0], budget=1.0, power=-700)
def test_allocation_follows_one_rule_at_every_magnitude(magnitudes, budget, power):
    # scaling requests and budget by a power of two is exact in floating point, so the
    # fractions must not change unless the scaled values leave the normal range
    scale = 2.0 ** power
    m = np.array(magnitudes)
    scaled_m, scaled_b = m * scale, budget * scale
    tiny, huge = np.finfo(float).tiny, np.finfo(float).max / 8
    assume(np.all((m == 0) | ((scaled_m >= tiny) & (scaled_m <= huge))))
    assume(budget == 0 or tiny <= scaled_b <= huge)
    np.testing.assert_allclose(allocation_fractions(scaled_m, scaled_b),
                               allocation_fractions(m, budget), rtol=1e-12, atol=0)


vectors = st.lists(st.floats(-50, 50), min_size=3, max_size=3)


@given(st.lists(st.lists(vectors, min_size=1, max_size=4), min_size=1, max_size=6),
       st.floats(0.0, 60.0))
@example(raw=[[[7.9e-60, 0.0, 0.0]], [[1.0, 0.0, 0.0]]], budget=1.7e-241)  # underflow
def test_allocation_never_exceeds_budget_and_serves_priorities_in_order(raw, budget):
    n = min(len(row) for row in raw)
    requests = np.array([row[:n] for row in raw], dtype=float)       # (u, n, 3)
    a = allocate_acceleration(requests, budget)
    assert np.all(np.linalg.norm(a, axis=1) <= budget * (1 + 1e-12) + 1e-12)
    np.testing.assert_allclose(a, allocation_oracle(requests, budget), atol=1e-9)
    mags = np.linalg.norm(requests, axis=2)
    f = allocation_fractions(mags, budget)
    for b in range(n):
        served = f[mags[:, b] > 0, b]
        assert np.all(np.diff(served) <= 1e-12)                       # never a later one first
        partial = np.flatnonzero((served > 0) & (served < 1))
        assert partial.size <= 1                                      # one urge is cut short
        if partial.size:
            assert np.all(served[partial[0] + 1:] == 0)


def test_clamp_speed_bounds():
    rng = np.random.default_rng(3)
    v = rng.normal(size=(500, 3)) * rng.uniform(0.01, 10, (500, 1))
    speed = np.linalg.norm(clamp_speed(v, 0.5, 2.0), axis=1)
    assert speed.min() >= 0.5 - 1e-12 and speed.max() <= 2.0 + 1e-12
    assert clamp_speed([[0.0, 0, 0]], 1.0, 2.0).tolist() == [[0.0, 0.0, 0.0]]


# --------------------------------------------------------------------------- heading

def test_heading_reference_values():
    q = quat_from_heading([[1.0, 0, 0], [0, 0, 2.0], [0, 0, 0]])
    np.testing.assert_allclose(q[0], [math.sqrt(0.5), 0, math.sqrt(0.5), 0], atol=1e-12)
    np.testing.assert_allclose(q[1], [1, 0, 0, 0], atol=1e-12)           # nose already +z
    np.testing.assert_allclose(q[2], [1, 0, 0, 0], atol=1e-12)           # at rest: identity


@pytest.mark.parametrize("seed", range(5))
def test_heading_points_the_nose_along_velocity_and_banks_into_turns(seed):
    rng = np.random.default_rng(seed)
    v = rng.normal(size=(200, 3))
    a = rng.normal(size=(200, 3)) * 5
    q = quat_from_heading(v, a, bank=1.0, gravity=9.81)
    np.testing.assert_allclose(np.linalg.norm(q, axis=1), 1.0, atol=1e-12)
    rot = Rotation.from_quat(q[:, [1, 2, 3, 0]])                      # scipy is scalar-last
    vhat = v / np.linalg.norm(v, axis=1, keepdims=True)
    np.testing.assert_allclose(rot.apply([0, 0, 1.0]), vhat, atol=1e-10)
    top = rot.apply([0, 1.0, 0])
    right = np.cross(vhat, [0, 1.0, 0])
    right /= np.linalg.norm(right, axis=1, keepdims=True)
    level = np.cross(right, vhat)                                     # unbanked up
    bank = np.arctan2(np.einsum("ni,ni->n", top, right), np.einsum("ni,ni->n", top, level))
    np.testing.assert_allclose(bank, np.arctan2(np.einsum("ni,ni->n", a, right), 9.81),
                               atol=1e-10)


def test_heading_custom_model_axes():
    # a three.js cone points along +y: forward=(0, 1, 0)
    q = quat_from_heading([[1.0, 0, 0]], forward=(0, 1, 0), body_up=(0, 0, 1))
    rot = Rotation.from_quat(q[:, [1, 2, 3, 0]])
    np.testing.assert_allclose(rot.apply([0, 1.0, 0]), [[1, 0, 0]], atol=1e-12)
    with pytest.raises(ValueError, match="orthogonal"):
        quat_from_heading([[1.0, 0, 0]], forward=(0, 1, 0), body_up=(0, 1, 1))


def test_heading_is_continuous_in_velocity():
    # finite differences: a small turn of v gives a small change of orientation
    angles = np.linspace(0, 2 * np.pi, 721)
    v = np.stack([np.cos(angles), 0.3 * np.sin(3 * angles), np.sin(angles)], axis=1)
    q = quat_from_heading(v)
    dots = np.abs(np.einsum("ni,ni->n", q[1:], q[:-1]))               # q and -q are one turn
    assert np.arccos(np.minimum(dots, 1)).max() * 2 < 0.05


# --------------------------------------------------------------------------- metrics

def test_metrics_reference_values():
    assert order_parameter([[1.0, 0, 0], [3.0, 0, 0]]) == pytest.approx(1.0)
    assert order_parameter([[1.0, 0, 0], [0, 1.0, 0]]) == pytest.approx(math.sqrt(0.5))
    grid = np.stack(np.meshgrid(*[np.arange(4.0)] * 3), axis=-1).reshape(-1, 3) * 1.5
    np.testing.assert_allclose(nearest_neighbour_distances(grid), 1.5)
    assert spread([[1.0, 0, 0], [-1.0, 0, 0]]) == pytest.approx(1.0)


# --------------------------------------------------------------------------- flock behaviour

def test_separation_alone_increases_the_minimum_distance():
    rng = np.random.default_rng(0)
    p = rng.uniform(0, 3, (80, 3))
    flock = Flock(p, np.zeros((80, 3)), only("separation", min_speed=0.0, separation_radius=1.0),
                  rng)
    before = nearest_neighbour_distances(flock.positions).min()
    for _ in range(60):
        flock.step(1 / 30)
    after = nearest_neighbour_distances(flock.positions).min()
    assert after > 2 * before and after > 0.5


def test_alignment_alone_drives_order_towards_one():
    rng = np.random.default_rng(1)
    p = rng.uniform(0, 3, (60, 3))
    v = rng.normal(size=(60, 3))
    flock = Flock(p, v, only("alignment", radius=6.0, fov=360.0, min_speed=1.0), rng)
    start = order_parameter(flock.velocities)
    for _ in range(90):
        flock.step(1 / 30)
    assert start < 0.4 and order_parameter(flock.velocities) > 0.99


def test_cohesion_alone_shrinks_the_spread():
    rng = np.random.default_rng(2)
    p = rng.uniform(0, 6, (60, 3))
    flock = Flock(p, np.zeros((60, 3)), only("cohesion", radius=4.0, fov=360.0, min_speed=0.0),
                  rng)
    start = spread(flock.positions)
    for _ in range(90):
        flock.step(1 / 30)
    assert spread(flock.positions) < 0.6 * start


def test_no_boid_enters_an_obstacle_over_a_long_run():
    flock = B.obstacle_course(80, 7)
    obstacles = flock.params.obstacles
    closest = np.inf
    for _ in range(1200):                                # 40 s: the flock crosses the course
        flock.step(1 / 30)
        d = min(ob.signed_distance(flock.positions)[0].min() for ob in obstacles)
        closest = min(closest, d)
    assert closest > 0
    assert closest < 1.5                                 # the fields really were tested
    assert flock.positions[:, 0].mean() > 12             # ...and the flock got past them


def test_averaging_moves_nowhere_where_allocation_follows():
    speed, x = {}, {}
    for combine in ("average", "allocate"):
        flock = B.turnback_scene(combine, rng=0)
        for _ in range(300):
            flock.step(1 / 30)
        speed[combine] = np.linalg.norm(flock.velocities[1:], axis=1).mean()
        x[combine] = flock.positions[1:, 0].mean()
    assert speed["average"] < 0.15                       # the followers hover
    assert speed["allocate"] > 1.0 and x["allocate"] < -3  # they turned back with the leader


def test_step_kinematics_and_clamps():
    flock = random_flock(40, 3, FlockParams(min_speed=1.0, max_speed=2.5, max_accel=3.0,
                                            weights={"wander": 1.0}))
    for _ in range(5):
        p0, v0 = flock.positions.copy(), flock.velocities.copy()
        flock.step(0.05)
        np.testing.assert_allclose(flock.positions - p0, 0.05 * flock.velocities, atol=1e-12)
        np.testing.assert_allclose(flock.accelerations, (flock.velocities - v0) / 0.05,
                                   atol=1e-9)
        speed = np.linalg.norm(flock.velocities, axis=1)
        assert speed.min() >= 1.0 - 1e-9 and speed.max() <= 2.5 + 1e-9
    assert flock.t == pytest.approx(0.25)


def test_steering_respects_the_budget_in_both_combiners():
    for combine in B.COMBINERS:
        flock = B.obstacle_course(60, 4, combine=combine)
        for _ in range(30):
            flock.step(1 / 30)
            assert np.linalg.norm(flock.steering(), axis=1).max() <= 12.0 * (1 + 1e-12)


def test_same_seed_same_run_and_clip_layout():
    runs = []
    for seed in (5, 5, 6):
        flock = B.obstacle_course(30, seed)
        calls = []
        clip = flock.run(40, 1 / 30, record_every=10, progress=lambda k, n: calls.append(k))
        runs.append(clip)
    assert calls == list(range(1, 41))
    np.testing.assert_array_equal(runs[0].position, runs[1].position)
    assert not np.array_equal(runs[0].position, runs[2].position)
    clip = runs[0]
    assert clip.t.shape == (5,) and clip.position.shape == (5, 30, 3)
    assert clip.quaternion.shape == (5, 30, 4) and clip.order.shape == (5,)
    np.testing.assert_allclose(clip.t, np.arange(5) / 3)
    assert np.all(clip.nearest_min <= clip.nearest_mean)


def test_desired_velocities_lists_active_urges_in_priority_order():
    params = FlockParams(priorities=("migration", "avoidance"),
                         migration=MigrationGoal((1, 0, 0)),
                         obstacles=(SphereObstacle((9, 9, 9), 1),),
                         weights={"cohesion": 0.0})
    flock = random_flock(10, 0, params)
    names = list(flock.desired_velocities())
    assert names == ["migration", "avoidance", "separation", "alignment"]


def test_gravity_acts_outside_the_budget():
    params = only("separation", gravity=(0, -9.81, 0), min_speed=0.0, max_speed=100.0)
    flock = Flock([[0.0, 0, 0]], [[0.0, 0, 0]], params, 0)
    for _ in range(10):
        flock.step(0.01)
    np.testing.assert_allclose(flock.velocities, [[0, -9.81 * 0.1, 0]], atol=1e-12)


# --------------------------------------------------------------------------- bad input

@pytest.mark.parametrize("field, value, message", [
    ("radius", 0.0, "`radius` must be a finite positive"),
    ("radius", -1.0, "`radius` must be a finite positive"),
    ("fov", 361.0, r"`fov` must lie in \[0, 360\]"),
    ("fov", -5.0, r"`fov` must lie in \[0, 360\]"),
    ("max_accel", 0.0, "`max_accel`"),
    ("min_speed", 9.0, "`min_speed` must lie in"),
    ("combine", "vote", "`combine` must be one of"),
    ("weights", {"cohesoin": 1.0}, "`weights key` must be one of"),
    ("weights", {"cohesion": -1.0}, "weights\\['cohesion'\\]"),
    ("priorities", ("separation", "separation"), "each urge once"),
    ("max_neighbours", 0, "`max_neighbours`"),
    ("obstacles", ("wall",), "SphereObstacle or PlaneObstacle"),
])
def test_bad_parameters_are_refused_clearly(field, value, message):
    with pytest.raises(ValueError, match=message):
        FlockParams(**{field: value})


def test_bad_state_and_steps_are_refused_clearly():
    p = np.zeros((3, 3))
    with pytest.raises(ValueError, match="`positions` must be finite; got nan at index"):
        Flock(np.array([[0.0, 0, 0], [np.nan, 0, 0]]), np.zeros((2, 3)), FlockParams(), 0)
    with pytest.raises(ValueError, match=r"`velocities` must have shape \(3, 3\)"):
        Flock(p, np.zeros((2, 3)), FlockParams(), 0)
    with pytest.raises(ValueError, match="`rng` must be a numpy Generator"):
        Flock(p, p, FlockParams(), None)
    flock = Flock(p, p, FlockParams(), 0)
    for dt in (0.0, -0.1, np.nan):
        with pytest.raises(ValueError, match="`dt` must be a finite positive"):
            flock.step(dt)
    with pytest.raises(ValueError, match="`leader.index` must be below the flock size 3"):
        flock.params = FlockParams(leader=LeaderGoal(3))
    with pytest.raises(ValueError, match="`fov` must lie"):
        find_neighbours(p, 1.0, p, fov=400)
    with pytest.raises(ValueError, match="`v` is needed"):
        find_neighbours(p, 1.0, fov=90)
    with pytest.raises(ValueError, match="`steps` must be an integer"):
        flock.run(0, 0.1)


def test_resource_guards():
    with pytest.raises(ValueError, match="MAX_PAIRS"):
        find_neighbours(np.random.default_rng(0).uniform(0, 1, (8000, 3)), radius=5.0)
    with pytest.raises(ValueError, match="exceed the limit"):
        Flock(np.zeros((B.MAX_BOIDS + 1, 3)), np.zeros((B.MAX_BOIDS + 1, 3)), FlockParams(), 0)


def test_short_avoidance_field_warns():
    with pytest.warns(UserWarning, match="boids may enter obstacles"):
        FlockParams(max_speed=10.0, max_accel=1.0, obstacles=(SphereObstacle((0, 0, 0), 1),))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        FlockParams(obstacles=(SphereObstacle((0, 0, 0), 1),))          # defaults are safe


def test_params_replace_revalidates():
    params = FlockParams()
    assert dataclasses.replace(params, radius=2.0).radius == 2.0
    with pytest.raises(ValueError, match="`radius`"):
        dataclasses.replace(params, radius=-2.0)
    assert params.priorities[0] == "avoidance" and len(params.priorities) == len(B.URGES)


def test_a_step_longer_than_the_avoidance_field_warns_once():
    flock = B.obstacle_course(10, 0)
    with pytest.warns(UserWarning, match="may jump into an obstacle"):
        flock.step(1.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        flock.step(1.0)
        flock.step(1 / 30)


def test_weights_cannot_be_changed_behind_validation():
    params = FlockParams(weights={"cohesion": 2.0})
    assert params.weights["cohesion"] == 2.0 and params.weights["wander"] == 0.0
    with pytest.raises(TypeError):
        params.weights["cohesion"] = -1.0


def test_the_pair_guard_and_the_brute_baseline_are_looked_up_in_neighbours(monkeypatch):
    from sandbox.flocking import neighbours

    p = np.random.default_rng(0).uniform(0, 4, (200, 3))
    monkeypatch.setattr(neighbours, "MAX_PAIRS", 10)
    with pytest.raises(ValueError, match="sandbox.flocking.neighbours.MAX_PAIRS"):
        neighbours.find_neighbours(p, radius=2.0)
    monkeypatch.undo()
    seen, original = [], neighbours._brute_pairs
    monkeypatch.setattr(neighbours, "_brute_pairs",
                        lambda q, r: (seen.append(r), original(q, r))[1])
    assert neighbours.find_neighbours(p, 1.0, method="brute").count().sum() > 0 and seen == [1.0]
