"""Linear blend skinning of 100,000 vertices with 4 influences: vectorised against a loop.

Usage: python benchmarks/bench_skinning.py [--vertices 100000] [--plot scaling.png]

The skin is bound to the demo figure (22 joints): vertices scattered around its bones,
weights from distance falloff keeping 4 influences each, the figure in a random pose. The
baseline evaluates the chapter's d = sum_i w_i d_i one vertex and one influence at a time in
Python on a subset of 2,000 vertices, and its time is scaled linearly; both are checked to
agree first. Times include the input checks of :func:`linear_blend_skin`.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from common import best_time, markdown_table, plot_scaling  # noqa: E402

from sandbox.kinematics import (
    bone_distances,
    distance_weights,
    forward_kinematics,
    humanoid,
    linear_blend_skin,
    rigid_skin,
    skinning_matrices,
)

SUBSET = 2_000


def naive_blend(vertices, weights, indices, M):
    """Per-vertex, per-influence loop over 4x4 skinning matrices (the baseline)."""
    out = np.empty((len(vertices), 3))
    for v in range(len(vertices)):
        h = np.array([vertices[v, 0], vertices[v, 1], vertices[v, 2], 1.0])
        acc = np.zeros(4)
        for k in range(weights.shape[1]):
            acc += weights[v, k] * (M[indices[v, k]] @ h)
        out[v] = acc[:3]
    return out


def skin_on_figure(rng, n):
    """n vertices around the figure's bones with 4-influence weights from distance falloff."""
    fig = humanoid()
    rest = forward_kinematics(fig, fig.rest_pose())
    origins = rest[:, :3, 3]
    bone = fig.bones[rng.integers(0, len(fig.bones), n)]
    t = rng.random(n)[:, None]
    vertices = (1 - t) * origins[bone[:, 0]] + t * origins[bone[:, 1]] + rng.normal(0, 0.04, (n, 3))
    weights, indices = distance_weights(bone_distances(fig, vertices), falloff=0.05, max_influences=4)
    pose = forward_kinematics(fig, fig.clamp(rng.uniform(-0.8, 0.8, fig.n_dof)))
    return vertices, weights, indices, rest, pose


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--vertices", type=int, default=100_000)
    parser.add_argument("--plot", help="write the scaling curve to this PNG")
    args = parser.parse_args(argv)

    rng = np.random.default_rng(0)
    largest = max(args.vertices, SUBSET)
    vertices, weights, indices, rest, pose = skin_on_figure(rng, largest)
    M = skinning_matrices(rest, pose)
    part = slice(0, SUBSET)
    np.testing.assert_allclose(naive_blend(vertices[part], weights[part], indices[part], M),
                               linear_blend_skin(vertices[part], weights[part], indices[part], rest, pose),
                               atol=1e-12)
    influences = int((weights > 0).sum(axis=1).mean() * 100) / 100

    sizes = sorted({s for s in (1_000, 10_000, 100_000, args.vertices) if s <= largest})
    fast, rigid, slow = [], [], []
    for n in sizes:
        v, w, j = vertices[:n], weights[:n], indices[:n]
        fast.append(best_time(lambda: linear_blend_skin(v, w, j, rest, pose), repeat=9))
        rigid.append(best_time(lambda: rigid_skin(v, j[:, 0], rest, pose), repeat=9))
        k = min(n, SUBSET)
        slow.append(best_time(lambda: naive_blend(v[:k], w[:k], j[:k], M), repeat=3) * n / k)
    rows = [(f"{n:,}", fast[i] * 1e3, rigid[i] * 1e3, slow[i] * 1e3, slow[i] / fast[i])
            for i, n in enumerate(sizes)]
    print(f"linear blend skinning on the 22-joint figure, 4 influences per vertex "
          f"({influences} non-zero on average); loop timed on {SUBSET:,} vertices and scaled\n")
    print(markdown_table(["vertices", "linear_blend_skin (ms)", "rigid_skin (ms)",
                          "Python loop (ms)", "speed-up"], rows))
    at = sizes.index(100_000) if 100_000 in sizes else len(sizes) - 1
    print(f"\ntarget at 100,000 vertices: under 10 ms and >= 50x; got {fast[at] * 1e3:.1f} ms and "
          f"{slow[at] / fast[at]:.0f}x at {sizes[at]:,}")
    if args.plot:
        plot_scaling(args.plot, sizes, {"linear_blend_skin (numpy + sparse)": fast,
                                        "rigid_skin": rigid, "per-vertex loop": slow},
                     "vertices", "Linear blend skinning, 4 influences")


if __name__ == "__main__":
    main()
