"""Tests for widgets.base.convert: the one place quaternion order changes (core [s,x,y,z] -> three.js (x,y,z,w))."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from widgets.base.convert import (
    float32_array,
    quat_from_threejs_quat,
    threejs_quat_from_quat,
    threejs_quat_tuple,
    vector_tuple,
)

ATOL = 1e-12  # pure reordering: exact up to float round-off


# (a) reference values
def test_identity_moves_scalar_to_the_end():
    np.testing.assert_array_equal(threejs_quat_from_quat([1.0, 0.0, 0.0, 0.0]), [0, 0, 0, 1])
    np.testing.assert_array_equal(quat_from_threejs_quat([0.0, 0.0, 0.0, 1.0]), [1, 0, 0, 0])


def test_components_keep_their_meaning():
    np.testing.assert_array_equal(threejs_quat_from_quat([4.0, 1.0, 2.0, 3.0]), [1, 2, 3, 4])
    np.testing.assert_array_equal(quat_from_threejs_quat([1.0, 2.0, 3.0, 4.0]), [4, 1, 2, 3])


def test_quarter_turn_about_z_maps_x_to_y_in_threejs_order():
    # +90 deg about z, scalar first: [cos 45, 0, 0, sin 45]; three.js/scipy read (x, y, z, w).
    half = np.pi / 4
    q = np.array([np.cos(half), 0.0, 0.0, np.sin(half)])
    rotated = Rotation.from_quat(threejs_quat_from_quat(q)).apply([1.0, 0.0, 0.0])
    np.testing.assert_allclose(rotated, [0.0, 1.0, 0.0], atol=1e-12)


# (b) seeded property loops, cross-checked with scipy (scalar-last as_quat)
def test_matches_scipy_scalar_last_order_on_random_rotations():
    rng = np.random.default_rng(20240517)
    rotations = Rotation.random(200, random_state=rng)
    Q = rotations.as_quat(scalar_first=True)
    np.testing.assert_allclose(threejs_quat_from_quat(Q), rotations.as_quat(), atol=ATOL)
    np.testing.assert_allclose(quat_from_threejs_quat(rotations.as_quat()), Q, atol=ATOL)


def test_round_trip_and_batch_shapes():
    rng = np.random.default_rng(7)
    for shape in [(4,), (5, 4), (2, 3, 4)]:
        Q = rng.normal(size=shape)
        out = threejs_quat_from_quat(Q)
        assert out.shape == shape
        np.testing.assert_array_equal(quat_from_threejs_quat(out), Q)


def test_input_is_not_mutated_and_output_is_new():
    Q = np.array([[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0]])
    keep = Q.copy()
    out = threejs_quat_from_quat(Q)
    np.testing.assert_array_equal(Q, keep)
    assert not np.shares_memory(out, Q)


def test_sign_is_kept_not_canonicalised():
    # q and -q are the same rotation; the conversion must not pick one silently.
    np.testing.assert_array_equal(threejs_quat_from_quat([-1.0, 0.0, 0.0, 0.0]), [0, 0, 0, -1])


def test_single_quaternion_tuple_for_a_trait():
    out = threejs_quat_tuple([1, 0, 0, 0])
    assert out == (0.0, 0.0, 0.0, 1.0)
    assert all(type(v) is float for v in out)


@pytest.mark.parametrize("func", [threejs_quat_from_quat, quat_from_threejs_quat])
def test_errors_name_the_problem(func):
    with pytest.raises(ValueError, match=r"shape \(\.\.\., 4\); got shape \(3,\)"):
        func([1.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="must be finite; got nan at index 2"):
        func([1.0, 0.0, np.nan, 0.0])
    with pytest.raises(ValueError, match="must be numeric"):
        func(["a", "b", "c", "d"])


def test_tuple_of_many_quaternions_is_refused():
    with pytest.raises(ValueError, match="1 dimension"):
        threejs_quat_tuple([[1, 0, 0, 0]])


def test_vector_tuple():
    assert vector_tuple("position", np.array([0, 1, 2])) == (0.0, 1.0, 2.0)
    with pytest.raises(ValueError, match=r"`position` must have shape \(\.\.\., 3\); got shape \(2,\)"):
        vector_tuple("position", [0, 1])
    with pytest.raises(ValueError, match="`position` must be finite; got inf at index 1"):
        vector_tuple("position", [0, np.inf, 0])


def test_float32_array():
    src = np.linspace(0.0, 1.0, 5)
    out = float32_array("times", src)
    assert out.dtype == np.float32 and out.flags.c_contiguous
    np.testing.assert_array_equal(out, src.astype(np.float32))
    assert src.dtype == np.float64  # input untouched
    strided = np.arange(12.0).reshape(3, 4)[:, ::2]
    assert float32_array("values", strided).flags.c_contiguous
    with pytest.raises(ValueError, match="fit in 32-bit floats"):
        float32_array("values", [0.0, 1e39])
    with pytest.raises(ValueError, match=r"`values` must have shape \(\.\.\., 3\)"):
        float32_array("values", np.zeros((4, 2)), last_axis=3)
