"""The per-joint kernel behind :func:`sandbox.kinematics.forward_kinematics_vectorized` for one
pose.

The public function walks the tree one level at a time, for a pose or a whole batch (read it
first). For one pose, picking a level's joints out of the arrays costs more than their
product, and along a serial chain every level is a single joint: a 20-joint arm pays that
indexing twenty times per call, and inverse kinematics calls FK at every step. This kernel
computes the same products, :math:`W_j = W_{\\text{parent}(j)} L_j`, joint by joint in the
skeleton's depth-first order (parents first), each written in place into a view of the
result. It is tested against the level-by-level loop (tests/sandbox/kinematics/test_fast.py).

Taught in: chapters/06_skeletons_ik.ipynb (the readable FK; this is its engine for one pose)
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

__all__ = ["world_from_local"]


def world_from_local(local: np.ndarray, order: Sequence[int], parents: Sequence[int]) -> np.ndarray:
    """World transforms (n, 4, 4) of one pose from its local transforms (n, 4, 4).

    ``order`` lists every joint with each parent before its children (``Skeleton.order``),
    ``parents`` the parent of each joint (-1 for the root). No checks: the caller built
    ``local`` from a checked pose.
    """
    world = np.empty_like(local)
    W, L = list(world), list(local)  # views, one per joint: no indexing inside the loop
    root = order[0]
    W[root][...] = L[root]
    for j in order[1:]:
        np.matmul(W[parents[j]], L[j], out=W[j])
    return world
