"""The blocked kernels behind :func:`sandbox.rotations.quat_slerp` and
:func:`sandbox.rotations.matrix_from_quat` for large batches.

The public functions are written as the formulas of the chapter (read them first); this
module computes the same numbers faster on many quaternions, and is tested against them
(tests/sandbox/rotations/test_fast.py). numpy is slow on short last axes, so each block of
rows (sized by :func:`sandbox.vectors.row_blocks` so that its temporaries stay in cache) is
transposed to shape (4, block) and every step is an operation on a contiguous row of
``block`` numbers, written into buffers allocated once.

Validation costs no extra pass: a NaN or an infinity in a quaternion makes its squared norm
NaN or infinite, so the min and max of the squared norms of each block catch it together
with zero quaternions. Each kernel returns None for anything unusual (bad input, a few
quaternions, norms whose squares would overflow, q1 = -q0 without the shortest path); the
public function then takes its readable, checked path, which raises the message or handles
the edge case.

Conventions: quaternions scalar first [s, x, y, z]; rows are flattened batches.

Taught in: chapters/04_rotations.ipynb (the readable functions; this is their engine)
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from ..vectors import BLOCK_BYTES, row_blocks
from .quaternion import ZERO_NORM

__all__ = [
    "BUDGET",
    "FAR_BLEND",
    "FEW",
    "HUGE_NORM2",
    "MATRIX_ROW_BYTES",
    "SLERP_ROW_BYTES",
    "UNIT_TOL",
    "matrix_from_quat",
    "slerp",
]

FEW = 256
"""Batches of fewer quaternions than this take the readable path (less overhead per call)."""
HUGE_NORM2 = 1e150
"""Squared norms above this take the readable path (products of them would overflow)."""
UNIT_TOL = 2.0**-48
"""Squared norms this close to 1 count as unit in :func:`slerp` (normalising would change no
component by more than about 2e-15)."""
FAR_BLEND = 1e300
"""Blend parameters beyond this take the readable path (t θ may overflow there)."""
BUDGET = 6 * BLOCK_BYTES
"""Bytes of temporaries per block (1.5 MiB, about a core's second-level cache). Each block
costs these kernels some forty numpy calls, so a block must hold thousands of rows for that
overhead to vanish; the shared default (:data:`sandbox.vectors.BLOCK_BYTES`) suits kernels
of a few calls per block; benchmarks/bench_quaternion.py measures the kernels."""
SLERP_ROW_BYTES = 16 * 8
"""Temporaries of :func:`slerp` per row: two (4,) buffers and eight scalars, float64."""
MATRIX_ROW_BYTES = 22 * 8
"""Temporaries of :func:`matrix_from_quat` per row: q (4), R (9), products (8), k (1)."""


def _as_float_array(x: object) -> np.ndarray | None:
    """``x`` as a float array, without a copy when it is one already; None if not numeric."""
    try:
        arr = np.asarray(x)
    except (TypeError, ValueError):
        return None
    if arr.dtype.kind not in "fiu":  # complex, text, objects: the readable path explains
        return None
    return arr.astype(float, copy=False)


def _blocks(count: int, row_bytes: int) -> tuple[int, list[slice]]:
    """The blocks covering ``count`` rows, and the rows of the first (the largest)."""
    blocks = list(row_blocks(count, row_bytes, BUDGET))
    return blocks[0].stop, blocks


# -- slerp ----------------------------------------------------------------------------------


def _slerp_operands(
    q0: npt.ArrayLike, q1: npt.ArrayLike, t: npt.ArrayLike
) -> tuple[np.ndarray, np.ndarray, np.ndarray, tuple[int, ...]] | None:
    """q0 (m, 4), q1 (m, 4) and t (m,) broadcast and flattened, and the batch shape; or None."""
    a, b, u = _as_float_array(q0), _as_float_array(q1), _as_float_array(t)
    if a is None or b is None or u is None or a.shape[-1:] != (4,) or b.shape[-1:] != (4,):
        return None
    if max(a.size, b.size, 4 * u.size) < 4 * FEW:
        return None  # a few quaternions: the readable path has less overhead
    try:
        lead = np.broadcast_shapes(a.shape[:-1], b.shape[:-1], u.shape)
    except ValueError:
        return None
    count = int(np.prod(lead, dtype=np.int64))
    if count == 0 or not (-FAR_BLEND <= u.min() and u.max() <= FAR_BLEND):  # NaN too
        return None
    a = np.broadcast_to(a, lead + (4,)).reshape(-1, 4)  # views unless broadcasting copies
    b = np.broadcast_to(b, lead + (4,)).reshape(-1, 4)
    return a, b, np.broadcast_to(u, lead).reshape(-1), lead


def _slerp_cosine(qa: np.ndarray, qb: np.ndarray, shortest: bool, work: np.ndarray) -> bool | None:
    """cos θ of the block into ``work[2]``; whether every quaternion of it is unit.

    The normalisation is folded into the weights (w0 / |q0| and w1 / |q1|, with |q0| and
    |q1| left in ``work[0]`` and ``work[1]``), and skipped when every squared norm of the
    block is within :data:`UNIT_TOL` of 1; the shortest-path flip is folded into w1 as the
    sign of q0 . q1 (carried by ``work[1]``). None when the block must take the readable
    path (a zero, huge, NaN or infinite quaternion, or q1 = -q0 without ``shortest``).
    """
    na, nb, cos = work[:3]
    np.einsum("ij,ij->j", qa, qa, out=na)
    np.einsum("ij,ij->j", qb, qb, out=nb)
    low, high = min(na.min(), nb.min()), max(na.max(), nb.max())
    if not (low >= ZERO_NORM**2 and high <= HUGE_NORM2):  # False for NaN too
        return None
    np.einsum("ij,ij->j", qa, qb, out=cos)  # q0 . q1, divided by the norms below
    unit = bool(1.0 - UNIT_TOL <= low and high <= 1.0 + UNIT_TOL)
    if unit:
        if shortest:  # nb := the sign (+-1) applied to q1 (einsum's sums are never -0.0)
            np.copysign(1.0, cos, out=nb)
    else:
        np.sqrt(na, out=na)  # |q0|
        np.sqrt(nb, out=nb)  # |q1|
        if shortest:  # nb := |q1| carrying the sign applied to q1
            np.copysign(nb, cos, out=nb)
        cos /= na
        cos /= nb
    if shortest:
        np.abs(cos, out=cos)
        np.minimum(cos, 1.0, out=cos)
    elif cos.min() < -1 + 1e-12:
        return None  # q1 = -q0: the readable path explains
    else:
        np.clip(cos, -1.0, 1.0, out=cos)
    return unit


def _slerp_weights(h: np.ndarray, work: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The slerp weights (w0, w1), views of ``work``, for cos θ in ``work[2]`` at blend h.

    sin(uθ) and cos(uθ) come from one tangent, τ = tan(uθ/2): sin = 2τ/(1 + τ²) and
    cos = 2/(1 + τ²) - 1 (numpy's tan is several times faster than its sin and cos, and the
    half-angle forms are well conditioned for every angle); then
    w0 = cos(uθ) - cos θ sin(uθ)/sin θ = sin((1 - u)θ)/sin θ.
    """
    cos, sin, angle, g, w1 = work[2:7]
    np.subtract(1.0, cos, out=sin)
    np.add(1.0, cos, out=g)
    sin *= g
    np.sqrt(sin, out=sin)  # sin θ = sqrt((1 - cos θ)(1 + cos θ))
    np.arccos(cos, out=angle)
    np.multiply(h, 0.5, out=g)
    angle *= g
    np.tan(angle, out=angle)  # τ = tan(uθ/2)
    np.multiply(angle, angle, out=g)
    g += 1.0
    np.divide(2.0, g, out=g)  # 2 / (1 + τ²)
    np.multiply(angle, g, out=w1)  # sin(uθ)
    g -= 1.0  # cos(uθ)
    if sin.min() > 0:
        w1 /= sin
    else:  # θ = 0 somewhere: the limit of sin(uθ)/sin θ is u (0 far outside [0, 1])
        zero = sin == 0
        w1[...] = np.where(zero, np.where(np.abs(h) <= 1, h, 0.0), w1 / np.where(zero, 1.0, sin))
    np.multiply(cos, w1, out=cos)
    g -= cos
    return g, w1


def slerp(
    q0: npt.ArrayLike, q1: npt.ArrayLike, t: npt.ArrayLike, shortest: object
) -> np.ndarray | None:
    """:func:`sandbox.rotations.quat_slerp` of valid input in blocks, or None.

    Same weights as the readable function, rearranged for speed (see :func:`_slerp_cosine`
    and :func:`_slerp_weights`). None means: take the readable path.
    """
    if not isinstance(shortest, (bool, np.bool_)):
        return None
    operands = _slerp_operands(q0, q1, t)
    if operands is None:
        return None
    a, b, u, lead = operands
    out = np.empty((u.shape[0], 4))
    rows, blocks = _blocks(u.shape[0], SLERP_ROW_BYTES)
    qa_buf, qb_buf, work_buf = np.empty((4, rows)), np.empty((4, rows)), np.empty((8, rows))
    for block in blocks:
        m = block.stop - block.start
        qa, qb, work = qa_buf[:, :m], qb_buf[:, :m], work_buf[:, :m]
        np.copyto(qa, a[block].T)
        np.copyto(qb, b[block].T)
        unit = _slerp_cosine(qa, qb, bool(shortest), work)
        if unit is None:
            return None
        w0, w1 = _slerp_weights(u[block], work)
        if not unit:
            w0 /= work[0]
            w1 /= work[1]
        elif shortest:
            w1 *= work[1]
        qa *= w0
        qb *= w1
        qa += qb
        np.copyto(out[block], qa.T)
    return out.reshape(lead + (4,))


# -- matrix_from_quat -------------------------------------------------------------------------


def _matrix_block(qt: np.ndarray, r: np.ndarray, p: np.ndarray, k: np.ndarray) -> bool:
    """The nine entries of R for the quaternions ``qt`` (4, m) into the rows of ``r`` (9, m).

    The normalisation is folded into the factor k = 2 / |q|^2 (the chapter's formula with 2
    replaced by k), so q is neither copied whole nor normalised. False when the block must
    take the readable path (a zero, huge, NaN or infinite quaternion).
    """
    np.einsum("ij,ij->j", qt, qt, out=k)
    if not (k.min() >= ZERO_NORM**2 and k.max() <= 1e300):  # False for NaN too
        return False
    np.divide(2.0, k, out=k)
    s, x, y, z = qt
    xk, yk, zk, xx, yy, zz, a, b = p
    np.multiply(x, k, out=xk)
    np.multiply(y, k, out=yk)
    np.multiply(z, k, out=zk)
    np.multiply(x, xk, out=xx)
    np.multiply(y, yk, out=yy)
    np.multiply(z, zk, out=zz)
    np.subtract(1.0, yy, out=r[0])
    r[0] -= zz
    np.subtract(1.0, xx, out=r[4])
    r[4] -= zz
    np.subtract(1.0, xx, out=r[8])
    r[8] -= yy
    for q_i, f, g, e, e_t in ((x, yk, zk, 1, 3), (x, zk, yk, 6, 2), (y, zk, xk, 5, 7)):
        np.multiply(q_i, f, out=a)
        np.multiply(s, g, out=b)
        np.subtract(a, b, out=r[e])  # e.g. R01 = k(xy - sz) and R10 = k(xy + sz)
        np.add(a, b, out=r[e_t])
    return True


def matrix_from_quat(q: npt.ArrayLike) -> np.ndarray | None:
    """:func:`sandbox.rotations.matrix_from_quat` of valid input in blocks, or None.

    Each block is transposed to shape (4, block), the nine entries are computed as
    contiguous rows of a (9, block) buffer allocated once (:func:`_matrix_block`), and one
    transposed copy writes them into the (..., 3, 3) result. None means: take the readable
    path.
    """
    arr = _as_float_array(q)
    if arr is None or arr.shape[-1:] != (4,) or arr.size < 4 * FEW:
        return None  # bad input, or a few quaternions: the readable path has less overhead
    flat = arr.reshape(-1, 4)
    count = flat.shape[0]
    out = np.empty((count, 3, 3))
    entries = out.reshape(count, 9)
    rows, blocks = _blocks(count, MATRIX_ROW_BYTES)
    q_buf, r_buf, p_buf, k_buf = (np.empty((n, rows)) for n in (4, 9, 8, 1))
    for block in blocks:
        m = block.stop - block.start
        qt, r = q_buf[:, :m], r_buf[:, :m]
        np.copyto(qt, flat[block].T)
        if not _matrix_block(qt, r, p_buf[:, :m], k_buf[0, :m]):
            return None
        np.copyto(entries[block], r.T)
    return out.reshape(arr.shape[:-1] + (3, 3))
