"""Shared helpers of the quaternion tests: scipy's scalar-last order, comparisons that count
q and -q as the same rotation, and finite-difference velocities of quaternion curves."""

from __future__ import annotations

import numpy as np


def to_scipy(q):
    """[s, x, y, z] -> scipy's (x, y, z, w)."""
    return np.roll(np.asarray(q, dtype=float), -1, axis=-1)


def from_scipy(x):
    """scipy's (x, y, z, w) -> [s, x, y, z]."""
    return np.roll(np.asarray(x, dtype=float), 1, axis=-1)


def same_rotation_error(a, b):
    """Largest min(|a - b|, |a + b|): q and -q count as equal."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    return float(np.max(np.minimum(np.linalg.norm(a - b, axis=-1), np.linalg.norm(a + b, axis=-1))))


def assert_quat_close(actual, desired, atol=1e-12):
    """Quaternions (..., 4) that are the same rotations up to ``atol`` (q and -q are equal)."""
    error = same_rotation_error(actual, desired)
    assert error <= atol, f"quaternions differ by {error:.3g} (q and -q equal), more than {atol:g}"


def angular_speed(curve, t, h=1e-6):
    """|ω| = 2 |dq/dt| for a unit-quaternion curve, by central differences."""
    return 2 * np.linalg.norm((curve(t + h) - curve(t - h)) / (2 * h), axis=-1)


def one_sided_velocities(curve, t, h=1e-5):
    """Second-order one-sided dq/dt just left and just right of t."""
    left = (3 * curve(t) - 4 * curve(t - h) + curve(t - 2 * h)) / (2 * h)
    right = (-3 * curve(t) + 4 * curve(t + h) - curve(t + 2 * h)) / (2 * h)
    return left, right
