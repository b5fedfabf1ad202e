"""Tests for sandbox.flocking.flock: the parameters, the flock's step and run (its clip), the
metrics, and the step held to the public functions it runs."""

import dataclasses
import math
import warnings

import numpy as np
import pytest

from sandbox.flocking import (
    COMBINERS,
    URGES,
    Flock,
    FlockClip,
    FlockParams,
    LeaderGoal,
    MigrationGoal,
    SphereObstacle,
    nearest_neighbour_distances,
    obstacle_course,
    order_parameter,
    random_flock,
    spread,
)
from sandbox.flocking.flock import MAX_BOIDS

ONLY = {u: 0.0 for u in URGES}

def only(urge, **kw):
    """Parameters with a single urge switched on."""
    return FlockParams(weights={**ONLY, urge: 1.0}, **kw)

def test_metrics_reference_values():
    assert order_parameter([[1.0, 0, 0], [3.0, 0, 0]]) == pytest.approx(1.0)
    assert order_parameter([[1.0, 0, 0], [0, 1.0, 0]]) == pytest.approx(math.sqrt(0.5))
    assert spread([[1.0, 0, 0], [-1.0, 0, 0]]) == pytest.approx(1.0)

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

def test_step_kinematics_and_clamps():
    flock = random_flock(3, 40, FlockParams(min_speed=1.0, max_speed=2.5, max_accel=3.0,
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
    for combine in COMBINERS:
        flock = obstacle_course(4, 60, combine=combine)
        for _ in range(30):
            flock.step(1 / 30)
            assert np.linalg.norm(flock.steering(), axis=1).max() <= 12.0 * (1 + 1e-12)

def test_same_seed_same_run_and_clip_layout():
    runs = []
    for seed in (5, 5, 6):
        flock = obstacle_course(seed, 30)
        calls: list[int] = []
        clip = flock.run(40, 1 / 30, record_every=10, progress=lambda k, n, c=calls: c.append(k))
        runs.append(clip)
    assert calls == list(range(1, 41))
    np.testing.assert_array_equal(runs[0].positions, runs[1].positions)
    assert not np.array_equal(runs[0].positions, runs[2].positions)
    clip = runs[0]
    assert clip.t.shape == (5,) and clip.positions.shape == (5, 30, 3)
    assert clip.quaternions.shape == (5, 30, 4) and clip.order.shape == (5,)
    np.testing.assert_allclose(clip.t, np.arange(5) / 3)
    assert np.all(clip.nearest_min <= clip.nearest_mean)

def test_desired_velocities_lists_active_urges_in_priority_order():
    params = FlockParams(priorities=("migration", "avoidance"),
                         migration=MigrationGoal((1, 0, 0)),
                         obstacles=(SphereObstacle((9, 9, 9), 1),),
                         weights={"cohesion": 0.0})
    flock = random_flock(0, 10, params)
    names = list(flock.desired_velocities())
    assert names == ["migration", "avoidance", "separation", "alignment"]

def test_gravity_acts_outside_the_budget():
    params = only("separation", gravity=(0, -9.81, 0), min_speed=0.0, max_speed=100.0)
    flock = Flock([[0.0, 0, 0]], [[0.0, 0, 0]], params, 0)
    for _ in range(10):
        flock.step(0.01)
    np.testing.assert_allclose(flock.velocities, [[0, -9.81 * 0.1, 0]], atol=1e-12)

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
    with pytest.raises(ValueError, match="`steps` must be an integer"):
        flock.run(0, 0.1)

def test_the_flock_size_is_guarded():
    with pytest.raises(ValueError, match="exceed the limit"):
        Flock(np.zeros((MAX_BOIDS + 1, 3)), np.zeros((MAX_BOIDS + 1, 3)), FlockParams(), 0)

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
    assert params.priorities[0] == "avoidance" and len(params.priorities) == len(URGES)

def test_a_step_longer_than_the_avoidance_field_warns_once():
    flock = obstacle_course(0, 10)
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


def test_the_state_is_read_only_and_shared_with_the_particles_by_name():
    flock = random_flock(0, 8)
    for name in ("positions", "velocities"):
        arr = getattr(flock, name)
        assert arr.shape == (8, 3) and not arr.flags.writeable
    assert flock.step(0.1) is flock and flock.t == pytest.approx(0.1)
    clip = flock.run(4, 0.1, record_every=2)
    np.testing.assert_array_equal(clip.positions[-1], flock.positions)
    np.testing.assert_array_equal(clip.velocities[-1], flock.velocities)
    np.testing.assert_allclose(clip.quaternions[-1], flock.quaternions())


def _clip_fields(m=3, n=4):
    rng = np.random.default_rng(0)
    q = np.zeros((m, n, 4))
    q[..., 0] = 1.0
    return dict(t=np.arange(m) * 0.1, positions=rng.normal(size=(m, n, 3)),
                velocities=rng.normal(size=(m, n, 3)), quaternions=q, order=np.full(m, 0.5),
                nearest_mean=np.ones(m), nearest_min=np.full(m, 0.5))


def test_a_clip_checks_what_it_is_given():
    fields = _clip_fields()
    clip = FlockClip(**fields)
    assert clip.positions is fields["positions"]  # already float64: checked, not copied
    for name, bad, message in [
        ("t", [0.2, 0.1, 0.3], "non-decreasing"),
        ("positions", np.zeros((2, 4, 3)), r"`positions` must have shape \(3, any, 3\)"),
        ("velocities", np.zeros((3, 5, 3)), r"`velocities` must have shape \(3, 4, 3\)"),
        ("quaternions", np.zeros((3, 4, 3)), "`quaternions` must have shape"),
        ("order", np.array([0.5, np.nan, 0.5]), "`order` must be finite"),
        ("nearest_min", -np.ones(3), "`nearest_min` must be non-negative"),
        ("positions", np.zeros((3, 4, 3), complex), "`positions` must hold real numbers"),
    ]:
        with pytest.raises(ValueError, match=message):
            FlockClip(**{**fields, name: bad})
    lone = _clip_fields(n=1)
    lone["nearest_mean"] = lone["nearest_min"] = np.full(3, np.nan)  # one boid: no neighbour
    FlockClip(**lone)
    with pytest.raises(ValueError, match="`nearest_mean` must be finite"):
        FlockClip(**{**fields, "nearest_mean": np.full(3, np.nan)})
