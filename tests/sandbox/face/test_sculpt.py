"""Tests for sandbox.face._sculpt, the private geometry of the generic face: its smooth ramps
and compact masks (the building blocks of every region and action unit) and the star-shaped
sculpture that the grid is cast onto."""

import numpy as np

from sandbox.face import _sculpt as sc
from sandbox.principles.easing import smoothstep


def test_ramp_is_the_shared_smoothstep_moved_to_a_b():
    x = np.linspace(-1.0, 3.0, 401)
    for a, b in ((0.0, 1.0), (-0.5, 2.0), (0.3, 0.31)):
        np.testing.assert_array_equal(sc.ramp(x, a, b), smoothstep((x - a) / (b - a)))
        assert sc.ramp(a, a, b) == 0.0 and sc.ramp(b, a, b) == 1.0
        assert sc.ramp((a + b) / 2, a, b) == 0.5
    # C1: the slope is 0 at both ends and 1.5 / (b - a) half-way (finite differences)
    a, b, h = 0.2, 1.4, 1e-6
    slope = [(sc.ramp(t + h, a, b) - sc.ramp(t - h, a, b)) / (2 * h) for t in (a, b, (a + b) / 2)]
    np.testing.assert_allclose(slope, [0.0, 0.0, 1.5 / (b - a)], atol=1e-5)


def test_bump_and_plateau_are_exactly_zero_outside_their_support():
    rng = np.random.default_rng(2)
    p = rng.uniform(-2.0, 2.0, (5000, 3))
    c, r = np.array([0.1, -0.2, 0.3]), np.array([0.5, 0.8, 0.4])
    q = np.sum(((p - c) / r) ** 2, axis=1)
    bump, plateau = sc.bump(p, c, r), sc.plateau(p, c, r)
    assert (bump[q >= 1] == 0).all() and (plateau[q >= 1] == 0).all()
    np.testing.assert_allclose(bump[q < 1], (1 - q[q < 1]) ** 2)
    assert (plateau[q <= 0.45] == 1).all() and (plateau >= 0).all() and (plateau <= 1).all()
    assert sc.bump(c, c, r) == 1.0


def test_every_grid_ray_meets_the_skin_once():
    rng = np.random.default_rng(5)
    u, w = rng.uniform(-np.pi, np.pi, 300), rng.uniform(-1.4, 1.4, 300)
    d = np.stack([np.cos(w) * np.sin(u), np.sin(w), np.cos(w) * np.cos(u)], axis=-1)
    r = sc.ray_cast(d)
    np.testing.assert_allclose(sc.head_sdf(r[:, None] * d), 0.0, atol=1e-6)
    # star-shaped from the origin: inside below the hit, outside beyond it
    assert (sc.head_sdf(0.97 * r[:, None] * d) < 0).all()
    assert (sc.head_sdf(1.03 * r[:, None] * d) > 0).all()
