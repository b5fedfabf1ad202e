"""Tests for sandbox.flocking.scenes: what each scene is for (the course is crossed without
entering an obstacle; averaging moves nowhere where allocation follows), its layout, and
``rng`` first."""

import numpy as np
import pytest

from sandbox.flocking import (
    FlockParams,
    SphereObstacle,
    obstacle_course,
    random_flock,
    turnback,
)


def test_no_boid_enters_an_obstacle_over_a_long_run():
    flock = obstacle_course(7, 80)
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
        flock = turnback(0, combine)
        for _ in range(300):
            flock.step(1 / 30)
        speed[combine] = np.linalg.norm(flock.velocities[1:], axis=1).mean()
        x[combine] = flock.positions[1:, 0].mean()
    assert speed["average"] < 0.15                       # the followers hover
    assert speed["allocate"] > 1.0 and x["allocate"] < -3  # they turned back with the leader


def test_a_random_flock_fills_its_cube_and_flies_along_its_heading():
    params = FlockParams(cruise_speed=1.5)
    flock = random_flock(3, 4000, params, center=(1.0, 2.0, 3.0), size=4.0,
                         heading=(0, 0, 2.0), jitter=0.2)
    rel = flock.positions - (1.0, 2.0, 3.0)
    assert np.all(np.abs(rel) <= 2.0)
    np.testing.assert_allclose(rel.mean(axis=0), 0.0, atol=0.1)        # uniform: centred
    np.testing.assert_allclose(rel.std(axis=0), 4.0 / np.sqrt(12), rtol=0.05)
    v = flock.velocities
    np.testing.assert_allclose(v.mean(axis=0), [0, 0, 1.5], atol=0.03)  # speed along ĥ
    np.testing.assert_allclose(v.std(axis=0), 1.5 * 0.2, rtol=0.05)    # jitter, relative
    assert flock.params is params and len(random_flock(3, 5, speed=4.0)) == 5


@pytest.mark.parametrize("make", [
    lambda rng: random_flock(rng, 20),
    lambda rng: obstacle_course(rng, 20),
    lambda rng: turnback(rng, "average", 5),
])
def test_rng_comes_first_and_the_same_seed_gives_the_same_flock(make):
    a, b, c = make(4), make(np.random.default_rng(4)), make(5)
    np.testing.assert_array_equal(a.positions, b.positions)
    assert not np.array_equal(a.positions, c.positions)


def test_the_obstacle_course_takes_overrides_and_keeps_its_obstacles():
    flock = obstacle_course(0, 50, "average", max_accel=6.0, weights={"cohesion": 2.0})
    pr = flock.params
    assert pr.combine == "average" and pr.max_accel == 6.0 and pr.weights["cohesion"] == 2.0
    spheres = [ob for ob in pr.obstacles if isinstance(ob, SphereObstacle)]
    assert len(spheres) == 4 and len(pr.obstacles) == 5
    assert flock.positions[:, 0].max() < min(ob.center[0] - ob.radius for ob in spheres)


def test_the_turnback_leader_flies_ahead_against_its_followers():
    flock = turnback(0, n_followers=7)
    assert len(flock) == 8 and flock.params.leader.index == 0
    direction = flock.params.migration.direction
    np.testing.assert_array_equal(direction[0], [-1, 0, 0])
    np.testing.assert_array_equal(direction[1:], np.tile([1.0, 0, 0], (7, 1)))
    assert flock.positions[0, 0] > flock.positions[1:, 0].max()
    np.testing.assert_array_equal(flock.velocities, np.tile([3.0, 0, 0], (8, 1)))
