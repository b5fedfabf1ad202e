"""Tests for sandbox.flocking.heading: the nose along the velocity, the bank of a coordinated
turn (against scipy's Rotation), the model's own axes, and continuity in the velocity."""

import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from sandbox.flocking import quat_from_heading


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
