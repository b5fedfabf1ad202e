"""Tests for sandbox.flocking._kernel: a flock's step is the public math.

The kernel is what a step runs, unchecked and with the fast row norms; the public functions
of allocation, urges, neighbours and environment check their arguments and take norms that
serve any magnitude. Within the flock's range the two must agree, and one step of a flock
must equal the public functions composed by hand (a slow, obvious version of the step).
"""

import numpy as np
import pytest

from sandbox.flocking import (
    Flock,
    FlockParams,
    LeaderGoal,
    MigrationGoal,
    PathGoal,
    PlaneObstacle,
    SphereObstacle,
    _kernel,
    alignment_velocity,
    allocate_acceleration,
    average_urges,
    avoidance_velocity,
    clamp_norm,
    clamp_speed,
    cohesion_velocity,
    external_acceleration,
    find_neighbours,
    leader_velocity,
    migration_velocity,
    path_velocity,
    separation_velocity,
    wander_velocity,
)


@pytest.mark.parametrize("seed", range(4))
def test_the_fast_norms_agree_with_the_public_ones_in_the_flocks_range(seed):
    rng = np.random.default_rng(seed)
    scale = 10.0 ** rng.uniform(-90, 90, (5, 40, 1))  # magnitudes within 1e100
    r = rng.normal(size=(5, 40, 3)) * scale
    budget = float(np.median(np.linalg.norm(r, axis=2)))
    np.testing.assert_allclose(_kernel.allocate_acceleration(r, budget),
                               allocate_acceleration(r, budget), rtol=1e-13, atol=0)
    np.testing.assert_allclose(_kernel.clamp_norm(r[0], budget), clamp_norm(r[0], budget),
                               rtol=1e-13, atol=0)
    np.testing.assert_allclose(_kernel.clamp_speed(r[1], 1e-3, 1e3), clamp_speed(r[1], 1e-3, 1e3),
                               rtol=1e-13, atol=0)
    w = rng.uniform(0, 2, 5)
    np.testing.assert_array_equal(_kernel.average_urges(r, w), average_urges(r, w))


def _params(combine):
    path = PathGoal([[0, 0, 0], [6, 0, 0], [6, 6, 2]], lookahead=1.5)
    return FlockParams(
        radius=2.0, fov=240.0, separation_radius=0.8, max_neighbours=6, combine=combine,
        obstacles=(SphereObstacle((2.0, 1.0, 0.0), 1.0), PlaneObstacle((0, -2, 0), (0, 1, 0))),
        path=path, leader=LeaderGoal(0, 1.0), migration=MigrationGoal((0, 0, 1.0)),
        weights={"wander": 0.4, "path": 0.7}, gravity=(0, -1.0, 0), wind=(0.5, 0, 0), drag=0.2,
        mass=2.0, max_speed=3.0, cruise_speed=2.0, max_accel=8.0,
    )


def _step_by_hand(p, v, pr, rng, dt):
    """One step from the public functions: urges, negotiation, external forces, clamp, move."""
    nb = find_neighbours(p, pr.radius, v, pr.fov, pr.max_neighbours)
    make = {
        "avoidance": lambda: avoidance_velocity(p, v, pr.obstacles, pr.avoid_distance,
                                                pr.avoid_strength, pr.response_time),
        "separation": lambda: separation_velocity(p, v, nb, pr.separation_radius, pr.cruise_speed),
        "alignment": lambda: alignment_velocity(v, nb),
        "leader": lambda: leader_velocity(p, v, pr.leader, pr.max_speed, pr.response_time),
        "path": lambda: path_velocity(p, v, pr.path, pr.cruise_speed),
        "cohesion": lambda: cohesion_velocity(p, v, nb, pr.radius, pr.cruise_speed),
        "migration": lambda: migration_velocity(v, pr.migration, pr.cruise_speed),
        "wander": lambda: wander_velocity(v, rng, pr.cruise_speed),
    }
    names = [u for u in pr.priorities if pr.weights[u] > 0]
    w = np.array([pr.weights[u] for u in names])
    requests = np.stack([(make[u]() - v) / pr.response_time for u in names])
    if pr.combine == "allocate":
        steer = allocate_acceleration(requests * w[:, None, None], pr.max_accel)
    else:
        steer = clamp_norm(average_urges(requests, w), pr.max_accel)
    a = steer + external_acceleration(v, pr.gravity, pr.wind, pr.drag, pr.mass)
    v_new = clamp_speed(v + a * dt, pr.min_speed, pr.max_speed)
    return p + v_new * dt, v_new


@pytest.mark.parametrize("combine", ["allocate", "average"])
@pytest.mark.parametrize("seed", range(3))
def test_a_flock_step_is_the_public_functions_composed(combine, seed):
    rng = np.random.default_rng(seed)
    p, v = rng.uniform(-3, 3, (60, 3)), rng.normal(size=(60, 3))
    pr = _params(combine)
    flock = Flock(p, v, pr, np.random.default_rng(100 + seed))
    by_hand = np.random.default_rng(100 + seed)  # the same draws for wander
    for _ in range(5):
        p, v = _step_by_hand(p, v, pr, by_hand, 0.05)
        flock.step(0.05)
        np.testing.assert_allclose(flock.positions, p, rtol=0, atol=1e-12)
        np.testing.assert_allclose(flock.velocities, v, rtol=0, atol=1e-12)
