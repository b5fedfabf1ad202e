"""Tests for sandbox.rotations._fast, the blocked kernels behind quat_slerp and matrix_from_quat:
on every batch they accept they give the numbers of the readable functions (which the other
test files check against scipy and the literature), at block boundaries, with awkward rows,
for every broadcast shape; on anything unusual they decline (None) and the readable path
raises its message.

The readable path of a public function is reached on any batch by raising ``_fast.FEW``, the
batch size from which the kernels take over.
"""

import math

import numpy as np
import pytest
from quaternions import to_scipy
from scipy.spatial.transform import Rotation

from sandbox.rotations import _fast
from sandbox.rotations import matrix_from_quat, quat_slerp, random_quat
from sandbox.vectors import row_blocks

TOL = 1e-12


@pytest.fixture
def readable(monkeypatch):
    """Call a public function on its readable path, whatever the batch size."""
    def call(fn, *args, **kwargs):
        with monkeypatch.context() as m:
            m.setattr(_fast, "FEW", 2**62)
            return fn(*args, **kwargs)
    return call


def block_rows(row_bytes):
    return next(row_blocks(10**9, row_bytes, _fast.BUDGET)).stop


def oracle_slerp_4d(a, b, t):
    """Shoemake's formula on the 4D vectors as written, without a shortest-path flip."""
    theta = math.acos(max(-1.0, min(1.0, float(np.dot(a, b)))))
    return (math.sin((1 - t) * theta) * np.asarray(a) + math.sin(t * theta) * np.asarray(b)) \
        / math.sin(theta)


def awkward_pairs(n, rng, shortest, rescale):
    """n unit pairs with the kernel's special rows; with ``rescale``, non-unit norms too.

    Rows 0-9: q1 = q0 (θ = 0, the limit branch); rows 10-19: q1 = -q0 (flipped by
    ``shortest``, replaced otherwise); row 20: q0 . q1 = -0.0 exactly (no flip: it is not
    negative). ``rescale`` varies the norms from row n // 2 on, so that blocks of unit
    input (which skip the normalisation) and of non-unit input both occur.
    """
    q0, q1 = random_quat(rng, n), random_quat(rng, n)
    q1[:10] = q0[:10]
    q1[10:20] = -q0[10:20] if shortest else random_quat(rng, 10)
    q0[20], q1[20] = [1.0, 0.0, 0.0, 0.0], [-0.0, -1.0, -0.0, -0.0]
    if rescale:
        q0[n // 2:] *= rng.uniform(0.01, 100.0, (n - n // 2, 1))
        q1[n // 2:] *= rng.uniform(0.01, 100.0, (n - n // 2, 1))
    return q0, q1


# -- slerp ------------------------------------------------------------------------------------
def test_slerp_kernel_matches_the_readable_slerp_on_large_batches(readable):
    rng = np.random.default_rng(42)
    q0, q1 = rng.normal(size=(20_000, 4)), rng.normal(size=(20_000, 4))
    t = rng.uniform(-0.5, 1.5, 20_000)
    fast = _fast.slerp(q0, q1, t, True)
    assert fast is not None
    np.testing.assert_allclose(fast, readable(quat_slerp, q0, q1, t), rtol=TOL, atol=TOL)
    np.testing.assert_array_equal(quat_slerp(q0, q1, t), fast)  # the public function uses it


@pytest.mark.parametrize("rescale", [False, True])
@pytest.mark.parametrize("shortest", [True, False])
@pytest.mark.parametrize("offset", [0, -1, 1, 8195])  # around one and several blocks
def test_slerp_kernel_at_block_boundaries_matches_readable_slerp_and_oracle(
        readable, offset, shortest, rescale):
    n = block_rows(_fast.SLERP_ROW_BYTES) + offset
    rng = np.random.default_rng(n + shortest)
    q0, q1 = awkward_pairs(n, rng, shortest, rescale)
    t = rng.uniform(-0.5, 1.5, n)  # outside [0, 1] the arc continues
    whole = _fast.slerp(q0, q1, t, shortest)
    assert whole.shape == (n, 4)
    np.testing.assert_allclose(whole, readable(quat_slerp, q0, q1, t, shortest=shortest),
                               rtol=TOL, atol=TOL)
    for i in [*range(10), 10, 15, 20, n // 2 - 1, n // 2, n - 1]:  # the slow oracle
        a, b = q0[i] / np.linalg.norm(q0[i]), q1[i] / np.linalg.norm(q1[i])
        if shortest and np.dot(a, b) < 0:
            b = -b
        want = a * (1 - t[i]) + b * t[i] if np.allclose(a, b) else oracle_slerp_4d(a, b, t[i])
        np.testing.assert_allclose(whole[i], want, atol=TOL)
    half = t[20] * np.pi / 2  # -0.0 is not negative: q1 is kept as given, not flipped
    np.testing.assert_allclose(whole[20], [np.cos(half), -np.sin(half), 0, 0], atol=TOL)


def test_slerp_kernel_keeps_every_broadcast_shape(readable):
    rng = np.random.default_rng(7)
    few = _fast.FEW
    many = random_quat(rng, 2 * few)
    grid = random_quat(rng, (20, 1)) * 3.0
    cases = [
        (many[0], many, 0.3),                                   # one q0 against many q1
        (many, many[::-1], rng.uniform(0, 1, (3, 1, 1))[..., 0]),  # t adds a leading axis
        (grid, random_quat(rng, (1, 30)), rng.uniform(0, 1, (20, 30))),
        (many.reshape(2, few, 4), many[0], rng.uniform(0, 1, few)),
        (many, random_quat(rng, (2 * few, 2)).reshape(-1, 8)[:, 4:], 0.5),  # non-contiguous
    ]
    for q0, q1, t in cases:
        want = readable(quat_slerp, q0, q1, t)
        got = _fast.slerp(q0, q1, t, True)
        assert got is not None and got.shape == want.shape
        np.testing.assert_allclose(got, want, rtol=TOL, atol=TOL)


def test_slerp_kernel_declines_what_the_readable_path_must_explain():
    rng = np.random.default_rng(8)
    q0, q1, t = random_quat(rng, 2000), random_quat(rng, 2000), rng.uniform(0, 1, 2000)
    nan = q0.copy()
    nan[1500, 2] = np.nan
    huge = q0 * 1e80
    assert _fast.slerp(q0, q1, t, True) is not None
    for args in [
        (nan, q1, t, True),            # NaN: the readable path names it
        (q0 * 0.0, q1, t, True),       # zero quaternions
        (huge, q1, t, True),           # squared norms that would overflow the products
        (q0, -q0, t, False),           # q1 = -q0 without the shortest path
        (q0, q1, t * 1e301, True),     # blends so far out that t θ may overflow
        (q0, q1, t, "yes"),            # a flag that is not a bool
        (q0[:10], q1[:10], t[:10], True),  # a few quaternions: less overhead the readable way
        (q0.astype(complex), q1, t, True),
        (q0, q1[:7], t, True),         # shapes that do not broadcast
    ]:
        assert _fast.slerp(*args) is None
    with pytest.raises(ValueError, match=r"`q0` must be finite"):
        quat_slerp(nan, q1, t)
    with pytest.raises(ValueError, match="`q1` must not be the exact opposite"):
        quat_slerp(q0, -q0, t, shortest=False)
    np.testing.assert_allclose(quat_slerp(huge, q1, t), quat_slerp(q0, q1, t), atol=TOL)


# -- matrix_from_quat -------------------------------------------------------------------------
def test_matrix_kernel_matches_the_readable_matrix_on_large_batches(readable):
    rng = np.random.default_rng(43)
    Q = rng.normal(size=(20_000, 4))
    fast = _fast.matrix_from_quat(Q)
    assert fast is not None
    np.testing.assert_allclose(fast, readable(matrix_from_quat, Q), rtol=TOL, atol=TOL)
    np.testing.assert_array_equal(matrix_from_quat(Q), fast)
    Q[15_000, 1] = np.inf
    assert _fast.matrix_from_quat(Q) is None
    with pytest.raises(ValueError, match=r"`q`"):
        matrix_from_quat(Q)


@pytest.mark.parametrize("offset", [0, -1, 1, 8195])  # around one and several blocks
def test_matrix_kernel_at_block_boundaries_matches_scipy(offset):
    n = block_rows(_fast.MATRIX_ROW_BYTES) + offset
    rng = np.random.default_rng(n)
    Q = random_quat(rng, n)
    Q[n // 2:] *= rng.uniform(0.01, 100.0, (n - n // 2, 1))  # unit and non-unit blocks
    got = _fast.matrix_from_quat(Q)
    assert got.shape == (n, 3, 3)
    np.testing.assert_allclose(got, Rotation.from_quat(to_scipy(Q)).as_matrix(), atol=TOL)


def test_matrix_kernel_keeps_batch_shapes():
    rng = np.random.default_rng(44)
    few = _fast.FEW
    grid = random_quat(rng, (3, few, 2)) * 2.0
    got = _fast.matrix_from_quat(grid)
    assert got.shape == (3, few, 2, 3, 3)
    want = Rotation.from_quat(to_scipy(grid.reshape(-1, 4))).as_matrix().reshape(got.shape)
    np.testing.assert_allclose(got, want, atol=TOL)
    strided = random_quat(rng, (2 * few, 2)).reshape(-1, 8)[::2, 4:]  # non-contiguous
    np.testing.assert_allclose(_fast.matrix_from_quat(strided),
                               Rotation.from_quat(to_scipy(strided)).as_matrix(), atol=TOL)
    assert _fast.matrix_from_quat(strided[0]) is None  # n = 1: the readable path
    assert matrix_from_quat(strided[0]).shape == (3, 3)
    assert _fast.matrix_from_quat(np.zeros((2000, 4))) is None  # zero quaternions: explained
    assert _fast.matrix_from_quat([["a"] * 4] * 300) is None


def test_blocks_bound_the_temporaries():
    for row_bytes in (_fast.SLERP_ROW_BYTES, _fast.MATRIX_ROW_BYTES):
        assert block_rows(row_bytes) * row_bytes <= _fast.BUDGET
        assert block_rows(row_bytes) > 1000  # enough rows to spread numpy's cost per call
