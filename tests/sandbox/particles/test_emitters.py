"""Tests for sandbox.particles.emitters: the laws of the number born (mean, variance, Poisson
goodness of fit), directions uniform over solid angles, shapes, speeds and lifetimes."""

import math

import numpy as np
import pytest
from scipy import stats

from sandbox.particles import (
    BoxEmitter,
    ConeEmitter,
    ParticleSystem,
    PointEmitter,
    SphereEmitter,
)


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


@pytest.mark.parametrize("make, message", [
    (lambda: PointEmitter(position=(np.nan, 0, 0)), "`position` must be finite; got nan"),
    (lambda: PointEmitter(rate=-1.0), "`rate` must be a finite non-negative"),
    (lambda: PointEmitter(lifetime=0.0), "`lifetime` must be a finite positive"),
    (lambda: PointEmitter(start=2.0, stop=1.0), "`stop` must be later"),
    (lambda: ConeEmitter(direction=(0, 0, 0)), "`direction` must be a non-zero"),
    (lambda: SphereEmitter(radius=0.0), "`radius` must be a finite positive"),
    (lambda: PointEmitter(color=((2.0, 0, 0),)), r"`color` must lie in \[0, 1\]"),
    (lambda: BoxEmitter(half_extents=(1.0, 0.0, 0.0)), "at least two positive"),
])
def test_bad_input_is_refused_clearly(make, message):
    with pytest.raises(ValueError, match=message):
        make()


def test_emitters_keep_their_checked_fields_and_copy_with_replace():
    from dataclasses import replace

    cone = ConeEmitter(position=(0, 1, 0), direction=(0, 0, 2.0), half_angle=0.1, rate=5.0,
                       color=[[1, 0, 0], [0, 0, 1]], size=[0.2, 0.1])
    assert cone.direction.tolist() == [0.0, 0.0, 1.0] and cone.position.tolist() == [0, 1, 0]
    assert cone.color.shape == (2, 3) and cone.size.tolist() == [0.2, 0.1]
    faster = replace(cone, rate=10.0)
    assert isinstance(faster, ConeEmitter) and faster.rate == 10.0
    np.testing.assert_array_equal(faster.direction, cone.direction)
    with pytest.raises(ValueError, match="`rate`"):
        replace(cone, rate=-1.0)
    with pytest.raises(TypeError):
        PointEmitter((0, 0, 0))  # keyword arguments only
