"""Tests for sandbox.principles.squash_and_stretch: volume kept, stretch along the velocity,
squash along the normal, the shortest-arc frame, against scipy's Rotation."""

import numpy as np
import pytest
from hypothesis import example, given
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from sandbox.principles import deformation_matrix, quat_aligning_y, squash_stretch

Y = np.array([0.0, 1.0, 0.0])


def test_volume_is_kept_to_1e_12():
    rng = np.random.default_rng(20)
    v = rng.normal(scale=rng.uniform(0, 30, (5000, 1)), size=(5000, 3))
    contact = rng.random(5000) < 0.3
    for kw in ({}, {"gain": 2.0, "max_stretch": 5.0}, {"rigid": True}):
        scales, _ = squash_stretch(v, contact, **kw)
        np.testing.assert_allclose(scales.prod(axis=-1), 1.0, rtol=0, atol=1e-12)
        M = deformation_matrix(*squash_stretch(v, contact, **kw))
        np.testing.assert_allclose(np.linalg.det(M), 1.0, atol=1e-12)


def test_stretch_factor_closed_form_and_growth_with_speed():
    speeds = np.linspace(0, 40, 81)
    v = speeds[:, None] * np.array([0.6, -0.8, 0.0])
    scales, _ = squash_stretch(v, gain=0.2, max_stretch=3.0)
    expected = 1 + 2.0 * np.tanh(0.2 * speeds / 2.0)
    np.testing.assert_allclose(scales[:, 1], expected, rtol=1e-14)
    np.testing.assert_allclose(scales[:, 0], scales[:, 2])
    assert np.all(np.diff(scales[:, 1]) > 0) and scales[0, 1] == 1.0 and scales[-1, 1] < 3.0
    # low speed: slope ``gain``
    assert (squash_stretch([0, 1e-6, 0], gain=0.2)[0][1] - 1) / 1e-6 == pytest.approx(0.2, rel=1e-6)


def test_stretch_is_along_the_velocity_and_squash_along_the_normal():
    v = np.array([[3.0, -4.0, 0.0], [1.0, 2.0, 2.0]])
    scales, Q = squash_stretch(v, [False, True])
    M = deformation_matrix(scales, Q)
    unit = v[0] / 5.0
    np.testing.assert_allclose(M[0] @ unit, scales[0, 1] * unit, atol=1e-14)  # eigenvector
    assert scales[0, 1] > 1
    np.testing.assert_allclose(M[1] @ Y, scales[1, 1] * Y, atol=1e-14)  # squash along ground normal
    assert scales[1, 1] < 1
    # the squash on contact is the reciprocal of the stretch at the same speed
    flight, _ = squash_stretch(v[1])
    assert scales[1, 1] == pytest.approx(1 / flight[1], rel=1e-15)
    np.testing.assert_allclose(M, np.swapaxes(M, -1, -2), atol=1e-15)


def test_rigid_switch_and_rest():
    scales, Q = squash_stretch([[5.0, 0, 0], [0, 0, 0]], rigid=True)
    np.testing.assert_array_equal(scales, 1.0)
    np.testing.assert_allclose(Rotation.from_quat(Q[0], scalar_first=True).apply(Y), [1, 0, 0], atol=1e-15)
    scales, Q = squash_stretch([0.0, 0.0, 0.0])
    np.testing.assert_array_equal(scales, 1.0)
    np.testing.assert_allclose(Q, [1, 0, 0, 0], atol=1e-15)
    np.testing.assert_array_equal(squash_stretch([9.0, 9, 9], max_stretch=1.0)[0], 1.0)
    assert squash_stretch(np.zeros((4, 2, 3)))[0].shape == (4, 2, 3)


@given(st.lists(st.floats(-10, 10), min_size=3, max_size=3).filter(lambda a: np.linalg.norm(a) > 1e-6))
@example(direction=[0.0, -2.0, 1.1125369292536007e-308])  # near -y, a subnormal side component
def test_quaternion_maps_local_y_onto_the_direction(direction):
    d = np.array(direction)
    q = quat_aligning_y(d)
    assert np.linalg.norm(q) == pytest.approx(1.0, abs=1e-14)
    np.testing.assert_allclose(Rotation.from_quat(q, scalar_first=True).apply(Y), d / np.linalg.norm(d), atol=1e-12)
    assert q[2] == 0.0  # shortest arc: no twist about y


def test_quaternion_reference_values():
    s = np.sqrt(0.5)
    np.testing.assert_allclose(quat_aligning_y([1, 0, 0]), [s, 0, 0, -s], atol=1e-15)  # -90 deg about z
    np.testing.assert_allclose(quat_aligning_y([0, 0, 2]), [s, s, 0, 0], atol=1e-15)  # +90 deg about x
    np.testing.assert_allclose(quat_aligning_y([0, 3, 0]), [1, 0, 0, 0], atol=1e-15)
    np.testing.assert_allclose(quat_aligning_y([0, -1, 0]), [0, 1, 0, 0], atol=1e-15)
    np.testing.assert_allclose(Rotation.from_quat(quat_aligning_y([1e-9, -1, 0]), scalar_first=True).apply(Y),
                               [1e-9, -1, 0], atol=1e-12)


def test_deformation_matrix_is_r_diag_r_transpose_in_scipys_convention():
    rng = np.random.default_rng(21)
    Q = Rotation.random(50, random_state=21).as_quat(scalar_first=True)
    scales = rng.uniform(0.2, 3.0, (50, 3))
    R = Rotation.from_quat(Q, scalar_first=True).as_matrix()
    expected = R @ (scales[:, :, None] * np.swapaxes(R, -1, -2))
    np.testing.assert_allclose(deformation_matrix(scales, Q), expected, atol=1e-14)


def test_squash_stretch_errors():
    with pytest.raises(ValueError, match=r"`v` must have shape \(\.\.\., 3\)"):
        squash_stretch([1.0, 2.0])
    with pytest.raises(ValueError, match="`gain` must be a finite non-negative number"):
        squash_stretch([1.0, 2.0, 3.0], gain=-1)
    with pytest.raises(ValueError, match=r"`max_stretch` must lie in \[1, inf\]; got 0.5"):
        squash_stretch([1.0, 2.0, 3.0], max_stretch=0.5)
    with pytest.raises(ValueError, match="`normal` must be non-zero"):
        squash_stretch([1.0, 2.0, 3.0], normal=[0, 0, 0])
    with pytest.raises(ValueError, match="`direction` must be non-zero"):
        quat_aligning_y([[1.0, 0, 0], [0, 0, 0]])
    with pytest.raises(ValueError, match="`v` must be finite"):
        squash_stretch([1.0, np.inf, 3.0])
