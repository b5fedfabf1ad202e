"""Tests for sandbox.flocking.urges: each urge's desired velocities against closed forms, the
avoidance field against its potential, and external forces by Newton's law."""

import math

import numpy as np

from sandbox.flocking import (
    LeaderGoal,
    MigrationGoal,
    PathGoal,
    PlaneObstacle,
    SphereObstacle,
    alignment_velocity,
    avoidance_velocity,
    cohesion_velocity,
    external_acceleration,
    external_velocity,
    find_neighbours,
    leader_velocity,
    migration_velocity,
    path_velocity,
    separation_velocity,
    wander_velocity,
)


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

def test_path_urge_seeks_the_lookahead_point():
    path = PathGoal([[0, 0, 0], [10, 0, 0], [10, 10, 0]], lookahead=2.0)
    desired = path_velocity([[3.0, 1.0, 0]], [[0, 0, 0]], path, speed=2.0)
    np.testing.assert_allclose(desired[0], 2.0 * np.array([2.0, -1.0, 0]) / math.sqrt(5))
    # arrival: within one lookahead of the end of an open path the speed falls off
    near_end = path_velocity([[10.0, 9.5, 0]], [[0, 0, 0]], path, speed=2.0)
    np.testing.assert_allclose(np.linalg.norm(near_end), 2.0 * 0.5 / 2.0)


def test_leader_and_migration_urges():
    p = np.array([[0.0, 0, 0], [-3.0, 0, 0], [-1.0, 0, 0]])
    v = np.array([[2.0, 0, 0], [0, 0, 0], [2.0, 0, 0]])
    out = leader_velocity(p, v, LeaderGoal(0, distance=1.0), max_speed=4.0, response_time=1.0)
    np.testing.assert_allclose(out[0], v[0])                       # the leader is not a follower
    np.testing.assert_allclose(out[1], [4.0, 0, 0])                # 2 + (-1 - -3)/1 = 4: clamped
    np.testing.assert_allclose(out[2], [2.0, 0, 0])                # in its slot: match velocity
    dirs = np.array([[0, 0, 1.0], [0, 0, 0], [1, 0, 0]])
    mig = migration_velocity(v, MigrationGoal(dirs, speed=3.0), speed=1.0)
    np.testing.assert_allclose(mig, [[0, 0, 3.0], v[1], [3.0, 0, 0]])

def test_external_velocity_is_newtons_law():
    v = np.array([[1.0, 0, 0]])
    out = external_velocity(v, 0.5, gravity=(0, -10, 0), wind=(3, 0, 0), drag=2.0, mass=4.0)
    np.testing.assert_allclose(out, [[1.0 + 0.5 * 2.0 / 4.0 * 2.0, -5.0, 0]])


def test_wander_adds_a_random_unit_nudge_and_follows_its_seed():
    v = np.random.default_rng(0).normal(size=(200, 3))
    a, b = wander_velocity(v, 5, 1.5), wander_velocity(v, 5, 1.5)
    np.testing.assert_array_equal(a, b)
    np.testing.assert_allclose(np.linalg.norm(a - v, axis=1), 1.5)
    assert not np.array_equal(a, wander_velocity(v, 6, 1.5))


def test_external_acceleration_is_gravity_plus_drag_towards_the_wind():
    v = np.array([[1.0, 0, 0], [0, 2.0, 0]])
    out = external_acceleration(v, gravity=(0, -9.81, 0), wind=(3.0, 0, 0), drag=0.5, mass=2.0)
    np.testing.assert_allclose(out, [[0.5, -9.81, 0], [0.75, -9.81 - 0.5, 0]])
