"""Fast evaluation of a free-form deformation for points whose Bernstein weights are known.

The readable evaluation (:attr:`sandbox.deformation.lattice.BoundPoints.weights` times the
control points) forms a weight matrix with one column per control point. This kernel uses
the tensor-product structure of the Bernstein sum instead: the weights of the ``t`` and
``u`` directions are kept as one (n, (M+1)(N+1)) matrix and those of ``s`` apart, so one
matrix product gives, for every point, the sums over j and k for each layer i and component,
and a short weighted sum over i finishes:

.. math::

    X = \\sum_i B_i(s) \\left[ \\sum_{j,k} B_j(t) B_k(u) P_{ijk} \\right].

The product reads (M+1)(N+1) weights per point instead of (L+1)(M+1)(N+1), and the rows
are processed in blocks of a few hundred. The result equals the readable one to rounding.
"""

from __future__ import annotations

import numpy as np

from ..vectors import row_blocks

PRODUCT_SIZE = 1 << 18
"""Multiply-adds of one block's matrix product (rows x (M+1)(N+1) x 3(L+1)). OpenBLAS runs a
product this small on one thread; a larger one is split over threads, which on a busy
machine with few cores costs far more than it gains for so thin a product. The block's
temporaries (a few hundred rows) also stay in cache."""


def tu_weights(weights_t: np.ndarray, weights_u: np.ndarray) -> np.ndarray:
    """Products B_j(t) B_k(u) of every point, shape (n, (M+1)(N+1)), k varying fastest."""
    n = weights_t.shape[0]
    return (weights_t[:, :, None] * weights_u[:, None, :]).reshape(n, -1)


def evaluate(
    weights_s: np.ndarray, weights_tu: np.ndarray, control_points: np.ndarray
) -> np.ndarray:
    """The Bernstein sum of every point from its s weights (n, L+1) and tu weights.

    ``control_points`` has shape (L+1, M+1, N+1, 3); the result has shape (n, 3).
    """
    n_s = control_points.shape[0]
    # rows (j, k), columns (component, i): one product gives every layer's partial sum
    layers = control_points.transpose(1, 2, 3, 0).reshape(-1, 3 * n_s)
    out = np.empty((weights_s.shape[0], 3))
    # blocks of rows whose product does at most PRODUCT_SIZE multiply-adds
    for rows in row_blocks(weights_s.shape[0], row_bytes=layers.size, budget=PRODUCT_SIZE):
        partial = (weights_tu[rows] @ layers).reshape(-1, 3, n_s)
        out[rows] = np.einsum("nci,ni->nc", partial, weights_s[rows])
    return out
