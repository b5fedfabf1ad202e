"""Tests for sandbox.particles._kernel: the blocked step against the readable forces.

Every force's part of a = a0 - K v, added into a block, must give the force's own
``acceleration(p, v)``, however the block meets a wind box and in either storage precision;
the fused update must move a constant acceleration along the exact parabola, and the
collision pass must leave no live particle inside a collider.
"""

import numpy as np
import pytest

from sandbox.particles import (
    Attractor,
    Drag,
    Gravity,
    PlaneCollider,
    SphereCollider,
    Wind,
    _kernel,
)

FORCES = [
    Gravity((0.3, -9.81, 0.1)),
    Drag(0.4),
    Wind((3.0, 0.0, -1.0), box_min=(-1, -10, -10), box_max=(1, 10, 10), k=2.0),  # straddles
    Wind((0.0, 1.0, 0.0), k=0.5),  # open: covers every block
    Wind((1.0, 0.0, 0.0), box_min=(50, 50, 50), box_max=(60, 60, 60)),  # misses every block
    Attractor((0.5, 2.0, 0.0), strength=4.0, softening=0.3),
]


def _block(p, v, forces, dtype=np.float64):
    P = np.ascontiguousarray(p.T, dtype)
    blk = _kernel.Block(p.shape[0], np.dtype(dtype))
    for f in forces:
        _kernel.accumulate(f, P, blk)
    return blk, P


@pytest.mark.parametrize("force", FORCES, ids=lambda f: type(f).__name__)
def test_each_force_in_a_block_is_its_readable_acceleration(force):
    rng = np.random.default_rng(0)
    p, v = rng.uniform(-3, 3, (300, 3)), rng.normal(size=(300, 3))
    blk, _ = _block(p, v, [force])
    np.testing.assert_allclose(blk.acceleration(v.T).T, force.acceleration(p, v),
                               rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("dtype, tol", [(np.float64, 1e-12), (np.float32, 2e-5)])
def test_a_mix_of_forces_adds_up_in_either_precision(dtype, tol):
    rng = np.random.default_rng(1)
    p, v = rng.uniform(-3, 3, (257, 3)), rng.normal(size=(257, 3))
    blk, _ = _block(p, v, FORCES, dtype)
    expected = sum(f.acceleration(p, v) for f in FORCES)
    np.testing.assert_allclose(blk.acceleration(v.T.astype(dtype)).T, expected, rtol=tol,
                               atol=tol * np.abs(expected).max())


def test_the_fused_update_is_the_exact_parabola_and_damping_with_live_masks():
    rng = np.random.default_rng(2)
    p, v = rng.normal(size=(64, 3)), rng.normal(size=(64, 3))
    alive = rng.random(64) < 0.7
    v[~alive] = 0.0  # a dead slot is at rest
    forces = [Gravity(), Drag(0.25), Wind((1.0, 0, 0), box_min=(0, -9, -9), box_max=(9, 9, 9))]
    blk, P = _block(p, v, forces)
    a = sum(f.acceleration(p, v) for f in forces)
    V = np.ascontiguousarray(v.T)
    dt = 0.05
    _kernel.integrate(P, V, blk, dt, alive)
    a[~alive] = 0.0  # masked: dead slots stay where they died
    np.testing.assert_allclose(P.T, p + v * dt + 0.5 * a * dt * dt, atol=1e-14)
    np.testing.assert_allclose(V.T, v + a * dt, atol=1e-14)


@pytest.mark.parametrize("collider", [
    PlaneCollider((0, 0, 0), (0, 1, 0), restitution=0.5, friction=0.3),
    PlaneCollider((0, 0.2, 0), (0.3, 1.0, -0.2), restitution=0.8),
    SphereCollider((0.0, 0.5, 0.0), 0.8, restitution=0.6),
    SphereCollider((0.0, 0.5, 0.0), 0.8, restitution=0.6, continuous=True),
], ids=["ground", "slanted", "ball", "continuous ball"])
def test_collisions_leave_no_live_particle_inside_and_touch_no_other(collider):
    rng = np.random.default_rng(3)
    before = rng.uniform(-1.5, 1.5, (400, 3))
    before = before[collider.signed_distance(before) > 0]  # all outside at the start
    v = rng.normal(size=before.shape) * 3
    after = before + 0.1 * v
    P, V = np.ascontiguousarray(after.T), np.ascontiguousarray(v.T)
    blk = _kernel.Block(P.shape[1], np.dtype(float))
    blk.start(P.shape[1])
    blk.prev = np.ascontiguousarray(before.T)
    hit_before = collider.signed_distance(after) < 0
    hits = _kernel.collide(collider, P, V, blk.prev, None, blk)
    assert hits >= hit_before.sum() > 0
    assert collider.signed_distance(P.T).min() >= -1e-12
    if not getattr(collider, "continuous", False):  # only the particles found inside move
        assert hits == hit_before.sum()
        np.testing.assert_array_equal(P.T[~hit_before], after[~hit_before])
        np.testing.assert_array_equal(V.T[~hit_before], v[~hit_before])
